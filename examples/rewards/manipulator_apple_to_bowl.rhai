// Move the apple to the bowl: grasp the apple, lift it clear, carry it
// over the bowl at that height, then lower it in. The bowl is held on the
// table, or the hand closes the distance by lifting the bowl to the apple.
reset_reward();
set_l2_distance_reward("palm", "apple");
execute_plan(2);
set_l2_distance_reward("palm", "apple");
set_obj_z_position_reward("apple", 0.5);
execute_plan(4);
set_l2_distance_reward("palm", "apple");
set_obj_z_position_reward("apple", 0.4);
set_l2_distance_reward("apple", "bowl");
set_obj_z_position_reward("bowl", 0.256);
execute_plan(3);
reset_reward();
set_l2_distance_reward("palm", "apple");
set_l2_distance_reward("apple", "bowl");
set_obj_z_position_reward("bowl", 0.256);
execute_plan(2);
