// Spin as fast as you can, in the paper's style: one plan, a high turning
// speed on the spot.
reset_reward();
set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], (), 4.0);
execute_plan(4);
