//! Conversions at the C boundary: handles to instances, C arrays to slices, C strings to
//! `&str`, and the panic guard every entry point runs inside.

use std::ffi::{CStr, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use fmi_sys::fmi2::{fmi2Component, fmi2FMUstate, fmi2Status};

use crate::instance::lifecycle::Function;
use crate::instance::{Component, Outcome, StateBox};
use crate::logging::{Category, Status};

/// Marks a live handle; cleared when the instance is freed.
const MAGIC: u64 = u64::from_be_bytes(*b"clutchFM");

/// What an `fmi2Component` points to. `repr(C)`: the magic number comes first in both handle
/// kinds, so that one passed for the other is recognised as not being one.
#[repr(C)]
struct Handle {
    magic: u64,
    component: Box<dyn Component>,
}

/// Gives the importer ownership of a new instance.
pub fn into_handle(component: Box<dyn Component>) -> fmi2Component {
    let handle = Box::new(Handle {
        magic: MAGIC,
        component,
    });
    Box::into_raw(handle).cast::<c_void>()
}

/// The handle behind `c`: `None` for NULL and (as far as can be told) for pointers that are
/// not live instances of this library.
///
/// # Safety
/// `c` is NULL or a pointer returned by [`into_handle`] and not yet freed.
unsafe fn handle<'a>(c: fmi2Component) -> Option<&'a mut Handle> {
    let h = c.cast::<Handle>();
    if h.is_null() {
        return None;
    }
    // The tag is read through the raw pointer before any reference is formed: a `&mut` to
    // something that is not a live `Handle` would already be undefined behaviour.
    // SAFETY: by the contract above, a non-NULL `c` points to a `Handle`, whose first field
    // (`repr(C)`) is the magic number.
    let magic = unsafe { std::ptr::addr_of!((*h).magic).read() };
    if magic != MAGIC {
        return None;
    }
    // SAFETY: a live `Handle` (its tag says so), owned by the importer and used by one call
    // at a time (FMI 2.0 section 2.1.5: an instance is not called from two threads at once).
    unsafe { h.as_mut() }
}

/// Frees the instance behind `c` (NULL is ignored).
///
/// # Safety
/// As for [`handle`]; `c` is not used again.
pub unsafe fn free_handle(c: fmi2Component) {
    // SAFETY: the caller's contract.
    if let Some(h) = unsafe { handle(c) } {
        h.magic = 0;
        // SAFETY: `c` came from `Box::into_raw` in `into_handle` and is freed only once.
        drop(unsafe { Box::from_raw(c.cast::<Handle>()) });
    }
}

/// Marks a live FMU state; cleared when it is freed.
const STATE_MAGIC: u64 = u64::from_be_bytes(*b"clutchST");

/// What an `fmi2FMUstate` points to (`repr(C)`, as [`Handle`]).
#[repr(C)]
pub struct StateHandle {
    magic: u64,
    pub state: StateBox,
}

/// Gives the importer ownership of an FMU state.
pub fn into_state_handle(state: StateBox) -> fmi2FMUstate {
    Box::into_raw(Box::new(StateHandle {
        magic: STATE_MAGIC,
        state,
    }))
    .cast::<c_void>()
}

/// The FMU state behind `s`: `None` for NULL and (as far as can be told) for pointers that are
/// not live FMU states of this library.
///
/// # Safety
/// `s` is NULL or a pointer returned by [`into_state_handle`] and not yet freed.
pub unsafe fn state_handle<'a>(s: fmi2FMUstate) -> Option<&'a mut StateHandle> {
    let h = s.cast::<StateHandle>();
    if h.is_null() {
        return None;
    }
    // The tag first, through the raw pointer, as in [`handle`].
    // SAFETY: by the contract above, a non-NULL `s` points to a `StateHandle`, whose first
    // field (`repr(C)`) is the magic number.
    let magic = unsafe { std::ptr::addr_of!((*h).magic).read() };
    if magic != STATE_MAGIC {
        return None;
    }
    // SAFETY: a live `StateHandle` (its tag says so), owned by the importer.
    unsafe { h.as_mut() }
}

/// Frees the FMU state behind `s`; `false` if it is not one.
///
/// # Safety
/// As for [`state_handle`]; `s` is not used again.
pub unsafe fn free_state_handle(s: fmi2FMUstate) -> bool {
    // SAFETY: the caller's contract.
    let Some(h) = (unsafe { state_handle(s) }) else {
        return false;
    };
    h.magic = 0;
    // SAFETY: `s` came from `Box::into_raw` in `into_state_handle` and is freed only once.
    drop(unsafe { Box::from_raw(s.cast::<StateHandle>()) });
    true
}

/// Runs `body` on the instance behind `c` after checking that `function` is allowed in its
/// current state, inside a panic guard: a panic is logged, poisons the instance and returns
/// `fmi2Fatal`. A NULL or unknown handle gives `fmi2Error` (there is no logger to tell).
///
/// The importer's logger callback runs inside `body`, while the instance is borrowed mutably:
/// a callback that called a function of the same instance would alias that borrow. We rely on
/// FMI 2.0's calling rules, under which an instance's functions are called one at a time and
/// never from inside one of its own callbacks.
///
/// # Safety
/// As for [`handle`].
#[inline(always)]
pub unsafe fn with_instance(
    c: fmi2Component,
    function: Function,
    body: impl FnOnce(&mut dyn Component) -> Outcome,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe {
        guarded(c, function, |comp| {
            comp.enter(function)?;
            body(comp)
        })
    }
}

/// [`with_instance`] for the functions of a master's loop (the numeric getters and setters,
/// `fmi2DoStep`), whose instance method checks first of all that the call is allowed
/// ([`Component::readable`], [`Component::set_reals`], [`Component::do_step`], ..., through the
/// same table): one call into the instance instead of two, some 2 ns of each call's 10. The
/// conversions of the C arguments in `body` come before that check, so a call that is both
/// illegal now and given a NULL array is refused for the array.
///
/// # Safety
/// As for [`handle`]; `body` calls exactly one such method.
#[inline(always)]
pub unsafe fn with_checking_instance(
    c: fmi2Component,
    function: Function,
    body: impl FnOnce(&mut dyn Component) -> Outcome,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { guarded(c, function, body) }
}

/// The handle check and panic guard of [`with_instance`] around `body`.
///
/// # Safety
/// As for [`handle`].
#[inline(always)]
unsafe fn guarded(
    c: fmi2Component,
    function: Function,
    body: impl FnOnce(&mut dyn Component) -> Outcome,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    let Some(h) = (unsafe { handle(c) }) else {
        return Status::Error.to_fmi();
    };
    let result = catch_unwind(AssertUnwindSafe(|| body(h.component.as_mut())));
    match result {
        Ok(Ok(status) | Err(status)) => status.to_fmi(),
        Err(panic) => {
            h.component.poison();
            let what = panic_message(panic.as_ref());
            h.component.logger().log(
                Status::Fatal,
                Category::StatusError,
                &format!(
                    "{}: internal error ({what}); the instance is unusable, free it",
                    function.name()
                ),
            );
            Status::Fatal.to_fmi()
        }
    }
}

pub fn panic_message(panic: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = panic.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = panic.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic".to_owned()
    }
}

/// Largest array an importer may pass: far above any real use (the FMUs have a few hundred
/// variables), far below lengths that would wrap address arithmetic.
const MAX_LEN: usize = 1 << 24;

fn check_len(len: usize, arg: &str) -> Result<(), String> {
    if len > MAX_LEN {
        return Err(format!(
            "{arg} has length {len}, more than the limit {MAX_LEN}"
        ));
    }
    Ok(())
}

/// The `len` elements at `ptr`. `len == 0` gives an empty slice whatever `ptr` is; NULL with
/// `len > 0` is an error naming the argument.
///
/// # Safety
/// A non-NULL `ptr` points to `len` valid elements that outlive the returned slice.
pub unsafe fn slice<'a, T>(ptr: *const T, len: usize, arg: &str) -> Result<&'a [T], String> {
    if len == 0 {
        return Ok(&[]);
    }
    check_len(len, arg)?;
    if ptr.is_null() {
        return Err(format!("{arg} is NULL but its length is {len}"));
    }
    // SAFETY: the caller's contract; `ptr` is non-NULL and `len` is bounded.
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// Mutable version of [`slice`].
///
/// # Safety
/// As for [`slice`], and no other reference to the elements exists.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, len: usize, arg: &str) -> Result<&'a mut [T], String> {
    if len == 0 {
        return Ok(&mut []);
    }
    let ptr = array_mut(ptr, len, arg)?;
    // SAFETY: the caller's contract; `ptr` is non-NULL and `len` is bounded.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, len) })
}

/// The checks of [`slice_mut`] without forming a reference, for an output array that may
/// overlap an input array of the same call: `ptr` back (NULL only when `len` is 0), or the
/// message naming the argument.
pub fn array_mut<T>(ptr: *mut T, len: usize, arg: &str) -> Result<*mut T, String> {
    if len == 0 {
        return Ok(ptr);
    }
    check_len(len, arg)?;
    if ptr.is_null() {
        return Err(format!("{arg} is NULL but its length is {len}"));
    }
    Ok(ptr)
}

/// A C string argument as UTF-8: `None` for NULL.
///
/// # Safety
/// A non-NULL `ptr` is a NUL-terminated string that outlives the result.
pub unsafe fn c_str<'a>(
    ptr: *const std::ffi::c_char,
    arg: &str,
) -> Result<Option<&'a str>, String> {
    if ptr.is_null() {
        return Ok(None);
    }
    // SAFETY: the caller's contract.
    let s = unsafe { CStr::from_ptr(ptr) };
    s.to_str()
        .map(Some)
        .map_err(|_| format!("{arg} is not valid UTF-8: {}", s.to_string_lossy()))
}

/// A required (non-NULL) output pointer argument.
///
/// # Safety
/// A non-NULL `ptr` points to writable storage of a `T` that outlives the result.
pub unsafe fn required<'a, T>(ptr: *mut T, arg: &str) -> Result<&'a mut T, String> {
    // SAFETY: the caller's contract.
    unsafe { ptr.as_mut() }.ok_or_else(|| format!("{arg} is NULL"))
}

#[cfg(test)]
mod tests {
    //! The panic boundary, through the exported functions, with a model that panics on demand
    //! (a panic cannot be provoked through the real models: this is the only way to see the
    //! guard act).

    use std::sync::Mutex;

    use fmi_sys::fmi2::logger::callback_logger_handler;
    use fmi_sys::fmi2::*;

    use super::*;
    use crate::fmi::api;
    use crate::instance::{Instance, Model};
    use crate::logging::Logger;
    use crate::models::cone::Cone;
    use crate::models::panicky::{Panicky, TRIGGER};

    /// What the logger callback forwarded to the `log` crate.
    static LOGGED: Mutex<Vec<(log::Level, String)>> = Mutex::new(Vec::new());

    struct Capture;
    impl log::Log for Capture {
        fn enabled(&self, _: &log::Metadata) -> bool {
            true
        }
        fn log(&self, record: &log::Record) {
            if record.target() == "panicky" {
                LOGGED
                    .lock()
                    .unwrap()
                    .push((record.level(), record.args().to_string()));
            }
        }
        fn flush(&self) {}
    }

    #[test]
    fn a_panic_inside_the_model_is_contained_and_poisons_the_instance() {
        static CAPTURE: Capture = Capture;
        let _ = log::set_logger(&CAPTURE);
        log::set_max_level(log::LevelFilter::Trace);
        // SAFETY: fmi-sys's handler has the FMI signature and ignores the environment.
        let sink = unsafe {
            crate::fmi::logger::sink(Some(callback_logger_handler), std::ptr::null_mut())
        };
        let log = Logger::new(sink, c"panicky".into(), false);
        let c = into_handle(Box::new(Instance::<Panicky>::new(log)));
        let vrs = Cone::description().table.value_references();
        let tau_b = vrs["tau_B"];
        let mut w = 0.0;
        let t: fmi2Real = 0.0;
        // SAFETY: a live handle from `into_handle` and one-element buffers.
        unsafe {
            assert_eq!(
                api::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
                fmi2Status_fmi2OK
            );
            assert_eq!(api::fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
            assert_eq!(api::fmi2ExitInitializationMode(c), fmi2Status_fmi2OK);
            assert_eq!(api::fmi2DoStep(c, t, 1e-3, 1), fmi2Status_fmi2OK);
            assert_eq!(api::fmi2SetReal(c, &tau_b, 1, &TRIGGER), fmi2Status_fmi2OK);
            // The panic stays inside: fmi2Fatal, logged with the function and the reason.
            assert_eq!(api::fmi2DoStep(c, 1e-3, 1e-3, 1), fmi2Status_fmi2Fatal);
            // Poisoned: every call but fmi2FreeInstance is refused with fmi2Fatal.
            assert_eq!(
                api::fmi2GetReal(c, &vrs["w_B"], 1, &mut w),
                fmi2Status_fmi2Fatal
            );
            assert_eq!(api::fmi2Reset(c), fmi2Status_fmi2Fatal);
            assert_eq!(api::fmi2DoStep(c, 1e-3, 1e-3, 1), fmi2Status_fmi2Fatal);
            api::fmi2FreeInstance(c);
        }
        let logged = LOGGED.lock().unwrap();
        assert!(
            logged
                .iter()
                .any(|(level, text)| *level == log::Level::Error
                    && text.contains("fmi2DoStep: internal error (provoked for the test)")),
            "{logged:?}"
        );
        assert!(
            logged
                .iter()
                .any(|(_, text)| text.contains("fmi2GetReal: the instance is unusable")),
            "{logged:?}"
        );
    }
}
