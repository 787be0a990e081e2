//! Fuzz target: random call sequences and arguments over the exported FMI 2.0 functions of
//! every registered model, decoded and checked by the interpreter shared with the stable
//! property test (`tests/support/calls.rs`). Run with `scripts/fuzz [SECONDS]`.

#![no_main]

#[path = "../../tests/support/calls.rs"]
mod calls;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| calls::run(data));
