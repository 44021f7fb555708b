//! Compiled controllers.

use std::sync::Arc;

use super::inputs::{Inputs, Layout};
use super::{extract_program, RuntimeError};
use crate::lang::compile::{self, Compiled, Frame, Slot};
use crate::lang::ir::Program;
use crate::lang::schema::Schema;
use crate::lang::types::Ty;

/// What to do with a NaN or infinite output.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NonFinite {
    /// Return [`RuntimeError::NonFinite`] (the default).
    #[default]
    Error,
    /// Replace NaN by 0 and infinities by ±`f64::MAX`, and go on.
    Clamp,
}

/// A compiled controller: shared code plus this instance's frame.
/// `Send + Sync`; clone it to run on another thread (clones share the
/// code and get their own frame).
#[derive(Clone)]
pub struct Controller {
    code: Arc<Compiled>,
    frame: Frame,
    /// For each entry parameter: offset in the flat inputs, its slot, type.
    binding: Vec<(usize, Slot, Ty)>,
    layout: Arc<Layout>,
    out: (Slot, Ty),
    non_finite: NonFinite,
    program: Arc<Program>,
}

impl std::fmt::Debug for Controller {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Controller")
            .field("inputs", &self.binding.len())
            .field("output", &self.out.1)
            .finish()
    }
}

impl Controller {
    /// Check and compile program text against a controller schema.
    pub fn compile(source: &str, schema: &Schema) -> Result<Controller, RuntimeError> {
        let checked = crate::lang::check_source(source, schema);
        match checked.program {
            Some(p) => Self::from_program(p, schema),
            None => Err(RuntimeError::Check(checked.diagnostics)),
        }
    }

    /// Extract the program from a raw LLM answer, then compile it.
    pub fn from_answer(answer: &str, schema: &Schema) -> Result<Controller, RuntimeError> {
        let (program, _) = extract_program(answer, schema)?;
        Self::compile(program, schema)
    }

    /// Compile an already checked program.
    pub fn from_program(program: Program, schema: &Schema) -> Result<Controller, RuntimeError> {
        if !schema.is_controller() {
            return Err(RuntimeError::WrongKind {
                schema: schema.name.clone(),
                actual: "reward",
                wanted: "controller",
            });
        }
        let code = compile::compile(&program, schema)?;
        let layout = Layout::of(schema);
        let binding = program
            .inputs
            .iter()
            .zip(code.params())
            .map(|(&input, &(slot, ty))| (layout.offsets[input], slot, ty))
            .collect();
        let out = code.ret;
        let frame = code.new_frame();
        Ok(Controller {
            code: Arc::new(code),
            frame,
            binding,
            layout,
            out,
            non_finite: NonFinite::Error,
            program: Arc::new(program),
        })
    }

    /// Choose what NaN or infinite outputs do.
    pub fn set_non_finite(&mut self, policy: NonFinite) -> &mut Self {
        self.non_finite = policy;
        self
    }

    /// Zeroed inputs laid out for this controller's schema.
    pub fn inputs(&self) -> Inputs {
        Inputs::new(self.layout.clone())
    }

    /// Number of values `act` writes.
    pub fn output_width(&self) -> usize {
        self.out.1.vec_dim().map_or(1, usize::from)
    }

    /// The checked program (for printing the IR, or the operation bound).
    pub fn program(&self) -> &Program {
        &self.program
    }

    /// Operations the last call charged: never more than
    /// `program().op_bound` (the run stops with an error first).
    pub fn operations(&self) -> u64 {
        self.frame.operations()
    }

    /// Run one step: read `inputs`, write the action into `out`.
    #[inline]
    pub fn act(&mut self, inputs: &Inputs, out: &mut [f64]) -> Result<(), RuntimeError> {
        self.act_flat(inputs.as_slice(), out)
    }

    /// Run one step on inputs in the schema's flat layout.
    pub fn act_flat(&mut self, inputs: &[f64], out: &mut [f64]) -> Result<(), RuntimeError> {
        let width = self.output_width();
        if out.len() != width {
            return Err(RuntimeError::WrongWidth {
                name: "output".into(),
                expected: width,
                got: out.len(),
            });
        }
        if inputs.len() != self.layout.width {
            return Err(RuntimeError::WrongWidth {
                name: "inputs".into(),
                expected: self.layout.width,
                got: inputs.len(),
            });
        }
        for &(at, slot, ty) in &self.binding {
            match (slot, ty) {
                (Slot::Float(s), Ty::Vec(n)) => self.frame.load(s, &inputs[at..at + n as usize]),
                (Slot::Float(s), _) => self.frame.f[s] = inputs[at],
                (Slot::Int(s), Ty::Bool) => self.frame.i[s] = i64::from(inputs[at] != 0.0),
                (Slot::Int(s), _) => self.frame.i[s] = inputs[at] as i64,
                (Slot::None, _) => {}
            }
        }
        self.code.run(&mut self.frame)?;
        match self.out.0 {
            Slot::Float(s) => self.frame.store_into(s, out),
            Slot::Int(s) => out[0] = self.frame.i[s] as f64,
            Slot::None => {}
        }
        for (index, v) in out.iter_mut().enumerate() {
            if !v.is_finite() {
                match self.non_finite {
                    NonFinite::Error => return Err(RuntimeError::NonFinite { index, value: *v }),
                    NonFinite::Clamp => {
                        *v = if v.is_nan() {
                            0.0
                        } else {
                            v.signum() * f64::MAX
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_send_sync<T: Send + Sync>() {}

    #[test]
    fn compiled_programs_are_send_and_sync() {
        assert_send_sync::<Controller>();
        assert_send_sync::<crate::runtime::RewardProgram>();
    }
}
