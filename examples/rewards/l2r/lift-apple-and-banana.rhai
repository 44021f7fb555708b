// Lift the apple and the banana together, in the paper's style: one plan,
// the palm at the banana, the apple beside it, both at 0.5 m.
reset_reward();
set_l2_distance_reward("palm", "banana");
set_l2_distance_reward("apple", "banana");
set_obj_z_position_reward("apple", 0.5);
set_obj_z_position_reward("banana", 0.5);
execute_plan(5.5);
