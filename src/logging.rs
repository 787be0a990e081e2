//! What a call returns and what the importer is told: the FMI statuses, the log categories of
//! `<LogCategories>`, and the logger of one instance with its filtering (FMI 2.0 section
//! 2.1.5). A leaf of the module graph (the instance, the model description and the C boundary
//! all use it); the importer's C callback reaches it as a [`Sink`] made by
//! [`crate::fmi::logger`], so no unsafe code lives here.
//!
//! Errors and warnings are always reported (a user must see why a call failed, whatever the
//! debug logging setting); `logEvents` and `logAll` follow `loggingOn` and
//! `fmi2SetDebugLogging`.

use std::ffi::{CStr, CString};
use std::rc::Rc;

use fmi_sys::fmi2;

/// The status an FMI function returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

impl Status {
    pub fn to_fmi(self) -> fmi2::fmi2Status {
        match self {
            Status::Ok => fmi2::fmi2Status_fmi2OK,
            Status::Warning => fmi2::fmi2Status_fmi2Warning,
            Status::Discard => fmi2::fmi2Status_fmi2Discard,
            Status::Error => fmi2::fmi2Status_fmi2Error,
            Status::Fatal => fmi2::fmi2Status_fmi2Fatal,
        }
    }
}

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
    /// The category's name, as the logger callback receives it.
    pub fn name(self) -> &'static std::ffi::CStr {
        match self {
            Category::Events => c"logEvents",
            Category::StatusWarning => c"logStatusWarning",
            Category::StatusError => c"logStatusError",
            Category::All => c"logAll",
        }
    }
}

/// Where an instance's messages go: `(instance name, status, category, message)`. Made from
/// the importer's callback by the C boundary ([`crate::fmi::logger::sink`]).
pub type Sink = Rc<dyn Fn(&CStr, Status, Category, &CStr)>;

/// The logger of one instance: where its messages go, the instance's name, and which
/// categories are on.
#[derive(Clone)]
pub struct Logger {
    sink: Option<Sink>,
    instance_name: CString,
    enabled: [bool; 4],
}

impl std::fmt::Debug for Logger {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Logger")
            .field("sink", &self.sink.is_some())
            .field("instance_name", &self.instance_name)
            .field("enabled", &self.enabled)
            .finish()
    }
}

impl Logger {
    /// A logger sending to `sink` (none: messages are dropped), with `logEvents` and `logAll`
    /// on as `fmi2Instantiate`'s `loggingOn` says.
    pub fn new(sink: Option<Sink>, instance_name: CString, logging_on: bool) -> Logger {
        Logger {
            sink,
            instance_name,
            enabled: [logging_on, true, true, logging_on],
        }
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("(instance)")
    }

    /// Whether messages of `category` reach the importer (lets callers skip formatting).
    #[inline]
    pub fn enabled(&self, category: Category) -> bool {
        self.sink.is_some()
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
        let Some(sink) = &self.sink else {
            return;
        };
        if !self.enabled(category) {
            return;
        }
        let text = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
        sink(&self.instance_name, status, category, &text);
    }

    pub fn error(&self, message: &str) {
        self.log(Status::Error, Category::StatusError, message);
    }

    pub fn warning(&self, message: &str) {
        self.log(Status::Warning, Category::StatusWarning, message);
    }
}
