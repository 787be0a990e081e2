//! A co-simulation master's loop over one clutch configuration, in-process through the
//! library's exported FMI functions, for a profiler (README, "Benchmark", where the time
//! goes): every step sets every Real input, calls `fmi2DoStep` (H = 1 ms) and gets every
//! output of each base type, over the configuration's default run, repeated.
//!
//! ```text
//! cargo build --release --example profile
//! perf record -g target/release/examples/profile Cone
//! perf record -g target/release/examples/profile Dog 1 --moved
//! perf report --no-children
//! ```
//!
//! Arguments: the model's identifier (`Cone`, `Dog`), optionally the Dog's
//! `torque_transmission_model` (1 to 4; every other parameter at its default), and `--moved`
//! to move every input one ulp at every other step (new inputs at each step, so that the mode
//! is decided anew). This build keeps its symbols (the packed libraries are stripped).

use std::ffi::CString;
use std::ptr;

use clutch_fmu::fmi::api::*;
use clutch_fmu::models::MODELS;
use clutch_fmu::variables::{BaseType, Causality, Value, value_references_of};
use fmi_sys::fmi2::*;

const OK: fmi2Status = fmi2Status_fmi2OK;
const H: f64 = 1e-3;
/// Steps in all (runs of the default experiment, repeated).
const STEPS: usize = 2_000_000;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let moved = args.iter().any(|a| a == "--moved");
    let mut rest = args.iter().filter(|a| *a != "--moved");
    let id = rest.next().map_or("Cone", String::as_str);
    let transmission: Option<i32> = rest.next().map(|a| a.parse().expect("an integer 1 to 4"));
    let m = MODELS
        .iter()
        .find(|m| m.identifier() == id)
        .unwrap_or_else(|| panic!("no model {id}"));
    let variables = m.variables();
    let of = |causality, base| value_references_of(&variables, causality, base);
    let inputs = of(Causality::Input, BaseType::Real);
    let start: Vec<f64> = inputs
        .iter()
        .map(|&r| match variables[r as usize].start {
            Value::Real(x) => x,
            other => panic!("a Real input starts at {other:?}"),
        })
        .collect();
    let moved_up: Vec<f64> = start.iter().map(|x| x.next_up()).collect();
    let (reals, integers, booleans) = (
        of(Causality::Output, BaseType::Real),
        of(Causality::Output, BaseType::Integer),
        of(Causality::Output, BaseType::Boolean),
    );
    let (mut r, mut i, mut b) = (
        vec![0.0; reals.len()],
        vec![0; integers.len()],
        vec![0; booleans.len()],
    );
    let transmission_vr = variables
        .iter()
        .find(|v| v.name == "torque_transmission_model")
        .map(|v| v.value_reference);
    let steps_per_run = (m.default_experiment().stop_time / H).round() as usize;
    let cb = fmi2CallbackFunctions {
        logger: Some(fmi_sys::fmi2::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    };
    let guid = CString::new(m.guid()).expect("a GUID without NUL");
    let mut done = 0;
    while done < STEPS {
        // SAFETY: valid strings, callbacks that outlive the instance, arrays of the lengths
        // passed, a live instance freed at the end of its run.
        unsafe {
            let c = fmi2Instantiate(
                c"profile".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                ptr::null(),
                &cb,
                0,
                0,
            );
            assert!(!c.is_null());
            if let (Some(vr), Some(value)) = (transmission_vr, transmission) {
                assert_eq!(fmi2SetInteger(c, &vr, 1, &value), OK);
            }
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(c), OK);
            assert_eq!(fmi2ExitInitializationMode(c), OK);
            for k in 0..steps_per_run {
                let u = if moved && k % 2 == 1 {
                    &moved_up
                } else {
                    &start
                };
                assert_eq!(
                    fmi2SetReal(c, inputs.as_ptr(), inputs.len(), u.as_ptr()),
                    OK
                );
                assert_eq!(fmi2DoStep(c, k as f64 * H, H, 1), OK);
                assert_eq!(
                    fmi2GetReal(c, reals.as_ptr(), reals.len(), r.as_mut_ptr()),
                    OK
                );
                let s = fmi2GetInteger(c, integers.as_ptr(), integers.len(), i.as_mut_ptr());
                assert_eq!(s, OK);
                let s = fmi2GetBoolean(c, booleans.as_ptr(), booleans.len(), b.as_mut_ptr());
                assert_eq!(s, OK);
            }
            fmi2FreeInstance(c);
        }
        done += steps_per_run;
    }
    std::hint::black_box((&r, &i, &b));
}
