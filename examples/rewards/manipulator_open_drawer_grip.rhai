// Open the drawer: reach the handle, then pull it fully open while the
// palm stays on the handle (so the regulariser closes the hand on it).
// (manipulator_open_drawer.rhai, without the second distance term, is the
// example the LLM coder prompt shows, kept as recorded conversations saw it.)
reset_reward();
set_l2_distance_reward("palm", "drawer_handle");
execute_plan(2);
set_l2_distance_reward("palm", "drawer_handle");
set_joint_fraction_reward("drawer", 1.0);
execute_plan(4);
