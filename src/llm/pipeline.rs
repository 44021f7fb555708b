//! The two published pipelines on top of [`Run`]: RLingua's controller
//! prompt and L2R's Motion Descriptor + Reward Coder, plus the
//! Code-as-Policies baseline and the multi-turn chat session.

use serde_json::json;

use super::chat::Message;
use super::prompts::CONTROLLER_EXAMPLES;
use super::repair::{Repaired, Run};
use super::LlmError;
use crate::lang::schema::{FunctionKind, ProgramKind, Schema};

/// The robot a reward pipeline writes for: its prompt key and the schemas
/// its programs are checked against. The caller resolves robots (the CLI
/// through `envs::Robot`); the pipeline needs only what is here.
#[derive(Clone, Debug)]
pub struct RewardRobot {
    /// The robot's key in the prompts: its Motion Descriptor template is
    /// `motion_descriptor_{key}.jinja` and its Reward Coder example
    /// `[coder_example.{key}]` in `prompts/tasks.toml`.
    pub key: String,
    /// The schema reward programs are checked against.
    pub reward_schema: Schema,
    /// The schema of the Code-as-Policies baseline's primitives.
    pub baseline_schema: Schema,
}

impl RewardRobot {
    fn descriptor_template(&self) -> String {
        format!("motion_descriptor_{}.jinja", self.key)
    }

    /// The coder example and its code, or an error naming the key.
    fn coder_example<'p>(
        &self,
        prompts: &'p super::Prompts,
    ) -> Result<(&'p super::prompts::CoderExample, &'static str), LlmError> {
        prompts
            .coder_example(&self.key)
            .ok_or_else(|| LlmError::Template {
                name: "tasks.toml".into(),
                detail: format!("no coder example for `{}`", self.key),
            })
    }
}

fn entity_context(schema: &Schema) -> serde_json::Value {
    let mut ctx = serde_json::Map::new();
    for set in &schema.entities {
        let key = match set.name.as_str() {
            "foot" => "feet".to_string(),
            other => format!("{other}s"),
        };
        ctx.insert(key, json!(set.names));
    }
    serde_json::Value::Object(ctx)
}

/// What `lingo generate controller` asks for.
#[derive(Clone, Debug)]
pub struct ControllerRequest {
    /// Env name, e.g. `PandaPickAndPlace`.
    pub env: String,
    /// The schema the controller is checked against.
    pub schema: Schema,
    /// The task description.
    pub task: String,
    /// Human feedback for a revision turn after the first valid program.
    pub feedback: Option<String>,
    /// Show another env's bundled controller as a code template.
    pub template_env: Option<String>,
    /// Hints for the code stage (the env's own from the prompts' task
    /// table, with [`ControllerRequest::for_env`]).
    pub hints: Vec<String>,
}

impl ControllerRequest {
    /// The request for an env the prompts know, with its default task
    /// description unless `task` is given; `schema_of` resolves the
    /// schema name the prompts give it (e.g. `lingo::envs::schema`).
    pub fn for_env(
        prompts: &super::Prompts,
        env: &str,
        task: Option<&str>,
        schema_of: impl FnOnce(&str) -> Option<Schema>,
    ) -> Result<Self, LlmError> {
        let t = prompts.controller_task(env).ok_or_else(|| {
            LlmError::Config(format!(
                "unknown env `{env}`; known: {}",
                prompts.controller_envs().join(", ")
            ))
        })?;
        let schema = schema_of(&t.schema).ok_or_else(|| {
            LlmError::Config(format!("env `{env}` names unknown schema `{}`", t.schema))
        })?;
        Ok(Self {
            env: env.to_string(),
            schema,
            task: task.map_or_else(|| t.task.clone(), |s| s.trim().to_string()),
            feedback: None,
            template_env: None,
            hints: prompts.controller_hints(env),
        })
    }

    /// The request as a transcript records it.
    pub fn to_json(&self) -> serde_json::Value {
        json!({
            "label": format!("{}: {}", self.env, self.task),
            "env": self.env,
            "schema": self.schema.name,
            "task": self.task,
            "feedback": self.feedback,
            "template_env": self.template_env,
            "hints": self.hints,
        })
    }
}

/// Run the RLingua controller pipeline: task -> phase plan -> code
/// (repaired), then optionally a feedback turn (repaired). Returns the
/// last stage's outcome; everything is in the run's transcript.
pub fn generate_controller(
    run: &mut Run<'_>,
    req: &ControllerRequest,
) -> Result<Repaired, LlmError> {
    let ProgramKind::Controller {
        entry, output_doc, ..
    } = &req.schema.kind
    else {
        return Err(LlmError::Config(format!(
            "schema `{}` is not a controller schema",
            req.schema.name
        )));
    };
    let example =
        match &req.template_env {
            Some(env) => Some(
                CONTROLLER_EXAMPLES
                    .iter()
                    .find(|(e, _)| e == env)
                    .map(|(_, c)| c.trim_end())
                    .ok_or_else(|| {
                        LlmError::Config(format!(
                        "no bundled controller for `{env}` to use as a template; choose one of {}",
                        CONTROLLER_EXAMPLES.iter().map(|(e, _)| *e).collect::<Vec<_>>().join(", ")
                    ))
                    })?,
            ),
            None => None,
        };
    let primitives: Vec<String> = req
        .schema
        .functions
        .iter()
        .filter(|f| f.kind == FunctionKind::Host)
        .map(|f| {
            let params: Vec<_> = f.params.iter().map(|p| p.name.as_str()).collect();
            format!("{}({}): {}", f.name, params.join(", "), f.doc)
        })
        .collect();
    let system = run.render(
        "controller_system.jinja",
        json!({ "api": req.schema.to_markdown(), "entry": entry, "output_doc": output_doc }),
    )?;
    let task = run.render(
        "controller_task.jinja",
        json!({
            "env": req.env,
            "task": req.task,
            "example_code": example,
            "example_env": req.template_env,
            "primitives": primitives,
        }),
    )?;
    let mut messages = vec![Message::system(system), Message::user(task)];
    run.ask("phases", 0, &mut messages, None)?;
    let inputs: Vec<&str> = req.schema.inputs.iter().map(|i| i.name.as_str()).collect();
    messages.push(Message::user(run.render(
        "controller_code.jinja",
        json!({ "entry": entry, "inputs": inputs, "hints": req.hints, "primitives": !primitives.is_empty() }),
    )?));
    let first = run.ask_program("code", &mut messages, &req.schema)?;
    let Some(feedback) = &req.feedback else {
        return Ok(first);
    };
    if !first.ok {
        return Ok(first);
    }
    messages.push(Message::user(run.render(
        "controller_feedback.jinja",
        json!({ "feedback": feedback }),
    )?));
    run.ask_program("feedback", &mut messages, &req.schema)
}

/// What `lingo generate reward` asks for.
#[derive(Clone, Debug)]
pub struct RewardRequest {
    /// The robot.
    pub robot: RewardRobot,
    /// The user's instruction, e.g. `Sit down`.
    pub instruction: String,
    /// Skip the Motion Descriptor (L2R's ablation).
    pub coder_only: bool,
    /// Ask for a Code-as-Policies program instead of a reward.
    pub baseline: bool,
}

impl RewardRequest {
    /// The request as a transcript records it.
    pub fn to_json(&self) -> serde_json::Value {
        json!({
            "label": format!("{}: {}", self.robot.key, self.instruction),
            "robot": self.robot.key,
            "instruction": self.instruction,
            "coder_only": self.coder_only,
            "baseline": self.baseline,
        })
    }
}

/// Run the L2R pipeline (or its ablation or the baseline) for one
/// instruction.
pub fn generate_reward(run: &mut Run<'_>, req: &RewardRequest) -> Result<Repaired, LlmError> {
    if req.baseline {
        let schema = &req.robot.baseline_schema;
        let (example, _) = req.robot.coder_example(run.prompts)?;
        let prompt = run.render(
            "baseline_cap.jinja",
            json!({
                "robot": example.robot,
                "api": schema.to_markdown(),
                "instruction": req.instruction,
            }),
        )?;
        let mut messages = vec![Message::user(prompt)];
        return run.ask_program("baseline", &mut messages, schema);
    }
    let mut session = ChatSession::new(run, req.robot.clone(), req.coder_only)?;
    session.turn(run, &req.instruction)
}

/// What a chat transcript records as its task.
pub fn chat_task(robot: &RewardRobot, coder_only: bool) -> serde_json::Value {
    json!({
        "label": format!("chat with the {}", robot.key),
        "robot": robot.key,
        "coder_only": coder_only,
    })
}

/// A multi-turn L2R conversation: both models keep their history, so
/// "higher" in a later instruction can refer to an earlier turn.
#[derive(Clone, Debug)]
pub struct ChatSession {
    robot: RewardRobot,
    coder_only: bool,
    descriptor: Vec<Message>,
    coder: Vec<Message>,
}

impl ChatSession {
    /// A fresh session; renders both system prompts.
    pub fn new(run: &mut Run<'_>, robot: RewardRobot, coder_only: bool) -> Result<Self, LlmError> {
        let schema = &robot.reward_schema;
        let descriptor = if coder_only {
            Vec::new()
        } else {
            vec![Message::system(run.render(
                &robot.descriptor_template(),
                entity_context(schema),
            )?)]
        };
        let (example, code) = robot.coder_example(run.prompts)?;
        let entity_sets: Vec<String> = schema
            .entities
            .iter()
            .map(|e| format!("{}s", e.name))
            .collect();
        let coder = vec![Message::system(run.render(
            "reward_coder.jinja",
            json!({
                "robot": example.robot,
                "api": schema.to_markdown(),
                "example_description": example.description.trim(),
                "example_code": code.trim_end(),
                "entity_sets": entity_sets,
            }),
        )?)];
        Ok(Self {
            robot,
            coder_only,
            descriptor,
            coder,
        })
    }

    /// The robot.
    pub fn robot(&self) -> &RewardRobot {
        &self.robot
    }

    /// The schema programs are checked against.
    pub fn schema(&self) -> &Schema {
        &self.robot.reward_schema
    }

    /// One instruction: describe the motion (unless coder-only), write
    /// the reward code, repair it.
    /// A failed request leaves the session as it was before the turn.
    pub fn turn(&mut self, run: &mut Run<'_>, instruction: &str) -> Result<Repaired, LlmError> {
        let (d, c) = (self.descriptor.len(), self.coder.len());
        let result = self.turn_inner(run, instruction);
        if result.is_err() {
            self.descriptor.truncate(d);
            self.coder.truncate(c);
        }
        result
    }

    fn turn_inner(&mut self, run: &mut Run<'_>, instruction: &str) -> Result<Repaired, LlmError> {
        let coder_input = if self.coder_only {
            instruction.trim().to_string()
        } else {
            self.descriptor.push(Message::user(instruction.trim()));
            run.ask("descriptor", 0, &mut self.descriptor, None)?
                .content
        };
        self.coder.push(Message::user(coder_input));
        run.ask_program("coder", &mut self.coder, &self.robot.reward_schema)
    }
}
