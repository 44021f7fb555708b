// Trot forward at 0.5 m/s: diagonal feet share a phase.
reset_reward();
set_torso_targets(0.3, 0.0, 0.0, (), [0.5, 0.0], (), 0.0);
const FREQ = 2.0;
set_feet_stepping_parameters("front_left", FREQ, 0.5, 0.0, 0.08, 0.1, true);
set_feet_stepping_parameters("back_right", FREQ, 0.5, 0.0, 0.08, 0.1, true);
set_feet_stepping_parameters("front_right", FREQ, 0.5, 0.5, 0.08, 0.1, true);
set_feet_stepping_parameters("back_left", FREQ, 0.5, 0.5, 0.08, 0.1, true);
execute_plan(4);
