//! The Markdown API listing of a schema: what a prompt shows the model and
//! what `lingo schema NAME --format md` prints.

use std::fmt::Write;

use super::{FunctionKind, ProgramKind, Schema, ValueType};
use crate::lang::builtins::{BUILTINS, CONSTANTS};

pub(super) fn render(schema: &Schema) -> String {
    let mut out = String::new();
    let _ = render_into(schema, &mut out);
    out
}

fn render_into(schema: &Schema, out: &mut String) -> std::fmt::Result {
    writeln!(out, "# Schema `{}`", schema.name)?;
    if !schema.description.is_empty() {
        writeln!(out, "\n{}", schema.description)?;
    }
    match &schema.kind {
        ProgramKind::Controller {
            entry,
            output,
            output_doc,
        } => {
            writeln!(out, "\n## Program form\n")?;
            writeln!(
                out,
                "A controller: `fn {entry}(...)` whose parameters are any of the inputs below, \
                 named exactly as listed (bound by name, in any order). It returns a `{output}`: {output_doc}."
            )?;
            writeln!(out, "\n## Inputs\n")?;
            writeln!(out, "| name | type | meaning |\n|---|---|---|")?;
            for input in &schema.inputs {
                writeln!(out, "| `{}` | `{}` | {} |", input.name, input.ty, input.doc)?;
            }
        }
        ProgramKind::Reward => {
            writeln!(out, "\n## Program form\n")?;
            if schema
                .functions
                .iter()
                .any(|f| f.kind == FunctionKind::Plan)
            {
                writeln!(
                    out,
                    "A reward program: top-level calls to the functions below, each ended by `;`. \
                     Start with `reset_reward();` and end each motion with `execute_plan(...);`."
                )?;
            } else {
                // The Code-as-Policies baselines: commands run as they are called.
                writeln!(
                    out,
                    "A program of calls to the primitives below, each ended by `;`, run in order: \
                     each motion runs to completion before the next statement, and queries return \
                     the robot's and the scene's state at that moment."
                )?;
            }
        }
    }
    if !schema.functions.is_empty() {
        writeln!(out, "\n## Functions\n")?;
        for f in &schema.functions {
            let params: Vec<String> = f
                .params
                .iter()
                .map(|p| {
                    let mut s = format!("{}: {}", p.name, p.ty);
                    if p.optional {
                        s.push_str(" | ()");
                    }
                    if let Some(d) = p.default_value() {
                        let _ = write!(s, " = {d}");
                    }
                    s
                })
                .collect();
            let ret = match f.returns {
                ValueType::Unit => String::new(),
                ref t => format!(" -> {t}"),
            };
            let kind = match f.kind {
                FunctionKind::Host => "host primitive",
                FunctionKind::Setter => "reward term",
                FunctionKind::Reset => "reset",
                FunctionKind::Plan => "plan",
            };
            writeln!(out, "### `{}({}){}`\n", f.name, params.join(", "), ret)?;
            writeln!(out, "{} ({kind}).", f.doc.trim_end_matches('.'))?;
            let documented: Vec<_> = f.params.iter().filter(|p| !p.doc.is_empty()).collect();
            if !documented.is_empty() {
                writeln!(out)?;
                for p in documented {
                    let range = p
                        .range
                        .map(|(a, b)| format!(" Range [{}, {}].", fmt_num(a), fmt_num(b)))
                        .unwrap_or_default();
                    let unset = if p.optional {
                        " `()` leaves it unset."
                    } else {
                        ""
                    };
                    writeln!(out, "- `{}`: {}{range}{unset}", p.name, p.doc)?;
                }
            }
            for group in &f.exactly_one_unset {
                writeln!(
                    out,
                    "- Exactly one of `{}` must be `()`.",
                    group.join("`, `")
                )?;
            }
            writeln!(out)?;
        }
    }
    if !schema.entities.is_empty() {
        writeln!(out, "## Names\n")?;
        for set in &schema.entities {
            let names: Vec<String> = set.names.iter().map(|n| format!("`\"{n}\"`")).collect();
            writeln!(out, "- {}: {}", set.name, names.join(", "))?;
        }
        writeln!(out)?;
    }
    writeln!(out, "## Builtins\n")?;
    for b in BUILTINS {
        writeln!(out, "- `{}`: {}", b.signature, b.doc)?;
    }
    for (name, _, doc) in CONSTANTS {
        writeln!(out, "- `{name}`: {doc}")?;
    }
    writeln!(out, "\n## Language\n")?;
    writeln!(
        out,
        "Rhai syntax: `let`, `const`, `if`/`else if`/`else`, `for i in 0..N` with a constant N, \
         `&&` `||` `!`, comparisons, `return`, helper `fn`s (no recursion). Vectors are written \
         `[a, b, c]`, support `+ - * /` with vectors and scalars, indexing `v[i]` and `.x .y .z .xyz`. \
         Integers are accepted where floats are expected. No `while`/`loop`, strings (except names), \
         maps, closures, `print` or `import`. `()` means \"not set\"; comments are `//`."
    )
}

/// A number as a program writes it: `2.0`, `0.05`.
pub(super) fn fmt_num(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{x:.1}")
    } else {
        format!("{x}")
    }
}
