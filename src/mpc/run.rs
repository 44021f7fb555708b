//! The receding-horizon loop: run the plans of one or more reward programs
//! in sequence on one simulation, and record the trajectory.

use std::ops::ControlFlow;
use std::time::{Duration, Instant};

use mujoco_rs::prelude::{MjData, MjModel};
use serde::Serialize;

use super::{planner, planning_model_for, MpcError, PlannerSettings};
use crate::envs::mujoco::{Data, MujocoRobot, Reward, Row, Trajectory};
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
    /// Real-time runs only: how far, at worst, the simulation fell behind
    /// the wall clock (s) — near zero unless a physics step costs more than
    /// it simulates.
    pub max_lag: Option<f64>,
}

impl RunStats {
    /// Simulated time over wall-clock time.
    pub fn real_time_factor(&self) -> f64 {
        self.simulated / self.wall.as_secs_f64().max(1e-9)
    }

    /// Planning iterations per simulated second: how closely the plan
    /// follows the state (by construction one per control interval
    /// offline; in real time, as many as the machine manages).
    pub fn iterations_per_simulated_second(&self) -> f64 {
        self.iterations as f64 / self.simulated.max(1e-9)
    }
}

/// Which plan is in force when: plan `i` until the `i`-th end, the last
/// until the run's end.
pub(super) struct Schedule {
    ends: Vec<f64>,
    /// When the run ends (s).
    pub total: f64,
}

impl Schedule {
    /// `plans` in order; the last continues until `seconds` of simulated
    /// time if that is longer, and a shorter `seconds` cuts the sequence.
    pub fn new(plans: &[Plan], seconds: Option<f64>) -> Schedule {
        let mut end = 0.0;
        let mut ends: Vec<f64> = plans
            .iter()
            .map(|p| {
                end += p.duration;
                end
            })
            .collect();
        let total = seconds.unwrap_or(end);
        if let Some(last) = ends.last_mut() {
            *last = total;
        }
        Schedule { ends, total }
    }

    /// The plan in force at time `t`.
    pub fn at(&self, t: f64) -> usize {
        self.ends
            .iter()
            .position(|&end| t < end.min(self.total) - 1e-9)
            .unwrap_or(self.ends.len().saturating_sub(1))
    }

    /// Whether the run is over at time `t`.
    pub fn done(&self, t: f64) -> bool {
        t >= self.total - 1e-9
    }
}

/// One reward per plan.
pub(super) fn rewards_of(
    robot: &dyn MujocoRobot,
    model: &MjModel,
    plans: &[Plan],
) -> Result<Vec<Reward>, MpcError> {
    Ok(plans
        .iter()
        .map(|p| robot.reward(model, p))
        .collect::<Result<Vec<_>, _>>()?)
}

/// A trajectory recording the rewards' terms and the robot's metrics.
pub(super) struct Recorder<'a> {
    robot: &'a dyn MujocoRobot,
    traj: Trajectory,
    /// Per plan, the trajectory column of each of its terms.
    columns: Vec<Vec<usize>>,
    metrics: Vec<f64>,
    values: Vec<f64>,
}

impl<'a> Recorder<'a> {
    pub fn new(robot: &'a dyn MujocoRobot, rewards: &[Reward]) -> Self {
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
        Recorder {
            robot,
            traj,
            columns,
            metrics: Vec::new(),
            values: Vec::new(),
        }
    }

    /// A row for `data` under plan `index` (whose reward is `reward`); an
    /// error if the state is no longer finite.
    pub fn record(
        &mut self,
        model: &MjModel,
        data: &Data,
        index: usize,
        reward: &Reward,
    ) -> Result<(), MpcError> {
        if !data.qpos().iter().all(|q| q.is_finite()) {
            return Err(MpcError::Diverged { time: data.time() });
        }
        self.robot.metrics(model, data, &mut self.metrics);
        reward.eval_terms(data, &mut self.values);
        let mut terms = vec![None; self.traj.term_names.len()];
        for (v, &c) in self.values.iter().zip(&self.columns[index]) {
            terms[c] = Some(*v);
        }
        self.traj.rows.push(Row {
            time: data.time(),
            plan: index,
            metrics: self.metrics.clone(),
            terms,
            qpos: data.qpos().to_vec(),
        });
        Ok(())
    }

    pub fn finish(self) -> Trajectory {
        self.traj
    }
}

/// Run `plans` in order on `robot`, each for its duration; the last one
/// continues until `seconds` of simulated time if that is longer (and a
/// shorter `seconds` cuts the sequence). `progress` gets the simulated time
/// after every planning step; returning `ControlFlow::Break` stops the run
/// there (Ctrl-C in `lingo mpc`), with what was simulated so far.
///
/// The loop alternates: one planning iteration from the current state,
/// then one control interval of the plan on the simulated model. The same
/// seed gives the same trajectory, whatever the thread count.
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
    let planning = planning_model_for(robot, &model, settings, plans);
    let mut planner = planner(&planning, settings, &initial, seed)?;
    let rewards = rewards_of(robot, &model, plans)?;
    let mut recorder = Recorder::new(robot, &rewards);
    let schedule = Schedule::new(plans, seconds);
    let dt = model.opt().timestep;
    let interval = (settings.control_interval / dt).round().max(1.0) as usize;
    let start = Instant::now();
    let mut stats = RunStats::default();
    let mut u = vec![0.0; initial.len()];
    while !schedule.done(data.time()) {
        let index = schedule.at(data.time());
        planner.iterate(&data, &rewards[index])?;
        stats.iterations += 1;
        for _ in 0..interval {
            planner.action(&data, &mut u);
            data.ctrl_mut().copy_from_slice(&u);
            data.step();
        }
        recorder.record(&model, &data, index, &rewards[index])?;
        if progress(data.time()).is_break() {
            stats.stopped = true;
            break;
        }
    }
    stats.rollout_steps = planner.rollout_steps();
    stats.simulated = data.time();
    stats.wall = start.elapsed();
    Ok((recorder.finish(), stats))
}
