//! TD3 and RLingua on small fixtures: learning, buffer routing, p_LLM
//! decay, the imitation term, resume, and controllers that fail.

use std::ops::ControlFlow;

use lingo::envs::panda::env::{ControlMode, PandaEnv, RewardType};
use lingo::envs::panda::task::Task;
use lingo::rl::config::{Algo, Mixing, TrainConfig};
use lingo::rl::point::PointEnv;
use lingo::rl::teacher::{Teacher, TeacherError};
use lingo::rl::trainer::{evaluate_with, Event, Stopped, EVAL_SEED_BASE};
use lingo::rl::{Env, Observation, Trainer};
use lingo::runtime::Controller;

fn small(algo: Algo, steps: u64) -> TrainConfig {
    shrink(TrainConfig::for_algo(algo), steps)
}

/// `cfg` with small networks and batches, `steps` long, no checkpoints.
fn shrink(mut cfg: TrainConfig, steps: u64) -> TrainConfig {
    cfg.steps = steps;
    cfg.td3.hidden = vec![64, 64];
    cfg.td3.batch_size = 64;
    cfg.eval_every = 500;
    cfg.eval_episodes = 10;
    cfg.checkpoint_every = 0;
    cfg.buffer_size = 100_000;
    cfg
}

/// RLingua-plus on the point task with only the warm start's stages
/// asked for: `episodes` demonstrations, `updates` cloning updates,
/// `dagger` DAgger rounds, no critic-only updates and no training steps.
fn warm_start_only(episodes: usize, updates: usize, dagger: usize) -> TrainConfig {
    let mut cfg = small(Algo::RlinguaPlus, 0);
    cfg.rlingua.warm_start_episodes = episodes;
    cfg.rlingua.warm_start_updates = updates;
    cfg.rlingua.dagger_rounds = dagger;
    cfg.rlingua.warm_start_critic_updates = 0;
    cfg
}

fn go(_: &Trainer, _: Event) -> ControlFlow<()> {
    ControlFlow::Continue(())
}

/// Full speed toward the goal: the point env's optimal policy.
fn toward(obs: &Observation, action: &mut [f64]) -> Result<(), TeacherError> {
    action[0] = ((obs.desired_goal[0] - obs.observation[0]) / 0.1).clamp(-1.0, 1.0);
    Ok(())
}

#[test]
fn td3_learns_the_point_task_to_near_optimal_return() {
    let mut env = PointEnv::default();
    let mut cfg = small(Algo::Td3, 4000);
    cfg.eval_every = 4000;
    cfg.eval_episodes = 20;
    cfg.seed = 1;
    let mut t = Trainer::new(cfg, &env).unwrap();
    assert_eq!(t.run(&mut env, None, &mut go).unwrap(), Stopped::Finished);
    let learned = t.history().last().unwrap().mean_return;
    let optimal: f64 = (0..20)
        .map(|k| PointEnv::optimal_return(EVAL_SEED_BASE + k))
        .sum::<f64>()
        / 20.0;
    let untrained = t.history()[0].mean_return;
    // Returns are negative distances summed over 20 steps.
    assert!(
        learned > optimal - 0.15 * optimal.abs().max(1.0),
        "learned {learned:.3}, optimal {optimal:.3}, untrained {untrained:.3}"
    );
}

#[test]
fn rlingua_routes_controller_steps_to_r_llm_and_decays_p_llm_per_step() {
    let mut env = PointEnv::default();
    let mut cfg = small(Algo::Rlingua, 400);
    cfg.rlingua.p_llm = 0.5;
    cfg.rlingua.anneal = 0.999;
    let mut t = Trainer::new(cfg, &env).unwrap();
    let mut teacher = toward;
    t.run(&mut env, Some(&mut teacher), &mut go).unwrap();
    let last = t.history().last().unwrap();
    let c = t.counters();
    assert_eq!(last.step, 400);
    assert_eq!(c.controller_steps as usize, last.llm_transitions);
    assert_eq!(last.rl_transitions + last.llm_transitions, 400);
    // About half the early steps, fewer later: between 20% and 50% overall.
    assert!(
        (80..200).contains(&c.controller_steps),
        "controller steps {}",
        c.controller_steps
    );
    assert!((t.p_llm() - 0.5 * 0.999_f64.powi(400)).abs() < 1e-12);
    // The imitation term ran and was measured.
    assert!(last.imitation_loss.is_finite());
    // Paper: one draw per step; critics only from R_RL.
    assert_eq!(t.config().rlingua.mixing, Mixing::Step);
    assert!(!t.config().rlingua.llm_for_critics);
}

#[test]
fn td3_uses_no_controller_and_rlingua_requires_one() {
    let mut env = PointEnv::default();
    let mut t = Trainer::new(small(Algo::Td3, 100), &env).unwrap();
    t.run(&mut env, None, &mut go).unwrap();
    assert_eq!(t.counters().controller_steps, 0);
    assert_eq!(t.history().last().unwrap().llm_transitions, 0);
    let mut t = Trainer::new(small(Algo::Rlingua, 100), &env).unwrap();
    let err = t.run(&mut env, None, &mut go).unwrap_err();
    assert!(err.to_string().contains("--controller"), "{err}");
}

#[test]
fn per_episode_mixing_hands_whole_episodes_to_the_controller() {
    let mut env = PointEnv::default();
    let mut cfg = small(Algo::RlinguaPlus, 600);
    cfg.rlingua.warm_start_episodes = 0;
    cfg.rlingua.anneal = 1.0;
    let mut t = Trainer::new(cfg, &env).unwrap();
    let mut teacher = toward;
    t.run(&mut env, Some(&mut teacher), &mut go).unwrap();
    let last = t.history().last().unwrap();
    // Episodes are 20 steps: each buffer holds whole episodes.
    assert_eq!(last.llm_transitions % 20, 0);
    assert_eq!(last.rl_transitions % 20, 0);
    assert!(last.llm_transitions > 0 && last.rl_transitions > 0);
}

/// Warm-start demonstrations only: where did the controller's 12
/// episodes (20 steps each) go?
fn demonstration_routing(imitate_successes: bool, teacher: &mut dyn Teacher) -> (usize, usize) {
    let mut env = PointEnv::default();
    let mut cfg = warm_start_only(12, 10, 0);
    cfg.rlingua.imitate_successes = imitate_successes;
    let mut t = Trainer::new(cfg, &env).unwrap();
    t.run(&mut env, Some(teacher), &mut go).unwrap();
    let first = &t.history()[0];
    (first.llm_transitions, first.rl_transitions)
}

#[test]
fn imitating_successes_sends_failed_controller_episodes_to_r_rl() {
    // Full speed away from the goal: every episode fails.
    let mut away = |obs: &Observation, action: &mut [f64]| {
        action[0] = -(obs.desired_goal[0] - obs.observation[0]).signum();
        Ok(())
    };
    assert_eq!(demonstration_routing(true, &mut away), (0, 240));
    assert_eq!(demonstration_routing(false, &mut away), (240, 0));
    // Every episode of the optimal controller succeeds, and is imitated.
    let mut best = toward;
    assert_eq!(demonstration_routing(true, &mut best), (240, 0));
}

#[test]
fn imitating_successes_needs_per_episode_mixing() {
    let mut cfg = small(Algo::RlinguaPlus, 100);
    cfg.rlingua.imitate_successes = true;
    cfg.rlingua.mixing = Mixing::Step;
    let err = cfg.validate().unwrap_err();
    assert!(err.to_string().contains("--mix episode"), "{err}");
}

#[test]
fn gradient_steps_run_that_many_updates_per_environment_step() {
    let mut env = PointEnv::default();
    let mut updates = Vec::new();
    for k in [1, 3] {
        let mut cfg = small(Algo::Td3, 300);
        cfg.gradient_steps = k;
        let mut t = Trainer::new(cfg, &env).unwrap();
        t.run(&mut env, None, &mut go).unwrap();
        updates.push(t.history().last().unwrap().counters.updates);
    }
    assert!(updates[0] > 0);
    assert_eq!(updates[1], 3 * updates[0]);
}

#[test]
fn the_imitation_term_pulls_the_actor_to_the_controller() {
    // With only the imitation term's warm start, the actor copies the
    // controller on the point task.
    let mut env = PointEnv::default();
    let mut cfg = warm_start_only(30, 1500, 0);
    cfg.eval_episodes = 20;
    let mut t = Trainer::new(cfg, &env).unwrap();
    let mut teacher = toward;
    t.run(&mut env, Some(&mut teacher), &mut go).unwrap();
    let cloned = t.history()[0].mean_return;
    let controller = evaluate_with(&mut env, 20, &mut toward).mean_return;
    assert!(
        cloned > controller - 0.2 * controller.abs(),
        "cloned {cloned:.3}, controller {controller:.3}"
    );
    assert_eq!(
        t.env_steps(),
        30 * 20,
        "warm-start steps count as env steps"
    );
}

#[test]
fn dagger_rounds_play_the_clone_and_let_the_controller_label_its_states() {
    let mut env = PointEnv::default();
    let cfg = warm_start_only(8, 200, 2);
    let mut t = Trainer::new(cfg, &env).unwrap();
    let mut labelled = 0;
    let mut teacher = |obs: &Observation, action: &mut [f64]| {
        labelled += 1;
        toward(obs, action)
    };
    t.run(&mut env, Some(&mut teacher), &mut go).unwrap();
    let first = &t.history()[0];
    // 8 demonstrations, then 2 rounds of 2 episodes (a quarter of 8),
    // 20 steps each; the rounds' transitions are the actor's.
    let (demo, dagger) = (8 * 20, 2 * 2 * 20);
    assert_eq!(t.env_steps(), (demo + dagger) as u64);
    assert_eq!(first.llm_transitions, demo);
    assert_eq!(first.rl_transitions, dagger);
    assert_eq!(first.counters.controller_steps, demo as u64);
    assert_eq!(t.labelled_states(), dagger);
    // The controller was asked once per demonstration step and once per
    // state the clone visited, and the clone, not the controller, acted.
    assert_eq!(labelled, demo + dagger);
}

/// Half speed toward the goal: a controller that succeeds, slowly.
fn halfway(obs: &Observation, action: &mut [f64]) -> Result<(), TeacherError> {
    toward(obs, action)?;
    action[0] *= 0.5;
    Ok(())
}

#[test]
fn a_residual_policy_starts_as_its_controller_and_clones_nothing() {
    let mut env = PointEnv::default();
    let mut cfg = warm_start_only(8, 200, 2);
    cfg.rlingua.residual = true;
    let mut t = Trainer::new(cfg, &env).unwrap();
    let mut teacher = halfway;
    t.run(&mut env, Some(&mut teacher), &mut go).unwrap();
    let first = &t.history()[0];
    let controller = evaluate_with(&mut env, 10, &mut halfway);
    // The actor's correction starts at exactly zero.
    assert_eq!(first.mean_return, controller.mean_return);
    assert_eq!(first.success, controller.success);
    // The demonstrations are played; no cloning, so no DAgger rounds.
    assert_eq!(t.env_steps(), 8 * 20);
    assert_eq!(first.rl_transitions, 0);
    assert_eq!(t.labelled_states(), 0);
}

#[test]
fn a_residual_policy_learns_to_correct_a_slow_controller() {
    let mut env = PointEnv::default();
    let mut cfg = small(Algo::RlinguaPlus, 3000);
    cfg.rlingua.residual = true;
    cfg.rlingua.imitation = 0.0;
    cfg.rlingua.warm_start_episodes = 10;
    cfg.rlingua.warm_start_critic_updates = 500;
    cfg.eval_every = 3000;
    cfg.eval_episodes = 20;
    cfg.seed = 1;
    let mut t = Trainer::new(cfg, &env).unwrap();
    let mut teacher = halfway;
    t.run(&mut env, Some(&mut teacher), &mut go).unwrap();
    let (start, end) = (&t.history()[0], t.history().last().unwrap());
    let optimal: f64 = (0..20)
        .map(|k| PointEnv::optimal_return(EVAL_SEED_BASE + k))
        .sum::<f64>()
        / 20.0;
    assert!(
        end.mean_return > start.mean_return + 0.5 * (optimal - start.mean_return),
        "controller {:.3}, learned {:.3}, optimal {optimal:.3}",
        start.mean_return,
        end.mean_return
    );
    // Evaluating it needs the controller it corrects.
    assert_eq!(t.evaluate(&mut env, 5, None).mean_length, 0.0);
}

#[test]
fn a_burn_in_trains_only_the_critics_until_its_step() {
    let mut env = PointEnv::default();
    let mut cfg = small(Algo::RlinguaPlus, 1000);
    cfg.rlingua.residual = true;
    cfg.rlingua.warm_start_episodes = 5;
    cfg.rlingua.warm_start_critic_updates = 0;
    cfg.rlingua.actor_from = 600;
    cfg.eval_every = 200;
    let mut t = Trainer::new(cfg, &env).unwrap();
    let mut teacher = halfway;
    t.run(&mut env, Some(&mut teacher), &mut go).unwrap();
    let controller = evaluate_with(&mut env, 10, &mut halfway);
    let held: Vec<_> = t.history()[1..].iter().filter(|p| p.step < 600).collect();
    let learning: Vec<_> = t.history().iter().filter(|p| p.step > 600).collect();
    assert!(held.len() >= 2 && !learning.is_empty());
    for p in &held {
        // The critics learn; the actor, and so the policy, is untouched.
        assert!(p.critic_loss.is_finite(), "step {}", p.step);
        assert!(p.actor_loss.is_nan() && p.imitation_loss.is_nan());
        assert_eq!(p.mean_return, controller.mean_return, "step {}", p.step);
    }
    assert!(learning.iter().all(|p| p.actor_loss.is_finite()));
}

#[test]
fn an_anchored_residual_is_pulled_to_no_correction_on_the_actors_own_states() {
    // No controller episodes (p_LLM 0, no warm start): R_LLM stays empty,
    // so only the anchor gives the imitation term rows, the actor's own
    // states, labelled by the controller.
    let mut env = PointEnv::default();
    let run = |anchor: bool, env: &mut PointEnv| {
        let mut cfg = small(Algo::RlinguaPlus, 800);
        cfg.rlingua.residual = true;
        cfg.rlingua.residual_anchor = anchor;
        cfg.rlingua.p_llm = 0.0;
        cfg.rlingua.warm_start_episodes = 0;
        cfg.rlingua.warm_start_critic_updates = 0;
        cfg.eval_every = 400;
        let mut t = Trainer::new(cfg, env).unwrap();
        let mut labels = 0;
        let mut teacher = |obs: &Observation, action: &mut [f64]| {
            labels += 1;
            halfway(obs, action)
        };
        t.run(env, Some(&mut teacher), &mut go).unwrap();
        let last = t.history().last().unwrap().clone();
        assert_eq!(last.llm_transitions, 0);
        (last, labels)
    };
    let (free, free_calls) = run(false, &mut env);
    let (anchored, anchored_calls) = run(true, &mut env);
    assert!(
        free.imitation_loss.is_nan(),
        "no rows to imitate without it"
    );
    assert!(anchored.imitation_loss.is_finite());
    // ‖correction‖² on the actor's states, each component within ±1.
    assert!(anchored.imitation_loss < 1.0, "{}", anchored.imitation_loss);
    // One controller call per imitation row on top of the free run's.
    assert!(anchored_calls > free_calls);
}

#[test]
fn a_residual_policy_is_an_rlingua_plus_switch() {
    let env = PointEnv::default();
    let mut cfg = small(Algo::Rlingua, 100);
    cfg.rlingua.residual = true;
    let err = Trainer::new(cfg, &env).unwrap_err().to_string();
    assert!(err.contains("rlingua-plus"), "{err}");
}

#[test]
fn resuming_a_checkpoint_gives_the_same_run() {
    let dir = tempdir();
    let path = dir.join("run.ckpt");
    let cfg = || {
        let mut cfg = small(Algo::RlinguaPlus, 1200);
        cfg.rlingua.warm_start_episodes = 2;
        cfg.rlingua.warm_start_updates = 20;
        cfg.rlingua.dagger_rounds = 1;
        cfg.rlingua.warm_start_critic_updates = 20;
        cfg.normalize_obs = true;
        cfg.eval_every = 300;
        cfg.checkpoint_every = 500;
        cfg
    };
    let mut env = PointEnv::default();
    let mut whole = Trainer::new(cfg(), &env).unwrap();
    whole.run(&mut env, Some(&mut toward), &mut go).unwrap();

    let mut first = Trainer::new(cfg(), &env).unwrap();
    let stopped = first
        .run(&mut env, Some(&mut toward), &mut |t, e| match e {
            Event::Checkpoint => {
                t.save(&path).unwrap();
                ControlFlow::Break(())
            }
            _ => ControlFlow::Continue(()),
        })
        .unwrap();
    assert_eq!(stopped, Stopped::Interrupted);
    drop(first);
    let mut resumed = Trainer::load(&path).unwrap();
    assert!(resumed.env_steps() >= 500 && resumed.env_steps() < 1200);
    resumed.run(&mut env, Some(&mut toward), &mut go).unwrap();
    // Debug text: NaN (no update yet at step 0) compares unequal to itself.
    assert_eq!(
        format!("{:?}", resumed.history()),
        format!("{:?}", whole.history())
    );
    assert_eq!(resumed.agent().actor(), whole.agent().actor());
}

#[test]
fn a_damaged_checkpoint_is_a_clear_error() {
    let dir = tempdir();
    let path = dir.join("bad.ckpt");
    std::fs::write(&path, b"not a checkpoint").unwrap();
    let err = Trainer::load(&path).unwrap_err().to_string();
    assert!(err.contains("not a lingo training checkpoint"), "{err}");
    let env = PointEnv::default();
    let t = Trainer::new(small(Algo::Td3, 10), &env).unwrap();
    t.save(&path).unwrap();
    let mut bytes = std::fs::read(&path).unwrap();
    bytes.truncate(bytes.len() / 2);
    std::fs::write(&path, bytes).unwrap();
    let err = Trainer::load(&path).unwrap_err().to_string();
    assert!(err.contains("damaged"), "{err}");
}

/// A controller that fails every third call falls back to the actor, and
/// the failures are counted.
#[test]
fn a_failing_controller_falls_back_to_the_actor_and_is_counted() {
    let mut env = PointEnv::default();
    let mut cfg = small(Algo::Rlingua, 300);
    cfg.rlingua.p_llm = 1.0;
    cfg.rlingua.anneal = 1.0;
    let mut t = Trainer::new(cfg, &env).unwrap();
    let mut calls = 0;
    let mut flaky = |obs: &Observation, a: &mut [f64]| {
        calls += 1;
        if calls % 3 == 0 {
            return Err(TeacherError::Other("boom".into()));
        }
        toward(obs, a)
    };
    t.run(&mut env, Some(&mut flaky), &mut go).unwrap();
    let c = t.counters();
    assert_eq!(c.controller_errors, 100);
    assert_eq!(c.controller_steps, 200);
    let last = t.history().last().unwrap();
    assert_eq!(last.rl_transitions, 100);
    assert!(t.last_controller_error().unwrap().contains("boom"));
}

/// A lingo controller whose output becomes NaN mid-episode, on the Panda.
#[test]
fn a_lingo_controller_returning_nan_is_reported_and_training_goes_on() {
    let schema = lingo::envs::schema("panda-reach").unwrap();
    let source = "fn controller(gripper_position, target_position) {
        let d = target_position - gripper_position;
        if gripper_position[2] > 0.1 { d * 0.0 / 0.0 } else { clip(d, -0.05, 0.05) }
    }";
    let c = Controller::compile(source, &schema).unwrap();
    let mut teacher = lingo::rl::panda::teacher(Task::Reach, c).unwrap();
    let mut env = PandaEnv::new(Task::Reach, RewardType::Sparse, ControlMode::EndEffector);
    let mut cfg = small(Algo::Rlingua, 120);
    cfg.rlingua.p_llm = 1.0;
    cfg.rlingua.anneal = 1.0;
    cfg.eval_episodes = 1;
    let mut t = Trainer::new(cfg, &env).unwrap();
    t.run(&mut env, Some(&mut teacher as &mut dyn Teacher), &mut go)
        .unwrap();
    let c = t.counters();
    assert!(c.controller_errors > 0, "{c:?}");
    assert_eq!(c.controller_errors + c.controller_steps, t.env_steps());
    let why = t.last_controller_error().unwrap();
    assert!(why.contains("controller error"), "{why}");
}

fn tempdir() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "lingo-rl-{}-{:?}",
        std::process::id(),
        std::thread::current().id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn clip_q_bounds_the_targets_by_the_envs_rewards_and_discount() {
    let env = PointEnv::default();
    let mut cfg = small(Algo::RlinguaPlus, 0);
    cfg.rlingua.clip_q = true;
    let gamma = f64::from(cfg.td3.gamma);
    let t = Trainer::new(cfg.clone(), &env).unwrap();
    // The point env's rewards lie in [−2, 0].
    let [lo, hi] = t.agent().q_bounds;
    assert!((f64::from(lo) + 2.0 / (1.0 - gamma)).abs() < 1e-3, "{lo}");
    assert_eq!(hi, 0.0);
    cfg.rlingua.clip_q = false;
    let t = Trainer::new(cfg, &env).unwrap();
    assert_eq!(t.agent().q_bounds, [f32::NEG_INFINITY, f32::INFINITY]);
}

/// The seam between MPC and RL: a MuJoCo robot under a bundled reward
/// program is an `rl::Env`, and TD3 trains on it (no learning target: a
/// few hundred steps prove the parts fit).
#[test]
fn td3_runs_on_the_quadruped_under_a_bundled_reward_program() {
    use lingo::envs::Robot;
    use lingo::rl::mujoco::MujocoEnv;
    let robot = Robot::Quadruped.simulation();
    let model = robot.load().unwrap();
    let src = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/rewards/quadruped_face_sunrise.rhai"
    ))
    .unwrap();
    let plans = lingo::runtime::RewardProgram::compile(&src, &robot.schema())
        .unwrap()
        .run()
        .unwrap()
        .plans;
    let mut env = MujocoEnv::new(robot, &model, &plans[0])
        .unwrap()
        .with_episode_steps(50);
    assert_eq!(env.action_dim(), 12);
    assert_eq!(env.observation_dim(), 19 + 18);
    let mut cfg = TrainConfig::for_algo(Algo::Td3);
    cfg.steps = 300;
    cfg.eval_every = 150;
    cfg.eval_episodes = 1;
    cfg.learning_starts = 100;
    cfg.buffer_size = 1_000;
    cfg.td3.hidden = vec![32, 32];
    let mut t = Trainer::new(cfg.clone(), &env).unwrap();
    assert_eq!(t.run(&mut env, None, &mut go).unwrap(), Stopped::Finished);
    assert_eq!(t.env_steps(), 300);
    assert_eq!(t.counters().env_failures, 0);
    assert!(t.counters().updates >= 150, "{:?}", t.counters());
    assert_eq!(t.history().len(), 3);
    for p in t.history() {
        assert!(p.mean_return.is_finite() && p.mean_return <= 0.0, "{p:?}");
        assert_eq!(p.mean_length, 50.0);
    }
    // Relabelling needs goals, and this env has none.
    cfg.her = true;
    let err = Trainer::new(cfg, &env).unwrap_err();
    assert!(err.to_string().contains("HER"), "{err}");
}

/// A shield that never lets the fingers open: the finger component of a
/// proposed action is held at or below zero.
const NEVER_OPEN: &str = "fn shield(proposed_action) {\n    let a = proposed_action;\n    a[3] = min(a[3], 0.0);\n    a\n}\n";

fn never_open() -> lingo::rl::shield::ControllerShield<lingo::envs::panda::binding::PandaBinding> {
    let schema = lingo::envs::schema("panda-pick-and-place-shield").unwrap();
    let program = Controller::compile(NEVER_OPEN, &schema).unwrap();
    lingo::rl::panda::shield(Task::PickAndPlace, program).unwrap()
}

#[test]
fn a_shield_changes_only_the_actions_that_break_its_rule() {
    use lingo::rl::shield::Shield;
    let mut env = PandaEnv::new(
        Task::PickAndPlace,
        RewardType::Sparse,
        ControlMode::EndEffector,
    );
    let obs = Env::reset(&mut env, 0);
    let mut shield = never_open();
    let mut opening = [0.2, -0.1, 0.3, 0.8];
    assert!(shield.apply(&obs, &mut opening).unwrap());
    assert_eq!(opening, [0.2, -0.1, 0.3, 0.0]);
    let mut closing = [0.2, -0.1, 0.3, -0.5];
    assert!(!shield.apply(&obs, &mut closing).unwrap());
    assert_eq!(closing, [0.2, -0.1, 0.3, -0.5]);
}

#[test]
fn training_with_a_shield_applies_it_to_the_actors_actions_and_counts_them() {
    let mut env = PandaEnv::new(
        Task::PickAndPlace,
        RewardType::Sparse,
        ControlMode::EndEffector,
    );
    let mut cfg = small(Algo::Td3, 300);
    cfg.learning_starts = 100;
    cfg.eval_every = 300;
    cfg.eval_episodes = 1;
    let mut t = Trainer::new(cfg, &env).unwrap();
    let mut shield = never_open();
    // Every action the env is given: the shield's.
    t.run_shielded(&mut env, None, Some(&mut shield), &mut go)
        .unwrap();
    let c = t.counters();
    // Random and noisy actions open the fingers about half the time.
    assert!(
        (60..=240).contains(&c.shield_interventions),
        "{} of 300",
        c.shield_interventions
    );
    assert_eq!(c.shield_errors, 0);
    // Without the shield, nothing is counted.
    let mut plain = Trainer::new(small(Algo::Td3, 100), &env).unwrap();
    plain.run(&mut env, None, &mut go).unwrap();
    assert_eq!(plain.counters().shield_interventions, 0);
}

/// An `rlbench-*` controller compiled for `task`.
fn rlbench_controller(task: lingo::envs::rlbench::Task) -> Controller {
    let src = std::fs::read_to_string(format!(
        "{}/examples/controllers/{}.rhai",
        env!("CARGO_MANIFEST_DIR"),
        task.name()
    ))
    .unwrap();
    Controller::compile(&src, &task.schema()).unwrap()
}

#[test]
fn an_rlbench_controller_teaches_through_normalised_actions() {
    use lingo::envs::rlbench::Task as Rl;
    use lingo::rl::rlbench::{teacher, LearningEnv};
    let task = Rl::OpenDrawer;
    let mut env = LearningEnv::new(task);
    // The teacher, seen through the learner's [-1, 1] actions, solves the
    // task as the controller does driving the env directly.
    let mut t = teacher(task, rlbench_controller(task)).unwrap();
    let r = evaluate_with(&mut env, 3, &mut t);
    assert_eq!(r.success, 1.0, "{r:?}");
    let mut action = [0.0; 7];
    let obs = env.reset(0);
    t.act(&obs, &mut action).unwrap();
    assert!(
        action.iter().all(|a| (-1.0..=1.0).contains(a)),
        "{action:?}"
    );
    assert!(action[6] == 1.0 || action[6] == -1.0);
}

#[test]
fn rlingua_trains_on_an_rlbench_task_with_the_papers_values() {
    use lingo::envs::rlbench::Task as Rl;
    use lingo::rl::rlbench::{teacher, LearningEnv};
    let task = Rl::PushButton;
    let mut env = LearningEnv::new(task);
    let mut cfg = TrainConfig::for_env(Algo::Rlingua, task.name()).unwrap();
    assert_eq!((cfg.td3.gamma, cfg.rlingua.anneal), (0.96, 0.999999));
    assert_eq!(
        TrainConfig::for_env(Algo::Td3, task.name())
            .unwrap()
            .td3
            .gamma,
        0.96
    );
    cfg = shrink(cfg, 120);
    cfg.learning_starts = 40;
    cfg.td3.hidden = vec![32, 32];
    cfg.td3.batch_size = 32;
    cfg.eval_every = 60;
    cfg.eval_episodes = 2;
    cfg.rlingua.p_llm = 0.5;
    let mut t = Trainer::new(cfg, &env).unwrap();
    let mut controller = teacher(task, rlbench_controller(task)).unwrap();
    t.run(&mut env, Some(&mut controller), &mut go).unwrap();
    let c = t.counters();
    // The run ends with the episode under way at its budget.
    assert!(t.history().last().unwrap().step >= 120);
    assert!(c.controller_steps > 20, "{c:?}");
    assert_eq!((c.controller_errors, c.env_failures), (0, 0), "{c:?}");
}

#[test]
fn the_bundled_shield_keeps_a_held_item_until_it_is_over_the_container() {
    use lingo::envs::rlbench::Task as Rl;
    use lingo::rl::rlbench::{shield, teacher, LearningEnv};
    use lingo::rl::shield::Shield;
    let task = Rl::PutItemInContainer;
    let src = std::fs::read_to_string(format!(
        "{}/examples/shields/put_item_in_container.rhai",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let schema = task.schema().shield().unwrap();
    let mut guard = shield(task, Controller::compile(&src, &schema).unwrap()).unwrap();
    let mut controller = teacher(task, rlbench_controller(task)).unwrap();
    let mut env = LearningEnv::new(task);
    let mut obs = env.reset(3);
    // Along the controller's own episode: its actions are never changed
    // (it releases only over the container), and an "open" proposed in
    // their place is refused only while the item is carried.
    let mut refused = Vec::new();
    loop {
        let mut action = [0.0; 7];
        controller.act(&obs, &mut action).unwrap();
        let mut own = action;
        assert!(
            !guard.apply(&obs, &mut own).unwrap(),
            "{action:?} → {own:?}"
        );
        let mut release = action;
        release[6] = 1.0;
        let changed = guard.apply(&obs, &mut release).unwrap();
        assert_eq!(release[..6], action[..6], "only the gripper is shielded");
        refused.push(changed);
        let step = env.step(&action).unwrap();
        if step.terminated || step.truncated {
            assert!(step.success);
            break;
        }
        obs = step.obs;
    }
    let carried = refused.iter().filter(|&&r| r).count();
    assert!(!refused[0], "nothing is held at the start");
    assert!(carried >= 3, "{refused:?}");
    assert!(
        !refused.last().unwrap(),
        "the release over the container passes"
    );
}
