// Open the drawer: bring the palm to the handle, then pull it fully open.
reset_reward();
set_l2_distance_reward("palm", "drawer_handle");
execute_plan(2);
set_joint_fraction_reward("drawer", 1.0);
execute_plan(3);
