// Move the apple to the bowl, in the paper's style: one plan, the palm at
// the apple and the apple at the bowl.
reset_reward();
set_l2_distance_reward("palm", "apple");
set_l2_distance_reward("apple", "bowl");
execute_plan(11);
