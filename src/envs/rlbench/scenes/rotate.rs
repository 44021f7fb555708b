//! Complex gripper rotations: `open_drawer`, `close_drawer`,
//! `take_usb_out_of_computer`, `unplug_charger`.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;

use super::{about_z, down_across, pose6, uniform, Setup};
use crate::envs::panda::scene::parts::{Mount, Part, Piece};
use crate::envs::panda::scene::Scene;
use crate::envs::rlbench::tasks::Task;

/// The drawer: a 20 cm × 10 cm front on 20 cm of travel, its handle bar
/// 10 cm wide standing 4.5 cm out, at 22 cm above the table (the hand,
/// turned to grip a horizontal bar, spans 20 cm vertically). Its slide's
/// friction is 10 N·s/m: pulled at 0.25 m/s it resists with 2.5 N.
const HANDLE_HEIGHT: f64 = 0.22;
const HANDLE_OUT: f64 = 0.045;
const DRAWER_TRAVEL: f64 = 0.2;
const DRAWER_OPEN: f64 = 0.15;
const DRAWER_START_OPEN: f64 = 0.18;
const DRAWER_CLOSED: f64 = 0.02;

/// The computer: 12 × 18 × 5 cm, its port in the face toward the robot
/// at half its height. The stick: 5 × 1.8 × 0.8 cm, 1.5 cm of it in the
/// port, held by a detent of 200 N/m (4 N to pull it 2 cm); it comes out
/// at 2 cm, and is gripped across its width 2 cm out from the face.
const COMPUTER_HALF: [f64; 3] = [0.06, 0.09, 0.025];
const STICK_HALF: [f64; 3] = [0.025, 0.009, 0.004];
const STICK_IN: f64 = 0.015;
const STICK_GRIP_OUT: f64 = 0.02;

/// The wall socket: a 14 cm tall panel, its top under the hand that grips
/// the charger (the hand is 5 cm deep, the charger's centre 2.5 cm out
/// from the wall). The charger: 5 cm deep, 5 cm wide and 6 cm tall,
/// 120 g, its prongs 1.5 cm into the socket at 10 cm up, held by 300 N/m
/// (6 N to pull it 2 cm); it comes out at 2 cm and is gripped across its
/// width from above, 1 cm over its centre.
const WALL_HALF: [f64; 3] = [0.01, 0.12, 0.07];
const CHARGER_HALF: [f64; 3] = [0.025, 0.025, 0.03];
const SOCKET_HEIGHT: f64 = 0.1;
const CHARGER_GRIP_ABOVE: f64 = 0.01;

/// A plug (stick or charger) leaves its socket at this much travel.
const PLUG_TRAVEL: f64 = 0.02;
/// The reference pose is the grip's this far out from where it started.
const PULLED_OUT: f64 = 0.06;
/// Solved once out and this far (m) from where it started: clear of the
/// port (the stick), or on the table (the charger, whose centre then is
/// at its half height).
const STICK_CLEAR: f64 = 0.04;
const ON_TABLE: f64 = CHARGER_HALF[2] + 0.01;

/// The orientation of a gripper pointing along +x with its fingers
/// closing vertically: the grasp of a horizontal bar facing the robot.
/// The hand's axes in the world: x along -y, y (the fingers') along -z,
/// z (the approach) along +x; Euler angles (-π/2, 0, -π/2). Of the two
/// such grasps this one leaves the last joint mid-range (about -0.3 rad);
/// the other needs it beyond its limit of 2.9 rad.
fn facing_forward() -> UnitQuaternion<f64> {
    let r = Matrix3::from_columns(&[-Vector3::y(), -Vector3::z(), Vector3::x()]);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r))
}

fn drawer(front: Vector3<f64>, start: f64) -> Part {
    let panel_half = [0.01, 0.1, 0.05];
    Part {
        // The drawer's frame sits in its front panel at the handle's
        // height; the cabinet is behind it, 2 mm back so that the closed
        // drawer does not rub on it.
        pose: Isometry3::translation(front.x - 0.012, front.y, HANDLE_HEIGHT),
        pieces: vec![
            Piece::cuboid(panel_half, [0.0; 3]),
            Piece::cuboid([0.008, 0.05, 0.008], [-HANDLE_OUT, 0.0, 0.0]),
            Piece::cuboid([0.0175, 0.006, 0.006], [-0.0275, 0.044, 0.0]),
            Piece::cuboid([0.0175, 0.006, 0.006], [-0.0275, -0.044, 0.0]),
        ],
        base: vec![Piece::cuboid(
            [0.15, 0.12, HANDLE_HEIGHT / 2.0 + 0.05],
            [0.162, 0.0, 0.05 - HANDLE_HEIGHT / 2.0],
        )],
        mount: Mount::Slider {
            mass: 1.0,
            axis: -Vector3::x(),
            travel: [0.0, DRAWER_TRAVEL],
            start,
            stiffness: 0.0,
            rest: 0.0,
            damping: 10.0,
        },
        friction: 0.5,
    }
}

/// A plug in a socket: a fixed box `socket` of half-extents `half`
/// (the computer, the wall panel), the plug's body of half-extents `body`
/// with its centre `out` beyond the box's -x face at `height` above the
/// box's centre, prongs `prong` long into the box (none for the stick),
/// sliding out along -x. The box is the slider's base, so the plug does
/// not touch it until it is out.
fn plug(
    socket: &Isometry3<f64>,
    half: [f64; 3],
    height: f64,
    body: [f64; 3],
    out: f64,
    prong: f64,
) -> Part {
    let mut pieces = vec![Piece::cuboid(body, [0.0; 3])];
    for y in [-0.006, 0.006] {
        if prong > 0.0 {
            pieces.push(Piece::cuboid(
                [prong / 2.0, 0.002, 0.004],
                [body[0] + prong / 2.0, y, 0.0],
            ));
        }
    }
    let charger = prong > 0.0;
    Part {
        pose: socket * Translation3::new(-half[0] - out, 0.0, height),
        pieces,
        base: vec![Piece::cuboid(half, [half[0] + out, 0.0, -height])],
        mount: Mount::Slider {
            mass: if charger { 0.12 } else { 0.01 },
            axis: -Vector3::x(),
            travel: [0.0, PLUG_TRAVEL],
            start: 0.0,
            stiffness: if charger { 300.0 } else { 200.0 },
            rest: 0.0,
            damping: 5.0,
        },
        friction: 0.8,
    }
}

pub(super) fn build(task: Task, scene: &mut Scene, rng: &mut impl Rng) -> Setup {
    match task {
        Task::OpenDrawer | Task::CloseDrawer => {
            // To one side of the gripper's start (between the fingers,
            // 20 cm up, at x = 0.04): the open drawer would enclose it.
            let side = if uniform(rng, 0.0, 1.0) < 0.5 {
                -1.0
            } else {
                1.0
            };
            let front = Vector3::new(
                uniform(rng, 0.15, 0.22),
                side * uniform(rng, 0.16, 0.22),
                0.0,
            );
            let start = if task == Task::OpenDrawer {
                0.0
            } else {
                DRAWER_START_OPEN
            };
            let part = drawer(front, start);
            let closed = part.pose * Isometry3::translation(-HANDLE_OUT, 0.0, 0.0);
            let subject = scene.add_part(&part);
            Setup::new(scene, subject, closed)
        }
        Task::TakeUsbOutOfComputer => {
            let (x, y) = (uniform(rng, 0.08, 0.16), uniform(rng, -0.12, 0.12));
            let yaw = uniform(
                rng,
                -std::f64::consts::FRAC_PI_4,
                std::f64::consts::FRAC_PI_4,
            );
            let computer =
                Isometry3::from_parts(Translation3::new(x, y, COMPUTER_HALF[2]), about_z(yaw));
            let stick = plug(
                &computer,
                COMPUTER_HALF,
                0.0,
                STICK_HALF,
                STICK_HALF[0] - STICK_IN,
                0.0,
            );
            let subject = scene.add_part(&stick);
            let grip = COMPUTER_HALF[0] + STICK_GRIP_OUT;
            Setup::new(
                scene,
                subject,
                computer * Translation3::new(-grip - PULLED_OUT, 0.0, 0.0),
            )
        }
        _ => {
            let (x, y) = (uniform(rng, 0.12, 0.2), uniform(rng, -0.12, 0.12));
            let yaw = uniform(
                rng,
                -std::f64::consts::FRAC_PI_6,
                std::f64::consts::FRAC_PI_6,
            );
            let wall = Isometry3::from_parts(Translation3::new(x, y, WALL_HALF[2]), about_z(yaw));
            let height = SOCKET_HEIGHT - WALL_HALF[2];
            let charger = plug(
                &wall,
                WALL_HALF,
                height,
                CHARGER_HALF,
                CHARGER_HALF[0] + 5e-4,
                STICK_IN,
            );
            let subject = scene.add_part(&charger);
            let grip = WALL_HALF[0] + CHARGER_HALF[0] + 5e-4;
            Setup::new(
                scene,
                subject,
                wall * Translation3::new(-grip - PULLED_OUT, 0.0, height + CHARGER_GRIP_ABOVE),
            )
        }
    }
}

pub(super) fn poses(
    task: Task,
    scene: &Scene,
    setup: &Setup,
    down: &UnitQuaternion<f64>,
) -> Vec<[f64; 6]> {
    match task {
        Task::OpenDrawer | Task::CloseDrawer => {
            let handle = pose6(
                scene.part_point(setup.subject, [-HANDLE_OUT, 0.0, 0.0]),
                &facing_forward(),
            );
            if task == Task::OpenDrawer {
                vec![handle]
            } else {
                vec![
                    handle,
                    pose6(setup.reference.translation.vector, &facing_forward()),
                ]
            }
        }
        _ => {
            // The grip across the plug's width, from above; the reference
            // pose keeps the socket's yaw (the plug's own may have turned
            // once it is out).
            let grip = if task == Task::TakeUsbOutOfComputer {
                [STICK_HALF[0] - STICK_IN - STICK_GRIP_OUT, 0.0, 0.0]
            } else {
                [0.0, 0.0, CHARGER_GRIP_ABOVE]
            };
            let plug = scene.part_pose(setup.subject);
            let x = plug.rotation * Vector3::x();
            let out = setup.reference.rotation * Vector3::x();
            vec![
                pose6(
                    scene.part_point(setup.subject, grip),
                    &down_across(down, x.y.atan2(x.x)),
                ),
                pose6(
                    setup.reference.translation.vector,
                    &down_across(down, out.y.atan2(out.x)),
                ),
            ]
        }
    }
}

pub(super) fn update(task: Task, scene: &mut Scene, setup: &Setup) {
    if matches!(task, Task::TakeUsbOutOfComputer | Task::UnplugCharger)
        && scene.is_attached(setup.subject)
        && scene.slider_position(setup.subject) >= PLUG_TRAVEL - 1e-3
    {
        scene.detach(setup.subject);
    }
}

pub(super) fn solved(task: Task, scene: &Scene, setup: &Setup) -> bool {
    let at = scene.part_pose(setup.subject).translation.vector;
    match task {
        Task::OpenDrawer => scene.slider_position(setup.subject) >= DRAWER_OPEN,
        Task::CloseDrawer => scene.slider_position(setup.subject) <= DRAWER_CLOSED,
        Task::TakeUsbOutOfComputer => {
            !scene.is_attached(setup.subject)
                && (at - setup.start.translation.vector).norm() >= STICK_CLEAR
        }
        _ => !scene.is_attached(setup.subject) && at.z <= ON_TABLE,
    }
}
