//! Each task's furniture, its seeded randomisation, the poses its
//! controller sees and its success check, one module per RLingua group.
//!
//! Sizes and masses are those of the everyday objects RLBench models
//! (a 4 cm button, a 17 cm saucepan lid of 250 g, a 5 cm block, a
//! 20 cm drawer front, a 6.6 cm phone): the Panda's 8 cm grip and
//! 0.855 m reach bound what they can be. Positions are sampled where the
//! arm reaches them with the orientation the task needs.

mod lift;
mod place;
mod reach;
mod rotate;
mod slide;

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rand::Rng;

use super::tasks::{Group, Task};
use crate::envs::panda::scene::parts::PartId;
use crate::envs::panda::scene::Scene;

/// What a built scene keeps for observing and judging.
pub(super) struct Setup {
    /// The part success is judged on: the button, the lid, the block,
    /// the drawer, the item carried.
    subject: PartId,
    /// A fixed pose the task refers to: the saucepan's rim, the slide's
    /// target, the closed drawer's handle, where an item goes, where a
    /// plug is clear of its socket.
    reference: Isometry3<f64>,
    /// Where the subject started.
    start: Isometry3<f64>,
}

impl Setup {
    fn new(scene: &Scene, subject: PartId, reference: Isometry3<f64>) -> Self {
        Setup {
            subject,
            reference,
            start: scene.part_pose(subject),
        }
    }
}

/// `[x, y, z, roll, pitch, yaw]` of a position and an orientation.
pub(super) fn pose6(p: Vector3<f64>, r: &UnitQuaternion<f64>) -> [f64; 6] {
    let (roll, pitch, yaw) = r.euler_angles();
    [p.x, p.y, p.z, roll, pitch, yaw]
}

/// A rotation about the world's z axis.
fn about_z(yaw: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
}

/// The downward grasp whose fingers close along the world direction at
/// `yaw` from +y: the grasp of an object turned by `yaw` whose narrow
/// side is its local y.
fn down_across(down: &UnitQuaternion<f64>, yaw: f64) -> UnitQuaternion<f64> {
    let fingers = down * Vector3::y();
    let offset = fingers.y.atan2(fingers.x) - std::f64::consts::FRAC_PI_2;
    about_z(yaw - offset) * down
}

/// A uniform draw from `[lo, hi)`.
fn uniform(rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    rng.random_range(lo..hi)
}

/// Build `task`'s furniture in `scene` from `rng`.
pub(super) fn build(task: Task, scene: &mut Scene, rng: &mut impl Rng) -> Setup {
    match task.group() {
        Group::Reach => reach::build(task, scene, rng),
        Group::PickAndLift => lift::build(task, scene, rng),
        Group::DynamicInteraction => slide::build(task, scene, rng),
        Group::PickAndPlace => place::build(task, scene, rng),
        Group::GripperRotation => rotate::build(task, scene, rng),
    }
}

/// The poses `task`'s controller reads besides the gripper's, in the
/// order of [`Task::pose_inputs`]; `down` is the gripper's start
/// orientation, pointing down.
pub(super) fn poses(
    task: Task,
    scene: &Scene,
    setup: &Setup,
    down: &UnitQuaternion<f64>,
) -> Vec<[f64; 6]> {
    match task.group() {
        Group::Reach => reach::poses(task, scene, setup, down),
        Group::PickAndLift => lift::poses(task, scene, setup, down),
        Group::DynamicInteraction => slide::poses(task, scene, setup, down),
        Group::PickAndPlace => place::poses(task, scene, setup, down),
        Group::GripperRotation => rotate::poses(task, scene, setup, down),
    }
}

/// What the task's scene does by itself after a control period: a plug
/// pulled to the end of its travel comes out of its socket.
pub(super) fn update(task: Task, scene: &mut Scene, setup: &Setup) {
    if task.group() == Group::GripperRotation {
        rotate::update(task, scene, setup);
    }
}

/// How far below the table top (m) the subject may go before it counts
/// as fallen off: lower than any drawer or stand reaches.
const BELOW_TABLE: f64 = 0.1;
/// How far from the robot's base (m) it may go: the Panda reaches 0.855.
const OUT_OF_REACH: f64 = 1.2;

/// Whether the subject has left the table: fallen off it, or out of the
/// reach of the robot whose base is at `base`.
pub(super) fn lost(scene: &Scene, setup: &Setup, base: [f64; 3]) -> bool {
    let at = scene.part_pose(setup.subject).translation.vector;
    let base = Vector3::new(base[0], base[1], at.z);
    at.z < -BELOW_TABLE || (at - base).norm() > OUT_OF_REACH
}

/// Whether `task` is solved (see [`Task::success_condition`]).
pub(super) fn solved(task: Task, scene: &Scene, setup: &Setup) -> bool {
    match task.group() {
        Group::Reach => reach::solved(task, scene, setup),
        Group::PickAndLift => lift::solved(task, scene, setup),
        Group::DynamicInteraction => slide::solved(task, scene, setup),
        Group::PickAndPlace => place::solved(task, scene, setup),
        Group::GripperRotation => rotate::solved(task, scene, setup),
    }
}
