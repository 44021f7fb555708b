//! Fixes never make a program worse: a "did you mean" is applied only
//! when the name it offers takes the call's arguments, `None` becomes the
//! value its place needs, and what a fix leaves is reported where the
//! person wrote it.

use lingo::envs::schema;
use lingo::lang::diagnostic::{Applicability, Code};
use lingo::lang::{check_source, fix};

fn machine_fixes(text: &str, schema_name: &str) -> Vec<String> {
    check_source(text, &schema(schema_name).unwrap())
        .diagnostics
        .iter()
        .flat_map(|d| d.fixes.iter())
        .filter(|f| f.applicability == Applicability::MachineApplicable)
        .flat_map(|f| f.edits.iter().map(|e| e.replacement.clone()))
        .collect()
}

#[test]
fn a_reward_for_another_robot_gets_no_renaming_and_is_called_what_it_is() {
    let manipulator = "reset_reward();\nset_l2_distance_reward(\"palm\", \"apple\");\n\
                       execute_plan(2);\nset_obj_z_position_reward(\"apple\", 0.5);\nexecute_plan(4);\n";
    let result = check_source(manipulator, &schema("quadruped-reward").unwrap());
    let codes: Vec<Code> = result.diagnostics.iter().map(|d| d.code).collect();
    assert!(codes.contains(&Code::WrongSchema), "{codes:?}");
    // The entity names are not reported as stray strings: they belong to
    // the function the program meant.
    assert!(!codes.contains(&Code::StringValue), "{codes:?}");
    assert!(machine_fixes(manipulator, "quadruped-reward").is_empty());
    let (fixed, n) = fix::fix_all(manipulator, &schema("quadruped-reward").unwrap(), 8);
    assert_eq!((fixed.as_str(), n), (manipulator, 0));
    assert_eq!(
        lingo::envs::schemas_declaring(manipulator),
        ["manipulator-reward"]
    );
}

#[test]
fn one_unknown_call_among_known_ones_is_a_typo_not_a_wrong_schema() {
    let text = "reset_reward();\nset_l2_distance_reward(\"palm\", \"apple\");\n\
                set_obj_z_position_reward(\"apple\", 0.5);\nset_l2_distanse_reward(\"palm\", \"apple\");\nexecute_plan(4);\n";
    let result = check_source(text, &schema("manipulator-reward").unwrap());
    assert!(result
        .diagnostics
        .iter()
        .all(|d| d.code != Code::WrongSchema));
    assert_eq!(
        machine_fixes(text, "manipulator-reward"),
        ["set_l2_distance_reward"]
    );
}

#[test]
fn a_close_name_is_an_edit_only_when_it_takes_the_arguments() {
    let controller = |body: &str| {
        format!("fn controller(gripper_position, target_position) {{\n    let d = target_position - gripper_position;\n    {body}\n}}\n")
    };
    // norm takes one vector: a fix.
    assert_eq!(
        machine_fixes(&controller("d * nrom(d)"), "panda-reach"),
        ["norm"]
    );
    // An alias, with the arguments clip takes: a fix.
    assert_eq!(
        machine_fixes(&controller("clamp(d, -1.0, 1.0)"), "panda-reach"),
        ["clip"]
    );
    // Two numbers are not what norm takes: help only, no edit.
    let text = controller("d * nrom(1.0, 2.0)");
    assert!(machine_fixes(&text, "panda-reach").is_empty());
    let result = check_source(&text, &schema("panda-reach").unwrap());
    let unknown = result
        .diagnostics
        .iter()
        .find(|d| d.code == Code::UnknownFunction)
        .unwrap();
    assert!(
        unknown
            .help
            .iter()
            .any(|h| h.contains("`norm`") && h.contains("norm(v: vecN)")),
        "{unknown:?}"
    );
    // A name inside a much longer one is not close.
    let text = controller("d * distance_to(d)");
    assert!(machine_fixes(&text, "panda-reach").is_empty());
}

#[test]
fn a_reward_setter_typo_with_an_entity_name_is_fixed_to_the_setter() {
    let text = "reset_reward();\nset_obj_z_positon_reward(\"apple\", 0.5);\nexecute_plan(4);\n";
    let s = schema("manipulator-reward").unwrap();
    let (fixed, n) = fix::fix_all(text, &s, 8);
    assert_eq!(n, 1);
    assert!(check_source(&fixed, &s).is_ok(), "{fixed}");
    // With a number where the entity goes, the setter does not take the
    // call: no edit.
    let wrong = "reset_reward();\nset_obj_z_positon_reward(0.5, 0.5);\nexecute_plan(4);\n";
    assert!(machine_fixes(wrong, "manipulator-reward").is_empty());
}

#[test]
fn none_for_a_local_becomes_the_zero_of_the_type_it_is_later_given() {
    let s = schema("panda-reach").unwrap();
    for (later, zero) in [
        ("target_position", "zeros(3)"),
        ("0.5", "0.0"),
        ("true", "false"),
        ("2", "0"),
    ] {
        let text = format!(
            "fn controller(gripper_position, target_position) {{\n    let t = None;\n    \
             if gripper_position[2] > 0.1 {{\n        t = {later};\n    }}\n    \
             let keep = t;\n    target_position - gripper_position\n}}\n"
        );
        let result = check_source(&text, &s);
        let d = result
            .diagnostics
            .iter()
            .find(|d| d.code == Code::PythonNone)
            .unwrap_or_else(|| panic!("{:?}", result.diagnostics));
        // One diagnostic, not "`None` → `()`" followed by "cannot hold `()`".
        assert_eq!(result.diagnostics.len(), 1, "{:?}", result.diagnostics);
        assert_eq!(d.fixes[0].edits[0].replacement, zero);
        let (fixed, _) = fix::fix_all(&text, &s, 8);
        assert!(fixed.contains(&format!("let t = {zero};")), "{fixed}");
        assert!(check_source(&fixed, &s).is_ok(), "{fixed}");
    }
    // `()` the same way, and `None` where an argument is unset stays `()`.
    let unit = "fn controller(gripper_position, target_position) {\n    let t = ();\n    t = target_position;\n    t - gripper_position\n}\n";
    let (fixed, _) = fix::fix_all(unit, &s, 8);
    assert!(fixed.contains("let t = zeros(3);"), "{fixed}");
    let reward = "reset_reward();\nset_torso_targets(0.3, 0.0, 0.0, [0.0, 0.0], None, 0.0, None);\nexecute_plan(2);\n";
    let q = schema("quadruped-reward").unwrap();
    let (fixed, _) = fix::fix_all(reward, &q, 8);
    assert!(check_source(&fixed, &q).is_ok(), "{fixed}");
    assert!(fixed.contains("[0.0, 0.0], (), 0.0, ()"), "{fixed}");
}

#[test]
fn a_local_never_given_a_value_is_said_so_without_a_fix() {
    let s = schema("panda-reach").unwrap();
    let text = "fn controller(gripper_position, target_position) {\n    let t = None;\n    target_position - gripper_position\n}\n";
    let result = check_source(text, &s);
    let d = &result.diagnostics[0];
    assert_eq!(d.code, Code::PythonNone);
    assert!(d.message.contains("never assigned"), "{}", d.message);
    assert!(d.fixes.is_empty());
}

#[test]
fn what_a_fix_leaves_maps_back_to_the_text_as_written() {
    let s = schema("panda-reach").unwrap();
    // Fixes before the error grow the text (`#` → `//`, a `;` added);
    // the error must still point at the original offset.
    let text = "fn controller(gripper_position, target_position) {\n    # aim\n    # more\n    \
                let d = target_position - gripper_position\n    d * undefined_gain\n}\n";
    let fixed = fix::fix_all_mapped(text, &s, 8);
    assert!(fixed.applied >= 3, "{}", fixed.text);
    let result = check_source(&fixed.text, &s);
    let d = result
        .diagnostics
        .iter()
        .find(|d| d.code == Code::UnknownVariable)
        .unwrap();
    let original = fixed.map.span_to_original(d.span);
    assert_eq!(&text[original.range()], "undefined_gain");
}

#[test]
fn python_blocks_are_translated_and_what_has_no_form_is_named_at_its_line() {
    let s = schema("panda-reach").unwrap();
    let text = "def controller(gripper_position, target_position):\n    \
                d = target_position - gripper_position\n    \
                x, y = d[0], d[1]\n    \
                scaled = [10.0 * v for v in d]\n    \
                tail = d[1:]\n    \
                for i, v in enumerate(d):\n        pass\n    \
                return d\n";
    let fixed = fix::fix_all_mapped(text, &s, 16);
    assert!(
        fixed
            .text
            .starts_with("fn controller(gripper_position, target_position) {"),
        "{}",
        fixed.text
    );
    let result = check_source(&fixed.text, &s);
    let at: Vec<(Code, usize)> = result
        .diagnostics
        .iter()
        .map(|d| {
            let start = fixed.map.to_original(d.span.start);
            (d.code, text[..start].matches('\n').count() + 1)
        })
        .collect();
    assert_eq!(
        at,
        [
            (Code::PythonConstruct, 3),
            (Code::PythonConstruct, 4),
            (Code::PythonSlice, 5),
            (Code::PythonConstruct, 6)
        ]
    );
}

#[test]
fn a_python_conditional_as_a_whole_right_hand_side_becomes_an_if_expression() {
    let s = schema("panda-reach").unwrap();
    let text = "fn controller(gripper_position, target_position) {\n    \
                let near = norm(target_position - gripper_position) < 0.05;\n    \
                let gain = 2.0 if near else 10.0;\n    \
                clip(gain * (target_position - gripper_position), -1.0, 1.0)\n}\n";
    let (fixed, n) = fix::fix_all(text, &s, 8);
    assert_eq!(n, 1);
    assert!(
        fixed.contains("let gain = if near { 2.0 } else { 10.0 };"),
        "{fixed}"
    );
    assert!(check_source(&fixed, &s).is_ok(), "{fixed}");
    // Inside a call's arguments it is named, not rewritten.
    let inside = "fn controller(gripper_position, target_position) {\n    \
                  clip((2.0 if true else 1.0) * target_position, -1.0, 1.0)\n}\n";
    let result = check_source(inside, &s);
    assert!(result
        .diagnostics
        .iter()
        .any(|d| d.code == Code::PythonConstruct));
}

#[test]
fn one_line_python_blocks_translate_and_parsing_at_last_counts_as_progress() {
    let s = schema("panda-reach").unwrap();
    let text = "def controller(gripper_position, target_position):\n    \
                d = target_position - gripper_position\n    \
                if d[2] > 0.0: d[2] = 0.0\n    \
                else: d[2] = 0.5 * d[2]\n    \
                while norm(d) > 1.0:\n        d = 0.5 * d\n    \
                return d\n";
    let fixed = fix::fix_all_mapped(text, &s, 16);
    assert!(
        fixed.text.contains("if d[2] > 0.0 { d[2] = 0.0;"),
        "{}",
        fixed.text
    );
    // The translation parses; what is left is the checker's to say (a
    // `while` loop, at its own line), not a syntax error.
    let result = check_source(&fixed.text, &s);
    let codes: Vec<(Code, usize)> = result
        .diagnostics
        .iter()
        .map(|d| {
            let at = fixed.map.to_original(d.span.start);
            (d.code, text[..at].matches('\n').count() + 1)
        })
        .collect();
    assert_eq!(codes, [(Code::UnboundedLoop, 5)], "{}", fixed.text);
}

#[test]
fn a_python_assignment_is_declared_with_let_and_reported_once() {
    // The shape of a Code-as-Policies answer: a query stored in a name.
    let text = "apple = get_object_position(\"apple\")\nend_effector_to([apple[0], apple[1], apple[2] + 0.02])\n";
    let s = schema("manipulator-baseline").unwrap();
    let with_semicolons = "apple = get_object_position(\"apple\");\nend_effector_to([apple[0], apple[1], apple[2] + 0.02]);\n";
    let result = check_source(with_semicolons, &s);
    let undeclared: Vec<_> = result
        .diagnostics
        .iter()
        .filter(|d| d.code == Code::UnknownVariable)
        .collect();
    assert_eq!(undeclared.len(), 1, "{:?}", result.diagnostics);
    assert!(undeclared[0]
        .message
        .contains("assigned before it is declared"));
    let (fixed, n) = fix::fix_all(text, &s, 4);
    assert!(n >= 2, "{fixed}");
    assert!(
        fixed.starts_with("let apple = get_object_position(\"apple\");"),
        "{fixed}"
    );
    assert!(check_source(&fixed, &s).program.is_some(), "{fixed}");
    // Assigning to a declared variable is untouched.
    let fine = "let a = get_object_position(\"apple\");\na = get_object_position(\"box\");\nend_effector_to(a);\n";
    assert!(check_source(fine, &s).program.is_some());
}
