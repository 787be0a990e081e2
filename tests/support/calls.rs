//! A call-sequence interpreter over the exported FMI 2.0 functions, shared by the fuzz target
//! (`fuzz/fuzz_targets/calls.rs`, run by `scripts/fuzz`) and the deterministic property test
//! on stable (`tests/call_sequences.rs`).
//!
//! [`run`] decodes a byte string into a sequence of operations on up to three live instances
//! of any registered model and performs them through the `extern "C"` functions of
//! `clutch_fmu::fmi::api`, called in process. The caller's side stays sound whatever the
//! bytes: only live instance and FMU state handles (or NULL) are passed, every buffer really
//! has the length passed (NULL with a nonzero length is the one exception, on purpose), and
//! every string is NUL-terminated. What the FMU must uphold, checked after every call (a
//! violation panics, which the fuzzer reports as a crash):
//!
//! - no function returns `fmi2Fatal` (nothing an importer passes may provoke a panic inside
//!   the FMU) or `fmi2Pending` (steps are synchronous), and every status is an `fmi2Status`;
//! - `fmi2Instantiate` succeeds exactly when the name is a non-empty UTF-8 string, the type is
//!   co-simulation or model exchange, the GUID is one of the registered models'
//!   (`clutch_fmu::models::MODELS`) and the callback structure is given;
//! - a Model Exchange function succeeds only on a Model Exchange instance; on one, a run of
//!   explicit Euler steps (the host's loop: states, derivatives, time, states, indicators, an
//!   event at a sign change) goes through with every call succeeding while the states stay
//!   finite, once the instance is in Continuous-Time Mode;
//! - a successful `fmi2DoStep` had a finite `t` and a positive finite `H`; afterwards
//!   `fmi2GetRealStatus(fmi2LastSuccessfulTime)` is exactly `t + H`, and every output reads
//!   back with `fmi2OK`, the Real ones finite;
//! - an FMU state serializes into a buffer of the size `fmi2SerializedFMUstateSize` told, and
//!   the unmodified bytes deserialize in any instance of the same model;
//! - `fmi2GetVersion` is `"2.0"`, `fmi2GetTypesPlatform` `"default"`.
//!
//! # Encoding
//!
//! The input is read front to back; reads past its end give zero bytes, and the run ends when
//! the next operation would start past the end (or after [`MAX_OPERATIONS`]). Each operation
//! is one byte, `op % 48` indexing the table in [`Interpreter::operation`] (`fmi2DoStep` has
//! the largest share), followed by the bytes its arguments consume:
//!
//! - an instance: one byte, `b % 16 == 15` is NULL, else slot `b % 3` (the next live slot if
//!   that one is empty, NULL if none is live);
//! - `fmi2Instantiate`: the instance name (valid, NULL, empty, raw input bytes, printf
//!   directives), the type, the model (one byte, an index into `MODELS` modulo its length:
//!   with two models its lowest bit), the GUID (right, NULL, empty, one character changed or
//!   cut short, the next registered model's upper-cased), the resource location, the logger
//!   (NULL or fmi-sys's `callback_logger_handler`), the callback structure (rarely NULL),
//!   `visible` and `loggingOn`; the new instance goes to a free slot, or replaces one;
//! - a value reference: one selector byte (an unknown one, any one, or one of the base type
//!   of the call, mostly the last) and two bytes of index; array lengths one byte (`% 5`), and
//!   sometimes the array pointer NULL with that length;
//! - a Real value: a selector byte choosing NaN, +-inf, +-1e300, `f64::MAX`, subnormals,
//!   +-0, random bits (see [`Avoid::slow_values`]), or (mostly) the variable's start value
//!   times a factor or a small number; Integer values: the extremes, or within the declared
//!   range or enumeration items; Boolean values 0, 1 and other nonzero numbers;
//! - `fmi2DoStep`: the communication point is mostly the instance's time (asked with
//!   `fmi2GetRealStatus`), sometimes off by a little, within the tolerance, NaN or infinite;
//!   the step size mostly in (0, 0.05] s, sometimes 0.25 s or 1 s, zero, negative, NaN,
//!   infinite, subnormal, tiny or huge (see [`Avoid::huge_steps`]);
//! - FMU states: up to [`MAX_STATES`] live states and [`MAX_BUFFERS`] serialized buffers are
//!   kept; states are passed to any instance (of another model too), buffers are passed
//!   unmodified, with bytes overwritten, truncated, extended, or "forged" (payload bytes, the
//!   life-cycle state among them (see [`Avoid::forged_life_cycle`]), overwritten and the
//!   CRC-32 recomputed, so that the content checks are reached), or raw input bytes are
//!   passed as a state; an instance handle is sometimes passed as an FMU state and the other
//!   way round (live objects of the library, which tells them apart by a magic number);
//! - everything else (`fmi2SetDebugLogging` with valid, unknown, empty, NULL and non-UTF-8
//!   categories, the status functions with every status kind and NULL, the Model Exchange
//!   and derivative functions, `fmi2CancelStep`) with the same kinds of arguments.
//!
//! Macro operations run the initialization (reset, setup, enter, parameter changes, exit) or
//! a run of up to 16 steps at the right communication points, so that simulations get
//! somewhere. At the end every live FMU state and instance is freed. `CALLS_TRACE=1` in the
//! environment prints every operation and call.

#![allow(dead_code)]

use std::ffi::{CStr, CString};
use std::ptr;
use std::sync::OnceLock;

use clutch_fmu::fmi::api;
use clutch_fmu::models::{MODELS, Registered};
use clutch_fmu::variables::{BaseType, Causality, Kind, Value};
use fmi_sys::fmi2::logger::callback_logger_handler;
use fmi_sys::fmi2::*;

/// Instances alive at once.
pub const MAX_INSTANCES: usize = 3;
/// FMU states kept alive at once.
pub const MAX_STATES: usize = 6;
/// Serialized FMU states kept.
pub const MAX_BUFFERS: usize = 4;
/// Operations decoded from one input at most.
pub const MAX_OPERATIONS: usize = 400;
/// Simulated time of one run at most, in seconds (see [`Avoid::slow_values`]).
pub const MAX_SIMULATED: f64 = 5.0;

/// What one run did.
#[derive(Clone, Copy, Debug, Default)]
pub struct Stats {
    /// Operations decoded.
    pub operations: u64,
    /// FMI functions called.
    pub calls: u64,
    /// Successful `fmi2Instantiate` calls.
    pub instances: u64,
    /// Successful `fmi2ExitInitializationMode` calls.
    pub initialized: u64,
    /// Successful `fmi2DoStep` calls.
    pub steps: u64,
    /// `fmi2DoStep` calls that returned `fmi2Error` (refused, with a message).
    pub refused_steps: u64,
    /// Simulated time of the successful steps.
    pub simulated: f64,
    /// Successful `fmi2DeSerializeFMUstate` calls.
    pub deserialized: u64,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Stats) {
        self.operations += o.operations;
        self.calls += o.calls;
        self.instances += o.instances;
        self.initialized += o.initialized;
        self.steps += o.steps;
        self.refused_steps += o.refused_steps;
        self.simulated += o.simulated;
        self.deserialized += o.deserialized;
    }
}

/// The known findings (`// FINDING:` tests in `tests/call_sequences.rs`) that [`run`] steers
/// around, so that the fuzzer and the property test look for new ones; [`run_strict`]
/// provokes and checks them all. Once one is fixed in the FMU, its switch in [`KNOWN`] goes
/// to `false` (and its test loses `#[ignore]`).
#[derive(Clone, Copy, Debug)]
pub struct Avoid {
    /// Finding 1 (fixed: the work of a step is bounded, then it fails with a message, after
    /// about a second): a huge step (1e300 s) of a moving clutch never returned. Avoided, to
    /// keep the runs fast: huge
    /// steps (1e6 s and more) only go to instances with a stop time known to lie before the
    /// step's end (which must reject them), the others get 0.05 s.
    pub huge_steps: bool,
    /// Finding 2 (fixed as finding 1; still avoided for speed): accepted finite values made
    /// steps take very long: a large parameter
    /// (Cone's c_visc = 1e9) makes the model so stiff that a step never returns; with the Dog
    /// backlash model the cost of a step grows in proportion to the torque input (0.05 s of
    /// simulation cost 0.015 s at tau_R = 1e3 N.m, 0.11 s at 1e4, 0.9 s at 1e5 in the debug
    /// profile), and tau_R = 1e300 makes a step crawl for seconds before it fails. Avoided:
    /// Real values from random bit patterns with a magnitude between 1e3 and 1e30, and finite
    /// Real values for inputs, are folded into [-1e3, 1e3], and a run simulates at most
    /// [`MAX_SIMULATED`] (further steps are not made).
    pub slow_values: bool,
    /// Finding 3 (fixed: fmi2DeSerializeFMUstate checks the life-cycle state against the
    /// content): a forged serialized state (consistent checksum) whose life-cycle state did
    /// not match its content was accepted and the next `fmi2DoStep` panicked. Not avoided any
    /// more.
    pub forged_life_cycle: bool,
}

/// What [`run`] avoids.
pub const KNOWN: Avoid = Avoid {
    huge_steps: true,
    slow_values: true,
    forged_life_cycle: false,
};

/// What [`run_strict`] avoids: nothing.
pub const NOTHING: Avoid = Avoid {
    huge_steps: false,
    slow_values: false,
    forged_life_cycle: false,
};

/// Runs the call sequence encoded in `data`, panicking on a broken invariant; steers around
/// the [`KNOWN`] findings.
pub fn run(data: &[u8]) {
    run_with_stats(data);
}

/// [`run`], returning what it did.
pub fn run_with_stats(data: &[u8]) -> Stats {
    run_avoiding(data, KNOWN)
}

/// [`run`] with every argument passed and every invariant checked, the known findings
/// included.
pub fn run_strict(data: &[u8]) -> Stats {
    run_avoiding(data, NOTHING)
}

/// [`run`], steering around the findings in `avoid`.
pub fn run_avoiding(data: &[u8], avoid: Avoid) -> Stats {
    let mut it = Interpreter::new(data, avoid);
    while it.bytes.more() && it.stats.operations < MAX_OPERATIONS as u64 {
        it.stats.operations += 1;
        it.operation();
    }
    it.finish();
    it.stats
}

// ---------------------------------------------------------------------------------------------
// The models' variables

/// A model of the library: an index into [`MODELS`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Which(usize);

impl Which {
    /// The first registered model: the one assumed where no live instance tells.
    const FIRST: Which = Which(0);

    fn model(self) -> &'static dyn Registered {
        MODELS[self.0]
    }

    /// The model whose GUID is `guid`.
    fn with_guid(guid: &CStr) -> Option<Which> {
        MODELS
            .iter()
            .position(|m| m.guid().as_bytes() == guid.to_bytes())
            .map(Which)
    }
}

struct Var {
    vr: u32,
    base: BaseType,
    causality: Causality,
    start: Value,
    /// Declared range of an Integer, items of an Enumeration.
    range: Option<(i32, i32)>,
}

/// What the interpreter needs of a model: GUID and variable table.
struct Info {
    guid: CString,
    vars: Vec<Var>,
    /// Value references by base type: Real, Integer, Boolean.
    by_type: [Vec<u32>; 3],
    /// Outputs by base type.
    outputs: [Vec<u32>; 3],
    /// Parameters and inputs (what an initialization sets).
    settable: Vec<u32>,
    /// Integer and Boolean parameters: the configuration switches.
    switches: Vec<u32>,
}

fn type_index(base: BaseType) -> Option<usize> {
    match base {
        BaseType::Real => Some(0),
        BaseType::Integer => Some(1),
        BaseType::Boolean => Some(2),
        BaseType::String => None,
    }
}

impl Info {
    fn of(model: &dyn Registered) -> Info {
        let mut info = Info {
            guid: CString::new(model.guid()).expect("GUID without NUL"),
            vars: Vec::new(),
            by_type: Default::default(),
            outputs: Default::default(),
            settable: Vec::new(),
            switches: Vec::new(),
        };
        for sv in model.variables() {
            let range = match sv.meta.kind {
                Kind::Integer { min, max } => Some((min.unwrap_or(-3), max.unwrap_or(3))),
                Kind::Enumeration(e) => Some((1, i32::try_from(e.items.len()).expect("items"))),
                _ => None,
            };
            let base = sv.meta.kind.base_type();
            let var = Var {
                vr: sv.value_reference,
                base,
                causality: sv.meta.causality,
                start: sv.start,
                range,
            };
            if let Some(i) = type_index(base) {
                info.by_type[i].push(var.vr);
                if var.causality == Causality::Output {
                    info.outputs[i].push(var.vr);
                }
            }
            if matches!(var.causality, Causality::Parameter | Causality::Input) {
                info.settable.push(var.vr);
            }
            if var.causality == Causality::Parameter && base != BaseType::Real {
                info.switches.push(var.vr);
            }
            info.vars.push(var);
        }
        info
    }

    fn len(&self) -> u32 {
        u32::try_from(self.vars.len()).expect("fewer than 2^32 variables")
    }
}

fn info(which: Which) -> &'static Info {
    static INFOS: OnceLock<Vec<Info>> = OnceLock::new();
    &INFOS.get_or_init(|| MODELS.iter().map(|&m| Info::of(m)).collect())[which.0]
}

// ---------------------------------------------------------------------------------------------
// Reading the input

struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
    /// See [`Avoid::slow_values`].
    avoid_slow: bool,
}

impl Bytes<'_> {
    fn more(&self) -> bool {
        self.pos < self.data.len()
    }

    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos = self.pos.saturating_add(1);
        b
    }

    fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }

    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }

    fn u64(&mut self) -> u64 {
        u64::from(self.u32()) | (u64::from(self.u32()) << 32)
    }

    /// A number in `0..n` (`n` at most 256) from one byte.
    fn below(&mut self, n: usize) -> usize {
        usize::from(self.u8()) % n.max(1)
    }

    /// An index into a list of `n` elements from two bytes.
    fn index(&mut self, n: usize) -> usize {
        usize::from(self.u16()) % n.max(1)
    }

    fn bit(&mut self) -> bool {
        self.u8() & 1 != 0
    }

    /// Up to `max` bytes of the input (fewer at its end).
    fn take(&mut self, max: usize) -> Vec<u8> {
        let n = self.below(max + 1);
        let start = self.pos.min(self.data.len());
        let end = (start + n).min(self.data.len());
        self.pos = self.pos.saturating_add(n);
        self.data[start..end].to_vec()
    }
}

/// NaN, infinities, extremes, subnormals, signed zeros and random bit patterns.
fn special_real(b: &mut Bytes) -> f64 {
    match b.u8() % 16 {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::NEG_INFINITY,
        3 => 1e300,
        4 => -1e300,
        5 => f64::MAX,
        6 => f64::MIN_POSITIVE,
        7 => f64::from_bits(1),
        8 => -f64::from_bits(1),
        9 => -0.0,
        10 => 0.0,
        11 => -1.0,
        12 => 1e-300,
        13 => 1e30,
        14 => -f64::from_bits(0x000f_ffff_ffff_ffff),
        _ => {
            let x = f64::from_bits(b.u64());
            if b.avoid_slow && x.is_finite() && !extreme(x) && x.abs() > 1e3 {
                x % 1e3 // see `Avoid::slow_values`
            } else {
                x
            }
        }
    }
}

fn small_real(b: &mut Bytes) -> f64 {
    f64::from(b.u16() as i16) / 64.0
}

/// A value for the Real variable `var`: mostly near its start value.
fn real_value(b: &mut Bytes, var: Option<&Var>) -> f64 {
    const FACTORS: [f64; 8] = [0.5, 0.9, 1.1, 2.0, 10.0, 0.1, -1.0, 1.5];
    let start = match var.map(|v| v.start) {
        Some(Value::Real(x)) => x,
        _ => 0.0,
    };
    let x = match b.u8() % 16 {
        0..=3 => special_real(b),
        4 => start,
        5..=11 if start != 0.0 => start * FACTORS[b.below(FACTORS.len())],
        _ => small_real(b),
    };
    let input = var.is_some_and(|v| v.causality == Causality::Input);
    if b.avoid_slow && input && x.is_finite() && x.abs() > 1e3 {
        x % 1e3 // see `Avoid::slow_values`
    } else {
        x
    }
}

/// A value for the Integer (or Enumeration) variable `var`: mostly within its range.
fn integer_value(b: &mut Bytes, var: Option<&Var>) -> i32 {
    let (lo, hi) = var.and_then(|v| v.range).unwrap_or((-3, 3));
    match b.u8() % 10 {
        0 => i32::MIN,
        1 => i32::MAX,
        2 => -1,
        3 => 0,
        4 => hi.saturating_add(1),
        _ => {
            let span = i64::from(hi) - i64::from(lo) + 1;
            let k = i64::from(b.u8()) % span.max(1);
            i32::try_from(i64::from(lo) + k).unwrap_or(lo)
        }
    }
}

fn boolean_value(b: &mut Bytes) -> fmi2Boolean {
    match b.u8() % 8 {
        0 => -1,
        1 => 2,
        2 => b.u32() as i32,
        3..=5 => 1,
        _ => 0,
    }
}

/// Step sizes from this one up are huge (see [`Avoid::huge_steps`]).
const HUGE_STEP: f64 = 1e6;

/// Magnitude at least 1e30, or nonzero and at most 1e-30.
fn extreme(x: f64) -> bool {
    x.is_finite() && (x.abs() >= 1e30 || (x != 0.0 && x.abs() <= 1e-30))
}

/// A communication step size: mostly in (0, 0.05] s.
#[allow(clippy::disallowed_methods)] // a scaling of random bits; .clippy.toml is for the library
fn step_size(b: &mut Bytes) -> f64 {
    match b.u8() % 40 {
        0 => 0.0,
        1 => -0.0,
        2 => -1e-3,
        3 => f64::NAN,
        4 => f64::INFINITY,
        5 => f64::NEG_INFINITY,
        6 => 1e300,
        7 => f64::from_bits(1),
        8 => 1e-300,
        9 => 1e-12,
        10 => 1e-9,
        11 => {
            // Random bits, kept cheap: a positive one above 0.05 s is scaled down.
            let x = f64::from_bits(b.u64());
            if x.is_finite() && x > 0.05 {
                0.05 / x.log2().abs().max(1.0)
            } else {
                x
            }
        }
        12 => HUGE_STEP,
        13 => 1.0,
        14 => 0.25,
        15..=19 => 1e-3,
        20..=23 => 0.01,
        _ => 0.05 * (f64::from(b.u8()) + 1.0) / 256.0,
    }
}

/// A communication point: mostly the instance's time `now`.
fn communication_point(b: &mut Bytes, now: f64) -> f64 {
    match b.u8() % 24 {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => now + 1e-3,
        3 => now - 1e-6,
        4 => now * (1.0 + 1e-13) + 1e-13,
        5 => -now - 1.0,
        6 => f64::from_bits(b.u64()),
        _ => now,
    }
}

// ---------------------------------------------------------------------------------------------
// The interpreter

struct Live {
    c: fmi2Component,
    which: Which,
    /// Made for Model Exchange.
    exchange: bool,
    /// The stop time as set by `fmi2SetupExperiment` (`Some(None)`: none), `None` when not
    /// known (after `fmi2SetFMUstate`).
    stop: Option<Option<f64>>,

    /// Kept alive as long as the instance, as FMI 2.0 requires.
    _callbacks: Box<fmi2CallbackFunctions>,
}

struct Buffer {
    bytes: Vec<fmi2Byte>,
    which: Which,
}

struct Interpreter<'a> {
    bytes: Bytes<'a>,
    live: [Option<Live>; MAX_INSTANCES],
    states: Vec<fmi2FMUstate>,
    buffers: Vec<Buffer>,
    stats: Stats,
    avoid: Avoid,
    trace: bool,
    /// Instances created so far (for unique names).
    created: u32,
}

const OK: fmi2Status = fmi2Status_fmi2OK;
const WARNING: fmi2Status = fmi2Status_fmi2Warning;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
const ERROR: fmi2Status = fmi2Status_fmi2Error;
const FATAL: fmi2Status = fmi2Status_fmi2Fatal;
const PENDING: fmi2Status = fmi2Status_fmi2Pending;

const CATEGORIES: [&CStr; 4] = [
    c"logEvents",
    c"logStatusWarning",
    c"logStatusError",
    c"logAll",
];

fn succeeded(s: fmi2Status) -> bool {
    s == OK || s == WARNING
}

/// Pointer to the elements of `v`, or NULL when asked (the length passed stays nonzero).
fn ptr_or_null<T>(v: &[T], null: bool) -> *const T {
    if null { ptr::null() } else { v.as_ptr() }
}

fn mut_ptr_or_null<T>(v: &mut [T], null: bool) -> *mut T {
    if null {
        ptr::null_mut()
    } else {
        v.as_mut_ptr()
    }
}

/// CRC-32 (IEEE), as the serialized FMU state uses, to forge consistent buffers.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

impl<'a> Interpreter<'a> {
    fn new(data: &'a [u8], avoid: Avoid) -> Interpreter<'a> {
        Interpreter {
            bytes: Bytes {
                data,
                pos: 0,
                avoid_slow: avoid.slow_values,
            },
            live: [None, None, None],
            states: Vec::new(),
            buffers: Vec::new(),
            stats: Stats::default(),
            avoid,
            trace: {
                static TRACE: OnceLock<bool> = OnceLock::new();
                *TRACE.get_or_init(|| std::env::var_os("CALLS_TRACE").is_some())
            },
            created: 0,
        }
    }

    /// Counts a call and checks the status it returned.
    fn check(&mut self, function: &str, s: fmi2Status) -> fmi2Status {
        self.stats.calls += 1;
        self.note(|| format!("  {function} -> {s}"));
        assert!(
            s != FATAL,
            "{function} returned fmi2Fatal (operation {})",
            self.stats.operations
        );
        assert!(
            s != PENDING,
            "{function} returned fmi2Pending, but steps are synchronous (operation {})",
            self.stats.operations
        );
        assert!(
            matches!(s, OK | WARNING | DISCARD | ERROR),
            "{function} returned {s}, which is not an fmi2Status (operation {})",
            self.stats.operations
        );
        s
    }

    /// Prints `what` when tracing (`CALLS_TRACE` set in the environment).
    fn note(&self, what: impl FnOnce() -> String) {
        if self.trace {
            eprintln!("{}", what());
        }
    }

    /// An instance argument: a live one or NULL, with its slot.
    fn pick(&mut self) -> (fmi2Component, Option<usize>) {
        let b = self.bytes.u8();
        if b % 16 == 15 {
            return (ptr::null_mut(), None);
        }
        let first = usize::from(b) % MAX_INSTANCES;
        for k in 0..MAX_INSTANCES {
            let i = (first + k) % MAX_INSTANCES;
            if let Some(l) = &self.live[i] {
                return (l.c, Some(i));
            }
        }
        (ptr::null_mut(), None)
    }

    fn which(&self, slot: Option<usize>) -> Option<Which> {
        slot.and_then(|i| self.live[i].as_ref()).map(|l| l.which)
    }

    fn live_mut(&mut self, slot: Option<usize>) -> Option<&mut Live> {
        slot.and_then(|i| self.live[i].as_mut())
    }

    /// A value reference for a call on `base` values of model `which`.
    fn value_reference(&mut self, which: Option<Which>, base: BaseType) -> u32 {
        let m = info(which.unwrap_or(Which::FIRST));
        let sel = self.bytes.u8() % 16;
        let k = self.bytes.u16();
        match (sel, type_index(base)) {
            (0, _) => m.len() + u32::from(k % 4),
            (1, _) => u32::MAX - u32::from(k % 2),
            (_, Some(t)) if sel > 4 && !m.by_type[t].is_empty() => {
                let list = &m.by_type[t];
                list[usize::from(k) % list.len()]
            }
            _ => u32::from(k) % m.len(),
        }
    }

    fn var(which: Option<Which>, vr: u32) -> Option<&'static Var> {
        info(which?).vars.get(usize::try_from(vr).ok()?)
    }

    /// An array length and whether to pass NULL instead of the array.
    fn length(&mut self) -> (usize, bool) {
        let n = self.bytes.below(5);
        let null = n > 0 && self.bytes.below(12) == 0;
        (n, null)
    }

    fn operation(&mut self) {
        let op = self.bytes.u8() % 48;
        self.note(|| {
            format!(
                "operation {} ({op}) at byte {}",
                self.stats.operations,
                self.bytes.pos - 1
            )
        });
        match op {
            0 | 1 => self.instantiate(),
            2 => self.free_instance(),
            3 => self.setup_experiment(),
            4 => self.simple("fmi2EnterInitializationMode"),
            5 => self.simple("fmi2ExitInitializationMode"),
            6 | 7 | 40 | 41 => self.initialize(),
            8..=14 | 42 | 43 => self.do_step(),
            15 | 16 | 44..=47 => self.run_steps(),
            17 => self.simple("fmi2Terminate"),
            18 => self.simple("fmi2Reset"),
            19 | 20 => self.set_real(),
            21 => self.set_integer(),
            22 => self.set_boolean(),
            23 => self.set_string(),
            24 | 25 => self.get(),
            26 => self.get_state(),
            27 => self.set_state(),
            28 => self.free_state(),
            29 => self.serialize(),
            30 | 31 => self.deserialize(),
            32 => self.set_debug_logging(),
            33 => self.status(),
            34 => self.simple("fmi2CancelStep"),
            35 => self.model_exchange(),
            36 => self.derivatives(),
            37 => self.inquiry(),
            38 => self.wrong_handle_kind(),
            39 => self.read_everything(),
            _ => unreachable!(),
        }
    }

    // -- creation and destruction -------------------------------------------------------------

    fn instantiate(&mut self) {
        let slot = match self.live.iter().position(Option::is_none) {
            Some(i) => i,
            None => {
                let i = self.bytes.below(MAX_INSTANCES);
                self.free_slot(i);
                i
            }
        };
        self.created += 1;
        let (name, name_valid): (Option<CString>, bool) = match self.bytes.u8() % 10 {
            0 => (None, false),
            1 => (Some(CString::default()), false),
            2 => {
                let mut raw = self.bytes.take(8);
                raw.retain(|&c| c != 0);
                let valid = !raw.is_empty() && std::str::from_utf8(&raw).is_ok();
                (Some(CString::new(raw).expect("no NUL")), valid)
            }
            3 => (Some(c"%s%n%d %%".to_owned()), true),
            _ => (
                Some(CString::new(format!("fuzz-{}", self.created)).expect("no NUL")),
                true,
            ),
        };
        let fmu_type = match self.bytes.u8() % 16 {
            0 | 12..=15 => fmi2Type_fmi2ModelExchange,
            1 => self.bytes.u32(),
            _ => fmi2Type_fmi2CoSimulation,
        };
        let which = Which(self.bytes.below(MODELS.len()));
        let exchange = fmu_type == fmi2Type_fmi2ModelExchange;
        let type_valid = fmu_type == fmi2Type_fmi2CoSimulation || exchange;
        let (guid, guid_valid): (Option<CString>, bool) = match self.bytes.u8() % 16 {
            0 => (None, false),
            1 => (Some(CString::default()), false),
            2 => {
                // The model's GUID with one character changed or cut short.
                let mut g = info(which).guid.as_bytes().to_vec();
                let i = self.bytes.index(g.len());
                if self.bytes.bit() {
                    g.truncate(i);
                } else {
                    g[i] = if g[i] == b'0' { b'1' } else { b'0' };
                }
                (Some(CString::new(g).expect("no NUL")), false)
            }
            3 => {
                // The next registered model's (with one model, its own).
                let other = info(Which((which.0 + 1) % MODELS.len()));
                let upper = other.guid.to_str().expect("ASCII").to_uppercase();
                let valid = upper == other.guid.to_str().expect("ASCII");
                (Some(CString::new(upper).expect("no NUL")), valid)
            }
            _ => (Some(info(which).guid.clone()), true),
        };
        let which = guid
            .as_deref()
            .and_then(Which::with_guid)
            .unwrap_or(Which::FIRST);
        let resources: Option<&CStr> = match self.bytes.u8() % 5 {
            0 => None,
            1 => Some(c"file:///tmp/clutch%20fmu/resources/"),
            2 => Some(c"file:/tmp/resources"),
            3 => Some(c"not a URI"),
            _ => Some(c"file:///tmp/resources"),
        };
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: if self.bytes.below(3) == 0 {
                None
            } else {
                Some(callback_logger_handler)
            },
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: ptr::null_mut(),
        });
        let no_callbacks = self.bytes.below(16) == 0;
        let visible = fmi2Boolean::from(self.bytes.bit());
        let logging_on = fmi2Boolean::from(self.bytes.below(4) == 0);
        let functions: *const fmi2CallbackFunctions = if no_callbacks {
            ptr::null()
        } else {
            &*callbacks
        };
        // SAFETY: every string is NULL or NUL-terminated and lives across the call; the
        // callback structure is NULL or lives as long as the instance (kept in `Live`).
        let c = unsafe {
            api::fmi2Instantiate(
                name.as_deref().map_or(ptr::null(), CStr::as_ptr),
                fmu_type,
                guid.as_deref().map_or(ptr::null(), CStr::as_ptr),
                resources.map_or(ptr::null(), CStr::as_ptr),
                functions,
                visible,
                logging_on,
            )
        };
        self.stats.calls += 1;
        let valid = name_valid && type_valid && guid_valid && !no_callbacks;
        assert_eq!(
            !c.is_null(),
            valid,
            "fmi2Instantiate(name {name:?}, type {fmu_type}, GUID {guid:?}, callbacks {}) \
             returned {c:?}",
            if no_callbacks { "NULL" } else { "given" }
        );
        if !c.is_null() {
            self.stats.instances += 1;
            self.live[slot] = Some(Live {
                c,
                which,
                exchange,
                stop: Some(None),
                _callbacks: callbacks,
            });
        }
    }

    fn free_slot(&mut self, i: usize) {
        if let Some(l) = self.live[i].take() {
            // SAFETY: a live instance, forgotten here.
            unsafe { api::fmi2FreeInstance(l.c) };
            self.stats.calls += 1;
        }
    }

    fn free_instance(&mut self) {
        let (c, slot) = self.pick();
        match slot {
            Some(i) => self.free_slot(i),
            None => {
                // SAFETY: NULL is accepted.
                unsafe { api::fmi2FreeInstance(c) };
                self.stats.calls += 1;
            }
        }
    }

    // -- life cycle ---------------------------------------------------------------------------

    /// The functions that take only the instance.
    fn simple(&mut self, function: &str) {
        let (c, slot) = self.pick();
        let f: unsafe extern "C" fn(fmi2Component) -> fmi2Status = match function {
            "fmi2EnterInitializationMode" => api::fmi2EnterInitializationMode,
            "fmi2ExitInitializationMode" => api::fmi2ExitInitializationMode,
            "fmi2Terminate" => api::fmi2Terminate,
            "fmi2Reset" => api::fmi2Reset,
            "fmi2CancelStep" => api::fmi2CancelStep,
            other => unreachable!("{other}"),
        };
        // SAFETY: a live instance or NULL.
        let s = unsafe { f(c) };
        if self.check(function, s) == OK && function == "fmi2Reset" {
            self.was_reset(slot);
        }
    }

    fn reset(&mut self, c: fmi2Component, slot: Option<usize>) {
        // SAFETY: a live instance or NULL.
        let s = unsafe { api::fmi2Reset(c) };
        if self.check("fmi2Reset", s) == OK {
            self.was_reset(slot);
        }
    }

    fn was_reset(&mut self, slot: Option<usize>) {
        if let Some(l) = self.live_mut(slot) {
            l.stop = Some(None);
        }
    }

    fn tolerance(&mut self) -> (fmi2Boolean, f64) {
        match self.bytes.u8() % 8 {
            0 => (1, special_real(&mut self.bytes)),
            1 => (1, 1e-4),
            2 => (1, 1e-9),
            3 => (1, 10f64.powi(-i32::from(self.bytes.u8() % 16))),
            _ => (0, 0.0),
        }
    }

    fn setup_experiment(&mut self) {
        let (c, slot) = self.pick();
        let (tol_defined, tol) = self.tolerance();
        let start = match self.bytes.u8() % 8 {
            0 => special_real(&mut self.bytes),
            1 => small_real(&mut self.bytes),
            2 => 1e6,
            _ => 0.0,
        };
        let (stop_defined, stop) = match self.bytes.u8() % 4 {
            0 => (1, special_real(&mut self.bytes)),
            1 => (1, start + f64::from(self.bytes.u8()) / 64.0),
            _ => (0, 0.0),
        };
        self.experiment(c, slot, (tol_defined, tol), start, (stop_defined, stop));
    }

    /// `fmi2SetupExperiment`, tracking the stop time.
    fn experiment(
        &mut self,
        c: fmi2Component,
        slot: Option<usize>,
        (tol_defined, tol): (fmi2Boolean, f64),
        start: f64,
        (stop_defined, stop): (fmi2Boolean, f64),
    ) {
        self.note(|| {
            format!(
                "fmi2SetupExperiment({c:?}, tolerance {tol_defined} {tol:e}, start {start:e}, \
                 stop {stop_defined} {stop:e})"
            )
        });
        // SAFETY: a live instance or NULL.
        let s = unsafe { api::fmi2SetupExperiment(c, tol_defined, tol, start, stop_defined, stop) };
        if succeeded(self.check("fmi2SetupExperiment", s))
            && let Some(l) = self.live_mut(slot)
        {
            l.stop = Some((stop_defined != 0).then_some(stop));
        }
    }

    /// Setup, enter, a few parameter and input changes, exit: the way to a simulation.
    fn initialize(&mut self) {
        let (c, slot) = self.pick();
        let which = self.which(slot);
        if self.bytes.bit() {
            self.reset(c, slot);
        }
        let (tol_defined, tol) = match self.bytes.u8() % 4 {
            0 => (1, 1e-4),
            1 => (1, 1e-8),
            _ => (0, 0.0),
        };
        let start = match self.bytes.u8() % 8 {
            0 => 1.25,
            1 => -2.0,
            _ => 0.0,
        };
        let (stop_defined, stop) = if self.bytes.below(4) == 0 {
            (1, start + 0.05 + f64::from(self.bytes.u8()) / 256.0)
        } else {
            (0, 0.0)
        };
        self.experiment(c, slot, (tol_defined, tol), start, (stop_defined, stop));
        // SAFETY: a live instance or NULL.
        let s = unsafe { api::fmi2EnterInitializationMode(c) };
        self.check("fmi2EnterInitializationMode", s);
        let m = info(which.unwrap_or(Which::FIRST));
        for _ in 0..self.bytes.below(6) {
            let vr = if self.bytes.bit() && !m.switches.is_empty() {
                m.switches[self.bytes.index(m.switches.len())]
            } else {
                m.settable[self.bytes.index(m.settable.len())]
            };
            self.set_one(c, slot, vr);
        }
        // SAFETY: a live instance or NULL.
        let s = unsafe { api::fmi2ExitInitializationMode(c) };
        if succeeded(self.check("fmi2ExitInitializationMode", s)) {
            self.stats.initialized += 1;
        }
    }

    /// Sets one variable, mostly to a plausible value (near its start value, within its
    /// range), else to any value of its type.
    fn set_one(&mut self, c: fmi2Component, slot: Option<usize>, vr: u32) {
        let which = self.which(slot);
        let var = Self::var(which, vr);
        let base = var.map_or(BaseType::Real, |v| v.base);
        let s = match base {
            BaseType::Real => {
                let x = if self.bytes.below(8) != 0 {
                    match var.map(|v| v.start) {
                        Some(Value::Real(s)) if s != 0.0 => {
                            s * [0.9, 1.0, 1.1, 1.25, 0.8, 2.0, 0.5, -1.0][self.bytes.below(8)]
                        }
                        _ => small_real(&mut self.bytes),
                    }
                } else {
                    real_value(&mut self.bytes, var)
                };
                self.note(|| {
                    format!(
                        "fmi2SetReal({c:?}, {vr} {}, {x:e})",
                        Self::name(which.unwrap_or(Which::FIRST), vr)
                    )
                });
                // SAFETY: one-element arrays.
                unsafe { api::fmi2SetReal(c, &vr, 1, &x) }
            }
            BaseType::Integer => {
                let x = match var.and_then(|v| v.range) {
                    Some((lo, hi)) if self.bytes.below(8) != 0 => {
                        let span = i64::from(hi) - i64::from(lo) + 1;
                        let k = i64::from(self.bytes.u8()) % span.max(1);
                        i32::try_from(i64::from(lo) + k).unwrap_or(lo)
                    }
                    _ => integer_value(&mut self.bytes, var),
                };
                self.note(|| {
                    format!(
                        "fmi2SetInteger({c:?}, {vr} {}, {x})",
                        Self::name(which.unwrap_or(Which::FIRST), vr)
                    )
                });
                // SAFETY: one-element arrays.
                unsafe { api::fmi2SetInteger(c, &vr, 1, &x) }
            }
            BaseType::Boolean | BaseType::String => {
                let x = boolean_value(&mut self.bytes);
                self.note(|| {
                    format!(
                        "fmi2SetBoolean({c:?}, {vr} {}, {x})",
                        Self::name(which.unwrap_or(Which::FIRST), vr)
                    )
                });
                // SAFETY: one-element arrays.
                unsafe { api::fmi2SetBoolean(c, &vr, 1, &x) }
            }
        };
        self.check("fmi2Set*", s);
    }

    // -- stepping -----------------------------------------------------------------------------

    /// The instance's last successful time, if it can tell it now.
    fn time_of(&mut self, c: fmi2Component) -> Option<f64> {
        let mut t = f64::NAN;
        // SAFETY: a live instance or NULL, a writable f64.
        let s = unsafe { api::fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) };
        if self.check("fmi2GetRealStatus", s) == OK {
            assert!(
                t.is_finite(),
                "fmi2GetRealStatus(fmi2LastSuccessfulTime) = {t}"
            );
            Some(t)
        } else {
            None
        }
    }

    fn do_step(&mut self) {
        let (c, slot) = self.pick();
        let now = self.time_of(c).unwrap_or(0.0);
        let t = communication_point(&mut self.bytes, now);
        let mut h = step_size(&mut self.bytes);
        let no_prior = fmi2Boolean::from(self.bytes.bit());
        let mut past_stop = None;
        if h.is_finite() && h >= HUGE_STEP && self.avoid.huge_steps {
            // A step that may never end, unless it must be rejected.
            match slot
                .and_then(|i| self.live[i].as_ref())
                .and_then(|l| l.stop)
            {
                Some(Some(stop)) if stop.abs() < 0.1 * HUGE_STEP && t.abs() < 0.1 * HUGE_STEP => {
                    past_stop = Some(stop);
                }
                _ => h = 0.05,
            }
        }
        let ok = self.step(c, slot, t, h, no_prior);
        if let Some(stop) = past_stop {
            assert!(
                !ok,
                "fmi2DoStep(t = {t:e}, H = {h:e}) past stopTime = {stop:e} succeeded"
            );
        }
    }

    /// `fmi2DoStep` and the checks after it; whether it succeeded.
    fn step(
        &mut self,
        c: fmi2Component,
        slot: Option<usize>,
        t: f64,
        h: f64,
        no_prior: fmi2Boolean,
    ) -> bool {
        if self.avoid.slow_values && h < HUGE_STEP && self.stats.simulated + h > MAX_SIMULATED {
            return false; // see `Avoid::slow_values`
        }
        self.note(|| format!("fmi2DoStep({c:?}, {t:e}, {h:e})"));
        // SAFETY: a live instance or NULL.
        let s = unsafe { api::fmi2DoStep(c, t, h, no_prior) };
        if !succeeded(self.check("fmi2DoStep", s)) {
            self.stats.refused_steps += u64::from(s == ERROR);
            return false;
        }
        let which = self.which(slot).expect("a successful step has an instance");
        assert!(
            t.is_finite() && h.is_finite() && h > 0.0,
            "fmi2DoStep(t = {t:e}, H = {h:e}) succeeded"
        );
        self.stats.steps += 1;
        self.stats.simulated += h;
        let after = self.time_of(c);
        assert_eq!(
            after.map(f64::to_bits),
            Some((t + h).to_bits()),
            "after fmi2DoStep(t = {t:e}, H = {h:e}) the instance's time is {after:?}, not t + H \
             = {:e}",
            t + h
        );
        let m = info(which);
        let mut reals = vec![f64::NAN; m.outputs[0].len()];
        // SAFETY: arrays of the length passed.
        let s =
            unsafe { api::fmi2GetReal(c, m.outputs[0].as_ptr(), reals.len(), reals.as_mut_ptr()) };
        assert_eq!(
            self.check("fmi2GetReal", s),
            OK,
            "reading the outputs after a step"
        );
        for (vr, x) in m.outputs[0].iter().zip(&reals) {
            assert!(
                x.is_finite(),
                "after fmi2DoStep(t = {t:e}, H = {h:e}) output {} (value reference {vr}) is {x}",
                Self::name(which, *vr)
            );
        }
        let mut ints = vec![0; m.outputs[1].len()];
        // SAFETY: arrays of the length passed.
        let s =
            unsafe { api::fmi2GetInteger(c, m.outputs[1].as_ptr(), ints.len(), ints.as_mut_ptr()) };
        assert_eq!(self.check("fmi2GetInteger", s), OK);
        let mut bools = vec![0; m.outputs[2].len()];
        // SAFETY: arrays of the length passed.
        let s = unsafe {
            api::fmi2GetBoolean(c, m.outputs[2].as_ptr(), bools.len(), bools.as_mut_ptr())
        };
        assert_eq!(self.check("fmi2GetBoolean", s), OK);
        true
    }

    fn name(which: Which, vr: u32) -> String {
        which.model().variable_name(vr).unwrap_or_default()
    }

    /// Up to 16 steps at the right communication points, with input changes between some (a
    /// Model Exchange instance: up to 16 steps of the host's loop, [`Self::exchange_steps`]).
    fn run_steps(&mut self) {
        let (c, slot) = self.pick();
        let which = self.which(slot);
        let n = 1 + self.bytes.below(16);
        let h = match self.bytes.u8() % 4 {
            0 => 0.05,
            1 => 0.01,
            _ => 1e-3,
        };
        if self.live_mut(slot).is_some_and(|l| l.exchange) {
            self.exchange_steps(c, slot, n, h);
            return;
        }
        for _ in 0..n {
            if self.bytes.below(4) == 0 {
                let m = info(which.unwrap_or(Which::FIRST));
                let vr = m.settable[self.bytes.index(m.settable.len())];
                self.set_one(c, slot, vr);
            }
            let Some(t) = self.time_of(c) else {
                return;
            };
            if !self.step(c, slot, t, h, 1) {
                return;
            }
        }
    }

    /// A host's Model Exchange loop: into Event Mode, the event update, into Continuous-Time
    /// Mode, then `n` explicit Euler steps of `h` (states, derivatives, time, states set,
    /// indicators), with an event update where an indicator changed its domain, and input
    /// changes between some. Nothing here may fail once the instance is in Continuous-Time
    /// Mode, but an evaluation with a non-finite input (refused with a message) and an event
    /// update that fails (a table with extrapolation Error left), which end the loop.
    fn exchange_steps(&mut self, c: fmi2Component, slot: Option<usize>, n: usize, h: f64) {
        let which = self.which(slot).expect("a live instance");
        let e = which.model().exchange();
        let (nx, nz) = (e.states.len(), e.event_indicators);
        // SAFETY: a live instance.
        let s = unsafe { api::fmi2EnterEventMode(c) };
        if !succeeded(self.check("fmi2EnterEventMode", s)) || !self.event_update(c) {
            return; // not initialized, terminated, or the update failed
        }
        let (mut x, mut dx, mut back) = (vec![0.0; nx], vec![0.0; nx], vec![0.0; nx]);
        let (mut z, mut z_old) = (vec![0.0; nz], vec![0.0; nz]);
        // SAFETY: a live instance, arrays of the lengths passed.
        let s = unsafe { api::fmi2GetEventIndicators(c, z_old.as_mut_ptr(), nz) };
        if self.check("fmi2GetEventIndicators", s) != OK {
            return; // a non-finite input
        }
        let mut t = 0.0;
        for _ in 0..n {
            if self.bytes.below(4) == 0 {
                let m = info(which);
                let vr = m.settable[self.bytes.index(m.settable.len())];
                self.set_one(c, slot, vr);
            }
            // SAFETY: as above.
            let s = unsafe { api::fmi2GetContinuousStates(c, x.as_mut_ptr(), nx) };
            assert_eq!(
                self.check("fmi2GetContinuousStates", s),
                OK,
                "in Continuous-Time Mode"
            );
            // SAFETY: as above.
            let s = unsafe { api::fmi2GetDerivatives(c, dx.as_mut_ptr(), nx) };
            if self.check("fmi2GetDerivatives", s) != OK {
                return; // a non-finite input (or a parameter set just now that is refused)
            }
            for (x, dx) in x.iter_mut().zip(&dx) {
                *x += h * dx;
            }
            t += h;
            // SAFETY: a live instance.
            let s = unsafe { api::fmi2SetTime(c, t) };
            assert_eq!(self.check("fmi2SetTime", s), OK, "fmi2SetTime({t:e})");
            // SAFETY: as above.
            let s = unsafe { api::fmi2SetContinuousStates(c, x.as_ptr(), nx) };
            let finite = x.iter().all(|v| v.is_finite());
            let status = self.check("fmi2SetContinuousStates", s);
            assert_eq!(status == OK, finite, "fmi2SetContinuousStates({x:?})");
            if !finite {
                return;
            }
            back.fill(f64::NAN);
            // SAFETY: as above.
            let s = unsafe { api::fmi2GetContinuousStates(c, back.as_mut_ptr(), nx) };
            assert_eq!(self.check("fmi2GetContinuousStates", s), OK);
            assert_eq!(back, x, "the states read back as set");
            // SAFETY: as above.
            let s = unsafe { api::fmi2GetEventIndicators(c, z.as_mut_ptr(), nz) };
            if self.check("fmi2GetEventIndicators", s) != OK {
                return;
            }
            let event = z
                .iter()
                .zip(&z_old)
                .any(|(z, z0)| (*z > 0.0) != (*z0 > 0.0));
            if event {
                // SAFETY: a live instance.
                let s = unsafe { api::fmi2EnterEventMode(c) };
                assert_eq!(self.check("fmi2EnterEventMode", s), OK);
                if !self.event_update(c) {
                    return;
                }
                // SAFETY: as above.
                let s = unsafe { api::fmi2GetEventIndicators(c, z.as_mut_ptr(), nz) };
                assert_eq!(
                    self.check("fmi2GetEventIndicators", s),
                    OK,
                    "after an event"
                );
            }
            std::mem::swap(&mut z, &mut z_old);
        }
    }

    /// `fmi2NewDiscreteStates` in Event Mode, then into Continuous-Time Mode: whether it
    /// succeeded (a failed update, which leaves the instance in Error, is `false`).
    fn event_update(&mut self, c: fmi2Component) -> bool {
        let mut info = fmi2EventInfo::default();
        // SAFETY: a live instance, a writable structure.
        let s = unsafe { api::fmi2NewDiscreteStates(c, &mut info) };
        if !succeeded(self.check("fmi2NewDiscreteStates", s)) {
            return false;
        }
        assert_eq!(
            info.newDiscreteStatesNeeded, 0,
            "the event iteration runs to its end"
        );
        // SAFETY: a live instance.
        let s = unsafe { api::fmi2EnterContinuousTimeMode(c) };
        assert_eq!(self.check("fmi2EnterContinuousTimeMode", s), OK);
        true
    }

    // -- variables ----------------------------------------------------------------------------

    fn vrs(&mut self, which: Option<Which>, base: BaseType, n: usize) -> Vec<u32> {
        (0..n).map(|_| self.value_reference(which, base)).collect()
    }

    fn set_real(&mut self) {
        let (c, slot) = self.pick();
        let which = self.which(slot);
        let (n, null) = self.length();
        let vrs = self.vrs(which, BaseType::Real, n);
        let values: Vec<f64> = vrs
            .iter()
            .map(|&vr| real_value(&mut self.bytes, Self::var(which, vr)))
            .collect();
        self.note(|| format!("fmi2SetReal({c:?}, {vrs:?}, {values:?}, null {null})"));
        let null_vr = null && self.bytes.bit();
        // SAFETY: arrays of the length passed, or NULL.
        let s = unsafe {
            api::fmi2SetReal(
                c,
                ptr_or_null(&vrs, null_vr),
                n,
                ptr_or_null(&values, null && !null_vr),
            )
        };
        self.check("fmi2SetReal", s);
    }

    fn set_integer(&mut self) {
        let (c, slot) = self.pick();
        let which = self.which(slot);
        let (n, null) = self.length();
        let vrs = self.vrs(which, BaseType::Integer, n);
        let values: Vec<i32> = vrs
            .iter()
            .map(|&vr| integer_value(&mut self.bytes, Self::var(which, vr)))
            .collect();
        self.note(|| format!("fmi2SetInteger({c:?}, {vrs:?}, {values:?}, null {null})"));
        let null_vr = null && self.bytes.bit();
        // SAFETY: arrays of the length passed, or NULL.
        let s = unsafe {
            api::fmi2SetInteger(
                c,
                ptr_or_null(&vrs, null_vr),
                n,
                ptr_or_null(&values, null && !null_vr),
            )
        };
        self.check("fmi2SetInteger", s);
    }

    fn set_boolean(&mut self) {
        let (c, slot) = self.pick();
        let which = self.which(slot);
        let (n, null) = self.length();
        let vrs = self.vrs(which, BaseType::Boolean, n);
        let values: Vec<fmi2Boolean> = vrs.iter().map(|_| boolean_value(&mut self.bytes)).collect();
        self.note(|| format!("fmi2SetBoolean({c:?}, {vrs:?}, {values:?}, null {null})"));
        let null_vr = null && self.bytes.bit();
        // SAFETY: arrays of the length passed, or NULL.
        let s = unsafe {
            api::fmi2SetBoolean(
                c,
                ptr_or_null(&vrs, null_vr),
                n,
                ptr_or_null(&values, null && !null_vr),
            )
        };
        self.check("fmi2SetBoolean", s);
    }

    fn set_string(&mut self) {
        let (c, slot) = self.pick();
        let which = self.which(slot);
        let (n, null) = self.length();
        let vrs = self.vrs(which, BaseType::String, n);
        let values: Vec<fmi2String> = (0..n)
            .map(|_| {
                if self.bytes.bit() {
                    c"text".as_ptr()
                } else {
                    ptr::null()
                }
            })
            .collect();
        let null_vr = null && self.bytes.bit();
        // SAFETY: arrays of the length passed (of NULL or static strings), or NULL.
        let s = unsafe {
            api::fmi2SetString(
                c,
                ptr_or_null(&vrs, null_vr),
                n,
                ptr_or_null(&values, null && !null_vr),
            )
        };
        self.check("fmi2SetString", s);
    }

    fn get(&mut self) {
        let (c, slot) = self.pick();
        let which = self.which(slot);
        let base = [
            BaseType::Real,
            BaseType::Integer,
            BaseType::Boolean,
            BaseType::String,
        ][self.bytes.below(4)];
        let (n, null) = self.length();
        let vrs = self.vrs(which, base, n);
        let null_vr = null && self.bytes.bit();
        let null_out = null && !null_vr;
        let vr_ptr = ptr_or_null(&vrs, null_vr);
        let s = match base {
            BaseType::Real => {
                let mut out = vec![0.0; n];
                // SAFETY: arrays of the length passed, or NULL.
                unsafe { api::fmi2GetReal(c, vr_ptr, n, mut_ptr_or_null(&mut out, null_out)) }
            }
            BaseType::Integer => {
                let mut out = vec![0; n];
                // SAFETY: arrays of the length passed, or NULL.
                unsafe { api::fmi2GetInteger(c, vr_ptr, n, mut_ptr_or_null(&mut out, null_out)) }
            }
            BaseType::Boolean => {
                let mut out = vec![0; n];
                // SAFETY: arrays of the length passed, or NULL.
                unsafe { api::fmi2GetBoolean(c, vr_ptr, n, mut_ptr_or_null(&mut out, null_out)) }
            }
            BaseType::String => {
                let mut out: Vec<fmi2String> = vec![ptr::null(); n];
                // SAFETY: arrays of the length passed, or NULL.
                unsafe { api::fmi2GetString(c, vr_ptr, n, mut_ptr_or_null(&mut out, null_out)) }
            }
        };
        self.check("fmi2Get*", s);
    }

    /// Every variable of every type, in one call per type (reading in any state).
    fn read_everything(&mut self) {
        let (c, slot) = self.pick();
        let m = info(self.which(slot).unwrap_or(Which::FIRST));
        let mut reals = vec![0.0; m.by_type[0].len()];
        // SAFETY: arrays of the length passed.
        let s =
            unsafe { api::fmi2GetReal(c, m.by_type[0].as_ptr(), reals.len(), reals.as_mut_ptr()) };
        self.check("fmi2GetReal", s);
        let mut ints = vec![0; m.by_type[1].len()];
        // SAFETY: arrays of the length passed.
        let s =
            unsafe { api::fmi2GetInteger(c, m.by_type[1].as_ptr(), ints.len(), ints.as_mut_ptr()) };
        self.check("fmi2GetInteger", s);
        let mut bools = vec![0; m.by_type[2].len()];
        // SAFETY: arrays of the length passed.
        let s = unsafe {
            api::fmi2GetBoolean(c, m.by_type[2].as_ptr(), bools.len(), bools.as_mut_ptr())
        };
        self.check("fmi2GetBoolean", s);
    }

    // -- FMU state ----------------------------------------------------------------------------

    /// A live FMU state or NULL.
    fn some_state(&mut self) -> fmi2FMUstate {
        if self.states.is_empty() || self.bytes.below(8) == 0 {
            ptr::null_mut()
        } else {
            self.states[self.bytes.index(self.states.len())]
        }
    }

    fn get_state(&mut self) {
        let (c, _) = self.pick();
        let mode = self.bytes.u8() % 4;
        if mode == 0 {
            // SAFETY: NULL is checked.
            let s = unsafe { api::fmi2GetFMUstate(c, ptr::null_mut()) };
            self.check("fmi2GetFMUstate", s);
            return;
        }
        let reuse = (mode == 1 || self.states.len() >= MAX_STATES) && !self.states.is_empty();
        let mut state = if reuse {
            self.states[self.bytes.index(self.states.len())]
        } else {
            ptr::null_mut()
        };
        let before = state;
        // SAFETY: a live instance or NULL; `state` is NULL or a live state.
        let s = unsafe { api::fmi2GetFMUstate(c, &mut state) };
        let s = self.check("fmi2GetFMUstate", s);
        if before.is_null() {
            assert_eq!(
                s == OK,
                !state.is_null(),
                "fmi2GetFMUstate returned {s} and state {state:?}"
            );
            if !state.is_null() {
                self.states.push(state);
            }
        } else {
            assert_eq!(
                state, before,
                "fmi2GetFMUstate replaced a state it was to reuse"
            );
        }
    }

    fn set_state(&mut self) {
        let (c, slot) = self.pick();
        let state = self.some_state();
        // SAFETY: a live instance or NULL, a live state or NULL.
        let s = unsafe { api::fmi2SetFMUstate(c, state) };
        if self.check("fmi2SetFMUstate", s) == OK {
            self.live_mut(slot).expect("restored into an instance").stop = None;
        }
    }

    fn free_state(&mut self) {
        let (c, _) = self.pick();
        match self.bytes.u8() % 8 {
            0 => {
                // SAFETY: NULL is checked.
                let s = unsafe { api::fmi2FreeFMUstate(c, ptr::null_mut()) };
                self.check("fmi2FreeFMUstate", s);
            }
            1 => {
                let mut state: fmi2FMUstate = ptr::null_mut();
                // SAFETY: a pointer to NULL is accepted.
                let s = unsafe { api::fmi2FreeFMUstate(c, &mut state) };
                self.check("fmi2FreeFMUstate", s);
            }
            _ => {
                let mut state = self.some_state();
                let before = state;
                // SAFETY: a live instance or NULL, a live state or NULL.
                let s = unsafe { api::fmi2FreeFMUstate(c, &mut state) };
                let s = self.check("fmi2FreeFMUstate", s);
                if !before.is_null() {
                    assert_eq!(
                        s == OK,
                        state.is_null(),
                        "fmi2FreeFMUstate returned {s} and left {state:?}"
                    );
                    if state.is_null() {
                        self.states.retain(|&x| x != before);
                    }
                }
            }
        }
    }

    fn serialize(&mut self) {
        let (c, slot) = self.pick();
        let state = self.some_state();
        let mut size = 0usize;
        let null_size = self.bytes.below(10) == 0;
        let size_ptr: *mut usize = if null_size {
            ptr::null_mut()
        } else {
            &mut size
        };
        // SAFETY: a live instance or NULL, a live state or NULL, a writable usize or NULL.
        let s = unsafe { api::fmi2SerializedFMUstateSize(c, state, size_ptr) };
        let sized = self.check("fmi2SerializedFMUstateSize", s) == OK;
        if !sized {
            size = self.bytes.below(64);
        }
        let (len, exact) = match self.bytes.u8() % 8 {
            0 => (size.saturating_sub(1 + self.bytes.below(8)), false),
            1 => (size + 1 + self.bytes.below(8), false),
            _ => (size, true),
        };
        let null_buffer = len > 0 && self.bytes.below(12) == 0;
        let mut buffer: Vec<fmi2Byte> = vec![0; len];
        // SAFETY: a live instance or NULL, a live state or NULL, `len` writable bytes or NULL.
        let s = unsafe {
            api::fmi2SerializeFMUstate(c, state, mut_ptr_or_null(&mut buffer, null_buffer), len)
        };
        let s = self.check("fmi2SerializeFMUstate", s);
        if sized && exact && !null_buffer {
            assert_eq!(
                s, OK,
                "fmi2SerializeFMUstate into the {size} bytes fmi2SerializedFMUstateSize told"
            );
        }
        if s == OK && len >= size {
            buffer.truncate(size);
            let which = self.which(slot).expect("serialized through an instance");
            if self.buffers.len() >= MAX_BUFFERS {
                let i = self.bytes.below(self.buffers.len());
                self.buffers.remove(i);
            }
            self.buffers.push(Buffer {
                bytes: buffer,
                which,
            });
        }
    }

    /// Bytes to deserialize, and the model they are an unmodified state of.
    fn serialized_bytes(&mut self) -> (Vec<fmi2Byte>, Option<Which>) {
        let to_bytes = |raw: Vec<u8>| raw.into_iter().map(|b| b as fmi2Byte).collect();
        if self.buffers.is_empty() || self.bytes.below(8) == 0 {
            return (to_bytes(self.bytes.take(96)), None);
        }
        let i = self.bytes.below(self.buffers.len());
        let which = self.buffers[i].which;
        let mut bytes: Vec<u8> = self.buffers[i].bytes.iter().map(|&b| b as u8).collect();
        let len = bytes.len();
        match self.bytes.u8() % 8 {
            0 => {
                // Bytes overwritten.
                for _ in 0..1 + self.bytes.below(4) {
                    let at = self.bytes.index(len);
                    bytes[at] = self.bytes.u8();
                }
            }
            1 => bytes.truncate(self.bytes.index(len)),
            2 => bytes.extend(self.bytes.take(8)),
            3 | 4 => {
                // Forged: payload bytes overwritten, the checksum made consistent again. The
                // payload starts with the life-cycle state (one byte).
                let payload_start = (8 + 4 + 2 + info(which).guid.as_bytes().len() + 8).min(len);
                let payload = len.saturating_sub(4 + payload_start);
                let first = usize::from(self.avoid.forged_life_cycle);
                if payload > first {
                    let mut changes = 1 + self.bytes.below(3);
                    if !self.avoid.forged_life_cycle && self.bytes.bit() {
                        bytes[payload_start] = self.bytes.u8() % 8;
                        changes -= 1;
                    }
                    for _ in 0..changes {
                        let at = payload_start + first + self.bytes.index(payload - first);
                        bytes[at] = match self.bytes.u8() % 4 {
                            0 => bytes[at].wrapping_add(1),
                            1 => bytes[at].wrapping_sub(1),
                            _ => self.bytes.u8(),
                        };
                    }
                    let crc = crc32(&bytes[..len - 4]);
                    bytes[len - 4..].copy_from_slice(&crc.to_le_bytes());
                }
            }
            _ => return (to_bytes(bytes), Some(which)),
        }
        (to_bytes(bytes), None)
    }

    fn deserialize(&mut self) {
        let (c, slot) = self.pick();
        let (bytes, intact) = self.serialized_bytes();
        let null_bytes = !bytes.is_empty() && self.bytes.below(12) == 0;
        let target = self.bytes.u8() % 8;
        let mut state = if target == 1 {
            self.some_state()
        } else {
            ptr::null_mut()
        };
        let before = state;
        let state_ptr: *mut fmi2FMUstate = if target == 0 {
            ptr::null_mut()
        } else {
            &mut state
        };
        // SAFETY: a live instance or NULL, `bytes.len()` bytes or NULL, a pointer to NULL or to
        // a live state, or NULL.
        let s = unsafe {
            api::fmi2DeSerializeFMUstate(c, ptr_or_null(&bytes, null_bytes), bytes.len(), state_ptr)
        };
        let s = self.check("fmi2DeSerializeFMUstate", s);
        if before.is_null() {
            assert_eq!(
                s == OK,
                !state.is_null(),
                "fmi2DeSerializeFMUstate returned {s} and state {state:?}"
            );
            if !state.is_null() {
                self.states.push(state);
                if self.states.len() > MAX_STATES {
                    self.free_state_at(0);
                }
            }
        } else {
            assert_eq!(
                state, before,
                "fmi2DeSerializeFMUstate replaced the state it was given"
            );
        }
        if s == OK {
            self.stats.deserialized += 1;
        }
        if intact.is_some() && intact == self.which(slot) && target != 0 && !null_bytes {
            assert_eq!(
                s, OK,
                "fmi2DeSerializeFMUstate of an unmodified state of the same model"
            );
        }
    }

    /// Frees `self.states[i]` through any live instance.
    fn free_state_at(&mut self, i: usize) {
        let Some(c) = self.live.iter().flatten().map(|l| l.c).next() else {
            return;
        };
        let mut state = self.states[i];
        // SAFETY: a live instance and a live state.
        let s = unsafe { api::fmi2FreeFMUstate(c, &mut state) };
        assert_eq!(
            self.check("fmi2FreeFMUstate", s),
            OK,
            "freeing a live state"
        );
        assert!(state.is_null());
        self.states.remove(i);
    }

    // -- everything else ----------------------------------------------------------------------

    fn set_debug_logging(&mut self) {
        let (c, _) = self.pick();
        let on = fmi2Boolean::from(self.bytes.bit());
        let (n, null) = self.length();
        let invalid = c"\xff\xfe";
        let names: Vec<fmi2String> = (0..n)
            .map(|_| match self.bytes.u8() % 10 {
                0 => ptr::null(),
                1 => c"logNothing".as_ptr(),
                2 => c"".as_ptr(),
                3 => invalid.as_ptr(),
                _ => CATEGORIES[self.bytes.below(4)].as_ptr(),
            })
            .collect();
        // SAFETY: a live instance or NULL, `n` NULL or static strings, or NULL.
        let s = unsafe { api::fmi2SetDebugLogging(c, on, n, ptr_or_null(&names, null)) };
        self.check("fmi2SetDebugLogging", s);
    }

    fn status(&mut self) {
        let (c, _) = self.pick();
        let function = self.bytes.u8() % 5;
        let kind = match self.bytes.u8() % 8 {
            k @ 0..=3 => fmi2StatusKind::from(k),
            4 => fmi2StatusKind_fmi2LastSuccessfulTime,
            _ => self.bytes.u32(),
        };
        let null = self.bytes.below(8) == 0;
        let s = match function {
            0 => {
                let mut v: fmi2Status = OK;
                let p: *mut fmi2Status = if null { ptr::null_mut() } else { &mut v };
                // SAFETY: a live instance or NULL, a writable value or NULL.
                unsafe { api::fmi2GetStatus(c, kind, p) }
            }
            1 => {
                let mut v = f64::NAN;
                let p: *mut f64 = if null { ptr::null_mut() } else { &mut v };
                // SAFETY: a live instance or NULL, a writable value or NULL.
                let s = unsafe { api::fmi2GetRealStatus(c, kind, p) };
                if s == OK {
                    assert!(v.is_finite(), "fmi2GetRealStatus({kind}) = {v}");
                }
                s
            }
            2 => {
                let mut v = 0;
                let p: *mut fmi2Integer = if null { ptr::null_mut() } else { &mut v };
                // SAFETY: a live instance or NULL, a writable value or NULL.
                unsafe { api::fmi2GetIntegerStatus(c, kind, p) }
            }
            3 => {
                let mut v = 0;
                let p: *mut fmi2Boolean = if null { ptr::null_mut() } else { &mut v };
                // SAFETY: a live instance or NULL, a writable value or NULL.
                unsafe { api::fmi2GetBooleanStatus(c, kind, p) }
            }
            _ => {
                let mut v: fmi2String = ptr::null();
                let p: *mut fmi2String = if null { ptr::null_mut() } else { &mut v };
                // SAFETY: a live instance or NULL, a writable value or NULL.
                unsafe { api::fmi2GetStringStatus(c, kind, p) }
            }
        };
        self.check("fmi2Get*Status", s);
    }

    /// A Model Exchange function with any arguments: an error on a Co-Simulation instance (or
    /// NULL); on a Model Exchange instance only the invariants of every call.
    fn model_exchange(&mut self) {
        let (c, slot) = self.pick();
        let (n, null) = self.length();
        let mut reals = vec![0.0; n];
        let p = mut_ptr_or_null(&mut reals, null);
        let mut info = fmi2EventInfo {
            newDiscreteStatesNeeded: 0,
            terminateSimulation: 0,
            nominalsOfContinuousStatesChanged: 0,
            valuesOfContinuousStatesChanged: 0,
            nextEventTimeDefined: 0,
            nextEventTime: 0.0,
        };
        let (mut enter, mut terminate) = (0, 0);
        let time = special_real(&mut self.bytes);
        let function = self.bytes.u8() % 10;
        // SAFETY: in every arm, a live instance or NULL, arrays of the length passed or NULL,
        // writable scalars.
        let s = unsafe {
            match function {
                0 => api::fmi2EnterEventMode(c),
                1 => api::fmi2NewDiscreteStates(c, &mut info),
                2 => api::fmi2EnterContinuousTimeMode(c),
                3 => api::fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut terminate),
                4 => api::fmi2SetTime(c, time),
                5 => api::fmi2SetContinuousStates(c, p, n),
                6 => api::fmi2GetDerivatives(c, p, n),
                7 => api::fmi2GetEventIndicators(c, p, n),
                8 => api::fmi2GetContinuousStates(c, p, n),
                _ => api::fmi2GetNominalsOfContinuousStates(c, p, n),
            }
        };
        let status = self.check("Model Exchange function", s);
        if !self.live_mut(slot).is_some_and(|l| l.exchange) {
            assert_eq!(
                status, ERROR,
                "a Model Exchange function of a Co-Simulation instance"
            );
        }
    }

    /// Directional and input/output derivatives: not provided, always an error.
    fn derivatives(&mut self) {
        let (c, slot) = self.pick();
        let which = self.which(slot);
        let (n, null) = self.length();
        let vrs = self.vrs(which, BaseType::Real, n);
        let orders: Vec<fmi2Integer> = (0..n)
            .map(|_| integer_value(&mut self.bytes, None))
            .collect();
        let known = vec![1.0; n];
        let mut unknown = vec![0.0; n];
        let vr_ptr = ptr_or_null(&vrs, null);
        let function = self.bytes.u8() % 3;
        // SAFETY: in every arm, a live instance or NULL, arrays of the length passed or NULL.
        let s = unsafe {
            match function {
                0 => api::fmi2GetDirectionalDerivative(
                    c,
                    vr_ptr,
                    n,
                    vr_ptr,
                    n,
                    known.as_ptr(),
                    unknown.as_mut_ptr(),
                ),
                1 => {
                    api::fmi2SetRealInputDerivatives(c, vr_ptr, n, orders.as_ptr(), known.as_ptr())
                }
                _ => api::fmi2GetRealOutputDerivatives(
                    c,
                    vr_ptr,
                    n,
                    orders.as_ptr(),
                    unknown.as_mut_ptr(),
                ),
            }
        };
        assert_eq!(
            self.check("derivative function", s),
            ERROR,
            "derivatives are not provided"
        );
    }

    fn inquiry(&mut self) {
        // SAFETY: both return static C strings.
        let (version, platform) = unsafe {
            (
                CStr::from_ptr(api::fmi2GetVersion()),
                CStr::from_ptr(api::fmi2GetTypesPlatform()),
            )
        };
        self.stats.calls += 2;
        assert_eq!(version, c"2.0");
        assert_eq!(platform, c"default");
    }

    /// An instance handle passed as an FMU state and the other way round: live objects of the
    /// library, which it tells apart by their magic numbers.
    fn wrong_handle_kind(&mut self) {
        let (c, slot) = self.pick();
        let state = self.some_state();
        match self.bytes.u8() % 5 {
            0 if !state.is_null() => {
                let mut t = 0.0;
                // SAFETY: a live FMU state where an instance is expected; the library reads
                // the magic number at its start.
                let s = unsafe {
                    api::fmi2GetRealStatus(state, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)
                };
                assert_eq!(self.check("fmi2GetRealStatus(state)", s), ERROR);
            }
            1 if !state.is_null() => {
                // SAFETY: as above.
                let s = unsafe { api::fmi2DoStep(state, 0.0, 1e-3, 1) };
                assert_eq!(self.check("fmi2DoStep(state)", s), ERROR);
            }
            2 if !state.is_null() => {
                // SAFETY: as above; a pointer that is not an instance is ignored.
                unsafe { api::fmi2FreeInstance(state) };
                self.stats.calls += 1;
            }
            3 if slot.is_some() => {
                // SAFETY: a live instance where an FMU state is expected.
                let s = unsafe { api::fmi2SetFMUstate(c, c) };
                assert_eq!(self.check("fmi2SetFMUstate(instance)", s), ERROR);
            }
            4 if slot.is_some() => {
                let mut wrong = c;
                // SAFETY: as above.
                let s = unsafe { api::fmi2FreeFMUstate(c, &mut wrong) };
                assert_eq!(self.check("fmi2FreeFMUstate(instance)", s), ERROR);
                assert_eq!(wrong, c, "fmi2FreeFMUstate changed a pointer it rejected");
            }
            _ => {}
        }
    }

    /// Frees every live FMU state (through a live instance, a new one if none is left) and
    /// every instance.
    fn finish(&mut self) {
        if !self.states.is_empty() && self.live.iter().all(Option::is_none) {
            let callbacks = Box::new(fmi2CallbackFunctions {
                logger: None,
                allocateMemory: None,
                freeMemory: None,
                stepFinished: None,
                componentEnvironment: ptr::null_mut(),
            });
            // SAFETY: valid strings and callbacks (kept alive in `Live`).
            let c = unsafe {
                api::fmi2Instantiate(
                    c"fuzz-cleanup".as_ptr(),
                    fmi2Type_fmi2CoSimulation,
                    info(Which::FIRST).guid.as_ptr(),
                    ptr::null(),
                    &*callbacks,
                    0,
                    0,
                )
            };
            self.stats.calls += 1;
            assert!(!c.is_null(), "fmi2Instantiate with valid arguments");
            self.live[0] = Some(Live {
                c,
                which: Which::FIRST,
                exchange: false,
                stop: Some(None),
                _callbacks: callbacks,
            });
        }
        while !self.states.is_empty() {
            self.free_state_at(self.states.len() - 1);
        }
        for i in 0..MAX_INSTANCES {
            self.free_slot(i);
        }
    }
}
