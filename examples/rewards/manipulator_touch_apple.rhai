// Touch the apple: bring the palm to it.
reset_reward();
set_l2_distance_reward("palm", "apple");
execute_plan(3);
