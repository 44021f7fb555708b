// Spin with the front left and back right paws lifted: balance on the
// other diagonal while turning. The turning target is well above the
// 1 rad/s a "fast" spin needs, because on two feet the planner settles
// for less than it is asked.
reset_reward();
set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], (), 3.0);
set_feet_pos_parameters("front_left", 0.1, (), ());
set_feet_pos_parameters("back_right", 0.1, (), ());
execute_plan(4);
