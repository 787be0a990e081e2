//! The exported FMI 2.0 functions (FMI 2.0 sections 2.1 and 4.2), every one of them,
//! Model Exchange included: some importers resolve all symbols at load time.
//!
//! Each function only converts its C arguments and calls the instance inside the panic guard
//! of `ffi::with_instance` (`ffi::with_checking_instance` for the numeric getters and setters
//! and `fmi2DoStep`, whose instance method checks the call sequence itself); the rules live in
//! [`crate::instance`]. Signatures use the
//! bindgen types of the official headers (`fmi-sys`), and `tests/signatures.rs` checks each
//! against its `fmi2XxxTYPE` typedef.
//!
//! The getters and setters, called for every input and output at every step, pass the arrays
//! to the instance as they are (no copy, no call per value). A getter may be given a value
//! array that overlaps its reference array (an importer reading in place): C allows it, so no
//! `&mut` slice of the values is ever formed (it would alias the references, which is
//! undefined behaviour in Rust). The references are checked through a shared slice while
//! nothing is written, and the values are then written through raw pointers, each reference
//! read just before, in an order in which no value lands on a reference not yet read
//! (`write_each`).

#![allow(non_snake_case)]

use std::ffi::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;

use fmi_sys::fmi2::*;

use super::ffi::{self, c_str, required, slice, slice_mut, with_checking_instance, with_instance};
use super::logger;
use crate::instance::lifecycle::{Function, Interface};
use crate::instance::{Component, Outcome};
use crate::logging::Logger;
use crate::logging::{Category, Status};
use crate::variables::Scalar;

/// Turns an argument conversion error into a logged `fmi2Error` of `$f`.
macro_rules! arg {
    ($comp:expr, $f:expr, $conversion:expr) => {
        match $conversion {
            Ok(value) => value,
            Err(message) => return Err($comp.reject($f, &message)),
        }
    };
}

fn flag(b: fmi2Boolean) -> bool {
    b != 0
}

fn boolean(b: bool) -> fmi2Boolean {
    fmi2Boolean::from(b)
}

// ---------------------------------------------------------------------------------------------
// Inquiry (FMI 2.0 section 2.1.4)

/// `fmi2GetTypesPlatform`: `"default"`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2SetDebugLogging` (FMI 2.0 section 2.1.5).
///
/// # Safety
/// FMI 2.0 calling conventions: `c` from `fmi2Instantiate`, `categories` holds `nCategories`
/// strings.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let f = Function::SetDebugLogging;
    // SAFETY: FMI calling conventions, see above.
    unsafe {
        with_instance(c, f, |comp| {
            let list = arg!(comp, f, slice(categories, nCategories, "categories"));
            let mut names = Vec::with_capacity(list.len());
            for (i, &p) in list.iter().enumerate() {
                match arg!(comp, f, c_str(p, "categories entry")) {
                    Some(name) => names.push(name),
                    None => return Err(comp.reject(f, &format!("categories[{i}] is NULL"))),
                }
            }
            comp.set_debug_logging(flag(loggingOn), &names)
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Creation and destruction (FMI 2.0 section 2.1.5)

/// `fmi2Instantiate`: checks the callbacks, the instance name, `fmuType` and the GUID; returns
/// NULL with a log message on failure.
///
/// # Safety
/// FMI 2.0 calling conventions: string arguments are NULL or NUL-terminated, `functions` is
/// NULL or points to a callback structure that outlives the instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let _ = visible; // nothing to show
    // SAFETY: FMI calling conventions, see above.
    let body = || unsafe {
        instantiate(
            instanceName,
            fmuType,
            fmuGUID,
            fmuResourceLocation,
            functions,
            loggingOn,
        )
    };
    catch_unwind(AssertUnwindSafe(body)).unwrap_or_else(|panic| {
        // SAFETY: FMI calling conventions, see above.
        if let Some(f) = unsafe { functions.as_ref() } {
            // SAFETY: the importer's callbacks, valid for the life of the logger.
            let sink = unsafe { logger::sink(f.logger, f.componentEnvironment) };
            let log = Logger::new(sink, c"fmi2Instantiate".into(), true);
            let what = ffi::panic_message(panic.as_ref());
            log.error(&format!(
                "fmi2Instantiate: internal error ({what}); no instance created"
            ));
        }
        ptr::null_mut()
    })
}

/// # Safety
/// As for [`fmi2Instantiate`].
unsafe fn instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    // SAFETY: FMI calling conventions.
    let Some(functions) = (unsafe { functions.as_ref() }) else {
        // Without the callback structure there is no logger to say why.
        return ptr::null_mut();
    };
    // SAFETY: FMI calling conventions.
    let name = unsafe { c_str(instance_name, "instanceName") };
    let shown = match &name {
        Ok(Some(n)) if !n.is_empty() => (*n).to_owned(),
        _ => "fmi2Instantiate".to_owned(),
    };
    // SAFETY: the importer's callbacks, valid until fmi2FreeInstance (FMI 2.0 section 2.1.5).
    let sink = unsafe { logger::sink(functions.logger, functions.componentEnvironment) };
    let log = Logger::new(
        sink,
        std::ffi::CString::new(shown).unwrap_or_default(),
        flag(logging_on),
    );
    let fail = |message: String| {
        log.error(&format!("fmi2Instantiate: {message}"));
        ptr::null_mut()
    };
    match name {
        Err(m) => return fail(m),
        Ok(None) => return fail("instanceName is NULL; it must be a non-empty string".into()),
        Ok(Some("")) => return fail("instanceName is empty; it must be a non-empty string".into()),
        Ok(Some(_)) => {}
    }
    #[allow(non_upper_case_globals)]
    let interface = match fmu_type {
        fmi2Type_fmi2CoSimulation => Interface::CoSimulation,
        fmi2Type_fmi2ModelExchange => Interface::ModelExchange,
        _ => {
            return fail(format!(
                "fmuType = {fmu_type} is neither fmi2ModelExchange ({}) nor fmi2CoSimulation \
                 ({})",
                fmi2Type_fmi2ModelExchange, fmi2Type_fmi2CoSimulation
            ));
        }
    };
    // SAFETY: FMI calling conventions.
    let guid = match unsafe { c_str(guid, "fmuGUID") } {
        Err(m) => return fail(m),
        Ok(None) => return fail("fmuGUID is NULL".into()),
        Ok(Some(g)) => g,
    };
    // The FMU has no resources; the location is accepted in any form (or NULL) and not used.
    // SAFETY: FMI calling conventions.
    if let Ok(Some(location)) = unsafe { c_str(resource_location, "fmuResourceLocation") } {
        log.log(
            Status::Ok,
            Category::All,
            &format!("fmi2Instantiate: fmuResourceLocation = {location} (not used)"),
        );
    }
    match crate::models::instantiate(guid, interface, log.clone()) {
        Ok(component) => ffi::into_handle(component),
        Err(m) => fail(m),
    }
}

/// `fmi2FreeInstance`: works in every state; NULL is ignored.
///
/// # Safety
/// `c` is NULL or from `fmi2Instantiate` and is not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: the caller's contract.
    let _ = catch_unwind(|| unsafe { ffi::free_handle(c) });
}

// ---------------------------------------------------------------------------------------------
// Initialization, termination, reset (FMI 2.0 section 2.1.6)

/// `fmi2SetupExperiment`: tolerance for the internal integrator, start time, optional stop
/// time.
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    let tol = flag(toleranceDefined).then_some(tolerance);
    let stop = flag(stopTimeDefined).then_some(stopTime);
    // SAFETY: the caller's contract.
    unsafe {
        with_instance(c, Function::SetupExperiment, |comp| {
            comp.setup_experiment(tol, startTime, stop)
        })
    }
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe {
        with_instance(c, Function::EnterInitializationMode, |comp| {
            comp.enter_initialization_mode()
        })
    }
}

/// `fmi2ExitInitializationMode`: validates the parameters and computes the initial state.
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe {
        with_instance(c, Function::ExitInitializationMode, |comp| {
            comp.exit_initialization_mode()
        })
    }
}

/// `fmi2Terminate`: values stay readable.
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { with_instance(c, Function::Terminate, |comp| comp.terminate()) }
}

/// `fmi2Reset`: back to the state right after instantiation.
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { with_instance(c, Function::Reset, |comp| comp.reset()) }
}

// ---------------------------------------------------------------------------------------------
// Getting and setting variable values (FMI 2.0 section 2.1.7)

/// Shared body of the numeric getters: the checks of the instance, then `value[i]` from
/// `vr[i]` for every `i` ([`write_each`]), each a few loads and a store.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements, aligned for their types; they may overlap.
unsafe fn get_values<T: Scalar, C>(
    c: fmi2Component,
    f: Function,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut C,
    convert: impl Fn(T) -> C,
) -> fmi2Status {
    let body = move |comp: &mut dyn Component| {
        // The references as a slice for the checks, while nothing is written: it is not used
        // after them, so it may share memory with `value`. No reference to `value` is ever
        // formed (it would alias this one's memory).
        // SAFETY: the caller's contract: `nvr` elements at `vr`.
        let refs = arg!(comp, f, unsafe { slice(vr, nvr, "vr") });
        let out = arg!(comp, f, ffi::array_mut(value, nvr, "value"));
        let values = comp.readable(f, refs)?;
        // SAFETY: the caller's contract: `nvr` elements at `vr` and `out`, aligned; no
        // reference to either exists any more.
        unsafe {
            write_each(vr, nvr, out, |r| {
                // Checked above, and read before anything was written over it.
                convert(values.read(r).expect("a checked value reference"))
            });
        }
        Ok(Status::Ok)
    };
    // SAFETY: the caller's contract; `readable` checks the call.
    unsafe { with_checking_instance(c, f, body) }
}

/// `value[i] = read(vr[i])` for every `i < n`, through the raw pointers, in an order in
/// which every reference is read before a value is written over it: what copying `vr` before
/// writing anything would give, without the copy (an importer may pass overlapping arrays,
/// reading in place). Arrays apart, the order is `0, 1, .., n - 1`.
///
/// With `k = size_of::<C>() / 4` and `vr + 4 e` the address of `value` (`e` a whole number:
/// both arrays are aligned to 4 bytes), value `i` covers the references `e + k i` to
/// `e + k i + k - 1`; each of them other than `i` itself (read just before) must come
/// earlier in the order. For `k = 1` that is every reference after `i` when `e > 0` (so the
/// order runs backwards) and before it when `e < 0` (forwards). For `k = 2` the references
/// under value `i` are all at least `i` when `i >= -e` and all at most `i` when `i < -e`, and
/// each part covers only its own: `max(-e, 0)..n` backwards, then `0..max(-e, 0)` forwards
/// ([`backward_from`]). The test `overlapping_arrays_read_as_if_vr_were_copied_first` runs
/// every overlap of short arrays.
///
/// # Safety
/// `vr` holds `n` readable `u32` and `value` `n` writable `C`, both aligned; no reference to
/// either array exists during the call.
#[inline]
unsafe fn write_each<C>(vr: *const u32, n: usize, value: *mut C, mut read: impl FnMut(u32) -> C) {
    let split = backward_from(vr.addr(), value.addr(), n, size_of::<C>());
    let mut one = |i: usize| {
        // SAFETY: `i < n`, so both elements are in the arrays (the caller's contract); the
        // order makes `vr[i]` not yet written over.
        let r = unsafe { vr.add(i).read() };
        let x = read(r);
        // SAFETY: as above; a raw write, as no reference to the memory exists.
        unsafe { value.add(i).write(x) };
    };
    for i in (split..n).rev() {
        one(i);
    }
    for i in 0..split {
        one(i);
    }
}

/// The order of [`write_each`] for `n` references at address `vr` and `n` values of `size`
/// bytes (4 or 8) at address `value`: indices `split..n` from the last down, then `0..split`
/// from the first up; `split` is returned.
fn backward_from(vr: usize, value: usize, n: usize, size: usize) -> usize {
    assert!(size == 4 || size == 8, "a value of 4 or 8 bytes");
    let ref_bytes = 4 * n;
    if value >= vr + ref_bytes || vr >= value + size * n {
        return n; // apart: forwards
    }
    if value >= vr {
        // e >= 0: backwards, except in place (e = 0) with values as large as references.
        if size == 4 && value == vr { n } else { 0 }
    } else {
        // e < 0.
        let minus_e = (vr - value) / 4;
        if size == 4 { n } else { minus_e.min(n) }
    }
}

/// Shared body of the numeric setters.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
unsafe fn set_values<T>(
    c: fmi2Component,
    f: Function,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    set: impl FnOnce(&mut dyn Component, &[u32], &[T]) -> Outcome,
) -> fmi2Status {
    // SAFETY: the caller's contract; the typed setters check the call.
    unsafe {
        with_checking_instance(c, f, move |comp| {
            let vr = arg!(comp, f, slice(vr, nvr, "vr"));
            let values = arg!(comp, f, slice(value, nvr, "value"));
            set(comp, vr, values)
        })
    }
}

/// `fmi2GetReal`.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { get_values(c, Function::GetReal, vr, nvr, value, |x: f64| x) }
}

/// `fmi2GetInteger` (Integer and Enumeration variables).
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { get_values(c, Function::GetInteger, vr, nvr, value, |x: i32| x) }
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { get_values(c, Function::GetBoolean, vr, nvr, value, boolean) }
}

/// `fmi2GetString`: these FMUs have no String variables.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    let f = Function::GetString;
    // SAFETY: the caller's contract.
    unsafe {
        with_instance(c, f, |comp| {
            let vr = arg!(comp, f, slice(vr, nvr, "vr"));
            // No `&mut` slice: `value` may overlap `vr` (see the module documentation).
            arg!(comp, f, ffi::array_mut(value, nvr, "value"));
            comp.get(f, vr, &mut |_, _| unreachable!("no String variables"))
        })
    }
}

/// `fmi2SetReal`.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe {
        set_values(c, Function::SetReal, vr, nvr, value, |c, r, v| {
            c.set_reals(r, v)
        })
    }
}

/// `fmi2SetInteger` (Integer and Enumeration variables).
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe {
        set_values(c, Function::SetInteger, vr, nvr, value, |c, r, v| {
            c.set_integers(r, v)
        })
    }
}

/// `fmi2SetBoolean`: any nonzero value is true.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe {
        set_values(c, Function::SetBoolean, vr, nvr, value, |c, r, v| {
            c.set_booleans(r, v)
        })
    }
}

/// `fmi2SetString`: these FMUs have no String variables.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    let f = Function::SetString;
    // SAFETY: the caller's contract.
    unsafe {
        with_instance(c, f, |comp| {
            let vr = arg!(comp, f, slice(vr, nvr, "vr"));
            arg!(comp, f, slice(value, nvr, "value"));
            comp.set(f, vr, &|_| unreachable!("no String variables"))
        })
    }
}

// ---------------------------------------------------------------------------------------------
// FMU state (FMI 2.0 section 2.1.8): a copy of the instance (`instance::snapshot`), owned by
// the importer through an opaque handle.

/// The FMU state behind `s` for function `f` of `comp`, or the logged error.
///
/// # Safety
/// `s` is NULL or an FMU state of this library not yet freed.
unsafe fn existing_state<'a>(
    comp: &mut dyn crate::instance::Component,
    f: Function,
    s: fmi2FMUstate,
    arg: &str,
) -> Result<&'a mut ffi::StateHandle, Status> {
    if s.is_null() {
        return Err(comp.reject(f, &format!("{arg} is NULL")));
    }
    // SAFETY: the caller's contract.
    unsafe { ffi::state_handle(s) }.ok_or_else(|| {
        comp.reject(
            f,
            &format!("{arg} is not an FMU state of this FMU (or it was freed already)"),
        )
    })
}

/// `fmi2GetFMUstate`: a new state in `*FMUstate`, or the one already there overwritten.
///
/// # Safety
/// FMI 2.0 calling conventions: `c` from `fmi2Instantiate`, `FMUstate` points to NULL or to
/// a state from `fmi2GetFMUstate` or `fmi2DeSerializeFMUstate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = Function::GetFmuState;
    // SAFETY: FMI calling conventions, see above.
    unsafe {
        with_instance(c, f, |comp| {
            let slot = arg!(comp, f, required(FMUstate, "FMUstate"));
            if slot.is_null() {
                if let Some(new) = comp.get_state(None)? {
                    *slot = ffi::into_state_handle(new);
                }
            } else {
                let old = existing_state(comp, f, *slot, "*FMUstate")?;
                comp.get_state(Some(&mut old.state))?;
            }
            Ok(Status::Ok)
        })
    }
}

/// `fmi2SetFMUstate`: restores the instance to `FMUstate`.
///
/// # Safety
/// FMI 2.0 calling conventions: `c` from `fmi2Instantiate`, `FMUstate` a live state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    let f = Function::SetFmuState;
    // SAFETY: FMI calling conventions, see above.
    unsafe {
        with_instance(c, f, |comp| {
            let state = existing_state(comp, f, FMUstate, "FMUstate")?;
            comp.set_state(&state.state)
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to NULL; a NULL `*FMUstate` is ignored.
///
/// # Safety
/// FMI 2.0 calling conventions: `c` from `fmi2Instantiate`, `FMUstate` points to NULL or to
/// a live state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = Function::FreeFmuState;
    // SAFETY: FMI calling conventions, see above.
    unsafe {
        with_instance(c, f, |comp| {
            let slot = arg!(comp, f, required(FMUstate, "FMUstate"));
            if slot.is_null() {
                return Ok(Status::Ok);
            }
            if !ffi::free_state_handle(*slot) {
                return Err(comp.reject(
                    f,
                    "*FMUstate is not an FMU state of this FMU (or it was freed already)",
                ));
            }
            *slot = ptr::null_mut();
            Ok(Status::Ok)
        })
    }
}

/// `fmi2SerializedFMUstateSize`: the size of `FMUstate` serialized.
///
/// # Safety
/// FMI 2.0 calling conventions: `c` from `fmi2Instantiate`, `FMUstate` a live state, `size`
/// writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    let f = Function::SerializedFmuStateSize;
    // SAFETY: FMI calling conventions, see above.
    unsafe {
        with_instance(c, f, |comp| {
            let size = arg!(comp, f, required(size, "size"));
            let state = existing_state(comp, f, FMUstate, "FMUstate")?;
            *size = comp.serialize_state(f, &state.state)?.len();
            Ok(Status::Ok)
        })
    }
}

/// `fmi2SerializeFMUstate`: writes `FMUstate` serialized into the `size` bytes at
/// `serializedState`, which must hold it (`fmi2SerializedFMUstateSize`).
///
/// # Safety
/// FMI 2.0 calling conventions: `c` from `fmi2Instantiate`, `FMUstate` a live state,
/// `serializedState` holds `size` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let f = Function::SerializeFmuState;
    // SAFETY: FMI calling conventions, see above.
    unsafe {
        with_instance(c, f, |comp| {
            let state = existing_state(comp, f, FMUstate, "FMUstate")?;
            let bytes = comp.serialize_state(f, &state.state)?;
            let out = arg!(comp, f, slice_mut(serializedState, size, "serializedState"));
            if out.len() < bytes.len() {
                return Err(comp.reject(
                    f,
                    &format!(
                        "size = {size} is too small for the state's {} bytes (ask \
                         fmi2SerializedFMUstateSize)",
                        bytes.len()
                    ),
                ));
            }
            for (o, b) in out.iter_mut().zip(&bytes) {
                *o = fmi2Byte::from_ne_bytes([*b]);
            }
            Ok(Status::Ok)
        })
    }
}

/// `fmi2DeSerializeFMUstate`: the state in the `size` bytes at `serializedState`, checked as a
/// whole, into `*FMUstate` (a new state, or the one already there overwritten).
///
/// # Safety
/// FMI 2.0 calling conventions: `c` from `fmi2Instantiate`, `serializedState` holds `size`
/// bytes, `FMUstate` points to NULL or to a live state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = Function::DeSerializeFmuState;
    // SAFETY: FMI calling conventions, see above.
    unsafe {
        with_instance(c, f, |comp| {
            let slot = arg!(comp, f, required(FMUstate, "FMUstate"));
            let bytes = arg!(comp, f, slice(serializedState, size, "serializedState"));
            let bytes: Vec<u8> = bytes.iter().map(|b| b.to_ne_bytes()[0]).collect();
            let state = comp.deserialize_state(&bytes)?;
            if slot.is_null() {
                *slot = ffi::into_state_handle(state);
            } else {
                existing_state(comp, f, *slot, "*FMUstate")?.state = state;
            }
            Ok(Status::Ok)
        })
    }
}

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    let _ = (
        vUnknown_ref,
        nUnknown,
        vKnown_ref,
        nKnown,
        dvKnown,
        dvUnknown,
    );
    let f = Function::GetDirectionalDerivative;
    let why = "directional derivatives are not provided (providesDirectionalDerivative=\"false\")";
    // SAFETY: the caller's contract.
    unsafe { with_instance(c, f, |comp| Err(comp.reject(f, why))) }
}

// ---------------------------------------------------------------------------------------------
// Model Exchange (FMI 2.0 chapter 3)

/// `fmi2EnterEventMode`.
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { with_instance(c, Function::EnterEventMode, |comp| comp.enter_event_mode()) }
}

/// `fmi2NewDiscreteStates`: the event iteration at the current time, to its end (so
/// `newDiscreteStatesNeeded` is false); no time events (`nextEventTimeDefined` false).
///
/// # Safety
/// `c` from `fmi2Instantiate`, `fmi2eventInfo` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    fmi2eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    let f = Function::NewDiscreteStates;
    // SAFETY: the caller's contract.
    unsafe {
        with_instance(c, f, |comp| {
            let info = arg!(comp, f, required(fmi2eventInfo, "fmi2eventInfo"));
            let (status, changed) = comp.new_discrete_states()?;
            *info = fmi2EventInfo {
                newDiscreteStatesNeeded: boolean(false),
                terminateSimulation: boolean(false),
                nominalsOfContinuousStatesChanged: boolean(false),
                valuesOfContinuousStatesChanged: boolean(changed),
                nextEventTimeDefined: boolean(false),
                nextEventTime: 0.0,
            };
            Ok(status)
        })
    }
}

/// `fmi2EnterContinuousTimeMode`.
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    let f = Function::EnterContinuousTimeMode;
    // SAFETY: the caller's contract.
    unsafe { with_instance(c, f, |comp| comp.enter_continuous_time_mode()) }
}

/// `fmi2CompletedIntegratorStep`: nothing to do after a step (no step events, no
/// termination; `completedIntegratorStepNotNeeded="true"`).
///
/// # Safety
/// `c` from `fmi2Instantiate`, the two flags NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    // No FMU state history is kept, so there is nothing to free.
    let _ = noSetFMUStatePriorToCurrentPoint;
    let f = Function::CompletedIntegratorStep;
    // SAFETY: the caller's contract.
    unsafe {
        with_instance(c, f, |comp| {
            let enter = arg!(comp, f, required(enterEventMode, "enterEventMode"));
            let terminate = arg!(
                comp,
                f,
                required(terminateSimulation, "terminateSimulation")
            );
            (*enter, *terminate) = (boolean(false), boolean(false));
            Ok(Status::Ok)
        })
    }
}

/// `fmi2SetTime`.
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { with_instance(c, Function::SetTime, |comp| comp.set_time(time)) }
}

/// `fmi2SetContinuousStates`.
///
/// # Safety
/// `c` from `fmi2Instantiate`, `x` holds `nx` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetContinuousStates(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    let f = Function::SetContinuousStates;
    // SAFETY: the caller's contract.
    unsafe {
        with_instance(c, f, |comp| {
            let x = arg!(comp, f, slice(x, nx, "x"));
            comp.set_continuous_states(x)
        })
    }
}

/// Shared body of the four getters of continuous-time quantities: `nx` (or `ni`) elements
/// into `out`.
///
/// # Safety
/// `c` from `fmi2Instantiate`, `out` holds `n` writable elements.
unsafe fn get_continuous(
    c: fmi2Component,
    f: Function,
    out: *mut fmi2Real,
    n: usize,
    arg: &str,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe {
        with_instance(c, f, |comp| {
            let out = arg!(comp, f, slice_mut(out, n, arg));
            comp.get_continuous(f, out)
        })
    }
}

/// `fmi2GetDerivatives`.
///
/// # Safety
/// `c` from `fmi2Instantiate`, `derivatives` holds `nx` writable elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDerivatives(
    c: fmi2Component,
    derivatives: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    let f = Function::GetDerivatives;
    // SAFETY: the caller's contract.
    unsafe { get_continuous(c, f, derivatives, nx, "derivatives") }
}

/// `fmi2GetEventIndicators`.
///
/// # Safety
/// `c` from `fmi2Instantiate`, `eventIndicators` holds `ni` writable elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    eventIndicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    let f = Function::GetEventIndicators;
    // SAFETY: the caller's contract.
    unsafe { get_continuous(c, f, eventIndicators, ni, "eventIndicators") }
}

/// `fmi2GetContinuousStates`.
///
/// # Safety
/// `c` from `fmi2Instantiate`, `x` holds `nx` writable elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetContinuousStates(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    let f = Function::GetContinuousStates;
    // SAFETY: the caller's contract.
    unsafe { get_continuous(c, f, x, nx, "x") }
}

/// `fmi2GetNominalsOfContinuousStates`.
///
/// # Safety
/// `c` from `fmi2Instantiate`, `x_nominal` holds `nx` writable elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    let f = Function::GetNominalsOfContinuousStates;
    // SAFETY: the caller's contract.
    unsafe { get_continuous(c, f, x_nominal, nx, "x_nominal") }
}

// ---------------------------------------------------------------------------------------------
// Co-Simulation (FMI 2.0 chapter 4)

/// `fmi2SetRealInputDerivatives`: not used (`canInterpolateInputs="false"`).
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    let _ = (vr, nvr, order, value);
    let f = Function::SetRealInputDerivatives;
    let why = "input derivatives are not used: inputs are held constant over a step \
               (canInterpolateInputs=\"false\")";
    // SAFETY: the caller's contract.
    unsafe { with_instance(c, f, |comp| Err(comp.reject(f, why))) }
}

/// `fmi2GetRealOutputDerivatives`: not provided (`maxOutputDerivativeOrder="0"`).
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    let _ = (vr, nvr, order, value);
    let f = Function::GetRealOutputDerivatives;
    let why = "output derivatives are not provided (maxOutputDerivativeOrder=\"0\")";
    // SAFETY: the caller's contract.
    unsafe { with_instance(c, f, |comp| Err(comp.reject(f, why))) }
}

/// `fmi2DoStep`: advances from `currentCommunicationPoint` (the FMU's time) by
/// `communicationStepSize`, landing exactly on the sum. Synchronous.
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    // No FMU state history is kept, so there is nothing to free.
    let _ = noSetFMUStatePriorToCurrentPoint;
    // SAFETY: the caller's contract.
    unsafe {
        // `do_step` checks the call.
        with_checking_instance(c, Function::DoStep, |comp| {
            comp.do_step(currentCommunicationPoint, communicationStepSize)
        })
    }
}

/// `fmi2CancelStep`: steps are synchronous, there is never one to cancel.
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { with_instance(c, Function::CancelStep, |_| Ok(Status::Ok)) }
}

#[allow(non_upper_case_globals)] // bindgen's names for the C enumerators
fn status_kind(s: fmi2StatusKind) -> String {
    match s {
        fmi2StatusKind_fmi2DoStepStatus => "fmi2DoStepStatus".into(),
        fmi2StatusKind_fmi2PendingStatus => "fmi2PendingStatus".into(),
        fmi2StatusKind_fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime".into(),
        fmi2StatusKind_fmi2Terminated => "fmi2Terminated".into(),
        other => format!("{other} (not an fmi2StatusKind)"),
    }
}

/// The answer for status kinds a getter does not provide: `fmi2Discard` with the reason.
fn not_provided(
    comp: &mut dyn crate::instance::Component,
    f: Function,
    s: fmi2StatusKind,
) -> Status {
    let what = status_kind(s);
    comp.logger().log(
        Status::Discard,
        Category::StatusWarning,
        &format!(
            "{}: status kind {what} is not provided by this function (steps are synchronous; \
             fmi2GetRealStatus answers fmi2LastSuccessfulTime, fmi2GetBooleanStatus answers \
             fmi2Terminated)",
            f.name()
        ),
    );
    Status::Discard
}

/// `fmi2GetStatus`: no kind applies to synchronous steps.
///
/// # Safety
/// `c` from `fmi2Instantiate`, `value` writable or NULL (NULL is refused with fmi2Error and a message naming it).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    let f = Function::GetStatus;
    // SAFETY: the caller's contract.
    unsafe {
        with_instance(c, f, |comp| {
            arg!(comp, f, required(value, "value"));
            Err(not_provided(comp, f, s))
        })
    }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime`.
///
/// # Safety
/// `c` from `fmi2Instantiate`, `value` writable or NULL (NULL is refused with fmi2Error and a message naming it).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    let f = Function::GetRealStatus;
    // SAFETY: the caller's contract.
    unsafe {
        with_instance(c, f, |comp| {
            let out = arg!(comp, f, required(value, "value"));
            if s != fmi2StatusKind_fmi2LastSuccessfulTime {
                return Err(not_provided(comp, f, s));
            }
            *out = comp.last_successful_time();
            Ok(Status::Ok)
        })
    }
}

/// `fmi2GetIntegerStatus`: no integer status exists.
///
/// # Safety
/// `c` from `fmi2Instantiate`, `value` writable or NULL (NULL is refused with fmi2Error and a message naming it).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    let f = Function::GetIntegerStatus;
    // SAFETY: the caller's contract.
    unsafe {
        with_instance(c, f, |comp| {
            arg!(comp, f, required(value, "value"));
            Err(not_provided(comp, f, s))
        })
    }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` (the FMU never asks to end the simulation).
///
/// # Safety
/// `c` from `fmi2Instantiate`, `value` writable or NULL (NULL is refused with fmi2Error and a message naming it).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    let f = Function::GetBooleanStatus;
    // SAFETY: the caller's contract.
    unsafe {
        with_instance(c, f, |comp| {
            let out = arg!(comp, f, required(value, "value"));
            if s != fmi2StatusKind_fmi2Terminated {
                return Err(not_provided(comp, f, s));
            }
            *out = boolean(false);
            Ok(Status::Ok)
        })
    }
}

/// `fmi2GetStringStatus`: no string status exists (`fmi2PendingStatus` needs asynchronous
/// steps).
///
/// # Safety
/// `c` from `fmi2Instantiate`, `value` writable or NULL (NULL is refused with fmi2Error and a message naming it).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    let f = Function::GetStringStatus;
    // SAFETY: the caller's contract.
    unsafe {
        with_instance(c, f, |comp| {
            arg!(comp, f, required(value, "value"));
            Err(not_provided(comp, f, s))
        })
    }
}

#[cfg(test)]
mod tests {
    //! Reference and value arrays that overlap, through the exported getters: every value is
    //! the one of the reference as the importer passed it, as if the references were copied
    //! before anything is written.

    use super::*;
    use crate::models::MODELS;
    use crate::variables::{BaseType, Causality};

    /// Words of the shared buffer: room for every placement of the arrays below.
    const WORDS: usize = 24;
    /// Longest arrays tried.
    const LONGEST: usize = 9;

    /// An instance of the first model in initialization mode, every Real and Integer that is
    /// not an output set to a value of its own (`1000 + vr`); those value references, by type.
    fn instance(cb: &fmi2CallbackFunctions) -> (fmi2Component, Vec<u32>, Vec<u32>) {
        let m = MODELS[0];
        let guid = std::ffi::CString::new(m.guid()).unwrap();
        let not_outputs = |base: BaseType| -> Vec<u32> {
            m.variables()
                .into_iter()
                .filter(|v| {
                    matches!(v.meta.causality, Causality::Parameter | Causality::Input)
                        && v.meta.kind.base_type() == base
                })
                .map(|v| v.value_reference)
                .collect()
        };
        let (reals, ints) = (not_outputs(BaseType::Real), not_outputs(BaseType::Integer));
        // SAFETY: valid strings and callbacks that outlive the instance; arrays of the lengths
        // passed.
        unsafe {
            let c = fmi2Instantiate(
                c"overlap".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                ptr::null(),
                cb,
                0,
                0,
            );
            assert!(!c.is_null());
            assert_eq!(
                fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
                fmi2Status_fmi2OK
            );
            assert_eq!(fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
            let x: Vec<f64> = reals.iter().map(|&r| 1000.0 + f64::from(r)).collect();
            let s = fmi2SetReal(c, reals.as_ptr(), reals.len(), x.as_ptr());
            assert_eq!(s, fmi2Status_fmi2OK);
            let k: Vec<i32> = ints.iter().map(|&r| 1000 + r as i32).collect();
            let s = fmi2SetInteger(c, ints.as_ptr(), ints.len(), k.as_ptr());
            assert_eq!(s, fmi2Status_fmi2OK);
            (c, reals, ints)
        }
    }

    /// Every placement of `n <= LONGEST` references and `n` values of `C` in one buffer:
    /// `get` reads `value[i]` for `vr[i]`; each must be `expected(vr[i])` of the references
    /// written there first.
    fn every_overlap<C: Copy + PartialEq + std::fmt::Debug>(
        list: &[u32],
        expected: impl Fn(u32) -> C,
        get: impl Fn(*const u32, usize, *mut C) -> fmi2Status,
    ) {
        let mut buffer = [0u64; WORDS];
        let bytes = buffer.as_mut_ptr().cast::<u8>();
        let size = size_of::<C>();
        let mut overlapping = 0;
        for n in 0..=LONGEST {
            for a in 0..=(8 * WORDS - 4 * n) / 4 {
                for b in 0..=(8 * WORDS - size * n) / size {
                    let refs: Vec<u32> =
                        (0..n).map(|i| list[(7 * i + a + b) % list.len()]).collect();
                    // SAFETY: both arrays lie in `buffer` (the bounds of `a` and `b`), aligned
                    // (4 bytes from an 8-byte aligned start, `size` bytes); only raw pointers
                    // from `bytes` touch it.
                    unsafe {
                        let vr = bytes.add(4 * a).cast::<u32>();
                        let value = bytes.add(size * b).cast::<C>();
                        for (i, &r) in refs.iter().enumerate() {
                            vr.add(i).write(r);
                        }
                        assert_eq!(get(vr, n, value), fmi2Status_fmi2OK, "n {n}, a {a}, b {b}");
                        for (i, &r) in refs.iter().enumerate() {
                            assert_eq!(
                                value.add(i).read(),
                                expected(r),
                                "n {n}, a {a}, b {b}, i {i}"
                            );
                        }
                    }
                    let (vr_bytes, value_bytes) = (4 * a..4 * (a + n), size * b..size * (b + n));
                    overlapping += usize::from(
                        vr_bytes.start < value_bytes.end && value_bytes.start < vr_bytes.end,
                    );
                }
            }
        }
        assert!(overlapping > 1000, "{overlapping} overlapping placements");
    }

    #[test]
    fn overlapping_arrays_read_as_if_vr_were_copied_first() {
        let cb = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: ptr::null_mut(),
        };
        let (c, reals, ints) = instance(&cb);
        every_overlap(
            &reals,
            |r| 1000.0 + f64::from(r),
            // SAFETY: a live instance; the arrays as `every_overlap` places them.
            |vr, n, value| unsafe { fmi2GetReal(c, vr, n, value) },
        );
        every_overlap(
            &ints,
            |r| 1000 + r as i32,
            // SAFETY: as above.
            |vr, n, value| unsafe { fmi2GetInteger(c, vr, n, value) },
        );
        // SAFETY: a live instance, not used afterwards.
        unsafe { fmi2FreeInstance(c) };
    }

    #[test]
    fn the_order_reads_each_reference_before_a_value_covers_it() {
        // The rule of `write_each`, checked by simulation for every distance between the arrays:
        // positions written so far must not cover a reference still to be read.
        for size in [4usize, 8] {
            for n in 0..12usize {
                for e in -(3 * n as isize) - 2..=(2 * n as isize) + 2 {
                    let vr = 1000usize;
                    let value = vr.wrapping_add_signed(4 * e);
                    let split = backward_from(vr, value, n, size);
                    let order = (split..n).rev().chain(0..split);
                    let mut read = vec![false; n];
                    for i in order {
                        read[i] = true;
                        // Value i covers bytes [value + size i, value + size (i + 1)).
                        let (from, to) = (value + size * i, value + size * (i + 1));
                        for (j, done) in read.iter().enumerate() {
                            let at = vr + 4 * j;
                            assert!(
                                *done || at + 4 <= from || at >= to,
                                "size {size}, n {n}, e {e}: value {i} covers reference {j}"
                            );
                        }
                    }
                }
            }
        }
    }
}
