// Lift the apple to 0.5 m: reach it, then raise it while holding on.
// The palm keeps its distance term while lifting, which keeps the
// regulariser's "hand closed near its object" in force.
reset_reward();
set_l2_distance_reward("palm", "apple");
execute_plan(2);
set_l2_distance_reward("palm", "apple");
set_obj_z_position_reward("apple", 0.5);
execute_plan(4);
