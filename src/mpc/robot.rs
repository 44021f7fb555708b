//! What the MPC loop needs from a robot: its model, its start state, the
//! reward of a plan, and the quantities worth recording.

use mujoco_rs::prelude::MjModel;

use super::{Data, MpcError, PlannerSettings, Reward};
use crate::lang::schema::Schema;
use crate::runtime::Plan;

/// The bundled robots.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RobotKind {
    /// The 12-DoF quadruped.
    Quadruped,
    /// The 7-DoF arm with a 20-DoF hand.
    Manipulator,
}

impl RobotKind {
    /// Parse a CLI name.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "quadruped" => Some(Self::Quadruped),
            "manipulator" => Some(Self::Manipulator),
            _ => None,
        }
    }

    /// The robot.
    pub fn robot(self) -> Box<dyn MpcRobot> {
        match self {
            Self::Quadruped => Box::new(crate::envs::quadruped::Quadruped),
            Self::Manipulator => Box::new(crate::envs::manipulator::Manipulator),
        }
    }
}

/// A robot the MPC loop can drive.
pub trait MpcRobot: Sync {
    /// Its CLI name.
    fn name(&self) -> &'static str;
    /// The MJCF model.
    fn model_xml(&self) -> &'static str;
    /// The reward schema its programs are written against.
    fn schema(&self) -> Schema;
    /// Good planner defaults.
    fn planner_settings(&self) -> PlannerSettings;
    /// Put `data` in the start state (`seed` may perturb it).
    fn reset(&self, model: &MjModel, data: &mut Data, seed: u64);
    /// The controls that hold the start pose.
    fn initial_controls(&self, model: &MjModel) -> Vec<f64>;
    /// The reward of one plan: defaults, then the plan's calls in order.
    fn reward(&self, model: &MjModel, plan: &Plan) -> Result<Reward, MpcError>;
    /// Names of the recorded quantities.
    fn metric_names(&self) -> Vec<String>;
    /// Plot panels: a title and the metrics drawn in it.
    fn plot_panels(&self) -> Vec<(&'static str, Vec<&'static str>)>;
    /// The recorded quantities at this state, in [`Self::metric_names`] order.
    fn metrics(&self, model: &MjModel, data: &Data, out: &mut Vec<f64>);
    /// Where `lingo mpc --video` looks from.
    fn camera(&self) -> CameraView;
    /// Load the model.
    fn load(&self) -> Result<MjModel, MpcError> {
        MjModel::from_xml_string(self.model_xml()).map_err(|e| MpcError::Model {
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
