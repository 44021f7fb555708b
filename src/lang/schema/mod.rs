//! Schemas: the typed interface a program is checked against.
//!
//! A [`Schema`] names the program's inputs and their types, the output
//! type, the functions the program may call (host primitives, reward-term
//! setters, `execute_plan`/`reset_reward`) with typed signatures, and the
//! named entity sets (objects, joints, feet). The checker, the compiler, the
//! prompt's API listing and the constrained-decoding grammar are all derived
//! from it. Bundled robots define theirs in Rust; a user's own simulator
//! loads one from TOML ([`Schema::from_toml`]).

mod markdown;
mod toml_file;

use std::collections::BTreeMap;
use std::fmt;
use std::sync::Arc;

pub use toml_file::SchemaError;

use super::types::{Ty, MAX_VECTOR_DIM};

/// The type of an input, parameter or output as a schema writes it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ValueType {
    /// `float`
    Float,
    /// `int`
    Int,
    /// `bool`
    Bool,
    /// `vecN`, e.g. `vec3`.
    Vec(u16),
    /// `quat`: a unit quaternion `[w, x, y, z]`, a `vec4` to the checker.
    Quat,
    /// A name from the entity set of this name (e.g. `object`).
    Name(String),
    /// `()` — only as a return type.
    Unit,
}

impl ValueType {
    /// Parse `float`, `vec3`, `quat`, an entity set's name, ...
    pub fn parse(s: &str, entity_sets: &[EntitySet]) -> Option<ValueType> {
        Some(match s {
            "float" => ValueType::Float,
            "int" => ValueType::Int,
            "bool" => ValueType::Bool,
            "quat" => ValueType::Quat,
            "unit" | "()" => ValueType::Unit,
            _ => {
                if let Some(n) = s.strip_prefix("vec") {
                    let n: u16 = n.parse().ok()?;
                    if n == 0 || n > MAX_VECTOR_DIM {
                        return None;
                    }
                    ValueType::Vec(n)
                } else if entity_sets.iter().any(|e| e.name == s) {
                    ValueType::Name(s.to_string())
                } else {
                    return None;
                }
            }
        })
    }

    /// Number of `f64`s in the flat input layout.
    pub fn width(&self) -> usize {
        match self {
            ValueType::Vec(n) => *n as usize,
            ValueType::Quat => 4,
            ValueType::Unit => 0,
            _ => 1,
        }
    }
}

impl fmt::Display for ValueType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ValueType::Float => f.write_str("float"),
            ValueType::Int => f.write_str("int"),
            ValueType::Bool => f.write_str("bool"),
            ValueType::Vec(n) => write!(f, "vec{n}"),
            ValueType::Quat => f.write_str("quat"),
            ValueType::Name(set) => f.write_str(set),
            ValueType::Unit => f.write_str("()"),
        }
    }
}

/// A named input of a controller.
#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    /// Name, bound to the controller parameter of the same name.
    pub name: String,
    /// Type.
    pub ty: ValueType,
    /// What it means, with units.
    pub doc: String,
}

/// A set of entity names, e.g. the objects of a scene.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EntitySet {
    /// Singular name of the set, used as a type: `object`, `joint`, `foot`.
    pub name: String,
    /// The names, as programs write them.
    pub names: Vec<String>,
}

/// What a schema function does, which decides how it is compiled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FunctionKind {
    /// A function the host implements, called where the program calls it:
    /// a pure primitive (RLBench's `is_close`) or, in the Code-as-Policies
    /// baseline schemas, a motion command that blocks until it is done.
    Host,
    /// Sets reward-term parameters; recorded in the reward specification.
    Setter,
    /// Restores every term to its defaults (`reset_reward`).
    Reset,
    /// Closes one plan segment with a duration (`execute_plan`).
    Plan,
}

/// A parameter of a schema function.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// Name, as the reference documents it.
    pub name: String,
    /// Type.
    pub ty: ValueType,
    /// Whether `()` ("not set") is accepted.
    pub optional: bool,
    /// Value when a trailing argument is omitted; parameters with a default
    /// may be left out from the end. A `bool`'s default is 1 (`true`) or 0
    /// (`false`); a vector's is one number for every component, as
    /// RLingua's `euler_mask = [1, 1, 1]` (see [`Param::default_value`]).
    pub default: Option<f64>,
    /// Documented range, warned about when a constant falls outside.
    pub range: Option<(f64, f64)>,
    /// What it means.
    pub doc: String,
}

/// A function a program may call.
#[derive(Clone, Debug, PartialEq)]
pub struct FunctionDecl {
    /// Name.
    pub name: String,
    /// Kind.
    pub kind: FunctionKind,
    /// Parameters in order.
    pub params: Vec<Param>,
    /// Return type (`Unit` for setters).
    pub returns: ValueType,
    /// Groups of parameter names of which exactly one must be `()`.
    pub exactly_one_unset: Vec<Vec<String>>,
    /// What it does.
    pub doc: String,
}

impl FunctionDecl {
    /// Fewest arguments a call may pass.
    pub fn min_arity(&self) -> usize {
        self.params
            .iter()
            .rposition(|p| p.default.is_none())
            .map_or(0, |i| i + 1)
    }
}

/// The program kind a schema describes.
#[derive(Clone, Debug, PartialEq)]
pub enum ProgramKind {
    /// An entry function mapping inputs to an action.
    Controller {
        /// Name of the entry function, normally `controller`.
        entry: String,
        /// Its return type.
        output: ValueType,
        /// What the output means.
        output_doc: String,
    },
    /// Top-level calls that yield a reward specification.
    Reward,
}

/// The value a host primitive receives for one argument.
#[derive(Clone, Copy, Debug)]
pub enum HostArg<'a> {
    /// A float (integers arrive converted).
    Float(f64),
    /// An integer.
    Int(i64),
    /// A boolean.
    Bool(bool),
    /// A vector.
    Vec(&'a [f64]),
    /// An entity name (always a literal in the program, so the checker has
    /// already verified it belongs to the parameter's set).
    Name(&'a str),
}

/// The implementation of a host primitive: reads its arguments, writes its
/// result into `out` (one slot per float, vector component, bool as 0/1),
/// and returns an error message to fail the call.
pub type HostFn = Arc<dyn Fn(&[HostArg<'_>], &mut [f64]) -> Result<(), String> + Send + Sync>;

/// A program interface. See the module docs.
#[derive(Clone)]
pub struct Schema {
    /// Name, e.g. `panda-pick-and-place`.
    pub name: String,
    /// One paragraph for people and prompts.
    pub description: String,
    /// Controller or reward.
    pub kind: ProgramKind,
    /// Inputs, in flat-layout order.
    pub inputs: Vec<Input>,
    /// Callable functions besides lingo's builtins.
    pub functions: Vec<FunctionDecl>,
    /// Entity sets.
    pub entities: Vec<EntitySet>,
    /// Budget for the static operation bound of one call.
    pub max_operations: u64,
    /// Most plans one reward program may ask for (each plan is a reward
    /// the planner optimises in turn).
    pub max_plans: u32,
    /// Most seconds all of a reward program's plans may last together.
    pub max_plan_seconds: f64,
    host: BTreeMap<String, HostFn>,
}

impl fmt::Debug for Schema {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Schema")
            .field("name", &self.name)
            .field("kind", &self.kind)
            .field("inputs", &self.inputs)
            .field("functions", &self.functions)
            .field("entities", &self.entities)
            .field(
                "bound_host_functions",
                &self.host.keys().collect::<Vec<_>>(),
            )
            .finish()
    }
}

/// The largest budget a schema may set: about a second of compiled code
/// per call on this class of machine. A budget is a promise that a call
/// ends; `u64::MAX` would promise nothing.
pub const MAX_OPERATIONS_LIMIT: u64 = 1_000_000_000;

/// Most parameters a schema function may declare: host calls pass their
/// arguments in a fixed buffer of this size, with no allocation per call.
pub const MAX_PARAMS: usize = 16;

/// Default for [`Schema::max_plans`]: Language to Rewards' multi-step
/// programs plan two to five times; 64 leaves room for any real program
/// and keeps a loop of plans from cloning the reward thousands of times.
pub const DEFAULT_MAX_PLANS: u32 = 64;

/// Default for [`Schema::max_plan_seconds`]: the longest bundled task
/// plans 10 s; ten minutes of simulated time is far past any task, and at
/// MPC's speed on two cores already hours of wall time.
pub const DEFAULT_MAX_PLAN_SECONDS: f64 = 600.0;

/// Default budget: far above any real controller, far below a hang.
pub const DEFAULT_MAX_OPERATIONS: u64 = 1_000_000;

impl Schema {
    /// An empty schema of the given kind; fill it with the builder methods.
    pub fn new(name: impl Into<String>, kind: ProgramKind) -> Self {
        Self {
            name: name.into(),
            description: String::new(),
            kind,
            inputs: Vec::new(),
            functions: Vec::new(),
            entities: Vec::new(),
            max_operations: DEFAULT_MAX_OPERATIONS,
            max_plans: DEFAULT_MAX_PLANS,
            max_plan_seconds: DEFAULT_MAX_PLAN_SECONDS,
            host: BTreeMap::new(),
        }
    }

    /// A controller schema with entry `controller`.
    pub fn controller(name: impl Into<String>, output: ValueType, output_doc: &str) -> Self {
        Self::new(
            name,
            ProgramKind::Controller {
                entry: "controller".into(),
                output,
                output_doc: output_doc.into(),
            },
        )
    }

    /// Set the description.
    pub fn describe(mut self, description: &str) -> Self {
        self.description = description.into();
        self
    }

    /// Add an input.
    pub fn input(mut self, name: &str, ty: ValueType, doc: &str) -> Self {
        self.inputs.push(Input {
            name: name.into(),
            ty,
            doc: doc.into(),
        });
        self
    }

    /// Add an entity set.
    pub fn entity_set(mut self, name: &str, names: &[&str]) -> Self {
        self.entities.push(EntitySet {
            name: name.into(),
            names: names.iter().map(|s| s.to_string()).collect(),
        });
        self
    }

    /// Add a function.
    pub fn function(mut self, decl: FunctionDecl) -> Self {
        self.functions.push(decl);
        self
    }

    /// Bind the implementation of a declared host primitive.
    pub fn bind_host(&mut self, name: &str, f: HostFn) -> Result<(), SchemaError> {
        match self.function_decl(name) {
            Some(decl) if decl.kind == FunctionKind::Host => {
                self.host.insert(name.to_string(), f);
                Ok(())
            }
            _ => Err(SchemaError::NotAHostFunction(name.to_string())),
        }
    }

    /// The implementation of a host primitive, if bound.
    pub fn host_fn(&self, name: &str) -> Option<&HostFn> {
        self.host.get(name)
    }

    /// A declared function by name.
    pub fn function_decl(&self, name: &str) -> Option<&FunctionDecl> {
        self.functions.iter().find(|f| f.name == name)
    }

    /// An input by name.
    pub fn input_decl(&self, name: &str) -> Option<&Input> {
        self.inputs.iter().find(|i| i.name == name)
    }

    /// Index of an entity set by name.
    pub fn entity_set_index(&self, name: &str) -> Option<u16> {
        self.entities
            .iter()
            .position(|e| e.name == name)
            .map(|i| i as u16)
    }

    /// The checker's type for a schema type.
    pub fn ty(&self, t: &ValueType) -> Ty {
        match t {
            ValueType::Float => Ty::Float,
            ValueType::Int => Ty::Int,
            ValueType::Bool => Ty::Bool,
            ValueType::Vec(n) => Ty::Vec(*n),
            ValueType::Quat => Ty::Vec(4),
            ValueType::Name(set) => Ty::Name(self.entity_set_index(set).unwrap_or(0)),
            ValueType::Unit => Ty::Unit,
        }
    }

    /// Offset of each input in the flat layout, and the layout's width.
    pub fn layout(&self) -> (Vec<usize>, usize) {
        let mut offsets = Vec::with_capacity(self.inputs.len());
        let mut at = 0;
        for input in &self.inputs {
            offsets.push(at);
            at += input.ty.width();
        }
        (offsets, at)
    }

    /// Whether programs for this schema are controllers.
    pub fn is_controller(&self) -> bool {
        matches!(self.kind, ProgramKind::Controller { .. })
    }

    /// The exploration shield's schema of a controller schema with a
    /// vector output (RLingua's proposed remedy for exploration that
    /// breaks a task): the same inputs and one more, `proposed_action`,
    /// the action the learner is about to take in the controller's output
    /// units; the entry `fn shield(...)` returns the action to apply.
    /// `None` for a reward schema or a scalar output.
    ///
    /// ```
    /// let s = lingo::envs::schema("panda-pick-and-place").unwrap().shield().unwrap();
    /// assert_eq!(s.name, "panda-pick-and-place-shield");
    /// let keep_closed = "fn shield(gripper_finger_distance, proposed_action) {\n\
    ///     let a = proposed_action;\n\
    ///     if gripper_finger_distance < 0.045 { a[3] = min(a[3], 0.0); }\n\
    ///     a\n}";
    /// assert!(lingo::lang::check_source(keep_closed, &s).program.is_some());
    /// ```
    pub fn shield(&self) -> Option<Schema> {
        let ProgramKind::Controller {
            output, output_doc, ..
        } = &self.kind
        else {
            return None;
        };
        if !matches!(output, ValueType::Vec(_)) {
            return None;
        }
        let mut s = self.clone();
        s.name = format!("{}-shield", self.name);
        s.description = format!(
            "{} An exploration shield: called with the action the learner proposes, it returns the action to apply (the proposed one, or a safer one), so that exploration cannot break the task (e.g. keep the gripper closed while an object is held away from its target).",
            self.description
        );
        s.kind = ProgramKind::Controller {
            entry: "shield".into(),
            output: output.clone(),
            output_doc: format!("the action to apply, in the same form: {output_doc}"),
        };
        s.inputs.push(Input {
            name: "proposed_action".into(),
            ty: output.clone(),
            doc: format!("the action the learner proposes, in the controller's form: {output_doc}"),
        });
        Some(s)
    }

    /// The API listing in Markdown: what prompts show a model.
    pub fn to_markdown(&self) -> String {
        markdown::render(self)
    }
}

/// Builder shorthand for a parameter.
pub fn param(name: &str, ty: ValueType, doc: &str) -> Param {
    Param {
        name: name.into(),
        ty,
        optional: false,
        default: None,
        range: None,
        doc: doc.into(),
    }
}

impl Param {
    /// Accept `()` meaning "not set".
    pub fn optional(mut self) -> Self {
        self.optional = true;
        self
    }

    /// Allow omitting the argument; `value` is used then.
    pub fn default(mut self, value: f64) -> Self {
        self.default = Some(value);
        self
    }

    /// The value an omitted argument takes, in this parameter's type.
    ///
    /// ```
    /// use lingo::lang::schema::{param, DefaultValue, ValueType};
    /// let mask = param("euler_mask", ValueType::Vec(3), "").default(1.0);
    /// assert_eq!(mask.default_value(), Some(DefaultValue::Vec(vec![1.0; 3])));
    /// let flag = param("symmetric_z", ValueType::Bool, "").default(1.0);
    /// assert_eq!(flag.default_value(), Some(DefaultValue::Bool(true)));
    /// ```
    pub fn default_value(&self) -> Option<DefaultValue> {
        let d = self.default?;
        Some(match self.ty {
            ValueType::Int => DefaultValue::Int(d as i64),
            ValueType::Bool => DefaultValue::Bool(d != 0.0),
            ValueType::Vec(n) => DefaultValue::Vec(vec![d; n as usize]),
            _ => DefaultValue::Float(d),
        })
    }

    /// The documented range.
    pub fn range(mut self, lo: f64, hi: f64) -> Self {
        self.range = Some((lo, hi));
        self
    }
}

/// An omitted argument's value ([`Param::default_value`]).
#[derive(Clone, Debug, PartialEq)]
pub enum DefaultValue {
    /// A `float`.
    Float(f64),
    /// An `int`.
    Int(i64),
    /// A `bool`.
    Bool(bool),
    /// A vector, every component the same.
    Vec(Vec<f64>),
}

impl std::fmt::Display for DefaultValue {
    /// As a program would write it: `0.05`, `2`, `true`, `[1.0, 1.0, 1.0]`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let num = markdown::fmt_num;
        match self {
            DefaultValue::Float(x) => write!(f, "{}", num(*x)),
            DefaultValue::Int(i) => write!(f, "{i}"),
            DefaultValue::Bool(b) => write!(f, "{b}"),
            DefaultValue::Vec(v) => {
                let parts: Vec<String> = v.iter().map(|x| num(*x)).collect();
                write!(f, "[{}]", parts.join(", "))
            }
        }
    }
}

/// Builder shorthand for a function declaration.
pub fn function(
    name: &str,
    kind: FunctionKind,
    params: Vec<Param>,
    returns: ValueType,
    doc: &str,
) -> FunctionDecl {
    FunctionDecl {
        name: name.into(),
        kind,
        params,
        returns,
        exactly_one_unset: Vec::new(),
        doc: doc.into(),
    }
}

impl FunctionDecl {
    /// Require that exactly one of the named parameters is `()`.
    pub fn exactly_one_unset(mut self, names: &[&str]) -> Self {
        self.exactly_one_unset
            .push(names.iter().map(|s| s.to_string()).collect());
        self
    }
}
