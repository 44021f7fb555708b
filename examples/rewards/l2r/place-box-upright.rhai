// Place the box upright, in the paper's style: one plan, the palm at the
// box and the box turned a quarter turn about x.
reset_reward();
set_l2_distance_reward("palm", "box");
set_obj_orientation_reward("box", PI / 2.0);
execute_plan(5);
