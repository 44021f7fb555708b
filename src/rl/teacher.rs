//! The scripted policy that guides the learner: a compiled lingo
//! controller (π_LLM in RLingua), or anything else that maps an
//! observation to an action.

use crate::envs::panda::binding::{fill_inputs, to_action};
use crate::envs::panda::env::Observation;
use crate::envs::panda::task::Task;
use crate::runtime::{Controller, Inputs, RuntimeError};

/// Why a teacher gave no action this step. The learner falls back to the
/// actor and counts it.
#[derive(Debug, thiserror::Error)]
pub enum TeacherError {
    /// The controller failed (operation limit, NaN output, ...).
    #[error("controller error: {0}")]
    Runtime(#[from] RuntimeError),
    /// The action had a non-finite component.
    #[error("the controller's action {0:?} is not finite")]
    NonFinite(Vec<f64>),
    /// A teacher-specific failure.
    #[error("{0}")]
    Other(String),
}

/// A policy that writes an env action (normalised, in [−1, 1]).
pub trait Teacher {
    /// The action for `obs` into `action` (of the env's action width).
    fn act(&mut self, obs: &Observation, action: &mut [f64]) -> Result<(), TeacherError>;
}

/// A lingo controller on a Panda task: observations become the schema's
/// inputs, its output (metres) becomes the normalised action.
#[derive(Clone, Debug)]
pub struct ControllerTeacher {
    task: Task,
    controller: Controller,
    inputs: Inputs,
    out: Vec<f64>,
}

impl ControllerTeacher {
    /// Wrap a compiled controller for `task`.
    pub fn new(task: Task, controller: Controller) -> Self {
        let inputs = controller.inputs();
        let out = vec![0.0; controller.output_width()];
        ControllerTeacher {
            task,
            controller,
            inputs,
            out,
        }
    }
}

impl Teacher for ControllerTeacher {
    fn act(&mut self, obs: &Observation, action: &mut [f64]) -> Result<(), TeacherError> {
        fill_inputs(self.task, obs, &mut self.inputs)?;
        self.controller.act(&self.inputs, &mut self.out)?;
        let a = to_action(self.task, &self.out);
        if a.len() != action.len() {
            return Err(TeacherError::Other(format!(
                "the controller gives {} action components, the env takes {}",
                a.len(),
                action.len()
            )));
        }
        if a.iter().any(|v| !v.is_finite()) {
            return Err(TeacherError::NonFinite(a));
        }
        action.copy_from_slice(&a);
        Ok(())
    }
}

impl<F> Teacher for F
where
    F: FnMut(&Observation, &mut [f64]) -> Result<(), TeacherError>,
{
    fn act(&mut self, obs: &Observation, action: &mut [f64]) -> Result<(), TeacherError> {
        self(obs, action)
    }
}
