//! `lingo explain`'s texts: one per code, and every example true — the
//! wrong one gives its code, the right one is accepted without it.

use lingo::lang::diagnostic::Code;
use lingo::lang::explain;

#[test]
fn every_code_is_explained_and_every_example_does_what_it_says() {
    let all = explain::all();
    let mut problems = Vec::new();
    for code in Code::ALL {
        if explain::of(*code).is_none() {
            problems.push(format!(
                "{code}: no explanation in src/lang/explain/codes.md"
            ));
        }
    }
    assert_eq!(all.len(), Code::ALL.len(), "one section per code");
    for e in &all {
        let schema = lingo::envs::schema(e.schema)
            .unwrap_or_else(|| panic!("{}: unknown schema {}", e.code, e.schema));
        let codes = |text: &str| {
            let c = lingo::runtime::check_answer(text, &schema);
            (
                c.result.is_ok(),
                c.result
                    .diagnostics
                    .iter()
                    .map(|d| d.code.as_str())
                    .collect::<Vec<_>>(),
            )
        };
        if e.code == "W0302" {
            // The choice is a note, not a diagnostic (see its text).
            let note = |t| lingo::runtime::check_answer(t, &schema).note;
            if note(e.wrong).is_none() || note(e.right).is_some() {
                problems.push("W0302: the wrong example should need a choice".into());
            }
            continue;
        }
        let (_, wrong) = codes(e.wrong);
        if !wrong.contains(&e.code) {
            problems.push(format!("{}: the wrong example gives {wrong:?}", e.code));
        }
        let (accepted, right) = codes(e.right);
        if !accepted || right.contains(&e.code) {
            problems.push(format!(
                "{}: the right example gives {right:?} (accepted: {accepted})",
                e.code
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
