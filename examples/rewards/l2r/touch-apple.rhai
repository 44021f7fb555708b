// Touch the apple, in the paper's style: one plan, the palm to the apple.
reset_reward();
set_l2_distance_reward("palm", "apple");
execute_plan(3);
