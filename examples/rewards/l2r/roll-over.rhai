// Roll over, in the paper's style: one plan asking for the torso rolled
// half a turn (belly up), low.
reset_reward();
set_torso_targets(0.15, 0.0, PI, (), [0.0, 0.0], (), 0.0);
execute_plan(4);
