//! TD3 gradient updates per second (actor + twin critics, batch 256) for
//! [256, 256] and [400, 300] networks on one and two threads, the GFLOP/s
//! they reach next to plain GEMMs of the same shapes, and end-to-end
//! environment steps per second while training on PandaPickAndPlace.
//!
//! `cargo bench --bench rl [-- UPDATES]`

use std::time::Instant;

use lingo::envs::panda::env::{ControlMode, PandaEnv, RewardType};
use lingo::envs::panda::task::Task;
use lingo::rl::config::{Algo, TrainConfig};
use lingo::rl::nn::gemm;
use lingo::rl::replay::Batch;
use lingo::rl::td3::{Td3, Td3Config};
use lingo::rl::Trainer;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// PandaPickAndPlace: 19 observation + 3 achieved + 3 desired; 4 actions.
const OBS: usize = 25;
const ACT: usize = 4;
const BATCH: usize = 256;

/// The GEMM shapes (m, k, n, a transposed, b transposed) of one layer
/// stack's forward pass, weight gradients and input gradients.
fn layer_shapes(sizes: &[usize], forward: bool, dw: bool, dx_first: bool) -> Vec<Shape> {
    let mut v = Vec::new();
    for (l, w) in sizes.windows(2).enumerate() {
        let (i, o) = (w[0], w[1]);
        if forward {
            v.push((BATCH, i, o, false, false));
        }
        if dw {
            v.push((i, BATCH, o, true, false));
        }
        if l > 0 || dx_first {
            v.push((BATCH, o, i, false, true));
        }
    }
    v
}

type Shape = (usize, usize, usize, bool, bool);

/// Every GEMM of two TD3 updates (one with the delayed actor update).
fn update_shapes(hidden: &[usize]) -> Vec<Shape> {
    let sizes = |i: usize, o: usize| [vec![i], hidden.to_vec(), vec![o]].concat();
    let (actor, critic) = (sizes(OBS, ACT), sizes(OBS + ACT, 1));
    let fwd = |s: &[usize]| {
        s.windows(2)
            .map(|w| (BATCH, w[0], w[1], false, false))
            .collect::<Vec<_>>()
    };
    let mut v = Vec::new();
    for k in 0..2 {
        v.extend(fwd(&actor));
        v.extend(fwd(&critic));
        v.extend(fwd(&critic));
        for _ in 0..2 {
            v.extend(layer_shapes(&critic, true, true, false));
        }
        if k == 1 {
            v.extend(layer_shapes(&critic, true, false, true));
            v.extend(layer_shapes(&actor, true, true, false));
        }
    }
    v
}

fn flops(shapes: &[Shape]) -> f64 {
    shapes
        .iter()
        .map(|&(m, k, n, _, _)| 2.0 * (m * k * n) as f64)
        .sum()
}

fn random_batch(rng: &mut ChaCha8Rng) -> Batch {
    let mut v = |n: usize| {
        (0..n)
            .map(|_| rng.random_range(-1.0..1.0))
            .collect::<Vec<f32>>()
    };
    Batch {
        n: BATCH,
        obs: v(BATCH * OBS),
        act: v(BATCH * ACT),
        rew: v(BATCH),
        next_obs: v(BATCH * OBS),
        done: vec![0.0; BATCH],
        ..Batch::default()
    }
}

/// Updates per second of TD3 with `hidden` layers on `threads` threads.
fn updates_per_second(hidden: &[usize], threads: usize, updates: usize) -> f64 {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool");
    pool.install(|| {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let cfg = Td3Config {
            hidden: hidden.to_vec(),
            ..Td3Config::default()
        };
        let mut agent = Td3::new(cfg, OBS, ACT, &mut rng);
        let batch = random_batch(&mut rng);
        for _ in 0..10 {
            agent.update(&batch, None, &mut rng);
        }
        let start = Instant::now();
        for _ in 0..updates {
            agent.update(&batch, None, &mut rng);
        }
        updates as f64 / start.elapsed().as_secs_f64()
    })
}

/// GFLOP/s of the update's GEMMs alone: on one thread, and on two with
/// each thread doing half the list.
fn plain_gemm(shapes: &[Shape], threads: usize, reps: usize) -> f64 {
    let max = shapes
        .iter()
        .map(|&(m, k, n, _, _)| m * k.max(n) + k * n + m * n)
        .max()
        .unwrap();
    let run = || {
        let a = vec![0.5_f32; max];
        let b = vec![0.25_f32; max];
        let mut c = vec![0.0_f32; max];
        let start = Instant::now();
        for _ in 0..reps {
            for &(m, k, n, at, bt) in shapes {
                gemm(m, k, n, &a, at, &b, bt, &mut c, 1.0);
            }
        }
        start.elapsed().as_secs_f64()
    };
    let secs = if threads == 1 {
        run()
    } else {
        std::thread::scope(|s| {
            let handles: Vec<_> = (0..threads).map(|_| s.spawn(run)).collect();
            handles
                .into_iter()
                .map(|h| h.join().unwrap())
                .fold(0.0, f64::max)
        })
    };
    flops(shapes) * reps as f64 * threads as f64 / secs / 1e9
}

/// Environment steps per second of a TD3 run on PandaPickAndPlace, after
/// learning starts (one update per step).
fn training_steps_per_second(hidden: &[usize], steps: u64) -> (f64, f64) {
    let mut env = PandaEnv::new(
        Task::PickAndPlace,
        RewardType::Sparse,
        ControlMode::EndEffector,
    );
    let mut cfg = TrainConfig::for_algo(Algo::Td3);
    cfg.td3.hidden = hidden.to_vec();
    cfg.learning_starts = 0;
    cfg.steps = steps;
    cfg.eval_every = u64::MAX / 2;
    cfg.eval_episodes = 0;
    cfg.checkpoint_every = 0;
    let mut t = Trainer::new(cfg, &env).expect("valid config");
    let start = Instant::now();
    t.run(&mut env, None, &mut |_, _| {
        std::ops::ControlFlow::Continue(())
    })
    .expect("training runs");
    let with = steps as f64 / start.elapsed().as_secs_f64();
    // The env alone, for the share training takes.
    let start = Instant::now();
    env.reset(Some(0));
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for k in 0..steps {
        let a: Vec<f64> = (0..4).map(|_| rng.random_range(-1.0..1.0)).collect();
        match env.step(&a) {
            Ok(s) if !(s.terminated || s.truncated) => {}
            _ => {
                env.reset(Some(k));
            }
        }
    }
    (with, steps as f64 / start.elapsed().as_secs_f64())
}

fn main() {
    let updates: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(300);
    println!("TD3 updates (actor every 2nd, twin critics), batch {BATCH}, PandaPickAndPlace shapes, {updates} updates");
    println!(
        "{:12} {:>8} {:>10} {:>8} {:>10} {:>12} {:>9}",
        "nets", "threads", "updates/s", "GFLOP", "GFLOP/s", "GEMM GFLOP/s", "of GEMM"
    );
    for hidden in [[256, 256], [400, 300]] {
        let shapes = update_shapes(&hidden);
        let per_update = flops(&shapes) / 2.0;
        for threads in [1, 2] {
            let ups = updates_per_second(&hidden, threads, updates);
            let achieved = ups * per_update / 1e9;
            let limit = plain_gemm(&shapes, threads, (updates / 10).max(5));
            println!(
                "{:12} {:>8} {:>10.1} {:>8.3} {:>10.1} {:>12.1} {:>8.0}%",
                format!("{hidden:?}"),
                threads,
                ups,
                per_update / 1e9,
                achieved,
                limit,
                100.0 * achieved / limit
            );
        }
    }
    let steps = (updates as u64 * 4).max(400);
    println!(
        "\nend to end: TD3 training on PandaPickAndPlace, one update per env step, {steps} steps"
    );
    for hidden in [[256, 256], [400, 300]] {
        let (with, env_only) = training_steps_per_second(&hidden, steps);
        println!(
            "{:12} {:>8.1} steps/s training   ({:.0} steps/s env alone)",
            format!("{hidden:?}"),
            with,
            env_only
        );
    }
}
