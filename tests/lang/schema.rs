//! Schemas: every bundled one survives TOML, and bad TOML gets clear errors.

use lingo::lang::schema::Schema;

#[test]
fn bundled_schemas_round_trip_through_toml() {
    for name in lingo::envs::schema_names() {
        let s = lingo::envs::schema(name).unwrap();
        let back = Schema::from_toml(&s.to_toml()).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(back.to_markdown(), s.to_markdown(), "{name}");
        assert_eq!(back.inputs, s.inputs);
        assert_eq!(back.functions, s.functions);
        assert_eq!(back.entities, s.entities);
    }
}

#[test]
fn schema_errors_say_what_is_wrong() {
    let unknown =
        Schema::from_toml("name = \"x\"\nkind = \"controller\"\noutput = \"vec9000\"").unwrap_err();
    assert!(
        unknown.to_string().contains("unknown type `vec9000`"),
        "{unknown}"
    );
    let kind = Schema::from_toml("name = \"x\"\nkind = \"planner\"").unwrap_err();
    assert!(
        kind.to_string()
            .contains("expected `controller` or `reward`"),
        "{kind}"
    );
    let field = Schema::from_toml("name = \"x\"\nkind = \"reward\"\nbogus = 1").unwrap_err();
    assert!(field.to_string().contains("bogus"), "{field}");
}

/// A TOML schema's host functions have no implementation until bound:
/// checking works, compiling says what is missing.
#[test]
fn unbound_host_functions_are_reported_at_compile_time() {
    let text = lingo::envs::schema("rlbench-pose").unwrap().to_toml();
    let schema = Schema::from_toml(&text).unwrap();
    let src =
        "fn controller(gripper_pose, target_pose) { get_action(gripper_pose, target_pose, true) }";
    assert!(lingo::lang::check_source(src, &schema).is_ok());
    let err = lingo::runtime::Controller::compile(src, &schema).unwrap_err();
    assert!(
        err.to_string().contains("get_action") && err.to_string().contains("bind_host"),
        "{err}"
    );
}
