// Lift the apple to 0.5 m, in the paper's style: one plan, the palm at the
// apple and the apple at 0.5 m.
reset_reward();
set_l2_distance_reward("palm", "apple");
set_obj_z_position_reward("apple", 0.5);
execute_plan(6);
