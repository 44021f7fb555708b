//! Hostile input: each must end in a diagnostic or a runtime error within
//! one second, never a panic, a hang or a crash. The check runs on its own
//! thread so a hang is reported instead of stalling the suite; each case
//! takes milliseconds, so the one-second bound is a liveness check, not a
//! speed measurement.

use std::sync::mpsc;
use std::time::Duration;

use lingo::lang::check_source;
use lingo::runtime::{Controller, NonFinite};

fn ends_with_diagnostic(name: &str, src: String, schema: &str) {
    let schema = lingo::envs::schema(schema).unwrap();
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .stack_size(8 << 20)
        .spawn(move || {
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                check_source(&src, &schema)
            }));
            let _ = tx.send(r.map(|c| (c.is_ok(), c.error_codes())));
        })
        .unwrap();
    match rx.recv_timeout(Duration::from_secs(1)) {
        Ok(Ok((ok, codes))) => assert!(!ok && !codes.is_empty(), "{name}: accepted ({codes:?})"),
        Ok(Err(_)) => panic!("{name}: panicked"),
        Err(_) => panic!("{name}: no answer within one second"),
    }
}

#[test]
fn infinite_loops_are_rejected() {
    ends_with_diagnostic(
        "loop",
        "fn controller(gripper_position) { loop { } }".into(),
        "panda-reach",
    );
    ends_with_diagnostic(
        "while",
        "fn controller(gripper_position) { while true { } gripper_position }".into(),
        "panda-reach",
    );
    ends_with_diagnostic(
        "do",
        "fn controller(gripper_position) { do { } while true; gripper_position }".into(),
        "panda-reach",
    );
}

#[test]
fn recursion_is_rejected() {
    ends_with_diagnostic(
        "self",
        "fn f(x) { f(x) }\nfn controller(gripper_position) { f(gripper_position) }".into(),
        "panda-reach",
    );
}

#[test]
fn allocation_bombs_are_rejected() {
    ends_with_diagnostic(
        "zeros",
        "fn controller(gripper_position) { let v = zeros(1000000000); gripper_position }".into(),
        "panda-reach",
    );
    let nested = "for i in 0..100000 { for j in 0..100000 { for k in 0..100000 { x += 1.0; } } }";
    ends_with_diagnostic(
        "ops",
        format!("fn controller(gripper_position) {{ let x = 0.0; {nested} gripper_position }}"),
        "panda-reach",
    );
    let big: Vec<String> = (0..5000).map(|i| format!("{i}.0")).collect();
    ends_with_diagnostic(
        "literal",
        format!(
            "fn controller(gripper_position) {{ let v = [{}]; gripper_position }}",
            big.join(",")
        ),
        "panda-reach",
    );
}

#[test]
fn deep_nesting_is_rejected() {
    let deep = format!(
        "fn controller(gripper_position) {{ let x = {}1.0{}; gripper_position }}",
        "(".repeat(20_000),
        ")".repeat(20_000)
    );
    ends_with_diagnostic("parens", deep, "panda-reach");
    let blocks = format!(
        "fn controller(gripper_position) {{ {} gripper_position {} }}",
        "{".repeat(20_000),
        "}".repeat(20_000)
    );
    ends_with_diagnostic("blocks", blocks, "panda-reach");
    let ifs = format!(
        "fn controller(gripper_position) {{ {} gripper_position {} }}",
        "if true { ".repeat(20_000),
        "}".repeat(20_000)
    );
    ends_with_diagnostic("ifs", ifs, "panda-reach");
}

#[test]
fn huge_and_random_input_is_rejected() {
    ends_with_diagnostic("10MB", "x".repeat(10 << 20), "panda-reach");
    // Deterministic pseudo-random bytes, made valid UTF-8 lossily.
    let mut state = 0x243F_6A88_85A3_08D3u64;
    for round in 0..50 {
        let bytes: Vec<u8> = (0..4096)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 24) as u8
            })
            .collect();
        ends_with_diagnostic(
            &format!("random{round}"),
            String::from_utf8_lossy(&bytes).into_owned(),
            "panda-reach",
        );
    }
}

#[test]
fn nan_outputs_are_errors_by_default_and_clamped_on_request() {
    let schema = lingo::envs::schema("panda-reach").unwrap();
    let mut c = Controller::compile(
        "fn controller(gripper_position) { gripper_position / 0.0 * 0.0 }",
        &schema,
    )
    .unwrap();
    let inputs = c.inputs();
    let mut out = [0.0; 3];
    assert!(matches!(
        c.act(&inputs, &mut out),
        Err(lingo::runtime::RuntimeError::NonFinite { .. })
    ));
    c.set_non_finite(NonFinite::Clamp);
    c.act(&inputs, &mut out).unwrap();
    assert_eq!(out, [0.0; 3]);
    let mut nan_in = c.inputs();
    nan_in
        .set("gripper_position", &[f64::NAN, 0.0, 0.0])
        .unwrap();
    let mut strict = Controller::compile(
        "fn controller(gripper_position) { clip(gripper_position, -0.05, 0.05) }",
        &schema,
    )
    .unwrap();
    assert!(
        strict.act(&nan_in, &mut out).is_err(),
        "NaN input must not be clipped into a valid action"
    );
}
