//! The generated grammars: committed and fresh, accepting every valid
//! corpus program (checked with llguidance, the library OpenAI, vLLM,
//! SGLang and llama.cpp use), and generating only programs Rhai parses.

use crate::common;

use std::path::Path;

use llguidance::api::TopLevelGrammar;
use llguidance::toktrie::{ApproximateTokEnv, TokEnv};
use llguidance::{Matcher, ParserFactory};

use lingo::lang::grammar;

fn factory() -> (ParserFactory, TokEnv) {
    let env = ApproximateTokEnv::single_byte_env();
    let mut f = ParserFactory::new_simple(&env).expect("factory");
    f.set_stderr_log_level(0);
    (f, env)
}

/// Whether the Lark grammar accepts `text` in full; the error otherwise.
fn accepts(f: &ParserFactory, env: &TokEnv, lark: &str, text: &str) -> Result<(), String> {
    let parser = f
        .create_parser(TopLevelGrammar::from_lark(lark.to_string()))
        .map_err(|e| format!("grammar does not load: {e}"))?;
    let mut m = Matcher::new(Ok(parser));
    let tokens = env.tokenize_bytes(text.as_bytes());
    let n = m.validate_tokens(&tokens).map_err(|e| e.to_string())?;
    if n < tokens.len() {
        let at = String::from_utf8_lossy(&text.as_bytes()[..n]);
        let line = at.lines().count();
        return Err(format!(
            "rejected at byte {n} (line {line}): ...{:?}",
            &at[at.len().saturating_sub(60)..]
        ));
    }
    m.consume_tokens(&tokens).map_err(|e| e.to_string())?;
    if !m.is_accepting().map_err(|e| e.to_string())? {
        return Err("the program is incomplete for the grammar".into());
    }
    Ok(())
}

#[test]
fn committed_grammars_are_fresh() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("grammar");
    let bless = std::env::var_os("LINGO_BLESS").is_some();
    let mut stale = Vec::new();
    for name in lingo::envs::schema_names() {
        let g = grammar::build(&lingo::envs::schema(name).unwrap());
        for (ext, text) in [
            ("lark", grammar::to_lark(&g)),
            ("gbnf", grammar::to_gbnf(&g)),
        ] {
            let path = dir.join(format!("{name}.{ext}"));
            if bless {
                std::fs::create_dir_all(&dir).unwrap();
                std::fs::write(&path, &text).unwrap();
            } else if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
                stale.push(path.display().to_string());
            }
        }
    }
    assert!(
        stale.is_empty(),
        "stale grammars (regenerate with `LINGO_BLESS=1 cargo test --test lang grammar`): {stale:?}"
    );
}

#[test]
fn every_valid_corpus_program_is_accepted_by_the_lark_grammar() {
    let (f, env) = factory();
    let mut failures = Vec::new();
    let files = common::corpus("valid");
    assert!(files.len() >= 40);
    for path in &files {
        let schema = common::schema_of(path);
        let lark = grammar::to_lark(&grammar::build(&schema));
        let answer = std::fs::read_to_string(path).unwrap();
        let (program, _) = common::program_of(&answer, &schema);
        if let Err(e) = accepts(&f, &env, &lark, program) {
            failures.push(format!("{}: {e}", path.display()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn programs_sampled_from_the_grammar_parse_in_lingo_and_llguidance() {
    let (f, env) = factory();
    let engine = lingo::lang::parser_engine();
    let mut failures = Vec::new();
    for name in lingo::envs::schema_names() {
        let g = grammar::build(&lingo::envs::schema(name).unwrap());
        let lark = grammar::to_lark(&g);
        for seed in 0..40 {
            let program = grammar::sample(&g, seed, 14);
            if let Err(e) = engine.compile(&program) {
                // Rules on names, not syntax: a context-free sampler cannot
                // know which names are constants or already defined.
                use rhai::ParseErrorType as P;
                if !matches!(
                    e.err_type(),
                    P::AssignmentToConstant(_)
                        | P::FnDuplicatedDefinition(..)
                        | P::FnDuplicatedParam(..)
                        // Rhai checks the type of literal operands (`if 1.5`, `v[true]`).
                        | P::MismatchedType(..)
                        | P::MalformedIndexExpr(..)
                ) {
                    failures.push(format!("{name} seed {seed}: rhai: {e}\n{program}"));
                }
            }
            if let Err(e) = accepts(&f, &env, &lark, &program) {
                failures.push(format!("{name} seed {seed}: llguidance: {e}\n{program}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn the_grammar_rejects_python() {
    let (f, env) = factory();
    let schema = lingo::envs::schema("panda-reach").unwrap();
    let lark = grammar::to_lark(&grammar::build(&schema));
    for bad in [
        "def controller(gripper_position):\n    return None\n",
        "fn controller(gripper_position) { np.clip(gripper_position, -1, 1) }",
        "fn controller(gripper_position) {\n    # Python comment\n    gripper_position\n}",
        "fn controller(gripper_position) { let (a, b) = (1, 2); a }",
        "fn controller(gripper_position) { while true { } }",
    ] {
        assert!(accepts(&f, &env, &lark, bad).is_err(), "accepted: {bad}");
    }
}

/// Names a GBNF body refers to: words outside string literals and
/// character classes.
fn gbnf_refs(body: &str) -> Vec<String> {
    let mut refs = Vec::new();
    let mut chars = body.chars().peekable();
    let mut word = String::new();
    while let Some(c) = chars.next() {
        match c {
            '"' | '[' => {
                let close = if c == '"' { '"' } else { ']' };
                while let Some(d) = chars.next() {
                    if d == '\\' {
                        chars.next();
                    } else if d == close {
                        break;
                    }
                }
            }
            c if c.is_ascii_alphanumeric() || c == '-' => word.push(c),
            _ => {
                if !word.is_empty() && !word.chars().all(|c| c.is_ascii_digit() || c == ',') {
                    refs.push(std::mem::take(&mut word));
                }
                word.clear();
            }
        }
    }
    if !word.is_empty() {
        refs.push(word);
    }
    refs
}

#[test]
fn gbnf_grammars_are_closed_and_rooted() {
    for name in lingo::envs::schema_names() {
        let g = grammar::build(&lingo::envs::schema(name).unwrap());
        let gbnf = grammar::to_gbnf(&g);
        let rules: Vec<(&str, &str)> = gbnf.lines().filter_map(|l| l.split_once(" ::= ")).collect();
        let defined: std::collections::HashSet<&str> = rules.iter().map(|(n, _)| *n).collect();
        assert!(defined.contains("root"), "{name}");
        assert_eq!(
            rules.len(),
            g.rules.len() + g.terminals.len(),
            "{name}: one GBNF rule per Lark rule and terminal"
        );
        for (rule, body) in &rules {
            for r in gbnf_refs(body) {
                assert!(
                    defined.contains(r.as_str()),
                    "{name}: `{rule}` refers to undefined `{r}`"
                );
            }
        }
    }
}
