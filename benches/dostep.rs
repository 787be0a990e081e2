//! Cost of one `fmi2DoStep` of Cone and Dog, measured through the packed FMUs as an importer
//! sees them: the shared library is extracted from `fmu/Cone.fmu` and `fmu/Dog.fmu` (run
//! `scripts/build` first, or use `scripts/bench`), loaded with fmi-sys's loader, and driven in a
//! native loop.
//!
//! Scenarios, each at H = 1e-4, 1e-3, 1e-2:
//! - slipping: N = 1.2 N (just above F_threshold), no lock within 10 s;
//! - locked: initial_state = Locked, both shafts at 100 rad/s, tau_B = 5, tau_F = -2, 10 s;
//! - engagement: default parameters, 0 .. 0.4 s, with the lock at about 0.164 s;
//! - the same engagement with each table friction model (VelocityDependent Linear and Smooth,
//!   with the 100 rad/s breakpoint crossed; TemperatureDependent; TemperatureVelocityDependent
//!   Smooth), heating, table regions and the lock included;
//! - heating unlock: docs/design/numerics.md F3, locked and heated through port H until it unlocks at 0.6 s;
//! - linkage engagement: the conserving-port linkage pushed with F_S = 100 N from 0: free
//!   travel, contact with the cup at 3 ms, the ring stop settling, and the lock;
//! - Dog two-mode shift: the hub driven up to the ring's speed, the located engagement at
//!   about 47 ms and the rigid lock;
//! - Dog friction approximation: half tooth overlap, slip and lock at 0.1 s; and the same
//!   driven through the conserving-port linkage (F_S = 100 N);
//! - Dog dynamic with backlash, solved exactly per contact regime (no integrator): teeth
//!   blocked, aligned, then bouncing between the flanks under small torques until they rest
//!   on one; and a loaded
//!   clutch pressed on one flank (docs/design/numerics.md D3) settling into steady contact;
//! - the same with the conserving-port linkage (integrated by DP5 while the teeth are
//!   latched): pushed with F_S = 100 N onto the teeth on their tips, held at the blocking stop
//!   until they align, then the impacts; and the loaded clutch (starting on the flank it is
//!   pressed on) pulled back with 80 N, below the tooth friction (100 N at 100 N.m), so the
//!   linkage creeps out against it for the whole run;
//! - Dog dynamic modal: the linkage pushed against the engagement block, held, released when
//!   the speeds match, engaged, and on to the end stop.
//!
//! Method: R repetitions per scenario and step size, each on a fresh instance (instantiation
//! and initialization not timed); a repetition's figure is its total time over its number of
//! steps; the table shows the median over repetitions and the min-max. For the engagement,
//! an extra R repetitions time every step on its own to give the cost of the one step that
//! contains the lock event, next to the median of the ordinary steps timed the same way.
//! No logging (loggingOn = 0); a logger that prints warnings and errors is installed so that
//! a failure is explained.
//!
//! `--compare LIB` (`scripts/bench` passes the host build `target/release/libclutch_fmu.so`):
//! a second library of the same models, timed in the same run with its repetitions interleaved
//! with the packed one's, so that both see the same machine load; the table adds its median
//! and the ratio packed / LIB of the medians.

mod common;

use std::collections::HashMap;
use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::ptr;
use std::time::Instant;

use clutch_fmu::instance::Model;
use clutch_fmu::models::cone::Cone;
use clutch_fmu::models::dog::Dog;
use fmi_sys::fmi2::logger::callback_logger_handler;
use fmi_sys::fmi2::*;

use common::{resolve, timer_overhead};

const REPETITIONS: usize = 31;
const STEP_SIZES: [f64; 3] = [1e-4, 1e-3, 1e-2];
const OK: fmi2Status = fmi2Status_fmi2OK;

/// Which FMU a scenario runs.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Which {
    Cone,
    Dog,
}

/// How a scenario sets up its instance.
struct Scenario {
    fmu: Which,
    name: &'static str,
    reals: &'static [(&'static str, f64)],
    integers: &'static [(&'static str, i32)],
    t_end: f64,
    /// Whether the clutch is locked at the end of the run.
    locked_at_end: bool,
    /// Whether the lock step is timed on its own.
    lock_event: bool,
}

const SCENARIOS: [Scenario; 17] = [
    Scenario {
        fmu: Which::Cone,
        name: "slipping",
        reals: &[("N", 1.2)],
        integers: &[],
        t_end: 10.0,
        locked_at_end: false,
        lock_event: false,
    },
    Scenario {
        fmu: Which::Cone,
        name: "locked",
        reals: &[
            ("w_B_start", 100.0),
            ("w_F_start", 100.0),
            ("tau_B", 5.0),
            ("tau_F", -2.0),
        ],
        integers: &[("initial_state", 2)],
        t_end: 10.0,
        locked_at_end: true,
        lock_event: false,
    },
    Scenario {
        fmu: Which::Cone,
        name: "engagement",
        reals: &[],
        integers: &[],
        t_end: 0.4,
        locked_at_end: true,
        lock_event: true,
    },
    Scenario {
        fmu: Which::Cone,
        name: "velocity table, Linear",
        reals: &[("mu_static", 0.45)],
        integers: &[("friction_model", 2)],
        t_end: 0.4,
        locked_at_end: true,
        lock_event: false,
    },
    Scenario {
        fmu: Which::Cone,
        name: "velocity table, Smooth",
        reals: &[("mu_static", 0.45)],
        integers: &[("friction_model", 2), ("interpolation_method", 2)],
        t_end: 0.4,
        locked_at_end: true,
        lock_event: false,
    },
    Scenario {
        fmu: Which::Cone,
        name: "temperature tables",
        reals: &[],
        integers: &[("friction_model", 3)],
        t_end: 0.4,
        locked_at_end: true,
        lock_event: false,
    },
    Scenario {
        fmu: Which::Cone,
        name: "2-D table, Smooth",
        reals: &[],
        integers: &[("friction_model", 4), ("interpolation_method", 2)],
        t_end: 0.4,
        locked_at_end: true,
        lock_event: false,
    },
    Scenario {
        fmu: Which::Cone,
        name: "heating unlock (F3)",
        reals: &[
            ("alpha", std::f64::consts::FRAC_PI_2),
            ("d_i", 0.0),
            ("d_o", 3.0),
            ("temperature_vector[1]", 300.0),
            ("temperature_vector[2]", 400.0),
            ("mu_static_T_vector[1]", 0.5),
            ("mu_static_T_vector[2]", 0.3),
            ("mu_kinetic_T_vector[1]", 0.2),
            ("mu_kinetic_T_vector[2]", 0.2),
            ("thermal_mass", 10.0),
            ("Q_H", 1500.0),
            ("J_F", 0.2),
            ("w_B_start", 0.0),
            ("w_F_start", 0.0),
            ("tau_B", 40.0),
        ],
        integers: &[
            ("friction_model", 3),
            ("n_T", 2),
            ("extrapolation_method", 2),
            ("initial_state", 2),
        ],
        t_end: 1.0,
        locked_at_end: false,
        lock_event: false,
    },
    Scenario {
        fmu: Which::Cone,
        name: "linkage engagement",
        reals: &[("F_S", 100.0)],
        integers: &[("shift_linkage_model", 2)],
        t_end: 0.4,
        locked_at_end: true,
        lock_event: false,
    },
    Scenario {
        fmu: Which::Dog,
        name: "dog two-mode shift",
        reals: &[("w_R_start", 100.0), ("w_H_start", 90.0), ("tau_H", 2.0)],
        integers: &[],
        t_end: 0.1,
        locked_at_end: true,
        lock_event: false,
    },
    Scenario {
        fmu: Which::Dog,
        name: "dog friction approx.",
        reals: &[
            ("J_R", 1.0),
            ("J_H", 1.0),
            ("w_R_start", 100.0),
            ("w_H_start", 0.0),
            ("x_S", 0.0095),
        ],
        integers: &[("torque_transmission_model", 2)],
        t_end: 0.3,
        locked_at_end: true,
        lock_event: false,
    },
    Scenario {
        fmu: Which::Dog,
        name: "dog friction, linkage",
        reals: &[
            ("J_R", 1.0),
            ("J_H", 1.0),
            ("w_R_start", 100.0),
            ("w_H_start", 0.0),
            ("F_S", 100.0),
        ],
        integers: &[("torque_transmission_model", 2), ("shift_linkage_model", 2)],
        t_end: 0.3,
        locked_at_end: true,
        lock_event: false,
    },
    Scenario {
        fmu: Which::Dog,
        name: "dog backlash impacts",
        reals: &[
            ("w_R_start", 100.0),
            ("w_H_start", 110.0),
            ("delta_phi_start", 0.349_065_850_398_865_9),
            ("tau_R", 5.0),
            ("tau_H", -3.0),
        ],
        integers: &[("torque_transmission_model", 3)],
        t_end: 0.5,
        locked_at_end: true,
        lock_event: false,
    },
    Scenario {
        fmu: Which::Dog,
        name: "dog backlash loaded",
        reals: &[
            ("w_R_start", 50.0),
            ("w_H_start", 50.0),
            ("tau_R", 100.0),
            ("tau_H", -100.0),
        ],
        integers: &[("torque_transmission_model", 3), ("initial_state", 2)],
        t_end: 0.5,
        locked_at_end: true,
        lock_event: false,
    },
    Scenario {
        fmu: Which::Dog,
        name: "dog backlash, linkage",
        reals: &[
            ("w_R_start", 100.0),
            ("w_H_start", 110.0),
            ("delta_phi_start", 0.349_065_850_398_865_9),
            ("tau_R", 5.0),
            ("tau_H", -3.0),
            ("F_S", 100.0),
        ],
        integers: &[("torque_transmission_model", 3), ("shift_linkage_model", 2)],
        t_end: 0.5,
        locked_at_end: true,
        lock_event: false,
    },
    Scenario {
        fmu: Which::Dog,
        name: "dog backlash, pulled",
        reals: &[
            ("w_R_start", 50.0),
            ("w_H_start", 50.0),
            ("delta_phi_start", -0.087_266_462_599_716_47),
            ("tau_R", 100.0),
            ("tau_H", -100.0),
            ("F_S", -80.0),
        ],
        integers: &[
            ("torque_transmission_model", 3),
            ("initial_state", 2),
            ("shift_linkage_model", 2),
        ],
        t_end: 0.5,
        locked_at_end: true,
        lock_event: false,
    },
    Scenario {
        fmu: Which::Dog,
        name: "dog modal blocked shift",
        reals: &[
            ("w_R_start", 100.0),
            ("w_H_start", 90.0),
            ("tau_H", 2.0),
            ("F_S", 100.0),
        ],
        integers: &[("torque_transmission_model", 4)],
        t_end: 0.1,
        locked_at_end: true,
        lock_event: false,
    },
];

/// The FMU's functions, resolved once (the loader's methods look the symbol up per call).
struct Fmu {
    _binding: Fmi2Binding,
    instantiate: unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component,
    free: unsafe extern "C" fn(fmi2Component),
    setup: unsafe extern "C" fn(
        fmi2Component,
        fmi2Boolean,
        fmi2Real,
        fmi2Real,
        fmi2Boolean,
        fmi2Real,
    ) -> fmi2Status,
    enter_init: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    exit_init: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    set_real: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Real,
    ) -> fmi2Status,
    set_integer: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
    ) -> fmi2Status,
    get_boolean: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2Boolean,
    ) -> fmi2Status,
    do_step: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
    guid: CString,
    callbacks: Box<fmi2CallbackFunctions>,
    vrs: HashMap<String, u32>,
}

impl Fmu {
    /// Extracts `binaries/linux64/<id>.so` of `fmu` into `dir` and loads it.
    fn extract<M: Model>(fmu: &Path, dir: &Path) -> Fmu {
        let d = M::description();
        let (path, _) = common::extract(fmu, d.info.identifier, &d.guid, dir);
        Fmu::load::<M>(&path)
    }

    /// Loads the library at `path` as the FMU of model `M`.
    fn load<M: Model>(path: &Path) -> Fmu {
        // SAFETY: a library of the project's own models.
        let binding = unsafe { Fmi2Binding::new(path) }
            .unwrap_or_else(|e| panic!("cannot load {}: {e}", path.display()));
        Fmu {
            instantiate: resolve(&binding.fmi2Instantiate, "fmi2Instantiate", path),
            free: resolve(&binding.fmi2FreeInstance, "fmi2FreeInstance", path),
            setup: resolve(&binding.fmi2SetupExperiment, "fmi2SetupExperiment", path),
            enter_init: resolve(
                &binding.fmi2EnterInitializationMode,
                "fmi2EnterInitializationMode",
                path,
            ),
            exit_init: resolve(
                &binding.fmi2ExitInitializationMode,
                "fmi2ExitInitializationMode",
                path,
            ),
            set_real: resolve(&binding.fmi2SetReal, "fmi2SetReal", path),
            set_integer: resolve(&binding.fmi2SetInteger, "fmi2SetInteger", path),
            get_boolean: resolve(&binding.fmi2GetBoolean, "fmi2GetBoolean", path),
            do_step: resolve(&binding.fmi2DoStep, "fmi2DoStep", path),
            _binding: binding,
            guid: CString::new(M::description().guid.as_str()).expect("GUID without NUL"),
            callbacks: Box::new(fmi2CallbackFunctions {
                logger: Some(callback_logger_handler),
                allocateMemory: None,
                freeMemory: None,
                stepFinished: None,
                componentEnvironment: ptr::null_mut(),
            }),
            vrs: M::description().table.value_references(),
        }
    }

    fn vr(&self, name: &str) -> u32 {
        self.vrs[name]
    }

    /// A new instance of `scenario`, initialized and ready for its first step.
    fn start(&self, scenario: &Scenario) -> fmi2Component {
        // SAFETY: FMI calling sequence with valid strings, callbacks and buffers.
        unsafe {
            let c = (self.instantiate)(
                c"bench".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                self.guid.as_ptr(),
                ptr::null(),
                &*self.callbacks,
                0,
                0,
            );
            assert!(!c.is_null(), "fmi2Instantiate failed");
            for &(name, value) in scenario.reals {
                assert_eq!((self.set_real)(c, &self.vr(name), 1, &value), OK, "{name}");
            }
            for &(name, value) in scenario.integers {
                assert_eq!(
                    (self.set_integer)(c, &self.vr(name), 1, &value),
                    OK,
                    "{name}"
                );
            }
            assert_eq!((self.setup)(c, 0, 0.0, 0.0, 1, scenario.t_end), OK);
            assert_eq!((self.enter_init)(c), OK);
            assert_eq!((self.exit_init)(c), OK);
            c
        }
    }

    fn locked(&self, c: fmi2Component) -> bool {
        let mut b: fmi2Boolean = 0;
        // SAFETY: a live instance, one value.
        let status = unsafe { (self.get_boolean)(c, &self.vr("locked"), 1, &mut b) };
        assert_eq!(status, OK);
        b != 0
    }

    fn free_instance(&self, c: fmi2Component) {
        // SAFETY: freed once.
        unsafe { (self.free)(c) }
    }

    /// One repetition: every step in a tight loop; ns per doStep.
    fn time_run(&self, scenario: &Scenario, h: f64, steps: usize) -> f64 {
        let c = self.start(scenario);
        let do_step = self.do_step;
        let mut worst = OK;
        let start = Instant::now();
        for i in 0..steps {
            // SAFETY: a live instance in StepComplete.
            let status = unsafe { do_step(c, i as f64 * h, h, 1) };
            worst = worst.max(status);
        }
        let elapsed = start.elapsed();
        assert_eq!(worst, OK, "{} at H = {h}: a step failed", scenario.name);
        assert_eq!(self.locked(c), scenario.locked_at_end, "{}", scenario.name);
        self.free_instance(c);
        elapsed.as_nanos() as f64 / steps as f64
    }

    /// Index of the step in which the clutch locks (untimed run).
    fn lock_step(&self, scenario: &Scenario, h: f64, steps: usize) -> usize {
        let c = self.start(scenario);
        let mut found = None;
        for i in 0..steps {
            // SAFETY: a live instance in StepComplete.
            assert_eq!(unsafe { (self.do_step)(c, i as f64 * h, h, 1) }, OK);
            if found.is_none() && self.locked(c) {
                found = Some(i);
            }
        }
        self.free_instance(c);
        found.expect("the engagement locks")
    }

    /// One repetition timing each step on its own: ns of every step.
    fn time_each_step(&self, scenario: &Scenario, h: f64, steps: usize) -> Vec<f64> {
        let c = self.start(scenario);
        let do_step = self.do_step;
        let mut times = Vec::with_capacity(steps);
        let mut worst = OK;
        for i in 0..steps {
            let start = Instant::now();
            // SAFETY: a live instance in StepComplete.
            let status = unsafe { do_step(c, i as f64 * h, h, 1) };
            let elapsed = start.elapsed();
            worst = worst.max(status);
            times.push(elapsed.as_nanos() as f64);
        }
        assert_eq!(worst, OK);
        self.free_instance(c);
        times
    }
}

/// Median, minimum and maximum of a sample.
fn stats(values: &[f64]) -> (f64, f64, f64) {
    let (min, max) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    (common::median(values), min, max)
}

fn main() {
    // `cargo bench` passes `--bench`; the only option of ours is `--compare LIB`.
    let mut compare = None;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--bench" => {}
            "--compare" if compare.is_none() => {
                let lib = args.next().expect("--compare needs a library path");
                compare = Some(PathBuf::from(lib));
            }
            other => panic!("unknown or repeated argument {other} (the bench takes --compare LIB)"),
        }
    }
    common::log_warnings_to_stderr();

    let fmus = Path::new(env!("CARGO_MANIFEST_DIR")).join("fmu");
    let dir: PathBuf =
        std::env::temp_dir().join(format!("clutch-fmu-bench-{}", std::process::id()));
    let cone = Fmu::extract::<Cone>(&fmus.join("Cone.fmu"), &dir);
    let dog = Fmu::extract::<Dog>(&fmus.join("Dog.fmu"), &dir);
    let other = compare
        .as_ref()
        .map(|lib| (Fmu::load::<Cone>(lib), Fmu::load::<Dog>(lib)));

    println!(
        "fmi2DoStep of Cone and Dog, loaded from {}/*.fmu ({} repetitions each, fresh instance \
         per repetition)",
        fmus.display(),
        REPETITIONS
    );
    if let Some(lib) = &compare {
        println!(
            "compared with {} (repetitions interleaved; ratio = packed / compared, medians)",
            lib.display()
        );
    }
    println!();
    print!(
        "{:<24} {:>8} {:>8} {:>16} {:>22}",
        "scenario", "H [s]", "steps", "median ns/step", "min - max ns/step"
    );
    if compare.is_some() {
        print!(" {:>16} {:>7}", "compared median", "ratio");
    }
    println!();
    println!("{}", "-".repeat(if compare.is_some() { 107 } else { 82 }));
    let mut lock_rows = Vec::new();
    for scenario in &SCENARIOS {
        let (fmu, compared) = match scenario.fmu {
            Which::Cone => (&cone, other.as_ref().map(|o| &o.0)),
            Which::Dog => (&dog, other.as_ref().map(|o| &o.1)),
        };
        for &h in &STEP_SIZES {
            let steps = (scenario.t_end / h).round() as usize;
            fmu.time_run(scenario, h, steps); // warm-up
            compared.map(|c| c.time_run(scenario, h, steps));
            let mut per_step = Vec::with_capacity(REPETITIONS);
            let mut per_step_compared = Vec::with_capacity(REPETITIONS);
            for _ in 0..REPETITIONS {
                per_step.push(fmu.time_run(scenario, h, steps));
                if let Some(c) = compared {
                    per_step_compared.push(c.time_run(scenario, h, steps));
                }
            }
            let (median, min, max) = stats(&per_step);
            print!(
                "{:<24} {:>8.0e} {:>8} {:>16.1} {:>22}",
                scenario.name,
                h,
                steps,
                median,
                format!("{min:.1} - {max:.1}")
            );
            if compared.is_some() {
                let (other_median, _, _) = stats(&per_step_compared);
                print!(" {:>16.1} {:>7.3}", other_median, median / other_median);
            }
            println!();
            if scenario.lock_event {
                let k = fmu.lock_step(scenario, h, steps);
                let mut lock_times = Vec::with_capacity(REPETITIONS);
                let mut others = Vec::new();
                fmu.time_each_step(scenario, h, steps); // warm-up
                for _ in 0..REPETITIONS {
                    let times = fmu.time_each_step(scenario, h, steps);
                    lock_times.push(times[k]);
                    others.extend(
                        times
                            .iter()
                            .enumerate()
                            .filter(|&(i, _)| i != k)
                            .map(|(_, t)| *t),
                    );
                }
                lock_rows.push((h, k, stats(&lock_times), stats(&others).0));
            }
        }
    }
    println!();
    println!(
        "engagement, lock step: the single doStep containing the lock event, each step timed on \
         its own (timer overhead about {:.0} ns included)",
        timer_overhead()
    );
    println!(
        "{:>8} {:>10} {:>22} {:>16} {:>22}",
        "H [s]", "lock step", "t range [s]", "median ns", "other steps median ns"
    );
    for (h, k, (median, min, max), others) in lock_rows {
        println!(
            "{:>8.0e} {:>10} {:>22} {:>16} {:>22.1}",
            h,
            k,
            format!("{:.4} - {:.4}", k as f64 * h, (k + 1) as f64 * h),
            format!("{median:.0} ({min:.0}-{max:.0})"),
            others
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
