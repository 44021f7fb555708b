// Turn on the faucet, in the paper's style: one plan, the palm at the
// handle and the valve fully open.
reset_reward();
set_l2_distance_reward("palm", "faucet_handle");
set_joint_fraction_reward("faucet", 1.0);
execute_plan(7);
