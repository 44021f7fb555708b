//! The simulations: the Panda tasks on rapier and MuJoCo's link.

mod mujoco_link;
mod panda_controllers;
mod panda_env;
mod panda_physics;
