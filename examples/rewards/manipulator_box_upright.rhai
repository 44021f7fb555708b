// Place the box upright: its z axis turned a quarter turn about x, so it
// lies in the table plane.
reset_reward();
set_l2_distance_reward("palm", "box");
execute_plan(2);
set_l2_distance_reward("palm", "box");
set_obj_orientation_reward("box", PI / 2.0);
execute_plan(3);
