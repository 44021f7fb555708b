//! `docs/language.md`'s generated parts — the builtins and the diagnostic
//! codes — are what the tables hold; `LINGO_BLESS=1` rewrites them.

use std::path::Path;

use lingo::lang::builtins::{BUILTINS, CONSTANTS};

fn builtins() -> String {
    let mut s = String::from("| builtin | signature | what |\n|---|---|---|\n");
    for b in BUILTINS {
        // A `|` inside a cell would end it.
        let cell = |t: &str| t.replace('|', "\\|");
        s.push_str(&format!(
            "| `{}` | `{}` | {} |\n",
            b.name,
            cell(b.signature),
            cell(b.doc)
        ));
    }
    for (name, value, doc) in CONSTANTS {
        s.push_str(&format!(
            "| `{name}` | `float` constant ({value}) | {doc} |\n"
        ));
    }
    s
}

fn codes() -> String {
    let mut s = String::new();
    for e in lingo::lang::explain::all() {
        let body: Vec<&str> = e
            .text
            .lines()
            .filter(|l| !l.starts_with("schema: "))
            .collect();
        s.push_str(&format!(
            "### {}: {}\n\n{}\n\n(Examples against the `{}` schema.)\n\n",
            e.code,
            e.title,
            body.join("\n").trim(),
            e.schema
        ));
    }
    s
}

/// `text` with the region between `<!-- {name}: …-->` and
/// `<!-- end {name} -->` replaced by `content`.
fn fill(text: &str, name: &str, content: &str) -> String {
    let open = text.find(&format!("<!-- {name}: ")).expect("region opens");
    let open_end = open + text[open..].find("-->\n").expect("marker ends") + 4;
    let close = text
        .find(&format!("<!-- end {name} -->"))
        .expect("region closes");
    format!(
        "{}\n{}\n{}",
        &text[..open_end],
        content.trim_end(),
        &text[close..]
    )
}

#[test]
fn the_language_reference_lists_every_builtin_and_code() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/language.md");
    let text = std::fs::read_to_string(&path).unwrap();
    let fresh = fill(&fill(&text, "builtins", &builtins()), "codes", &codes());
    if std::env::var_os("LINGO_BLESS").is_some() {
        std::fs::write(&path, &fresh).unwrap();
        return;
    }
    assert!(
        fresh == text,
        "docs/language.md is stale (regenerate with `LINGO_BLESS=1 cargo test --test lang docs`)"
    );
}

/// What the reference says a program may write, checked and run.
#[test]
fn the_language_reference_constructs_check_and_run() {
    let schema = lingo::envs::schema("panda-reach").unwrap();
    let src = "fn half(v) { v * 0.5 }
        fn controller(gripper_position, target_position) {
            let d = target_position - gripper_position;
            let a = 2.0 * d;
            let b = d * 2.0;
            let c = d / 2.0;
            let m = 7 % 3;
            let p = 2.0 ** 3.0;
            let far = norm(d) > 0.1 && !(p < 1.0) || false;
            let out = zeros(3);
            out.xyz = half(a);
            out[0] += 1.0;
            out.x -= 0.5;
            for i in 0..=2 {
                if i == m { continue; }
                out[i] *= 0.5;
            }
            let s = if far { 1.0 } else if p > 100.0 { 2.0 } else { PI };
            let q = -d;
            q /= 2.0;
            for i in 0..10 {
                if i > 2 { break; }
                q = q * 0.9;
            }
            if norm(d) > 100.0 { return zeros(3); }
            out + b + c - d * s + q
        }";
    let mut ctl =
        lingo::runtime::Controller::compile(src, &schema).unwrap_or_else(|e| panic!("{e}"));
    let mut inputs = ctl.inputs();
    inputs.set("gripper_position", &[0.0, 0.0, 0.0]).unwrap();
    inputs.set("target_position", &[0.2, 0.0, 0.0]).unwrap();
    let mut out = [0.0; 3];
    ctl.act(&inputs, &mut out).unwrap();
    assert!(out.iter().all(|v| v.is_finite()), "{out:?}");
}
