// Code-as-Policies baseline for "Touch the apple": come down on it from
// above, so the hand does not sweep it off the table on the way.
let apple = get_object_position("apple");
end_effector_open();
end_effector_to([apple.x, apple.y, apple.z + 0.15]);
end_effector_to([apple.x, apple.y, apple.z + 0.02]);
