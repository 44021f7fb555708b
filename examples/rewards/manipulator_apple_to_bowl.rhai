// Move the apple to the bowl: grasp it, lift it clear, carry it over the
// bowl, lower it in.
reset_reward();
set_l2_distance_reward("palm", "apple");
execute_plan(2);
set_l2_distance_reward("palm", "apple");
set_obj_z_position_reward("apple", 0.4);
execute_plan(1.5);
set_l2_distance_reward("palm", "apple");
set_l2_distance_reward("apple", "bowl");
execute_plan(2.5);
