//! The planner interface and its settings.

use mujoco_rs::prelude::MjModel;
use serde::{Deserialize, Serialize};

use super::cross_entropy::CrossEntropy;
use super::ilqg::Ilqg;
use super::sampling::PredictiveSampling;
use super::spline::Spline;
use super::{Data, MpcError, Reward, SettingsError};
use crate::envs::mujoco::{MujocoRobot, RewardProfile};
use crate::envs::Robot;
use crate::runtime::Plan;

/// A receding-horizon planner: from the current state, improve the plan;
/// then say which controls to apply in a state. Predictive sampling
/// ([`PredictiveSampling`]), the cross-entropy method ([`CrossEntropy`])
/// and iLQG ([`Ilqg`]) implement it.
///
/// `'m` is the planning model's lifetime: a [`Policy`] taken from the
/// planner may refer to it, and outlives the planner's next iteration.
pub trait Planner<'m> {
    /// One planning iteration from `state` under `reward`. `state` may
    /// belong to another model of the same layout: the simulated model,
    /// when the planner plans on a coarser one ([`planning_model`]).
    fn iterate(&mut self, state: &Data, reward: &Reward) -> Result<(), MpcError>;
    /// The plan's controls in `state` (at its time) into `u`. A sampling
    /// planner reads only the time; a feedback policy reads the state too.
    fn action(&self, state: &Data, u: &mut [f64]);
    /// The current plan, detached, for another thread to apply while this
    /// planner goes on iterating (the real-time mode).
    fn policy(&self) -> Box<dyn Policy + 'm>;
    /// Return of the nominal plan at the last iteration (for reports).
    fn nominal_return(&self) -> f64;
    /// Physics steps taken in rollouts and derivatives so far.
    fn rollout_steps(&self) -> u64;
}

/// A plan's controls as a function of the state, detached from the
/// planner that made it.
pub trait Policy: Send {
    /// The controls in `state` (at its time) into `u`.
    fn action(&self, state: &Data, u: &mut [f64]);
}

impl Policy for Spline {
    fn action(&self, state: &Data, u: &mut [f64]) {
        self.eval(state.time(), u);
    }
}

/// The planner `settings.method` names, planning on `model` from a nominal
/// that holds `initial`.
pub fn planner<'m>(
    model: &'m MjModel,
    settings: &PlannerSettings,
    initial: &[f64],
    seed: u64,
) -> Result<Box<dyn Planner<'m> + Send + 'm>, MpcError> {
    Ok(match settings.method {
        Method::Sampling => Box::new(PredictiveSampling::new(
            model,
            settings.clone(),
            initial,
            seed,
        )?),
        Method::Cem => Box::new(CrossEntropy::new(model, settings.clone(), initial, seed)?),
        Method::Ilqg => Box::new(Ilqg::new(model, settings.clone(), initial)?),
    })
}

/// The model the planner rolls out on: the simulated model, with the
/// settings' planning time step if they set one. Only options and
/// per-element parameters change, never the layout, so a state copies
/// from one to the other.
///
/// MuJoCo MPC plans on a model that may differ from the one it controls;
/// here the differences are the time step, the friction cone and the
/// contacts' dimensionality ([`planning_model_for`] adds the objects a
/// program leaves alone). Doubling
/// the step halves a rollout's steps; with the hand gripping, the elliptic
/// cone's Hessian update is 41% of a step (`perf`, lift-apple), which a
/// pyramidal cone does without (BENCHMARKS.md, "MPC in real time").
pub fn planning_model(model: &MjModel, settings: &PlannerSettings) -> MjModel {
    use mujoco_rs::mujoco_c::mjtCone;
    let mut planning = model.clone();
    if settings.planning_timestep > 0.0 {
        planning.opt_mut().timestep = settings.planning_timestep;
    }
    match settings.planning_cone {
        Cone::Model => {}
        Cone::Pyramidal => planning.opt_mut().cone = mjtCone::mjCONE_PYRAMIDAL as i32,
        Cone::Elliptic => planning.opt_mut().cone = mjtCone::mjCONE_ELLIPTIC as i32,
    }
    if settings.planning_condim > 0 {
        let cap = settings.planning_condim as i32;
        // SAFETY: every value written is a valid contact dimensionality
        // (1, 3, 4 or 6, checked by `validate`), which is what MuJoCo
        // indexes by.
        for c in unsafe { planning.geom_condim_mut() } {
            *c = (*c).min(cap);
        }
    }
    planning
}

/// [`planning_model`] for a program's `plans` on `robot`: with
/// `planning_hold_unnamed`, the objects no plan names are held still
/// ([`MujocoRobot::hold_unnamed_objects`]).
pub fn planning_model_for(
    robot: &dyn MujocoRobot,
    model: &MjModel,
    settings: &PlannerSettings,
    plans: &[Plan],
) -> MjModel {
    let mut planning = planning_model(model, settings);
    if settings.planning_hold_unnamed {
        robot.hold_unnamed_objects(&mut planning, plans);
    }
    planning
}

/// The friction cone the planning model uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Cone {
    /// The simulated model's own.
    #[default]
    Model,
    /// Pyramidal: the cheap one.
    Pyramidal,
    /// Elliptic.
    Elliptic,
}

/// Which planner runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Predictive sampling: noisy spline candidates, the best kept.
    #[default]
    Sampling,
    /// The cross-entropy method: candidates drawn around a mean spline
    /// whose spread shrinks to that of the best few (the elites).
    Cem,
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
    /// The planner: `"sampling"`, `"cem"` or `"ilqg"`.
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
    /// The planning model's time step (s); 0 plans on the simulated
    /// model's own ([`planning_model`]).
    pub planning_timestep: f64,
    /// The planning model's friction cone: `"model"` (the simulated
    /// model's own), `"pyramidal"` or `"elliptic"`.
    pub planning_cone: Cone,
    /// The planning model's largest contact dimensionality: 0 keeps the
    /// simulated model's; 3 drops torsional and rolling friction (condim
    /// 6 and 4), 1 all friction.
    pub planning_condim: usize,
    /// Hold still in the planning model the loose objects that no plan of
    /// the program names: weightless, touching nothing but the robot, so
    /// rollouts skip their resting contacts
    /// ([`MujocoRobot::hold_unnamed_objects`]).
    pub planning_hold_unnamed: bool,
    /// Real-time mode only: start each iteration from the latest state
    /// advanced, under the latest plan, by the wall time the previous
    /// iteration took, so that a plan is made for the state it will be
    /// applied in rather than the one it was started from. On for both
    /// robots: stand-on-hind-legs went from 5 to 9 of 10 seeds with it,
    /// spin-with-lifted-paws 3 to 5, lift-apple 0 to 2, open-drawer 1 to 3
    /// (BENCHMARKS.md, "MPC in real time").
    pub realtime_lookahead: bool,
    /// Cross-entropy only: candidates the next mean and spread are taken
    /// from.
    pub elites: usize,
    /// Cross-entropy only: the smallest spread, as a fraction of each
    /// control's range, so the search never stops exploring.
    pub min_noise: f64,
    /// Worker threads for rollouts (0: one per core).
    pub threads: usize,
}

/// Each robot's default settings. The quadruped's horizon and few spline
/// points are close to MuJoCo MPC's quadruped task; the hand needs a
/// knot more and wider noise to find grasps.
///
/// Both plan on a 4 ms step, twice the simulated one. The hand's planning
/// model also has pyramidal friction cones and no torsional or rolling
/// friction: with the hand gripping, the elliptic cone's Hessian update was
/// 41% of a step. Neither holds still the objects a program does not
/// name (`planning_hold_unnamed`): on the hand, whose resting objects are
/// 40 of the 53 constraint rows of a plan for the apple, that runs the
/// loop 1.3-1.4x faster but solved lift-apple, flip-box and open-drawer
/// in 6, 7 and 5 of 10 seeds where every object loose solves them in 8,
/// 9 and 8; the tasks it does not hurt turn it on. The hand samples 16 candidates, not 24. Predictive
/// sampling stays the method: the cross-entropy method with 16 candidates
/// lifted the apple in 0 of 2 seeds where sampling with 16 lifts it in
/// both (BENCHMARKS.md, "MPC in real time").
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
            planning_timestep: 0.004,
            planning_cone: Cone::Model,
            planning_condim: 0,
            planning_hold_unnamed: false,
            realtime_lookahead: true,
            elites: 4,
            min_noise: 0.01,
            threads: 0,
            method: Method::Sampling,
        },
    ),
    (
        Robot::Manipulator,
        PlannerSettings {
            samples: 16,
            knots: 4,
            horizon: 0.4,
            noise: 0.06,
            control_interval: 0.02,
            ilqg_step: 0.01,
            planning_timestep: 0.004,
            planning_cone: Cone::Pyramidal,
            planning_condim: 3,
            planning_hold_unnamed: false,
            realtime_lookahead: true,
            elites: 4,
            min_noise: 0.01,
            threads: 0,
            method: Method::Sampling,
        },
    ),
];

/// What a reward layer changes in its robot's planner, as TOML on top of
/// [`ROBOT_DEFAULTS`] (a task's own settings go on top of these).
///
/// The paper's layer on the quadruped plans with half the noise and four
/// times the iterations per simulated second. In metres, a 15 cm height
/// error costs 0.0225 against lingo's 2.25 in decimetres, while the angle
/// and velocity terms cost what they did; predictive sampling keeps a
/// candidate only when it beats the nominal on the sum, and at noise 0.04
/// the angle and velocity costs a candidate's noise buys outweigh the
/// small gains in height, so in 3 s the paper-style sit-down program left
/// the torso at 0.28 m in every seed tried (it needs 0.22) and the paw
/// program never lifted the paw. With noise 0.02 and a plan every 5 ms
/// the small gains add up: sit-down ends at 0.21 m and the paw 0.15 m up
/// (BENCHMARKS.md, "the two reward layers").
pub const PROFILE_OVERLAYS: [(Robot, RewardProfile, &str); 1] = [(
    Robot::Quadruped,
    RewardProfile::L2r,
    "noise = 0.02\ncontrol_interval = 0.005",
)];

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

    /// A robot's defaults under a reward layer: [`ROBOT_DEFAULTS`] with the
    /// layer's [`PROFILE_OVERLAYS`] on top.
    ///
    /// ```
    /// use lingo::envs::{mujoco::RewardProfile, Robot};
    /// use lingo::mpc::PlannerSettings;
    /// let lingo = PlannerSettings::for_profile(Robot::Quadruped, RewardProfile::Lingo);
    /// assert_eq!(lingo, PlannerSettings::for_robot(Robot::Quadruped));
    /// let paper = PlannerSettings::for_profile(Robot::Quadruped, RewardProfile::L2r);
    /// assert!(paper.control_interval < lingo.control_interval);
    /// ```
    pub fn for_profile(robot: Robot, profile: RewardProfile) -> Self {
        let base = Self::for_robot(robot);
        match Self::profile_overlay(robot, profile) {
            Some(toml) => base
                .with_toml(toml)
                .expect("the overlays are valid settings (tested)"),
            None => base,
        }
    }

    /// The layer's entry in [`PROFILE_OVERLAYS`] for this robot, if any.
    pub fn profile_overlay(robot: Robot, profile: RewardProfile) -> Option<&'static str> {
        PROFILE_OVERLAYS
            .iter()
            .find(|(r, p, _)| *r == robot && *p == profile)
            .map(|(_, _, toml)| *toml)
    }

    /// A task's settings under a reward layer: its robot's defaults, the
    /// layer's overlay, then the task's own TOML.
    pub fn for_task_with(
        task: &crate::envs::mujoco::tasks::Task,
        profile: RewardProfile,
    ) -> Result<Self, MpcError> {
        Self::for_profile(task.robot, profile).with_toml(task.planner)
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
        if !(self.planning_timestep.is_finite() && self.planning_timestep >= 0.0) {
            return bad("planning_timestep", "zero (the model's own) or positive");
        }
        if self.planning_timestep > self.control_interval {
            return bad("planning_timestep", "at most the control interval");
        }
        if !matches!(self.planning_condim, 0 | 1 | 3 | 4 | 6) {
            return bad("planning_condim", "0 (the model's own), 1, 3, 4 or 6");
        }
        if self.elites < 1 || self.elites > self.samples {
            return bad("elites", "at least 1 and at most the samples");
        }
        if !(self.min_noise.is_finite() && self.min_noise >= 0.0) {
            return bad("min_noise", "non-negative");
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
