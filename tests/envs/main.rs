//! The simulations: the Panda tasks on rapier, MuJoCo's link and the
//! RLBench-style primitives.

mod mujoco_link;
mod panda_controllers;
mod panda_env;
mod panda_physics;
mod rlbench_primitives;
mod rlbench_tasks;
