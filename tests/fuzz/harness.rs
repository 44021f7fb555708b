//! The fuzzing harness: programs generated from the schemas (typed random
//! programs and grammar samples) and mutations of the corpus and hostile
//! sets, through extract → check → fix → compile → run, checking the
//! sandbox's promises on each:
//!
//! - nothing panics;
//! - a check ends within [`CHECK_SECONDS`] and allocates at most
//!   [`CHECK_BYTES`] at its peak;
//! - fixes never make a program check worse;
//! - whatever the checker accepts compiles;
//! - the operations a run charges never exceed the static bound;
//! - compiled programs agree with Rhai's evaluator (value and error).
//!
//! Shared by the bounded run in `cargo test` (`tests/fuzz.rs`) and the
//! long run (`cargo run --release --example fuzz -- --minutes 60`), which
//! writes what it finds into `tests/corpus/hostile/` as regression cases.
//! Everything is seeded: a finding names the seed that reproduces it.
#![allow(dead_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use lingo::lang::schema::{FunctionKind, HostArg, Schema, ValueType};
use lingo::runtime::reference::{run_reward, ReferenceController};
use lingo::runtime::{Controller, Inputs, RewardProgram, RuntimeError};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A check must end within this.
pub const CHECK_SECONDS: f64 = 1.0;
/// A check may allocate at most this much at its peak.
pub const CHECK_BYTES: usize = 256 << 20;

/// Counts live heap bytes and their peak, so a check's memory can be
/// measured. Install it with `#[global_allocator]` in the binary.
pub struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call forwards to `System` with the caller's layout; the
// counters are only statistics.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            if new_size >= layout.size() {
                let now = LIVE.fetch_add(new_size - layout.size(), Ordering::Relaxed)
                    + (new_size - layout.size());
                PEAK.fetch_max(now, Ordering::Relaxed);
            } else {
                LIVE.fetch_sub(layout.size() - new_size, Ordering::Relaxed);
            }
        }
        p
    }
}

/// Run `f`, returning its result, its time and the peak heap growth.
/// Meaningful only when `Counting` is the global allocator and nothing
/// else allocates meanwhile (the harness runs on one thread).
pub fn measure<T>(f: impl FnOnce() -> T) -> (T, Duration, usize) {
    let base = LIVE.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let start = Instant::now();
    let out = f();
    let took = start.elapsed();
    let peak = PEAK.load(Ordering::Relaxed).saturating_sub(base);
    (out, took, peak)
}

/// One broken promise.
#[derive(Debug)]
pub struct Finding {
    /// Which promise.
    pub what: String,
    /// The schema the input was checked against.
    pub schema: String,
    /// The input.
    pub input: String,
}

/// Totals of a run.
#[derive(Debug, Default)]
pub struct Stats {
    /// Inputs tried.
    pub tried: u64,
    /// Inputs the checker accepted (before or after fixes).
    pub accepted: u64,
    /// Accepted programs run and compared with Rhai.
    pub compared: u64,
    /// Broken promises.
    pub findings: Vec<Finding>,
    /// Slowest check seen, and largest peak.
    pub slowest: Duration,
    /// Largest peak heap growth of a check.
    pub peak_bytes: usize,
}

/// The schemas inputs are checked against: bundled ones of both kinds and
/// a TOML one with a host function of [`lingo::lang::schema::MAX_PARAMS`]
/// parameters (wide host calls).
pub fn schemas() -> Vec<Schema> {
    let mut out: Vec<Schema> = [
        "panda-reach",
        "panda-pick-and-place",
        "quadruped-reward",
        "manipulator-reward",
    ]
    .iter()
    .map(|n| lingo::envs::schema(n).expect("bundled"))
    .collect();
    out.push(wide_schema());
    out
}

/// A controller schema whose host function `wide` takes 16 floats and
/// returns their weighted sum (each argument's position matters).
pub fn wide_schema() -> Schema {
    let params: String = (0..16)
        .map(|i| format!("{{ name = \"a{i}\", type = \"float\" }}"))
        .collect::<Vec<_>>()
        .join(", ");
    let toml = format!(
        r#"
name = "fuzz-wide"
kind = "controller"
output = "vec3"
inputs = [{{ name = "p", type = "vec3" }}, {{ name = "s", type = "float" }}]
[[functions]]
name = "wide"
kind = "host"
returns = "float"
params = [{params}]
"#
    );
    let mut s = Schema::from_toml(&toml).expect("the fuzz schema loads");
    s.bind_host(
        "wide",
        std::sync::Arc::new(|args: &[HostArg<'_>], out: &mut [f64]| {
            let mut sum = 0.0;
            for (k, a) in args.iter().enumerate() {
                if let HostArg::Float(x) = a {
                    sum += (k + 1) as f64 * x;
                }
            }
            out[0] = sum;
            Ok(())
        }),
    )
    .expect("declared");
    s
}

// ---------------------------------------------------------------- inputs

/// Numbers a generated program uses: ordinary ones and the edges.
const INTS: &[&str] = &[
    "0",
    "1",
    "2",
    "3",
    "-1",
    "-2",
    "7",
    "9223372036854775807",
    "-9223372036854775807",
    "4611686018427387904",
    "100",
];
const FLOATS: &[&str] = &[
    "0.0", "1.0", "0.05", "-0.3", "2.5", "1e-9", "1e308", "-1e308", "0.5", "10.0",
];

/// A typed random program for `schema` (controller or reward).
pub fn generate(schema: &Schema, seed: u64) -> String {
    let mut g = Gen {
        rng: ChaCha8Rng::seed_from_u64(seed),
        schema,
        floats: Vec::new(),
        ints: Vec::new(),
        bools: Vec::new(),
        vecs: Vec::new(),
        loops: 0,
        fresh: 0,
        helpers: Vec::new(),
        budget: 60,
    };
    g.program()
}

struct Gen<'s> {
    rng: ChaCha8Rng,
    schema: &'s Schema,
    floats: Vec<String>,
    ints: Vec<String>,
    bools: Vec<String>,
    vecs: Vec<String>,
    loops: usize,
    fresh: usize,
    /// Helpers defined so far: name and arity (float parameters).
    helpers: Vec<(String, usize)>,
    /// Nodes left: keeps programs small.
    budget: i32,
}

impl Gen<'_> {
    fn pick<'a>(&mut self, xs: &'a [&'a str]) -> &'a str {
        xs[self.rng.random_range(0..xs.len())]
    }

    fn chance(&mut self, p: f64) -> bool {
        self.rng.random_bool(p)
    }

    fn name(&mut self, prefix: &str) -> String {
        self.fresh += 1;
        format!("{prefix}{}", self.fresh)
    }

    fn program(&mut self) -> String {
        let mut out = String::new();
        // Helpers first (each may call the earlier ones).
        for h in 0..self.rng.random_range(0..3) {
            let arity = self.rng.random_range(1..4);
            let name = format!("helper{h}");
            let saved = (
                self.floats.clone(),
                self.ints.clone(),
                self.bools.clone(),
                self.vecs.clone(),
            );
            self.floats = (0..arity).map(|k| format!("x{k}")).collect();
            self.ints.clear();
            self.bools.clear();
            self.vecs.clear();
            self.budget = 25;
            let body = self.block_with_tail(1, Kind::Float);
            (self.floats, self.ints, self.bools, self.vecs) = saved;
            let params: Vec<String> = (0..arity).map(|k| format!("x{k}")).collect();
            out.push_str(&format!("fn {name}({}) {body}\n", params.join(", ")));
            self.helpers.push((name, arity));
        }
        self.budget = 60;
        if self.schema.is_controller() {
            let inputs: Vec<&lingo::lang::schema::Input> = self.schema.inputs.iter().collect();
            let mut params = Vec::new();
            for i in inputs {
                if !self.chance(0.7) {
                    continue;
                }
                params.push(i.name.clone());
                match i.ty {
                    ValueType::Vec(3) => self.vecs.push(i.name.clone()),
                    ValueType::Float => self.floats.push(i.name.clone()),
                    _ => {}
                }
            }
            let out_kind = self.output_kind();
            let body = self.block_with_tail(1, out_kind);
            out.push_str(&format!("fn controller({}) {body}\n", params.join(", ")));
        } else {
            for _ in 0..self.rng.random_range(1..8) {
                let s = self.reward_stmt(0);
                out.push_str(&s);
                out.push('\n');
            }
            if self.chance(0.9) {
                let d = self.duration();
                out.push_str(&format!("execute_plan({d});\n"));
            }
        }
        out
    }

    fn duration(&mut self) -> String {
        self.pick(&[
            "1", "2.0", "0.5", "1e300", "0.00001", "0", "-1", "600", "601", "4",
        ])
        .to_string()
    }

    fn reward_stmt(&mut self, depth: usize) -> String {
        let setters: Vec<usize> = self
            .schema
            .functions
            .iter()
            .enumerate()
            .filter(|(_, f)| f.kind == FunctionKind::Setter)
            .map(|(i, _)| i)
            .collect();
        match self.rng.random_range(0..10) {
            0 if depth < 2 => {
                let (a, b) = self.range();
                let body = self.reward_stmt(depth + 1);
                format!("for i in {a} {{ {body} {b} }}")
            }
            1 => "reset_reward();".into(),
            2 => format!("execute_plan({});", self.duration()),
            _ if !setters.is_empty() => {
                let f = &self.schema.functions[setters[self.rng.random_range(0..setters.len())]];
                let args: Vec<String> = f
                    .params
                    .iter()
                    .map(|p| {
                        if p.optional && self.chance(0.3) {
                            return "()".to_string();
                        }
                        match &p.ty {
                            ValueType::Name(set) => {
                                let names = self
                                    .schema
                                    .entities
                                    .iter()
                                    .find(|e| &e.name == set)
                                    .map(|e| e.names.clone())
                                    .unwrap_or_default();
                                if names.is_empty() || self.chance(0.05) {
                                    "\"nowhere\"".into()
                                } else {
                                    format!("\"{}\"", names[self.rng.random_range(0..names.len())])
                                }
                            }
                            ValueType::Int => self.pick(&["0", "1", "3"]).into(),
                            ValueType::Bool => self.pick(&["true", "false"]).into(),
                            ValueType::Vec(n) => {
                                format!("[{}]", vec!["0.1"; *n as usize].join(", "))
                            }
                            _ => self.pick(FLOATS).into(),
                        }
                    })
                    .collect();
                format!("{}({});", f.name, args.join(", "))
            }
            _ => "reset_reward();".into(),
        }
    }

    /// A loop range, with the edges: `MAX..=MAX` runs once, `MAX..MAX`
    /// never, `i64::MIN..=i64::MAX` more than can be counted. Returns the
    /// range and an optional extra statement for the body.
    fn range(&mut self) -> (String, String) {
        let r = match self.rng.random_range(0..12) {
            0 => "9223372036854775807..=9223372036854775807",
            1 => "9223372036854775806..=9223372036854775807",
            2 => "9223372036854775807..9223372036854775807",
            3 => "-9223372036854775808..-9223372036854775806",
            4 => "0..9223372036854775807",
            5 => "3..1",
            6 => "2..=2",
            7 => "0..=3",
            8 => "-2..2",
            _ => "0..3",
        };
        (r.to_string(), String::new())
    }

    /// How many locals of each type are visible, to leave a block with.
    fn scope(&self) -> [usize; 4] {
        [
            self.floats.len(),
            self.ints.len(),
            self.bools.len(),
            self.vecs.len(),
        ]
    }

    fn restore(&mut self, [f, i, b, v]: [usize; 4]) {
        self.floats.truncate(f);
        self.ints.truncate(i);
        self.bools.truncate(b);
        self.vecs.truncate(v);
    }

    fn block_with_tail(&mut self, depth: usize, tail: Kind) -> String {
        let mut s = String::from("{ ");
        let scope = self.scope();
        for _ in 0..self.rng.random_range(0..4) {
            let st = self.stmt(depth);
            s.push_str(&st);
            s.push(' ');
        }
        let t = self.expr(tail, depth);
        s.push_str(&t);
        s.push_str(" }");
        self.restore(scope);
        s
    }

    fn stmt_block(&mut self, depth: usize) -> String {
        let mut s = String::from("{ ");
        let scope = self.scope();
        for _ in 0..self.rng.random_range(1..4) {
            let st = self.stmt(depth);
            s.push_str(&st);
            s.push(' ');
        }
        s.push('}');
        self.restore(scope);
        s
    }

    fn stmt(&mut self, depth: usize) -> String {
        self.budget -= 1;
        let deep = depth > 3 || self.budget < 0;
        match self.rng.random_range(0..14) {
            0 | 1 => {
                let e = self.expr(Kind::Float, depth);
                let n = self.name("f");
                self.floats.push(n.clone());
                format!("let {n} = {e};")
            }
            2 => {
                let e = self.expr(Kind::Int, depth);
                let n = self.name("k");
                self.ints.push(n.clone());
                format!("let {n} = {e};")
            }
            3 => {
                let e = self.expr(Kind::Vec(3), depth);
                let n = self.name("v");
                self.vecs.push(n.clone());
                format!("let {n} = {e};")
            }
            4 if !self.floats.is_empty() => {
                let t = self.floats[self.rng.random_range(0..self.floats.len())].clone();
                let op = self.pick(&["=", "+=", "-=", "*="]);
                let e = self.expr(Kind::Float, depth);
                format!("{t} {op} {e};")
            }
            5 if !self.vecs.is_empty() => {
                let t = self.vecs[self.rng.random_range(0..self.vecs.len())].clone();
                let lhs = match self.rng.random_range(0..4) {
                    0 => format!("{t}.x"),
                    1 => format!("{t}[{}]", self.pick(&["0", "2", "-1", "3"])),
                    2 if !self.ints.is_empty() => {
                        let k = self.ints[self.rng.random_range(0..self.ints.len())].clone();
                        format!("{t}[{k}]")
                    }
                    _ => format!("{t}.z"),
                };
                let e = self.expr(Kind::Float, depth);
                format!("{lhs} = {e};")
            }
            6 | 7 if !deep => {
                let c = self.expr(Kind::Bool, depth);
                let a = self.stmt_block(depth + 1);
                if self.chance(0.5) {
                    let b = self.stmt_block(depth + 1);
                    format!("if {c} {a} else {b}")
                } else {
                    format!("if {c} {a}")
                }
            }
            8 | 9 if !deep => {
                let (r, _) = self.range();
                let var = self.name("i");
                self.loops += 1;
                self.ints.push(var.clone());
                let b = self.stmt_block(depth + 1);
                self.ints.retain(|x| x != &var);
                self.loops -= 1;
                format!("for {var} in {r} {b}")
            }
            10 if self.loops > 0 => {
                let c = self.expr(Kind::Bool, depth);
                let j = self.pick(&["break", "continue"]);
                format!("if {c} {{ {j}; }}")
            }
            11 => {
                // An early return, sometimes inside a value (`let x = { ... return ... }`),
                // which lingo rejects and Rhai runs.
                let c = self.expr(Kind::Bool, depth);
                let out = self.output_kind();
                let r = self.expr(out, depth + 1);
                if self.chance(0.3) {
                    let n = self.name("f");
                    let v = self.expr(Kind::Float, depth + 1);
                    self.floats.push(n.clone());
                    format!("let {n} = if {c} {{ return {r}; }} else {{ {v} }};")
                } else {
                    format!("if {c} {{ return {r}; }}")
                }
            }
            _ => {
                let e = self.expr(Kind::Float, depth);
                let n = self.name("f");
                self.floats.push(n.clone());
                format!("let {n} = {e};")
            }
        }
    }

    fn output_kind(&self) -> Kind {
        match &self.schema.kind {
            lingo::lang::schema::ProgramKind::Controller {
                output: ValueType::Vec(n),
                ..
            } => Kind::Vec(*n as usize),
            _ => Kind::Float,
        }
    }

    fn expr(&mut self, kind: Kind, depth: usize) -> String {
        self.budget -= 1;
        let leaf = depth > 4 || self.budget < 0 || self.chance(0.3);
        match kind {
            Kind::Float => {
                if leaf {
                    return match self.rng.random_range(0..5) {
                        0 if !self.floats.is_empty() => {
                            self.floats[self.rng.random_range(0..self.floats.len())].clone()
                        }
                        // An int where a float is wanted: the checker
                        // coerces it, Rhai passes the variable itself.
                        4 if !self.ints.is_empty() => {
                            self.ints[self.rng.random_range(0..self.ints.len())].clone()
                        }
                        1 if !self.vecs.is_empty() => {
                            let v = self.vecs[self.rng.random_range(0..self.vecs.len())].clone();
                            format!("{v}.{}", self.pick(&["x", "y", "z"]))
                        }
                        _ => self.pick(FLOATS).to_string(),
                    };
                }
                let d = depth + 1;
                match self.rng.random_range(0..12) {
                    0 | 1 => {
                        let (a, b) = (self.expr(Kind::Float, d), self.expr(Kind::Float, d));
                        let op = self.pick(&["+", "-", "*", "/"]);
                        format!("({a} {op} {b})")
                    }
                    2 => {
                        let a = self.expr(Kind::Float, d);
                        let f = self.pick(&["abs", "sqrt", "sin", "cos", "exp", "tanh"]);
                        format!("{f}({a})")
                    }
                    3 => {
                        let (a, b) = (self.expr(Kind::Float, d), self.expr(Kind::Float, d));
                        let f = self.pick(&["min", "max", "atan2"]);
                        format!("{f}({a}, {b})")
                    }
                    4 => {
                        let v = self.expr(Kind::Vec(3), d);
                        format!("norm({v})")
                    }
                    5 => {
                        let (c, a, b) = (
                            self.expr(Kind::Bool, d),
                            self.expr(Kind::Float, d),
                            self.expr(Kind::Float, d),
                        );
                        format!("if {c} {{ {a} }} else {{ {b} }}")
                    }
                    6 => self.block_with_tail(d, Kind::Float),
                    7 if !self.helpers.is_empty() => {
                        let (h, n) =
                            self.helpers[self.rng.random_range(0..self.helpers.len())].clone();
                        let args: Vec<String> = (0..n).map(|_| self.expr(Kind::Float, d)).collect();
                        format!("{h}({})", args.join(", "))
                    }
                    8 if self.schema.name == "fuzz-wide" => {
                        let args: Vec<String> =
                            (0..16).map(|_| self.expr(Kind::Float, d + 2)).collect();
                        format!("wide({})", args.join(", "))
                    }
                    9 => {
                        let i = self.expr(Kind::Int, d);
                        format!("({i} * 1.0)")
                    }
                    10 if !self.vecs.is_empty() => {
                        let v = self.vecs[self.rng.random_range(0..self.vecs.len())].clone();
                        let i = self.expr(Kind::Int, d);
                        format!("{v}[{i}]")
                    }
                    _ => self.pick(FLOATS).to_string(),
                }
            }
            Kind::Int => {
                if leaf || self.chance(0.5) {
                    if !self.ints.is_empty() && self.chance(0.6) {
                        return self.ints[self.rng.random_range(0..self.ints.len())].clone();
                    }
                    return self.pick(INTS).to_string();
                }
                let (a, b) = (
                    self.expr(Kind::Int, depth + 1),
                    self.expr(Kind::Int, depth + 1),
                );
                let op = self.pick(&["+", "-", "*", "/", "%"]);
                format!("({a} {op} {b})")
            }
            Kind::Bool => {
                if leaf {
                    return self.pick(&["true", "false"]).to_string();
                }
                let d = depth + 1;
                match self.rng.random_range(0..4) {
                    0 => {
                        let (a, b) = (self.expr(Kind::Float, d), self.expr(Kind::Float, d));
                        let op = self.pick(&["<", "<=", ">", ">="]);
                        format!("{a} {op} {b}")
                    }
                    1 => {
                        let (a, b) = (self.expr(Kind::Int, d), self.expr(Kind::Int, d));
                        let op = self.pick(&["==", "!=", "<"]);
                        format!("{a} {op} {b}")
                    }
                    2 => {
                        let (a, b) = (self.expr(Kind::Bool, d), self.expr(Kind::Bool, d));
                        let op = self.pick(&["&&", "||"]);
                        format!("({a} {op} {b})")
                    }
                    _ => {
                        let a = self.expr(Kind::Bool, d);
                        format!("!({a})")
                    }
                }
            }
            Kind::Vec(n) => {
                if n == 3 && !self.vecs.is_empty() && (leaf || self.chance(0.3)) {
                    return self.vecs[self.rng.random_range(0..self.vecs.len())].clone();
                }
                if leaf || n != 3 {
                    let items: Vec<String> = (0..n)
                        .map(|_| {
                            if leaf {
                                self.pick(FLOATS).to_string()
                            } else {
                                self.expr(Kind::Float, depth + 1)
                            }
                        })
                        .collect();
                    return format!("[{}]", items.join(", "));
                }
                let d = depth + 1;
                match self.rng.random_range(0..6) {
                    0 => {
                        let (a, b) = (self.expr(Kind::Vec(3), d), self.expr(Kind::Vec(3), d));
                        let op = self.pick(&["+", "-"]);
                        format!("({a} {op} {b})")
                    }
                    1 => {
                        let (a, s) = (self.expr(Kind::Vec(3), d), self.expr(Kind::Float, d));
                        format!("({a} * {s})")
                    }
                    2 => {
                        let a = self.expr(Kind::Vec(3), d);
                        format!("clip({a}, -0.05, 0.05)")
                    }
                    3 => {
                        let (c, a, b) = (
                            self.expr(Kind::Bool, d),
                            self.expr(Kind::Vec(3), d),
                            self.expr(Kind::Vec(3), d),
                        );
                        format!("if {c} {{ {a} }} else {{ {b} }}")
                    }
                    4 => {
                        let a = self.expr(Kind::Vec(3), d);
                        format!("normalize({a})")
                    }
                    _ => {
                        let items: Vec<String> =
                            (0..3).map(|_| self.expr(Kind::Float, d)).collect();
                        format!("[{}]", items.join(", "))
                    }
                }
            }
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Float,
    Int,
    Bool,
    Vec(usize),
}

/// Pieces spliced into mutated programs: the shapes that broke lingo
/// before, and plain syntax.
const SPLICES: &[&str] = &[
    "for i in 0..9223372036854775807 { ",
    "for i in 9223372036854775807..=9223372036854775807 { ",
    "return [0.0, 0.0, 0.0, 0.0]; ",
    "break; ",
    "}",
    "{",
    "(",
    ")",
    "let x = { for i in 0..3 { return 0.0; } 0.05 }; ",
    "execute_plan(1e300); ",
    "9223372036854775807",
    "1e308",
    "\"",
    "```\n",
    "```rhai\n",
    "fn  controller(",
    "\t",
    "None",
    "def f():",
    " 0..3 ",
    "if true { ",
    ";",
];

/// A mutation of `text`: deletions, duplications, splices of the pieces
/// above or of `other`, and numbers turned into edge values.
pub fn mutate(text: &str, other: &str, seed: u64) -> String {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut s = text.to_string();
    for _ in 0..rng.random_range(1..5) {
        if s.is_empty() {
            s.push_str(SPLICES[rng.random_range(0..SPLICES.len())]);
            continue;
        }
        let at = floor(&s, rng.random_range(0..=s.len()));
        let len = rng.random_range(0..=32.min(s.len() - at));
        let end = floor(&s, at + len);
        match rng.random_range(0..5) {
            0 => s.replace_range(at..end, ""),
            1 => {
                let chunk = s[at..end].to_string();
                for _ in 0..rng.random_range(1..20) {
                    s.insert_str(at, &chunk);
                }
            }
            2 => s.insert_str(at, SPLICES[rng.random_range(0..SPLICES.len())]),
            3 if !other.is_empty() => {
                let o = floor(other, rng.random_range(0..other.len()));
                let oe = floor(other, (o + rng.random_range(1..200)).min(other.len()));
                s.insert_str(at, &other[o..oe]);
            }
            _ => {
                if let Some(i) = s[at..].find(|c: char| c.is_ascii_digit()) {
                    let i = at + i;
                    let j = s[i..]
                        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
                        .map_or(s.len(), |k| i + k);
                    let edge =
                        ["9223372036854775807", "0", "1e308", "-1", "3000"][rng.random_range(0..5)];
                    s.replace_range(i..j, edge);
                }
            }
        }
        if s.len() > lingo::runtime::MAX_ANSWER_BYTES {
            s.truncate(floor(&s, lingo::runtime::MAX_ANSWER_BYTES));
        }
    }
    s
}

fn floor(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// The corpus and hostile files, with the schema each is for (the name of
/// its folder).
pub fn seed_files() -> Vec<(String, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus");
    let mut out = Vec::new();
    for set in ["valid", "invalid", "hostile"] {
        let Ok(dirs) = std::fs::read_dir(root.join(set)) else {
            continue;
        };
        let mut dirs: Vec<PathBuf> = dirs.filter_map(|d| d.ok().map(|d| d.path())).collect();
        dirs.sort();
        for d in dirs {
            let schema = d
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or("")
                .to_string();
            let mut files: Vec<PathBuf> = std::fs::read_dir(&d)
                .into_iter()
                .flatten()
                .filter_map(|f| f.ok().map(|f| f.path()))
                .collect();
            files.sort();
            for f in files {
                if let Ok(text) = std::fs::read_to_string(&f) {
                    out.push((schema.clone(), text));
                }
            }
        }
    }
    out
}

/// The hostile inputs too large to keep as files, made here: each broke
/// a promise once (the comment says how). Named, with their schema.
pub fn generated_hostile() -> Vec<(&'static str, &'static str, String)> {
    let mut out = Vec::new();
    // 20 helpers of 16 parameters, each calling the previous twice with
    // one argument turned from int to float: 2^20 typings uncapped (at 16:
    // 3.8 s, 370 MB; at 20, 6.9 GB).
    let params: Vec<String> = (0..16).map(|i| format!("p{i}")).collect();
    let mut src = format!("fn h0({}) {{ p0 }}\n", params.join(", "));
    for k in 1..20 {
        let (mut a, mut b) = (params.clone(), params.clone());
        a[k % 16] = "1".into();
        b[k % 16] = "1.0".into();
        src.push_str(&format!(
            "fn h{k}({}) {{ h{}({}) + h{}({}) }}\n",
            params.join(", "),
            k - 1,
            a.join(", "),
            k - 1,
            b.join(", ")
        ));
    }
    let args = vec!["0.0"; 16].join(", ");
    src.push_str(&format!(
        "fn controller(gripper_position) {{ let s = h19({args}); [s, 0.0, 0.0] }}\n"
    ));
    out.push(("helper-chain", "panda-reach", src));
    // 26 levels of reward helpers each calling the previous twice: the
    // plan count was recomputed without memo (15 s).
    let mut src = String::from("fn h0() { execute_plan(1); }\n");
    for k in 1..26 {
        src.push_str(&format!("fn h{k}() {{ h{}(); h{}(); }}\n", k - 1, k - 1));
    }
    src.push_str("reset_reward();\nh25();\n");
    out.push(("plan-chain", "quadruped-reward", src));
    // Hundreds of locals and thousands of unknown references (each once
    // searched every visible name: minutes).
    let mut src = String::from("fn controller(gripper_position) {\n");
    for i in 0..400 {
        src.push_str(&format!("let local_{i} = 1.0;\n"));
    }
    src.push_str("let r = 0.0;\n");
    for i in 0..2000 {
        src.push_str(&format!("r = unknown_{i} + other_{i};\n"));
    }
    src.push_str("gripper_position }\n");
    out.push(("unknown-names", "panda-reach", src));
    // Thousands of locals: Rhai's parser looks names up in quadratic time.
    let many: String = (0..3000).map(|i| format!("let l{i} = 1.0;\n")).collect();
    out.push((
        "many-locals",
        "panda-reach",
        format!("fn controller(gripper_position) {{\n{many}gripper_position }}\n"),
    ));
    // 40 KB on one line, every call wrong: each snippet reprinted the line
    // (481 MB of output in 26 s).
    let line: String = (0..1500)
        .map(|_| "set_l2_distance_reward(1, 2); ")
        .collect();
    out.push(("one-line-bad-arguments", "manipulator-reward", line));
    // 0.9 MB, 1,300 blocks, all relevant and different: extraction was
    // quadratic (3.3 s).
    let mut answer = String::new();
    for i in 0..1300 {
        answer.push_str(&format!(
            "Try {i}:\n```rhai\nfn controller(gripper_position) {{ [{i}.0, 0.0, 0.0] }}\n// {}\n```\n",
            "x".repeat(650)
        ));
    }
    out.push(("many-blocks", "panda-reach", answer));
    out
}

/// One of [`generated_hostile`] by name.
pub fn generated(name: &str) -> (String, Schema) {
    let (_, schema, text) = generated_hostile()
        .into_iter()
        .find(|(n, ..)| *n == name)
        .unwrap_or_else(|| panic!("no generated input {name}"));
    (text, lingo::envs::schema(schema).expect("bundled"))
}

/// Look a schema up by name among [`schemas`] and the bundled ones.
pub fn schema_named<'s>(all: &'s [Schema], name: &str) -> Option<&'s Schema> {
    all.iter().find(|s| s.name == name)
}

// -------------------------------------------------------------- pipeline

/// Random inputs for a controller: workspace-sized, zeros, far values.
pub fn inputs_for(schema: &Schema, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let width: usize = schema.inputs.iter().map(|i| i.ty.width()).sum();
    (0..width)
        .map(|_| match rng.random_range(0..10) {
            0 => 0.0,
            1 => rng.random_range(-5.0..5.0),
            _ => rng.random_range(-0.3..0.3),
        })
        .collect()
}

fn close(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-300)
}

/// Run one input through every stage, recording broken promises.
pub fn run_one(input: &str, schema: &Schema, seed: u64, stats: &mut Stats) {
    stats.tried += 1;
    let found = |what: String, stats: &mut Stats| {
        stats.findings.push(Finding {
            what,
            schema: schema.name.clone(),
            input: input.to_string(),
        });
    };
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let mut notes: Vec<String> = Vec::new();
        let (checked, took, peak) = measure(|| lingo::runtime::check_answer(input, schema));
        if took.as_secs_f64() > CHECK_SECONDS {
            notes.push(format!("check took {:.2} s", took.as_secs_f64()));
        }
        if peak > CHECK_BYTES {
            notes.push(format!("check peaked at {} MB", peak >> 20));
        }
        let mut accepted = 0;
        let mut compared = 0;
        let program = checked.program.clone();
        let result = checked.result;
        // Fixes: never worse; what they produce goes through the same stages.
        let mut candidates: Vec<(String, bool)> = Vec::new();
        if result.is_ok() {
            candidates.push((program.clone(), true));
        } else if !program.is_empty() {
            let before = lingo::lang::check_source(&program, schema);
            let (fixed, n) = lingo::lang::fix::fix_all(&program, schema, 4);
            if n > 0 {
                let after = lingo::lang::check_source(&fixed, schema);
                if lingo::lang::fix::badness(&fixed, &after)
                    .is_worse_than(lingo::lang::fix::badness(&program, &before))
                {
                    notes.push("a fix made the program check worse".into());
                }
                if after.is_ok() {
                    candidates.push((fixed, false));
                }
            }
        }
        for (source, _) in candidates {
            accepted += 1;
            let bound = lingo::lang::check_source(&source, schema)
                .program
                .map_or(0, |p| p.op_bound);
            if schema.is_controller() {
                let mut c = match Controller::compile(&source, schema) {
                    Ok(c) => c,
                    Err(e) => {
                        notes.push(format!("accepted but did not compile: {e}"));
                        continue;
                    }
                };
                let reference = match ReferenceController::new(&source, schema) {
                    Ok(r) => r,
                    Err(e) => {
                        notes.push(format!("accepted but Rhai refused it: {e}"));
                        continue;
                    }
                };
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                for _ in 0..4 {
                    let flat = inputs_for(schema, &mut rng);
                    let mut out = vec![0.0; c.output_width()];
                    let fast = c.act_flat(&flat, &mut out);
                    if c.operations() > bound {
                        notes.push(format!(
                            "ran {} operations over the bound {bound}",
                            c.operations()
                        ));
                    }
                    if let Err(RuntimeError::Exec(
                        lingo::lang::compile::ExecError::OperationBudget { .. },
                    )) = &fast
                    {
                        notes.push("the second wall stopped an accepted program".into());
                    }
                    let mut inputs = Inputs::for_schema(schema);
                    inputs.as_mut_slice().copy_from_slice(&flat);
                    let slow = reference.call(&inputs);
                    compared += 1;
                    match (&fast, &slow) {
                        (Ok(()), Ok(r)) => {
                            if out.len() != r.len()
                                || !out.iter().zip(r).all(|(a, b)| close(*a, *b))
                            {
                                notes.push(format!("compiled {out:?} but Rhai {r:?}"));
                            }
                        }
                        (Err(RuntimeError::NonFinite { .. }), Ok(r))
                            if r.iter().any(|x| !x.is_finite()) => {}
                        (Err(_), Err(_)) => {}
                        (a, b) => notes.push(format!("compiled {a:?} but Rhai {b:?}")),
                    }
                }
            } else {
                let fast = match RewardProgram::compile(&source, schema) {
                    Ok(p) => p.run_counted(),
                    Err(e) => {
                        notes.push(format!("accepted but did not compile: {e}"));
                        continue;
                    }
                };
                if let Ok((_, ops)) = &fast {
                    if *ops > bound {
                        notes.push(format!("ran {ops} operations over the bound {bound}"));
                    }
                }
                let slow = run_reward(&source, schema);
                compared += 1;
                match (fast, slow) {
                    (Ok((a, _)), Ok(b)) if a == b => {}
                    (Err(_), Err(_)) => {}
                    (a, b) => notes.push(format!(
                        "compiled {:?} but Rhai {:?}",
                        a.map(|x| x.0.plans.len()),
                        b.map(|x| x.plans.len())
                    )),
                }
            }
        }
        (notes, took, peak, accepted, compared)
    }));
    match outcome {
        Ok((notes, took, peak, accepted, compared)) => {
            stats.accepted += accepted;
            stats.compared += compared;
            stats.slowest = stats.slowest.max(took);
            stats.peak_bytes = stats.peak_bytes.max(peak);
            for n in notes {
                found(n, stats);
            }
        }
        Err(_) => found("panicked".into(), stats),
    }
}

/// One round of every family for `seed`: a generated program per schema,
/// a grammar sample per schema, and a mutation of one seed file.
pub fn round(seed: u64, schemas: &[Schema], files: &[(String, String)], stats: &mut Stats) {
    for (k, schema) in schemas.iter().enumerate() {
        let s = seed.wrapping_mul(31).wrapping_add(k as u64);
        let program = generate(schema, s);
        run_one(&program, schema, s, stats);
        if schema.name != "fuzz-wide" {
            let g = lingo::lang::grammar::build(schema);
            let sample = lingo::lang::grammar::sample(&g, s, 10);
            run_one(&sample, schema, s, stats);
        }
    }
    if !files.is_empty() {
        let (name, text) = &files[(seed as usize) % files.len()];
        let (_, other) = &files[(seed as usize).wrapping_mul(7).wrapping_add(3) % files.len()];
        if let Some(schema) = schema_named(schemas, name)
            .cloned()
            .or_else(|| lingo::envs::schema(name))
        {
            let m = mutate(text, other, seed);
            run_one(&m, &schema, seed, stats);
        }
    }
}
