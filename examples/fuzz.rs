//! The long fuzzing run: every family of `tests/fuzz/harness.rs` for a
//! given time, printing what was tried and writing each finding into
//! `tests/corpus/findings/<schema>/`. Once the bug behind a finding is
//! fixed, the file moves to `tests/corpus/hostile/<schema>/`, where the
//! bounded run in `cargo test` checks it forever after.
//!
//! ```text
//! cargo run --release --example fuzz -- --minutes 60 [--seed 0]
//! ```

#[path = "../tests/fuzz/harness.rs"]
mod harness;

use std::time::{Duration, Instant};

#[global_allocator]
static ALLOC: harness::Counting = harness::Counting;

fn main() {
    let mut minutes = 1.0f64;
    let mut seed = 0u64;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let value = args.next();
        let parsed = match (a.as_str(), value.as_deref()) {
            ("--minutes", Some(v)) => v.parse().map(|m| minutes = m).is_ok(),
            ("--seed", Some(v)) => v.parse().map(|s| seed = s).is_ok(),
            _ => false,
        };
        if !parsed {
            eprintln!("usage: fuzz [--minutes M] [--seed S]");
            std::process::exit(2);
        }
    }
    let schemas = harness::schemas();
    let files = harness::seed_files();
    let mut stats = harness::Stats::default();
    let deadline = Instant::now() + Duration::from_secs_f64(minutes * 60.0);
    let start = Instant::now();
    let mut last_report = Instant::now();
    let mut written = 0;
    let mut s = seed;
    while Instant::now() < deadline {
        harness::round(s, &schemas, &files, &mut stats);
        for f in stats.findings.drain(..) {
            written += 1;
            let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("tests/corpus/findings")
                .join(&f.schema);
            let _ = std::fs::create_dir_all(&dir);
            let path = dir.join(format!("fuzz-{s}-{written}.md"));
            let _ = std::fs::write(&path, &f.input);
            eprintln!("finding at seed {s}: {} -> {}", f.what, path.display());
        }
        s += 1;
        if last_report.elapsed() > Duration::from_secs(60) {
            last_report = Instant::now();
            eprintln!(
                "{:.0} min: seeds {seed}..{s}, {} inputs, {} accepted, {} compared, {written} findings",
                start.elapsed().as_secs_f64() / 60.0,
                stats.tried,
                stats.accepted,
                stats.compared
            );
        }
    }
    println!(
        "fuzz: {:.1} min, seeds {seed}..{s}: {} inputs tried, {} accepted, {} runs compared with Rhai, {written} findings; slowest check {:.3} s, largest check peak {} KB",
        start.elapsed().as_secs_f64() / 60.0,
        stats.tried,
        stats.accepted,
        stats.compared,
        stats.slowest.as_secs_f64(),
        stats.peak_bytes >> 10
    );
    if written > 0 {
        std::process::exit(1);
    }
}
