//! Every prompt template rendered for every schema it serves, as insta
//! snapshots; and the rules every rendering must keep.

use std::cell::RefCell;

use lingo::llm::{
    generate_controller, generate_reward, ChatRequest, ControllerRequest, Prompts, Provider,
    RewardRequest, Role, Run, ScriptedProvider, Settings, Transcript,
};

/// Answers from a script and keeps every request, including the one the
/// script had no answer for.
struct Recording {
    script: ScriptedProvider,
    requests: RefCell<Vec<ChatRequest>>,
}

impl Provider for Recording {
    fn complete(&self, r: &ChatRequest) -> Result<lingo::llm::ChatResponse, lingo::llm::LlmError> {
        self.requests.borrow_mut().push(r.clone());
        self.script.complete(r)
    }
    fn describe(&self) -> String {
        "recording".into()
    }
}

/// Every message the pipeline sent (each once, assistant turns left out),
/// answering from `answers` until they run out.
fn messages(answers: &[&str], f: impl FnOnce(&mut Run<'_>)) -> Vec<String> {
    let prompts = Prompts::bundled().unwrap();
    let provider = Recording {
        script: ScriptedProvider::new("script", answers.iter().map(|s| s.to_string())),
        requests: RefCell::new(Vec::new()),
    };
    let settings = Settings::default();
    let mut t = Transcript::new("test", serde_json::Value::Null, String::new());
    let mut run = Run {
        provider: &provider,
        settings: &settings,
        prompts: &prompts,
        transcript: &mut t,
    };
    f(&mut run);
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    for r in provider.requests.borrow().iter() {
        for m in &r.messages {
            if m.role != Role::Assistant && seen.insert((m.role, m.content.clone())) {
                out.push(format!("--- {:?} ---\n{}", m.role, m.content));
            }
        }
    }
    out
}

#[test]
fn controller_prompts() {
    let prompts = Prompts::bundled().unwrap();
    for env in prompts.controller_envs() {
        let req = ControllerRequest::for_env(&prompts, env, None, lingo::envs::schema).unwrap();
        let m = messages(&["1. plan"], |run| {
            let _ = generate_controller(run, &req);
        });
        insta::assert_snapshot!(format!("controller__{env}"), m.join("\n"));
    }
}

#[test]
fn controller_prompt_variants() {
    let prompts = Prompts::bundled().unwrap();
    // RLingua's code-template variant: another task's code as a template.
    let mut req =
        ControllerRequest::for_env(&prompts, "PandaStack", None, lingo::envs::schema).unwrap();
    req.template_env = Some("PandaPickAndPlace".into());
    let m = messages(&["1. plan"], |run| {
        let _ = generate_controller(run, &req);
    });
    insta::assert_snapshot!("controller_template__PandaStack", m[1..].join("\n"));

    // The RLBench-style interface with host primitives.
    let req = ControllerRequest {
        env: "ReachTarget".into(),
        schema: lingo::envs::schema("rlbench-pose").unwrap(),
        task: "Move the gripper to the red target and keep the gripper open.".into(),
        feedback: None,
        template_env: Some("PandaReach".into()),
        hints: Vec::new(),
    };
    let m = messages(&["1. plan"], |run| {
        let _ = generate_controller(run, &req);
    });
    let text = m.join("\n");
    assert!(text.contains(
        "- `get_action(current_pose, target_pose, gripper_open, action_limit, symmetric_z, euler_mask)"
    ));
    insta::assert_snapshot!("controller_primitives__rlbench", text);

    // The feedback turn and the phase-to-code turn.
    let mut req =
        ControllerRequest::for_env(&prompts, "PandaReach", None, lingo::envs::schema).unwrap();
    req.feedback = Some("It overshoots the target.".into());
    let ok = "```rhai\nfn controller(gripper_position, target_position) { clip(target_position - gripper_position, -0.05, 0.05) }\n```";
    let m = messages(&["1. plan", ok, ok], |run| {
        let _ = generate_controller(run, &req);
    });
    insta::assert_snapshot!("controller_feedback_turn", m[2..].join("\n"));
}

#[test]
fn reward_prompts() {
    for robot in lingo::envs::Robot::ALL {
        for (mode, coder_only, baseline) in [
            ("two_stage", false, false),
            ("coder_only", true, false),
            ("baseline", false, true),
        ] {
            let req = RewardRequest {
                robot: crate::reward_robot(robot),
                instruction: "Do the task".into(),
                coder_only,
                baseline,
            };
            // Two-stage: answer the descriptor so the coder request is sent too.
            let m = messages(
                &["[start of description]\n* described\n[end of description]"],
                |run| {
                    let _ = generate_reward(run, &req);
                },
            );
            insta::assert_snapshot!(format!("reward__{}__{mode}", robot.name()), m.join("\n"));
        }
    }
}

#[test]
fn repair_prompt() {
    let req = RewardRequest {
        robot: crate::reward_robot(lingo::envs::Robot::Manipulator),
        instruction: "Open the drawer".into(),
        coder_only: true,
        baseline: false,
    };
    let m = messages(&["```rhai\nreset_reward();\nset_l2_distance_reward(\"palm\", \"drawer_handel\");\nexecute_plan(None);\n```"], |run| {
        let _ = generate_reward(run, &req);
    });
    insta::assert_snapshot!("repair", m.last().unwrap());
}

#[test]
fn every_template_is_valid_and_hashed() {
    let prompts = Prompts::bundled().unwrap();
    for (name, _) in lingo::llm::TEMPLATES {
        let r = lingo::llm::template_ref(name);
        assert_eq!(r.sha256.len(), 64);
        // Strict undefined-variable mode: a template rendered without its
        // variables fails instead of silently printing nothing.
        assert!(
            prompts.render(name, serde_json::json!({})).is_err()
                || *name == "controller_code.jinja",
            "{name}"
        );
    }
}
