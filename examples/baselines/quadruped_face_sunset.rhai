// Code-as-Policies baseline for "Face the sunset": the sun sets in the
// west, heading π.
head_towards(PI);
execute_plan(4);
