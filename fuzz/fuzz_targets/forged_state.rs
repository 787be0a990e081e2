//! Fuzz target: forged serialized FMU states with a valid checksum. Real states of several
//! configurations of the Cone and the Dog (`tests/support/forged.rs`, shared with the
//! deterministic test in `tests/fmu_state.rs`) have payload bytes overwritten as the input
//! says, the CRC-32 recomputed, and go through `fmi2DeSerializeFMUstate`, `fmi2SetFMUstate`, a
//! few `fmi2DoStep` and every output read. Any call returning `fmi2Fatal` (a panic inside the
//! FMU) is a finding. Run with `scripts/fuzz [SECONDS]`.
//!
//! Input: the first byte picks the configuration (modulo their number); each following three
//! bytes are one edit, a payload position (u16, little endian, modulo the payload's length)
//! and the byte written there; at most [`MAX_EDITS`] are applied.

#![no_main]

#[path = "../../tests/support/forged.rs"]
mod forged;

use std::sync::OnceLock;

use forged::{CONFIGS, Fmu, Outcome};
use libfuzzer_sys::fuzz_target;

/// Edits applied to one state at most: a handful of forged fields is what the checks have to
/// tell apart; more only garble the encoding.
const MAX_EDITS: usize = 16;

/// The unmodified serialized state of each configuration, made once per process.
fn originals() -> &'static [Vec<u8>] {
    static STATES: OnceLock<Vec<Vec<u8>>> = OnceLock::new();
    STATES.get_or_init(|| CONFIGS.iter().map(forged::serialized).collect())
}

fuzz_target!(|data: &[u8]| {
    let Some((&pick, edits)) = data.split_first() else {
        return;
    };
    let i = usize::from(pick) % CONFIGS.len();
    let config = &CONFIGS[i];
    let mut bytes = originals()[i].clone();
    let payload = forged::payload(config.model, &bytes);
    for edit in edits.chunks_exact(3).take(MAX_EDITS) {
        let at = usize::from(u16::from_le_bytes([edit[0], edit[1]])) % payload.len();
        bytes[payload.start + at] = edit[2];
    }
    forged::recompute_crc(&mut bytes);
    let fmu = Fmu::new(config.model, "forged");
    if let Outcome::Fatal(call) = forged::exercise(&fmu, &bytes) {
        panic!("{}: {call} returned fmi2Fatal", config.name);
    }
});
