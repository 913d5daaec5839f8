//! Any bytes: `bodies::plan` never panics and its outcome is well formed (see `fuzz/bodies.rs`,
//! shared with the CI smoke `tests/fuzz_smoke.rs`).
//!
//! `cargo fuzz run plan fuzz/corpus/plan fuzz/seeds/plan -- -max_total_time=600` (from the repository
//! root; nightly, or `--sanitizer none` on stable).
#![no_main]

#[path = "../bodies.rs"]
mod bodies;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Err(e) = bodies::plan(data) {
        panic!("malformed outcome: {e}");
    }
});
