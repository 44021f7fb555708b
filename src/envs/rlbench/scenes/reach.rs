//! Reach a target: `push_button`.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rand::Rng;

use super::{pose6, uniform, Setup};
use crate::envs::panda::scene::parts::{Mount, Part, Piece};
use crate::envs::panda::scene::Scene;
use crate::envs::rlbench::tasks::Task;

/// The button: 4 cm across, 12 mm of travel, on a spring of 300 N/m (a
/// press of 8 mm takes 2.4 N, a light push), in an 8 cm housing.
const BUTTON_RADIUS: f64 = 0.02;
const BUTTON_HALF_HEIGHT: f64 = 0.012;
const BUTTON_TRAVEL: f64 = 0.012;
const BUTTON_PRESSED: f64 = 0.008;
const HOUSING_HEIGHT: f64 = 0.04;

pub(super) fn build(_: Task, scene: &mut Scene, rng: &mut impl Rng) -> Setup {
    let (x, y) = (uniform(rng, -0.15, 0.15), uniform(rng, -0.15, 0.15));
    let subject = scene.add_part(&Part {
        pose: Isometry3::translation(x, y, HOUSING_HEIGHT + BUTTON_HALF_HEIGHT),
        pieces: vec![Piece::cylinder(BUTTON_RADIUS, BUTTON_HALF_HEIGHT, [0.0; 3])],
        base: vec![Piece::cuboid(
            [0.04, 0.04, HOUSING_HEIGHT / 2.0],
            [0.0, 0.0, -BUTTON_HALF_HEIGHT - HOUSING_HEIGHT / 2.0],
        )],
        mount: Mount::Slider {
            mass: 0.02,
            axis: -Vector3::z(),
            travel: [0.0, BUTTON_TRAVEL],
            start: 0.0,
            stiffness: 300.0,
            rest: 0.0,
            damping: 3.0,
        },
        friction: 0.5,
    });
    Setup::new(scene, subject, Isometry3::identity())
}

pub(super) fn poses(
    _: Task,
    scene: &Scene,
    setup: &Setup,
    down: &UnitQuaternion<f64>,
) -> Vec<[f64; 6]> {
    vec![pose6(
        scene.part_point(setup.subject, [0.0, 0.0, BUTTON_HALF_HEIGHT]),
        down,
    )]
}

pub(super) fn solved(_: Task, scene: &Scene, setup: &Setup) -> bool {
    scene.slider_position(setup.subject) >= BUTTON_PRESSED
}
