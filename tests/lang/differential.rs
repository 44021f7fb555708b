//! Differential tests: every valid corpus program runs on random inputs
//! through the closure compiler and through Rhai's own evaluator; outputs
//! must agree within 1e-12 relative, and errors must coincide. Any
//! difference is a compiler bug.

use crate::common;

use common::{corpus, program_of, same_as_rhai, schema_of};
use lingo::lang::schema::{Schema, ValueType};
use lingo::runtime::reference::{run_reward, ReferenceController};
use lingo::runtime::{Controller, Inputs, RewardProgram};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

fn close(a: f64, b: f64) -> bool {
    a == b
        || (a.is_nan() && b.is_nan())
        || (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300)
}

fn input_strategy(schema: &Schema) -> impl Strategy<Value = Vec<f64>> {
    let parts: Vec<BoxedStrategy<Vec<f64>>> = schema
        .inputs
        .iter()
        .map(|i| match &i.ty {
            ValueType::Bool => prop::bool::ANY
                .prop_map(|b| vec![f64::from(u8::from(b))])
                .boxed(),
            ty => {
                // Mostly workspace-sized values, sometimes exact zeros and
                // far values, so degenerate branches are exercised too.
                let one = prop_oneof![8 => -0.3f64..0.3, 1 => Just(0.0), 1 => -5.0f64..5.0];
                prop::collection::vec(one, ty.width()).boxed()
            }
        })
        .collect();
    parts.prop_map(|v| v.concat())
}

#[test]
fn compiled_controllers_agree_with_rhai() {
    let mut checked = 0;
    for path in corpus("valid") {
        let schema = schema_of(&path);
        if !schema.is_controller() {
            continue;
        }
        let answer = std::fs::read_to_string(&path).unwrap();
        let (program, _) = program_of(&answer, &schema);
        let compiled = std::cell::RefCell::new(Controller::compile(program, &schema).unwrap());
        let reference = ReferenceController::new(program, &schema).unwrap();
        let mut runner = TestRunner::new(Config {
            cases: 128,
            failure_persistence: None,
            ..Config::default()
        });
        let result = runner.run(&input_strategy(&schema), |flat| {
            let mut inputs = Inputs::for_schema(&schema);
            inputs.as_mut_slice().copy_from_slice(&flat);
            let mut compiled = compiled.borrow_mut();
            let mut out = vec![0.0; compiled.output_width()];
            let fast = compiled.act_flat(&flat, &mut out);
            let slow = reference.call(&inputs);
            match (fast, slow) {
                (Ok(()), Ok(r)) => {
                    prop_assert_eq!(out.len(), r.len());
                    for (a, b) in out.iter().zip(&r) {
                        prop_assert!(close(*a, *b), "compiled {:?} vs rhai {:?}", out, r);
                    }
                }
                (Err(lingo::runtime::RuntimeError::NonFinite { .. }), Ok(r)) => {
                    prop_assert!(
                        r.iter().any(|x| !x.is_finite()),
                        "compiled non-finite, rhai {:?}",
                        r
                    );
                }
                (Err(_), Err(_)) => {}
                (a, b) => prop_assert!(
                    false,
                    "compiled {:?} vs rhai {:?}",
                    a.map(|_| out.clone()),
                    b
                ),
            }
            Ok(())
        });
        if let Err(e) = result {
            panic!("{}: {e}", path.display());
        }
        checked += 1;
    }
    assert!(checked >= 25, "only {checked} controllers");
}

#[test]
fn compiled_rewards_agree_with_rhai() {
    let mut checked = 0;
    for path in corpus("valid") {
        let schema = schema_of(&path);
        if schema.is_controller() {
            continue;
        }
        let answer = std::fs::read_to_string(&path).unwrap();
        let (program, _) = program_of(&answer, &schema);
        let fast = RewardProgram::compile(program, &schema)
            .unwrap()
            .run()
            .unwrap();
        let slow = run_reward(program, &schema).unwrap();
        assert_eq!(fast, slow, "{}", path.display());
        assert!(!fast.plans.is_empty());
        checked += 1;
    }
    assert!(checked >= 10);
}

/// Runtime errors must coincide: both paths fail on a bad dynamic index
/// and on integer overflow.
#[test]
fn runtime_errors_agree() {
    let schema = lingo::envs::schema("panda-reach").unwrap();
    for src in [
        "fn controller(gripper_position) { let k = 0; for i in 0..5 { k = i; } [gripper_position[k], 0.0, 0.0] }",
        "fn controller(gripper_position) { let big = 9223372036854775807; for i in 0..2 { big += i; } [0.0, 0.0, 0.0] }",
        "fn controller(gripper_position) { let z = 0; for i in 0..1 { z = 10 / i; } [0.0, 0.0, 0.0] }",
    ] {
        let mut c = Controller::compile(src, &schema).unwrap();
        let inputs = c.inputs();
        let mut out = [0.0; 3];
        assert!(c.act(&inputs, &mut out).is_err(), "{src}");
        assert!(ReferenceController::new(src, &schema).unwrap().call(&inputs).is_err(), "{src}");
    }
}

/// Float comparisons are IEEE 754 in both paths. Rhai's default build
/// compares with a relative epsilon (there `1.0 < inf` is false and
/// `0.1 + 0.2 == 0.3` true); the fuzzer found the difference, and lingo's
/// reference evaluator registers IEEE comparisons.
#[test]
fn float_comparisons_are_ieee_in_both_paths() {
    let schema = lingo::envs::schema("panda-reach").unwrap();
    let src = "fn controller(gripper_position) {
        let big = 1e308 * 10.0;
        let a = if 1.0 < big { 1.0 } else { 0.0 };
        let b = if 0.1 + 0.2 == 0.3 { 1.0 } else { 0.0 };
        let c = if !(big >= -0.3) { 1.0 } else { -(2.0) };
        [a, b, c]
    }";
    assert_eq!(same_as_rhai(src, &schema, &[]), [1.0, 0.0, -2.0]);
}

/// Rhai passes a variable operand by reference and reads it when the
/// operator or function runs, after every operand is evaluated; the
/// compiler defers such reads where a later operand assigns. Found by the
/// fuzzer (`a + { a = 2.0; 1.0 }` was 2.0 compiled, 3.0 in Rhai).
#[test]
fn variable_operands_are_read_when_the_operator_runs() {
    let schema = lingo::envs::schema("panda-pick-and-place").unwrap();
    for src in [
        "fn controller(gripper_finger_distance) { let a = gripper_finger_distance + { gripper_finger_distance *= 2.0; 10.0 }; [a, 0.0, 0.0, 0.0] }",
        "fn controller(gripper_position) { let a = 1.0; let b = max(a, { a = 20.0; 10.0 }); let c = a < { a = -1.0; 0.0 }; [b, if c { 1.0 } else { 0.0 }, a, 0.0] }",
        "fn controller(gripper_position) { let v = [1.0, 1.0, 1.0]; let w = v + { v = [5.0, 5.0, 5.0]; [1.0, 1.0, 1.0] }; let x = v.x + { v.x = 7.0; 1.0 }; [w.x, x, v.x, 0.0] }",
        "fn controller(gripper_position) { let k = 1; let j = k * { k = 3; 2 }; let v = [1.0, 1.0, 1.0]; let w = [v.x, { v.x = 5.0; 1.0 }, v.x]; [j * 1.0, w.x, w.z, 0.0] }",
        "fn controller(gripper_position) { let k = 1; let a = k + { k = 5; 0.5 }; let b = max(k, { k = 7; 0.5 }); [a, b, 0.0, 0.0] }",
    ] {
        same_as_rhai(src, &schema, &[("gripper_finger_distance", &[0.04])]);
    }
}
