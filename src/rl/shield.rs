//! The exploration shield RLingua names as future work: a lingo function
//! of the inputs and the action the learner proposes, returning the action
//! to apply. Where exploration breaks a task — a grasped object released
//! mid-transfer — the model (or a person) states the constraint, and the
//! learner applies it to its exploration actions.

use super::env::Observation;
use super::teacher::{Binding, TeacherError};
use crate::runtime::{Controller, Inputs, RuntimeError};

/// What stands between the learner's proposed action and the env.
pub trait Shield {
    /// Replace `action` (the env's normalised action) by the one to
    /// apply; true when it changed it.
    fn apply(&mut self, obs: &Observation, action: &mut [f64]) -> Result<bool, TeacherError>;
}

/// Components that differ by less than this (in the env's normalised
/// units) count as let through: a shield returning its input goes through
/// the controller's units and back, which costs the last bits.
const UNCHANGED: f64 = 1e-9;

/// A compiled `fn shield(...)` (checked against [`Schema::shield`] of the
/// task's controller schema) seen through the task's binding.
///
/// [`Schema::shield`]: crate::lang::schema::Schema::shield
#[derive(Clone, Debug)]
pub struct ControllerShield<B> {
    binding: B,
    program: Controller,
    inputs: Inputs,
    /// Where `proposed_action` sits in the inputs.
    proposed: std::ops::Range<usize>,
    out: Vec<f64>,
    shielded: Vec<f64>,
}

impl<B: Binding> ControllerShield<B> {
    /// Wrap a compiled shield seen through `binding` (built on the
    /// shield's own inputs).
    pub fn new(binding: B, program: Controller) -> Result<Self, RuntimeError> {
        let inputs = program.inputs();
        let width = program.output_width();
        let proposed = inputs.slot("proposed_action", width)?;
        Ok(ControllerShield {
            binding,
            inputs,
            proposed,
            out: vec![0.0; width],
            shielded: Vec::new(),
            program,
        })
    }
}

impl<B: Binding> Shield for ControllerShield<B> {
    fn apply(&mut self, obs: &Observation, action: &mut [f64]) -> Result<bool, TeacherError> {
        self.binding.fill(obs, &mut self.inputs)?;
        let proposed = self.proposed.clone();
        self.binding
            .proposed(action, &mut self.inputs.as_mut_slice()[proposed])?;
        self.program.act(&self.inputs, &mut self.out)?;
        self.shielded.resize(action.len(), 0.0);
        self.binding.action(&self.out, &mut self.shielded)?;
        if self.shielded.iter().any(|v| !v.is_finite()) {
            return Err(TeacherError::NonFinite(self.shielded.clone()));
        }
        // Components the shield let through keep their proposed value
        // exactly, not its round trip through the controller's units.
        let mut changed = false;
        for (a, s) in action.iter_mut().zip(&self.shielded) {
            if (s - *a).abs() > UNCHANGED {
                *a = *s;
                changed = true;
            }
        }
        Ok(changed)
    }
}
