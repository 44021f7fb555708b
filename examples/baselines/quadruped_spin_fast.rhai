// Code-as-Policies baseline for "Spin as fast as you can": walk on the
// spot with a high turning speed.
walk(0.0, 0.0, 3.0);
execute_plan(4);
