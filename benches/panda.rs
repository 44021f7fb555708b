//! Env steps per second on the rapier Panda tasks with random actions
//! (resets included), on one thread and with one env per core.
//!
//! `cargo bench --bench panda [-- STEPS] [ENV...] [--one-thread]`;
//! `bench/panda_gym_speed.py` runs this and panda_gym in turn, env by env,
//! and prints the ratios.

use std::time::Instant;

use lingo::envs::panda::env::{ControlMode, PandaEnv, RewardType};
use lingo::envs::panda::task::{Task, TASKS};

#[path = "../tests/common/noise.rs"]
mod noise;
use noise::Noise;

fn run(task: Task, steps: usize, seed: u64) -> f64 {
    let mut env = PandaEnv::new(task, RewardType::Sparse, ControlMode::EndEffector);
    let mut noise = Noise(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
    let mut episode = seed * 1000;
    env.reset(Some(episode));
    let mut action = vec![0.0; env.action_dim()];
    let start = Instant::now();
    for _ in 0..steps {
        action.iter_mut().for_each(|a| *a = noise.next());
        match env.step(&action) {
            Ok(s) if !(s.terminated || s.truncated) => {}
            _ => {
                episode += 1;
                env.reset(Some(episode));
            }
        }
    }
    steps as f64 / start.elapsed().as_secs_f64()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let steps: usize = args.iter().find_map(|a| a.parse().ok()).unwrap_or(2000);
    let only: Vec<&String> = args.iter().filter(|a| a.starts_with("Panda")).collect();
    let one_thread = args.iter().any(|a| a == "--one-thread");
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("steps/s with random actions and resets, {steps} steps per env, {cores} core(s)");
    if one_thread {
        println!("{:20} {:>12}", "env", "one thread");
    } else {
        println!(
            "{:20} {:>12} {:>22}",
            "env",
            "one thread",
            format!("{cores} envs, {cores} threads")
        );
    }
    for task in TASKS {
        if !only.is_empty() && !only.iter().any(|e| *e == task.env_name()) {
            continue;
        }
        let one = run(task, steps, 1);
        if one_thread {
            println!("{:20} {:>12.0}", task.env_name(), one);
            continue;
        }
        let start = Instant::now();
        std::thread::scope(|s| {
            for k in 0..cores {
                s.spawn(move || run(task, steps, 2 + k as u64));
            }
        });
        let all = (steps * cores) as f64 / start.elapsed().as_secs_f64();
        println!("{:20} {:>12.0} {:>22.0}", task.env_name(), one, all);
    }
}
