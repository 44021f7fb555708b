//! The MuJoCo robots' contract: what a planner or a learner needs from a
//! robot simulated by MuJoCo — its model, its start state, the reward of a
//! plan as named cost terms, the quantities worth recording, a camera —
//! and L2R's tasks with their success checks over a recorded
//! [`Trajectory`].
//!
//! The robots ([`crate::envs::quadruped`], [`crate::envs::manipulator`])
//! implement [`MujocoRobot`]; `mpc` plans over it and `rl` can learn on it.

mod reward;
pub mod tasks;
mod trajectory;

pub use reward::{Residual, Reward, Term, Terms};
pub use trajectory::{Row, Trajectory};

use mujoco_rs::prelude::{MjData, MjModel};

use crate::lang::schema::Schema;
use crate::runtime::Plan;

/// The simulation state a reward term reads.
pub type Data<'m> = MjData<&'m MjModel>;

/// `mjSTATE_INTEGRATION`: everything `mj_step` reads — what a planner's
/// worker copies from the current state before each rollout.
pub const STATE_INTEGRATION: u32 = mujoco_rs::mujoco_c::mjtState::mjSTATE_INTEGRATION as u32;

/// Errors of a MuJoCo robot.
#[derive(Debug, thiserror::Error)]
pub enum MujocoError {
    /// The bundled model did not load.
    #[error("the {robot} model did not load: {message}")]
    Model {
        /// Which robot.
        robot: &'static str,
        /// MuJoCo's message.
        message: String,
    },
    /// A name the reward refers to is not in the model.
    #[error("the {robot} model has no {kind} named `{name}`")]
    UnknownName {
        /// Which robot.
        robot: &'static str,
        /// body, site, joint...
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// A setter call the robot cannot turn into terms.
    #[error("{function}: {message}")]
    BadCall {
        /// The setter.
        function: String,
        /// What is wrong.
        message: String,
    },
    /// A task's check read a metric its robot does not record.
    #[error("no metric named `{name}`; the trajectory records {known}")]
    UnknownMetric {
        /// The name asked for.
        name: String,
        /// The recorded names, comma-separated.
        known: String,
    },
    /// The model has no keyframe to start from.
    #[error("the {robot} model has no keyframe")]
    NoKeyframe {
        /// Which robot.
        robot: &'static str,
    },
}

/// Which reward layer a program's setter calls build.
///
/// lingo's own (the default) extends Language to Rewards: lengths in
/// decimetres so that a 10 cm error weighs as much as 1 rad, balance,
/// posture and effort regularisers on the quadruped, and the manipulator's
/// sim-to-real regulariser always on. The paper's (`l2r`) is its reward as
/// published: the same terms and weights in metres, no extra terms, and the
/// sim-to-real regulariser only when a program calls
/// `set_sim2real_regularization_reward()`.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum RewardProfile {
    /// lingo's reward layer.
    #[default]
    Lingo,
    /// The paper's reward layer.
    L2r,
}

impl RewardProfile {
    /// Both, lingo's first.
    pub const ALL: [RewardProfile; 2] = [RewardProfile::Lingo, RewardProfile::L2r];

    /// Its name, as the CLI and the sweep's records spell it.
    pub fn name(self) -> &'static str {
        match self {
            RewardProfile::Lingo => "lingo",
            RewardProfile::L2r => "l2r",
        }
    }

    /// How many residual units a metre is: 10 (decimetres) in lingo's
    /// layer, 1 in the paper's.
    pub fn per_metre(self) -> f64 {
        match self {
            RewardProfile::Lingo => 10.0,
            RewardProfile::L2r => 1.0,
        }
    }
}

/// A robot simulated by MuJoCo.
pub trait MujocoRobot: Sync {
    /// Its name, as the CLI spells it.
    fn name(&self) -> &'static str;
    /// The MJCF model.
    fn model_xml(&self) -> &'static str;
    /// The reward schema its programs are written against.
    fn schema(&self) -> Schema;
    /// Put `data` in the start state (`seed` may perturb it).
    fn reset(&self, model: &MjModel, data: &mut Data, seed: u64);
    /// The controls that hold the start pose.
    fn initial_controls(&self, model: &MjModel) -> Result<Vec<f64>, MujocoError>;
    /// The reward of one plan: defaults, then the plan's calls in order.
    fn reward(&self, model: &MjModel, plan: &Plan) -> Result<Reward, MujocoError>;
    /// The reward layer [`MujocoRobot::reward`] builds.
    fn profile(&self) -> RewardProfile;
    /// Names of the recorded quantities.
    fn metric_names(&self) -> Vec<String>;
    /// Plot panels: a title and the metrics drawn in it.
    fn plot_panels(&self) -> Vec<(&'static str, Vec<&'static str>)>;
    /// The recorded quantities at this state, in [`Self::metric_names`] order.
    fn metrics(&self, model: &MjModel, data: &Data, out: &mut Vec<f64>);
    /// Where rendered frames look from.
    fn camera(&self) -> CameraView;
    /// Hold still, in `planning` (a copy of the model that only the
    /// planner rolls out on), the loose objects that no call in `plans`
    /// names, so rollouts spend nothing on their resting contacts. The
    /// simulated model keeps them as they are. Robots without loose
    /// objects leave the model alone.
    fn hold_unnamed_objects(&self, planning: &mut MjModel, plans: &[Plan]) {
        let _ = (planning, plans);
    }
    /// Load the model.
    fn load(&self) -> Result<MjModel, MujocoError> {
        MjModel::from_xml_string(self.model_xml()).map_err(|e| MujocoError::Model {
            robot: self.name(),
            message: e.to_string(),
        })
    }
}

/// A viewpoint for rendered frames: MuJoCo's orbiting camera, fixed in
/// the world or following a body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraView {
    /// Follow this body (its name); `None` looks at `lookat`.
    pub track: Option<&'static str>,
    /// The point looked at (world frame, m) when nothing is tracked.
    pub lookat: [f64; 3],
    /// Distance from the point looked at (m).
    pub distance: f64,
    /// Azimuth (degrees).
    pub azimuth: f64,
    /// Elevation (degrees; negative looks down).
    pub elevation: f64,
}
