// Lift the apple and the banana together: bring the apple next to the
// banana, grasp both, lift them.
reset_reward();
set_l2_distance_reward("palm", "banana");
set_l2_distance_reward("apple", "banana");
execute_plan(2.5);
set_l2_distance_reward("palm", "banana");
set_obj_z_position_reward("apple", 0.5);
set_obj_z_position_reward("banana", 0.5);
execute_plan(3);
