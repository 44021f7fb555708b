// Code-as-Policies baseline for "Lift the front right paw": the baseline
// prompt's pose for lifting the front left foot, mirrored.
set_target_joint_angles("front_right", [0.0, 0.45, 0.35]);
set_target_joint_angles("back_right", [0.0, 1.0, 1.5]);
set_target_joint_angles("front_left", [0.0, 1.4, 1.5]);
set_target_joint_angles("back_left", [0.0, 1.0, 1.5]);
execute_plan(8);
