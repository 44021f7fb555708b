//! The robots: their schemas (data, always built) and their simulations
//! (behind the `panda` and `mujoco` features).
//!
//! [`SCHEMAS`] and the RLBench-style task table ([`rlbench::TASKS`]) are
//! the one registry of bundled schemas, and [`Robot`] the
//! one identity of the MuJoCo robots; the CLI, the prompts and the tests
//! resolve names through them.

pub mod manipulator;
#[cfg(feature = "mujoco")]
pub mod mujoco;
pub mod panda;
pub mod quadruped;
pub mod rlbench;

use crate::lang::schema::Schema;

/// A bundled schema's name and how to build it.
pub type SchemaEntry = (&'static str, fn() -> Schema);

/// Every bundled schema but the RLBench-style tasks' (one per task of
/// [`rlbench::TASKS`], named by [`rlbench::Task::schema_name`]).
pub const SCHEMAS: &[SchemaEntry] = &[
    ("panda-reach", panda::reach_schema),
    ("panda-push", panda::push_schema),
    ("panda-slide", panda::slide_schema),
    ("panda-pick-and-place", panda::pick_and_place_schema),
    ("panda-stack", panda::stack_schema),
    ("quadruped-reward", quadruped::reward_schema),
    ("manipulator-reward", manipulator::reward_schema),
    ("rlbench-pose", rlbench::pose_schema),
    ("quadruped-baseline", quadruped::baseline_schema),
    ("manipulator-baseline", manipulator::baseline_schema),
];

/// How to build a bundled schema.
#[derive(Clone, Copy)]
enum Builder {
    Fn(fn() -> Schema),
    Task(rlbench::Task),
}

impl Builder {
    fn build(self) -> Schema {
        match self {
            Builder::Fn(f) => f(),
            Builder::Task(t) => t.schema(),
        }
    }
}

/// Every bundled schema's name and builder: [`SCHEMAS`], then the tasks'.
fn entries() -> impl Iterator<Item = (&'static str, Builder)> {
    let fixed = SCHEMAS.iter().map(|&(n, f)| (n, Builder::Fn(f)));
    let tasks = rlbench::TASKS
        .into_iter()
        .map(|t| (t.schema_name(), Builder::Task(t)));
    fixed.chain(tasks)
}

/// Names of every bundled schema: [`SCHEMAS`] order, then the
/// RLBench-style tasks' in [`rlbench::TASKS`] order.
pub fn schema_names() -> impl Iterator<Item = &'static str> {
    entries().map(|(name, _)| name)
}

/// A bundled schema by name.
///
/// ```
/// let s = lingo::envs::schema("manipulator-reward").unwrap();
/// assert!(s.function_decl("set_joint_fraction_reward").is_some());
/// assert!(lingo::envs::schema("nope").is_none());
/// ```
pub fn schema(name: &str) -> Option<Schema> {
    if let Some(base) = name.strip_suffix("-shield") {
        // A controller schema's exploration shield (`Schema::shield`).
        return schema(base).and_then(|s| s.shield());
    }
    entries()
        .find(|(n, _)| *n == name)
        .map(|(_, builder)| builder.build())
}

/// The bundled reward schemas a reward program's calls all exist in: what to suggest
/// when a check says the program looks written for another schema
/// ([`Code::WrongSchema`](crate::lang::diagnostic::Code::WrongSchema)).
///
/// ```
/// let program = "reset_reward();\nset_l2_distance_reward(\"palm\", \"apple\");\nexecute_plan(2);";
/// assert_eq!(lingo::envs::schemas_declaring(program), ["manipulator-reward"]);
/// ```
pub fn schemas_declaring(program: &str) -> Vec<&'static str> {
    use crate::lang::diagnostic::Code;
    entries()
        .filter(|(_, builder)| {
            let schema = builder.build();
            schema.kind == crate::lang::schema::ProgramKind::Reward
                && crate::lang::check_source(program, &schema)
                    .diagnostics
                    .iter()
                    .all(|d| !matches!(d.code, Code::UnknownFunction | Code::WrongSchema))
        })
        .map(|(name, _)| name)
        .collect()
}

/// The MuJoCo robots of Language to Rewards.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Robot {
    /// The 12-DoF quadruped.
    Quadruped,
    /// The 7-DoF arm with a 20-DoF hand.
    Manipulator,
}

impl Robot {
    /// Every robot, in the order the CLI lists them.
    pub const ALL: [Robot; 2] = [Robot::Quadruped, Robot::Manipulator];

    /// Its name, as the CLI and the prompts spell it.
    pub fn name(self) -> &'static str {
        match self {
            Robot::Quadruped => "quadruped",
            Robot::Manipulator => "manipulator",
        }
    }

    /// The robot of a name.
    ///
    /// ```
    /// use lingo::envs::Robot;
    /// assert_eq!(Robot::from_name("quadruped"), Some(Robot::Quadruped));
    /// assert_eq!(Robot::from_name("biped"), None);
    /// ```
    pub fn from_name(name: &str) -> Option<Robot> {
        Robot::ALL.into_iter().find(|r| r.name() == name)
    }

    /// The schema its reward programs are checked against.
    pub fn reward_schema(self) -> Schema {
        match self {
            Robot::Quadruped => quadruped::reward_schema(),
            Robot::Manipulator => manipulator::reward_schema(),
        }
    }

    /// The schema of its Code-as-Policies primitives.
    pub fn baseline_schema(self) -> Schema {
        match self {
            Robot::Quadruped => quadruped::baseline_schema(),
            Robot::Manipulator => manipulator::baseline_schema(),
        }
    }

    /// Its simulation, with lingo's reward layer.
    #[cfg(feature = "mujoco")]
    pub fn simulation(self) -> &'static dyn mujoco::MujocoRobot {
        self.simulation_with(mujoco::RewardProfile::Lingo)
    }

    /// Its simulation, with the given reward layer.
    #[cfg(feature = "mujoco")]
    pub fn simulation_with(
        self,
        profile: mujoco::RewardProfile,
    ) -> &'static dyn mujoco::MujocoRobot {
        use mujoco::RewardProfile::{L2r, Lingo};
        match (self, profile) {
            (Robot::Quadruped, Lingo) => &quadruped::Quadruped::LINGO,
            (Robot::Quadruped, L2r) => &quadruped::Quadruped::L2R,
            (Robot::Manipulator, Lingo) => &manipulator::Manipulator::LINGO,
            (Robot::Manipulator, L2r) => &manipulator::Manipulator::L2R,
        }
    }
}

impl std::fmt::Display for Robot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
