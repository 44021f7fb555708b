//! The prompt templates in `prompts/`, rendered with minijinja. Every API
//! listing in them comes from a schema's Markdown, never from the template.

use std::collections::BTreeMap;

use minijinja::Environment;
use serde::Deserialize;

use super::chat::sha256_hex;
use super::transcript::TemplateRef;
use super::LlmError;

/// Every template, by file name, compiled into the binary so that `lingo`
/// runs from any directory.
pub const TEMPLATES: &[(&str, &str)] = &[
    (
        "controller_system.jinja",
        include_str!("../../prompts/controller_system.jinja"),
    ),
    (
        "controller_task.jinja",
        include_str!("../../prompts/controller_task.jinja"),
    ),
    (
        "controller_code.jinja",
        include_str!("../../prompts/controller_code.jinja"),
    ),
    (
        "controller_feedback.jinja",
        include_str!("../../prompts/controller_feedback.jinja"),
    ),
    (
        "motion_descriptor_quadruped.jinja",
        include_str!("../../prompts/motion_descriptor_quadruped.jinja"),
    ),
    (
        "motion_descriptor_manipulator.jinja",
        include_str!("../../prompts/motion_descriptor_manipulator.jinja"),
    ),
    (
        "reward_coder.jinja",
        include_str!("../../prompts/reward_coder.jinja"),
    ),
    (
        "baseline_cap.jinja",
        include_str!("../../prompts/baseline_cap.jinja"),
    ),
    ("repair.jinja", include_str!("../../prompts/repair.jinja")),
];

const TASKS: &str = include_str!("../../prompts/tasks.toml");

/// The reward examples the coder prompt may show, by file name.
const REWARD_EXAMPLES: &[(&str, &str)] = &[
    (
        "quadruped_trot.rhai",
        include_str!("../../examples/rewards/quadruped_trot.rhai"),
    ),
    (
        "manipulator_open_drawer.rhai",
        include_str!("../../examples/rewards/manipulator_open_drawer.rhai"),
    ),
];

/// The controller examples the code-template variant may show, by env.
pub const CONTROLLER_EXAMPLES: &[(&str, &str)] = &[
    (
        "PandaReach",
        include_str!("../../examples/controllers/reach.rhai"),
    ),
    (
        "PandaPush",
        include_str!("../../examples/controllers/push.rhai"),
    ),
    (
        "PandaSlide",
        include_str!("../../examples/controllers/slide.rhai"),
    ),
    (
        "PandaPickAndPlace",
        include_str!("../../examples/controllers/pick_and_place.rhai"),
    ),
    (
        "PandaStack",
        include_str!("../../examples/controllers/stack.rhai"),
    ),
    // RLingua's code-template variant shows push_button's controller as
    // the template for meat_off_grill's.
    (
        "push_button",
        include_str!("../../examples/controllers/push_button.rhai"),
    ),
];

/// A rendered prompt and the template it came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rendered {
    /// The template.
    pub template: TemplateRef,
    /// The text.
    pub text: String,
}

/// A task the controller pipeline knows (a Panda task or an RLBench-style one).
#[derive(Clone, Debug, Deserialize)]
pub struct ControllerTask {
    /// The schema its controllers are checked against.
    pub schema: String,
    /// The default task description.
    pub task: String,
    /// Hints the code stage gives, as RLingua's prompts give them (the
    /// task's thresholds and what a grasp needs).
    #[serde(default)]
    pub hints: Vec<String>,
    /// A shared set of hints from the file's `[hints]` table, given
    /// before the task's own (the RLBench tasks share theirs).
    #[serde(default)]
    pub hint_set: Option<String>,
}

/// The example the Reward Coder is shown, and how its prompts name the
/// robot.
#[derive(Clone, Debug, Deserialize)]
pub struct CoderExample {
    /// The robot in the prompts' words, e.g. `quadruped robot`.
    pub robot: String,
    /// File under `examples/rewards/`.
    pub file: String,
    /// Its motion description.
    pub description: String,
}

#[derive(Deserialize)]
struct TaskFile {
    #[serde(default)]
    hints: BTreeMap<String, Vec<String>>,
    controller: BTreeMap<String, ControllerTask>,
    coder_example: BTreeMap<String, CoderExample>,
}

/// The bundled templates and task descriptions.
pub struct Prompts {
    env: Environment<'static>,
    tasks: TaskFile,
}

impl Prompts {
    /// Load the bundled templates.
    ///
    /// ```
    /// let p = lingo::llm::Prompts::bundled().unwrap();
    /// let r = p.render("controller_feedback.jinja", serde_json::json!({"feedback": "It drops the cube."})).unwrap();
    /// assert!(r.text.contains("It drops the cube."));
    /// assert_eq!(r.template.sha256.len(), 64);
    /// ```
    pub fn bundled() -> Result<Self, LlmError> {
        let mut env = Environment::new();
        env.set_undefined_behavior(minijinja::UndefinedBehavior::Strict);
        for (name, src) in TEMPLATES {
            env.add_template(name, src)
                .map_err(|e| LlmError::Template {
                    name: name.to_string(),
                    detail: e.to_string(),
                })?;
        }
        let tasks: TaskFile = toml::from_str(TASKS).map_err(|e| LlmError::Template {
            name: "tasks.toml".into(),
            detail: e.to_string(),
        })?;
        for (env, t) in &tasks.controller {
            if let Some(set) = &t.hint_set {
                if !tasks.hints.contains_key(set) {
                    return Err(LlmError::Template {
                        name: "tasks.toml".into(),
                        detail: format!("`{env}` names hint set `{set}`, which is not in [hints]"),
                    });
                }
            }
        }
        Ok(Self { env, tasks })
    }

    /// Render a template with a JSON context.
    pub fn render(&self, name: &str, ctx: serde_json::Value) -> Result<Rendered, LlmError> {
        let err = |e: minijinja::Error| LlmError::Template {
            name: name.to_string(),
            detail: format!("{e:#}"),
        };
        let t = self.env.get_template(name).map_err(err)?;
        let text = t.render(minijinja::value::Serde(&ctx)).map_err(err)?;
        Ok(Rendered {
            template: template_ref(name),
            text: text.trim_end().to_string(),
        })
    }

    /// The task of an env name (`PandaPickAndPlace`, `open_drawer`).
    pub fn controller_task(&self, env: &str) -> Option<&ControllerTask> {
        self.tasks.controller.get(env)
    }

    /// The code stage's hints for `env`: its shared set's, then its own.
    ///
    /// ```
    /// let p = lingo::llm::Prompts::bundled().unwrap();
    /// let h = p.controller_hints("open_drawer");
    /// assert!(h.first().unwrap().contains("get_action"));
    /// assert!(h.last().unwrap().contains("-x"));
    /// ```
    pub fn controller_hints(&self, env: &str) -> Vec<String> {
        let Some(t) = self.controller_task(env) else {
            return Vec::new();
        };
        let shared = t.hint_set.as_ref().and_then(|s| self.tasks.hints.get(s));
        shared
            .into_iter()
            .flatten()
            .chain(&t.hints)
            .cloned()
            .collect()
    }

    /// Env names with a controller task.
    pub fn controller_envs(&self) -> Vec<&str> {
        self.tasks.controller.keys().map(String::as_str).collect()
    }

    /// The Reward Coder example for a robot, with its code.
    pub fn coder_example(&self, robot: &str) -> Option<(&CoderExample, &'static str)> {
        let ex = self.tasks.coder_example.get(robot)?;
        let code = REWARD_EXAMPLES
            .iter()
            .find(|(f, _)| *f == ex.file)
            .map(|(_, c)| *c)?;
        Some((ex, code))
    }
}

/// The name and hash of a bundled template.
pub fn template_ref(name: &str) -> TemplateRef {
    let src = TEMPLATES
        .iter()
        .find(|(n, _)| *n == name)
        .map_or("", |(_, s)| *s);
    TemplateRef {
        name: name.to_string(),
        sha256: sha256_hex(src.as_bytes()),
    }
}
