// Code-as-Policies baseline for "Sit down", from the baseline prompt's own
// example poses: sitting on the floor is every leg at [0, 0, 0].
set_target_joint_angles("front_left", [0.0, 0.0, 0.0]);
set_target_joint_angles("front_right", [0.0, 0.0, 0.0]);
set_target_joint_angles("back_left", [0.0, 0.0, 0.0]);
set_target_joint_angles("back_right", [0.0, 0.0, 0.0]);
execute_plan(3);
