// Open the drawer, in the paper's style, as its own answer reads: one plan,
// the palm at the handle and the drawer fully open.
reset_reward();
set_l2_distance_reward("palm", "drawer_handle");
set_joint_fraction_reward("drawer", 1.0);
execute_plan(9.5);
