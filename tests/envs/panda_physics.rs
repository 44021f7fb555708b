//! Physics checks of the rapier Panda scene.

use lingo::envs::panda::env::{ControlMode, EnvError, PandaEnv, RewardType};
use lingo::envs::panda::ik::{self, IkSettings};
use lingo::envs::panda::kinematics::grasp_pose;
use lingo::envs::panda::model::PandaModel;
use lingo::envs::panda::scene::{Fingers, ObjectSpec, Scene, Shape, Table, SUBSTEPS};
use lingo::envs::panda::task::Task;
use nalgebra::Vector3;

#[path = "../common/noise.rs"]
mod noise;
use noise::Noise;

const TABLE: Table = Table {
    length: 1.1,
    centre_x: -0.3,
};

fn cube(x: f64, y: f64) -> ObjectSpec {
    ObjectSpec {
        shape: Shape::Cube(0.04),
        mass: 1.0,
        friction: 0.5,
        position: Vector3::new(x, y, 0.02),
    }
}

#[test]
fn the_arm_holds_the_neutral_pose_and_a_cube_stays_put() {
    let m = PandaModel::bundled();
    let mut s = Scene::new(&m.neutral, Fingers::Moving(0.0), TABLE, &[cube(0.1, 0.1)]);
    let start = s.grasp_point().0;
    let expected = grasp_pose(m, &m.neutral).translation.vector;
    assert!(
        (start - expected).norm() < 1e-4,
        "start {start} vs FK {expected}"
    );
    let cube0 = s.object(0).0;
    let mut worst_arm: f64 = 0.0;
    let mut worst_cube: f64 = 0.0;
    for _ in 0..(5 * 500) {
        s.step_physics();
        worst_arm = worst_arm.max((s.grasp_point().0 - start).norm());
        worst_cube = worst_cube.max((s.object(0).0 - cube0).norm());
    }
    let q = s.joint_angles();
    let dq: f64 = q
        .iter()
        .zip(m.neutral.iter())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!("arm drift {worst_arm:.5} m, cube drift {worst_cube:.5} m, joint error {dq:.5} rad");
    assert!(worst_arm < 1e-3, "arm drifted {worst_arm}");
    assert!(worst_cube < 1e-3, "cube drifted {worst_cube}");
}

#[test]
fn ik_tracks_a_square_in_physics() {
    let m = PandaModel::bundled();
    let mut s = Scene::new(&m.neutral, Fingers::Moving(0.0), TABLE, &[]);
    let start = s.grasp_point().0;
    let settings = IkSettings::default();
    let mut worst: f64 = 0.0;
    for side in 0..4 {
        for k in 1..=10 {
            let t = k as f64 / 10.0 * 0.1;
            let offset = match side {
                0 => Vector3::new(t, 0.0, 0.0),
                1 => Vector3::new(0.1, t, 0.0),
                2 => Vector3::new(0.1 - t, 0.1, 0.0),
                _ => Vector3::new(0.0, 0.1 - t, 0.0),
            };
            let target = start + offset;
            let q = ik::solve(
                m,
                &s.joint_angles(),
                &ik::down_pose(m, target),
                0.04,
                &settings,
            )
            .unwrap();
            s.set_arm_targets(&q);
            for _ in 0..SUBSTEPS {
                s.step_physics();
            }
            for _ in 0..(2 * SUBSTEPS) {
                s.step_physics();
            }
            worst = worst.max((s.grasp_point().0 - target).norm());
        }
    }
    eprintln!("worst tracking error {worst:.5} m");
    assert!(worst < 5e-3, "worst tracking error {worst}");
}

/// Drive the grasp point to `target` over `steps` control steps.
fn move_to(s: &mut Scene, target: Vector3<f64>, steps: usize) {
    let m = PandaModel::bundled();
    for _ in 0..steps {
        let p = s.grasp_point().0;
        let d = target - p;
        let step = if d.norm() > 0.05 {
            d / d.norm() * 0.05
        } else {
            d
        };
        let q = ik::solve(
            m,
            &s.joint_angles(),
            &ik::down_pose(m, p + step),
            0.04,
            &IkSettings::default(),
        )
        .unwrap();
        s.set_arm_targets(&q);
        for _ in 0..SUBSTEPS {
            s.step_physics();
        }
    }
}

fn wait(s: &mut Scene, seconds: f64) {
    for _ in 0..(seconds * 500.0) as usize {
        s.step_physics();
    }
}

#[test]
fn a_grasped_cube_stays_in_hand_while_lifted() {
    let m = PandaModel::bundled();
    let mut s = Scene::new(&m.neutral, Fingers::Moving(0.08), TABLE, &[cube(0.05, 0.0)]);
    let c = s.object(0).0;
    move_to(&mut s, c + Vector3::new(0.0, 0.0, 0.08), 10);
    move_to(&mut s, c, 10);
    s.set_finger_target(0.0);
    wait(&mut s, 0.5);
    let width = s.finger_width();
    assert!(
        (width - 0.04).abs() < 3e-3,
        "fingers closed on the 4 cm cube: {width}"
    );
    let offset0 = s.object(0).0 - s.grasp_point().0;
    move_to(&mut s, c + Vector3::new(0.0, 0.0, 0.2), 10);
    let lifted = s.object(0).0;
    assert!(lifted.z > 0.2, "the cube went up: {:?}", lifted.as_slice());
    let mut worst: f64 = 0.0;
    for _ in 0..(4 * 25) {
        wait(&mut s, 0.04);
        let offset = s.object(0).0 - s.grasp_point().0;
        worst = worst.max((offset - offset0).norm());
    }
    eprintln!("slip {worst:.5} m");
    assert!(worst < 0.01, "slipped {worst}");
}

#[test]
fn the_puck_slides_and_the_cube_does_not() {
    let m = PandaModel::bundled();
    let puck = ObjectSpec {
        shape: Shape::Cylinder(0.03, 0.02),
        mass: 1.0,
        friction: 0.04,
        position: Vector3::new(0.0, 0.0, 0.01),
    };
    let speed_after_push = |table: Table, o: ObjectSpec| {
        let mut s = Scene::new(&m.neutral, Fingers::Blocked, table, &[o]);
        wait(&mut s, 0.1);
        s.push_object(0, Vector3::new(0.5, 0.0, 0.0));
        wait(&mut s, 0.5);
        s.object(0).2.norm()
    };
    let puck_v = speed_after_push(
        Table {
            length: 1.4,
            centre_x: -0.1,
        },
        puck,
    );
    let cube_v = speed_after_push(TABLE, cube(0.0, 0.0));
    eprintln!("0.5 s after a 0.5 m/s push: puck {puck_v:.3} m/s, cube {cube_v:.3} m/s");
    assert!(puck_v > 0.35, "the puck keeps sliding: {puck_v}");
    assert!(cube_v < 0.01, "the cube stops: {cube_v}");
}

#[test]
fn pressing_the_hand_into_the_object_and_the_table_never_diverges() {
    // Every other step heads for the object at full speed and presses
    // down; the steps between are random. With a point-mass hand (no
    // rotational inertia on joint 7) this stream blew the wrist up, first
    // in episode 186.
    let mut env = PandaEnv::new(
        Task::PickAndPlace,
        RewardType::Sparse,
        ControlMode::EndEffector,
    );
    let mut noise = Noise(12345);
    for episode in 0..220u64 {
        let (mut obs, _) = env.reset(Some(episode));
        for t in 0..50 {
            let mut a: Vec<f64> = (0..env.action_dim()).map(|_| noise.next()).collect();
            if t % 2 == 0 {
                let g = &obs.observation[0..3];
                a[0] = ((obs.achieved_goal[0] - g[0]) * 20.0).clamp(-1.0, 1.0);
                a[1] = ((obs.achieved_goal[1] - g[1]) * 20.0).clamp(-1.0, 1.0);
                a[2] = -1.0;
            }
            match env.step(&a) {
                Ok(step) if step.terminated || step.truncated => break,
                Ok(step) => obs = step.obs,
                Err(EnvError::Diverged(k)) => panic!("episode {episode} diverged at step {k}"),
                Err(e) => panic!("episode {episode}: {e}"),
            }
        }
    }
}
