// Code-as-Policies baseline for "Lift the apple": open, come down over it,
// close the hand around it and lift it to half a metre.
let apple = get_object_position("apple");
end_effector_open();
end_effector_to([apple.x, apple.y, apple.z + 0.15]);
end_effector_to([apple.x, apple.y, apple.z + 0.03]);
end_effector_close();
end_effector_to([apple.x, apple.y, 0.55]);
