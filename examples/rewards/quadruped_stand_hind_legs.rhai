// Stand up on the back feet and keep balance. First rear up half way with
// the front paws off the ground and the back feet kept on it (a lifted
// back foot is how the torso tips over sideways); then stand tall, with
// the front paws left free, since a paw held at a fixed height would pull
// an upright torso forward. Run it with `--task stand-on-hind-legs`, whose
// planner settings look 0.8 s ahead (at the default 0.35 s it falls).
reset_reward();
set_torso_targets(0.45, 0.8, 0.0, (), [0.0, 0.0], (), 0.0);
set_feet_pos_parameters("front_left", 0.3, (), ());
set_feet_pos_parameters("front_right", 0.3, (), ());
set_feet_pos_parameters("back_left", 0.0, (), ());
set_feet_pos_parameters("back_right", 0.0, (), ());
execute_plan(1.5);
set_torso_targets(0.65, 1.57, 0.0, (), [0.0, 0.0], (), 0.0);
set_feet_pos_parameters("front_left", (), (), ());
set_feet_pos_parameters("front_right", (), (), ());
execute_plan(3.5);
