// Flip the box, in the paper's style: one plan, the palm at the box and the
// box turned half a turn about x.
reset_reward();
set_l2_distance_reward("palm", "box");
set_obj_orientation_reward("box", PI);
execute_plan(5);
