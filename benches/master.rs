//! What a co-simulation master pays per call of Cone and Dog, next to a floor FMU of our own.
//!
//! The clutch libraries are extracted from the packed `fmu/Cone.fmu` and `fmu/Dog.fmu` (run
//! `scripts/build` first, or use `scripts/bench`) and loaded with fmi-sys's loader, as
//! `benches/dostep.rs` does. The floor is `benches/floor/floor.c`, a minimal FMI 2.0
//! Co-Simulation FMU in C (one rotating inertia with viscous drag, explicit Euler, one Euler
//! step per communication step), compiled by this bench at each run with
//! `gcc -O2 -shared -fPIC -fvisibility=hidden` against the standard's headers that ship with
//! fmi-sys, into `<target>/bench-floor/floor.so`, and loaded with the same loader. Its model
//! description is `benches/floor/modelDescription.xml`.
//!
//! Why that floor: it does what a simple professional FMU does on every call (the handle and
//! the call checked against the FMI state machine, every value reference checked, every Real
//! set checked for finiteness, the communication point checked, its FMU state a copy of its
//! data and serialized behind a tag and a size that are checked on the way back) and almost no
//! physics. Its figures are the price of the FMI calls themselves from this master on this
//! machine; a clutch's ratio to it says how much the clutch adds, physics and plumbing.
//!
//! Each configuration (the floor; the Cone's default run; each of the Dog's four
//! `torque_transmission_model`s, with the scenario of `benches/dostep.rs` that makes it do
//! something) is driven at H = 1e-3 s over its run, restarted (untimed) as often as the count
//! of steps needs. The inputs a master sets are every Real input (`causality="input"` in the
//! modelDescription.xml of the .fmu, one `fmi2SetReal` with all of them), at the values they
//! have after initialization, so that the run is the one of the scenario; the outputs it gets
//! are every output, one `fmi2GetReal`, one `fmi2GetInteger` (Integer and Enumeration) and one
//! `fmi2GetBoolean`. Measured, in ns per operation:
//! - master step: `fmi2SetReal` of the inputs, `fmi2DoStep`, the three getters;
//! - doStep alone: the same loop without set and gets;
//! - get/set alone: the set and the three gets, without `fmi2DoStep`, in a loop on an instance
//!   stepped halfway through its run;
//! - instance life: `fmi2Instantiate`, the configuration's parameters (`fmi2SetReal`,
//!   `fmi2SetInteger`; none for the Cone's default and the floor), `fmi2SetupExperiment`,
//!   `fmi2EnterInitializationMode`, `fmi2ExitInitializationMode`, `fmi2Terminate`,
//!   `fmi2FreeInstance`;
//! - FMU state: `fmi2GetFMUstate` into the state already taken plus `fmi2SetFMUstate`, on the
//!   instance stepped halfway;
//! - serialize: `fmi2SerializedFMUstateSize`, `fmi2SerializeFMUstate` into the master's buffer
//!   (kept from one cycle to the next, as a master keeps it), `fmi2DeSerializeFMUstate` into a
//!   new state and `fmi2FreeFMUstate` of it;
//! - master step, inputs moved: the master step with every Real input one ulp up
//!   (`f64::next_up`) at every other step, so that each step brings new inputs, as a master
//!   feeding a changing signal does (a clutch re-decides its mode at a step whose inputs
//!   changed; with the same inputs it starts from the mode the last step left settled).
//!
//! Method: a warm-up repetition, then R = 31 repetitions (`--repetitions R`); each runs the
//! floor and every configuration in turn, all six operations each, in the order of the table
//! in even repetitions and in reverse in odd ones, so that a drift of the machine's speed falls
//! on all alike. The timer is read around a batch, never around a single call: a whole run of
//! steps (the floor's run is 2 s, 2000 steps, the clutches' their scenario's), or a loop of a
//! few hundred to a few thousand calls (`Work`), each batch long against the timer (the bench
//! prints the timer's cost and the shortest batch). A repetition's figure of an operation is
//! the median over its batches, so that a batch the scheduler interrupted (the machine is
//! shared) does not count; the table gives the median over repetitions of these figures and,
//! in parentheses, the median over repetitions of the ratio to the floor's figure of the same
//! operation in the same repetition (a per-repetition ratio cancels a slow phase of the
//! machine, which hits both). `get/set / doStep` is the median of the per-repetition ratios of
//! get/set alone to doStep alone of the same configuration. Every status is checked (the worst
//! of a batch, after it), and every run ends in the scenario's end state (the clutch locked).
//! Before measuring, each configuration is checked once: the master's set of the unchanged
//! inputs leaves the run bit for bit as it is, a serialized state restores, fmi2Reset works.
//! No logging (loggingOn = 0); a logger that prints warnings and errors is installed so that a
//! failure is explained. Nothing is pinned to a core.

mod common;

use std::ffi::CString;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::ptr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use clutch_fmu::instance::Model;
use clutch_fmu::models::cone::Cone;
use clutch_fmu::models::dog::Dog;
use fmi_sys::fmi2::logger::callback_logger_handler;
use fmi_sys::fmi2::*;
use serde::Deserialize;
use serde::de::IgnoredAny;

use common::{extract, median, resolve, timer_overhead};

const REPETITIONS: usize = 31;
/// The communication step of every configuration.
const H: f64 = 1e-3;
/// Steps per repetition for master step and doStep alone: whole runs, each timed as a batch,
/// until at least this many.
const STEPS: usize = 10_000;

/// Timed batches per repetition, and calls per batch.
struct Work {
    batches: usize,
    calls: usize,
}

/// The set and gets of a master step (get/set alone).
const GET_SETS: Work = Work {
    batches: 10,
    calls: 1000,
};
/// Instance lives.
const LIVES: Work = Work {
    batches: 5,
    calls: 200,
};
/// Get + set of the FMU state.
const STATES: Work = Work {
    batches: 5,
    calls: 2000,
};
/// Serialize cycles.
const SERIALIZES: Work = Work {
    batches: 5,
    calls: 400,
};
const OK: fmi2Status = fmi2Status_fmi2OK;

/// The function pointer inside bindgen's `Option<unsafe extern "C" fn ..>` of a
/// `fmi2XxxTYPE`.
trait FnOf {
    type F: Copy;
}

impl<F: Copy> FnOf for Option<F> {
    type F = F;
}

/// `Api`: the FMI functions the master calls, resolved once (the loader's methods look the
/// symbol up per call), each with the type of the standard's `fmi2XxxTYPE`.
macro_rules! api {
    ($($field:ident = $symbol:ident: $ty:ident),* $(,)?) => {
        struct Api {
            $($field: <$ty as FnOf>::F,)*
            _binding: Fmi2Binding,
        }

        impl Api {
            fn load(path: &Path) -> Api {
                // SAFETY: the project's own libraries (the clutches, the floor built from
                // benches/floor/floor.c); loading runs no initializer of theirs that could
                // misbehave.
                let binding = unsafe { Fmi2Binding::new(path) }
                    .unwrap_or_else(|e| panic!("cannot load {}: {e}", path.display()));
                Api {
                    $($field: resolve(&binding.$symbol, stringify!($symbol), path),)*
                    _binding: binding,
                }
            }
        }
    };
}

api! {
    instantiate = fmi2Instantiate: fmi2InstantiateTYPE,
    free_instance = fmi2FreeInstance: fmi2FreeInstanceTYPE,
    setup = fmi2SetupExperiment: fmi2SetupExperimentTYPE,
    enter_init = fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE,
    exit_init = fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE,
    terminate = fmi2Terminate: fmi2TerminateTYPE,
    reset = fmi2Reset: fmi2ResetTYPE,
    get_real = fmi2GetReal: fmi2GetRealTYPE,
    get_integer = fmi2GetInteger: fmi2GetIntegerTYPE,
    get_boolean = fmi2GetBoolean: fmi2GetBooleanTYPE,
    set_real = fmi2SetReal: fmi2SetRealTYPE,
    set_integer = fmi2SetInteger: fmi2SetIntegerTYPE,
    do_step = fmi2DoStep: fmi2DoStepTYPE,
    get_state = fmi2GetFMUstate: fmi2GetFMUstateTYPE,
    set_state = fmi2SetFMUstate: fmi2SetFMUstateTYPE,
    free_state = fmi2FreeFMUstate: fmi2FreeFMUstateTYPE,
    state_size = fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE,
    serialize = fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE,
    deserialize = fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE,
}

/// The parts of a modelDescription.xml a master needs here.
#[derive(Deserialize)]
struct Description {
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(rename = "ModelVariables")]
    variables: Variables,
}

#[derive(Deserialize)]
struct Variables {
    #[serde(rename = "ScalarVariable", default)]
    list: Vec<ScalarVariable>,
}

#[derive(Deserialize)]
struct ScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    vr: u32,
    #[serde(rename = "@causality", default)]
    causality: Option<String>,
    #[serde(rename = "Real")]
    real: Option<IgnoredAny>,
    #[serde(rename = "Integer")]
    integer: Option<IgnoredAny>,
    #[serde(rename = "Enumeration")]
    enumeration: Option<IgnoredAny>,
    #[serde(rename = "Boolean")]
    boolean: Option<IgnoredAny>,
}

/// The value references a master reads from the description.
struct Interface {
    guid: String,
    real_inputs: Vec<u32>,
    real_outputs: Vec<u32>,
    integer_outputs: Vec<u32>,
    boolean_outputs: Vec<u32>,
    names: Vec<(String, u32)>,
}

impl Interface {
    fn parse(xml: &str, source: &str) -> Interface {
        let d: Description = quick_xml::de::from_str(xml)
            .unwrap_or_else(|e| panic!("the model description of {source}: {e}"));
        let of = |causality: &str, pick: fn(&ScalarVariable) -> bool| -> Vec<u32> {
            d.variables
                .list
                .iter()
                .filter(|v| v.causality.as_deref() == Some(causality) && pick(v))
                .map(|v| v.vr)
                .collect()
        };
        let interface = Interface {
            real_inputs: of("input", |v| v.real.is_some()),
            real_outputs: of("output", |v| v.real.is_some()),
            integer_outputs: of("output", |v| v.integer.is_some() || v.enumeration.is_some()),
            boolean_outputs: of("output", |v| v.boolean.is_some()),
            names: d
                .variables
                .list
                .iter()
                .map(|v| (v.name.clone(), v.vr))
                .collect(),
            guid: d.guid,
        };
        let outputs = d
            .variables
            .list
            .iter()
            .filter(|v| v.causality.as_deref() == Some("output"))
            .count();
        assert_eq!(
            outputs,
            interface.real_outputs.len()
                + interface.integer_outputs.len()
                + interface.boolean_outputs.len(),
            "{source}: an output that is neither Real, Integer, Enumeration nor Boolean"
        );
        interface
    }

    fn vr(&self, name: &str) -> u32 {
        self.names
            .iter()
            .find(|(n, _)| n == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .1
    }
}

/// Which library a configuration runs.
#[derive(Clone, Copy)]
enum Source {
    Floor,
    Cone,
    Dog,
}

/// A configuration: its parameters, its run, the Boolean output that must be true at the end.
struct Config {
    source: Source,
    name: &'static str,
    reals: &'static [(&'static str, f64)],
    integers: &'static [(&'static str, i32)],
    t_end: f64,
    true_at_end: &'static str,
    /// Whether the goal of a master step at most 4x the floor's applies.
    goal_4x: bool,
}

/// The floor first; the clutch rows use the scenarios of benches/dostep.rs named in comments.
const CONFIGS: [Config; 6] = [
    Config {
        source: Source::Floor,
        name: "floor (C, Euler)",
        reals: &[],
        integers: &[],
        // A longer run than the clutches' (it decays from 10 to 8.2 rad/s): its steps are the
        // cheapest, so its batches are made long against the timer.
        t_end: 2.0,
        true_at_end: "moving",
        goal_4x: false,
    },
    // dostep's "engagement": the default parameters and experiment, the lock at 0.164 s.
    Config {
        source: Source::Cone,
        name: "Cone default",
        reals: &[],
        integers: &[],
        t_end: 0.4,
        true_at_end: "locked",
        goal_4x: true,
    },
    // dostep's "dog two-mode shift": the hub driven up to the ring's speed, engaged at 47 ms.
    Config {
        source: Source::Dog,
        name: "Dog TwoMode",
        reals: &[("w_R_start", 100.0), ("w_H_start", 90.0), ("tau_H", 2.0)],
        integers: &[("torque_transmission_model", 1)],
        t_end: 0.1,
        true_at_end: "locked",
        goal_4x: true,
    },
    // dostep's "dog friction approx.": half tooth overlap, slip and lock at 0.1 s.
    Config {
        source: Source::Dog,
        name: "Dog FrictionClutchApproximation",
        reals: &[
            ("J_R", 1.0),
            ("J_H", 1.0),
            ("w_R_start", 100.0),
            ("w_H_start", 0.0),
            ("x_S", 0.0095),
        ],
        integers: &[("torque_transmission_model", 2)],
        t_end: 0.3,
        true_at_end: "locked",
        goal_4x: false,
    },
    // dostep's "dog backlash impacts": blocked, aligned, impacts, at rest on a flank.
    Config {
        source: Source::Dog,
        name: "Dog DynamicWithBacklash",
        reals: &[
            ("w_R_start", 100.0),
            ("w_H_start", 110.0),
            ("delta_phi_start", 0.349_065_850_398_865_9),
            ("tau_R", 5.0),
            ("tau_H", -3.0),
        ],
        integers: &[("torque_transmission_model", 3)],
        t_end: 0.5,
        true_at_end: "locked",
        goal_4x: false,
    },
    // dostep's "dog modal blocked shift": blocked, held, released, engaged, to the end stop.
    Config {
        source: Source::Dog,
        name: "Dog DynamicModal",
        reals: &[
            ("w_R_start", 100.0),
            ("w_H_start", 90.0),
            ("tau_H", 2.0),
            ("F_S", 100.0),
        ],
        integers: &[("torque_transmission_model", 4)],
        t_end: 0.1,
        true_at_end: "locked",
        goal_4x: false,
    },
];

/// The operations, in the order of the table's columns.
const OPS: [&str; 7] = [
    "master step",
    "doStep alone",
    "get/set alone",
    "instance life",
    "FMU state get+set",
    "serialize cycle",
    "master step, inputs moved",
];
const MASTER: usize = 0;
const DO_STEP: usize = 1;
const GET_SET: usize = 2;

/// One configuration ready to be driven: its library, description and parameters.
struct Unit {
    name: &'static str,
    api: Api,
    io: Interface,
    guid: CString,
    callbacks: Box<fmi2CallbackFunctions>,
    real_parameters: Vec<(u32, f64)>,
    integer_parameters: Vec<(u32, i32)>,
    /// The Real inputs' values after initialization, set at every master step.
    input_values: Vec<f64>,
    /// The same values one ulp up (`f64::next_up`), set at every other step of the
    /// "inputs moved" master step: new inputs at every step, as a master that feeds a
    /// changing signal, with the same run within round-off.
    moved_values: Vec<f64>,
    t_end: f64,
    steps_per_run: usize,
    true_at_end: u32,
}

/// The output buffers of one master step.
struct Outputs {
    reals: Vec<f64>,
    integers: Vec<i32>,
    booleans: Vec<i32>,
}

impl Outputs {
    /// The same values, bit for bit.
    fn same_as(&self, other: &Outputs) -> bool {
        self.integers == other.integers
            && self.booleans == other.booleans
            && self.reals.len() == other.reals.len()
            && self
                .reals
                .iter()
                .zip(&other.reals)
                .all(|(a, b)| a.to_bits() == b.to_bits())
    }
}

impl Unit {
    fn new(config: &Config, library: &Path, xml: &str) -> Unit {
        let io = Interface::parse(xml, config.name);
        let real_parameters = config.reals.iter().map(|&(n, v)| (io.vr(n), v)).collect();
        let integer_parameters = config
            .integers
            .iter()
            .map(|&(n, v)| (io.vr(n), v))
            .collect();
        let mut unit = Unit {
            name: config.name,
            api: Api::load(library),
            guid: CString::new(io.guid.as_str()).expect("a GUID without NUL"),
            callbacks: Box::new(fmi2CallbackFunctions {
                logger: Some(callback_logger_handler),
                allocateMemory: None,
                freeMemory: None,
                stepFinished: None,
                componentEnvironment: ptr::null_mut(),
            }),
            real_parameters,
            integer_parameters,
            input_values: Vec::new(),
            moved_values: Vec::new(),
            t_end: config.t_end,
            steps_per_run: (config.t_end / H).round() as usize,
            true_at_end: io.vr(config.true_at_end),
            io,
        };
        let c = unit.start();
        let mut values = vec![0.0; unit.io.real_inputs.len()];
        // SAFETY: a live instance; the arrays have the length passed.
        let status = unsafe {
            (unit.api.get_real)(
                c,
                unit.io.real_inputs.as_ptr(),
                values.len(),
                values.as_mut_ptr(),
            )
        };
        assert_eq!(status, OK, "{}: fmi2GetReal of the inputs", unit.name);
        unit.moved_values = values.iter().map(|v| v.next_up()).collect();
        unit.input_values = values;
        unit.finish(c);
        unit
    }

    fn outputs(&self) -> Outputs {
        Outputs {
            reals: vec![0.0; self.io.real_outputs.len()],
            integers: vec![0; self.io.integer_outputs.len()],
            booleans: vec![0; self.io.boolean_outputs.len()],
        }
    }

    /// A new instance with the configuration's parameters, up to the end of initialization.
    fn instantiate_and_initialize(&self) -> (fmi2Component, fmi2Status) {
        let api = &self.api;
        // SAFETY: the FMI calling sequence with valid strings, callbacks that outlive the
        // instance, and one value per value reference.
        unsafe {
            let c = (api.instantiate)(
                c"bench".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                self.guid.as_ptr(),
                ptr::null(),
                &*self.callbacks,
                0,
                0,
            );
            assert!(!c.is_null(), "{}: fmi2Instantiate failed", self.name);
            let mut worst = OK;
            for (vr, value) in &self.real_parameters {
                worst = worst.max((api.set_real)(c, vr, 1, value));
            }
            for (vr, value) in &self.integer_parameters {
                worst = worst.max((api.set_integer)(c, vr, 1, value));
            }
            worst = worst.max((api.setup)(c, 0, 0.0, 0.0, 1, self.t_end));
            worst = worst.max((api.enter_init)(c));
            worst = worst.max((api.exit_init)(c));
            (c, worst)
        }
    }

    fn start(&self) -> fmi2Component {
        let (c, status) = self.instantiate_and_initialize();
        assert_eq!(
            status, OK,
            "{}: instantiation and initialization",
            self.name
        );
        c
    }

    fn finish(&self, c: fmi2Component) {
        // SAFETY: a live instance in StepComplete, freed once.
        unsafe {
            assert_eq!((self.api.terminate)(c), OK, "{}: fmi2Terminate", self.name);
            (self.api.free_instance)(c);
        }
    }

    /// The Boolean output checked at the end of a run.
    fn end_flag(&self, c: fmi2Component) -> bool {
        let mut b: fmi2Boolean = 0;
        // SAFETY: a live instance, one value.
        let status = unsafe { (self.api.get_boolean)(c, &self.true_at_end, 1, &mut b) };
        assert_eq!(status, OK);
        b != 0
    }

    /// One master step: every Real input set, the step, every output got; the worst status.
    ///
    /// # Safety
    /// `c` is a live instance of this unit in StepComplete; `out` is `self.outputs()`.
    #[inline(always)]
    unsafe fn master_step(
        &self,
        c: fmi2Component,
        t: f64,
        values: &[f64],
        out: &mut Outputs,
    ) -> fmi2Status {
        let api = &self.api;
        let io = &self.io;
        // SAFETY: the caller's contract; every array has the length passed.
        unsafe {
            let mut worst = (api.set_real)(
                c,
                io.real_inputs.as_ptr(),
                io.real_inputs.len(),
                values.as_ptr(),
            );
            worst = worst.max((api.do_step)(c, t, H, 1));
            worst = worst.max(self.gets(c, out));
            worst
        }
    }

    /// The three getters of all outputs; the worst status.
    ///
    /// # Safety
    /// `c` is a live instance of this unit; `out` is `self.outputs()`.
    #[inline(always)]
    unsafe fn gets(&self, c: fmi2Component, out: &mut Outputs) -> fmi2Status {
        let api = &self.api;
        let io = &self.io;
        // SAFETY: the caller's contract; every array has the length passed.
        unsafe {
            let mut worst = (api.get_real)(
                c,
                io.real_outputs.as_ptr(),
                io.real_outputs.len(),
                out.reals.as_mut_ptr(),
            );
            worst = worst.max((api.get_integer)(
                c,
                io.integer_outputs.as_ptr(),
                io.integer_outputs.len(),
                out.integers.as_mut_ptr(),
            ));
            worst = worst.max((api.get_boolean)(
                c,
                io.boolean_outputs.as_ptr(),
                io.boolean_outputs.len(),
                out.booleans.as_mut_ptr(),
            ));
            worst
        }
    }

    /// Whole runs until at least STEPS steps, each run's step loop timed as one batch, with
    /// (`master`) or without the set and gets, the inputs moved at every step or not: the
    /// median over runs of ns per step.
    fn time_steps(&self, master: bool, moved: bool) -> f64 {
        let mut out = self.outputs();
        let do_step = self.api.do_step;
        let mut figures = Vec::new();
        let mut steps = 0;
        while steps < STEPS {
            let c = self.start();
            let mut worst = OK;
            let start = Instant::now();
            if master {
                for i in 0..self.steps_per_run {
                    let values = if moved && i % 2 == 1 {
                        &self.moved_values
                    } else {
                        &self.input_values
                    };
                    // SAFETY: a live instance in StepComplete, its own output buffers.
                    let status = unsafe { self.master_step(c, i as f64 * H, values, &mut out) };
                    worst = worst.max(status);
                }
            } else {
                for i in 0..self.steps_per_run {
                    // SAFETY: a live instance in StepComplete.
                    worst = worst.max(unsafe { do_step(c, i as f64 * H, H, 1) });
                }
            }
            let elapsed = batch(start.elapsed());
            figures.push(elapsed.as_nanos() as f64 / self.steps_per_run as f64);
            assert_eq!(worst, OK, "{}: a step failed", self.name);
            assert!(self.end_flag(c), "{}: not in its end state", self.name);
            self.finish(c);
            steps += self.steps_per_run;
        }
        black_box(&out);
        median(&figures)
    }

    /// An instance stepped through the first half of its run.
    fn halfway(&self) -> fmi2Component {
        let c = self.start();
        for i in 0..self.steps_per_run / 2 {
            // SAFETY: a live instance in StepComplete.
            assert_eq!(unsafe { (self.api.do_step)(c, i as f64 * H, H, 1) }, OK);
        }
        c
    }

    /// The set and the gets of a master step (GET_SETS): ns per set + gets.
    fn time_get_set(&self, c: fmi2Component) -> f64 {
        let mut out = self.outputs();
        let io = &self.io;
        let set_real = self.api.set_real;
        let (figure, worst) = time_batches(&GET_SETS, || {
            // SAFETY: a live instance in StepComplete; the arrays have the lengths passed.
            unsafe {
                let set = set_real(
                    c,
                    io.real_inputs.as_ptr(),
                    io.real_inputs.len(),
                    self.input_values.as_ptr(),
                );
                set.max(self.gets(c, &mut out))
            }
        });
        assert_eq!(worst, OK, "{}: get/set", self.name);
        black_box(&out);
        figure
    }

    /// Instance lives (LIVES): ns per life.
    fn time_lives(&self) -> f64 {
        let api = &self.api;
        let (figure, worst) = time_batches(&LIVES, || {
            let (c, status) = self.instantiate_and_initialize();
            // SAFETY: a live instance, after initialization; freed once.
            unsafe {
                let terminated = (api.terminate)(c);
                (api.free_instance)(c);
                status.max(terminated)
            }
        });
        assert_eq!(worst, OK, "{}: instance life", self.name);
        figure
    }

    /// fmi2GetFMUstate into the existing state and fmi2SetFMUstate (STATES): ns per pair.
    fn time_state(&self, c: fmi2Component) -> f64 {
        let api = &self.api;
        let mut state: fmi2FMUstate = ptr::null_mut();
        // SAFETY: a live instance; the state is this instance's.
        let taken = unsafe { (api.get_state)(c, &mut state) };
        assert_eq!(taken, OK, "{}", self.name);
        let (figure, worst) = time_batches(&STATES, || {
            // SAFETY: a live instance and its live state.
            unsafe { (api.get_state)(c, &mut state).max((api.set_state)(c, state)) }
        });
        assert_eq!(worst, OK, "{}: FMU state", self.name);
        // SAFETY: the instance's state, freed once.
        assert_eq!(unsafe { (api.free_state)(c, &mut state) }, OK);
        figure
    }

    /// Cycles of size, serialize, deserialize into a new state and its free (SERIALIZES): ns
    /// per cycle.
    fn time_serialize(&self, c: fmi2Component) -> f64 {
        let api = &self.api;
        let mut state: fmi2FMUstate = ptr::null_mut();
        let mut size = 0;
        // SAFETY: a live instance; the state is this instance's.
        unsafe {
            assert_eq!((api.get_state)(c, &mut state), OK, "{}", self.name);
            assert_eq!((api.state_size)(c, state, &mut size), OK);
        }
        let mut buffer: Vec<fmi2Byte> = vec![0; size];
        let (figure, worst) = time_batches(&SERIALIZES, || {
            // SAFETY: a live instance and its live state; the buffer holds the size passed;
            // the new state is freed once.
            unsafe {
                let mut worst = (api.state_size)(c, state, &mut size);
                if size > buffer.len() {
                    buffer.resize(size, 0);
                }
                worst = worst.max((api.serialize)(c, state, buffer.as_mut_ptr(), size));
                let mut copy: fmi2FMUstate = ptr::null_mut();
                worst = worst.max((api.deserialize)(c, buffer.as_ptr(), size, &mut copy));
                worst.max((api.free_state)(c, &mut copy))
            }
        });
        assert_eq!(worst, OK, "{}: serialize", self.name);
        // SAFETY: the instance's state, freed once.
        assert_eq!(unsafe { (api.free_state)(c, &mut state) }, OK);
        black_box(&buffer);
        figure
    }

    /// One repetition of every operation, in the order of OPS.
    fn measure(&self) -> [f64; 7] {
        let master = self.time_steps(true, false);
        let do_step = self.time_steps(false, false);
        let moved = self.time_steps(true, true);
        let c = self.halfway();
        let get_set = self.time_get_set(c);
        let state = self.time_state(c);
        let serialize = self.time_serialize(c);
        self.finish(c);
        let life = self.time_lives();
        [master, do_step, get_set, life, state, serialize, moved]
    }

    /// Untimed checks before measuring: the master's sets leave the run as it is (the same
    /// outputs at its end, bit for bit, as without them), the FMU state restores, and
    /// fmi2Reset brings the instance back to a state where it can be initialized again.
    fn validate(&self) {
        let mut plain = self.outputs();
        let c = self.start();
        for i in 0..self.steps_per_run {
            // SAFETY: a live instance in StepComplete.
            assert_eq!(unsafe { (self.api.do_step)(c, i as f64 * H, H, 1) }, OK);
        }
        // SAFETY: a live instance, its own buffers.
        assert_eq!(unsafe { self.gets(c, &mut plain) }, OK);
        assert!(self.end_flag(c), "{}: not in its end state", self.name);
        self.finish(c);

        let mut mastered = self.outputs();
        let c = self.start();
        for i in 0..self.steps_per_run {
            // SAFETY: a live instance in StepComplete, its own buffers.
            let status =
                unsafe { self.master_step(c, i as f64 * H, &self.input_values, &mut mastered) };
            assert_eq!(status, OK, "{}: master step {i}", self.name);
        }
        assert!(
            plain.same_as(&mastered),
            "{}: setting the inputs changed the run",
            self.name
        );

        // SAFETY: a live instance and its states; each state freed once; the instance is
        // reset, initialized again and freed once.
        unsafe {
            let api = &self.api;
            let mut state: fmi2FMUstate = ptr::null_mut();
            assert_eq!((api.get_state)(c, &mut state), OK);
            assert_eq!((api.set_state)(c, state), OK);
            let mut size = 0;
            assert_eq!((api.state_size)(c, state, &mut size), OK);
            let mut buffer: Vec<fmi2Byte> = vec![0; size];
            assert_eq!((api.serialize)(c, state, buffer.as_mut_ptr(), size), OK);
            let mut copy: fmi2FMUstate = ptr::null_mut();
            assert_eq!((api.deserialize)(c, buffer.as_ptr(), size, &mut copy), OK);
            assert_eq!((api.set_state)(c, copy), OK);
            let mut restored = self.outputs();
            assert_eq!(self.gets(c, &mut restored), OK);
            assert!(
                restored.same_as(&mastered),
                "{}: the deserialized state is not the state serialized",
                self.name
            );
            assert_eq!((api.free_state)(c, &mut copy), OK);
            assert_eq!((api.free_state)(c, &mut state), OK);
            assert_eq!((api.reset)(c), OK, "{}: fmi2Reset", self.name);
            assert_eq!((api.setup)(c, 0, 0.0, 0.0, 1, self.t_end), OK);
            assert_eq!((api.enter_init)(c), OK);
            assert_eq!((api.exit_init)(c), OK);
        }
        self.finish(c);
    }
}

/// The folder of the official FMI 2.0 headers, which ship with the fmi-sys crate.
fn fmi_headers() -> PathBuf {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--offline"])
        .args(["--filter-platform", "x86_64-unknown-linux-gnu"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(out.status.success(), "cargo metadata failed");
    let text = String::from_utf8(out.stdout).expect("UTF-8");
    let manifest = text
        .split("\"manifest_path\":\"")
        .skip(1)
        .filter_map(|s| s.split('"').next())
        .find(|p| p.contains("/fmi-sys-"))
        .expect("fmi-sys is a dependency");
    let dir = Path::new(manifest)
        .parent()
        .expect("a manifest in a folder")
        .join("fmi-standard2/headers");
    assert!(
        dir.join("fmi2Functions.h").is_file(),
        "no fmi2Functions.h in {}",
        dir.display()
    );
    dir
}

/// The target folder: this bench runs as `<target>/release/deps/master-<hash>`.
fn target_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the bench's own path");
    exe.ancestors()
        .nth(3)
        .filter(|t| t.join("release").is_dir())
        .map(Path::to_path_buf)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target"))
}

/// Compiles benches/floor/floor.c into `<target>/bench-floor/floor.so`.
fn build_floor(source: &Path) -> PathBuf {
    let dir = target_dir().join("bench-floor");
    std::fs::create_dir_all(&dir).expect("the floor's folder");
    let library = dir.join("floor.so");
    let out = Command::new("gcc")
        .args(["-O2", "-shared", "-fPIC", "-fvisibility=hidden", "-std=c99"])
        .arg("-I")
        .arg(fmi_headers())
        .arg("-o")
        .arg(&library)
        .arg(source.join("floor.c"))
        .arg("-lm")
        .output()
        .expect("gcc runs");
    assert!(
        out.status.success(),
        "gcc failed on floor.c:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    library
}

/// The shortest timed batch so far, in ns.
static SHORTEST_BATCH: AtomicU64 = AtomicU64::new(u64::MAX);

/// Records the duration of a timed batch (for the report of the timer's share) and returns it.
fn batch(elapsed: Duration) -> Duration {
    let ns = u64::try_from(elapsed.as_nanos()).unwrap_or(u64::MAX);
    SHORTEST_BATCH.fetch_min(ns, Ordering::Relaxed);
    elapsed
}

/// `work.batches` timed batches of `work.calls` calls of `call`: the median over the batches
/// of ns per call, and the worst status.
fn time_batches(work: &Work, mut call: impl FnMut() -> fmi2Status) -> (f64, fmi2Status) {
    let mut figures = Vec::with_capacity(work.batches);
    let mut worst = OK;
    for _ in 0..work.batches {
        let start = Instant::now();
        for _ in 0..work.calls {
            worst = worst.max(call());
        }
        let elapsed = batch(start.elapsed());
        figures.push(elapsed.as_nanos() as f64 / work.calls as f64);
    }
    (median(&figures), worst)
}

/// The interquartile range over the median.
fn relative_iqr(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    (v[(3 * n) / 4] - v[n / 4]) / median(&v)
}

fn work(w: &Work) -> String {
    format!("{} x {}", w.batches, w.calls)
}

fn ns(value: f64) -> String {
    if value < 100.0 {
        format!("{value:.1}")
    } else {
        format!("{value:.0}")
    }
}

fn times(ratio: f64) -> String {
    if ratio < 10.0 {
        format!("{ratio:.2}x")
    } else {
        format!("{ratio:.1}x")
    }
}

fn main() {
    let run_start = Instant::now();
    // `cargo bench` passes `--bench`; the only option of ours is `--repetitions R`.
    let mut repetitions = REPETITIONS;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--bench" => {}
            "--repetitions" => {
                repetitions = args
                    .next()
                    .and_then(|r| r.parse().ok())
                    .filter(|&r| r > 0)
                    .expect("--repetitions needs a positive count");
            }
            other => panic!("unknown argument {other} (the bench takes --repetitions R)"),
        }
    }
    common::log_warnings_to_stderr();

    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let floor_dir = root.join("benches/floor");
    let floor_lib = build_floor(&floor_dir);
    let floor_xml = std::fs::read_to_string(floor_dir.join("modelDescription.xml"))
        .expect("benches/floor/modelDescription.xml");
    let dir = std::env::temp_dir().join(format!("clutch-fmu-master-{}", std::process::id()));
    let cone = extract(
        &root.join("fmu/Cone.fmu"),
        Cone::description().info.identifier,
        &Cone::description().guid,
        &dir,
    );
    let dog = extract(
        &root.join("fmu/Dog.fmu"),
        Dog::description().info.identifier,
        &Dog::description().guid,
        &dir,
    );
    let units: Vec<Unit> = CONFIGS
        .iter()
        .map(|config| match config.source {
            Source::Floor => Unit::new(config, &floor_lib, &floor_xml),
            Source::Cone => Unit::new(config, &cone.0, &cone.1),
            Source::Dog => Unit::new(config, &dog.0, &dog.1),
        })
        .collect();
    for unit in &units {
        unit.validate();
    }

    // results[unit][op][repetition]
    let mut results = vec![vec![Vec::with_capacity(repetitions); OPS.len()]; units.len()];
    let mut order: Vec<usize> = (0..units.len()).collect();
    for repetition in 0..=repetitions {
        for &u in &order {
            let figures = units[u].measure();
            if repetition > 0 {
                for (op, figure) in figures.into_iter().enumerate() {
                    results[u][op].push(figure);
                }
            }
        }
        order.reverse();
    }
    let _ = std::fs::remove_dir_all(&dir);

    let floor = &results[0];
    // Median over repetitions of the per-repetition ratio a[i] / b[i].
    let ratio = |a: &[f64], b: &[f64]| -> f64 {
        median(&a.iter().zip(b).map(|(a, b)| a / b).collect::<Vec<_>>())
    };

    println!(
        "What a co-simulation master pays, Cone and Dog from {}/*.fmu (linux64), floor {} \
         (gcc -O2); H = {H}, {repetitions} interleaved repetitions (order reversed every other \
         one); per repetition and configuration {STEPS}+ steps for master step and doStep \
         alone (whole runs, one batch each), and {} get/set, {} lives, {} state get+set, {} \
         serialize cycles (batches x calls); a repetition's figure is the median over its \
         batches",
        root.join("fmu").display(),
        floor_lib.display(),
        work(&GET_SETS),
        work(&LIVES),
        work(&STATES),
        work(&SERIALIZES),
    );
    println!();
    println!(
        "ns per operation, median over repetitions; in parentheses the median over repetitions \
         of the ratio to the floor's same operation in the same repetition"
    );
    println!();
    print!("| configuration |");
    for op in OPS {
        print!(" {op} |");
    }
    println!(" get/set / doStep |");
    println!("|---{}|---|", "|---".repeat(OPS.len()));
    for (u, unit) in units.iter().enumerate() {
        print!("| {} |", unit.name);
        for op in 0..OPS.len() {
            let m = median(&results[u][op]);
            if u == 0 {
                print!(" {} |", ns(m));
            } else {
                print!(
                    " {} ({}) |",
                    ns(m),
                    times(ratio(&results[u][op], &floor[op]))
                );
            }
        }
        let fraction = ratio(&results[u][GET_SET], &results[u][DO_STEP]);
        println!(" {:.1} % |", 100.0 * fraction);
    }
    println!();
    println!(
        "Goals (issue 15): get/set at most 10 % of doStep; master step at most 4x the floor's"
    );
    println!("for the Cone and the Dog's TwoMode.");
    println!();
    println!("| configuration | get/set / doStep | goal 10 % | master step / floor's | goal 4x |");
    println!("|---|---|---|---|---|");
    for (u, unit) in units.iter().enumerate().skip(1) {
        let fraction = ratio(&results[u][GET_SET], &results[u][DO_STEP]);
        let master = ratio(&results[u][MASTER], &floor[MASTER]);
        let four = CONFIGS[u].goal_4x;
        println!(
            "| {} | {:.1} % | {} | {} | {} |",
            unit.name,
            100.0 * fraction,
            if fraction <= 0.10 { "met" } else { "not met" },
            times(master),
            match (four, master <= 4.0) {
                (false, _) => "-",
                (true, true) => "met",
                (true, false) => "not met",
            }
        );
    }
    println!();
    println!(
        "spread: interquartile range over the median, in %, per configuration, in the order of \
         the columns"
    );
    for (u, unit) in units.iter().enumerate() {
        let spread: Vec<String> = results[u]
            .iter()
            .map(|v| format!("{:5.1}", 100.0 * relative_iqr(v)))
            .collect();
        println!("  {:<32} {}", unit.name, spread.join("  "));
    }
    let overhead = timer_overhead();
    let shortest = SHORTEST_BATCH.load(Ordering::Relaxed) as f64;
    println!(
        "timer: {overhead:.0} ns per batch (not subtracted); the shortest batch took {:.1} us, \
         so the timer is at most {:.2} % of a figure",
        shortest / 1e3,
        100.0 * overhead / shortest
    );
    println!("run took {:.1} s", run_start.elapsed().as_secs_f64());
}
