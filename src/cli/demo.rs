//! `lingo demo`: the main job on bundled defaults. It checks, compiles and
//! runs every bundled example program on sample inputs, then replays the
//! LLM pipelines (RLingua's controller prompt, L2R's two stages) from the
//! bundled transcripts, repair loop included, and runs the Panda
//! controllers for a few episodes on their rapier tasks (panda_gym's and
//! RLingua's RLBench ones), and two reward
//! programs under model-predictive control on the MuJoCo robots.

use std::process::ExitCode;

use anyhow::{bail, Result};

use lingo::lang::schema::ValueType;
use lingo::runtime::{reference::ReferenceController, Controller, RewardProgram};

/// Example programs compiled into the binary, so the demo runs from anywhere.
const CONTROLLERS: &[(&str, &str, &str)] = &[
    (
        "reach.rhai",
        "panda-reach",
        include_str!("../../examples/controllers/reach.rhai"),
    ),
    (
        "push.rhai",
        "panda-push",
        include_str!("../../examples/controllers/push.rhai"),
    ),
    (
        "slide.rhai",
        "panda-slide",
        include_str!("../../examples/controllers/slide.rhai"),
    ),
    (
        "pick_and_place.rhai",
        "panda-pick-and-place",
        include_str!("../../examples/controllers/pick_and_place.rhai"),
    ),
    (
        "stack.rhai",
        "panda-stack",
        include_str!("../../examples/controllers/stack.rhai"),
    ),
    (
        "rlbench_reach.rhai",
        "rlbench-pose",
        include_str!("../../examples/controllers/rlbench_reach.rhai"),
    ),
    (
        "push_button.rhai",
        "rlbench-push-button",
        include_str!("../../examples/controllers/push_button.rhai"),
    ),
    (
        "take_lid_off_saucepan.rhai",
        "rlbench-take-lid-off-saucepan",
        include_str!("../../examples/controllers/take_lid_off_saucepan.rhai"),
    ),
    (
        "take_umbrella_out_of_umbrella_stand.rhai",
        "rlbench-take-umbrella-out-of-umbrella-stand",
        include_str!("../../examples/controllers/take_umbrella_out_of_umbrella_stand.rhai"),
    ),
    (
        "slide_block_to_target.rhai",
        "rlbench-slide-block-to-target",
        include_str!("../../examples/controllers/slide_block_to_target.rhai"),
    ),
    (
        "close_jar.rhai",
        "rlbench-close-jar",
        include_str!("../../examples/controllers/close_jar.rhai"),
    ),
    (
        "meat_off_grill.rhai",
        "rlbench-meat-off-grill",
        include_str!("../../examples/controllers/meat_off_grill.rhai"),
    ),
    (
        "phone_on_base.rhai",
        "rlbench-phone-on-base",
        include_str!("../../examples/controllers/phone_on_base.rhai"),
    ),
    (
        "put_item_in_container.rhai",
        "rlbench-put-item-in-container",
        include_str!("../../examples/controllers/put_item_in_container.rhai"),
    ),
    (
        "open_drawer.rhai",
        "rlbench-open-drawer",
        include_str!("../../examples/controllers/open_drawer.rhai"),
    ),
    (
        "close_drawer.rhai",
        "rlbench-close-drawer",
        include_str!("../../examples/controllers/close_drawer.rhai"),
    ),
    (
        "take_usb_out_of_computer.rhai",
        "rlbench-take-usb-out-of-computer",
        include_str!("../../examples/controllers/take_usb_out_of_computer.rhai"),
    ),
    (
        "unplug_charger.rhai",
        "rlbench-unplug-charger",
        include_str!("../../examples/controllers/unplug_charger.rhai"),
    ),
];

const REWARDS: &[(&str, &str, &str)] = &[
    (
        "quadruped_sit_down.rhai",
        "quadruped-reward",
        include_str!("../../examples/rewards/quadruped_sit_down.rhai"),
    ),
    (
        "quadruped_trot.rhai",
        "quadruped-reward",
        include_str!("../../examples/rewards/quadruped_trot.rhai"),
    ),
    (
        "manipulator_open_drawer.rhai",
        "manipulator-reward",
        include_str!("../../examples/rewards/manipulator_open_drawer.rhai"),
    ),
    (
        "manipulator_lift_apple.rhai",
        "manipulator-reward",
        include_str!("../../examples/rewards/manipulator_lift_apple.rhai"),
    ),
];

/// A tiny deterministic generator for sample states (xorshift64*).
struct Samples(u64);

impl Samples {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

fn fmt(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:+.3}")).collect();
    format!("[{}]", parts.join(", "))
}

pub fn run() -> Result<ExitCode> {
    println!("lingo demo: bundled example programs, checked, compiled and run on sample inputs\n");
    let mut failures = 0;
    for (name, schema_name, src) in CONTROLLERS {
        let schema = lingo::envs::schema(schema_name).expect("bundled");
        let mut controller = match Controller::compile(src, &schema) {
            Ok(c) => c,
            Err(e) => {
                println!("{name}: FAILED: {e}");
                failures += 1;
                continue;
            }
        };
        let reference = ReferenceController::new(src, &schema)?;
        println!(
            "{name} ({schema_name}, operation bound {}):",
            controller.program().op_bound
        );
        let mut rng = Samples(0x9E37_79B9_7F4A_7C15 ^ name.len() as u64);
        for _ in 0..3 {
            let mut inputs = controller.inputs();
            for input in &schema.inputs {
                let v: Vec<f64> = match &input.ty {
                    ValueType::Bool => vec![f64::from(u8::from(rng.uniform(0.0, 1.0) < 0.5))],
                    ValueType::Float => vec![rng.uniform(0.0, 0.08)],
                    ty => (0..ty.width())
                        .map(|k| {
                            if k == 2 {
                                rng.uniform(0.02, 0.2)
                            } else {
                                rng.uniform(-0.15, 0.15)
                            }
                        })
                        .collect(),
                };
                inputs.set(&input.name, &v)?;
            }
            let mut action = vec![0.0; controller.output_width()];
            controller.act(&inputs, &mut action)?;
            let oracle = reference.call(&inputs)?;
            let agrees = if oracle == action {
                "agrees with Rhai"
            } else {
                "DIFFERS from Rhai"
            };
            if oracle != action {
                failures += 1;
            }
            let shown: Vec<String> = [
                "gripper_position",
                "object_position",
                "object1_position",
                "target_position",
                "gripper_pose",
            ]
            .iter()
            .filter_map(|n| inputs.get(n).ok().map(|v| format!("{n}={}", fmt(v))))
            .take(2)
            .collect();
            println!(
                "  {} -> action {}  ({agrees})",
                shown.join(" "),
                fmt(&action)
            );
        }
    }
    println!();
    for (name, schema_name, src) in REWARDS {
        let schema = lingo::envs::schema(schema_name).expect("bundled");
        match RewardProgram::compile(src, &schema).and_then(|p| p.run()) {
            Ok(spec) => {
                println!("{name} ({schema_name}): {} plan(s)", spec.plans.len());
                for (k, plan) in spec.plans.iter().enumerate() {
                    let terms: Vec<&str> = plan.terms.iter().map(|t| t.function.as_str()).collect();
                    println!(
                        "  plan {}: {:.1} s with {}",
                        k + 1,
                        plan.duration,
                        terms.join(", ")
                    );
                }
            }
            Err(e) => {
                println!("{name}: FAILED: {e}");
                failures += 1;
            }
        }
    }
    failures += panda_episodes()?;
    failures += rlbench_episodes()?;
    guided_learning()?;
    failures += planned_motions()?;
    failures += llm_pipelines()?;
    if failures > 0 {
        bail!("{failures} example(s) failed");
    }
    println!(
        "\nall {} examples, the Panda episodes (panda_gym's and RLBench's tasks), the guided learner, the planned motions and the LLM pipelines ran; see `lingo run --help`, `lingo train --help`, `lingo mpc --help`, `lingo check --help` and `lingo generate --help`",
        CONTROLLERS.len() + REWARDS.len()
    );
    Ok(ExitCode::SUCCESS)
}

/// Replay the generation pipelines offline and show what each round did.
fn llm_pipelines() -> Result<usize> {
    use lingo::llm::{
        generate_controller, generate_reward, ControllerRequest, Prompts, Provider, ReplayProvider,
        RewardRequest, Run, Settings, Transcript,
    };
    println!("\nLLM pipelines, replayed offline from the bundled transcripts:");
    let prompts = Prompts::bundled()?;
    let replay = ReplayProvider::bundled();
    let settings = Settings::default();
    let controller =
        ControllerRequest::for_env(&prompts, "PandaPickAndPlace", None, lingo::envs::schema)?;
    let reward = RewardRequest {
        robot: super::args::RobotArg(lingo::envs::Robot::Quadruped).reward_robot(),
        instruction: "Stand up on two back feet and keep balance".into(),
        coder_only: false,
        baseline: false,
    };
    let mut failures = 0;
    for (label, is_controller) in [
        ("generate controller --env PandaPickAndPlace", true),
        ("generate reward --robot quadruped --instruction \"Stand up on two back feet and keep balance\"", false),
    ] {
        let mut t = Transcript::new("demo", serde_json::Value::Null, replay.describe());
        let mut run = Run {
            provider: &replay,
            settings: &settings,
            prompts: &prompts,
            transcript: &mut t,
        };
        let result = if is_controller {
            generate_controller(&mut run, &controller)
        } else {
            generate_reward(&mut run, &reward)
        };
        println!("  lingo {label}");
        for e in &t.exchanges {
            let check = match &e.check {
                None if e.stage == "descriptor" => "motion description".to_string(),
                None => "phase plan".to_string(),
                Some(c) if c.ok => "program checks".to_string(),
                Some(c) => format!("rejected {}, diagnostics sent back", c.codes.join(", ")),
            };
            println!("    {} round {}: {check}", e.stage, e.round);
        }
        match result {
            Ok(r) if r.ok => println!(
                "    -> valid program ({} lines) after {} repair round(s), {} tokens",
                r.program.lines().count(),
                r.rounds,
                t.usage.total_tokens
            ),
            Ok(r) => {
                failures += 1;
                println!("    -> FAILED after {} rounds:\n{}", r.rounds, r.diagnostics);
            }
            Err(e) => {
                failures += 1;
                println!("    -> FAILED: {e}");
            }
        }
    }
    Ok(failures)
}

/// A few seeded episodes of each Panda controller on its rapier task.
fn panda_episodes() -> Result<usize> {
    use lingo::envs::panda::binding::run_episode;
    use lingo::envs::panda::env::{ControlMode, PandaEnv, RewardType};
    use lingo::envs::panda::task::Task;
    const EPISODES: u64 = 5;
    println!("\nPanda tasks on rapier, {EPISODES} seeded episodes per controller:");
    let mut failures = 0;
    let panda: Vec<_> = CONTROLLERS
        .iter()
        .filter(|c| c.1.starts_with("panda-"))
        .collect();
    let bar = super::output::bar(panda.len() as u64 * EPISODES, "episodes");
    for (name, schema_name, src) in panda {
        let task = lingo::envs::panda::task::TASKS
            .into_iter()
            .find(|t| t.schema_name() == *schema_name)
            .expect("every panda schema has a task");
        let schema = lingo::envs::schema(schema_name).expect("bundled");
        let mut c = Controller::compile(src, &schema)?;
        let mut env = PandaEnv::new(task, RewardType::Sparse, ControlMode::EndEffector);
        let (mut successes, mut steps) = (0, 0);
        for seed in 0..EPISODES {
            match run_episode(&mut c, &mut env, seed, |_, _| {}) {
                Ok(e) => {
                    successes += usize::from(e.success);
                    steps += e.steps;
                }
                Err(e) => {
                    bar.suspend(|| println!("  {name}: episode {seed}, {e}"));
                    failures += 1;
                }
            }
            bar.inc(1);
        }
        bar.suspend(|| {
            println!(
                "  {name} on {}: {successes}/{EPISODES} solved, {:.1} steps per episode",
                Task::env_name(task),
                steps as f64 / EPISODES as f64
            )
        });
    }
    bar.finish_and_clear();
    Ok(failures)
}

/// Each RLBench-style task's bundled controller for a few episodes.
fn rlbench_episodes() -> Result<usize> {
    use lingo::envs::rlbench::{env, TASKS};
    const EPISODES: u64 = 3;
    println!(
        "\nRLingua's RLBench tasks on the same Panda, {EPISODES} seeded episodes per controller:"
    );
    let mut failures = 0;
    let bar = super::output::bar(TASKS.len() as u64 * EPISODES, "episodes");
    for task in TASKS {
        let (name, _, src) = CONTROLLERS
            .iter()
            .find(|c| c.1 == task.schema_name())
            .expect("every RLBench-style task has a bundled controller");
        let schema = task.schema();
        let mut c = Controller::compile(src, &schema)?;
        let mut e = env::RlbenchEnv::new(task);
        let (mut successes, mut steps) = (0, 0);
        for seed in 0..EPISODES {
            match env::run_episode(&mut c, &mut e, seed) {
                Ok(ep) => {
                    successes += usize::from(ep.success);
                    steps += ep.steps;
                }
                Err(err) => {
                    bar.suspend(|| println!("  {name}: episode {seed}, {err}"));
                    failures += 1;
                }
            }
            bar.inc(1);
        }
        bar.suspend(|| {
            println!(
                "  {name} on {} ({}): {successes}/{EPISODES} solved, {:.1} steps per episode",
                task.name(),
                task.group().name(),
                steps as f64 / EPISODES as f64
            )
        });
    }
    bar.finish_and_clear();
    Ok(failures)
}

/// A few hundred steps of RLingua-plus on PandaReach with the bundled
/// Reach controller as teacher (small networks, so it takes seconds).
fn guided_learning() -> Result<()> {
    use lingo::envs::panda::env::{ControlMode, PandaEnv, RewardType};
    use lingo::envs::panda::task::Task;
    use lingo::rl::config::{Algo, TrainConfig};
    use lingo::rl::Trainer;
    let schema = lingo::envs::schema("panda-reach").expect("bundled");
    let src = CONTROLLERS
        .iter()
        .find(|c| c.1 == "panda-reach")
        .expect("a bundled Reach controller")
        .2;
    let mut teacher = lingo::rl::panda::teacher(Task::Reach, Controller::compile(src, &schema)?)?;
    let mut env = PandaEnv::new(Task::Reach, RewardType::Sparse, ControlMode::EndEffector);
    let mut cfg = TrainConfig::for_algo(Algo::RlinguaPlus);
    cfg.td3.hidden = vec![64, 64];
    cfg.td3.batch_size = 64;
    cfg.rlingua.warm_start_episodes = 10;
    cfg.rlingua.warm_start_updates = 300;
    cfg.rlingua.warm_start_critic_updates = 300;
    cfg.steps = 300;
    cfg.eval_every = 1000;
    cfg.eval_episodes = 10;
    cfg.checkpoint_every = 0;
    let bar = super::output::bar(cfg.steps, "steps of RLingua-plus");
    let mut t = Trainer::new(cfg, &env)?;
    t.run(&mut env, Some(&mut teacher), &mut |t, _| {
        bar.set_position(t.env_steps());
        std::ops::ControlFlow::Continue(())
    })?;
    bar.finish_and_clear();
    let h = t.history();
    let (first, last) = (&h[0], &h[h.len() - 1]);
    println!(
        "\nRLingua-plus on PandaReach, the Reach controller as teacher (`lingo train`):\n  actor success {:.1} after cloning the controller, {:.1} after {} steps of TD3 with imitation; the controller acted {} steps",
        first.success,
        last.success,
        last.step,
        last.counters.controller_steps
    );
    Ok(())
}

/// Two reward programs on the MuJoCo robots, planned by predictive
/// sampling, each checked against its task.
fn planned_motions() -> Result<usize> {
    use lingo::envs::{mujoco::tasks, Robot};
    use lingo::mpc::{run_programs, PlannerSettings};
    const RUNS: &[(Robot, &str, &str)] = &[
        (
            Robot::Quadruped,
            "face-sunset",
            include_str!("../../examples/rewards/quadruped_face_sunset.rhai"),
        ),
        (
            Robot::Manipulator,
            "touch-apple",
            include_str!("../../examples/rewards/manipulator_touch_apple.rhai"),
        ),
    ];
    println!(
        "\nReward programs under model-predictive control (MuJoCo 3.17.0, predictive sampling):"
    );
    let mut failures = 0;
    const SECONDS: f64 = 2.0;
    // Tenths of a simulated second.
    let bar = super::output::bar(RUNS.len() as u64 * 20, "× 0.1 s planned");
    for (k, &(kind, task, src)) in RUNS.iter().enumerate() {
        let robot = kind.simulation();
        let task = tasks::task(task).expect("a bundled task");
        let plans = RewardProgram::compile(src, &robot.schema())?.run()?.plans;
        let (traj, stats) = run_programs(
            robot,
            &plans,
            Some(SECONDS),
            &PlannerSettings::for_task(task)?,
            0,
            |t| {
                bar.set_position(k as u64 * 20 + (t * 10.0) as u64);
                std::ops::ControlFlow::Continue(())
            },
        )?;
        let v = task.check(&traj)?;
        bar.suspend(|| {
            println!(
                "  {} on the {}: {} ({:.1} s simulated, real-time factor {:.2}) -> {}",
                task.example,
                robot.name(),
                v.measured,
                stats.simulated,
                stats.real_time_factor(),
                if v.success { "success" } else { "FAILED" }
            )
        });
        failures += usize::from(!v.success);
    }
    bar.finish_and_clear();
    Ok(failures)
}
