//! MuJoCo and MPC throughput, in one run: raw `mj_step` rate of each model
//! (one thread), the share of rollout time spent in the reward closure,
//! the planner's physics steps/s across its workers on the simulated model
//! (the rollout module's workload), and the full receding-horizon loop at
//! the default settings beside the previous defaults (every rollout on the
//! simulated model, predictive sampling), and for the hand with the
//! objects its program does not name held still: iterations/s and
//! real-time factor, with their ratio.
//!
//! `cargo bench --bench mpc [-- SECONDS]`; `bench/mujoco_rollout.py` runs
//! the same models through the `mujoco` Python package's rollout module
//! for the ratio.

use std::time::{Duration, Instant};

use mujoco_rs::prelude::MjData;

use lingo::envs::Robot;
use lingo::mpc::run_programs;
use lingo::mpc::sampling::PredictiveSampling;
use lingo::mpc::{Planner, PlannerSettings};
use lingo::runtime::RewardProgram;

const PROGRAMS: [(Robot, &str); 2] = [
    (
        Robot::Quadruped,
        "reset_reward(); set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], PI, ()); execute_plan(2);",
    ),
    (
        Robot::Manipulator,
        r#"reset_reward(); set_l2_distance_reward("palm", "apple"); execute_plan(2);"#,
    ),
];

/// `settings` as the defaults were before the planning model and the
/// cross-entropy method: every rollout on the simulated model, predictive
/// sampling with 24 candidates.
fn previous(settings: &PlannerSettings) -> PlannerSettings {
    settings
        .with_toml(
            "method = \"sampling\"\nsamples = 24\nplanning_timestep = 0.0\n\
             planning_cone = \"model\"\nplanning_condim = 0",
        )
        .expect("valid settings")
}

fn main() {
    let seconds: f64 = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(2.0);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("MuJoCo 3.17.0, {cores} core(s), {seconds} s of MPC per robot");
    println!(
        "{:12} {:>14} {:>14} {:>16} {:>12} {:>10} {:>8}",
        "robot", "mj_step/s (1t)", "reward share", "planner steps/s", "iter/s", "RTF", "ratio"
    );
    let mut full_loops = Vec::new();
    for (kind, source) in PROGRAMS {
        let robot = kind.simulation();
        let model = robot.load().expect("bundled model");
        let plans = RewardProgram::compile(source, &robot.schema())
            .expect("checks")
            .run()
            .expect("runs")
            .plans;
        let reward = robot.reward(&model, &plans[0]).expect("builds");

        // Raw stepping and the reward closure, timed apart, from the start
        // state holding the start controls.
        let mut data = MjData::new(&model);
        robot.reset(&model, &mut data, 0);
        let u = robot.initial_controls(&model).expect("a start pose");
        data.ctrl_mut().copy_from_slice(&u);
        let (mut stepping, mut rewarding) = (Duration::ZERO, Duration::ZERO);
        let steps = 20_000;
        let mut sink = 0.0;
        for _ in 0..steps {
            let t = Instant::now();
            data.step();
            let m = Instant::now();
            sink += reward.eval(&data);
            rewarding += m.elapsed();
            stepping += m - t;
        }
        std::hint::black_box(sink);
        let raw = steps as f64 / stepping.as_secs_f64();
        let share = rewarding.as_secs_f64() / (rewarding + stepping).as_secs_f64();

        // The planner's physics throughput on the rollout module's workload
        // (bench/mujoco_rollout.py): iterations from the start state.
        let settings = PlannerSettings::for_robot(kind);
        // On the simulated model, as the rollout module rolls out.
        let sampling = previous(&settings);
        let mut start = MjData::new(&model);
        robot.reset(&model, &mut start, 0);
        // A fresh planner per iteration, so every batch is noise around the
        // start controls, as in the script.
        let mut rollout_steps = 0;
        let mut elapsed = Duration::ZERO;
        for k in 0..21u64 {
            let mut planner =
                PredictiveSampling::new(&model, sampling.clone(), &u, k).expect("valid settings");
            let t = Instant::now();
            planner.iterate(&start, &reward).expect("finite");
            if k > 0 {
                // the first is a warm-up
                elapsed += t.elapsed();
                rollout_steps += planner.rollout_steps();
            }
        }
        let planner = rollout_steps as f64 / elapsed.as_secs_f64();

        // The whole receding-horizon loop, at the defaults and at the
        // defaults before the planning model and the cross-entropy method.
        // The ratio column is over the second.
        let mut loops = Vec::new();
        let mut variants = vec![
            ("defaults", settings.clone()),
            ("full model, sampling", previous(&settings)),
        ];
        if kind == Robot::Manipulator {
            // What touch-apple, place-box-upright and turn-on-faucet plan
            // with: the objects the program does not name held still.
            let held = settings
                .with_toml("planning_hold_unnamed = true")
                .expect("valid settings");
            variants.push(("unnamed objects held", held));
        }
        for (label, s) in variants {
            let (_, stats) = run_programs(robot, &plans, Some(seconds), &s, 0, |_| {
                std::ops::ControlFlow::Continue(())
            })
            .expect("runs");
            loops.push((label, stats));
        }
        let wall = loops[0].1.wall.as_secs_f64();
        println!(
            "{:12} {:>14.0} {:>13.1}% {:>16.0} {:>12.1} {:>10.2} {:>7.2}x",
            robot.name(),
            raw,
            100.0 * share,
            planner,
            loops[0].1.iterations as f64 / wall,
            loops[0].1.real_time_factor(),
            planner / raw,
        );
        full_loops.push((robot.name(), loops));
    }
    println!();
    println!("full MPC loop, {seconds} s, the same program and seed:");
    println!(
        "{:12} {:22} {:>8} {:>12} {:>8}",
        "robot", "settings", "RTF", "iter/sim s", "ratio"
    );
    for (name, loops) in &full_loops {
        let base = loops[1].1.real_time_factor();
        for (label, stats) in loops {
            println!(
                "{:12} {:22} {:>8.2} {:>12.1} {:>7.2}x",
                name,
                label,
                stats.real_time_factor(),
                stats.iterations_per_simulated_second(),
                stats.real_time_factor() / base,
            );
        }
    }
    println!("(planner steps/s: 20 first iterations from the start state on all workers, the rollout module's workload;");
    println!(" ratio: that over raw one-thread mj_step/s; iter/s and RTF: the full receding-horizon loop)");
}
