//! Dynamic interaction: `slide_block_to_target`.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rand::Rng;

use super::{pose6, uniform, Setup};
use crate::envs::panda::scene::parts::{Mount, Part, Piece};
use crate::envs::panda::scene::Scene;
use crate::envs::rlbench::tasks::Task;

/// The block: a 5 cm cube of 200 g. With the table's friction (0.5 each,
/// multiplied: 0.25) a block pushed at 0.5 m/s stops within 5 cm, so it
/// takes several pushes, against PandaSlide's puck (0.04).
const BLOCK_HALF: f64 = 0.025;
const BLOCK_FRICTION: f64 = 0.5;
const SLIDE_DISTANCE: f64 = 0.15;
const ON_TARGET: f64 = 0.03;

pub(super) fn build(_: Task, scene: &mut Scene, rng: &mut impl Rng) -> Setup {
    let (x, y) = (uniform(rng, -0.15, 0.0), uniform(rng, -0.12, 0.12));
    let heading = uniform(
        rng,
        -std::f64::consts::FRAC_PI_2,
        std::f64::consts::FRAC_PI_2,
    );
    let subject = scene.add_part(&Part {
        pose: Isometry3::translation(x, y, BLOCK_HALF + 5e-4),
        pieces: vec![Piece::cuboid([BLOCK_HALF; 3], [0.0; 3])],
        base: Vec::new(),
        mount: Mount::Free { mass: 0.2 },
        friction: BLOCK_FRICTION,
    });
    let target = Vector3::new(
        x + SLIDE_DISTANCE * heading.cos(),
        y + SLIDE_DISTANCE * heading.sin(),
        BLOCK_HALF,
    );
    Setup::new(
        scene,
        subject,
        Isometry3::translation(target.x, target.y, target.z),
    )
}

pub(super) fn poses(
    _: Task,
    scene: &Scene,
    setup: &Setup,
    _: &UnitQuaternion<f64>,
) -> Vec<[f64; 6]> {
    let block = scene.part_pose(setup.subject);
    vec![
        pose6(block.translation.vector, &block.rotation),
        pose6(
            setup.reference.translation.vector,
            &UnitQuaternion::identity(),
        ),
    ]
}

pub(super) fn solved(_: Task, scene: &Scene, setup: &Setup) -> bool {
    let at = scene.part_pose(setup.subject).translation.vector;
    let d = (at - setup.reference.translation.vector).xy().norm();
    d <= ON_TARGET && at.z < 2.0 * BLOCK_HALF
}
