//! The importer's logger callback, its categories and their filtering (FMI 2.0 section 2.1.5).
//!
//! The callback is called with the format `"%s"` and the message as its argument, never with
//! the message as the format, so a `%` in a message or an instance name is harmless. Errors
//! and warnings are always reported (a user must see why a call failed, whatever the debug
//! logging setting); `logEvents` and `logAll` follow `loggingOn` and `fmi2SetDebugLogging`.

use std::ffi::CString;

use fmi_sys::fmi2::{fmi2CallbackLogger, fmi2ComponentEnvironment};

use crate::instance::Status;

/// The log categories declared in `<LogCategories>`: `(name, description)`.
pub const CATEGORIES: [(&str, &str); 4] = [
    (
        "logEvents",
        "Mode changes (lock, unlock, reversal) with the times they are located at",
    ),
    (
        "logStatusWarning",
        "Why a call returned fmi2Warning (on unless switched off)",
    ),
    (
        "logStatusError",
        "Why a call returned fmi2Error or fmi2Fatal (on unless switched off)",
    ),
    (
        "logAll",
        "All messages, including each life-cycle call and integrator statistics per step",
    ),
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events = 0,
    StatusWarning = 1,
    StatusError = 2,
    All = 3,
}

impl Category {
    fn name(self) -> &'static std::ffi::CStr {
        match self {
            Category::Events => c"logEvents",
            Category::StatusWarning => c"logStatusWarning",
            Category::StatusError => c"logStatusError",
            Category::All => c"logAll",
        }
    }
}

/// The logger of one instance; plain data apart from the importer's pointers.
#[derive(Clone, Debug)]
pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; 4],
}

impl Logger {
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: CString,
        logging_on: bool,
    ) -> Logger {
        Logger {
            callback,
            environment,
            instance_name,
            enabled: [logging_on, true, true, logging_on],
        }
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("(instance)")
    }

    /// Whether messages of `category` reach the importer (lets callers skip formatting).
    pub fn enabled(&self, category: Category) -> bool {
        self.callback.is_some()
            && (self.enabled[category as usize] || self.enabled[Category::All as usize])
    }

    /// `fmi2SetDebugLogging` (FMI 2.0 section 2.1.5). `loggingOn` with an empty list enables
    /// every category; with a list, exactly the listed debug categories (`logEvents`,
    /// `logAll`) are enabled, and listed status categories too. Switching off with an empty
    /// list disables the debug categories, with a list the listed ones. Error and warning
    /// reports stay on unless switched off by name: a user must see why a call failed.
    /// Unknown names are an error naming them, and change nothing.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        let mut listed = [false; 4];
        for name in categories {
            match CATEGORIES.iter().position(|(c, _)| c == name) {
                Some(i) => listed[i] = true,
                None => {
                    let known: Vec<&str> = CATEGORIES.iter().map(|(c, _)| *c).collect();
                    return Err(format!(
                        "categories contains \"{name}\", which is not a log category of this \
                         FMU (known: {})",
                        known.join(", ")
                    ));
                }
            }
        }
        let is_debug = |i: usize| i == Category::Events as usize || i == Category::All as usize;
        for (i, (enabled, listed)) in self.enabled.iter_mut().zip(listed).enumerate() {
            if categories.is_empty() {
                if on || is_debug(i) {
                    *enabled = on;
                }
            } else if listed {
                *enabled = on;
            } else if on && is_debug(i) {
                *enabled = false;
            }
        }
        Ok(())
    }

    /// Sends `message` under `category` with `status`, if that category is enabled.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        if !self.enabled(category) {
            return;
        }
        let text = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
        // SAFETY: the importer's callback, called with the documented FMI 2.0 signature; every
        // string is NUL-terminated and outlives the call; the format is a literal "%s".
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status.to_fmi(),
                category.name().as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }

    pub fn error(&self, message: &str) {
        self.log(Status::Error, Category::StatusError, message);
    }

    pub fn warning(&self, message: &str) {
        self.log(Status::Warning, Category::StatusWarning, message);
    }
}
