reset_reward();
let n = { let s = 0.0; for i in 0..9223372036854775807 { s += 1.0; } s };
set_torso_targets(0.3, 0.0, 0.0, (), [0.5, 0.0], 0.0, ());
execute_plan(2);
