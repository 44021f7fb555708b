//! Inputs bound by name or by the schema's flat layout.

use std::sync::Arc;

use super::RuntimeError;
use crate::lang::schema::{Schema, ValueType};

/// The schema's inputs in one flat buffer of `f64` (vectors by component,
/// bools as 0/1), in schema order. Cheap to fill every step.
#[derive(Clone, Debug, PartialEq)]
pub struct Inputs {
    layout: Arc<Layout>,
    values: Vec<f64>,
}

#[derive(Debug, PartialEq)]
pub(crate) struct Layout {
    pub names: Vec<String>,
    pub types: Vec<ValueType>,
    pub offsets: Vec<usize>,
    pub width: usize,
}

impl Layout {
    pub(crate) fn of(schema: &Schema) -> Arc<Layout> {
        let (offsets, width) = schema.layout();
        Arc::new(Layout {
            names: schema.inputs.iter().map(|i| i.name.clone()).collect(),
            types: schema.inputs.iter().map(|i| i.ty.clone()).collect(),
            offsets,
            width,
        })
    }
}

impl Inputs {
    pub(crate) fn new(layout: Arc<Layout>) -> Self {
        let values = vec![0.0; layout.width];
        Self { layout, values }
    }

    /// Zeroed inputs for a schema.
    pub fn for_schema(schema: &Schema) -> Self {
        Self::new(Layout::of(schema))
    }

    /// Set an input by name.
    pub fn set(&mut self, name: &str, value: &[f64]) -> Result<&mut Self, RuntimeError> {
        let i = self.index(name)?;
        let (at, width) = (self.layout.offsets[i], self.layout.types[i].width());
        if value.len() != width {
            return Err(RuntimeError::WrongWidth {
                name: name.into(),
                expected: width,
                got: value.len(),
            });
        }
        self.values[at..at + width].copy_from_slice(value);
        Ok(self)
    }

    /// Set a scalar input by name.
    pub fn set_scalar(&mut self, name: &str, value: f64) -> Result<&mut Self, RuntimeError> {
        self.set(name, &[value])
    }

    /// Set a bool input by name.
    pub fn set_bool(&mut self, name: &str, value: bool) -> Result<&mut Self, RuntimeError> {
        self.set(name, &[f64::from(u8::from(value))])
    }

    /// An input's values.
    pub fn get(&self, name: &str) -> Result<&[f64], RuntimeError> {
        let i = self.index(name)?;
        let (at, width) = (self.layout.offsets[i], self.layout.types[i].width());
        Ok(&self.values[at..at + width])
    }

    /// Where an input lives in [`Self::as_slice`], checked against the
    /// width the caller will write: look it up once, then fill the slice
    /// every step with no name lookup.
    ///
    /// ```
    /// let schema = lingo::envs::schema("panda-reach").unwrap();
    /// let mut inputs = lingo::runtime::Inputs::for_schema(&schema);
    /// let at = inputs.slot("target_position", 3).unwrap();
    /// inputs.as_mut_slice()[at.clone()].copy_from_slice(&[0.1, 0.2, 0.3]);
    /// assert_eq!(inputs.get("target_position").unwrap(), [0.1, 0.2, 0.3]);
    /// assert!(inputs.slot("target_position", 2).is_err());
    /// ```
    pub fn slot(&self, name: &str, width: usize) -> Result<std::ops::Range<usize>, RuntimeError> {
        let i = self.index(name)?;
        let (at, expected) = (self.layout.offsets[i], self.layout.types[i].width());
        if width != expected {
            return Err(RuntimeError::WrongWidth {
                name: name.into(),
                expected,
                got: width,
            });
        }
        Ok(at..at + width)
    }

    /// The flat buffer in schema order.
    pub fn as_slice(&self) -> &[f64] {
        &self.values
    }

    /// The flat buffer, to fill directly.
    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut self.values
    }

    /// Names in schema order.
    pub fn names(&self) -> &[String] {
        &self.layout.names
    }

    /// Types in schema order.
    pub fn types(&self) -> &[ValueType] {
        &self.layout.types
    }

    pub(crate) fn offset(&self, i: usize) -> usize {
        self.layout.offsets[i]
    }

    fn index(&self, name: &str) -> Result<usize, RuntimeError> {
        self.layout
            .names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| RuntimeError::UnknownInput(name.into()))
    }
}
