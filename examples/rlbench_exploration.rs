//! Random exploration on the RLBench-style tasks, as an untrained
//! learner's: uniform actions in [−1, 1] through the learner's view of
//! each task, counting the episodes that end with the task's object off
//! the table and those whose physics diverged.
//!
//! ```text
//! cargo run --release --example rlbench_exploration -- [EPISODES] [TASK...]
//! ```
//!
//! Prints one line per task: episodes solved, lost (the object left the
//! table), diverged (the env refused to go on) and run to the step
//! limit. A diverged episode is caught and reported by the env, never a
//! panic, but an explorer should meet none.

use lingo::envs::rlbench::{Task, TASKS};
use lingo::rl::rlbench::LearningEnv;
use lingo::rl::Env;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn main() {
    let mut args = std::env::args().skip(1);
    let episodes: u64 = args
        .next()
        .map_or(200, |n| n.parse().expect("EPISODES: a count"));
    let named: Vec<Task> = args
        .map(|n| Task::parse(&n).unwrap_or_else(|| panic!("{n}: not a task")))
        .collect();
    let tasks = if named.is_empty() {
        TASKS.to_vec()
    } else {
        named
    };
    for task in tasks {
        let mut env = LearningEnv::new(task);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let (mut solved, mut lost, mut diverged, mut limit) = (0, 0, 0, 0);
        for episode in 0..episodes {
            env.reset(episode);
            loop {
                let action: Vec<f64> = (0..7).map(|_| rng.random_range(-1.0..1.0)).collect();
                match env.step(&action) {
                    Ok(s) if s.success => solved += 1,
                    Ok(s) if s.terminated => lost += 1,
                    Ok(s) if s.truncated => limit += 1,
                    Ok(_) => continue,
                    Err(_) => diverged += 1,
                }
                break;
            }
        }
        println!(
            "{:<36} {episodes} episodes: solved {solved}, lost {lost}, diverged {diverged}, step limit {limit}",
            task.name()
        );
    }
}
