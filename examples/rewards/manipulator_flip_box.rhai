// Flip the box: grasp it, lift it a little, turn it upside down.
reset_reward();
set_l2_distance_reward("palm", "box");
execute_plan(2);
set_l2_distance_reward("palm", "box");
set_obj_z_position_reward("box", 0.4);
set_obj_orientation_reward("box", PI);
execute_plan(3);
