//! Replays action sequences on lingo's Panda envs and prints what the
//! physics did, for comparing with another simulator on the same actions
//! from the same start (`bench/grasp_fidelity.py` drives it).
//!
//! ```text
//! cargo run --release --example panda_replay < episodes.jsonl > traces.jsonl
//! ```
//!
//! Each input line is one episode:
//! `{"env": "PandaPickAndPlace", "seed": 3, "actions": [[0, 0, 0, -1], ...]}`
//! or, instead of `seed`, a `start` with `joints` (7), `finger_width`,
//! `objects` (each centre) and `desired_goal`; or, instead of `actions`,
//! a `program` (the path of a controller for the task's schema) that
//! drives the episode closed-loop through the checker, the compiler and
//! the binding `lingo run` uses. Each output line is
//! `{"observations": [...], "desired_goal": [...], "success": false,
//! "error": null}`: the observation at the start and after every step,
//! until the episode ends or the actions run out. A bad line gets an
//! `error` and the next line is read.

use std::collections::HashMap;
use std::io::{BufRead, Write};

use lingo::envs::panda::binding::run_from;
use lingo::envs::panda::env::{ControlMode, PandaEnv, RewardType, Start};
use lingo::envs::panda::task::Task;
use lingo::runtime::{check_answer, Controller};
use serde_json::{json, Value};

fn numbers(v: &Value, what: &str) -> Result<Vec<f64>, String> {
    v.as_array()
        .ok_or(format!("`{what}` is not an array"))?
        .iter()
        .map(|x| x.as_f64().ok_or(format!("`{what}` holds a non-number")))
        .collect()
}

fn start(v: &Value) -> Result<Start, String> {
    let joints = numbers(&v["joints"], "joints")?;
    let objects = v["objects"]
        .as_array()
        .ok_or("`objects` is not an array")?
        .iter()
        .map(|o| {
            let p = numbers(o, "objects")?;
            p.try_into()
                .map_err(|_| "an object centre needs 3 numbers".to_string())
        })
        .collect::<Result<_, String>>()?;
    Ok(Start {
        joints: joints
            .try_into()
            .map_err(|_| "`joints` needs 7 numbers".to_string())?,
        finger_width: v["finger_width"].as_f64().unwrap_or(0.0),
        objects,
        desired_goal: numbers(&v["desired_goal"], "desired_goal")?,
    })
}

/// Controllers compiled once per (program, schema).
type Compiled = HashMap<(String, &'static str), Controller>;

fn controller<'a>(
    compiled: &'a mut Compiled,
    path: &str,
    task: Task,
) -> Result<&'a mut Controller, String> {
    let key = (path.to_string(), task.schema_name());
    if !compiled.contains_key(&key) {
        let schema = lingo::envs::schema(task.schema_name()).ok_or("no schema")?;
        let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
        let checked = check_answer(&text, &schema);
        let Some(program) = checked.result.program else {
            let first = checked
                .result
                .diagnostics
                .first()
                .map(|d| d.message.clone());
            return Err(format!(
                "{path} does not check: {}",
                first.unwrap_or_default()
            ));
        };
        let c = Controller::from_program(program, &schema).map_err(|e| e.to_string())?;
        compiled.insert(key.clone(), c);
    }
    compiled.get_mut(&key).ok_or_else(|| "no controller".into())
}

fn replay(line: &str, compiled: &mut Compiled) -> Result<Value, String> {
    let episode: Value = serde_json::from_str(line).map_err(|e| e.to_string())?;
    let name = episode["env"].as_str().ok_or("no `env`")?;
    let task = Task::parse(name).ok_or(format!("unknown env `{name}`"))?;
    let mut env = PandaEnv::new(task, RewardType::Sparse, ControlMode::EndEffector);
    let (first, _) = match episode.get("start") {
        Some(s) => env.reset_to(&start(s)?).map_err(|e| e.to_string())?,
        None => env.reset(episode["seed"].as_u64()),
    };
    let goal = first.desired_goal.clone();
    if let Some(path) = episode["program"].as_str() {
        let c = controller(compiled, path, task)?;
        let mut observations = Vec::new();
        let result = run_from(c, &mut env, first, |obs, _| {
            observations.push(obs.observation.clone())
        });
        let (success, error) = match result {
            Ok(e) => (e.success, Value::Null),
            Err(e) => (false, json!(e.to_string())),
        };
        return Ok(json!({
            "observations": observations, "desired_goal": goal, "success": success, "error": error
        }));
    }
    let mut observations = vec![first.observation];
    let mut success = false;
    let actions = episode["actions"].as_array().ok_or("no `actions`")?;
    let mut error = Value::Null;
    for a in actions {
        match env.step(&numbers(a, "actions")?) {
            Ok(step) => {
                observations.push(step.obs.observation);
                success = step.info.is_success;
                if step.terminated || step.truncated {
                    break;
                }
            }
            Err(e) => {
                error = json!(e.to_string());
                break;
            }
        }
    }
    Ok(json!({
        "observations": observations, "desired_goal": goal, "success": success, "error": error
    }))
}

fn main() {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut compiled = Compiled::new();
    for line in std::io::stdin().lock().lines() {
        let Ok(line) = line else { break };
        if line.trim().is_empty() {
            continue;
        }
        let result = replay(&line, &mut compiled).unwrap_or_else(|e| json!({ "error": e }));
        if writeln!(out, "{result}").is_err() {
            break;
        }
    }
}
