// Turn on the faucet: reach the lever, then turn the valve fully.
reset_reward();
set_l2_distance_reward("palm", "faucet_handle");
execute_plan(2);
set_l2_distance_reward("palm", "faucet_handle");
set_joint_fraction_reward("faucet", 1.0);
execute_plan(5);
