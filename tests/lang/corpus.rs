//! The corpus: LLM-style answers, valid and invalid. Every valid one checks;
//! every invalid one fails with the code its file name starts with; every
//! Python-habit case is repaired by `fix`. Each answer's snapshot is
//! [`lingo::runtime::snapshot`]: the extraction, the program, the
//! diagnostics and the IR, as a test author in another crate would take it.

use crate::common;

use common::{corpus, program_of, render, schema_of};
use lingo::lang::diagnostic::Code;
use lingo::lang::{check_source, fix};

#[test]
fn valid_programs_check_and_snapshot() {
    let files = corpus("valid");
    assert!(files.len() >= 40, "{} valid programs", files.len());
    insta::glob!("../corpus", "valid/*/*.md", |path| {
        let answer = std::fs::read_to_string(path).unwrap();
        let schema = schema_of(path);
        let (program, _) = program_of(&answer, &schema);
        let result = check_source(program, &schema);
        let ir = result.program.as_ref().unwrap_or_else(|| {
            panic!(
                "{}:\n{}",
                path.display(),
                render(program, &result.diagnostics)
            )
        });
        let _ = ir;
        insta::assert_snapshot!(
            "answer",
            lingo::runtime::snapshot("answer.md", &answer, &schema)
        );
    });
}

#[test]
fn invalid_programs_fail_with_their_code() {
    let files = corpus("invalid");
    assert!(files.len() >= 40, "{} invalid programs", files.len());
    insta::glob!("../corpus", "invalid/*/*.md", |path| {
        let answer = std::fs::read_to_string(path).unwrap();
        let schema = schema_of(path);
        let name = path.file_stem().unwrap().to_str().unwrap();
        let want = Code::from_code(name.split('-').next().unwrap())
            .unwrap_or_else(|| panic!("{name}: no code prefix"));
        let checked = lingo::runtime::check_answer(&answer, &schema);
        let codes: Vec<Code> = checked
            .result
            .diagnostics
            .iter()
            .filter(|d| d.is_error())
            .map(|d| d.code)
            .collect();
        assert!(
            codes.contains(&want),
            "{name}: expected {want}, got {codes:?}"
        );
        insta::assert_snapshot!(
            "answer",
            lingo::runtime::snapshot("answer.md", &answer, &schema)
        );
    });
}

/// Python habits have mechanical fixes: after `fix`, the program checks.
#[test]
fn python_habit_cases_are_fixed() {
    let mut fixed_any = 0;
    for path in corpus("invalid") {
        let name = path.file_stem().unwrap().to_str().unwrap().to_string();
        let code = Code::from_code(name.split('-').next().unwrap()).unwrap();
        if !(Code::PythonImport..=Code::PythonSlice).contains(&code) {
            continue;
        }
        let answer = std::fs::read_to_string(&path).unwrap();
        let schema = schema_of(&path);
        let (program, _) = program_of(&answer, &schema);
        let (fixed, n) = fix::fix_all(program, &schema, 16);
        let after = check_source(&fixed, &schema);
        assert!(
            after.is_ok(),
            "{name}: after {n} fixes:\n{fixed}\n{}",
            render(&fixed, &after.diagnostics)
        );
        fixed_any += 1;
    }
    assert!(fixed_any >= 10, "only {fixed_any} Python-habit cases");
}
