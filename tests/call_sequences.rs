//! Deterministic randomized property test of the FMI 2.0 functions: random byte strings from
//! fixed seeds, each decoded by the call-sequence interpreter of `tests/support/calls.rs`
//! (shared with the fuzz target `fuzz/fuzz_targets/calls.rs`) into calls on up to three
//! instances of the registered models, with the invariants checked after every call (no
//! `fmi2Fatal`, valid statuses, `t + H` after a successful step, finite outputs, FMU state
//! round trips).
//!
//! The same seeds give the same sequences on every machine and thread count, so a failure
//! reproduces; its bytes are printed in hex for a regression test (and replay with the
//! `replay` tool below). Like the fuzz target it runs `calls::run`, which steers around huge
//! steps and huge values (`calls::Avoid`: such a step is refused after bounded work, which
//! costs seconds); the reproducers of the four findings, all fixed, are the `finding_*`
//! tests. The coverage-guided search is `scripts/fuzz` (nightly, cargo-fuzz).

#[path = "support/calls.rs"]
mod calls;

use std::panic::{AssertUnwindSafe, catch_unwind};

/// Sequences per run, and their longest length in bytes (tuned so that the test takes well
/// under a minute in the debug profile).
const SEQUENCES: usize = 20_000;
const MAX_LEN: u64 = 2000;
const SEED: u64 = 0xC1A7_C4F0_2026_0005;

/// splitmix64 (Steele, Lea, Flood 2014): small, fast, and the same everywhere.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

/// The byte string of sequence `i`: its own generator, so that the strings do not depend on
/// how the sequences are spread over threads.
fn sequence(i: usize) -> Vec<u8> {
    let mut rng = SplitMix64(SEED ^ (i as u64).wrapping_mul(0xD6E8_FEB8_6659_FD93));
    let len = usize::try_from(rng.next() % (MAX_LEN + 1)).expect("small");
    let mut bytes = Vec::with_capacity(len + 8);
    while bytes.len() < len {
        bytes.extend_from_slice(&rng.next().to_le_bytes());
    }
    bytes.truncate(len);
    bytes
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn unhex(s: &str) -> Vec<u8> {
    let s: String = s.chars().filter(|c| !c.is_whitespace()).collect();
    (0..s.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&s[i..i + 2], 16).expect("hex"))
        .collect()
}

/// Runs sequence `i`; on a broken invariant, panics with its index and bytes.
fn check(i: usize) -> calls::Stats {
    let data = sequence(i);
    catch_unwind(AssertUnwindSafe(|| calls::run_with_stats(&data))).unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_owned()))
            .unwrap_or_default();
        panic!(
            "sequence {i} ({} bytes) broke an invariant: {what}\nbytes (hex): {}",
            data.len(),
            hex(&data)
        )
    })
}

#[test]
fn random_call_sequences_keep_the_invariants() {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(4));
    let per_thread: Vec<Vec<(usize, calls::Stats)>> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|k| {
                scope.spawn(move || {
                    (k..SEQUENCES)
                        .step_by(threads)
                        .map(|i| (i, check(i)))
                        .collect()
                })
            })
            .collect();
        workers
            .into_iter()
            .map(|w| w.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    let mut all: Vec<(usize, calls::Stats)> = per_thread.into_iter().flatten().collect();
    all.sort_by_key(|(i, _)| *i);
    let mut total = calls::Stats::default();
    for (_, s) in &all {
        total += *s;
    }
    println!(
        "{SEQUENCES} sequences: {} operations, {} FMI calls, {} instances, {} initialized, \
         {} successful steps ({:.2} s simulated), {} states deserialized, on {threads} \
         threads",
        total.operations,
        total.calls,
        total.instances,
        total.initialized,
        total.steps,
        total.simulated,
        total.deserialized,
    );
    assert_eq!(all.len(), SEQUENCES);
    // The sequences get somewhere: instances are created and simulations advance.
    assert!(total.instances > SEQUENCES as u64, "{total:?}");
    assert!(total.steps > 10 * SEQUENCES as u64, "{total:?}");
    assert!(total.deserialized > 0, "{total:?}");
}

#[test]
fn degenerate_inputs() {
    calls::run(&[]);
    calls::run(&[0]);
    calls::run(&[0xff; 64]);
    calls::run(&[0; 256]);
    calls::run(&unhex(
        "00 00 00 00 00 00 00 00  06 00 06 00 06 00 0c 00 0c 00 0c 00",
    ));
}

// ---------------------------------------------------------------------------------------------
// Findings: reproducers of bugs the fuzzer or this test found in the FMU, as byte strings for
// `calls::run_strict` (which, unlike `calls::run`, does not steer around them; see
// `calls::Avoid`). All are fixed and run as regression tests; `CALLS_TRACE=1` prints every
// call. The random runs still steer around huge steps and huge values: such a step is now
// refused after a bounded amount of work, but that costs up to a few seconds each.

/// Runs `hex` with `calls::run_strict` and returns what it did; fails if an invariant breaks.
/// What a finding's fix bounds is the work (integrator steps, exact pieces): each test asserts
/// the outcome by counts, and no clock is read.
fn reproduce(hex: &str) -> calls::Stats {
    calls::run_strict(&unhex(hex))
}

// Byte strings, operation by operation (see the encoding in tests/support/calls.rs):
//   Instantiate Cone:      00 | name 04, type 02 (co-simulation), model 00 (MODELS[0], the
//                          Cone; 01 is MODELS[1], the Dog: `reproducers_pick_their_models`),
//                          GUID 04, resources 04, logger 00 (none), callbacks 01, visible 00,
//                          loggingOn 01 (off)
//   Initialize:            06 | instance 00, reset 00, tolerance 02 (none), start 02 (0),
//                          stop 01 (none), 01 change: settable 00 + index (u16), value ...
//   DoStep:                08 | instance 00, t 07 (the instance's time), H (06: 1e300 s,
//                          14: 0.01 s), noSetFMUStatePriorToCurrentPoint 00

/// FINDING 1, fixed (the work of one step is bounded and then fails with a message): a huge
/// communication step never returned. Cone with `tau_B = 100 N.m` (a
/// slipping, accelerating clutch), `fmi2DoStep(0, 1e300)` without a stop time: the
/// integrator's steps stay near 1e-11 of the time (t = 3e166, h = 2e155 after a minute), so
/// the call runs for ever; nothing bounds the work of one step and `fmi2CancelStep` cannot
/// help (steps are synchronous). The step is legal (H > 0, no stop time), so the FMU should
/// either get there (the motion is analytic at constant torque) or give up with an error
/// after a bounded number of integrator steps. Seen for both models (Dog with other
/// inputs).
#[test]
fn finding_huge_step_never_returns() {
    let stats = reproduce(
        "00 04 02 00 04 04 00 01 00 01 \
         06 00 00 02 02 01  01 00 0000 01 0019 \
         08 00 07 06 00",
    );
    // Initialized, and the step refused with fmi2Error after its bounded work.
    assert_eq!(
        (stats.initialized, stats.steps, stats.refused_steps),
        (1, 0, 1)
    );
}

/// FINDING 2, fixed (bounded work, as finding 1): an accepted, finite parameter value made one
/// step take hours. Cone with
/// `c_visc = 1e9 N.m.s/rad` (accepted by fmi2ExitInitializationMode, as is any finite
/// value): `fmi2DoStep(0, 0.01)` does not return. The viscous time constant J/c_visc is
/// about 1e-11 s, the explicit Dormand-Prince integrator is held to steps of that size (1e9
/// of them for 0.01 s). `c_visc = 1e7` already takes 3.7 s per 0.01 s in the debug profile.
/// Either the parameter range is bounded (`max` in the model description and a check), or
/// the integrator gives up with an error after a bounded number of steps (or handles the
/// stiffness). Since the fixed-friction Cone follows its motion in closed form (the slip
/// decays as `exp(-k t)`, docs/design/numerics.md "Exact motion"), the stiffness costs
/// nothing and the step succeeds; the integrator's step budget still bounds the
/// configurations it integrates (`tests/hardening.rs`).
#[test]
fn finding_stiff_parameter_never_returns() {
    // The change: settable index 18 (c_visc), value not plausible 00, special 00, random
    // bits 0f, then 1e9 as little-endian IEEE bits.
    let stats = reproduce(
        "00 04 02 00 04 04 00 01 00 01 \
         06 00 00 02 02 01  01 00 1200 00 00 0f 0000000065cdcd41 \
         08 00 07 14 00",
    );
    assert_eq!(
        (stats.initialized, stats.steps, stats.refused_steps),
        (1, 1, 0)
    );
}

/// FINDING 4, fixed (bounded work, as finding 1): with the Dog backlash model the cost of a step
/// grows in proportion
/// to the torque input, without bound. Dog with `torque_transmission_model = 3` (backlash),
/// `shift_linkage_model = 2`, `F_S = 375 N`: a step of 0.05 s costs 0.015 s at
/// `tau_R = 1e3 N.m`, 0.11 s at 1e4, 0.9 s at 1e5 (debug profile; the fuzzer's ASan build is
/// about 4 times slower), all successful; with `tau_R = 1e300` (inputs are only checked to
/// be finite) two steps succeed at once and the third takes 9 s (44 s in the ASan build)
/// before it returns `fmi2Error`. Found by `scripts/fuzz 600` as libFuzzer timeouts (the
/// second with `tau_R = 8.4e5`, after the first was steered around). Nothing bounds the
/// work of a step; the integrator should give up long before (or the event handling of the
/// teeth not need steps that shrink with the load).
#[test]
fn finding_extreme_input_makes_a_step_crawl() {
    // Initialize with 3 changes: switch 0 (torque_transmission_model) item 3, switch 6
    // (shift_linkage_model) item 2, settable 4 (F_S) small number 375; SetReal: instance 00,
    // one value 01 01, value reference of type Real 05 index 0 (tau_R), special 00 03
    // (1e300); a run of 3 steps of 0.05 s: 0f 00 02 00 and no input changes 01 01 01.
    let stats = reproduce(
        "00 04 02 01 04 04 00 01 00 01 \
         06 00 00 02 02 01 03  01 0000 01 02  01 0600 01 01  00 0400 01 c05d \
         13 00 01 01 05 0000 00 03 \
         0f 00 02 00 01 01 01",
    );
    // Every step returns, each within the bounded work, succeeding or refused with fmi2Error.
    // Which, depends on where the events of this extreme run fall to the last ulp: until
    // issue 15 the third step was refused; since the event location closes a bracket at once
    // where its secant lands on the root (`integrator::events`), all three succeed, with finite
    // outputs (the step checks them).
    assert_eq!(stats.initialized, 1);
    assert_eq!(stats.steps + stats.refused_steps, 3, "{stats:?}");
}

/// FINDING 3, fixed (fmi2DeSerializeFMUstate checks the life-cycle state against the content):
/// a forged serialized FMU state made the FMU panic: `fmi2Fatal`. A state taken
/// right after instantiation (no model yet) is serialized, its life-cycle state byte (the
/// first of the payload) changed from Instantiated (0) to StepComplete (2), the CRC-32
/// recomputed. `fmi2DeSerializeFMUstate` accepts it (it checks magic, version, GUID, length,
/// checksum, decoding, and the parameters only when a model is present),
/// `fmi2SetFMUstate` restores it, and the next `fmi2DoStep` hits `expect("a model exists in
/// StepComplete")` in `Instance::do_step`: the panic guard returns `fmi2Fatal` and the
/// instance is unusable. Byte 7 (Fatal) is accepted as well and poisons the instance at
/// once. DeSerialize should check that the life-cycle state is consistent with the content
/// (a model exactly in InitializationMode's successors, never Fatal).
#[test]
fn finding_forged_state_makes_do_step_fatal() {
    let stats = reproduce(
        "00 04 02 00 04 04 00 01 00 01 \
         1a 00 02 \
         1d 00 01 0000 01 02 01 \
         1e 00 01 00 03 00 01 02 01 02 \
         1b 00 01 0100 \
         08 00 07 14 00",
    );
    // The forged state is rejected, so the instance stays Instantiated and the step is
    // refused as an illegal call.
    assert_eq!(
        (stats.deserialized, stats.steps, stats.refused_steps),
        (0, 0, 1)
    );
}

/// The reproducers above name their model by its index in `clutch_fmu::models::MODELS` (the
/// byte after the type): 00 the Cone, 01 the Dog. A model registered after them leaves these
/// bytes as they are.
#[test]
fn reproducers_pick_their_models() {
    use clutch_fmu::models::MODELS;
    let identifiers: Vec<&str> = MODELS.iter().map(|m| m.identifier()).collect();
    assert_eq!(
        identifiers[..2],
        ["Cone", "Dog"],
        "the models the reproducers were found on"
    );
}

/// The reproducers above do nothing harmful to `calls::run`, which steers around them.
#[test]
fn findings_are_avoided_by_run() {
    for hex in [
        "00 04 02 00 04 04 00 01 00 01 06 00 00 02 02 01 01 00 0000 01 0019 08 00 07 06 00",
        "00 04 02 00 04 04 00 01 00 01 06 00 00 02 02 01 01 00 1200 00 00 0f 0000000065cdcd41 \
         08 00 07 14 00",
        "00 04 02 00 04 04 00 01 00 01 1a 00 02 1d 00 01 0000 01 02 01 \
         1e 00 01 00 03 00 01 02 01 02 1b 00 01 0100 08 00 07 14 00",
        "00 04 02 01 04 04 00 01 00 01 06 00 00 02 02 01 03 01 0000 01 02 01 0600 01 01 \
         00 0400 01 c05d 13 00 01 01 05 0000 00 03 0f 00 02 00 01 01 01",
    ] {
        calls::run(&unhex(hex));
    }
}

/// Replays a byte string: `CALLS_HEX=<hex>` or `CALLS_FILE=<path>` (a fuzzer artifact, say),
/// with `calls::run`, or `calls::run_strict` when `CALLS_STRICT` is set; `CALLS_TRACE=1`
/// prints every call. `cargo test --test call_sequences replay -- --ignored --nocapture`.
#[test]
#[ignore = "a tool: replays CALLS_HEX or CALLS_FILE"]
fn replay() {
    let data = match (std::env::var("CALLS_HEX"), std::env::var("CALLS_FILE")) {
        (Ok(hex), _) => unhex(&hex),
        (_, Ok(path)) => std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}")),
        _ => panic!("set CALLS_HEX or CALLS_FILE"),
    };
    let stats = if std::env::var_os("CALLS_STRICT").is_some() {
        calls::run_strict(&data)
    } else {
        calls::run_with_stats(&data)
    };
    println!("{stats:?}");
}
