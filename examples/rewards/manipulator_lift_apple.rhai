// Lift the apple to 0.5 m: reach it, then raise it while holding on.
reset_reward();
set_l2_distance_reward("palm", "apple");
execute_plan(2);
set_obj_z_position_reward("apple", 0.5);
execute_plan(3);
