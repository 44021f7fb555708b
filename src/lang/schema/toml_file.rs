//! The TOML form of a schema, for users' own simulators.
//!
//! ```toml
//! name = "my-arm"
//! kind = "controller"        # or "reward"
//! output = "vec4"
//! output_doc = "[dx, dy, dz, dgrip] in metres"
//!
//! [[inputs]]
//! name = "gripper_position"
//! type = "vec3"
//! doc = "grasp point, metres"
//!
//! [[entities]]
//! name = "object"
//! names = ["cube", "target"]
//!
//! [[functions]]
//! name = "set_height"
//! kind = "setter"            # host | setter | reset | plan
//! params = [{ name = "obj", type = "object" }, { name = "z", type = "float", optional = true }]
//! ```

use serde::{Deserialize, Serialize};

use super::{EntitySet, FunctionDecl, FunctionKind, Input, Param, ProgramKind, Schema, ValueType};

/// Why a schema could not be loaded or changed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SchemaError {
    /// The TOML did not parse or did not match the format.
    #[error("schema TOML: {0}")]
    Toml(String),
    /// A type name that is neither a lingo type nor an entity set.
    #[error(
        "unknown type `{ty}` for `{item}` (types: float, int, bool, vecN, quat, or an entity set)"
    )]
    UnknownType {
        /// The item carrying the type.
        item: String,
        /// The type as written.
        ty: String,
    },
    /// Something other than `controller` or `reward`.
    #[error("unknown kind `{0}` (expected `controller` or `reward`)")]
    UnknownKind(String),
    /// A function kind other than host, setter, reset or plan.
    #[error("unknown function kind `{kind}` for `{name}` (expected host, setter, reset or plan)")]
    UnknownFunctionKind {
        /// Function.
        name: String,
        /// Kind as written.
        kind: String,
    },
    /// A default a parameter's type cannot take.
    #[error("parameter `{param}` of `{function}` is `{ty}`; only `float`, `int` (a whole number), `bool` (1 or 0) and vector (one finite number for every component) parameters take a default")]
    BadDefault {
        /// Function.
        function: String,
        /// Parameter.
        param: String,
        /// Its type.
        ty: String,
    },
    /// A function with more parameters than a host call passes.
    #[error("`{function}` has {count} parameters; at most {max} are allowed")]
    TooManyParams {
        /// Function.
        function: String,
        /// Parameters declared.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// A plan-time limit that is not a positive number of seconds.
    #[error("max_plan_seconds = {0} must be a positive, finite number of seconds")]
    BadPlanLimit(f64),
    /// An operation budget above the hard limit.
    #[error("max_operations = {0} is above the limit of {max}", max = super::MAX_OPERATIONS_LIMIT)]
    BudgetTooLarge(u64),
    /// A controller schema without an output type.
    #[error("a controller schema needs `output`")]
    MissingOutput,
    /// Two items share a name.
    #[error("`{0}` is defined twice")]
    Duplicate(String),
    /// `bind_host` named something that is not a host function.
    #[error("`{0}` is not a host function of this schema")]
    NotAHostFunction(String),
    /// A required parameter after one with a default.
    #[error("parameter `{param}` of `{function}` has no default but follows one that does")]
    DefaultOrder {
        /// Function.
        function: String,
        /// Parameter.
        param: String,
    },
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SchemaFile {
    name: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    description: String,
    kind: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    entry: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    output: Option<String>,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    output_doc: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    max_operations: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    max_plans: Option<u32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    max_plan_seconds: Option<f64>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    inputs: Vec<InputFile>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    entities: Vec<EntityFile>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    functions: Vec<FunctionFile>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct EntityFile {
    name: String,
    names: Vec<String>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct InputFile {
    name: String,
    #[serde(rename = "type")]
    ty: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    doc: String,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FunctionFile {
    name: String,
    kind: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    doc: String,
    #[serde(default = "unit", skip_serializing_if = "is_unit")]
    returns: String,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    params: Vec<ParamFile>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    exactly_one_unset: Vec<Vec<String>>,
}

fn unit() -> String {
    "unit".into()
}

fn is_unit(s: &str) -> bool {
    s == "unit"
}

fn is_false(b: &bool) -> bool {
    !*b
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParamFile {
    name: String,
    #[serde(rename = "type")]
    ty: String,
    #[serde(default, skip_serializing_if = "is_false")]
    optional: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    default: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    range: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    doc: String,
}

fn kind_name(kind: FunctionKind) -> &'static str {
    match kind {
        FunctionKind::Host => "host",
        FunctionKind::Setter => "setter",
        FunctionKind::Reset => "reset",
        FunctionKind::Plan => "plan",
    }
}

impl Schema {
    /// Load a schema from TOML (see the module docs for the format).
    ///
    /// ```
    /// let schema = lingo::lang::schema::Schema::from_toml(r#"
    ///     name = "point"
    ///     kind = "controller"
    ///     output = "vec2"
    ///     [[inputs]]
    ///     name = "position"
    ///     type = "vec2"
    /// "#).unwrap();
    /// assert_eq!(schema.inputs[0].name, "position");
    /// ```
    pub fn from_toml(text: &str) -> Result<Schema, SchemaError> {
        let file: SchemaFile =
            toml::from_str(text).map_err(|e| SchemaError::Toml(e.to_string()))?;
        let entities: Vec<EntitySet> = file
            .entities
            .into_iter()
            .map(|e| EntitySet {
                name: e.name,
                names: e.names,
            })
            .collect();
        let ty = |item: &str, t: &str| {
            ValueType::parse(t, &entities).ok_or_else(|| SchemaError::UnknownType {
                item: item.into(),
                ty: t.into(),
            })
        };
        let kind = match file.kind.as_str() {
            "controller" => ProgramKind::Controller {
                entry: file.entry.unwrap_or_else(|| "controller".into()),
                output: ty(
                    "output",
                    file.output.as_deref().ok_or(SchemaError::MissingOutput)?,
                )?,
                output_doc: file.output_doc,
            },
            "reward" => ProgramKind::Reward,
            other => return Err(SchemaError::UnknownKind(other.into())),
        };
        let mut schema = Schema::new(file.name, kind);
        schema.description = file.description;
        if let Some(max) = file.max_operations {
            schema.max_operations = max;
        }
        if let Some(max) = file.max_plans {
            schema.max_plans = max;
        }
        if let Some(max) = file.max_plan_seconds {
            schema.max_plan_seconds = max;
        }
        for input in file.inputs {
            let t = ty(&input.name, &input.ty)?;
            schema.inputs.push(Input {
                name: input.name,
                ty: t,
                doc: input.doc,
            });
        }
        for f in file.functions {
            let kind = match f.kind.as_str() {
                "host" => FunctionKind::Host,
                "setter" => FunctionKind::Setter,
                "reset" => FunctionKind::Reset,
                "plan" => FunctionKind::Plan,
                other => {
                    return Err(SchemaError::UnknownFunctionKind {
                        name: f.name,
                        kind: other.into(),
                    })
                }
            };
            let mut params = Vec::new();
            for p in f.params {
                params.push(Param {
                    ty: ty(&format!("{}.{}", f.name, p.name), &p.ty)?,
                    name: p.name,
                    optional: p.optional,
                    default: p.default,
                    range: p.range.map(|[a, b]| (a, b)),
                    doc: p.doc,
                });
            }
            let returns = ty(&f.name, &f.returns)?;
            schema.functions.push(FunctionDecl {
                name: f.name,
                kind,
                params,
                returns,
                exactly_one_unset: f.exactly_one_unset,
                doc: f.doc,
            });
        }
        schema.entities = entities;
        schema.validate()?;
        Ok(schema)
    }

    /// Check names are unique and defaults trail.
    pub fn validate(&self) -> Result<(), SchemaError> {
        let mut seen = std::collections::HashSet::new();
        for name in self
            .inputs
            .iter()
            .map(|i| &i.name)
            .chain(self.functions.iter().map(|f| &f.name))
        {
            if !seen.insert(name) {
                return Err(SchemaError::Duplicate(name.clone()));
            }
        }
        if self.max_operations > super::MAX_OPERATIONS_LIMIT {
            return Err(SchemaError::BudgetTooLarge(self.max_operations));
        }
        if !(self.max_plan_seconds.is_finite() && self.max_plan_seconds > 0.0) {
            return Err(SchemaError::BadPlanLimit(self.max_plan_seconds));
        }
        for f in &self.functions {
            if f.params.len() > super::MAX_PARAMS {
                return Err(SchemaError::TooManyParams {
                    function: f.name.clone(),
                    count: f.params.len(),
                    max: super::MAX_PARAMS,
                });
            }
            let mut had_default = false;
            for p in &f.params {
                let number = match p.ty {
                    ValueType::Float => p.default.is_none_or(f64::is_finite),
                    ValueType::Int => p
                        .default
                        .is_none_or(|d| d.fract() == 0.0 && d.abs() < 9.0e15),
                    ValueType::Bool => p.default.is_none_or(|d| d == 0.0 || d == 1.0),
                    ValueType::Vec(_) => p.default.is_none_or(f64::is_finite),
                    _ => p.default.is_none(),
                };
                if !number {
                    return Err(SchemaError::BadDefault {
                        function: f.name.clone(),
                        param: p.name.clone(),
                        ty: p.ty.to_string(),
                    });
                }
                if had_default && p.default.is_none() {
                    return Err(SchemaError::DefaultOrder {
                        function: f.name.clone(),
                        param: p.name.clone(),
                    });
                }
                had_default |= p.default.is_some();
            }
        }
        Ok(())
    }

    /// The schema as TOML, loadable by [`Schema::from_toml`].
    pub fn to_toml(&self) -> String {
        let (kind, entry, output, output_doc) = match &self.kind {
            ProgramKind::Controller {
                entry,
                output,
                output_doc,
            } => (
                "controller",
                Some(entry.clone()),
                Some(output.to_string()),
                output_doc.clone(),
            ),
            ProgramKind::Reward => ("reward", None, None, String::new()),
        };
        let file = SchemaFile {
            name: self.name.clone(),
            description: self.description.clone(),
            kind: kind.into(),
            entry,
            output,
            output_doc,
            max_operations: Some(self.max_operations),
            max_plans: (self.max_plans != super::DEFAULT_MAX_PLANS).then_some(self.max_plans),
            max_plan_seconds: (self.max_plan_seconds != super::DEFAULT_MAX_PLAN_SECONDS)
                .then_some(self.max_plan_seconds),
            inputs: self
                .inputs
                .iter()
                .map(|i| InputFile {
                    name: i.name.clone(),
                    ty: i.ty.to_string(),
                    doc: i.doc.clone(),
                })
                .collect(),
            entities: self
                .entities
                .iter()
                .map(|e| EntityFile {
                    name: e.name.clone(),
                    names: e.names.clone(),
                })
                .collect(),
            functions: self
                .functions
                .iter()
                .map(|f| FunctionFile {
                    name: f.name.clone(),
                    kind: kind_name(f.kind).into(),
                    doc: f.doc.clone(),
                    returns: match f.returns {
                        ValueType::Unit => "unit".into(),
                        ref t => t.to_string(),
                    },
                    params: f
                        .params
                        .iter()
                        .map(|p| ParamFile {
                            name: p.name.clone(),
                            ty: p.ty.to_string(),
                            optional: p.optional,
                            default: p.default,
                            range: p.range.map(|(a, b)| [a, b]),
                            doc: p.doc.clone(),
                        })
                        .collect(),
                    exactly_one_unset: f.exactly_one_unset.clone(),
                })
                .collect(),
        };
        toml::to_string(&file).unwrap_or_else(|e| format!("# could not serialise schema: {e}\n"))
    }
}
