// Spin as fast as possible: a high turning speed, standing in place.
reset_reward();
set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], (), 4.0);
execute_plan(4);
