//! Pick and place: `close_jar`, `meat_off_grill`, `phone_on_base`,
//! `put_item_in_container`. The item starts on one side of the gripper's
//! start and its destination is on the other, 12 to 28 cm apart.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;

use super::{about_z, down_across, pose6, uniform, Setup};
use crate::envs::panda::scene::parts::{Mount, Part, Piece};
use crate::envs::panda::scene::Scene;
use crate::envs::rlbench::tasks::Task;

/// The jar: 6 cm across, 10 cm tall; its lid 6.6 cm across (the fingers
/// open to 8), 2.4 cm tall, 50 g, with a ribbed rim of 24 flats (a
/// prism: see [`Piece::Prism`] for why not a cylinder).
const JAR_RADIUS: f64 = 0.03;
const JAR_HEIGHT: f64 = 0.1;
const LID_RADIUS: f64 = 0.033;
const LID_HALF_HEIGHT: f64 = 0.012;
const LID_SIDES: usize = 24;

/// The grill: a 20 cm square, 8 cm tall; the chicken piece on it 7 by
/// 4 by 3 cm, 100 g, gripped across its 4 cm.
const GRILL_HALF: [f64; 3] = [0.1, 0.1, 0.04];
const MEAT_HALF: [f64; 3] = [0.035, 0.02, 0.015];

/// The phone: 14 by 6.6 by 1.8 cm (in its case), 170 g; its base a dock
/// 12 by 5 cm and 2 cm tall, narrower than the phone so the fingertips
/// pass beside it.
const PHONE_HALF: [f64; 3] = [0.07, 0.033, 0.009];
const DOCK_HALF: [f64; 3] = [0.06, 0.025, 0.01];

/// The item: a 4 cm cube of 100 g; the container an open box 12 cm
/// square inside, with 6 cm walls.
const ITEM_HALF: f64 = 0.02;
const BOX_INNER_HALF: f64 = 0.06;
const BOX_WALL_HALF: f64 = 0.005;
const BOX_HEIGHT: f64 = 0.06;

/// Rests sit 0.5 mm above what they rest on, so nothing starts in contact.
const GAP: f64 = 5e-4;

fn fixture(at: Isometry3<f64>, pieces: Vec<Piece>) -> Part {
    Part {
        pose: at,
        pieces,
        base: Vec::new(),
        mount: Mount::Fixed,
        friction: 0.5,
    }
}

fn item(at: Isometry3<f64>, piece: Piece, mass: f64) -> Part {
    Part {
        pose: at,
        pieces: vec![piece],
        base: Vec::new(),
        mount: Mount::Free { mass },
        friction: 0.8,
    }
}

fn at(x: f64, y: f64, z: f64, yaw: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(x, y, z), about_z(yaw))
}

pub(super) fn build(task: Task, scene: &mut Scene, rng: &mut impl Rng) -> Setup {
    let quarter = std::f64::consts::FRAC_PI_4;
    let side = if uniform(rng, 0.0, 1.0) < 0.5 {
        -1.0
    } else {
        1.0
    };
    let (x, y) = (uniform(rng, -0.12, 0.08), side * uniform(rng, 0.06, 0.14));
    let (to_x, to_y) = (uniform(rng, -0.12, 0.08), -side * uniform(rng, 0.06, 0.14));
    let (yaw, to_yaw) = (
        uniform(rng, -quarter, quarter),
        uniform(rng, -quarter, quarter),
    );
    match task {
        Task::CloseJar => {
            let h = JAR_HEIGHT / 2.0;
            scene.add_part(&fixture(
                at(to_x, to_y, h, 0.0),
                vec![Piece::cylinder(JAR_RADIUS, h, [0.0; 3])],
            ));
            let subject = scene.add_part(&item(
                at(x, y, LID_HALF_HEIGHT + GAP, 0.0),
                Piece::prism(LID_RADIUS, LID_HALF_HEIGHT, LID_SIDES, [0.0; 3]),
                0.05,
            ));
            Setup::new(scene, subject, at(to_x, to_y, JAR_HEIGHT, 0.0))
        }
        Task::MeatOffGrill => {
            // The grill where the item would be; the meat on it, off its
            // centre by up to 4 cm; the destination on the table across.
            let y = side * uniform(rng, 0.1, 0.14);
            let to_y = y - side * uniform(rng, 0.2, 0.24);
            let top = 2.0 * GRILL_HALF[2];
            scene.add_part(&fixture(
                at(x, y, GRILL_HALF[2], 0.0),
                vec![Piece::cuboid(GRILL_HALF, [0.0; 3])],
            ));
            let (dx, dy) = (uniform(rng, -0.04, 0.04), uniform(rng, -0.04, 0.04));
            let subject = scene.add_part(&item(
                at(x + dx, y + dy, top + MEAT_HALF[2] + GAP, yaw),
                Piece::cuboid(MEAT_HALF, [0.0; 3]),
                0.1,
            ));
            Setup::new(scene, subject, at(x + dx, to_y, 0.0, 0.0))
        }
        Task::PhoneOnBase => {
            let h = DOCK_HALF[2];
            scene.add_part(&fixture(
                at(to_x, to_y, h, to_yaw),
                vec![Piece::cuboid(DOCK_HALF, [0.0; 3])],
            ));
            let subject = scene.add_part(&item(
                at(x, y, PHONE_HALF[2] + GAP, yaw),
                Piece::cuboid(PHONE_HALF, [0.0; 3]),
                0.17,
            ));
            Setup::new(scene, subject, at(to_x, to_y, 2.0 * h, to_yaw))
        }
        _ => {
            let (inner, wall, h) = (BOX_INNER_HALF, BOX_WALL_HALF, BOX_HEIGHT / 2.0);
            let (side_at, along) = (inner + wall, inner + 2.0 * wall);
            scene.add_part(&fixture(
                at(to_x, to_y, 0.0, 0.0),
                vec![
                    Piece::cuboid([along, wall, h], [0.0, side_at, h]),
                    Piece::cuboid([along, wall, h], [0.0, -side_at, h]),
                    Piece::cuboid([wall, inner, h], [side_at, 0.0, h]),
                    Piece::cuboid([wall, inner, h], [-side_at, 0.0, h]),
                ],
            ));
            let subject = scene.add_part(&item(
                at(x, y, ITEM_HALF + GAP, yaw),
                Piece::cuboid([ITEM_HALF; 3], [0.0; 3]),
                0.1,
            ));
            Setup::new(scene, subject, at(to_x, to_y, 0.0, 0.0))
        }
    }
}

/// The yaw of a body's x axis in the world.
fn yaw_of(r: &UnitQuaternion<f64>) -> f64 {
    let x = r * Vector3::x();
    x.y.atan2(x.x)
}

pub(super) fn poses(
    task: Task,
    scene: &Scene,
    setup: &Setup,
    down: &UnitQuaternion<f64>,
) -> Vec<[f64; 6]> {
    let subject = scene.part_pose(setup.subject);
    let grasp = down_across(down, yaw_of(&subject.rotation));
    let to = &setup.reference;
    let place = if task == Task::PhoneOnBase {
        down_across(down, yaw_of(&to.rotation))
    } else {
        *down
    };
    vec![
        pose6(subject.translation.vector, &grasp),
        pose6(to.translation.vector, &place),
    ]
}

pub(super) fn solved(task: Task, scene: &Scene, setup: &Setup) -> bool {
    let subject = scene.part_pose(setup.subject);
    // The subject's centre in the destination's frame.
    let p = setup
        .reference
        .inverse_transform_point(&subject.translation.vector.into())
        .coords;
    let upright = (subject.rotation * Vector3::z()).z > 0.97;
    match task {
        Task::CloseJar => {
            p.xy().norm() <= 0.012 && (p.z - LID_HALF_HEIGHT).abs() <= 0.008 && upright
        }
        Task::MeatOffGrill => p.xy().norm() <= 0.04 && p.z <= 0.04,
        Task::PhoneOnBase => {
            let across = (yaw_of(&subject.rotation) - yaw_of(&setup.reference.rotation))
                .sin()
                .abs();
            p.xy().norm() <= 0.015 && (p.z - PHONE_HALF[2]).abs() <= 0.008 && across <= 0.15
        }
        _ => {
            let inside = BOX_INNER_HALF - ITEM_HALF + 0.005;
            p.x.abs() <= inside && p.y.abs() <= inside && p.z <= BOX_HEIGHT - 0.01
        }
    }
}
