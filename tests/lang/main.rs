//! The language layer's tests: `lang` and `runtime` on the bundled
//! schemas, with no simulator built (`cargo test --no-default-features`
//! runs them alone).

#[path = "../common/mod.rs"]
mod common;
#[path = "../fuzz/harness.rs"]
mod harness;

mod corpus;
mod differential;
mod docs;
mod explain;
mod fixes;
mod grammar;
mod hostile;
mod schema;
mod smoke;
