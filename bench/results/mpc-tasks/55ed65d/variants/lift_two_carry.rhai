// Lift the apple and the banana together: pick up the apple, set it down
// against the banana, then close the hand on both and lift them.
reset_reward();
set_l2_distance_reward("palm", "apple");
execute_plan(2);
set_l2_distance_reward("palm", "apple");
set_obj_z_position_reward("apple", 0.45);
execute_plan(3);
set_l2_distance_reward("palm", "apple");
set_l2_distance_reward("apple", "banana");
execute_plan(3);
set_l2_distance_reward("palm", "apple");
set_l2_distance_reward("palm", "banana");
set_obj_z_position_reward("apple", 0.5);
set_obj_z_position_reward("banana", 0.5);
execute_plan(4);
