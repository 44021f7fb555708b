use lingo::runtime::{reference, Controller, RewardProgram};

#[test]
fn design_examples_run() {
    let schema = lingo::envs::schema("panda-pick-and-place").unwrap();
    let src = r#"
fn controller(gripper_position, gripper_finger_distance, object_position, target_position) {
    let out = zeros(4);
    let d = norm(object_position - gripper_position);
    if gripper_finger_distance < 0.06 {
        out[3] = 0.05;                       // open first
    } else {
        out.xyz = (object_position - gripper_position) / max(d, 1e-9) * min(d, 0.05);
    }
    out
}"#;
    let checked = lingo::lang::check_source(src, &schema);
    assert!(checked.is_ok(), "{:#?}", checked.diagnostics);
    println!("{}", checked.program.as_ref().unwrap());
    let mut c = Controller::compile(src, &schema).unwrap();
    let mut inputs = c.inputs();
    inputs.set("gripper_position", &[0.0, 0.0, 0.2]).unwrap();
    inputs.set("object_position", &[0.1, 0.0, 0.02]).unwrap();
    inputs.set_scalar("gripper_finger_distance", 0.08).unwrap();
    let mut out = [0.0; 4];
    c.act(&inputs, &mut out).unwrap();
    let r = reference::ReferenceController::new(src, &schema)
        .unwrap()
        .call(&inputs)
        .unwrap();
    assert_eq!(out.to_vec(), r);
    println!("{out:?}");

    let schema = lingo::envs::schema("manipulator-reward").unwrap();
    let src = "reset_reward();\nset_l2_distance_reward(\"palm\", \"drawer_handle\");\nset_joint_fraction_reward(\"drawer\", 1);\nexecute_plan(4);";
    let spec = RewardProgram::compile(src, &schema).unwrap().run().unwrap();
    assert_eq!(spec, reference::run_reward(src, &schema).unwrap());
    println!("{spec:?}");
}

/// Regression: a closure's body lies inside its enclosing function's span;
/// its statements were once checked as part of that function, depending on
/// rhai's (build-seeded) hash order.
#[test]
fn closure_body_is_not_checked_as_the_enclosing_function() {
    let schema = lingo::envs::schema("panda-reach").unwrap();
    let r = lingo::lang::check_source(
        "fn controller(gripper_position) {\n    let f = |x| x * 2.0;\n    gripper_position\n}",
        &schema,
    );
    let codes = r.error_codes();
    assert!(
        codes.contains(&lingo::lang::diagnostic::Code::Closure),
        "{codes:?}"
    );
    assert!(
        !codes.contains(&lingo::lang::diagnostic::Code::UnknownVariable),
        "{:#?}",
        r.diagnostics
    );
}
