//! The RLBench-style tasks with their bundled LLM-style controllers:
//! success over a few seeded episodes, with a margin below the rate
//! measured over 100 (BENCHMARKS.md, "RLBench-style tasks"), and the env's
//! own behaviour (determinism, bad actions, sparse reward).

use lingo::envs::panda::env::EnvError;
use lingo::envs::rlbench::env::{layout, run_episode, RlbenchEnv};
use lingo::envs::rlbench::{Task, TASKS};
use lingo::runtime::Controller;

fn controller(task: Task) -> Controller {
    let file = format!(
        "{}/examples/controllers/{}.rhai",
        env!("CARGO_MANIFEST_DIR"),
        task.name()
    );
    let src = std::fs::read_to_string(&file).unwrap();
    let schema = lingo::envs::schema(task.schema_name()).unwrap();
    Controller::compile(&src, &schema).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn success_rate(task: Task, episodes: u64) -> f64 {
    let mut c = controller(task);
    let mut env = RlbenchEnv::new(task);
    let solved = (0..episodes)
        .filter(|&seed| {
            let e = run_episode(&mut c, &mut env, seed).unwrap();
            e.success
        })
        .count();
    solved as f64 / episodes as f64
}

#[test]
fn every_task_has_a_schema_and_a_controller_that_solves_it() {
    for task in TASKS {
        // 8 episodes: a rate of 0.7 over 100 makes 5 or more of 8 likely
        // enough (p ≈ 0.8); the bundled ones are measured higher.
        let rate = success_rate(task, 8);
        assert!(rate >= 0.6, "{}: {rate}", task.name());
    }
}

#[test]
fn every_schema_is_registered_and_names_what_the_env_observes() {
    for task in TASKS {
        let schema = lingo::envs::schema(task.schema_name()).unwrap();
        let names: Vec<&str> = schema.inputs.iter().map(|i| i.name.as_str()).collect();
        let observed: Vec<&str> = layout(task).iter().map(|(n, _)| *n).collect();
        assert_eq!(names, observed, "{}", task.name());
        let width: usize = layout(task).iter().map(|(_, w)| w).sum();
        assert_eq!(RlbenchEnv::new(task).reset(0).len(), width);
        assert_eq!(Task::parse(&task.name().replace('_', "-")), Some(task));
    }
}

#[test]
fn the_same_seed_gives_the_same_episode_and_seeds_differ() {
    let task = Task::SlideBlockToTarget;
    let run = |seed| {
        let mut env = RlbenchEnv::new(task);
        let mut obs = vec![env.reset(seed)];
        for k in 0..5 {
            let a = [0.02, -0.01 * k as f64, -0.03, 0.0, 0.0, 0.05, 0.0];
            obs.push(env.step(&a).unwrap().observation);
        }
        obs
    };
    assert_eq!(run(3), run(3));
    assert_ne!(run(3)[0], run(4)[0]);
}

#[test]
fn bad_actions_are_refused_and_an_ended_episode_must_be_reset() {
    let mut env = RlbenchEnv::new(Task::PushButton);
    assert!(matches!(env.step(&[0.0; 7]), Err(EnvError::NotRunning)));
    env.reset(0);
    assert!(matches!(env.step(&[0.0; 6]), Err(EnvError::Action(_))));
    let mut nan = [0.0; 7];
    nan[3] = f64::NAN;
    assert!(matches!(env.step(&nan), Err(EnvError::Action(_))));
    // Holding still never presses the button: the episode runs out.
    let mut last = None;
    for _ in 0..Task::PushButton.max_steps() {
        last = Some(env.step(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]).unwrap());
    }
    let last = last.unwrap();
    assert!(last.truncated && !last.success && last.reward == 0.0);
    assert!(matches!(env.step(&[0.0; 7]), Err(EnvError::NotRunning)));
}

#[test]
fn the_gripper_flag_reads_the_fingers_and_a_close_completes_in_its_step() {
    let mut env = RlbenchEnv::new(Task::PushButton);
    let obs = env.reset(1);
    assert_eq!(obs[6], 1.0, "starts open");
    let s = env.step(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
    assert_eq!(s.observation[6], 0.0, "closed after one step");
    let s = env.step(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]).unwrap();
    assert_eq!(s.observation[6], 1.0, "open again after one step");
}

#[test]
fn a_controller_for_another_task_is_refused_by_name() {
    // The drawer controller's inputs are not the button's.
    let src = std::fs::read_to_string(format!(
        "{}/examples/controllers/open_drawer.rhai",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let wrong = lingo::envs::schema("rlbench-push-button").unwrap();
    assert!(Controller::compile(&src, &wrong).is_err());
}

/// The observation's poses by input name.
fn pose<'a>(task: Task, obs: &'a [f64], name: &str) -> &'a [f64] {
    let mut at = 0;
    for (n, w) in layout(task) {
        if n == name {
            return &obs[at..at + w];
        }
        at += w;
    }
    panic!("{name} is not an input of {}", task.name())
}

#[test]
fn no_task_starts_solved_and_holding_still_solves_none() {
    for task in TASKS {
        for seed in 0..3 {
            let mut env = RlbenchEnv::new(task);
            env.reset(seed);
            assert!(!env.solved(), "{} seed {seed}", task.name());
            for _ in 0..3 {
                let s = env.step(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]).unwrap();
                assert!(!s.success && s.reward == 0.0, "{}", task.name());
            }
        }
    }
}

#[test]
fn resets_place_the_objects_differently_within_reach() {
    for task in TASKS {
        let first = &task.pose_inputs()[0];
        let starts: Vec<Vec<f64>> = (0..6)
            .map(|seed| {
                let obs = RlbenchEnv::new(task).reset(seed);
                pose(task, &obs, first.name).to_vec()
            })
            .collect();
        for s in &starts {
            // In front of the robot's base (x = -0.6), on or above the table.
            assert!(
                s[0] > -0.3 && s[0] < 0.3 && s[1].abs() < 0.3,
                "{}: {s:?}",
                task.name()
            );
            assert!(s[2] > 0.0 && s[2] < 0.35, "{}: {s:?}", task.name());
        }
        let distinct = starts.windows(2).filter(|w| w[0] != w[1]).count();
        assert_eq!(distinct, 5, "{}: {starts:?}", task.name());
    }
}

/// Run `task`'s bundled controller from `seed`, returning every
/// observation until the episode ends.
fn observed_episode(task: Task, seed: u64) -> Vec<Vec<f64>> {
    let mut c = controller(task);
    let mut env = RlbenchEnv::new(task);
    let mut obs = vec![env.reset(seed)];
    let mut inputs = c.inputs();
    let mut out = vec![0.0; 7];
    loop {
        let mut at = 0;
        for (name, w) in layout(task) {
            let slot = inputs.slot(name, w).unwrap();
            let o = obs.last().unwrap()[at..at + w].to_vec();
            inputs.as_mut_slice()[slot].copy_from_slice(&o);
            at += w;
        }
        c.act(&inputs, &mut out).unwrap();
        let s = env.step(&out).unwrap();
        obs.push(s.observation);
        if s.success || s.truncated {
            return obs;
        }
    }
}

#[test]
fn a_grasped_item_stays_in_hand_while_it_is_carried() {
    // meat_off_grill carries the chicken 20 cm up and some 20 cm across:
    // from the step the grip closes until the step it opens, the chicken's
    // centre stays within 1.5 cm of the gripper's grasp point.
    let task = Task::MeatOffGrill;
    for seed in 0..3 {
        let obs = observed_episode(task, seed);
        let held: Vec<&Vec<f64>> = obs
            .iter()
            .skip_while(|o| o[6] == 1.0)
            .take_while(|o| o[6] == 0.0)
            .collect();
        assert!(held.len() >= 5, "seed {seed}: held {} steps", held.len());
        let start_z = pose(task, &obs[0], "meat_pose")[2];
        let mut highest = f64::MIN;
        for o in held {
            let (g, m) = (&o[0..3], &pose(task, o, "meat_pose")[0..3]);
            let d = g
                .iter()
                .zip(m)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(d < 0.015, "seed {seed}: {d} m from the grasp point");
            highest = highest.max(m[2]);
        }
        assert!(highest > start_z + 0.08, "seed {seed}: lifted to {highest}");
    }
}

#[test]
fn a_drawer_opens_along_its_joint() {
    let task = Task::OpenDrawer;
    for seed in 0..3 {
        let obs = observed_episode(task, seed);
        let (first, last) = (
            pose(task, &obs[0], "handle_pose"),
            pose(task, obs.last().unwrap(), "handle_pose"),
        );
        // Out along -x by at least the success distance, and nowhere else.
        assert!(
            first[0] - last[0] >= 0.15,
            "seed {seed}: {first:?} -> {last:?}"
        );
        assert!((first[1] - last[1]).abs() < 2e-3 && (first[2] - last[2]).abs() < 2e-3);
        for o in &obs {
            let h = pose(task, o, "handle_pose");
            assert!((h[1] - first[1]).abs() < 2e-3 && (h[2] - first[2]).abs() < 2e-3);
        }
    }
}

#[test]
fn a_plug_comes_out_of_its_socket_only_when_pulled_out() {
    // The charger's spring holds it in: a grip that pulls it 1 cm and lets
    // go leaves it in the socket (back where it was); the bundled
    // controller pulls it out and sets it on the table.
    let task = Task::UnplugCharger;
    let obs = observed_episode(task, 0);
    let start = pose(task, &obs[0], "charger_pose").to_vec();
    let end = pose(task, obs.last().unwrap(), "charger_pose");
    assert!(end[2] < start[2] - 0.05, "set down: {start:?} -> {end:?}");
    let held = |o: &Vec<f64>| o[6] == 0.0;
    let closed_at = obs.iter().position(held).unwrap();

    let mut env = RlbenchEnv::new(task);
    env.reset(0);
    // Replay the controller's approach, then pull 1 cm straight out and open.
    let mut c = controller(task);
    let mut inputs = c.inputs();
    let mut out = vec![0.0; 7];
    let mut o = obs[0].clone();
    for _ in 0..closed_at {
        let mut at = 0;
        for (name, w) in layout(task) {
            let slot = inputs.slot(name, w).unwrap();
            inputs.as_mut_slice()[slot].copy_from_slice(&o[at..at + w]);
            at += w;
        }
        c.act(&inputs, &mut out).unwrap();
        o = env.step(&out).unwrap().observation;
    }
    let out_dir = {
        let (p, q) = (
            pose(task, &o, "charger_pose"),
            pose(task, &o, "unplugged_pose"),
        );
        let d = [q[0] - p[0], q[1] - p[1]];
        let n = (d[0] * d[0] + d[1] * d[1]).sqrt();
        [d[0] / n, d[1] / n]
    };
    env.step(&[
        0.01 * out_dir[0],
        0.01 * out_dir[1],
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ])
    .unwrap();
    let mut last = env.step(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]).unwrap();
    for _ in 0..3 {
        last = env.step(&[0.0, 0.0, 0.03, 0.0, 0.0, 0.0, 1.0]).unwrap();
    }
    let back = pose(task, &last.observation, "charger_pose");
    assert!(!last.success);
    for k in 0..3 {
        assert!((back[k] - start[k]).abs() < 3e-3, "{start:?} -> {back:?}");
    }
}

#[test]
fn an_item_dropped_off_the_table_ends_the_episode_unsolved() {
    // put_item_in_container's controller, told the container stands past
    // the table's side edge (y = 0.35), carries the item there and lets it
    // fall to the floor: the episode ends at once, lost, not at its limit.
    let task = Task::PutItemInContainer;
    let mut c = controller(task);
    let mut env = RlbenchEnv::new(task);
    let mut obs = env.reset(0);
    let mut inputs = c.inputs();
    let mut out = vec![0.0; 7];
    let mut released = None;
    for step in 0..task.max_steps() {
        let mut at = 0;
        for (name, w) in layout(task) {
            let slot = inputs.slot(name, w).unwrap();
            let mut o = obs[at..at + w].to_vec();
            if name == "container_pose" {
                o[0] = -0.3;
                o[1] = 0.5;
            }
            inputs.as_mut_slice()[slot].copy_from_slice(&o);
            at += w;
        }
        c.act(&inputs, &mut out).unwrap();
        let s = env.step(&out).unwrap();
        let item = pose(task, &s.observation, "item_pose");
        if released.is_none() && out[6] > 0.5 && item[1] > 0.4 {
            released = Some(step);
        }
        if s.lost {
            assert!(!s.success && !s.truncated && s.reward == 0.0);
            assert!(item[2] < -0.1, "{item:?}");
            let after = step - released.expect("lost only after the release");
            assert!(after <= 3, "lost {after} steps after the release");
            assert!(matches!(env.step(&out), Err(EnvError::NotRunning)));
            assert!(env.lost());
            return;
        }
        assert!(!s.success && !s.truncated, "step {step}: {s:?}");
        obs = s.observation;
    }
    panic!("the item never left the table");
}
