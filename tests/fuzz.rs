//! A bounded run of the fuzzing harness (`tests/fuzz/harness.rs`): a few
//! hundred generated and mutated inputs through every stage, and every
//! regression case in `tests/corpus/hostile/`. The long run is
//! `cargo run --release --example fuzz -- --minutes 60`.

#[path = "fuzz/harness.rs"]
mod harness;

#[global_allocator]
static ALLOC: harness::Counting = harness::Counting;

/// One test, so nothing else allocates while a check is measured.
#[test]
fn fuzz_bounded_run_and_hostile_corpus_keep_every_promise() {
    let schemas = harness::schemas();
    let files = harness::seed_files();
    let mut stats = harness::Stats::default();
    // Every corpus file and hostile regression case, as it is.
    for (name, text) in &files {
        let schema = harness::schema_named(&schemas, name)
            .cloned()
            .or_else(|| lingo::envs::schema(name))
            .unwrap_or_else(|| panic!("no schema {name}"));
        harness::run_one(text, &schema, 0, &mut stats);
    }
    // The hostile inputs too large to keep as files.
    for (_, name, text) in harness::generated_hostile() {
        let schema = lingo::envs::schema(name).expect("bundled");
        harness::run_one(&text, &schema, 0, &mut stats);
    }
    // Seeds 0..N of every family: deterministic, so a failure here is
    // reproduced by the same seed in the long run.
    for seed in 0..200 {
        harness::round(seed, &schemas, &files, &mut stats);
    }
    eprintln!(
        "fuzz: {} inputs, {} accepted, {} runs compared with Rhai, slowest check {:.3} s, largest check peak {} KB",
        stats.tried,
        stats.accepted,
        stats.compared,
        stats.slowest.as_secs_f64(),
        stats.peak_bytes >> 10
    );
    assert!(
        stats.accepted > 50,
        "too few accepted programs: {}",
        stats.accepted
    );
    if let Some(f) = stats.findings.first() {
        panic!(
            "{} finding(s); first: {} ({}):\n{}",
            stats.findings.len(),
            f.what,
            f.schema,
            f.input
        );
    }
}
