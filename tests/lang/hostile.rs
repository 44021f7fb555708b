//! Hostile input: each must end in a diagnostic or a runtime error within
//! one second, never a panic, a hang or a crash. The check runs on its own
//! thread so a hang is reported instead of stalling the suite; each case
//! takes milliseconds, so the one-second bound is a liveness check, not a
//! speed measurement.

use crate::common;
use crate::harness;

use common::same_as_rhai;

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

// ---------------------------------------------------------------------
// The sandbox's promises, one regression test per class of break found
// by review: each ends in a diagnostic within one second, with its code.

/// The error codes of checking `src` (a raw answer or a program), within
/// one second on its own thread.
fn codes_within_a_second(
    name: &str,
    src: String,
    schema: lingo::lang::schema::Schema,
) -> Vec<lingo::lang::diagnostic::Code> {
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .stack_size(8 << 20)
        .spawn(move || {
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                lingo::runtime::check_answer(&src, &schema)
                    .result
                    .error_codes()
            }));
            let _ = tx.send(r);
        })
        .unwrap();
    match rx.recv_timeout(Duration::from_secs(1)) {
        Ok(Ok(codes)) => codes,
        Ok(Err(_)) => panic!("{name}: panicked"),
        Err(_) => panic!("{name}: no answer within one second"),
    }
}

fn hostile(file: &str) -> (String, lingo::lang::schema::Schema) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/corpus/hostile")
        .join(file);
    let schema = path
        .parent()
        .unwrap()
        .file_name()
        .unwrap()
        .to_str()
        .unwrap()
        .to_string();
    (
        std::fs::read_to_string(&path).unwrap(),
        lingo::envs::schema(&schema).unwrap(),
    )
}

use lingo::lang::diagnostic::Code;

#[test]
fn operation_bounds_saturate_instead_of_wrapping() {
    for file in [
        "panda-pick-and-place/bound-wraps-in-value-block.rhai",
        "panda-pick-and-place/bound-wraps-through-helper.rhai",
        "panda-pick-and-place/bound-wraps-nested-loops.rhai",
        "panda-pick-and-place/bound-wraps-in-builtin-argument.rhai",
        "quadruped-reward/bound-wraps-in-reward.rhai",
    ] {
        let (src, schema) = hostile(file);
        let codes = codes_within_a_second(file, src, schema);
        assert!(codes.contains(&Code::OperationBound), "{file}: {codes:?}");
    }
}

#[test]
fn helper_instances_are_capped() {
    let (src, schema) = harness::generated("helper-chain");
    let codes = codes_within_a_second("helper chain", src, schema);
    assert!(codes.contains(&Code::TooManyInstances), "{codes:?}");
}

#[test]
fn reward_helpers_calling_twice_check_in_linear_time() {
    let (src, schema) = harness::generated("plan-chain");
    let codes = codes_within_a_second("plan chain", src, schema);
    assert!(codes.contains(&Code::PlanLimit), "{codes:?}");
}

#[test]
fn thousands_of_unknown_names_check_quickly() {
    let (src, schema) = harness::generated("unknown-names");
    let codes = codes_within_a_second("unknown names", src, schema);
    assert!(codes.contains(&Code::UnknownVariable));
    let (src, schema) = harness::generated("many-locals");
    let codes = codes_within_a_second("many locals", src, schema);
    assert_eq!(codes, [Code::SourceLimit]);
}

#[test]
fn a_one_line_file_of_bad_arguments_renders_briefly() {
    let (line, schema) = harness::generated("one-line-bad-arguments");
    let start = std::time::Instant::now();
    let checked = lingo::runtime::check_answer(&line, &schema);
    assert!(!checked.result.is_ok());
    let mut out = Vec::new();
    lingo::lang::diagnostic::render_human(
        &mut out,
        "x.rhai",
        &line,
        &checked.result.diagnostics,
        false,
    )
    .unwrap();
    assert!(out.len() < 200_000, "{} bytes", out.len());
    assert!(
        start.elapsed() < Duration::from_secs(1),
        "{:?}",
        start.elapsed()
    );
}

#[test]
fn answers_with_many_blocks_extract_in_linear_time() {
    let (answer, schema) = harness::generated("many-blocks");
    assert!(answer.len() > 900_000);
    let codes = codes_within_a_second("many blocks", answer, schema);
    assert_eq!(codes, [Code::ConflictingPrograms]);
}

#[test]
fn plans_are_bounded_in_number_and_time() {
    for file in [
        "quadruped-reward/many-plans.rhai",
        "quadruped-reward/endless-plan.rhai",
    ] {
        let (src, schema) = hostile(file);
        let codes = codes_within_a_second(file, src, schema);
        assert!(codes.contains(&Code::PlanLimit), "{file}: {codes:?}");
    }
    // What the checker cannot see is stopped at run time.
    let schema = lingo::envs::schema("quadruped-reward").unwrap();
    let src = "reset_reward();\nlet d = 400.0;\nfor i in 0..2 { set_torso_targets(0.3, 0.0, 0.0, (), [0.5, 0.0], 0.0, ()); execute_plan(d); }\n";
    let program = lingo::runtime::RewardProgram::compile(src, &schema).unwrap();
    assert!(matches!(
        program.run(),
        Err(lingo::runtime::RuntimeError::PlanLimit(_))
    ));
}

#[test]
fn unchanged_terms_are_shared_between_plans() {
    let schema = lingo::envs::schema("quadruped-reward").unwrap();
    let src = "set_torso_targets(0.3, 0.0, 0.0, (), [0.5, 0.0], 0.0, ());\nexecute_plan(1);\nexecute_plan(1);\n";
    let spec = lingo::runtime::RewardProgram::compile(src, &schema)
        .unwrap()
        .run()
        .unwrap();
    assert!(std::sync::Arc::ptr_eq(
        &spec.plans[0].terms,
        &spec.plans[1].terms
    ));
}

#[test]
fn jumps_that_leave_a_value_behave_as_in_rhai() {
    // The two reproducers: the `return` inside a value block was dropped
    // (the gripper moved; Rhai returns zeros), the one inside an `if`
    // expression was refused by the compiler.
    let (src, schema) = hostile("panda-pick-and-place/return-inside-value-block.rhai");
    assert_eq!(same_as_rhai(&src, &schema, &[]), [0.0; 4]);
    let (src, schema) = hostile("panda-pick-and-place/return-inside-if-expression.rhai");
    for fingers in [0.03, 0.07] {
        let out = same_as_rhai(&src, &schema, &[("gripper_finger_distance", &[fingers])]);
        let want = if fingers > 0.04 {
            [0.0, 0.0, 0.0, 0.05]
        } else {
            [1.0, 0.0, 0.0, 0.0]
        };
        assert_eq!(out, want);
    }
    // `break` and `continue` out of values inside loops, jumps in
    // conditions, arguments, helper bodies and a function's result, and a
    // store that must not happen once the jump is taken.
    let schema = lingo::envs::schema("panda-reach").unwrap();
    for src in [
        "fn controller(gripper_position) { let s = 0.0; for i in 0..5 { let x = if i == 3 { break; } else { 1.0 }; s += x; } [s, 0.0, 0.0] }",
        "fn controller(gripper_position) { let s = 0.0; let w = 0.0; for i in 0..5 { s = { if i == 2 { continue; } i * 1.0 } + { w += 1.0; 0.5 }; } [s, w, 0.0] }",
        "fn controller(gripper_position) { if ({ if gripper_position.x > 0.0 { return [9.0, 0.0, 0.0]; } true }) { [1.0, 0.0, 0.0] } else { [2.0, 0.0, 0.0] } }",
        "fn h(x) { let y = if x > 0.5 { return x * 2.0; } else { x }; y + 100.0 }\nfn controller(gripper_position) { [h(0.25), h(0.75), clip(h({ if gripper_position.y > 0.0 { return [7.0, 7.0, 7.0]; } 0.1 }), 0.0, 1000.0)] }",
        "fn controller(gripper_position) { let v = zeros(3); let k = 0; for i in 0..4 { v[{ if i == 3 { break; } i }] = i * 1.0; k += 1; } [v.x + v.y + v.z, k * 1.0, 0.0] }",
        "fn controller(gripper_position) { gripper_position * { if gripper_position.z < 0.0 { return [0.0, 0.0, -1.0]; } 2.0 } }",
    ] {
        for p in [[0.1, 0.2, 0.3], [-0.1, -0.2, -0.3]] {
            same_as_rhai(src, &schema, &[("gripper_position", &p)]);
        }
    }
}

#[test]
fn inclusive_ranges_at_the_edge_run_as_rhai_runs_them() {
    let (src, schema) = hostile("panda-pick-and-place/inclusive-range-at-max.rhai");
    let mut c = Controller::compile(&src, &schema).unwrap();
    let inputs = c.inputs();
    let mut out = [0.0; 4];
    c.act(&inputs, &mut out).unwrap();
    let rhai = lingo::runtime::reference::ReferenceController::new(&src, &schema)
        .unwrap()
        .call(&inputs)
        .unwrap();
    assert_eq!(out[0], 3.0);
    assert_eq!(rhai[0], 3.0);
}

#[test]
fn schemas_that_the_compiler_could_not_honour_are_refused() {
    let wide: String = (0..17)
        .map(|i| format!("{{ name = \"a{i}\", type = \"float\" }}"))
        .collect::<Vec<_>>()
        .join(", ");
    let toml = format!("name = \"w\"\nkind = \"controller\"\noutput = \"float\"\n[[functions]]\nname = \"wide\"\nkind = \"host\"\nreturns = \"float\"\nparams = [{wide}]\n");
    let e = lingo::lang::schema::Schema::from_toml(&toml).unwrap_err();
    assert!(e.to_string().contains("at most 16"), "{e}");
    // A default must be a value of its parameter's type: a bool's 0 or 1,
    // a vector's one finite number; a quaternion takes none.
    let with_default = |ty: &str, d: &str| {
        format!("name = \"w\"\nkind = \"controller\"\noutput = \"float\"\n[[functions]]\nname = \"f\"\nkind = \"host\"\nreturns = \"float\"\nparams = [{{ name = \"v\", type = \"{ty}\", default = {d} }}]\n")
    };
    for (ty, d) in [("quat", "1.0"), ("bool", "0.5"), ("vec3", "nan")] {
        let e = lingo::lang::schema::Schema::from_toml(&with_default(ty, d)).unwrap_err();
        assert!(e.to_string().contains("take a default"), "{ty} = {d}: {e}");
    }
    for (ty, d) in [("bool", "1.0"), ("vec3", "1.0")] {
        lingo::lang::schema::Schema::from_toml(&with_default(ty, d)).unwrap();
    }
    let budget = "name = \"w\"\nkind = \"controller\"\noutput = \"float\"\nmax_operations = 18446744073709551615\n";
    assert!(lingo::lang::schema::Schema::from_toml(budget).is_err());
}

#[test]
fn fixes_find_the_parameter_list_whatever_the_spacing() {
    for file in [
        "panda-pick-and-place/fix-missing-input-two-spaces.rhai",
        "panda-pick-and-place/fix-missing-input-tab.rhai",
    ] {
        let (src, schema) = hostile(file);
        let (fixed, n) = lingo::lang::fix::fix_all(&src, &schema, 16);
        assert!(n > 0, "{file}: nothing fixed");
        assert!(
            lingo::lang::check_source(&fixed, &schema).is_ok(),
            "{file}:\n{fixed}"
        );
        assert!(
            fixed.contains("controller(gripper_position, object_position)"),
            "{fixed}"
        );
        assert_eq!(
            fixed.matches("object_position").count(),
            src.matches("object_position").count() + 1
        );
    }
}

#[test]
fn the_second_wall_counts_what_the_bound_counts() {
    let schema = lingo::envs::schema("panda-reach").unwrap();
    let src = "fn h(x) { let s = x; for i in 0..10 { s += 1.0; } s }\nfn controller(gripper_position) { let s = 0.0; for i in 0..5 { for j in 0..4 { s += h(1.0); } } [s, 0.0, 0.0] }";
    let mut c = Controller::compile(src, &schema).unwrap();
    let inputs = c.inputs();
    let mut out = [0.0; 3];
    c.act(&inputs, &mut out).unwrap();
    assert_eq!(out[0], 220.0);
    assert!(
        c.operations() > 0 && c.operations() <= c.program().op_bound,
        "{} > {}",
        c.operations(),
        c.program().op_bound
    );
}

#[test]
fn reward_api_calls_used_as_values_are_diagnosed() {
    // Found by the fuzzer: `lingo fix` turned a typo into `execute_plan`
    // inside an argument, which lingo dropped and Rhai ran.
    let schema = lingo::envs::schema("quadruped-reward").unwrap();
    for src in [
        "reset_reward();\nset_torso_targets(0, 0.0, 0.0, [0.0, 0.0], execute_plan(), 0.0, ());\nexecute_plan(2);",
        "let x = reset_reward();\nexecute_plan(2);",
    ] {
        let codes = codes_within_a_second("api call as value", src.to_string(), schema.clone());
        assert!(codes.contains(&Code::ApiCallAsValue), "{src}: {codes:?}");
    }
    // As statements, inside value blocks too, they are fine.
    let ok = "let y = { execute_plan(1); 2.0 };\nset_torso_targets(y * 0.1, 0.0, 0.0, [0.0, 0.0], (), 0.0, ());\nexecute_plan(2);";
    assert!(lingo::lang::check_source(ok, &schema).is_ok());
}

#[test]
fn an_int_and_a_float_where_one_type_is_needed_are_diagnosed() {
    // Found by the fuzzer: lingo made `if c { i } else { x }` a float, Rhai
    // kept `i` an int on its path, so `abs(i64::MIN)` overflowed there
    // only; with ordinary values `x / 2` differs the same way.
    let schema = lingo::envs::schema("panda-reach").unwrap();
    let src = "fn controller(gripper_position) { let x = if gripper_position.x > 0.0 { 1 } else { 0.5 }; [x, 0.0, 0.0] }";
    let checked = lingo::lang::check_source(src, &schema);
    assert_eq!(checked.error_codes(), [Code::TypeMismatch]);
    let (fixed, n) = lingo::lang::fix::fix_all(src, &schema, 4);
    assert_eq!(n, 1);
    assert!(
        fixed.contains("{ 1.0 }") && lingo::lang::check_source(&fixed, &schema).is_ok(),
        "{fixed}"
    );
    let ret = "fn h(x) { if x > 0.0 { return 1; } 0.5 }\nfn controller(gripper_position) { [h(gripper_position.x), 0.0, 0.0] }";
    assert_eq!(
        lingo::lang::check_source(ret, &schema).error_codes(),
        [Code::TypeMismatch]
    );
}

#[test]
fn an_int_stored_in_a_float_and_vector_add_assign_mean_what_rhai_means() {
    // Found by the fuzzer: `f = i;` on a float `f` made it an int in Rhai
    // only; `v += 1` appended to the array in Rhai's built-in operator.
    let schema = lingo::envs::schema("panda-reach").unwrap();
    let src = "fn controller(gripper_position) { let f = 0.5; f = 3; [f, 0.0, 0.0] }";
    assert_eq!(
        lingo::lang::check_source(src, &schema).error_codes(),
        [Code::TypeMismatch]
    );
    let (fixed, _) = lingo::lang::fix::fix_all(src, &schema, 4);
    assert!(fixed.contains("f = 3.0;"), "{fixed}");
    let ok = "fn controller(gripper_position) { let f = 0.5; f += 3; let d = gripper_position; d += 1; d += [0.5, 0.5, 0.5]; [f, d.x, d.z] }";
    same_as_rhai(ok, &schema, &[("gripper_position", &[0.1, 0.2, 0.3])]);
}

#[test]
fn stored_vectors_with_int_components_are_diagnosed() {
    // Rhai keeps the ints of a stored array, so `v[0] / 2` was 0 there and
    // 0.5 in lingo.
    let schema = lingo::envs::schema("panda-reach").unwrap();
    for src in [
        "fn controller(gripper_position) { let v = [1, 2, 3]; let y = v[0] / 2; [y, 0.0, 0.0] }",
        "fn controller(gripper_position) { let k = 2; let v = if k > 1 { [k, 0.0, 0.0] } else { gripper_position }; v }",
        "fn h(v) { v.x / 2 }\nfn controller(gripper_position) { [h([1, 2, 3]), 0.0, 0.0] }",
        "fn h() { [1, 0, 0] }\nfn controller(gripper_position) { h() }",
    ] {
        let codes = lingo::lang::check_source(src, &schema).error_codes();
        assert_eq!(codes, [Code::TypeMismatch], "{src}");
    }
    let (fixed, _) = lingo::lang::fix::fix_all(
        "fn controller(gripper_position) { let v = [1, 2, 3]; let y = v[0] / 2; [y, 0.0, 0.0] }",
        &schema,
        4,
    );
    assert!(fixed.contains("[1.0, 2.0, 3.0]"), "{fixed}");
    // Used at once, int components mean the same in both.
    for ok in [
        "fn controller(gripper_position) { [1, 0, 0] }",
        "fn controller(gripper_position) { let n = norm([1, 2, 2]); gripper_position * n + [0, 1, 0] }",
    ] {
        same_as_rhai(ok, &schema, &[("gripper_position", &[0.1, 0.2, 0.3])]);
    }
}
