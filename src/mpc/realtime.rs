//! The real-time mode, as MuJoCo MPC's agent runs: the simulation
//! advances at wall-clock speed on this thread while the planner iterates
//! on another, each time from a copy of the latest state; every physics
//! step applies the latest plan.
//!
//! Unlike [`run_programs`](super::run_programs), the result depends on how
//! fast the machine plans — how many iterations fit into a simulated
//! second — so it is not reproducible from the seed, by nature.

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use mujoco_rs::prelude::{MjData, MjModel};

use super::run::{rewards_of, Recorder, Schedule};
use super::{planner, planning_model_for, MpcError, PlannerSettings, Policy, RunStats};
use crate::envs::mujoco::{Data, MujocoRobot, Reward, Trajectory, STATE_INTEGRATION as STATE};
use crate::runtime::Plan;

/// [`run_realtime_from`] on a fresh simulation of `robot`, reset with
/// `seed`.
pub fn run_realtime(
    robot: &dyn MujocoRobot,
    plans: &[Plan],
    seconds: Option<f64>,
    settings: &PlannerSettings,
    seed: u64,
    progress: impl FnMut(f64) -> ControlFlow<()>,
) -> Result<(Trajectory, RunStats), MpcError> {
    let model = robot.load()?;
    let mut data = MjData::new(&model);
    robot.reset(&model, &mut data, seed);
    let initial = robot.initial_controls(&model)?;
    run_realtime_from(
        robot, &model, &mut data, &initial, plans, seconds, settings, seed, progress,
    )
}

/// Run `plans` in real time from the state in `data` (which is left where
/// the run ends, so a conversation can go on from it), holding `initial`
/// controls until the first plan is ready. Plan durations and `seconds`
/// count from `data`'s time, as in [`run_programs`](super::run_programs).
/// `progress` gets the simulated time at every control interval; returning
/// `ControlFlow::Break` stops the run there.
#[allow(clippy::too_many_arguments)] // the offline loop's arguments, plus the state to start from
pub fn run_realtime_from<'m>(
    robot: &dyn MujocoRobot,
    model: &'m MjModel,
    data: &mut Data<'m>,
    initial: &[f64],
    plans: &[Plan],
    seconds: Option<f64>,
    settings: &PlannerSettings,
    seed: u64,
    mut progress: impl FnMut(f64) -> ControlFlow<()>,
) -> Result<(Trajectory, RunStats), MpcError> {
    let planning = planning_model_for(robot, model, settings, plans);
    let mut planner = planner(&planning, settings, initial, seed)?;
    let rewards = rewards_of(robot, model, plans)?;
    let mut recorder = Recorder::new(robot, &rewards);
    let schedule = Schedule::new(plans, seconds);
    let t0 = data.time();
    let shared = Shared {
        latest: Mutex::new(MjData::new(model)),
        policy: Mutex::new(None),
        done: AtomicBool::new(false),
    };
    shared.publish(data);
    let (latest, policy, done) = (&shared.latest, &shared.policy, &shared.done);
    let mut stats = RunStats {
        max_lag: Some(0.0),
        ..RunStats::default()
    };
    let start = Instant::now();

    let outcome = std::thread::scope(|scope| {
        let planning_thread = scope.spawn(|| -> Result<(u64, u64), MpcError> {
            let mut state = MjData::new(model);
            let mut iterations = 0;
            let mut lookahead = settings
                .realtime_lookahead
                .then(|| Lookahead::new(model, initial));
            let result = loop {
                if done.load(Ordering::Relaxed) {
                    break Ok(());
                }
                {
                    let latest = latest.lock().unwrap_or_else(|e| e.into_inner());
                    if state.copy_state_from_data(&latest, STATE).is_err() {
                        break Err(MpcError::WorkerStopped);
                    }
                }
                if let Some(l) = &mut lookahead {
                    l.advance(&mut state);
                }
                let index = schedule.at(state.time() - t0);
                let began = Instant::now();
                if let Err(e) = planner.iterate(&state, &rewards[index]) {
                    break Err(e);
                }
                iterations += 1;
                if let Some(l) = &mut lookahead {
                    l.planned(planner.policy(), began.elapsed());
                }
                *policy.lock().unwrap_or_else(|e| e.into_inner()) = Some(planner.policy());
            };
            // The simulation thread stops at once when planning fails.
            done.store(true, Ordering::Relaxed);
            result.map(|()| (iterations, planner.rollout_steps()))
        });

        let simulated = simulate(
            SimLoop {
                model,
                data,
                initial,
                rewards: &rewards,
                interval: settings.control_interval,
                t0,
                schedule: &schedule,
                start,
            },
            &shared,
            &mut recorder,
            &mut stats,
            &mut progress,
        );
        done.store(true, Ordering::Relaxed);
        let planned = planning_thread
            .join()
            .unwrap_or(Err(MpcError::WorkerStopped));
        (simulated, planned)
    });
    let (simulated, planned) = outcome;
    simulated?;
    let (iterations, rollout_steps) = planned?;
    stats.iterations = iterations;
    stats.rollout_steps = rollout_steps;
    stats.simulated = data.time() - t0;
    stats.wall = start.elapsed();
    Ok((recorder.finish(), stats))
}

/// Where the simulation will be when the plan being made arrives: the
/// latest state stepped on the simulated model, under the latest plan,
/// for as long as the last iteration took. A plan starts from a state one
/// iteration old (67 ms with the hand's 24 candidates on two cores), and a
/// grip is won or lost in that time.
struct Lookahead<'p> {
    /// The plan the simulation is applying, and how long it took to make.
    last: Option<(Box<dyn Policy + 'p>, Duration)>,
    dt: f64,
    u: Vec<f64>,
}

impl<'p> Lookahead<'p> {
    fn new(model: &MjModel, initial: &[f64]) -> Self {
        Self {
            last: None,
            dt: model.opt().timestep,
            u: initial.to_vec(),
        }
    }

    fn planned(&mut self, policy: Box<dyn Policy + 'p>, took: Duration) {
        self.last = Some((policy, took));
    }

    /// Step `state` forward by the last iteration's duration (nothing
    /// before the first plan, when the simulation holds its controls).
    fn advance(&mut self, state: &mut Data) {
        let Some((policy, took)) = &self.last else {
            return;
        };
        let steps = (took.as_secs_f64() / self.dt).round() as usize;
        for _ in 0..steps {
            policy.action(state, &mut self.u);
            state.ctrl_mut().copy_from_slice(&self.u);
            state.step();
        }
    }
}

/// What the two threads share.
struct Shared<'p, 'm> {
    /// The simulation's latest state, which the planner copies.
    latest: Mutex<Data<'m>>,
    /// The latest plan, which the simulation applies.
    policy: Mutex<Option<Box<dyn Policy + 'p>>>,
    /// Set by either thread when the run is over.
    done: AtomicBool,
}

impl Shared<'_, '_> {
    /// Make `data`'s state the one the planner starts its next iteration
    /// from.
    fn publish(&self, data: &Data) {
        let mut latest = self.latest.lock().unwrap_or_else(|e| e.into_inner());
        // Same model, so the copy cannot fail.
        let _ = latest.copy_state_from_data(data, STATE);
    }
}

/// What the simulation loop steps, and when.
struct SimLoop<'a, 'd, 'm> {
    model: &'m MjModel,
    data: &'d mut Data<'m>,
    initial: &'a [f64],
    rewards: &'a [Reward],
    interval: f64,
    t0: f64,
    schedule: &'a Schedule,
    start: Instant,
}

/// Step the simulation at wall-clock speed until the schedule ends, the
/// planner stops, or `progress` says stop; record a row every control
/// interval.
fn simulate(
    sim: SimLoop,
    shared: &Shared,
    recorder: &mut Recorder,
    stats: &mut RunStats,
    progress: &mut impl FnMut(f64) -> ControlFlow<()>,
) -> Result<(), MpcError> {
    let SimLoop {
        model,
        data,
        initial,
        rewards,
        interval,
        t0,
        schedule,
        start,
    } = sim;
    let dt = model.opt().timestep;
    let mut u = initial.to_vec();
    let mut next_row = t0 + interval;
    while !schedule.done(data.time() - t0) {
        if shared.done.load(Ordering::Relaxed) {
            // The planner stopped; its error is the run's.
            return Ok(());
        }
        let wall = start.elapsed().as_secs_f64();
        let ahead = data.time() - t0 + dt - wall;
        if ahead > 0.0 {
            std::thread::sleep(Duration::from_secs_f64(ahead.min(dt)));
            continue;
        }
        stats.max_lag = Some(stats.max_lag.unwrap_or(0.0).max(-ahead));
        if let Some(p) = &*shared.policy.lock().unwrap_or_else(|e| e.into_inner()) {
            p.action(data, &mut u);
        }
        data.ctrl_mut().copy_from_slice(&u);
        data.step();
        shared.publish(data);
        if data.time() >= next_row - 1e-9 {
            next_row += interval;
            let index = schedule.at(data.time() - t0);
            recorder.record(model, data, index, &rewards[index])?;
            if progress(data.time() - t0).is_break() {
                stats.stopped = true;
                return Ok(());
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::envs::Robot;

    /// Every control at one value, whatever the state.
    struct Hold(f64);

    impl Policy for Hold {
        fn action(&self, _: &Data, u: &mut [f64]) {
            u.fill(self.0);
        }
    }

    #[test]
    fn the_lookahead_steps_the_state_under_the_last_plan_for_the_last_iterations_time() {
        let robot = Robot::Quadruped.simulation();
        let model = robot.load().unwrap();
        let mut start = MjData::new(&model);
        robot.reset(&model, &mut start, 0);
        let initial = robot.initial_controls(&model).unwrap();
        let mut lookahead = Lookahead::new(&model, &initial);

        // Before the first plan the state is left as it is.
        let mut state = MjData::new(&model);
        state.copy_state_from_data(&start, STATE).unwrap();
        lookahead.advance(&mut state);
        assert_eq!(state.time(), start.time());

        // 10 ms at the model's 2 ms step: five steps under the plan.
        lookahead.planned(Box::new(Hold(0.1)), Duration::from_millis(10));
        lookahead.advance(&mut state);
        let mut by_hand = MjData::new(&model);
        by_hand.copy_state_from_data(&start, STATE).unwrap();
        for _ in 0..5 {
            by_hand.ctrl_mut().fill(0.1);
            by_hand.step();
        }
        assert!((state.time() - by_hand.time()).abs() < 1e-12);
        assert_eq!(state.qpos(), by_hand.qpos());
        assert_eq!(state.qvel(), by_hand.qvel());
    }
}
