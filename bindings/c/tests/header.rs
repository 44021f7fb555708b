//! `include/lingo.h` is cbindgen's output for this crate, committed so C
//! users need no Rust tooling to read it. This test regenerates it and
//! fails when the committed header is stale; `LINGO_BLESS=1 cargo test -p
//! lingo-c --test header` rewrites it.

use std::path::Path;

#[test]
fn the_committed_header_is_current() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let bindings = cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .expect("cbindgen failed");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let generated = String::from_utf8(generated).unwrap();
    let path = dir.join("include/lingo.h");
    if std::env::var_os("LINGO_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "bindings/c/include/lingo.h is stale: run `LINGO_BLESS=1 cargo test -p lingo-c --test header` and commit it"
    );
}
