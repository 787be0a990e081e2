//! API tests against the real shared library (`libclutch_fmu.so` of this test profile),
//! loaded with fmi-sys's bindgen loader and called as an importer would: the calling
//! sequence, argument checks, value reference rules, independence of instances, reset,
//! logging, and the exported symbols.
//!
//! Every error case asserts both the returned status and the logged message naming the
//! function. Instance names are unique per test so that tests run in parallel.

mod common;

use std::ffi::{CStr, CString};
use std::ptr;

use clutch_fmu::instance::Model;
use clutch_fmu::models::MODELS;
use clutch_fmu::models::dog::Dog;
use clutch_fmu::variables::units::RAD_S_PER_RPM;
use clutch_fmu::variables::{BaseType, Causality, value_references_of};
use common::*;
use fmi_sys::fmi2::*;

/// Outputs recorded per step in the comparisons.
const OUTPUTS: [&str; 6] = ["w_B", "w_F", "phi_B", "phi_F", "tau", "E_loss"];

/// Runs `steps` steps of `h` from the FMU's current time, recording [`OUTPUTS`] after each.
fn run(fmu: &Fmu, t0: f64, h: f64, steps: usize) -> (f64, Vec<Vec<f64>>) {
    let mut t = t0;
    let mut samples = Vec::with_capacity(steps);
    for _ in 0..steps {
        assert_eq!(fmu.do_step(t, h), OK, "{:?}", fmu.texts());
        t += h;
        samples.push(fmu.reals(&OUTPUTS));
    }
    (t, samples)
}

// ---------------------------------------------------------------------------------------------
// Binary

#[test]
fn version_and_types_platform() {
    // SAFETY: both return static C strings.
    unsafe {
        assert_eq!(c_string(lib().fmi2GetVersion()), "2.0");
        assert_eq!(c_string(lib().fmi2GetTypesPlatform()), "default");
        // Static: the same pointer on every call.
        assert_eq!(lib().fmi2GetVersion(), lib().fmi2GetVersion());
    }
}

// ---------------------------------------------------------------------------------------------
// fmi2Instantiate

#[test]
fn instantiate_rejects_a_wrong_guid() {
    let name = CString::new("api-wrong-guid").unwrap();
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let cb = callbacks(true);
    // SAFETY: valid strings and callbacks.
    let c = unsafe {
        instantiate_raw(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            wrong.as_ptr(),
            &*cb,
            false,
        )
    };
    assert!(c.is_null());
    assert_error_logged(
        "api-wrong-guid",
        "fmi2Instantiate",
        "fmuGUID = \"{00000000-0000-0000-0000-000000000000}\" does not match the GUID",
    );
    // The message tells the GUID of every model of the binary.
    for m in MODELS {
        let known = format!("{}: \"{}\"", m.identifier(), m.guid());
        assert_logged("api-wrong-guid", &known);
    }
}

#[test]
fn every_registered_guid_instantiates_its_model() {
    // One binary serves every FMU: the GUID in modelDescription.xml selects the model. The
    // instance has that model's variables: each output reads with the getter of its type,
    // and the value reference past the last is unknown.
    let lib = lib();
    for m in MODELS {
        let name = format!("api-registered-{}", m.identifier());
        let guid = CString::new(m.guid()).unwrap();
        let fmu = Fmu::with_guid(&name, &guid);
        let variables = m.variables();
        let outputs = |base| value_references_of(&variables, Causality::Output, base);
        let (reals, ints, bools) = (
            outputs(BaseType::Real),
            outputs(BaseType::Integer),
            outputs(BaseType::Boolean),
        );
        let past = u32::try_from(variables.len()).unwrap();
        let mut r = vec![0.0; reals.len()];
        let mut i = vec![0; ints.len()];
        let mut b = vec![0; bools.len()];
        // SAFETY: a live instance; buffers of the lengths passed.
        unsafe {
            assert_eq!(lib.fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(lib.fmi2EnterInitializationMode(fmu.c), OK);
            assert_eq!(lib.fmi2ExitInitializationMode(fmu.c), OK, "{name}");
            assert_eq!(lib.fmi2DoStep(fmu.c, 0.0, 1e-3, 1), OK, "{name}");
            let s = lib.fmi2GetReal(fmu.c, reals.as_ptr(), reals.len(), r.as_mut_ptr());
            assert_eq!(s, OK, "{name}");
            let s = lib.fmi2GetInteger(fmu.c, ints.as_ptr(), ints.len(), i.as_mut_ptr());
            assert_eq!(s, OK, "{name}");
            let s = lib.fmi2GetBoolean(fmu.c, bools.as_ptr(), bools.len(), b.as_mut_ptr());
            assert_eq!(s, OK, "{name}");
            assert_eq!(lib.fmi2GetReal(fmu.c, &past, 1, r.as_mut_ptr()), ERROR);
        }
        assert!(r.iter().all(|x| x.is_finite()), "{name}: {r:?}");
        fmu.assert_error(
            "fmi2GetReal",
            &format!("value reference {past} does not exist"),
        );
    }
}

#[test]
fn the_dog_guid_instantiates_the_dog_clutch() {
    // The GUID of Dog.xml selects the Dog model.
    let name = CString::new("api-dog").unwrap();
    let dog = CString::new(Dog::description().guid.as_str()).unwrap();
    let cb = callbacks(true);
    // SAFETY: valid strings and callbacks; the instance is freed below.
    unsafe {
        let c = instantiate_raw(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            dog.as_ptr(),
            &*cb,
            false,
        );
        assert!(!c.is_null(), "{:?}", messages("api-dog"));
        assert_eq!(lib().fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(lib().fmi2EnterInitializationMode(c), OK);
        assert_eq!(lib().fmi2ExitInitializationMode(c), OK);
        assert_eq!(lib().fmi2DoStep(c, 0.0, 1e-3, 1), OK);
        // The default Dog run engages at once.
        let vrs = Dog::description().table.value_references();
        let mut engaged: fmi2Boolean = 0;
        assert_eq!(
            lib().fmi2GetBoolean(c, &vrs["engaged"], 1, &mut engaged),
            OK
        );
        assert_eq!(engaged, 1);
        lib().fmi2FreeInstance(c);
    }
}

#[test]
fn instantiate_rejects_a_null_guid() {
    let name = CString::new("api-null-guid").unwrap();
    let cb = callbacks(true);
    // SAFETY: valid strings and callbacks; the GUID is NULL on purpose.
    let c = unsafe {
        instantiate_raw(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            ptr::null(),
            &*cb,
            false,
        )
    };
    assert!(c.is_null());
    assert_error_logged("api-null-guid", "fmi2Instantiate", "fmuGUID is NULL");
}

#[test]
fn instantiate_offers_model_exchange_where_the_description_does() {
    let cb = callbacks(true);
    let dog = CString::new(clutch_fmu::models::find("Dog").unwrap().guid()).unwrap();
    let cone = guid();
    // SAFETY: valid strings and callbacks.
    let instantiate = |name: &CStr, fmu_type, g: &CStr| unsafe {
        instantiate_raw(name.as_ptr(), fmu_type, g.as_ptr(), &*cb, false)
    };
    let me = fmi2Type_fmi2ModelExchange;
    assert!(instantiate(c"api-me-type", 7, &cone).is_null());
    assert_error_logged(
        "api-me-type",
        "fmi2Instantiate",
        "fmuType = 7 is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)",
    );
    for (name, guid) in [(c"api-me-cone", &cone), (c"api-me-dog", &dog)] {
        let c = instantiate(name, me, guid);
        assert!(!c.is_null());
        // SAFETY: a live instance, not used afterwards.
        unsafe { lib().fmi2FreeInstance(c) };
    }
}

#[test]
fn instantiate_rejects_null_and_empty_names_and_null_callbacks() {
    let g = guid();
    let cb = callbacks(true);
    // SAFETY: valid GUID and callbacks; the name is NULL on purpose.
    let c = unsafe {
        instantiate_raw(
            ptr::null(),
            fmi2Type_fmi2CoSimulation,
            g.as_ptr(),
            &*cb,
            false,
        )
    };
    assert!(c.is_null());
    // Without a name the message comes under the function's name.
    assert_error_logged("fmi2Instantiate", "fmi2Instantiate", "instanceName is NULL");
    // SAFETY: as above, with an empty name.
    let c = unsafe {
        instantiate_raw(
            c"".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            g.as_ptr(),
            &*cb,
            false,
        )
    };
    assert!(c.is_null());
    assert_error_logged(
        "fmi2Instantiate",
        "fmi2Instantiate",
        "instanceName is empty",
    );
    // No callback structure at all: NULL, and nothing to crash on.
    // SAFETY: valid strings; the callbacks are NULL on purpose.
    let c = unsafe {
        instantiate_raw(
            c"api-null-callbacks".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            g.as_ptr(),
            ptr::null(),
            false,
        )
    };
    assert!(c.is_null());
}

#[test]
fn instantiate_accepts_any_resource_location() {
    let g = guid();
    let cb = callbacks(true);
    for (i, location) in [
        None,
        Some("file:///tmp/cone/resources/"),
        Some("file:///tmp/cone/resources"),
        Some("file:/tmp/cone%20dir/resources"),
        Some("not a URI at all"),
    ]
    .into_iter()
    .enumerate()
    {
        let name = CString::new(format!("api-resources-{i}")).unwrap();
        let loc = location.map(|l| CString::new(l).unwrap());
        // SAFETY: valid strings and callbacks.
        let c = unsafe {
            lib().fmi2Instantiate(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                g.as_ptr(),
                loc.as_ref().map_or(ptr::null(), |l| l.as_ptr()),
                &*cb,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "resource location {location:?}");
        // SAFETY: the instance just created.
        unsafe { lib().fmi2FreeInstance(c) };
    }
}

// ---------------------------------------------------------------------------------------------
// Calling sequence

/// The state a test puts an instance into before the call under test.
#[derive(Clone, Copy, Debug)]
enum At {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
}

fn instance_at(name: &str, at: At) -> Fmu {
    let fmu = Fmu::new(name);
    match at {
        At::Instantiated => {}
        At::InitializationMode => {
            assert_eq!(fmu.setup(0.0, None), OK);
            assert_eq!(fmu.enter_init(), OK);
        }
        At::StepComplete => fmu.init(),
        At::Terminated => {
            fmu.init();
            assert_eq!(fmu.terminate(), OK);
        }
    }
    fmu
}

#[test]
fn illegal_call_sequences_are_errors_naming_function_and_state() {
    type Call = fn(&Fmu) -> fmi2Status;
    let cases: [(&str, At, Call, &str); 14] = [
        (
            "fmi2DoStep",
            At::Instantiated,
            |f| f.do_step(0.0, 1e-3),
            "Instantiated",
        ),
        (
            "fmi2DoStep",
            At::InitializationMode,
            |f| f.do_step(0.0, 1e-3),
            "InitializationMode",
        ),
        (
            "fmi2DoStep",
            At::Terminated,
            |f| f.do_step(0.0, 1e-3),
            "Terminated",
        ),
        (
            "fmi2SetupExperiment",
            At::InitializationMode,
            |f| f.setup(0.0, None),
            "InitializationMode",
        ),
        (
            "fmi2SetupExperiment",
            At::StepComplete,
            |f| f.setup(0.0, None),
            "StepComplete",
        ),
        (
            "fmi2EnterInitializationMode",
            At::InitializationMode,
            Fmu::enter_init,
            "InitializationMode",
        ),
        (
            "fmi2ExitInitializationMode",
            At::Instantiated,
            Fmu::exit_init,
            "Instantiated",
        ),
        (
            "fmi2ExitInitializationMode",
            At::StepComplete,
            Fmu::exit_init,
            "StepComplete",
        ),
        (
            "fmi2Terminate",
            At::Instantiated,
            Fmu::terminate,
            "Instantiated",
        ),
        (
            "fmi2Terminate",
            At::InitializationMode,
            Fmu::terminate,
            "InitializationMode",
        ),
        (
            "fmi2CancelStep",
            At::StepComplete,
            // SAFETY: a live instance.
            |f| unsafe { lib().fmi2CancelStep(f.c) },
            "StepComplete",
        ),
        (
            "fmi2CancelStep",
            At::Instantiated,
            // SAFETY: a live instance.
            |f| unsafe { lib().fmi2CancelStep(f.c) },
            "Instantiated",
        ),
        (
            "fmi2GetReal",
            At::Instantiated,
            |f| f.get_real_vrs(&[vr("w_B")]).0,
            "Instantiated",
        ),
        (
            "fmi2SetReal",
            At::Terminated,
            |f| f.set_real("tau_B", 1.0),
            "Terminated",
        ),
    ];
    for (i, (function, at, call, state)) in cases.into_iter().enumerate() {
        let fmu = instance_at(&format!("api-illegal-{i}"), at);
        assert_eq!(call(&fmu), ERROR, "{function} in {at:?}");
        fmu.assert_error(function, &format!("illegal call in state {state}"));
    }
    // CancelStep says why it is never allowed.
    assert_logged("api-illegal-10", "allowed in no state");
}

#[test]
fn an_illegal_call_leaves_the_state_unchanged() {
    let fmu = Fmu::new("api-illegal-keeps-state");
    fmu.init();
    assert_eq!(fmu.exit_init(), ERROR);
    fmu.assert_error(
        "fmi2ExitInitializationMode",
        "illegal call in state StepComplete",
    );
    // Still in StepComplete: stepping goes on.
    assert_eq!(fmu.do_step(0.0, 1e-3), OK);
    assert_eq!(fmu.terminate(), OK);
    // Terminated: values stay readable, the status too.
    assert!(fmu.real("w_B").is_finite());
    assert_eq!(fmu.last_successful_time(), (OK, 1e-3));
}

#[test]
fn null_instance_handle_is_an_error_without_crash() {
    let c: fmi2Component = ptr::null_mut();
    let lib = lib();
    let vr = [0u32];
    let mut real = [0.0];
    let mut int = [0];
    let mut boolean = [0];
    let mut string: [fmi2String; 1] = [ptr::null()];
    let mut state: fmi2FMUstate = ptr::null_mut();
    let mut size = 0usize;
    let mut status = OK;
    let mut event_info = fmi2EventInfo::default();
    let (mut enter, mut terminate) = (0, 0);
    // SAFETY: every call passes a NULL instance, which the FMU must reject.
    let results = unsafe {
        [
            lib.fmi2SetDebugLogging(c, 1, 0, ptr::null()),
            lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
            lib.fmi2EnterInitializationMode(c),
            lib.fmi2ExitInitializationMode(c),
            lib.fmi2Terminate(c),
            lib.fmi2Reset(c),
            lib.fmi2GetReal(c, vr.as_ptr(), 1, real.as_mut_ptr()),
            lib.fmi2GetInteger(c, vr.as_ptr(), 1, int.as_mut_ptr()),
            lib.fmi2GetBoolean(c, vr.as_ptr(), 1, boolean.as_mut_ptr()),
            lib.fmi2GetString(c, vr.as_ptr(), 1, string.as_mut_ptr()),
            lib.fmi2SetReal(c, vr.as_ptr(), 1, real.as_ptr()),
            lib.fmi2SetInteger(c, vr.as_ptr(), 1, int.as_ptr()),
            lib.fmi2SetBoolean(c, vr.as_ptr(), 1, boolean.as_ptr()),
            lib.fmi2SetString(c, vr.as_ptr(), 1, string.as_ptr()),
            lib.fmi2GetFMUstate(c, &mut state),
            lib.fmi2SetFMUstate(c, state),
            lib.fmi2FreeFMUstate(c, &mut state),
            lib.fmi2SerializedFMUstateSize(c, state, &mut size),
            lib.fmi2SerializeFMUstate(c, state, ptr::null_mut(), 0),
            lib.fmi2DeSerializeFMUstate(c, ptr::null(), 0, &mut state),
            lib.fmi2GetDirectionalDerivative(
                c,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null(),
                ptr::null_mut(),
            ),
            lib.fmi2EnterEventMode(c),
            lib.fmi2NewDiscreteStates(c, &mut event_info),
            lib.fmi2EnterContinuousTimeMode(c),
            lib.fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut terminate),
            lib.fmi2SetTime(c, 0.0),
            lib.fmi2SetContinuousStates(c, real.as_ptr(), 1),
            lib.fmi2GetDerivatives(c, real.as_mut_ptr(), 1),
            lib.fmi2GetEventIndicators(c, real.as_mut_ptr(), 1),
            lib.fmi2GetContinuousStates(c, real.as_mut_ptr(), 1),
            lib.fmi2GetNominalsOfContinuousStates(c, real.as_mut_ptr(), 1),
            lib.fmi2SetRealInputDerivatives(c, vr.as_ptr(), 1, int.as_ptr(), real.as_ptr()),
            lib.fmi2GetRealOutputDerivatives(c, vr.as_ptr(), 1, int.as_ptr(), real.as_mut_ptr()),
            lib.fmi2DoStep(c, 0.0, 1e-3, 1),
            lib.fmi2CancelStep(c),
            lib.fmi2GetStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut status),
            lib.fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, real.as_mut_ptr()),
            lib.fmi2GetIntegerStatus(c, fmi2StatusKind_fmi2DoStepStatus, int.as_mut_ptr()),
            lib.fmi2GetBooleanStatus(c, fmi2StatusKind_fmi2Terminated, boolean.as_mut_ptr()),
            lib.fmi2GetStringStatus(c, fmi2StatusKind_fmi2PendingStatus, string.as_mut_ptr()),
        ]
    };
    for (i, r) in results.iter().enumerate() {
        assert_eq!(*r, ERROR, "call {i} with a NULL instance");
    }
    // fmi2FreeInstance(NULL) is fine.
    // SAFETY: NULL is allowed.
    unsafe { lib.fmi2FreeInstance(ptr::null_mut()) };
}

#[test]
fn free_instance_works_in_every_state() {
    for (i, at) in [
        At::Instantiated,
        At::InitializationMode,
        At::StepComplete,
        At::Terminated,
    ]
    .into_iter()
    .enumerate()
    {
        drop(instance_at(&format!("api-free-{i}"), at));
    }
    // And in Error.
    let fmu = Fmu::new("api-free-error");
    assert_eq!(fmu.set_real("mu_static", 0.1), OK);
    assert_eq!(fmu.setup(0.0, None), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.exit_init(), ERROR);
    drop(fmu);
}

// ---------------------------------------------------------------------------------------------
// Arguments

#[test]
fn null_with_zero_length_is_ok_for_get_and_set() {
    let fmu = instance_at("api-null-zero", At::StepComplete);
    let lib = lib();
    // SAFETY: zero-length arrays may be NULL.
    let results = unsafe {
        [
            lib.fmi2GetReal(fmu.c, ptr::null(), 0, ptr::null_mut()),
            lib.fmi2GetInteger(fmu.c, ptr::null(), 0, ptr::null_mut()),
            lib.fmi2GetBoolean(fmu.c, ptr::null(), 0, ptr::null_mut()),
            lib.fmi2GetString(fmu.c, ptr::null(), 0, ptr::null_mut()),
            lib.fmi2SetReal(fmu.c, ptr::null(), 0, ptr::null()),
            lib.fmi2SetInteger(fmu.c, ptr::null(), 0, ptr::null()),
            lib.fmi2SetBoolean(fmu.c, ptr::null(), 0, ptr::null()),
            lib.fmi2SetString(fmu.c, ptr::null(), 0, ptr::null()),
            lib.fmi2SetDebugLogging(fmu.c, 0, 0, ptr::null()),
        ]
    };
    assert_eq!(results, [OK; 9], "{:?}", fmu.texts());
    assert!(fmu.texts().is_empty(), "{:?}", fmu.texts());
}

#[test]
fn null_with_nonzero_length_is_an_error_naming_the_argument() {
    let fmu = instance_at("api-null-nonzero", At::StepComplete);
    let lib = lib();
    let vr = [vr("w_B")];
    let ivr = [common::vr("mode")];
    let bvr = [common::vr("locked")];
    let mut real = [0.0];
    let mut int = [0];
    let mut boolean = [0];
    let mut string: [fmi2String; 1] = [ptr::null()];
    type Case<'a> = (&'a str, &'a str, fmi2Status);
    // SAFETY: NULL arrays with n = 1, which the FMU must reject before reading them.
    let cases: [Case; 16] = unsafe {
        [
            (
                "fmi2GetReal",
                "vr is NULL but its length is 1",
                lib.fmi2GetReal(fmu.c, ptr::null(), 1, real.as_mut_ptr()),
            ),
            (
                "fmi2GetReal",
                "value is NULL but its length is 1",
                lib.fmi2GetReal(fmu.c, vr.as_ptr(), 1, ptr::null_mut()),
            ),
            (
                "fmi2GetInteger",
                "vr is NULL",
                lib.fmi2GetInteger(fmu.c, ptr::null(), 1, int.as_mut_ptr()),
            ),
            (
                "fmi2GetInteger",
                "value is NULL",
                lib.fmi2GetInteger(fmu.c, ivr.as_ptr(), 1, ptr::null_mut()),
            ),
            (
                "fmi2GetBoolean",
                "vr is NULL",
                lib.fmi2GetBoolean(fmu.c, ptr::null(), 1, boolean.as_mut_ptr()),
            ),
            (
                "fmi2GetBoolean",
                "value is NULL",
                lib.fmi2GetBoolean(fmu.c, bvr.as_ptr(), 1, ptr::null_mut()),
            ),
            (
                "fmi2GetString",
                "vr is NULL",
                lib.fmi2GetString(fmu.c, ptr::null(), 1, string.as_mut_ptr()),
            ),
            (
                "fmi2GetString",
                "value is NULL",
                lib.fmi2GetString(fmu.c, vr.as_ptr(), 1, ptr::null_mut()),
            ),
            (
                "fmi2SetReal",
                "vr is NULL",
                lib.fmi2SetReal(fmu.c, ptr::null(), 1, real.as_ptr()),
            ),
            (
                "fmi2SetReal",
                "value is NULL",
                lib.fmi2SetReal(fmu.c, [common::vr("tau_B")].as_ptr(), 1, ptr::null()),
            ),
            (
                "fmi2SetInteger",
                "vr is NULL",
                lib.fmi2SetInteger(fmu.c, ptr::null(), 1, int.as_ptr()),
            ),
            (
                "fmi2SetBoolean",
                "vr is NULL",
                lib.fmi2SetBoolean(fmu.c, ptr::null(), 1, boolean.as_ptr()),
            ),
            (
                "fmi2SetString",
                "vr is NULL",
                lib.fmi2SetString(fmu.c, ptr::null(), 1, string.as_ptr()),
            ),
            (
                "fmi2SetDebugLogging",
                "categories is NULL but its length is 2",
                lib.fmi2SetDebugLogging(fmu.c, 1, 2, ptr::null()),
            ),
            (
                "fmi2GetRealStatus",
                "value is NULL",
                lib.fmi2GetRealStatus(
                    fmu.c,
                    fmi2StatusKind_fmi2LastSuccessfulTime,
                    ptr::null_mut(),
                ),
            ),
            (
                "fmi2GetBooleanStatus",
                "value is NULL",
                lib.fmi2GetBooleanStatus(fmu.c, fmi2StatusKind_fmi2Terminated, ptr::null_mut()),
            ),
        ]
    };
    for (function, needle, status) in cases {
        assert_eq!(status, ERROR, "{function}: {needle}");
        fmu.assert_error(function, needle);
    }
    // A NULL entry in the category list.
    let list: [fmi2String; 2] = [c"logEvents".as_ptr(), ptr::null()];
    // SAFETY: a two-element list.
    let status = unsafe { lib.fmi2SetDebugLogging(fmu.c, 1, 2, list.as_ptr()) };
    assert_eq!(status, ERROR);
    fmu.assert_error("fmi2SetDebugLogging", "categories[1] is NULL");
    // None of these broke the instance.
    assert_eq!(fmu.do_step(0.0, 1e-3), OK);
}

#[test]
fn unknown_value_references_are_errors_naming_them() {
    let fmu = instance_at("api-unknown-vr", At::StepComplete);
    let bad = vr_count() + 1000;
    let needle = format!("value reference {bad} does not exist");
    assert_eq!(fmu.get_real_vrs(&[bad]).0, ERROR);
    fmu.assert_error("fmi2GetReal", &needle);
    assert_eq!(fmu.get_integer_vrs(&[bad]).0, ERROR);
    fmu.assert_error("fmi2GetInteger", &needle);
    assert_eq!(fmu.get_boolean_vrs(&[bad]).0, ERROR);
    fmu.assert_error("fmi2GetBoolean", &needle);
    assert_eq!(fmu.set_real_vrs(&[bad], &[1.0]), ERROR);
    fmu.assert_error("fmi2SetReal", &needle);
    // The first value reference past the end, and u32::MAX.
    let end = vr_count();
    assert_eq!(fmu.get_real_vrs(&[end]).0, ERROR);
    fmu.assert_error(
        "fmi2GetReal",
        &format!("value reference {end} does not exist"),
    );
    assert_eq!(fmu.get_real_vrs(&[u32::MAX]).0, ERROR);
    fmu.assert_error(
        "fmi2GetReal",
        &format!("value reference {} does not exist", u32::MAX),
    );
    let mut s: [fmi2String; 1] = [ptr::null()];
    // SAFETY: one-element buffers.
    let status = unsafe { lib().fmi2GetString(fmu.c, &bad, 1, s.as_mut_ptr()) };
    assert_eq!(status, ERROR);
    fmu.assert_error("fmi2GetString", &needle);

    // One bad reference among good ones: error, and nothing is written or set.
    let (status, values) = fmu.get_real_vrs(&[vr("w_B"), bad]);
    assert_eq!(status, ERROR);
    assert!(
        values.iter().all(|v| v.is_nan()),
        "nothing written: {values:?}"
    );
    let tau_b = fmu.real("tau_B");
    assert_eq!(fmu.set_real_vrs(&[vr("tau_B"), bad], &[7.0, 1.0]), ERROR);
    assert_eq!(fmu.real("tau_B").to_bits(), tau_b.to_bits(), "nothing set");
}

#[test]
fn wrong_type_value_references_are_errors_naming_the_variable() {
    let fmu = instance_at("api-wrong-type", At::StepComplete);
    let (w_b, mode, locked, j_b) = (vr("w_B"), vr("mode"), vr("locked"), vr("J_B"));
    assert_eq!(fmu.get_integer_vrs(&[w_b]).0, ERROR);
    fmu.assert_error(
        "fmi2GetInteger",
        &format!("value reference {w_b} is w_B, a variable of type Real; use fmi2GetReal"),
    );
    assert_eq!(fmu.get_boolean_vrs(&[w_b]).0, ERROR);
    fmu.assert_error(
        "fmi2GetBoolean",
        &format!("value reference {w_b} is w_B, a variable of type Real"),
    );
    assert_eq!(fmu.get_real_vrs(&[mode]).0, ERROR);
    fmu.assert_error(
        "fmi2GetReal",
        &format!("value reference {mode} is mode, a variable of type Integer"),
    );
    assert_eq!(fmu.get_real_vrs(&[locked]).0, ERROR);
    fmu.assert_error(
        "fmi2GetReal",
        &format!("value reference {locked} is locked, a variable of type Boolean"),
    );
    // An enumeration is read with fmi2GetInteger, not fmi2GetBoolean.
    assert_eq!(fmu.get_boolean_vrs(&[vr("initial_state")]).0, ERROR);
    fmu.assert_error("fmi2GetBoolean", "is initial_state, a");
    // SAFETY: one-element buffers.
    let status = unsafe { lib().fmi2SetInteger(fmu.c, &j_b, 1, &3) };
    assert_eq!(status, ERROR);
    fmu.assert_error(
        "fmi2SetInteger",
        &format!("value reference {j_b} is J_B, a variable of type Real; use fmi2SetReal"),
    );
    let mut s: [fmi2String; 1] = [ptr::null()];
    // SAFETY: one-element buffers.
    let status = unsafe { lib().fmi2GetString(fmu.c, &w_b, 1, s.as_mut_ptr()) };
    assert_eq!(status, ERROR);
    fmu.assert_error(
        "fmi2GetString",
        &format!("value reference {w_b} is w_B, a variable of type Real"),
    );
    let v: [fmi2String; 1] = [c"x".as_ptr()];
    let tau_b = vr("tau_B");
    // SAFETY: one-element buffers.
    let status = unsafe { lib().fmi2SetString(fmu.c, &tau_b, 1, v.as_ptr()) };
    assert_eq!(status, ERROR);
    fmu.assert_error(
        "fmi2SetString",
        &format!("value reference {tau_b} is tau_B, a variable of type Real; use fmi2SetReal"),
    );
    // The right functions work.
    assert_eq!(fmu.get_integer_vrs(&[mode, vr("initial_state")]).0, OK);
    assert_eq!(fmu.get_boolean_vrs(&[locked, vr("engaged")]).0, OK);
}

// ---------------------------------------------------------------------------------------------
// Variable rules by state

#[test]
fn fixed_parameters_only_before_initialization_tunables_and_inputs_after() {
    let fmu = Fmu::new("api-causality");
    // Before initialization everything but outputs may be set.
    assert_eq!(fmu.set_real("J_B", 0.06), OK);
    assert_eq!(fmu.set_integer("initial_state", 1), OK);
    assert_eq!(fmu.set_real("w_B", 1.0), ERROR);
    fmu.assert_error(
        "fmi2SetReal",
        &format!(
            "w_B (value reference {}) is an output and cannot be set",
            vr("w_B")
        ),
    );
    fmu.init();
    assert_eq!(fmu.real("J_B"), 0.06);

    // A fixed parameter after initialization: error, unchanged.
    assert_eq!(fmu.set_real("J_B", 0.07), ERROR);
    fmu.assert_error(
        "fmi2SetReal",
        &format!("J_B (value reference {}) is a fixed parameter", vr("J_B")),
    );
    assert_eq!(fmu.real("J_B"), 0.06);
    assert_eq!(fmu.set_integer("initial_state", 2), ERROR);
    fmu.assert_error("fmi2SetInteger", "initial_state (value reference");
    // An output: error.
    assert_eq!(fmu.set_real("w_F", 1.0), ERROR);
    fmu.assert_error("fmi2SetReal", "w_F (value reference");
    // A tunable parameter and an input: accepted.
    assert_eq!(fmu.set_real("mu_static", 0.4), OK, "{:?}", fmu.texts());
    assert_eq!(fmu.real("mu_static"), 0.4);
    assert_eq!(fmu.set_real("tau_B", 3.0), OK, "{:?}", fmu.texts());
    assert_eq!(fmu.real("tau_B"), 3.0);
    assert_eq!(fmu.do_step(0.0, 1e-3), OK);
    // An invalid tunable value: rejected as a whole, nothing changed.
    assert_eq!(
        fmu.set_real_vrs(&[vr("tau_B"), vr("mu_static")], &[9.0, 0.1]),
        ERROR
    );
    fmu.assert_error(
        "fmi2SetReal",
        "rejected, nothing changed: mu_static (0.1) must be greater than mu_kinetic (0.3)",
    );
    assert_eq!(fmu.reals(&["tau_B", "mu_static"]), [3.0, 0.4]);
    // A fixed parameter among valid values: the whole call is rejected.
    assert_eq!(
        fmu.set_real_vrs(&[vr("tau_B"), vr("J_F")], &[9.0, 0.5]),
        ERROR
    );
    assert_eq!(fmu.real("tau_B"), 3.0);
}

#[test]
fn a_tuned_parameter_acts_from_the_next_step() {
    // Lower kinetic friction after 0.05 s: slower engagement than with the default.
    let tuned = Fmu::new("api-tune-a");
    let plain = Fmu::new("api-tune-b");
    tuned.init();
    plain.init();
    let (t, _) = run(&tuned, 0.0, 1e-3, 50);
    run(&plain, 0.0, 1e-3, 50);
    assert_eq!(tuned.reals(&OUTPUTS), plain.reals(&OUTPUTS));
    assert_eq!(tuned.set_real("mu_kinetic", 0.2), OK, "{:?}", tuned.texts());
    assert_eq!(tuned.do_step(t, 1e-3), OK);
    assert_eq!(plain.do_step(t, 1e-3), OK);
    let (tk_tuned, tk_plain) = (tuned.real("tau_K"), plain.real("tau_K"));
    assert!(
        (tk_tuned / tk_plain - 0.2 / 0.3).abs() < 1e-12,
        "{tk_tuned} vs {tk_plain}"
    );
}

// ---------------------------------------------------------------------------------------------
// Independence, reset

/// A run with instance-specific parameters: returns the outputs after each step.
fn engagement(fmu: &Fmu, j_f: f64, n: f64) -> Vec<Vec<f64>> {
    assert_eq!(fmu.set_real("J_F", j_f), OK);
    assert_eq!(fmu.set_real("N", n), OK);
    fmu.init();
    run(fmu, 0.0, 1e-3, 300).1
}

#[test]
fn two_instances_are_independent() {
    let a = Fmu::new("api-two-a");
    let b = Fmu::new("api-two-b");
    assert_eq!(a.set_real("J_F", 0.02), OK);
    assert_eq!(b.set_real("J_F", 0.03), OK);
    assert_eq!(b.set_real("N", 150.0), OK);
    a.init();
    b.init();
    let (mut ra, mut rb) = (Vec::new(), Vec::new());
    let h = 1e-3;
    let mut t = 0.0;
    for i in 0..300 {
        // Interleave, and step b first every other time.
        if i % 2 == 0 {
            assert_eq!(a.do_step(t, h), OK);
            assert_eq!(b.do_step(t, h), OK);
        } else {
            assert_eq!(b.do_step(t, h), OK);
            assert_eq!(a.do_step(t, h), OK);
        }
        t += h;
        ra.push(a.reals(&OUTPUTS));
        rb.push(b.reals(&OUTPUTS));
    }
    let alone_a = engagement(&Fmu::new("api-two-alone-a"), 0.02, 100.0);
    let alone_b = engagement(&Fmu::new("api-two-alone-b"), 0.03, 150.0);
    assert_eq!(bits(&ra), bits(&alone_a));
    assert_eq!(bits(&rb), bits(&alone_b));
    assert_ne!(bits(&ra), bits(&rb), "different parameters, different runs");
    // Both locked within the run, at different times.
    assert_eq!(a.get_boolean_vrs(&[vr("locked")]), (OK, vec![1]));
    assert_eq!(b.get_boolean_vrs(&[vr("locked")]), (OK, vec![1]));
}

#[test]
fn instances_in_parallel_threads_are_independent() {
    let alone = engagement(&Fmu::new("api-threads-alone"), 0.025, 120.0);
    let handles: Vec<_> = (0..4)
        .map(|i| {
            std::thread::spawn(move || {
                engagement(&Fmu::new(&format!("api-threads-{i}")), 0.025, 120.0)
            })
        })
        .collect();
    for h in handles {
        assert_eq!(bits(&h.join().unwrap()), bits(&alone));
    }
}

/// A run with a parameter set before initialization and an input change halfway.
fn scripted_run(fmu: &Fmu) -> Vec<Vec<f64>> {
    assert_eq!(fmu.set_real("J_B", 0.07), OK);
    assert_eq!(fmu.setup(0.0, Some(0.3)), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.set_real("tau_B", 2.0), OK);
    assert_eq!(fmu.exit_init(), OK);
    let (t, mut first) = run(fmu, 0.0, 1e-3, 100);
    assert_eq!(fmu.set_real("tau_B", -4.0), OK);
    assert_eq!(fmu.set_real("N", 80.0), OK);
    let (_, second) = run(fmu, t, 1e-3, 200);
    first.extend(second);
    first
}

#[test]
fn reset_then_rerun_is_bit_identical() {
    let fmu = Fmu::new("api-reset");
    let first = scripted_run(&fmu);
    assert_eq!(fmu.terminate(), OK);
    assert_eq!(fmu.reset(), OK, "{:?}", fmu.texts());
    // Back in Instantiated: getters are illegal, setup is allowed.
    assert_eq!(fmu.get_real_vrs(&[vr("w_B")]).0, ERROR);
    fmu.assert_error("fmi2GetReal", "illegal call in state Instantiated");
    // Start values are back (checked in initialization mode of a throw-away pass).
    assert_eq!(fmu.setup(0.0, None), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.reals(&["J_B", "tau_B", "N"]), [0.05, 0.0, 100.0]);
    assert_eq!(fmu.reset(), OK);
    let second = scripted_run(&fmu);
    assert_eq!(bits(&first), bits(&second));
    // Time restarted at 0: the second run ended where the first did.
    let (status, t) = fmu.last_successful_time();
    assert_eq!(status, OK);
    assert!((t - 0.3).abs() < 1e-12, "{t}");
    let fresh = scripted_run(&Fmu::new("api-reset-fresh"));
    assert_eq!(bits(&first), bits(&fresh));
}

#[test]
fn reset_from_the_error_state() {
    let fmu = Fmu::new("api-reset-error");
    // An invalid parameter fails initialization and leaves the instance in Error.
    assert_eq!(fmu.set_real("mu_static", 0.2), OK);
    assert_eq!(fmu.setup(0.0, None), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.exit_init(), ERROR);
    // In Error: stepping is illegal, reset recovers.
    assert_eq!(fmu.do_step(0.0, 1e-3), ERROR);
    fmu.assert_error("fmi2DoStep", "illegal call in state Error");
    assert_eq!(fmu.reset(), OK);
    fmu.init();
    let (_, rerun) = run(&fmu, 0.0, 1e-3, 50);
    let fresh = Fmu::new("api-reset-error-fresh");
    fresh.init();
    let (_, expected) = run(&fresh, 0.0, 1e-3, 50);
    assert_eq!(bits(&rerun), bits(&expected));
}

// ---------------------------------------------------------------------------------------------
// Logging

/// Everything that logs, through an instance without a logger callback: no crash.
#[test]
fn a_null_logger_never_crashes() {
    let g = guid();
    let cb = callbacks(false);
    // Failing instantiations.
    // SAFETY: valid strings and callbacks; bad arguments on purpose.
    unsafe {
        let bad = c"{not the guid}";
        assert!(
            instantiate_raw(
                c"api-nolog-0".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                bad.as_ptr(),
                &*cb,
                true
            )
            .is_null()
        );
        assert!(
            instantiate_raw(
                c"api-nolog-1".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                ptr::null(),
                &*cb,
                true
            )
            .is_null()
        );
        assert!(instantiate_raw(c"api-nolog-2".as_ptr(), 7, g.as_ptr(), &*cb, true).is_null());
        assert!(
            instantiate_raw(
                ptr::null(),
                fmi2Type_fmi2CoSimulation,
                g.as_ptr(),
                &*cb,
                true
            )
            .is_null()
        );
    }
    // Errors of every kind, with debug logging on (so that logAll and logEvents are tried).
    let fmu = Fmu::with("api-nolog", false, true);
    assert_eq!(fmu.do_step(0.0, 1e-3), ERROR);
    assert_eq!(fmu.set_real("mu_static", 0.1), OK);
    assert_eq!(fmu.setup(0.0, Some(1.0)), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(
        fmu.get_real_vrs(&[vr("w_B")]).0,
        ERROR,
        "outputs cannot be previewed"
    );
    assert_eq!(fmu.exit_init(), ERROR);
    assert_eq!(fmu.reset(), OK);
    fmu.init();
    // SAFETY: a live instance and valid buffers.
    unsafe {
        let lib = lib();
        assert_eq!(
            lib.fmi2SetDebugLogging(fmu.c, 1, 1, [c"nonsense".as_ptr()].as_ptr()),
            ERROR
        );
        assert_eq!(lib.fmi2SetDebugLogging(fmu.c, 1, 0, ptr::null()), OK);
        assert_eq!(lib.fmi2EnterEventMode(fmu.c), ERROR);
        assert_eq!(lib.fmi2GetFMUstate(fmu.c, ptr::null_mut()), ERROR);
        let mut state: fmi2FMUstate = ptr::null_mut();
        assert_eq!(lib.fmi2GetFMUstate(fmu.c, &mut state), OK);
        assert_eq!(lib.fmi2SetFMUstate(fmu.c, ptr::null_mut()), ERROR);
        assert_eq!(lib.fmi2FreeFMUstate(fmu.c, &mut state), OK);
        let mut status = OK;
        assert_eq!(
            lib.fmi2GetStatus(fmu.c, fmi2StatusKind_fmi2DoStepStatus, &mut status),
            DISCARD
        );
        assert_eq!(lib.fmi2CancelStep(fmu.c), ERROR);
    }
    assert_eq!(fmu.get_real_vrs(&[vr_count()]).0, ERROR);
    assert_eq!(fmu.set_real("J_B", 1.0), ERROR);
    assert_eq!(fmu.do_step(5.0, 1e-3), ERROR);
    assert_eq!(fmu.do_step(0.0, -1.0), ERROR);
    // The lock event (logged under logEvents) and per-step logAll messages.
    run(&fmu, 0.0, 1e-3, 300);
    assert_eq!(fmu.get_boolean_vrs(&[vr("locked")]), (OK, vec![1]));
    assert_eq!(fmu.set_real("N", f64::NAN), OK);
    assert_eq!(fmu.do_step(0.3, 1e-3), ERROR);
    assert!(fmu.texts().is_empty(), "no logger, no messages");
}

#[test]
fn percent_signs_in_the_instance_name_and_messages_come_back_intact() {
    let name = "api-percent 100% %s%n%x%%";
    let fmu = Fmu::new(name);
    assert_eq!(fmu.do_step(0.0, 1e-3), ERROR);
    let all = messages(name);
    assert!(!all.is_empty(), "messages arrive under the exact name");
    fmu.assert_error("fmi2DoStep", "illegal call in state Instantiated");
    // A `%` in a message's own text: an unknown category quoted back.
    // SAFETY: a live instance and a one-element list.
    let status =
        unsafe { lib().fmi2SetDebugLogging(fmu.c, 1, 1, [c"log%s%n%d".as_ptr()].as_ptr()) };
    assert_eq!(status, ERROR);
    fmu.assert_error("fmi2SetDebugLogging", "categories contains \"log%s%n%d\"");
    // And a failing fmi2Instantiate with such a name and GUID.
    let cname = CString::new("api-percent-guid %s%n").unwrap();
    let cb = callbacks(true);
    // SAFETY: valid strings and callbacks.
    let c = unsafe {
        instantiate_raw(
            cname.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            c"%s%n%s".as_ptr(),
            &*cb,
            false,
        )
    };
    assert!(c.is_null());
    assert_error_logged(
        "api-percent-guid %s%n",
        "fmi2Instantiate",
        "fmuGUID = \"%s%n%s\" does not match",
    );
}

#[test]
fn set_debug_logging_validates_category_names() {
    let fmu = Fmu::new("api-categories");
    let lib = lib();
    let known = [
        c"logEvents".as_ptr(),
        c"logStatusWarning".as_ptr(),
        c"logStatusError".as_ptr(),
        c"logAll".as_ptr(),
    ];
    // SAFETY: a live instance and lists of the given lengths.
    unsafe {
        assert_eq!(lib.fmi2SetDebugLogging(fmu.c, 1, 4, known.as_ptr()), OK);
        let bad = [c"logEvents".as_ptr(), c"logSomething".as_ptr()];
        assert_eq!(lib.fmi2SetDebugLogging(fmu.c, 1, 2, bad.as_ptr()), ERROR);
    }
    fmu.assert_error(
        "fmi2SetDebugLogging",
        "categories contains \"logSomething\", which is not a log category",
    );
}

#[test]
fn events_are_logged_when_debug_logging_is_on() {
    let fmu = Fmu::with("api-log-events", true, true);
    fmu.init();
    // Default parameters lock at about 0.164 s.
    run(&fmu, 0.0, 1e-3, 200);
    let lock: Vec<String> = fmu
        .texts()
        .into_iter()
        .filter(|m| m.contains("-> Locked"))
        .collect();
    assert_eq!(lock.len(), 1, "{lock:?}");
    assert!(lock[0].starts_with("t = 0.16"), "{}", lock[0]);
    // Off: no more info messages.
    let before = fmu.texts().len();
    // SAFETY: a live instance.
    let status = unsafe { lib().fmi2SetDebugLogging(fmu.c, 0, 0, ptr::null()) };
    assert_eq!(status, OK);
    run(&fmu, 0.2, 1e-3, 10);
    assert_eq!(fmu.texts().len(), before);
}

#[test]
fn a_category_list_restricts_logging_to_it() {
    let fmu = Fmu::with("api-log-only-events", true, true);
    let only = [c"logEvents".as_ptr()];
    // SAFETY: a live instance and a one-element list.
    let status = unsafe { lib().fmi2SetDebugLogging(fmu.c, 1, 1, only.as_ptr()) };
    assert_eq!(status, OK);
    fmu.init();
    run(&fmu, 0.0, 1e-3, 200);
    let texts = fmu.texts();
    assert!(texts.iter().any(|m| m.contains("-> Locked")), "{texts:?}");
    // Nothing but the events, the slip entering the velocity band and the lock (logAll's
    // per-step messages are off).
    assert_eq!(texts.len(), 2, "{texts:?}");
    assert!(
        texts[0].ends_with("|w| above w_tol -> |w| within w_tol"),
        "{texts:?}"
    );
    // Errors are still reported.
    assert_eq!(fmu.do_step(0.0, 1e-3), ERROR);
    fmu.assert_error("fmi2DoStep", "currentCommunicationPoint = 0");
}

#[test]
fn a_mode_change_at_the_start_is_logged() {
    // A Locked start whose static limit cannot hold: it unlocks during initialization.
    let fmu = Fmu::with("api-log-start-event", true, true);
    assert_eq!(fmu.set_integer("initial_state", 2), OK);
    assert_eq!(fmu.set_real("w_B_start", 100.0), OK);
    assert_eq!(fmu.set_real("w_F_start", 100.0), OK);
    assert_eq!(fmu.set_real("tau_B", 500.0), OK);
    fmu.init();
    let texts = fmu.texts();
    assert!(
        texts
            .iter()
            .any(|m| m.contains("t = 0: Locked -> Slipping-")),
        "{texts:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// Functions this FMU does not provide

#[test]
fn every_model_exchange_function_is_refused_in_a_co_simulation_instance() {
    let fmu = instance_at("api-model-exchange-fns", At::StepComplete);
    let lib = lib();
    let c = fmu.c;
    let mut x = [0.0; 4];
    let mut info = fmi2EventInfo::default();
    let (mut enter, mut terminate) = (0, 0);
    // SAFETY: a live instance and valid buffers.
    let results = unsafe {
        [
            ("fmi2EnterEventMode", lib.fmi2EnterEventMode(c)),
            (
                "fmi2NewDiscreteStates",
                lib.fmi2NewDiscreteStates(c, &mut info),
            ),
            (
                "fmi2EnterContinuousTimeMode",
                lib.fmi2EnterContinuousTimeMode(c),
            ),
            (
                "fmi2CompletedIntegratorStep",
                lib.fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut terminate),
            ),
            ("fmi2SetTime", lib.fmi2SetTime(c, 0.0)),
            (
                "fmi2SetContinuousStates",
                lib.fmi2SetContinuousStates(c, x.as_ptr(), 4),
            ),
            (
                "fmi2GetDerivatives",
                lib.fmi2GetDerivatives(c, x.as_mut_ptr(), 4),
            ),
            (
                "fmi2GetEventIndicators",
                lib.fmi2GetEventIndicators(c, x.as_mut_ptr(), 0),
            ),
            (
                "fmi2GetContinuousStates",
                lib.fmi2GetContinuousStates(c, x.as_mut_ptr(), 4),
            ),
            (
                "fmi2GetNominalsOfContinuousStates",
                lib.fmi2GetNominalsOfContinuousStates(c, x.as_mut_ptr(), 4),
            ),
        ]
    };
    for (function, status) in results {
        assert_eq!(status, ERROR, "{function}");
        fmu.assert_error(function, "illegal call in state StepComplete");
    }
    // The instance is unharmed.
    assert_eq!(fmu.do_step(0.0, 1e-3), OK);
}

#[test]
fn fmu_state_through_the_c_functions() {
    let fmu = instance_at("api-fmu-state", At::StepComplete);
    let lib = lib();
    let c = fmu.c;
    let (_, before) = run(&fmu, 0.0, 1e-3, 100);
    let mut state: fmi2FMUstate = ptr::null_mut();
    let mut size = 0usize;
    // SAFETY: a live instance and valid buffers.
    unsafe {
        assert_eq!(lib.fmi2GetFMUstate(c, &mut state), OK);
        assert!(!state.is_null());
        // Passed back: overwritten in place, the handle unchanged.
        let handle = state;
        assert_eq!(lib.fmi2GetFMUstate(c, &mut state), OK);
        assert_eq!(state, handle);
        assert_eq!(lib.fmi2SerializedFMUstateSize(c, state, &mut size), OK);
        assert!(size > 100, "{size}");
    }
    let (_, first) = run(&fmu, 0.1, 1e-3, 100);
    let mut bytes = vec![0 as fmi2Byte; size];
    // SAFETY: as above; `bytes` holds `size` bytes.
    unsafe {
        assert_eq!(lib.fmi2SetFMUstate(c, state), OK);
        assert_eq!(
            lib.fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size - 1),
            ERROR
        );
        fmu.assert_error("fmi2SerializeFMUstate", "is too small for the state's");
        assert_eq!(
            lib.fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size),
            OK
        );
        assert_eq!(lib.fmi2FreeFMUstate(c, &mut state), OK);
        assert!(state.is_null(), "freed and cleared");
        assert_eq!(lib.fmi2FreeFMUstate(c, &mut state), OK, "NULL is ignored");
    }
    let (_, again) = run(&fmu, 0.1, 1e-3, 100);
    assert_eq!(bits(&again), bits(&first), "restored in the same instance");
    assert_ne!(bits(&before), bits(&first));
    // Into a new instance.
    let other = instance_at("api-fmu-state-2", At::Instantiated);
    // SAFETY: a live instance; `bytes` holds `size` bytes.
    unsafe {
        assert_eq!(
            lib.fmi2DeSerializeFMUstate(other.c, ptr::null(), size, &mut state),
            ERROR
        );
        other.assert_error("fmi2DeSerializeFMUstate", "serializedState is NULL");
        assert_eq!(
            lib.fmi2DeSerializeFMUstate(other.c, bytes.as_ptr(), size - 3, &mut state),
            ERROR
        );
        other.assert_error(
            "fmi2DeSerializeFMUstate",
            "the serialized state is rejected",
        );
        assert!(state.is_null());
        assert_eq!(
            lib.fmi2DeSerializeFMUstate(other.c, bytes.as_ptr(), size, &mut state),
            OK
        );
        assert_eq!(lib.fmi2SetFMUstate(other.c, state), OK);
        assert_eq!(lib.fmi2FreeFMUstate(other.c, &mut state), OK);
    }
    let (_, moved) = run(&other, 0.1, 1e-3, 100);
    assert_eq!(
        bits(&moved),
        bits(&first),
        "deserialized into a new instance"
    );
    // A Dog instance refuses the Cone's state, serialized and in memory.
    let dog_guid = CString::new(Dog::description().guid.as_str()).unwrap();
    let dog = Fmu::with_guid("api-fmu-state-dog", &dog_guid);
    // SAFETY: live instances; `bytes` holds `size` bytes.
    unsafe {
        assert_eq!(
            lib.fmi2DeSerializeFMUstate(dog.c, bytes.as_ptr(), size, &mut state),
            ERROR
        );
        dog.assert_error(
            "fmi2DeSerializeFMUstate",
            "it belongs to the model with GUID",
        );
        assert_eq!(lib.fmi2GetFMUstate(c, &mut state), OK);
        assert_eq!(lib.fmi2SetFMUstate(dog.c, state), ERROR);
        dog.assert_error("fmi2SetFMUstate", "a state of another model");
        assert_eq!(lib.fmi2FreeFMUstate(c, &mut state), OK);
        // A pointer that is no state of ours (here: an instance handle).
        assert_eq!(lib.fmi2SetFMUstate(c, dog.c), ERROR);
        fmu.assert_error("fmi2SetFMUstate", "is not an FMU state of this FMU");
    }
}

#[test]
fn fmu_derivative_functions_are_errors_with_a_message() {
    let fmu = instance_at("api-derivatives", At::StepComplete);
    let lib = lib();
    let c = fmu.c;
    // Derivative functions: errors saying why.
    let (w_b, tau_b) = (vr("w_B"), vr("tau_B"));
    let order = 1;
    let mut value = 0.0;
    // SAFETY: a live instance and one-element buffers.
    unsafe {
        let dv = 1.0;
        assert_eq!(
            lib.fmi2GetDirectionalDerivative(c, &w_b, 1, &tau_b, 1, &dv, &mut value),
            ERROR
        );
        assert_eq!(
            lib.fmi2SetRealInputDerivatives(c, &tau_b, 1, &order, &dv),
            ERROR
        );
        assert_eq!(
            lib.fmi2GetRealOutputDerivatives(c, &w_b, 1, &order, &mut value),
            ERROR
        );
    }
    fmu.assert_error(
        "fmi2GetDirectionalDerivative",
        "directional derivatives are not provided",
    );
    fmu.assert_error(
        "fmi2SetRealInputDerivatives",
        "input derivatives are not used",
    );
    fmu.assert_error(
        "fmi2GetRealOutputDerivatives",
        "output derivatives are not provided",
    );
    assert_eq!(fmu.do_step(0.0, 1e-3), OK);
}

// ---------------------------------------------------------------------------------------------
// Status functions

#[test]
fn status_functions() {
    let fmu = Fmu::new("api-status");
    assert_eq!(fmu.setup(0.25, None), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.exit_init(), OK);
    assert_eq!(fmu.last_successful_time(), (OK, 0.25));
    let (t, _) = run(&fmu, 0.25, 0.01, 7);
    assert_eq!(fmu.last_successful_time(), (OK, t));
    let lib = lib();
    let c = fmu.c;
    let mut b: fmi2Boolean = -1;
    let mut s = OK;
    let mut i = 0;
    let mut r = 0.0;
    let mut string: fmi2String = ptr::null();
    // SAFETY: a live instance and writable values.
    unsafe {
        assert_eq!(
            lib.fmi2GetBooleanStatus(c, fmi2StatusKind_fmi2Terminated, &mut b),
            OK
        );
        assert_eq!(b, 0);
        assert_eq!(
            lib.fmi2GetStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut s),
            DISCARD
        );
        assert_eq!(
            lib.fmi2GetIntegerStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut i),
            DISCARD
        );
        assert_eq!(
            lib.fmi2GetRealStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut r),
            DISCARD
        );
        assert_eq!(
            lib.fmi2GetStringStatus(c, fmi2StatusKind_fmi2PendingStatus, &mut string),
            DISCARD
        );
        assert_eq!(
            lib.fmi2GetBooleanStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut b),
            DISCARD
        );
        assert_eq!(lib.fmi2GetStatus(c, 99, &mut s), DISCARD);
    }
    assert_logged(
        "api-status",
        "fmi2GetStatus: status kind fmi2DoStepStatus is not provided",
    );
    assert_logged(
        "api-status",
        "fmi2GetIntegerStatus: status kind fmi2DoStepStatus",
    );
    assert_logged(
        "api-status",
        "fmi2GetRealStatus: status kind fmi2DoStepStatus",
    );
    assert_logged(
        "api-status",
        "fmi2GetStringStatus: status kind fmi2PendingStatus",
    );
    assert_logged(
        "api-status",
        "fmi2GetStatus: status kind 99 (not an fmi2StatusKind)",
    );
    // After fmi2Terminate: still answered, values readable.
    let w = fmu.reals(&OUTPUTS);
    assert_eq!(fmu.terminate(), OK);
    assert_eq!(fmu.last_successful_time(), (OK, t));
    assert_eq!(bits(&[fmu.reals(&OUTPUTS)]), bits(&[w]));
}

// ---------------------------------------------------------------------------------------------
// fmi2DoStep and initialization errors

#[test]
fn a_nan_input_is_rejected_by_do_step_naming_it() {
    let fmu = Fmu::new("api-nan-input");
    fmu.init();
    let (t, samples) = run(&fmu, 0.0, 1e-3, 50);
    let last = samples.last().unwrap().clone();
    assert_eq!(fmu.set_real("tau_B", f64::NAN), OK);
    assert_eq!(fmu.do_step(t, 1e-3), ERROR);
    fmu.assert_error("fmi2DoStep", "input tau_B is NaN");
    // Outputs still readable, with their last good values.
    assert_eq!(bits(&[fmu.reals(&OUTPUTS)]), bits(&[last]));
    assert_eq!(fmu.real("tau_B").to_bits(), f64::NAN.to_bits());
    // Nothing changed: with a finite input again the run goes on as if the bad step had not
    // been tried.
    assert_eq!(fmu.set_real("tau_B", 0.0), OK);
    let (_, resumed) = run(&fmu, t, 1e-3, 10);
    let reference = Fmu::new("api-nan-input-reference");
    reference.init();
    let (_, expected) = run(&reference, 0.0, 1e-3, 60);
    assert_eq!(bits(&resumed), bits(&expected[50..]));
    // An infinite input at initialization.
    let inf = Fmu::new("api-inf-input");
    assert_eq!(inf.set_real("N", f64::INFINITY), OK);
    assert_eq!(inf.setup(0.0, None), OK);
    assert_eq!(inf.enter_init(), OK);
    assert_eq!(inf.exit_init(), ERROR);
    inf.assert_error("fmi2ExitInitializationMode", "input N is inf");
}

#[test]
fn an_invalid_parameter_fails_exit_initialization_mode() {
    let fmu = Fmu::new("api-invalid-parameter");
    assert_eq!(fmu.set_real("mu_static", 0.2), OK);
    assert_eq!(fmu.setup(0.0, None), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.exit_init(), ERROR);
    fmu.assert_error(
        "fmi2ExitInitializationMode",
        "mu_static (0.2) must be greater than mu_kinetic (0.3)",
    );
    // The instance is in Error: values readable, stepping illegal.
    assert_eq!(fmu.real("mu_static"), 0.2);
    assert_eq!(fmu.do_step(0.0, 1e-3), ERROR);
    fmu.assert_error("fmi2DoStep", "illegal call in state Error");
    // Other parameter checks name parameter and value.
    let j = Fmu::new("api-invalid-parameter-j");
    assert_eq!(j.set_real("J_B", 0.0), OK);
    assert_eq!(j.setup(0.0, None), OK);
    assert_eq!(j.enter_init(), OK);
    assert_eq!(j.exit_init(), ERROR);
    j.assert_error(
        "fmi2ExitInitializationMode",
        "J_B (0) must be greater than 0",
    );
    let locked = Fmu::new("api-invalid-locked-start");
    assert_eq!(locked.set_integer("initial_state", 2), OK);
    assert_eq!(locked.setup(0.0, None), OK);
    assert_eq!(locked.enter_init(), OK);
    assert_eq!(locked.exit_init(), ERROR);
    locked.assert_error(
        "fmi2ExitInitializationMode",
        "initial_state = Locked requires",
    );
}

#[test]
fn a_step_past_the_stop_time_is_rejected() {
    let fmu = Fmu::new("api-stop-time");
    assert_eq!(fmu.setup(0.0, Some(0.3)), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.exit_init(), OK);
    // 0.1 + 0.1 + 0.1 = 0.30000000000000004: within the relative epsilon of 0.3.
    let (t, _) = run(&fmu, 0.0, 0.1, 3);
    assert!(t > 0.3);
    let before = fmu.reals(&OUTPUTS);
    assert_eq!(fmu.do_step(t, 1e-3), ERROR);
    fmu.assert_error("fmi2DoStep", "goes past stopTime = 0.3");
    // Nothing happened: same time, same outputs.
    assert_eq!(fmu.last_successful_time(), (OK, t));
    assert_eq!(bits(&[fmu.reals(&OUTPUTS)]), bits(&[before]));
    // A step that overshoots clearly from the start is rejected too.
    let big = Fmu::new("api-stop-time-big");
    assert_eq!(big.setup(0.0, Some(0.3)), OK);
    assert_eq!(big.enter_init(), OK);
    assert_eq!(big.exit_init(), OK);
    assert_eq!(big.do_step(0.0, 0.31), ERROR);
    big.assert_error(
        "fmi2DoStep",
        "the step to t = 0.31 goes past stopTime = 0.3",
    );
    assert_eq!(big.do_step(0.0, 0.3), OK);
}

#[test]
fn a_communication_point_off_the_fmu_time_is_rejected() {
    let fmu = Fmu::new("api-communication-point");
    fmu.init();
    assert_eq!(fmu.do_step(1e-3, 1e-3), ERROR);
    fmu.assert_error(
        "fmi2DoStep",
        "currentCommunicationPoint = 0.001 is not the FMU's time 0",
    );
    assert_eq!(fmu.do_step(-1e-3, 1e-3), ERROR);
    assert_eq!(fmu.do_step(f64::NAN, 1e-3), ERROR);
    // Step sizes must be positive.
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert_eq!(fmu.do_step(0.0, h), ERROR, "h = {h}");
    }
    fmu.assert_error("fmi2DoStep", "communicationStepSize = 0 must be positive");
    fmu.assert_error(
        "fmi2DoStep",
        "communicationStepSize = -0.001 must be positive",
    );
    // The time compared relatively: after 1000 steps of 1e-3 summed by the FMU, the
    // importer's i * h (which differs in the last bits) is accepted.
    let (t_sum, _) = run(&fmu, 0.0, 1e-3, 1000);
    let t_mul = 1000.0 * 1e-3;
    assert_ne!(t_sum, t_mul, "the test needs a rounding difference");
    assert_eq!(fmu.do_step(t_mul, 1e-3), OK, "{:?}", fmu.texts());
    // Far from it: rejected, even though the absolute difference is small.
    let t = fmu.last_successful_time().1;
    assert_eq!(fmu.do_step(t + 1e-9, 1e-3), ERROR);
}

#[test]
fn setup_experiment_checks_its_arguments() {
    let fmu = Fmu::new("api-setup-arguments");
    let lib = lib();
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(lib.fmi2SetupExperiment(fmu.c, 1, 0.0, 0.0, 0, 0.0), ERROR);
        assert_eq!(
            lib.fmi2SetupExperiment(fmu.c, 1, f64::NAN, 0.0, 0, 0.0),
            ERROR
        );
        assert_eq!(
            lib.fmi2SetupExperiment(fmu.c, 0, 0.0, f64::NAN, 0, 0.0),
            ERROR
        );
        assert_eq!(lib.fmi2SetupExperiment(fmu.c, 0, 0.0, 1.0, 1, 0.5), ERROR);
        assert_eq!(
            lib.fmi2SetupExperiment(fmu.c, 1, 1e-20, 0.0, 0, 0.0),
            WARNING
        );
    }
    fmu.assert_error(
        "fmi2SetupExperiment",
        "tolerance = 0 must be a positive number",
    );
    fmu.assert_error(
        "fmi2SetupExperiment",
        "startTime = NaN must be a finite number",
    );
    fmu.assert_error(
        "fmi2SetupExperiment",
        "stopTime = 0.5 must be finite and not before startTime = 1",
    );
    assert!(
        messages("api-setup-arguments")
            .iter()
            .any(|m| m.level == log::Level::Warn
                && m.text
                    .starts_with("fmi2SetupExperiment: tolerance = 1e-20 is outside")),
        "{:?}",
        fmu.texts()
    );
    // The failed calls changed nothing: still Instantiated, a valid setup works.
    assert_eq!(fmu.setup(0.0, Some(1.0)), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.exit_init(), OK);
}

#[test]
fn one_long_step_and_many_short_ones_agree() {
    // Default parameters, no external torques: after the lock both shafts turn at the speed
    // that conserves momentum, (J_B w_B0 + J_F w_F0) / (J_B + J_F).
    let rpm = RAD_S_PER_RPM;
    let expected = (0.05 * 1500.0 * rpm + 0.02 * 500.0 * rpm) / 0.07;
    let long = Fmu::new("api-long-step");
    long.init();
    assert_eq!(long.do_step(0.0, 1000.0), OK, "{:?}", long.texts());
    let short = Fmu::new("api-short-steps");
    short.init();
    run(&short, 0.0, 1e-3, 400);
    for fmu in [&long, &short] {
        let [w_b, w_f] = fmu.reals(&["w_B", "w_F"])[..] else {
            unreachable!()
        };
        assert_eq!(fmu.get_boolean_vrs(&[vr("locked")]), (OK, vec![1]));
        assert!(
            (w_b / expected - 1.0).abs() < 1e-9,
            "{}: {w_b} vs {expected}",
            fmu.name
        );
        assert_eq!(w_b, w_f);
    }
    // The lost energy is the same however the run is cut.
    let (e_long, e_short) = (long.real("E_loss"), short.real("E_loss"));
    assert!(
        (e_long / e_short - 1.0).abs() < 1e-6,
        "{e_long} vs {e_short}"
    );
}

/// A finite but huge input once made the integrator's starting step 0 (its error norm
/// overflowed) and fmi2DoStep looped forever; it must return, with a result or an error. The
/// step's work is bounded by counts (the integrator's step budget), so it returns.
#[test]
fn a_huge_finite_input_does_not_hang_do_step() {
    let fmu = Fmu::new("api-huge-input");
    fmu.init();
    assert_eq!(fmu.set_real("tau_B", 1e200), OK);
    let status = fmu.do_step(0.0, 1e-3);
    // Either a result or an error with a message; never a hang.
    assert!(status == OK || status == ERROR, "{status}");
}
