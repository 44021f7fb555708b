//! The Chat Completions client against a real HTTP server on 127.0.0.1,
//! started by each test: a few dozen lines that speak the wire format and
//! answer from a script.

use std::io::Write;
use std::net::TcpListener;
use std::thread;
use std::time::Duration;

use lingo::llm::{
    ApiKey, CachedProvider, ChatRequest, EndpointConfig, FileConfig, HttpProvider, LlmError,
    Message, Params, Prompts, Provider, RewardRequest, Run, Settings, Transcript,
};

#[path = "../support/chat_server.rs"]
mod chat_server;
use chat_server::{completion, ok, read_request, serve, status, Server};

fn provider(server: &Server) -> HttpProvider {
    let mut c = EndpointConfig::new(&server.url, "test-model");
    c.timeout = Duration::from_secs(5);
    c.max_retries = 2;
    c.backoff = Duration::from_millis(10);
    c.api_key = Some(ApiKey::new("sk-test-SECRET-42"));
    HttpProvider::new(c).unwrap()
}

fn request(text: &str) -> ChatRequest {
    ChatRequest {
        model: "test-model".into(),
        messages: vec![Message::system("You write lingo."), Message::user(text)],
        params: Params::default(),
        constraint: None,
    }
}

#[test]
fn success_returns_the_answer_the_model_name_and_usage() {
    let server = serve(vec![ok(completion("hello"))]);
    let r = provider(&server).complete(&request("hi")).unwrap();
    assert_eq!(r.content, "hello");
    assert_eq!(r.model, "test-model-2026-01");
    assert_eq!(r.finish_reason, "stop");
    assert_eq!(r.usage.total_tokens, 18);
    let got = server.received.lock().unwrap()[0].clone();
    assert_eq!(
        got.header("authorization"),
        Some("Bearer sk-test-SECRET-42")
    );
    assert_eq!(got.body["model"], "test-model");
    assert_eq!(got.body["messages"][1]["content"], "hi");
    assert_eq!(got.body["messages"][0]["role"], "system");
}

#[test]
fn a_429_is_retried_after_retry_after() {
    let mut limited = status(429, r#"{"error": {"message": "Rate limit reached"}}"#);
    limited.headers.push(("Retry-After", "0".into()));
    let server = serve(vec![limited, ok(completion("after the wait"))]);
    let r = provider(&server).complete(&request("hi")).unwrap();
    assert_eq!(r.content, "after the wait");
    assert_eq!(server.received.lock().unwrap().len(), 2);
}

#[test]
fn server_errors_until_the_retries_run_out() {
    let server = serve(vec![status(
        500,
        r#"{"error": {"message": "upstream overloaded"}}"#,
    )]);
    let e = provider(&server).complete(&request("hi")).unwrap_err();
    match &e {
        LlmError::RetriesExhausted {
            status,
            attempts,
            message,
            ..
        } => {
            assert_eq!((*status, *attempts), (500, 3));
            assert_eq!(message, "upstream overloaded");
        }
        other => panic!("{other:?}"),
    }
    assert!(
        e.to_string()
            .contains("answered 500 on all 3 attempts: upstream overloaded"),
        "{e}"
    );
    assert_eq!(server.received.lock().unwrap().len(), 3);
}

#[test]
fn a_slow_response_times_out() {
    let mut slow = ok(completion("too late"));
    slow.delay = Duration::from_secs(3);
    let server = serve(vec![slow]);
    let mut c = EndpointConfig::new(&server.url, "m");
    c.timeout = Duration::from_millis(300);
    let e = HttpProvider::new(c)
        .unwrap()
        .complete(&request("hi"))
        .unwrap_err();
    assert!(matches!(e, LlmError::Timeout { .. }), "{e:?}");
    assert!(e.to_string().contains("no response from"), "{e}");
    assert!(e.to_string().contains("300ms"), "{e}");
}

#[test]
fn malformed_json_is_reported_with_the_body() {
    let server = serve(vec![ok("{\"choices\": [ oops".into())]);
    let e = provider(&server).complete(&request("hi")).unwrap_err();
    assert!(matches!(e, LlmError::MalformedBody { .. }), "{e:?}");
    assert!(e.to_string().contains("malformed response body"), "{e}");
    assert!(e.to_string().contains("oops"), "{e}");
}

#[test]
fn missing_or_empty_choices_are_reported() {
    for body in [r#"{"model": "m"}"#, r#"{"model": "m", "choices": []}"#] {
        let server = serve(vec![ok(body.into())]);
        let e = provider(&server).complete(&request("hi")).unwrap_err();
        assert!(matches!(e, LlmError::EmptyChoice(_)), "{e:?}");
        assert!(
            e.to_string().contains("`choices` is missing or empty"),
            "{e}"
        );
    }
    let server = serve(vec![ok(completion(""))]);
    let e = provider(&server).complete(&request("hi")).unwrap_err();
    assert!(e.to_string().contains("the message is empty"), "{e}");
}

#[test]
fn auth_failures_and_content_filters_are_named() {
    let server = serve(vec![status(
        401,
        r#"{"error": {"message": "Incorrect API key provided"}}"#,
    )]);
    let e = provider(&server).complete(&request("hi")).unwrap_err();
    assert!(matches!(e, LlmError::Auth { status: 401, .. }), "{e:?}");
    assert!(e.to_string().contains("Incorrect API key provided"), "{e}");
    assert!(!e.to_string().contains("SECRET"), "{e}");
    assert_eq!(
        server.received.lock().unwrap().len(),
        1,
        "auth errors are not retried"
    );

    let filtered = serde_json::json!({"model": "m", "choices": [{"message": {"role": "assistant", "content": null}, "finish_reason": "content_filter"}]});
    let server = serve(vec![ok(filtered.to_string())]);
    let e = provider(&server).complete(&request("hi")).unwrap_err();
    assert!(matches!(e, LlmError::ContentFilter(_)), "{e:?}");

    let server = serve(vec![status(
        404,
        r#"{"error": {"message": "The model `x` does not exist"}}"#,
    )]);
    let e = provider(&server).complete(&request("hi")).unwrap_err();
    assert!(
        e.to_string()
            .contains("rejected the request (404): The model `x` does not exist"),
        "{e}"
    );
}

#[test]
fn an_unreachable_server_is_a_network_error() {
    let port = TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let c = EndpointConfig::new(format!("http://127.0.0.1:{port}/v1"), "m");
    let e = HttpProvider::new(c)
        .unwrap()
        .complete(&request("hi"))
        .unwrap_err();
    assert!(matches!(e, LlmError::Network { .. }), "{e:?}");
    assert!(e.to_string().contains("cannot reach"), "{e}");
}

/// A truncated code block goes back to the model with its diagnostics, in
/// the same conversation; the complete program that follows is accepted.
#[test]
fn a_truncated_code_block_is_repaired_over_http() {
    let truncated = "```rhai\nreset_reward();\nset_torso_targets(0.15, 0.0, 0.0, [0.0, 0.0], (), 0.0, ());\nexecute_pl";
    let complete = "```rhai\nreset_reward();\nset_torso_targets(0.15, 0.0, 0.0, [0.0, 0.0], (), 0.0, ());\nexecute_plan(3);\n```";
    let server = serve(vec![ok(completion(truncated)), ok(completion(complete))]);
    let provider = provider(&server);
    let prompts = Prompts::bundled().unwrap();
    let settings = Settings {
        model: "test-model".into(),
        ..Settings::default()
    };
    let req = RewardRequest {
        robot: crate::reward_robot(lingo::envs::Robot::Quadruped),
        instruction: "Sit down".into(),
        coder_only: true,
        baseline: false,
    };
    let mut t = Transcript::new("reward", req.to_json(), provider.describe());
    let mut run = Run {
        provider: &provider,
        settings: &settings,
        prompts: &prompts,
        transcript: &mut t,
    };
    let out = lingo::llm::generate_reward(&mut run, &req).unwrap();
    assert!(out.ok, "{}", out.diagnostics);
    assert_eq!(out.rounds, 1);
    let got = server.received.lock().unwrap().clone();
    assert_eq!(got.len(), 2);
    let msgs = got[1].body["messages"].as_array().unwrap();
    assert_eq!(
        msgs[msgs.len() - 2]["content"],
        truncated,
        "the bad answer stays in the conversation"
    );
    let feedback = msgs[msgs.len() - 1]["content"].as_str().unwrap();
    assert!(feedback.contains("repair round 1 of 3"), "{feedback}");
    assert!(feedback.contains("error[E0"), "{feedback}");
    // Provenance, and no key anywhere in the record.
    assert_eq!(t.exchanges[0].response.model, "test-model-2026-01");
    assert_eq!(t.usage.total_tokens, 36);
    let json = t.to_json();
    assert!(!json.contains("SECRET"));
    assert!(!format!("{provider:?}").contains("SECRET"));
}

#[test]
fn repair_gives_up_after_k_rounds_with_the_last_diagnostics() {
    let server = serve(vec![ok(completion(
        "```rhai\nset_torso_targets(None);\n```",
    ))]);
    let provider = provider(&server);
    let prompts = Prompts::bundled().unwrap();
    let settings = Settings {
        model: "m".into(),
        repair_rounds: 2,
        ..Settings::default()
    };
    let req = RewardRequest {
        robot: crate::reward_robot(lingo::envs::Robot::Quadruped),
        instruction: "Sit".into(),
        coder_only: true,
        baseline: false,
    };
    let mut t = Transcript::new("reward", req.to_json(), provider.describe());
    let mut run = Run {
        provider: &provider,
        settings: &settings,
        prompts: &prompts,
        transcript: &mut t,
    };
    let out = lingo::llm::generate_reward(&mut run, &req).unwrap();
    assert!(!out.ok);
    assert_eq!(out.rounds, 2);
    assert_eq!(server.received.lock().unwrap().len(), 3);
    let e = out.into_program().unwrap_err();
    assert!(e.to_string().contains("after 2 repair round(s)"), "{e}");
    assert!(e.to_string().contains("E0112"), "{e}");
    assert!(!t.outcomes[0].ok);
}

#[test]
fn constrain_sends_the_grammar() {
    let server = serve(vec![ok(completion("reset_reward();\nexecute_plan(2);"))]);
    let provider = provider(&server);
    let schema = lingo::envs::schema("quadruped-reward").unwrap();
    let mut req = request("hi");
    req.constraint = Some(lingo::llm::constraint(&schema));
    provider.complete(&req).unwrap();
    let got = server.received.lock().unwrap()[0].clone();
    let g = got.body["grammar"].as_str().unwrap();
    assert!(g.contains("root ::="), "llama.cpp servers take GBNF");
    assert!(g.contains("\\\"front_left\\\""));
}

#[test]
fn the_cache_answers_repeated_requests_without_the_server() {
    let server = serve(vec![ok(completion("cached answer"))]);
    let dir = std::env::temp_dir().join(format!("lingo-cache-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let cached = CachedProvider::new(provider(&server), &dir).unwrap();
    let a = cached.complete(&request("same")).unwrap();
    let b = cached.complete(&request("same")).unwrap();
    assert_eq!(a, b);
    assert_eq!(server.received.lock().unwrap().len(), 1);
    let files = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(files, 1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn config_comes_from_the_file_and_the_environment() {
    let file = FileConfig::parse("[llm]\nbase_url = \"http://127.0.0.1:8080/v1\"\nmodel = \"qwen\"\ntimeout_secs = 30\nconstraint_style = \"vllm\"\n").unwrap();
    let none = |_: &str| None;
    let c = file.endpoint(&none, None).unwrap().unwrap();
    assert_eq!(
        (c.base_url.as_str(), c.model.as_str()),
        ("http://127.0.0.1:8080/v1", "qwen")
    );
    assert_eq!(c.timeout, Duration::from_secs(30));
    assert!(c.api_key.is_none());
    let env = |k: &str| match k {
        "OPENAI_BASE_URL" => Some("https://api.example.com/v1/".to_string()),
        "OPENAI_API_KEY" => Some("sk-env".to_string()),
        _ => None,
    };
    let c = file.endpoint(&env, Some("gpt-x")).unwrap().unwrap();
    assert_eq!(c.base_url, "https://api.example.com/v1");
    assert_eq!(c.model, "gpt-x");
    assert_eq!(format!("{:?}", c.api_key), "Some(ApiKey(<redacted>))");
    assert!(
        FileConfig::default()
            .endpoint(&none, None)
            .unwrap()
            .is_none(),
        "nothing configured: replay"
    );
    let e = FileConfig::parse("[llm]\nbase_url = \"x\"\nmodell = \"typo\"\n").unwrap_err();
    assert!(e.to_string().contains("modell"), "{e}");
    let e = FileConfig::default()
        .endpoint(
            &|k| (k == "OPENAI_BASE_URL").then(|| "http://h/v1".into()),
            None,
        )
        .unwrap_err();
    assert!(e.to_string().contains("no model"), "{e}");
}

/// The CLI against the test server, configured only by the environment.
#[test]
fn lingo_generate_talks_to_a_configured_endpoint() {
    let program = "```rhai\nreset_reward();\nset_torso_targets(0.3, 0.0, 0.0, [0.0, 0.0], (), deg2rad(180), ());\nexecute_plan(3);\n```";
    let server = serve(vec![
        ok(completion(
            "[start of description]\n* face west\n[end of description]",
        )),
        ok(completion(program)),
    ]);
    let dir = std::env::temp_dir().join(format!("lingo-cli-http-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lingo"))
        .args([
            "generate",
            "reward",
            "--robot",
            "quadruped",
            "--instruction",
            "Face sunset",
            "--model",
            "test-model",
        ])
        .env("OPENAI_BASE_URL", &server.url)
        .env("OPENAI_API_KEY", "sk-test-SECRET-42")
        .current_dir(&dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains(&format!("asking {}", server.url)),
        "{stderr}"
    );
    let written = std::fs::read_to_string(dir.join("face_sunset.rhai")).unwrap();
    assert!(written.contains("deg2rad(180)"));
    let transcript = std::fs::read_to_string(dir.join("face_sunset.transcript.json")).unwrap();
    assert!(!transcript.contains("SECRET"));
    assert!(transcript.contains("test-model-2026-01"));
    assert!(!stderr.contains("SECRET"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A server that answers 200 and then streams `total` bytes (no length
/// given, so the client reads until the server stops), or claims `claim`
/// bytes in Content-Length.
fn serve_flood(total: usize, claim: Option<u64>) -> String {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let url = format!("http://{}/v1", listener.local_addr().unwrap());
    thread::spawn(move || {
        // One connection at most: the client does not retry a fatal error.
        if let Some(Ok(mut stream)) = listener.incoming().next() {
            read_request(&stream);
            let head = match claim {
                Some(n) => format!("HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: {n}\r\n\r\n"),
                None => "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nConnection: close\r\n\r\n".to_string(),
            };
            let _ = stream.write_all(head.as_bytes());
            let chunk = vec![b' '; 64 << 10];
            let mut sent = 0;
            // Bounded: stops when the client hangs up or after `total`.
            while sent < total && stream.write_all(&chunk).is_ok() {
                sent += chunk.len();
            }
        }
    });
    url
}

#[test]
fn an_endless_body_is_cut_off_at_the_limit() {
    let url = serve_flood(256 << 20, None);
    let mut c = EndpointConfig::new(&url, "m");
    c.timeout = Duration::from_secs(20);
    c.max_retries = 0;
    let err = HttpProvider::new(c)
        .unwrap()
        .complete(&request("hi"))
        .unwrap_err();
    assert!(matches!(err, LlmError::ResponseTooLarge { .. }), "{err}");
    assert!(err.to_string().contains("more than"), "{err}");
}

#[test]
fn a_huge_declared_length_is_refused_before_reading() {
    let url = serve_flood(1 << 20, Some(5 << 30));
    let mut c = EndpointConfig::new(&url, "m");
    c.max_retries = 0;
    let err = HttpProvider::new(c)
        .unwrap()
        .complete(&request("hi"))
        .unwrap_err();
    assert!(matches!(err, LlmError::ResponseTooLarge { .. }), "{err}");
}

#[test]
fn a_key_in_the_url_never_reaches_messages_or_transcripts() {
    let mut c = EndpointConfig::new("http://me:sk-in-url-SECRET@127.0.0.1:9/v1", "m");
    c.max_retries = 0;
    let p = HttpProvider::new(c).unwrap();
    assert!(!p.describe().contains("SECRET"), "{}", p.describe());
    let t = Transcript::new("controller", serde_json::json!({}), p.describe());
    assert!(!serde_json::to_string(&t).unwrap().contains("SECRET"));
    let err = p.complete(&request("hi")).unwrap_err();
    assert!(!err.to_string().contains("SECRET"), "{err}");
}
