//! The scripted policy that guides the learner: a compiled lingo
//! controller (π_LLM in RLingua) seeing the env through a [`Binding`], or
//! anything else that maps an observation to an action.

use super::env::Observation;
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
    /// The controller's action does not fit the env.
    #[error("the controller gives {given} action components, the env takes {wanted}")]
    Width {
        /// Components the controller gives.
        given: usize,
        /// Components the env takes.
        wanted: usize,
    },
    /// A teacher-specific failure.
    #[error("{0}")]
    Other(String),
}

/// A policy that writes an env action (normalised, in [−1, 1]).
pub trait Teacher {
    /// The action for `obs` into `action` (of the env's action width).
    fn act(&mut self, obs: &Observation, action: &mut [f64]) -> Result<(), TeacherError>;
}

/// How a controller sees an env: an observation becomes its schema's
/// inputs, its output becomes the env's action. Each env with a
/// controller schema provides one (the Panda tasks:
/// [`PandaBinding`](crate::envs::panda::binding::PandaBinding)).
pub trait Binding {
    /// Fill the controller's inputs from an observation.
    fn fill(&self, obs: &Observation, inputs: &mut Inputs) -> Result<(), RuntimeError>;
    /// The env action of the controller's output, into `action`.
    fn action(&self, out: &[f64], action: &mut [f64]) -> Result<(), TeacherError>;
    /// The other way: an env action as a controller's output, into `out`
    /// (what an exploration shield is shown as `proposed_action`).
    fn proposed(&self, action: &[f64], out: &mut [f64]) -> Result<(), TeacherError>;
}

/// A lingo controller as a teacher, through a binding.
#[derive(Clone, Debug)]
pub struct ControllerTeacher<B> {
    binding: B,
    controller: Controller,
    inputs: Inputs,
    out: Vec<f64>,
}

impl<B: Binding> ControllerTeacher<B> {
    /// Wrap a compiled controller seen through `binding`.
    pub fn new(binding: B, controller: Controller) -> Self {
        let inputs = controller.inputs();
        let out = vec![0.0; controller.output_width()];
        ControllerTeacher {
            binding,
            controller,
            inputs,
            out,
        }
    }
}

impl<B: Binding> Teacher for ControllerTeacher<B> {
    fn act(&mut self, obs: &Observation, action: &mut [f64]) -> Result<(), TeacherError> {
        self.binding.fill(obs, &mut self.inputs)?;
        self.controller.act(&self.inputs, &mut self.out)?;
        self.binding.action(&self.out, action)?;
        if action.iter().any(|v| !v.is_finite()) {
            return Err(TeacherError::NonFinite(action.to_vec()));
        }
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
