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
        "Mode changes located inside a step (lock, unlock, reversal) with their times",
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
        "Everything, including each life-cycle call and integrator statistics per step",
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

    /// `fmi2SetDebugLogging`: an empty list switches the debug categories (`logEvents`,
    /// `logAll`); named categories are switched individually. Unknown names are an error
    /// naming them, and change nothing.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        if categories.is_empty() {
            self.enabled[Category::Events as usize] = on;
            self.enabled[Category::All as usize] = on;
            return Ok(());
        }
        let mut indices = Vec::with_capacity(categories.len());
        for name in categories {
            match CATEGORIES.iter().position(|(c, _)| c == name) {
                Some(i) => indices.push(i),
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
        for i in indices {
            self.enabled[i] = on;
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
