//! The Gymnasium-like Panda envs: layouts, seeding, rewards, errors.

use lingo::envs::panda::env::{ControlMode, EnvError, PandaEnv, RewardType, Start};
use lingo::envs::panda::model::PandaModel;
use lingo::envs::panda::task::{Task, TASKS};

#[test]
fn observations_match_the_reference_layout() {
    // (task, observation, achieved/desired goal, action) as panda_gym v3.
    for (task, obs, goal, act) in [
        (Task::Reach, 6, 3, 3),
        (Task::Push, 18, 3, 3),
        (Task::Slide, 18, 3, 3),
        (Task::PickAndPlace, 19, 3, 4),
        (Task::Stack, 31, 6, 4),
    ] {
        let mut e = PandaEnv::new(task, RewardType::Sparse, ControlMode::EndEffector);
        let (o, _) = e.reset(Some(1));
        assert_eq!(o.observation.len(), obs, "{task:?}");
        assert_eq!(e.observation_dim(), obs);
        assert_eq!(o.achieved_goal.len(), goal);
        assert_eq!(o.desired_goal.len(), goal);
        assert_eq!(e.action_dim(), act);
        // The grasp point starts at panda_gym's neutral position.
        assert!(
            (o.observation[0] - 0.0384).abs() < 2e-3 && o.observation[2] > 0.19,
            "{:?}",
            &o.observation[..3]
        );
    }
}

#[test]
fn seeded_resets_are_reproducible_bit_for_bit() {
    for task in TASKS {
        let run = || {
            let mut e = PandaEnv::new(task, RewardType::Dense, ControlMode::EndEffector);
            let (o, _) = e.reset(Some(42));
            let mut all = o.observation.clone();
            all.extend(&o.desired_goal);
            // Down and sideways: contacts with the table and the objects,
            // whose order must not depend on hashing.
            let mut a = vec![0.3; e.action_dim()];
            a[2] = -1.0;
            for _ in 0..25 {
                let Ok(s) = e.step(&a) else { break };
                all.extend(&s.obs.observation);
                all.push(s.reward);
            }
            all.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        };
        assert_eq!(run(), run(), "{task:?}");
    }
    let mut e = PandaEnv::new(Task::Push, RewardType::Sparse, ControlMode::EndEffector);
    let a = e.reset(Some(1)).0.desired_goal;
    let b = e.reset(Some(2)).0.desired_goal;
    assert_ne!(a, b, "different seeds, different goals");
}

#[test]
fn a_given_start_replays_a_seeded_episode_bit_for_bit() {
    // What the fidelity scripts rely on: the start state a seed gives,
    // handed back through `reset_to`, is the same episode.
    for task in TASKS {
        let mut e = PandaEnv::new(task, RewardType::Sparse, ControlMode::EndEffector);
        let (o, _) = e.reset(Some(7));
        let at = if task.gripper_free() { 7 } else { 6 };
        let start = Start {
            joints: PandaModel::bundled().neutral,
            finger_width: 0.0,
            objects: (0..task.num_objects())
                .map(|i| std::array::from_fn(|k| o.observation[at + 12 * i + k]))
                .collect(),
            desired_goal: o.desired_goal.clone(),
        };
        let run = |e: &mut PandaEnv, first: Vec<f64>| {
            let mut all = first;
            let mut a = vec![0.4; e.action_dim()];
            a[2] = -0.8;
            for _ in 0..15 {
                let Ok(s) = e.step(&a) else { break };
                all.extend(&s.obs.observation);
            }
            all.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        };
        let seeded = run(&mut e, o.observation.clone());
        let given = e.reset_to(&start).unwrap().0.observation;
        assert_eq!(run(&mut e, given), seeded, "{task:?}");
    }
    let mut e = PandaEnv::new(
        Task::PickAndPlace,
        RewardType::Sparse,
        ControlMode::EndEffector,
    );
    let (o, _) = e.reset(Some(0));
    let good = Start {
        joints: e.joint_angles(),
        finger_width: 0.06,
        objects: vec![[0.0, 0.0, 0.02]],
        desired_goal: o.desired_goal,
    };
    assert!(e.reset_to(&good).is_ok());
    assert!(
        (e.observe().observation[6] - 0.06).abs() < 1e-4,
        "the fingers start open"
    );
    let mut bad = good.clone();
    bad.joints[3] = 0.5; // joint 4 must stay below -0.07 rad
    let err = e.reset_to(&bad).unwrap_err();
    assert!(
        matches!(&err, EnvError::Start(m) if m.contains("joint 4")),
        "{err}"
    );
    bad = good.clone();
    bad.objects[0][1] = f64::NAN;
    assert!(matches!(e.reset_to(&bad), Err(EnvError::Start(_))));
    bad = good.clone();
    bad.finger_width = 0.2;
    assert!(matches!(e.reset_to(&bad), Err(EnvError::Start(_))));
}

#[test]
fn goals_are_sampled_in_the_reference_ranges() {
    for seed in 0..50 {
        let mut e = PandaEnv::new(
            Task::PickAndPlace,
            RewardType::Sparse,
            ControlMode::EndEffector,
        );
        let (o, _) = e.reset(Some(seed));
        let g = &o.desired_goal;
        assert!(g[0].abs() <= 0.15 && g[1].abs() <= 0.15 && (0.02..=0.22).contains(&g[2]));
        let obj = &o.achieved_goal;
        assert!(obj[0].abs() <= 0.15 && obj[1].abs() <= 0.15 && (obj[2] - 0.02).abs() < 1e-3);
        let mut e = PandaEnv::new(Task::Slide, RewardType::Sparse, ControlMode::EndEffector);
        let g = e.reset(Some(seed)).0.desired_goal;
        assert!((0.25..=0.55).contains(&g[0]) && g[1].abs() <= 0.15);
    }
}

#[test]
fn rewards_success_and_time_limit() {
    let mut e = PandaEnv::new(Task::Reach, RewardType::Sparse, ControlMode::EndEffector);
    e.reset(Some(3));
    assert_eq!(e.compute_reward(&[0.0, 0.0, 0.0], &[0.0, 0.0, 0.04]), 0.0);
    assert_eq!(e.compute_reward(&[0.0, 0.0, 0.0], &[0.0, 0.0, 0.06]), -1.0);
    let d = PandaEnv::new(Task::Reach, RewardType::Dense, ControlMode::EndEffector);
    assert!((d.compute_reward(&[0.0, 0.0, 0.0], &[0.0, 0.3, 0.4]) + 0.5).abs() < 1e-12);
    // Standing still never reaches a far goal: truncation after 50 steps.
    let mut e = PandaEnv::new(Task::Push, RewardType::Sparse, ControlMode::EndEffector);
    e.reset(Some(0));
    let mut n = 0;
    loop {
        n += 1;
        let s = e.step(&[0.0, 0.0, 0.0]).unwrap();
        if s.truncated || s.terminated {
            assert!(s.truncated && n == 50);
            break;
        }
    }
    assert!(matches!(e.step(&[0.0; 3]), Err(EnvError::NotRunning)));
}

#[test]
fn bad_actions_are_errors_not_panics() {
    let mut e = PandaEnv::new(
        Task::PickAndPlace,
        RewardType::Sparse,
        ControlMode::EndEffector,
    );
    assert!(matches!(e.step(&[0.0; 4]), Err(EnvError::NotRunning)));
    e.reset(Some(0));
    assert!(matches!(e.step(&[0.0; 3]), Err(EnvError::Action(_))));
    assert!(matches!(
        e.step(&[f64::NAN, 0.0, 0.0, 0.0]),
        Err(EnvError::Action(_))
    ));
    // Out-of-range actions are clipped, not rejected.
    assert!(e.step(&[5.0, -5.0, 5.0, -5.0]).is_ok());
}

#[test]
fn joint_control_moves_the_joints() {
    let mut e = PandaEnv::new(Task::Reach, RewardType::Dense, ControlMode::Joints);
    let (o, _) = e.reset(Some(0));
    assert_eq!(e.action_dim(), 7);
    let s = e.step(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
    // Turning joint 1 swings the grasp point sideways.
    assert!((s.obs.observation[1] - o.observation[1]).abs() > 0.01);
}
