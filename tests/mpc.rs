//! Model-predictive control on the MuJoCo robots: reward programs become
//! named terms, the planner is deterministic per seed, and short versions
//! of two tasks per robot meet their success checks.

use lingo::envs::mujoco::{tasks, MujocoError};
use lingo::envs::Robot;
use lingo::mpc::run_programs;
use lingo::mpc::PlannerSettings;
use lingo::runtime::{Plan, RewardProgram};

#[path = "mpc/baseline.rs"]
mod baseline;

fn plans(robot: Robot, source: &str) -> Vec<Plan> {
    let schema = robot.simulation().schema();
    RewardProgram::compile(source, &schema)
        .unwrap()
        .run()
        .unwrap()
        .plans
}

/// Fewer rollouts than the defaults, so the suite stays quick. The
/// manipulator keeps its defaults: with twelve rollouts the faucet stops
/// short of fully on.
fn quick(robot: Robot) -> PlannerSettings {
    let defaults = PlannerSettings::for_robot(robot);
    match robot {
        Robot::Quadruped => defaults.with_toml("samples = 12").unwrap(),
        Robot::Manipulator => defaults,
    }
}

#[test]
fn a_plan_becomes_named_terms_on_top_of_the_defaults() {
    let q = Robot::Quadruped.simulation();
    let model = q.load().unwrap();
    let p = plans(
        Robot::Quadruped,
        r#"reset_reward();
        set_torso_targets(0.3, (), 0.0, (), [0.5, 0.0], PI, ());
        set_feet_pos_parameters("front_right", 0.1, (), ());
        execute_plan(1);
        reset_reward();
        execute_plan(1);"#,
    );
    let names = |k: usize| -> Vec<String> {
        q.reward(&model, &p[k])
            .unwrap()
            .terms()
            .iter()
            .map(|t| t.name.clone())
            .collect()
    };
    let first = names(0);
    for n in [
        "torso_height",
        "torso_roll",
        "torso_velocity_x",
        "torso_heading",
        "front_right_lift",
        "balance",
    ] {
        assert!(first.contains(&n.to_string()), "{n} missing from {first:?}");
    }
    // `()` disables: no pitch term, and the heading replaces the turning speed
    assert!(!first.contains(&"torso_pitch".to_string()));
    assert!(!first.contains(&"turning_speed".to_string()));
    // after reset_reward only the defaults are left
    let second = names(1);
    assert!(
        second.contains(&"torso_pitch".to_string())
            && second.contains(&"turning_speed".to_string())
    );
    assert!(!second
        .iter()
        .any(|n| n.contains("front_right") || n == "torso_heading"));
}

#[test]
fn the_papers_reward_layer_is_metres_without_lingos_extra_terms() {
    use lingo::envs::mujoco::RewardProfile;
    let source = r#"reset_reward();
        set_torso_targets(0.5, 0.0, 0.0, (), [0.0, 0.0], (), 0.0);
        execute_plan(1);"#;
    let p = plans(Robot::Quadruped, source);
    let lingo = Robot::Quadruped.simulation();
    let paper = Robot::Quadruped.simulation_with(RewardProfile::L2r);
    assert_eq!(paper.profile(), RewardProfile::L2r);
    let model = lingo.load().unwrap();
    let mut data = mujoco_rs::prelude::MjData::new(&model);
    lingo.reset(&model, &mut data, 0);
    let terms = |robot: &dyn lingo::envs::mujoco::MujocoRobot| {
        let r = robot.reward(&model, &p[0]).unwrap();
        let mut values = Vec::new();
        r.eval_terms(&data, &mut values);
        r.terms()
            .iter()
            .map(|t| t.name.clone())
            .zip(values)
            .collect::<std::collections::BTreeMap<_, _>>()
    };
    let (ours, theirs) = (terms(lingo), terms(paper));
    for extra in ["balance", "posture", "effort"] {
        assert!(
            ours.contains_key(extra) && !theirs.contains_key(extra),
            "{extra}"
        );
    }
    // The same terms otherwise, lengths in metres rather than decimetres:
    // the height error weighs a hundredth, the angles the same.
    let height = ours["torso_height"] / theirs["torso_height"];
    assert!((height - 100.0).abs() < 1e-6, "{height}");
    assert_eq!(ours["torso_pitch"], theirs["torso_pitch"]);

    // The manipulator's sim-to-real terms: always in lingo's layer, in the
    // paper's only when asked for.
    let m = |profile| Robot::Manipulator.simulation_with(profile);
    let model = m(RewardProfile::L2r).load().unwrap();
    let names = |profile, source: &str| -> Vec<String> {
        let p = plans(Robot::Manipulator, source);
        m(profile)
            .reward(&model, &p[0])
            .unwrap()
            .terms()
            .iter()
            .map(|t| t.name.clone())
            .collect()
    };
    let plain = r#"set_l2_distance_reward("palm", "apple"); execute_plan(2);"#;
    let asked = r#"set_l2_distance_reward("palm", "apple"); set_sim2real_regularization_reward(); execute_plan(2);"#;
    assert!(names(RewardProfile::Lingo, plain).contains(&"ee_speed".to_string()));
    assert_eq!(names(RewardProfile::L2r, plain), ["distance_palm_apple"]);
    assert!(names(RewardProfile::L2r, asked).contains(&"hand_open_close".to_string()));
    assert_eq!(
        names(RewardProfile::Lingo, plain),
        names(RewardProfile::Lingo, asked)
    );
}

#[test]
fn manipulator_terms_and_a_bad_name() {
    let m = Robot::Manipulator.simulation();
    let model = m.load().unwrap();
    let p = plans(
        Robot::Manipulator,
        r#"reset_reward();
        set_l2_distance_reward("palm", "drawer_handle");
        set_joint_fraction_reward("drawer", 1.0);
        execute_plan(2);"#,
    );
    let r = m.reward(&model, &p[0]).unwrap();
    let names: Vec<&str> = r.terms().iter().map(|t| t.name.as_str()).collect();
    for n in [
        "distance_palm_drawer_handle",
        "fraction_drawer",
        "ee_speed",
        "joint_speed",
        "object_speed",
        "hand_open_close",
    ] {
        assert!(names.contains(&n), "{n} missing from {names:?}");
    }
    // a call the schema allows but this robot does not know is an error, not a panic
    let q = Robot::Quadruped.simulation();
    let qmodel = q.load().unwrap();
    let err = q.reward(&qmodel, &p[0]).unwrap_err();
    assert!(matches!(err, MujocoError::BadCall { .. }), "{err}");
}

#[test]
fn planner_settings_reject_nonsense() {
    let s = PlannerSettings::for_robot(Robot::Quadruped);
    assert!(s.with_toml("samples = 0").is_err());
    assert!(s.with_toml("horizon = -1.0").is_err());
    assert!(
        s.with_toml("sample = 3").is_err(),
        "unknown fields are rejected"
    );
    assert!(s.with_toml("samples = [").is_err());
    assert_eq!(s.with_toml("").unwrap(), s);
}

#[test]
fn the_same_seed_gives_the_same_trajectory() {
    let p = plans(Robot::Quadruped, "reset_reward(); set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], (), 1.0); execute_plan(0.2);");
    let robot = Robot::Quadruped.simulation();
    let run = |threads: usize| {
        let s = quick(Robot::Quadruped)
            .with_toml(&format!("threads = {threads}"))
            .unwrap();
        run_programs(robot, &p, None, &s, 7, |_| {
            std::ops::ControlFlow::Continue(())
        })
        .unwrap()
        .0
        .to_csv()
    };
    let one = run(1);
    assert_eq!(one, run(1));
    assert_eq!(one, run(2), "the thread count does not change the result");
}

fn solves(robot: Robot, task: &str, source: &str) {
    let t = tasks::task(task).unwrap();
    let r = robot.simulation();
    let (traj, stats) = run_programs(r, &plans(robot, source), None, &quick(robot), 1, |_| {
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    let v = t.check(&traj).unwrap();
    eprintln!(
        "{task}: {} ({:.1} s simulated, real-time factor {:.2})",
        v.measured,
        stats.simulated,
        stats.real_time_factor()
    );
    assert!(v.success, "{task}: {}", v.measured);
}

#[test]
fn quadruped_faces_west_and_spins() {
    solves(
        Robot::Quadruped,
        "face-sunset",
        "reset_reward(); set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], PI, ()); execute_plan(2.5);",
    );
    solves(
        Robot::Quadruped,
        "spin-fast",
        "reset_reward(); set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], (), 4.0); execute_plan(2);",
    );
}

#[test]
fn manipulator_touches_the_apple_and_turns_the_faucet() {
    solves(
        Robot::Manipulator,
        "touch-apple",
        r#"reset_reward(); set_l2_distance_reward("palm", "apple"); execute_plan(2);"#,
    );
    solves(
        Robot::Manipulator,
        "turn-on-faucet",
        r#"reset_reward(); set_l2_distance_reward("palm", "faucet_handle"); execute_plan(1.5);
        set_l2_distance_reward("palm", "faucet_handle"); set_joint_fraction_reward("faucet", 1.0); execute_plan(3);"#,
    );
}

#[test]
fn every_task_has_a_single_plan_program_in_the_papers_style() {
    use lingo::envs::mujoco::RewardProfile;
    for t in tasks::all() {
        let plans = t.bundled_plans(RewardProfile::L2r).unwrap();
        assert_eq!(plans.len(), 1, "{}", t.name);
        let (path, _) = t.bundled(RewardProfile::L2r);
        assert!(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join(&path)
                .is_file(),
            "{path}"
        );
    }
}

#[test]
fn every_task_has_a_checked_example_program() {
    assert_eq!(tasks::all().count(), 17);
    for t in tasks::all() {
        let path = format!(
            "{}/examples/rewards/{}",
            env!("CARGO_MANIFEST_DIR"),
            t.example
        );
        let src = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let spec = RewardProgram::compile(&src, &t.robot.simulation().schema())
            .unwrap_or_else(|e| panic!("{path}: {e}"))
            .run()
            .unwrap();
        assert!(!spec.plans.is_empty(), "{path} plans nothing");
    }
}

#[test]
fn frames_of_a_run_come_from_the_robot_camera() {
    use lingo::mpc::video::{self, VideoSettings};
    let p = plans(Robot::Quadruped, "reset_reward(); set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], (), 1.0); execute_plan(0.2);");
    let robot = Robot::Quadruped.simulation();
    let (traj, _) = run_programs(robot, &p, None, &quick(Robot::Quadruped), 0, |_| {
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    let picks = video::evenly_spaced(&traj, 3);
    let last = traj.rows.len() - 1;
    assert!(
        picks.len() == 3 && picks[0] == 0 && picks[2] == last,
        "{picks:?}"
    );
    assert_eq!(video::at_rate(&traj, 25.0).len(), 5, "0.2 s at 25 fps");

    let size = VideoSettings {
        width: 160,
        height: 120,
    };
    let frames = video::render(robot, &traj, &picks, size).unwrap();
    assert_eq!(frames.pixels.len(), 3);
    for f in &frames.pixels {
        assert_eq!(f.len(), 160 * 120 * 3);
        // The tracked torso and legs (dark grey) stand out from the light
        // floor in the middle of the picture.
        let dark = f
            .chunks_exact(3)
            .enumerate()
            .filter(|(i, _)| (40..80).contains(&(i / 160)) && (40..120).contains(&(i % 160)))
            .filter(|(_, px)| px.iter().all(|&c| c < 110))
            .count();
        assert!(dark > 100, "only {dark} robot-coloured pixels mid-frame");
    }

    let dir = std::env::temp_dir().join(format!("lingo-video-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let sheet = dir.join("sheet.png");
    video::write_contact_sheet(&frames, 2, &sheet).unwrap();
    let written = image::open(&sheet).unwrap();
    // Two frames to a row, each with a 24-pixel strip for its time.
    let rows = frames.pixels.len().div_ceil(2) as u32;
    assert_eq!(
        (written.width(), written.height()),
        (320, rows * (120 + 24))
    );
    // The strip under the first frame holds its time in black text.
    let rgb = written.to_rgb8();
    let inked = (120..144)
        .flat_map(|y| (0..160).map(move |x| (x, y)))
        .filter(|&(x, y)| rgb.get_pixel(x, y).0 == [0, 0, 0])
        .count();
    assert!(inked > 40, "only {inked} text pixels under the first frame");
    std::fs::remove_dir_all(&dir).ok();

    let too_big = VideoSettings {
        width: 4000,
        height: 3000,
    };
    let err = video::render(robot, &traj, &picks, too_big).unwrap_err();
    assert!(err.to_string().contains("offscreen buffer"), "{err}");
}

#[test]
fn the_planner_can_move_every_actuator_of_both_robots() {
    for kind in [Robot::Quadruped, Robot::Manipulator] {
        let model = kind.simulation().load().unwrap();
        for [lo, hi] in model.actuator_ctrlrange() {
            assert!(hi > lo, "{kind:?}: an actuator without a control range");
        }
    }
}

#[test]
fn an_actuator_without_a_control_range_is_refused_by_name() {
    let model = mujoco_rs::prelude::MjModel::from_xml_string(
        r#"<mujoco><worldbody><body><joint name="j"/><geom size="0.1"/></body></worldbody>
           <actuator><position name="loose" joint="j"/></actuator></mujoco>"#,
    )
    .unwrap();
    let err = lingo::mpc::sampling::PredictiveSampling::new(
        &model,
        PlannerSettings::for_robot(Robot::Quadruped),
        &[0.0],
        0,
    )
    .err()
    .expect("refused");
    assert!(err.to_string().contains("`loose`"), "{err}");
}

/// A one-row trajectory with these metrics.
fn trajectory(metrics: &[(&str, f64)]) -> lingo::envs::mujoco::Trajectory {
    lingo::envs::mujoco::Trajectory {
        metric_names: metrics.iter().map(|(n, _)| n.to_string()).collect(),
        term_names: vec![],
        rows: vec![lingo::envs::mujoco::Row {
            time: 0.0,
            plan: 0,
            metrics: metrics.iter().map(|(_, v)| *v).collect(),
            terms: vec![],
            qpos: vec![],
        }],
    }
}

/// A trajectory of one metric sampled every 20 ms, `value(t)`.
fn series(name: &str, seconds: f64, value: impl Fn(f64) -> f64) -> lingo::envs::mujoco::Trajectory {
    let n = (seconds / 0.02).round() as usize;
    lingo::envs::mujoco::Trajectory {
        metric_names: vec![name.to_string()],
        term_names: vec![],
        rows: (1..=n)
            .map(|k| {
                let time = k as f64 * 0.02;
                lingo::envs::mujoco::Row {
                    time,
                    plan: 0,
                    metrics: vec![value(time)],
                    terms: vec![],
                    qpos: vec![],
                }
            })
            .collect(),
    }
}

#[test]
fn lifting_the_paw_higher_is_judged_against_the_previous_turn() {
    use lingo::envs::mujoco::RewardProfile;
    let task = tasks::task("lift-paw-higher").unwrap();
    assert_eq!(task.after, Some("lift-front-right-paw"));
    // The previous turn is the bundled lift-front-right-paw: 4 s of plans,
    // played first; the program under test follows.
    let previous = task.previous_plans(RewardProfile::Lingo).unwrap();
    let before: f64 = previous.iter().map(|p| p.duration).sum();
    assert_eq!(before, 4.0);
    let higher = series("front_right_foot_height", before + 4.0, |t| {
        if t <= before {
            0.10
        } else {
            0.15
        }
    });
    assert!(task.check(&higher).unwrap().success);
    // As high as before is not higher, however high that is.
    let same = series("front_right_foot_height", before + 4.0, |_| 0.2);
    let v = task.check(&same).unwrap();
    assert!(!v.success, "{}", v.measured);
    assert!(
        v.measured
            .contains("0.200 m at the end of the previous turn"),
        "{}",
        v.measured
    );
    // Other tasks play nothing first.
    assert!(tasks::task("sit-down")
        .unwrap()
        .previous_plans(RewardProfile::Lingo)
        .unwrap()
        .is_empty());
    // Both layers' previous turns last as long: the check reads where it ends.
    let paper: f64 = task
        .previous_plans(RewardProfile::L2r)
        .unwrap()
        .iter()
        .map(|p| p.duration)
        .sum();
    assert_eq!(paper, before);
}

#[test]
fn sitting_down_needs_a_flat_torso_and_the_faucet_its_stop() {
    let sit = tasks::task("sit-down").unwrap();
    let sitting = |pitch: f64| {
        let mut t = series("torso_height", 3.0, |t| if t < 1.0 { 0.3 } else { 0.12 });
        t.metric_names
            .extend(["roll".to_string(), "pitch".to_string()]);
        for r in &mut t.rows {
            r.metrics.extend([0.0, pitch]);
        }
        t
    };
    assert!(sit.check(&sitting(0.1)).unwrap().success);
    assert!(!sit.check(&sitting(0.5)).unwrap().success);
    let faucet = tasks::task("turn-on-faucet").unwrap();
    let turned = |degrees: f64| series("faucet_fraction", 2.0, move |t| t / 2.0 * degrees / 90.0);
    assert!(faucet.check(&turned(90.2)).unwrap().success);
    assert!(!faucet.check(&turned(86.0)).unwrap().success);
}

#[test]
fn an_apple_near_a_tipped_bowl_is_not_in_the_bowl() {
    let task = tasks::task("move-apple-to-bowl").unwrap();
    let upright = trajectory(&[("apple_bowl_distance", 0.04), ("bowl_up_z", 0.98)]);
    let tipped = trajectory(&[("apple_bowl_distance", 0.04), ("bowl_up_z", 0.5)]);
    let far = trajectory(&[("apple_bowl_distance", 0.2), ("bowl_up_z", 1.0)]);
    assert!(task.check(&upright).unwrap().success);
    let v = task.check(&tipped).unwrap();
    assert!(!v.success);
    assert!(
        v.measured.contains("bowl up vector z 0.50"),
        "{}",
        v.measured
    );
    assert!(!task.check(&far).unwrap().success);
}

#[test]
fn every_task_has_valid_planner_settings_and_standing_looks_further_ahead() {
    for t in tasks::all() {
        PlannerSettings::for_task(t).unwrap_or_else(|e| panic!("{}: {e}", t.name));
    }
    let stand = tasks::task("stand-on-hind-legs").unwrap();
    let defaults = PlannerSettings::for_robot(Robot::Quadruped);
    let own = PlannerSettings::for_task(stand).unwrap();
    assert!(own.horizon > defaults.horizon);
    assert_eq!(own.samples, defaults.samples, "only the horizon differs");
}

/// The quadruped's roll term in a given torso orientation (a quaternion).
fn roll_term(quat: [f64; 4]) -> f64 {
    let robot = Robot::Quadruped.simulation();
    let model = robot.load().unwrap();
    let plan = &plans(
        Robot::Quadruped,
        "reset_reward(); set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], (), 0.0); execute_plan(1);",
    )[0];
    let reward = robot.reward(&model, plan).unwrap();
    let mut data = mujoco_rs::prelude::MjData::new(&model);
    data.qpos_mut()[3..7].copy_from_slice(&quat);
    data.forward();
    let i = reward
        .terms()
        .iter()
        .position(|t| t.name == "torso_roll")
        .unwrap();
    let mut values = Vec::new();
    reward.eval_terms(&data, &mut values);
    -values[i]
}

/// The rotation by `angle` about `axis` (a unit vector), as a quaternion.
fn rotation(axis: [f64; 3], angle: f64) -> [f64; 4] {
    let (s, c) = (angle / 2.0).sin_cos();
    [c, axis[0] * s, axis[1] * s, axis[2] * s]
}

#[test]
fn the_roll_term_is_the_roll_when_level_and_fades_when_upright() {
    // level, rolled 0.3 rad: weight 0.1 times 0.3²
    let level = roll_term(rotation([1.0, 0.0, 0.0], 0.3));
    assert!((level - 0.1 * 0.09).abs() < 1e-6, "{level}");
    // nose up (pitch π/2 less a hair) and rolled 0.3 rad about the long
    // axis: the Euler roll still reads 0.3, but it is only a twist about
    // the vertical now, and the term has faded with cos²(pitch)
    let up = rotation([0.0, -1.0, 0.0], std::f64::consts::FRAC_PI_2 - 1e-3);
    let twisted = roll_term(product(up, rotation([1.0, 0.0, 0.0], 0.3)));
    assert!(twisted < 1e-6, "{twisted}");
    // upright and leaning 0.3 rad sideways: that still costs
    let leaning = roll_term(product(rotation([1.0, 0.0, 0.0], 0.3), up));
    assert!(leaning > 0.01, "{leaning}");
}

/// The quaternion product `a ∘ b` (b first, then a).
fn product(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

#[test]
fn ilqg_swings_a_pendulum_to_its_target_and_holds_it() {
    use lingo::mpc::ilqg::Ilqg;
    use lingo::mpc::Planner;
    let (model, reward) = pendulum();
    let settings = PlannerSettings::for_robot(Robot::Quadruped)
        .with_toml("method = \"ilqg\"\nhorizon = 0.5\nthreads = 1")
        .unwrap();
    let mut planner = Ilqg::new(&model, settings, &[0.0]).unwrap();
    let angle = swing(&model, &mut planner, &reward, 100);
    assert!((angle - 1.0).abs() < 0.05, "ended at {angle} rad");
    assert!(planner.nominal_return() > -0.01);
}

#[test]
fn every_task_reads_only_metrics_its_robot_records() {
    for t in tasks::all() {
        let names = t.robot.simulation().metric_names();
        let zeros: Vec<(&str, f64)> = names.iter().map(|n| (n.as_str(), 0.0)).collect();
        t.check(&trajectory(&zeros))
            .unwrap_or_else(|e| panic!("{}: {e}", t.name));
    }
    // A check over a trajectory without its metric says which one.
    let sit = tasks::task("sit-down").unwrap();
    let err = sit
        .check(&trajectory(&[("torso_heigth", 0.3)]))
        .unwrap_err();
    assert!(
        matches!(&err, MujocoError::UnknownMetric { name, .. } if name == "torso_height"),
        "{err}"
    );
}

#[test]
fn every_robot_has_its_planner_defaults() {
    for r in Robot::ALL {
        assert!(
            lingo::mpc::planner::ROBOT_DEFAULTS
                .iter()
                .any(|(x, _)| *x == r),
            "{r} has no row in ROBOT_DEFAULTS"
        );
    }
    let q = PlannerSettings::for_robot(Robot::Quadruped);
    let m = PlannerSettings::for_robot(Robot::Manipulator);
    assert_eq!((q.knots, m.knots), (3, 4));
}

/// The pendulum of the iLQG test, as a model and a reward: swing to 1 rad
/// and hold still there.
fn pendulum() -> (mujoco_rs::prelude::MjModel, lingo::mpc::Reward) {
    use lingo::mpc::{Reward, Term};
    let model = mujoco_rs::prelude::MjModel::from_xml_string(
        r#"<mujoco><option timestep="0.005"/><worldbody><body>
             <joint name="j" axis="0 1 0" damping="0.05"/>
             <geom type="capsule" fromto="0 0 0 0 0 -0.3" size="0.02" mass="1"/>
           </body></worldbody>
           <actuator><motor joint="j" ctrlrange="-2 2"/></actuator></mujoco>"#,
    )
    .unwrap();
    let reward = Reward::new(vec![
        Term {
            name: "angle".into(),
            weight: 1.0,
            residual: Box::new(|d| (d.qpos()[0] - 1.0).powi(2)),
        },
        Term {
            name: "speed".into(),
            weight: 0.01,
            residual: Box::new(|d| d.qvel()[0].powi(2)),
        },
    ]);
    (model, reward)
}

/// `iterations` planning iterations on the pendulum from rest, each
/// followed by 4 steps of the plan; the final angle. Every iteration checks
/// that the controls stay in range and that the detached policy agrees.
fn swing<'m>(
    model: &'m mujoco_rs::prelude::MjModel,
    planner: &mut dyn lingo::mpc::Planner<'m>,
    reward: &lingo::mpc::Reward,
    iterations: usize,
) -> f64 {
    let mut data = mujoco_rs::prelude::MjData::new(model);
    let (mut u, mut v) = ([0.0], [0.0]);
    for _ in 0..iterations {
        planner.iterate(&data, reward).unwrap();
        planner.policy().action(&data, &mut v);
        planner.action(&data, &mut u);
        assert_eq!(u, v, "the detached policy acts as the planner");
        for _ in 0..4 {
            planner.action(&data, &mut u);
            assert!(u[0].abs() <= 2.0, "controls stay in range");
            data.ctrl_mut().copy_from_slice(&u);
            data.step();
        }
    }
    data.qpos()[0]
}

#[test]
fn the_cross_entropy_method_swings_a_pendulum_to_its_target_and_holds_it() {
    use lingo::mpc::cross_entropy::CrossEntropy;
    let (model, reward) = pendulum();
    let settings = PlannerSettings::for_robot(Robot::Quadruped)
        .with_toml(
            "method = \"cem\"\nhorizon = 0.5\nsamples = 12\nelites = 3\nnoise = 0.2\nthreads = 1",
        )
        .unwrap();
    let mut planner = CrossEntropy::new(&model, settings, &[0.0], 3).unwrap();
    let angle = swing(&model, &mut planner, &reward, 150);
    assert!((angle - 1.0).abs() < 0.05, "ended at {angle} rad");
}

#[test]
fn a_detached_policy_acts_as_its_planner_did() {
    use lingo::mpc::planner;
    let (model, reward) = pendulum();
    for method in ["sampling", "cem", "ilqg"] {
        let settings = PlannerSettings::for_robot(Robot::Quadruped)
            .with_toml(&format!(
                "method = \"{method}\"\nhorizon = 0.3\nthreads = 1"
            ))
            .unwrap();
        let mut p = planner(&model, &settings, &[0.0], 1).unwrap();
        let mut data = mujoco_rs::prelude::MjData::new(&model);
        data.qpos_mut()[0] = 0.4;
        p.iterate(&data, &reward).unwrap();
        let policy = p.policy();
        let (mut a, mut b) = ([0.0], [0.0]);
        p.action(&data, &mut a);
        // Another iteration changes the planner's plan, not the copy.
        data.qpos_mut()[0] = -0.4;
        p.iterate(&data, &reward).unwrap();
        data.qpos_mut()[0] = 0.4;
        policy.action(&data, &mut b);
        assert_eq!(a, b, "{method}: the copy is the plan it was taken from");
        for _ in 0..6 {
            policy.action(&data, &mut b);
            assert!(b[0].is_finite() && b[0].abs() <= 2.0, "{method}: {b:?}");
            data.step();
        }
    }
}

#[test]
fn the_planning_model_differs_only_in_its_options_and_a_plan_on_it_solves_the_task() {
    use lingo::mpc::planning_model;
    let robot = Robot::Manipulator.simulation();
    let model = robot.load().unwrap();
    let settings = PlannerSettings::for_robot(Robot::Manipulator)
        .with_toml("planning_timestep = 0.004\nplanning_cone = \"pyramidal\"\nplanning_condim = 3")
        .unwrap();
    let planning = planning_model(&model, &settings);
    assert_eq!(planning.opt().timestep, 0.004);
    assert_eq!(
        model.opt().timestep,
        0.002,
        "the simulated model keeps its own"
    );
    assert_ne!(planning.opt().cone, model.opt().cone);
    assert!(planning.geom_condim().iter().all(|&c| c <= 3));
    assert!(model.geom_condim().contains(&6));
    // Planned on the coarse model, executed on the true one.
    let source = r#"reset_reward(); set_l2_distance_reward("palm", "apple"); execute_plan(2);"#;
    let (traj, _) = run_programs(
        robot,
        &plans(Robot::Manipulator, source),
        None,
        &settings,
        1,
        |_| std::ops::ControlFlow::Continue(()),
    )
    .unwrap();
    let gaps: Vec<f64> = traj
        .rows
        .windows(2)
        .map(|w| w[1].time - w[0].time)
        .collect();
    assert!(
        gaps.iter().all(|g| (g - 0.02).abs() < 1e-9),
        "rows every control interval"
    );
    let v = tasks::task("touch-apple").unwrap().check(&traj).unwrap();
    assert!(v.success, "{}", v.measured);
}

#[test]
fn the_planning_model_holds_still_the_objects_no_plan_names() {
    use lingo::mpc::planning_model_for;
    use mujoco_rs::prelude::{MjData, MjtObjBase};
    let robot = Robot::Manipulator.simulation();
    let model = robot.load().unwrap();
    let defaults = PlannerSettings::for_robot(Robot::Manipulator);
    assert!(!defaults.planning_hold_unnamed, "off unless a task asks");
    let settings = defaults.with_toml("planning_hold_unnamed = true").unwrap();
    // Two plans: each names one object, and both count.
    let p = plans(
        Robot::Manipulator,
        r#"reset_reward(); set_l2_distance_reward("palm", "apple"); execute_plan(1);
           reset_reward(); set_obj_z_position_reward("box", 0.4); execute_plan(1);"#,
    );
    let planning = planning_model_for(robot, &model, &settings, &p);
    let body = |name| model.name_to_id(MjtObjBase::mjOBJ_BODY, name).unwrap();
    let geoms = |b: usize| {
        (0..model.geom_bodyid().len())
            .filter(|&g| model.geom_bodyid()[g] as usize == b)
            .collect::<Vec<_>>()
    };
    for held in ["banana", "bowl"] {
        let b = body(held);
        assert_eq!(planning.body_gravcomp()[b], 1.0, "{held} is weightless");
        assert_eq!(model.body_gravcomp()[b], 0.0, "the simulated {held} is not");
        for g in geoms(b) {
            assert_eq!(planning.geom_contype()[g], 0, "{held}");
            assert_eq!(model.geom_contype()[g], 1, "{held}");
        }
    }
    for named in ["apple", "box"] {
        let b = body(named);
        assert_eq!(planning.body_gravcomp()[b], model.body_gravcomp()[b]);
        for g in geoms(b) {
            assert_eq!(planning.geom_contype()[g], model.geom_contype()[g]);
            assert_eq!(planning.geom_conaffinity()[g], model.geom_conaffinity()[g]);
        }
    }
    // Held objects rest where they are, touching nothing, while the named
    // ones lie on the table.
    let mut data = MjData::new(&planning);
    robot.reset(&planning, &mut data, 3);
    let banana = body("banana");
    let start = data.xpos()[banana];
    for _ in 0..125 {
        data.step();
    }
    let end = data.xpos()[banana];
    let moved: f64 = (0..3)
        .map(|i| (end[i] - start[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(moved < 1e-3, "the held banana moved {moved} m in 0.5 s");
    let held_geoms: Vec<usize> = [body("banana"), body("bowl")]
        .into_iter()
        .flat_map(geoms)
        .collect();
    let contacts = data.contact();
    assert!(!contacts.is_empty(), "the apple and box rest on the table");
    for c in contacts {
        let (g1, g2) = (c.geom[0] as usize, c.geom[1] as usize);
        assert!(!held_geoms.contains(&g1) && !held_geoms.contains(&g2));
    }
    // Turned off, the planning model keeps every object as simulated.
    let loose = settings.with_toml("planning_hold_unnamed = false").unwrap();
    let planning = planning_model_for(robot, &model, &loose, &p);
    assert_eq!(planning.body_gravcomp(), model.body_gravcomp());
    assert_eq!(planning.geom_contype(), model.geom_contype());
}

#[test]
fn the_real_time_loop_simulates_at_clock_speed_and_applies_the_plans() {
    use lingo::mpc::run_realtime;
    let robot = Robot::Quadruped.simulation();
    let p = plans(
        Robot::Quadruped,
        "reset_reward(); set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], (), 0.0); execute_plan(0.4);
         set_torso_targets(0.15, 0.0, 0.0, (), [0.0, 0.0], (), 0.0); execute_plan(0.4);",
    );
    let settings = quick(Robot::Quadruped);
    let (traj, stats) = run_realtime(robot, &p, None, &settings, 2, |_| {
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    assert!(!stats.stopped);
    assert!((stats.simulated - 0.8).abs() < 0.01, "{}", stats.simulated);
    assert!(stats.iterations >= 1, "the planner ran alongside");
    // Never ahead of the clock (a property of the loop, not a speed).
    assert!(stats.wall.as_secs_f64() >= stats.simulated - 0.01);
    assert!(
        (traj.rows.len() as i64 - 40).abs() <= 1,
        "{} rows",
        traj.rows.len()
    );
    let (first, last) = (&traj.rows[0], traj.rows.last().unwrap());
    assert_eq!((first.plan, last.plan), (0, 1), "the second plan took over");
    assert!(last.terms.iter().any(Option::is_some));

    // Stopped by progress: what was simulated until then.
    let (traj, stats) = run_realtime(robot, &p, None, &settings, 2, |t| {
        if t >= 0.2 {
            std::ops::ControlFlow::Break(())
        } else {
            std::ops::ControlFlow::Continue(())
        }
    })
    .unwrap();
    assert!(
        stats.stopped && stats.simulated < 0.3,
        "{}",
        stats.simulated
    );
    assert!(traj.rows.last().unwrap().time < 0.3);

    // Planning from the latest state as it is, without the lookahead:
    // the same loop.
    assert!(settings.realtime_lookahead, "on by default");
    let ahead = settings.with_toml("realtime_lookahead = false").unwrap();
    let (traj, stats) = run_realtime(robot, &p, None, &ahead, 2, |_| {
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    assert!(!stats.stopped && (stats.simulated - 0.8).abs() < 0.01);
    assert!(stats.iterations >= 1);
    assert_eq!(traj.rows.last().unwrap().plan, 1);
}

/// One real-time run of `p` from `data`'s state.
fn turn<'m>(
    model: &'m mujoco_rs::prelude::MjModel,
    data: &mut lingo::mpc::Data<'m>,
    initial: &[f64],
    p: &[Plan],
    settings: &PlannerSettings,
) -> (lingo::envs::mujoco::Trajectory, lingo::mpc::RunStats) {
    let robot = Robot::Quadruped.simulation();
    lingo::mpc::realtime::run_realtime_from(
        robot,
        model,
        data,
        initial,
        p,
        None,
        settings,
        0,
        |_| std::ops::ControlFlow::Continue(()),
    )
    .unwrap()
}

#[test]
fn a_real_time_run_goes_on_from_the_state_it_is_given() {
    use mujoco_rs::prelude::MjData;
    let robot = Robot::Quadruped.simulation();
    let model = robot.load().unwrap();
    let initial = robot.initial_controls(&model).unwrap();
    let p = plans(
        Robot::Quadruped,
        "reset_reward(); set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], (), 0.0); execute_plan(0.2);",
    );
    let settings = quick(Robot::Quadruped);
    let mut data = MjData::new(&model);
    robot.reset(&model, &mut data, 0);
    let (_, first) = turn(&model, &mut data, &initial, &p, &settings);
    let (traj, second) = turn(&model, &mut data, &initial, &p, &settings);
    assert!((first.simulated - 0.2).abs() < 0.01 && (second.simulated - 0.2).abs() < 0.01);
    assert!((data.time() - 0.4).abs() < 0.01, "{}", data.time());
    assert!(
        traj.rows[0].time > 0.2,
        "the second turn's rows follow the first's"
    );
}

#[test]
fn planning_model_settings_out_of_range_are_refused() {
    let s = PlannerSettings::for_robot(Robot::Manipulator);
    for bad in [
        "planning_timestep = -0.001",
        "planning_timestep = 0.5",
        "planning_condim = 2",
        "planning_cone = \"round\"",
        "elites = 0",
        "elites = 100",
        "min_noise = -1",
        "method = \"mppi\"",
    ] {
        assert!(s.with_toml(bad).is_err(), "{bad}");
    }
}
