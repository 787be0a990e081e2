//! The importer's logger callback (FMI 2.0 section 2.1.5) as the [`Sink`] of an instance's
//! [`crate::logging::Logger`].
//!
//! The callback is called with the format `"%s"` and the message as its argument, never with
//! the message as the format, so a `%` in a message or an instance name is harmless.

use std::rc::Rc;

use fmi_sys::fmi2::{fmi2CallbackLogger, fmi2ComponentEnvironment};

use crate::logging::Sink;

/// The sink that calls `callback` with `environment`; `None` when the importer gave no
/// callback.
///
/// # Safety
/// `callback` and `environment` are those of the importer's `fmi2CallbackFunctions`: the
/// callback has the FMI 2.0 signature, and both stay valid while the sink lives (FMI 2.0
/// section 2.1.5: until the instance is freed).
pub unsafe fn sink(
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
) -> Option<Sink> {
    let callback = callback?;
    Some(Rc::new(move |instance, status, category, message| {
        // SAFETY: the function's contract: the importer's callback and environment, still
        // valid; every string is NUL-terminated and outlives the
        // call; the format is a literal "%s".
        unsafe {
            callback(
                environment,
                instance.as_ptr(),
                status.to_fmi(),
                category.name().as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }))
}
