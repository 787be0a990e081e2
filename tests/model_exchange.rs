//! Model Exchange through the exported functions, in process: what a host reads of the
//! continuous states and their derivatives agrees with what it reads of their variables
//! (`fmi2GetReal` of each state and `der(...)` variable, in the description's order), in
//! Continuous-Time Mode and after `fmi2Terminate`, with and without the shift linkage.

#[allow(dead_code)] // the helpers are shared with tests/api.rs; only the callbacks are used here
mod common;

use std::ffi::CString;
use std::ptr;

use clutch_fmu::fmi::api::*;
use clutch_fmu::model_description::derivative;
use clutch_fmu::models::{self, Registered};
use fmi_sys::fmi2::*;

const OK: fmi2Status = fmi2Status_fmi2OK;

fn cone() -> &'static dyn Registered {
    models::find("Cone").expect("the Cone is registered")
}

fn dog() -> &'static dyn Registered {
    models::find("Dog").expect("the Dog is registered")
}

/// The value reference of `model`'s variable `name`.
fn vr_of(model: &dyn Registered, name: &str) -> u32 {
    model
        .variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

fn get_reals(c: fmi2Component, names: &[&str]) -> Vec<f64> {
    get_reals_of(cone(), c, names)
}

fn get_reals_of(model: &dyn Registered, c: fmi2Component, names: &[&str]) -> Vec<f64> {
    let vrs: Vec<u32> = names.iter().map(|n| vr_of(model, n)).collect();
    let mut out = vec![f64::NAN; vrs.len()];
    // SAFETY: a live instance, arrays of the length passed.
    let s = unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
    assert_eq!(s, OK);
    out
}

/// A Model Exchange instance of `model` in Continuous-Time Mode, initialized with the Integer
/// values `ints` and the Real values `reals` (by name) set.
///
/// # Safety
/// `cb` must live as long as the instance.
unsafe fn continuous(
    model: &dyn Registered,
    cb: &fmi2CallbackFunctions,
    ints: &[(&str, i32)],
    reals: &[(&str, f64)],
) -> fmi2Component {
    // SAFETY: valid strings and callbacks (the caller's promise), arrays of the lengths passed.
    unsafe {
        let c = instantiate(model, cb, fmi2Type_fmi2ModelExchange);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        for &(name, value) in ints {
            assert_eq!(fmi2SetInteger(c, &vr_of(model, name), 1, &value), OK);
        }
        for &(name, value) in reals {
            assert_eq!(fmi2SetReal(c, &vr_of(model, name), 1, &value), OK);
        }
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        let mut info = fmi2EventInfo::default();
        assert_eq!(fmi2NewDiscreteStates(c, &mut info), OK);
        assert_eq!(fmi2EnterContinuousTimeMode(c), OK);
        c
    }
}

/// A new instance of `model` as `fmu_type`, checked to be one.
///
/// # Safety
/// `cb` must be valid callbacks that outlive the instance.
unsafe fn instantiate(
    model: &dyn Registered,
    cb: &fmi2CallbackFunctions,
    fmu_type: fmi2Type,
) -> fmi2Component {
    let guid = CString::new(model.guid()).expect("a GUID without NUL");
    // SAFETY: valid strings; the callbacks are the caller's promise.
    let c = unsafe {
        fmi2Instantiate(
            c"model-exchange".as_ptr(),
            fmu_type,
            guid.as_ptr(),
            ptr::null(),
            cb,
            0,
            0,
        )
    };
    assert!(!c.is_null());
    c
}

/// The names of `model`'s continuous states and of their derivatives, in the state vector's
/// order.
fn state_names(model: &dyn Registered) -> (Vec<&'static str>, Vec<String>) {
    let e = model.exchange();
    let ders = e.states.iter().map(|s| derivative(s)).collect();
    (e.states.to_vec(), ders)
}

#[test]
fn the_state_and_derivative_lists_name_each_state_and_its_der_variable() {
    for model in [cone(), dog()] {
        let e = model.exchange();
        for state in e.states {
            let der = derivative(state);
            assert_eq!(der, format!("der({state})"));
            vr_of(model, state);
            vr_of(model, &der);
        }
    }
}

#[test]
fn states_and_derivatives_read_as_their_variables_read() {
    let (states, ders) = state_names(cone());
    let ders: Vec<&str> = ders.iter().map(String::as_str).collect();
    let n = states.len();
    let cb = common::callbacks(false);
    // PhysicalSignal (X stays 0) and ConservingPort pushed by F_S = 100 N.
    for (linkage, x_link) in [(1, 0.0), (2, 1e-3)] {
        // SAFETY: valid strings and callbacks (living across the instance), arrays of the
        // lengths passed, a live instance freed at the end.
        unsafe {
            let c = continuous(
                cone(),
                &cb,
                &[("shift_linkage_model", linkage)],
                &[("F_S", 100.0)],
            );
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
fn the_dog_backlash_models_states_and_derivatives_read_as_their_variables_read() {
    // The backlash model's own Model Exchange form, with the conserving port pushed by F_S =
    // 100 N, the teeth latched (an engaged start) and pressed beyond the positive flank: the
    // contact torque, its damping, the tooth friction on the linkage all act.
    let (states, ders) = state_names(dog());
    let ders: Vec<&str> = ders.iter().map(String::as_str).collect();
    let n = states.len();
    let cb = common::callbacks(false);
    // SAFETY: valid strings and callbacks (living across the instance), arrays of the
    // lengths passed, a live instance freed at the end.
    unsafe {
        let switches = [
            ("torque_transmission_model", 3),
            ("shift_linkage_model", 2),
            ("initial_state", 2),
        ];
        let c = continuous(dog(), &cb, &switches, &[("F_S", 100.0)]);
        let mut info = fmi2EventInfo::default();
        // 1e-4 rad beyond the flank (5 deg), closing at 2 rad/s, the linkage at full overlap.
        let flank = 5.0_f64.to_radians();
        let x = [0.3, 0.3 + flank + 1e-4, 50.0, 52.0, 1.0, 300.0, 0.0125];
        assert_eq!(fmi2SetTime(c, 0.01), OK);
        assert_eq!(fmi2SetContinuousStates(c, x.as_ptr(), n), OK);
        let mut read = vec![f64::NAN; n];
        assert_eq!(fmi2GetContinuousStates(c, read.as_mut_ptr(), n), OK);
        assert_eq!(read, x, "the states as set");
        assert_eq!(get_reals_of(dog(), c, &states), x, "the state variables");
        // Engaged at the gap's centre, the teeth were in free play: a free-play indicator is
        // negative beyond the flank, and the event decides the contact, whose spring holds
        // k eps^2 / 2 = 0.05 J from then on (counted off E_loss, as a regime decided anew in
        // Co-Simulation).
        let mut z = [f64::NAN; 12];
        assert_eq!(fmi2GetEventIndicators(c, z.as_mut_ptr(), z.len()), OK);
        assert!(z.iter().any(|&z| z <= 0.0), "{z:?}");
        assert_eq!(fmi2EnterEventMode(c), OK);
        assert_eq!(fmi2NewDiscreteStates(c, &mut info), OK);
        assert_eq!(info.valuesOfContinuousStatesChanged, 1);
        assert_eq!(fmi2EnterContinuousTimeMode(c), OK);
        assert_eq!(fmi2GetContinuousStates(c, read.as_mut_ptr(), n), OK);
        assert!((read[4] - (1.0 - 0.05)).abs() < 1e-12, "E_loss {}", read[4]);
        assert_eq!(
            (&read[..4], &read[5..]),
            (&x[..4], &x[5..]),
            "the others as they were"
        );
        assert_eq!(fmi2GetEventIndicators(c, z.as_mut_ptr(), z.len()), OK);
        assert!(z.iter().all(|&z| z > 0.0), "{z:?}");
        let x = read.clone();
        let mut dx = vec![f64::NAN; n];
        assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), n), OK);
        assert_eq!(get_reals_of(dog(), c, &ders), dx, "the der(...) variables");
        assert_eq!((dx[0], dx[1]), (x[2], x[3]), "der(phi) = w");
        // docs/design/dog.md section 4: spring and damper, k eps + C w = 1e7 1e-4 + 100 2 =
        // 1200 N.m on the ring (the hub receives -1200), J = 0.01 each.
        let tau = get_reals_of(dog(), c, &["tau"])[0];
        assert!((tau + 1200.0).abs() < 1e-9, "tau = {tau}");
        assert!((dx[2] - 1200.0 / 0.01).abs() < 1e-6 && (dx[3] + 1200.0 / 0.01).abs() < 1e-6);
        // The damper's power C w^2 = 400 W and the tooth friction's on the moving linkage.
        assert!(dx[4] > 400.0 && dx[6] > 0.0, "{dx:?}");
        assert_eq!(dx[5], 0.0, "no thermal mass");
        // Its FMU state through its bytes: taken here, the states changed, restored: the
        // states, the contact regime and so the derivatives as they were.
        let mut state: fmi2FMUstate = ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), OK);
        let mut size = 0;
        assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), OK);
        let mut bytes = vec![0 as fmi2Byte; size];
        assert_eq!(
            fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size),
            OK
        );
        assert_eq!(fmi2FreeFMUstate(c, &mut state), OK);
        let apart = [0.0, 0.0, 10.0, 20.0, 0.0, 300.0, 0.001];
        assert_eq!(fmi2SetContinuousStates(c, apart.as_ptr(), n), OK);
        assert_eq!(
            fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut state),
            OK
        );
        assert_eq!(fmi2SetFMUstate(c, state), OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut state), OK);
        assert_eq!(fmi2GetContinuousStates(c, read.as_mut_ptr(), n), OK);
        assert_eq!(read, x, "the states restored");
        let mut again = vec![f64::NAN; n];
        assert_eq!(fmi2GetDerivatives(c, again.as_mut_ptr(), n), OK);
        assert_eq!(again, dx, "the derivatives restored");
        fmi2FreeInstance(c);
    }
}

#[test]
fn a_state_of_the_other_interface_is_refused_not_fatal() {
    // A terminated Co-Simulation Dog with the backlash model keeps its model, the exact event
    // loop, in its FMU state; a Model Exchange instance (whose backlash model is an ODE)
    // refuses it with a message, in a state both interfaces have.
    let dog = dog();
    let cb = common::callbacks(false);
    let model = vr_of(dog, "torque_transmission_model");
    // SAFETY: valid callbacks (living across the instances), a writable state slot, live
    // instances freed at the end.
    unsafe {
        let cs = instantiate(dog, &cb, fmi2Type_fmi2CoSimulation);
        assert_eq!(fmi2SetupExperiment(cs, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(cs), OK);
        assert_eq!(fmi2SetInteger(cs, &model, 1, &3), OK);
        assert_eq!(fmi2ExitInitializationMode(cs), OK);
        assert_eq!(fmi2DoStep(cs, 0.0, 1e-3, 1), OK);
        assert_eq!(fmi2Terminate(cs), OK);
        let mut state: fmi2FMUstate = ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(cs, &mut state), OK);
        let me = instantiate(dog, &cb, fmi2Type_fmi2ModelExchange);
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
