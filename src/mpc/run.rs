//! The receding-horizon loop: run the plans of one or more reward programs
//! in sequence on one simulation, and record the trajectory.

use std::ops::ControlFlow;
use std::time::{Duration, Instant};

use mujoco_rs::prelude::MjData;
use serde::Serialize;

use super::ilqg::Ilqg;
use super::sampling::PredictiveSampling;
use super::{Method, MpcError, Planner, PlannerSettings};
use crate::envs::mujoco::{MujocoRobot, Row, Trajectory};
use crate::runtime::Plan;

/// Figures of a run.
#[derive(Clone, Debug, Default, Serialize)]
pub struct RunStats {
    /// Planning iterations.
    pub iterations: u64,
    /// Physics steps in rollouts.
    pub rollout_steps: u64,
    /// Simulated seconds.
    pub simulated: f64,
    /// Wall-clock time spent.
    pub wall: Duration,
    /// `progress` stopped the run before its end (the trajectory holds
    /// what was simulated until then).
    pub stopped: bool,
}

impl RunStats {
    /// Simulated time over wall-clock time.
    pub fn real_time_factor(&self) -> f64 {
        self.simulated / self.wall.as_secs_f64().max(1e-9)
    }
}

/// Run `plans` in order on `robot`, each for its duration; the last one
/// continues until `seconds` of simulated time if that is longer (and a
/// shorter `seconds` cuts the sequence). `progress` gets the simulated time
/// after every planning step; returning `ControlFlow::Break` stops the run
/// there (Ctrl-C in `lingo mpc`), with what was simulated so far.
pub fn run_programs(
    robot: &dyn MujocoRobot,
    plans: &[Plan],
    seconds: Option<f64>,
    settings: &PlannerSettings,
    seed: u64,
    mut progress: impl FnMut(f64) -> ControlFlow<()>,
) -> Result<(Trajectory, RunStats), MpcError> {
    let model = robot.load()?;
    let mut data = MjData::new(&model);
    robot.reset(&model, &mut data, seed);
    let initial = robot.initial_controls(&model)?;
    let mut planner: Box<dyn Planner + '_> = match settings.method {
        Method::Sampling => Box::new(PredictiveSampling::new(
            &model,
            settings.clone(),
            &initial,
            seed,
        )?),
        Method::Ilqg => Box::new(Ilqg::new(&model, settings.clone(), &initial)?),
    };
    let rewards = plans
        .iter()
        .map(|p| robot.reward(&model, p))
        .collect::<Result<Vec<_>, _>>()?;
    let mut traj = Trajectory {
        metric_names: robot.metric_names(),
        ..Trajectory::default()
    };
    let columns: Vec<Vec<usize>> = rewards
        .iter()
        .map(|r| {
            r.terms()
                .iter()
                .map(
                    |t| match traj.term_names.iter().position(|n| *n == t.name) {
                        Some(i) => i,
                        None => {
                            traj.term_names.push(t.name.clone());
                            traj.term_names.len() - 1
                        }
                    },
                )
                .collect()
        })
        .collect();
    let dt = model.opt().timestep;
    let interval = (settings.control_interval / dt).round().max(1.0) as usize;
    let planned: f64 = plans.iter().map(|p| p.duration).sum();
    let total = seconds.unwrap_or(planned);
    let start = Instant::now();
    let mut stats = RunStats::default();
    let (mut metrics, mut values) = (Vec::new(), Vec::new());
    let mut u = vec![0.0; initial.len()];
    let mut plan_end = 0.0;
    for (index, reward) in rewards.iter().enumerate() {
        let last = index + 1 == rewards.len();
        plan_end += plans[index].duration;
        let until = if last { total } else { plan_end.min(total) };
        while data.time() < until - 1e-9 {
            planner.iterate(&data, reward)?;
            stats.iterations += 1;
            for _ in 0..interval {
                planner.action(&data, &mut u);
                data.ctrl_mut().copy_from_slice(&u);
                data.step();
            }
            if !data.qpos().iter().all(|q| q.is_finite()) {
                return Err(MpcError::Diverged { time: data.time() });
            }
            robot.metrics(&model, &data, &mut metrics);
            reward.eval_terms(&data, &mut values);
            let mut terms = vec![None; traj.term_names.len()];
            for (v, &c) in values.iter().zip(&columns[index]) {
                terms[c] = Some(*v);
            }
            traj.rows.push(Row {
                time: data.time(),
                plan: index,
                metrics: metrics.clone(),
                terms,
                qpos: data.qpos().to_vec(),
            });
            if progress(data.time()).is_break() {
                stats.stopped = true;
                break;
            }
        }
        if stats.stopped || data.time() >= total - 1e-9 {
            break;
        }
    }
    stats.rollout_steps = planner.rollout_steps();
    stats.simulated = data.time();
    stats.wall = start.elapsed();
    Ok((traj, stats))
}
