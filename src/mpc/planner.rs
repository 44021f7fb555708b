//! The planner interface and its settings.

use mujoco_rs::prelude::MjModel;
use serde::{Deserialize, Serialize};

use super::{Data, MpcError, Reward, SettingsError};
use crate::envs::Robot;

/// A receding-horizon planner: from the current state, improve the plan;
/// then say which controls to apply in a state. Predictive sampling
/// ([`PredictiveSampling`](super::sampling::PredictiveSampling)) and iLQG
/// ([`Ilqg`](super::ilqg::Ilqg)) implement it; the cross-entropy method
/// would implement the same calls.
pub trait Planner {
    /// One planning iteration from `state` under `reward`.
    fn iterate(&mut self, state: &Data, reward: &Reward) -> Result<(), MpcError>;
    /// The plan's controls in `state` (at its time) into `u`. A sampling
    /// planner reads only the time; a feedback policy reads the state too.
    fn action(&self, state: &Data, u: &mut [f64]);
    /// Return of the nominal plan at the last iteration (for reports).
    fn nominal_return(&self) -> f64;
    /// Physics steps taken in rollouts and derivatives so far.
    fn rollout_steps(&self) -> u64;
}

/// Which planner runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Predictive sampling: noisy spline candidates, the best kept.
    #[default]
    Sampling,
    /// iLQG: finite-difference derivatives, a backward pass, a line
    /// search, and a feedback policy.
    Ilqg,
}

/// Planner settings, readable from TOML. Every field has a
/// default per robot ([`PlannerSettings::for_robot`]); a TOML file may set
/// any subset.
///
/// ```
/// use lingo::envs::Robot;
/// use lingo::mpc::PlannerSettings;
/// let defaults = PlannerSettings::for_robot(Robot::Quadruped);
/// let s = defaults.with_toml("samples = 8\nhorizon = 0.2").unwrap();
/// assert_eq!(s.samples, 8);
/// assert_eq!(s.knots, defaults.knots);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerSettings {
    /// The planner: `"sampling"` or `"ilqg"`.
    pub method: Method,
    /// Rollouts per iteration, the unchanged nominal included.
    pub samples: usize,
    /// Spline knots over the horizon.
    pub knots: usize,
    /// Planning horizon (s).
    pub horizon: f64,
    /// Standard deviation of the knot noise, as a fraction of each
    /// control's range.
    pub noise: f64,
    /// Simulated time between planning iterations (s).
    pub control_interval: f64,
    /// iLQG only: the time each control is held in its plan (s), as MuJoCo
    /// MPC's `agent_timestep`; derivatives are taken once per such step.
    pub ilqg_step: f64,
    /// Worker threads for rollouts (0: one per core).
    pub threads: usize,
}

/// Each robot's default settings. The quadruped's horizon and few spline
/// points are close to MuJoCo MPC's quadruped task; the hand needs a
/// knot more and wider noise to find grasps.
pub const ROBOT_DEFAULTS: [(Robot, PlannerSettings); 2] = [
    (
        Robot::Quadruped,
        PlannerSettings {
            samples: 24,
            knots: 3,
            horizon: 0.35,
            noise: 0.04,
            control_interval: 0.02,
            ilqg_step: 0.01,
            threads: 0,
            method: Method::Sampling,
        },
    ),
    (
        Robot::Manipulator,
        PlannerSettings {
            samples: 24,
            knots: 4,
            horizon: 0.4,
            noise: 0.06,
            control_interval: 0.02,
            ilqg_step: 0.01,
            threads: 0,
            method: Method::Sampling,
        },
    ),
];

impl Default for PlannerSettings {
    fn default() -> Self {
        Self::for_robot(Robot::Quadruped)
    }
}

impl PlannerSettings {
    /// A robot's defaults, from [`ROBOT_DEFAULTS`].
    pub fn for_robot(robot: Robot) -> Self {
        ROBOT_DEFAULTS
            .iter()
            .find(|(r, _)| *r == robot)
            .map(|(_, s)| s.clone())
            .unwrap_or_else(|| ROBOT_DEFAULTS[0].1.clone())
    }

    /// A task's settings: its robot's defaults with the task's TOML on top.
    pub fn for_task(task: &crate::envs::mujoco::tasks::Task) -> Result<Self, MpcError> {
        Self::for_robot(task.robot).with_toml(task.planner)
    }

    /// These settings with the fields a TOML document sets replaced.
    pub fn with_toml(&self, text: &str) -> Result<Self, MpcError> {
        let over: toml::Table = toml::from_str(text).map_err(SettingsError::from)?;
        let mut table = toml::Table::try_from(self).map_err(SettingsError::from)?;
        for (k, v) in over {
            table.insert(k, v);
        }
        let s: Self = table.try_into().map_err(SettingsError::from)?;
        s.validate()?;
        Ok(s)
    }

    /// Reject settings the planner cannot use.
    pub fn validate(&self) -> Result<(), MpcError> {
        let bad = |field, rule| Err(SettingsError::OutOfRange { field, rule }.into());
        if self.samples < 1 {
            return bad("samples", "at least 1");
        }
        if self.knots < 2 {
            return bad("knots", "at least 2");
        }
        if !(self.horizon.is_finite() && self.horizon > 0.0) {
            return bad("horizon", "positive");
        }
        if !(self.noise.is_finite() && self.noise >= 0.0) {
            return bad("noise", "non-negative");
        }
        if !(self.control_interval.is_finite() && self.control_interval > 0.0) {
            return bad("control_interval", "positive");
        }
        if !(self.ilqg_step.is_finite() && self.ilqg_step > 0.0 && self.ilqg_step <= self.horizon) {
            return bad("ilqg_step", "positive and at most the horizon");
        }
        Ok(())
    }

    /// Reject settings, or a start, a planner cannot use on `model`: the
    /// settings must be valid and there must be one initial control per
    /// actuator.
    pub(super) fn validate_start(&self, model: &MjModel, initial: &[f64]) -> Result<(), MpcError> {
        self.validate()?;
        let nu = model.ffi().nu as usize;
        if initial.len() != nu {
            return Err(SettingsError::InitialControls {
                given: initial.len(),
                actuators: nu,
            }
            .into());
        }
        Ok(())
    }

    /// Worker threads to use.
    pub fn workers(&self) -> usize {
        match self.threads {
            0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
            n => n,
        }
        .min(self.samples)
    }
}
