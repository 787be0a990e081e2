//! Model Exchange through the exported functions, in process: what a host reads of the
//! continuous states and their derivatives agrees with what it reads of their variables
//! (`fmi2GetReal` of each state and `der(...)` variable, in the description's order), in
//! Continuous-Time Mode and after `fmi2Terminate`, with and without the shift linkage.

#[allow(dead_code)] // the helpers are shared with tests/api.rs; only the callbacks are used here
mod common;

use std::ffi::CString;
use std::ptr;

use clutch_fmu::fmi::api::*;
use clutch_fmu::models::{self, Registered};
use fmi_sys::fmi2::*;

const OK: fmi2Status = fmi2Status_fmi2OK;

fn cone() -> &'static dyn Registered {
    models::find("Cone").expect("the Cone is registered")
}

/// The value reference of the Cone's variable `name`.
fn vr(name: &str) -> u32 {
    cone()
        .variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

fn get_reals(c: fmi2Component, names: &[&str]) -> Vec<f64> {
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    let mut out = vec![f64::NAN; vrs.len()];
    // SAFETY: a live instance, arrays of the length passed.
    let s = unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
    assert_eq!(s, OK);
    out
}

#[test]
fn the_state_and_derivative_lists_name_each_state_and_its_der_variable() {
    let e = cone().exchange().expect("the Cone offers Model Exchange");
    for (state, der) in e.states {
        assert_eq!(*der, format!("der({state})"));
        vr(state);
        vr(der);
    }
}

#[test]
fn states_and_derivatives_read_as_their_variables_read() {
    let e = cone().exchange().expect("the Cone offers Model Exchange");
    let states: Vec<&str> = e.states.iter().map(|(s, _)| *s).collect();
    let ders: Vec<&str> = e.states.iter().map(|(_, d)| *d).collect();
    let n = states.len();
    let cb = common::callbacks(false);
    let guid = CString::new(cone().guid()).expect("a GUID without NUL");
    // PhysicalSignal (X stays 0) and ConservingPort pushed by F_S = 100 N.
    for (linkage, x_link) in [(1, 0.0), (2, 1e-3)] {
        // SAFETY: valid strings and callbacks (living across the instance), arrays of the
        // lengths passed, a live instance freed at the end.
        unsafe {
            let c = fmi2Instantiate(
                c"me-consistency".as_ptr(),
                fmi2Type_fmi2ModelExchange,
                guid.as_ptr(),
                ptr::null(),
                &*cb,
                0,
                0,
            );
            assert!(!c.is_null());
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(c), OK);
            let (model, f_s) = (vr("shift_linkage_model"), vr("F_S"));
            assert_eq!(fmi2SetInteger(c, &model, 1, &linkage), OK);
            assert_eq!(fmi2SetReal(c, &f_s, 1, &100.0), OK);
            assert_eq!(fmi2ExitInitializationMode(c), OK);
            let mut info = fmi2EventInfo::default();
            assert_eq!(fmi2NewDiscreteStates(c, &mut info), OK);
            assert_eq!(fmi2EnterContinuousTimeMode(c), OK);
            // A slipping state away from the start, the linkage part way.
            let mut x = [0.3, -0.2, 120.0, 40.0, 5.0, 300.0, x_link];
            assert_eq!(fmi2SetTime(c, 0.01), OK);
            assert_eq!(fmi2SetContinuousStates(c, x.as_ptr(), n), OK);
            for when in ["in Continuous-Time Mode", "after fmi2Terminate"] {
                let mut read = vec![f64::NAN; n];
                assert_eq!(fmi2GetContinuousStates(c, read.as_mut_ptr(), n), OK);
                assert_eq!(read, x, "{when}: the states as set");
                assert_eq!(get_reals(c, &states), x, "{when}: the state variables");
                let mut dx = vec![f64::NAN; n];
                assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), n), OK);
                assert_eq!(get_reals(c, &ders), dx, "{when}: the der(...) variables");
                assert_eq!((dx[0], dx[1]), (x[2], x[3]), "{when}: der(phi) = w");
                assert!(dx.iter().all(|d| d.is_finite()), "{when}: {dx:?}");
                let mut nominal = vec![f64::NAN; n];
                assert_eq!(
                    fmi2GetNominalsOfContinuousStates(c, nominal.as_mut_ptr(), n),
                    OK
                );
                assert!(
                    nominal.iter().all(|v| v.is_finite() && *v > 0.0),
                    "{nominal:?}"
                );
                if when == "in Continuous-Time Mode" {
                    // Pushed by F_S, the free linkage moves at F_S / b = 1 m/s; without it, X
                    // has no motion.
                    let expected = if linkage == 2 { 1.0 } else { 0.0 };
                    assert!((dx[6] - expected).abs() < 1e-12, "der(X) = {}", dx[6]);
                    // States set after the last read, then the end: the outputs read after it
                    // are those of these states.
                    x[2] = 110.0;
                    x[6] *= 2.0;
                    assert_eq!(fmi2SetContinuousStates(c, x.as_ptr(), n), OK);
                    assert_eq!(fmi2Terminate(c), OK);
                }
            }
            fmi2FreeInstance(c);
        }
    }
}

#[test]
fn a_state_of_the_other_interface_is_refused_not_fatal() {
    // A terminated Co-Simulation Dog with the backlash model keeps its model, the exact event
    // loop, in its FMU state; a Model Exchange instance (whose backlash model is an ODE)
    // refuses it with a message, in a state both interfaces have.
    let dog = models::find("Dog").expect("the Dog is registered");
    let guid = CString::new(dog.guid()).expect("a GUID without NUL");
    let cb = common::callbacks(false);
    let model = dog
        .variables()
        .iter()
        .find(|v| v.name == "torque_transmission_model")
        .expect("the transmission switch")
        .value_reference;
    // SAFETY: valid strings and callbacks (living across the instances), a writable state
    // slot, live instances freed at the end.
    unsafe {
        let instance = |fmu_type| {
            let c = fmi2Instantiate(
                c"me-restore".as_ptr(),
                fmu_type,
                guid.as_ptr(),
                ptr::null(),
                &*cb,
                0,
                0,
            );
            assert!(!c.is_null());
            c
        };
        let cs = instance(fmi2Type_fmi2CoSimulation);
        assert_eq!(fmi2SetupExperiment(cs, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(cs), OK);
        assert_eq!(fmi2SetInteger(cs, &model, 1, &3), OK);
        assert_eq!(fmi2ExitInitializationMode(cs), OK);
        assert_eq!(fmi2DoStep(cs, 0.0, 1e-3, 1), OK);
        assert_eq!(fmi2Terminate(cs), OK);
        let mut state: fmi2FMUstate = ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(cs, &mut state), OK);
        let me = instance(fmi2Type_fmi2ModelExchange);
        assert_eq!(fmi2SetFMUstate(me, state), fmi2Status_fmi2Error);
        let mut x = [0.0; 7];
        assert_eq!(
            fmi2GetNominalsOfContinuousStates(me, x.as_mut_ptr(), x.len()),
            OK,
            "still the instance it was (instantiated: the nominals of its start values)"
        );
        assert_eq!(fmi2FreeFMUstate(cs, &mut state), OK);
        fmi2FreeInstance(me);
        fmi2FreeInstance(cs);
    }
}
