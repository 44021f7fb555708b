// Open the drawer: reach the handle, pull it open while the palm stays on
// the handle (so the regulariser closes the hand on it), then take hold
// again and pull the rest of the way: a grip that slips leaves the drawer
// part open. (manipulator_open_drawer.rhai, one reach and one pull, is the
// example the LLM coder prompt shows, kept as recorded conversations saw it.)
reset_reward();
set_l2_distance_reward("palm", "drawer_handle");
execute_plan(2);
set_l2_distance_reward("palm", "drawer_handle");
set_joint_fraction_reward("drawer", 1.0);
execute_plan(3);
reset_reward();
set_l2_distance_reward("palm", "drawer_handle");
execute_plan(1.5);
set_l2_distance_reward("palm", "drawer_handle");
set_joint_fraction_reward("drawer", 1.0);
execute_plan(3);
