reset_reward();
for i in 0..3000 { set_torso_targets(0.3, 0.0, 0.0, (), [0.5, 0.0], 0.0, ()); execute_plan(0.00001); }
