//! Pick and lift: `take_lid_off_saucepan`,
//! `take_umbrella_out_of_umbrella_stand`.

use nalgebra::{Isometry3, UnitQuaternion};
use rand::Rng;

use super::{pose6, uniform, Setup};
use crate::envs::panda::scene::parts::{Mount, Part, Piece};
use crate::envs::panda::scene::Scene;
use crate::envs::rlbench::tasks::Task;

/// The saucepan: 16 cm across and 8 cm tall; its lid 17 cm across, 8 mm
/// thick, 250 g, with a knob the fingers close on.
const PAN_RADIUS: f64 = 0.08;
const PAN_HEIGHT: f64 = 0.08;
const LID_HALF_THICKNESS: f64 = 0.004;
const KNOB_RADIUS: f64 = 0.012;
const KNOB_HALF_HEIGHT: f64 = 0.015;
const LID_LIFT: f64 = 0.1;

/// The umbrella stand: a square tube 7 cm inside and 16 cm tall. The
/// umbrella, folded: 30 cm tall and 350 g, a 2.4 cm shaft (the handle
/// the fingers close on) over a 5 cm bundle of canopy from 6 cm to
/// 18 cm; it stands on the table inside the tube.
const STAND_INNER_HALF: f64 = 0.035;
const STAND_WALL_HALF: f64 = 0.004;
const STAND_HEIGHT: f64 = 0.16;
const SHAFT_RADIUS: f64 = 0.012;
const UMBRELLA_HALF_HEIGHT: f64 = 0.15;
const CANOPY_RADIUS: f64 = 0.025;
/// The handle's grasp point, 3 cm under the umbrella's top.
const HANDLE_BELOW_TOP: f64 = 0.03;

pub(super) fn build(task: Task, scene: &mut Scene, rng: &mut impl Rng) -> Setup {
    if task == Task::TakeLidOffSaucepan {
        let (x, y) = (uniform(rng, -0.12, 0.12), uniform(rng, -0.15, 0.15));
        scene.add_part(&Part {
            pose: Isometry3::translation(x, y, PAN_HEIGHT / 2.0),
            pieces: vec![Piece::cylinder(PAN_RADIUS, PAN_HEIGHT / 2.0, [0.0; 3])],
            base: Vec::new(),
            mount: Mount::Fixed,
            friction: 0.5,
        });
        let subject = scene.add_part(&Part {
            pose: Isometry3::translation(x, y, PAN_HEIGHT + LID_HALF_THICKNESS + 5e-4),
            pieces: vec![
                Piece::cylinder(PAN_RADIUS + 0.005, LID_HALF_THICKNESS, [0.0; 3]),
                Piece::cylinder(
                    KNOB_RADIUS,
                    KNOB_HALF_HEIGHT,
                    [0.0, 0.0, LID_HALF_THICKNESS + KNOB_HALF_HEIGHT],
                ),
            ],
            base: Vec::new(),
            mount: Mount::Free { mass: 0.25 },
            friction: 0.5,
        });
        return Setup::new(scene, subject, Isometry3::translation(x, y, PAN_HEIGHT));
    }
    let (x, y) = (uniform(rng, -0.12, 0.08), uniform(rng, -0.15, 0.15));
    let (inner, wall, h) = (STAND_INNER_HALF, STAND_WALL_HALF, STAND_HEIGHT / 2.0);
    let (side, along) = (inner + wall, inner + 2.0 * wall);
    scene.add_part(&Part {
        pose: Isometry3::translation(x, y, 0.0),
        pieces: vec![
            Piece::cuboid([along, wall, h], [0.0, side, h]),
            Piece::cuboid([along, wall, h], [0.0, -side, h]),
            Piece::cuboid([wall, inner, h], [side, 0.0, h]),
            Piece::cuboid([wall, inner, h], [-side, 0.0, h]),
        ],
        base: Vec::new(),
        mount: Mount::Fixed,
        friction: 0.5,
    });
    let canopy_half = 0.06;
    let subject = scene.add_part(&Part {
        pose: Isometry3::translation(x, y, UMBRELLA_HALF_HEIGHT + 5e-4),
        pieces: vec![
            Piece::cylinder(SHAFT_RADIUS, UMBRELLA_HALF_HEIGHT, [0.0; 3]),
            Piece::cylinder(
                CANOPY_RADIUS,
                canopy_half,
                [0.0, 0.0, 0.06 + canopy_half - UMBRELLA_HALF_HEIGHT],
            ),
        ],
        base: Vec::new(),
        mount: Mount::Free { mass: 0.35 },
        friction: 0.8,
    });
    Setup::new(scene, subject, Isometry3::translation(x, y, STAND_HEIGHT))
}

pub(super) fn poses(
    task: Task,
    scene: &Scene,
    setup: &Setup,
    down: &UnitQuaternion<f64>,
) -> Vec<[f64; 6]> {
    let grip = if task == Task::TakeLidOffSaucepan {
        [0.0, 0.0, LID_HALF_THICKNESS + KNOB_HALF_HEIGHT]
    } else {
        [0.0, 0.0, UMBRELLA_HALF_HEIGHT - HANDLE_BELOW_TOP]
    };
    vec![
        pose6(scene.part_point(setup.subject, grip), down),
        pose6(
            setup.reference.translation.vector,
            &UnitQuaternion::identity(),
        ),
    ]
}

pub(super) fn solved(task: Task, scene: &Scene, setup: &Setup) -> bool {
    let z = scene.part_pose(setup.subject).translation.vector.z;
    let lifted = z - setup.start.translation.vector.z;
    match task {
        Task::TakeLidOffSaucepan => lifted >= LID_LIFT,
        // The umbrella's foot above the stand's rim, and 1 cm more.
        _ => z - UMBRELLA_HALF_HEIGHT >= STAND_HEIGHT + 0.01,
    }
}
