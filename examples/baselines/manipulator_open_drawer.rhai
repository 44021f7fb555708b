// Code-as-Policies baseline for "Open the drawer": hook the fingers behind
// the handle's bar and pull the drawer out towards the robot (−x) by its
// full 0.2 m.
let handle = get_object_position("drawer_handle");
end_effector_to([handle.x - 0.06, handle.y, handle.z + 0.08]);
end_effector_to([handle.x - 0.04, handle.y, handle.z + 0.04]);
end_effector_close();
end_effector_to([handle.x - 0.28, handle.y, handle.z + 0.04]);
