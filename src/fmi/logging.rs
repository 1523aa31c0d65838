//! Logging through the importer's logger callback, under the categories
//! declared in the model description, switched by `fmi2SetDebugLogging`.
//!
//! Messages never go to stdout. A NULL logger (or a NULL callbacks struct)
//! silently drops them. Messages are handed over as the format string with
//! every `%` doubled, so that a `printf`-style logger prints them verbatim.

use std::ffi::{c_void, CString};

use super::ffi_types::{fmi2CallbackLogger, fmi2Status};

/// A log category of `<LogCategories>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// Messages of calls that return `fmi2Warning`.
    StatusWarning,
    /// Messages of calls that return `fmi2Discard`.
    StatusDiscard,
    /// Messages of calls that return `fmi2Error`.
    StatusError,
    /// Messages of calls that return `fmi2Fatal` (never used).
    StatusFatal,
    /// Solver progress: iterations and residual of every solve.
    Solver,
    /// Every FMI call with its arguments.
    Calls,
    /// Switches on every category (nothing is logged under it).
    All,
}

impl Category {
    /// All categories, in `<LogCategories>` order.
    pub const ALL: [Category; 7] = [
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::Solver,
        Category::Calls,
        Category::All,
    ];

    /// The declared name.
    pub fn name(self) -> &'static str {
        match self {
            Category::StatusWarning => "logStatusWarning",
            Category::StatusDiscard => "logStatusDiscard",
            Category::StatusError => "logStatusError",
            Category::StatusFatal => "logStatusFatal",
            Category::Solver => "logSolver",
            Category::Calls => "logCalls",
            Category::All => "logAll",
        }
    }

    /// The declared description.
    pub fn description(self) -> &'static str {
        match self {
            Category::StatusWarning => "calls that return fmi2Warning",
            Category::StatusDiscard => "calls that return fmi2Discard",
            Category::StatusError => "calls that return fmi2Error",
            Category::StatusFatal => "calls that return fmi2Fatal",
            Category::Solver => "solver iterations and residuals of every solve",
            Category::Calls => "every FMI call",
            Category::All => "all categories",
        }
    }

    /// The category named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The category of a message of a call returning `status`.
    pub fn of_status(status: fmi2Status) -> Self {
        match status {
            fmi2Status::fmi2OK | fmi2Status::fmi2Pending => Category::Calls,
            fmi2Status::fmi2Warning => Category::StatusWarning,
            fmi2Status::fmi2Discard => Category::StatusDiscard,
            fmi2Status::fmi2Error => Category::StatusError,
            fmi2Status::fmi2Fatal => Category::StatusFatal,
        }
    }
}

/// The logger of one instance: the importer's callback, its environment,
/// the instance name and the switched-on categories.
#[derive(Debug)]
pub struct Logger {
    callback: fmi2CallbackLogger,
    env: *mut c_void,
    instance_name: CString,
    enabled: [bool; Category::ALL.len()],
}

impl Logger {
    /// A logger calling `callback` (may be None) with `env`. With
    /// `logging_on` every category is on, otherwise only errors are logged.
    pub fn new(
        callback: fmi2CallbackLogger,
        env: *mut c_void,
        name: &str,
        logging_on: bool,
    ) -> Self {
        let mut l = Self {
            callback,
            env,
            instance_name: to_cstring(name),
            enabled: [false; Category::ALL.len()],
        };
        l.set_all(logging_on);
        l
    }

    fn set_all(&mut self, on: bool) {
        self.enabled = [on; Category::ALL.len()];
        self.enabled[Category::StatusError as usize] = true;
        self.enabled[Category::StatusFatal as usize] = true;
    }

    /// `fmi2SetDebugLogging`: switch `categories` (all if empty) on or off.
    /// An unknown name switches nothing and is returned as the error.
    pub fn set(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        let parsed: Result<Vec<Category>, String> = categories
            .iter()
            .map(|n| Category::from_name(n).ok_or_else(|| (*n).to_string()))
            .collect();
        let parsed = parsed?;
        if parsed.is_empty() || parsed.contains(&Category::All) {
            self.enabled = [on; Category::ALL.len()];
        } else {
            for c in parsed {
                self.enabled[c as usize] = on;
            }
        }
        Ok(())
    }

    /// Whether `category` is switched on (and a logger exists).
    pub fn enabled(&self, category: Category) -> bool {
        self.callback.is_some() && self.enabled[category as usize]
    }

    /// Log `message` under `category` with `status`, if switched on.
    pub fn log(&self, status: fmi2Status, category: Category, message: &str) {
        if !self.enabled(category) || category == Category::All {
            return;
        }
        let Some(cb) = self.callback else { return };
        let cat = to_cstring(category.name());
        let msg = to_cstring(&message.replace('%', "%%"));
        // SAFETY: `cb` is the importer's logger from fmi2Instantiate, called
        // with its own environment pointer and NUL-terminated strings that
        // live until it returns; the format string has no conversions left.
        unsafe {
            cb(
                self.env,
                self.instance_name.as_ptr(),
                status,
                cat.as_ptr(),
                msg.as_ptr(),
            )
        }
    }
}

/// `s` as a C string, interior NULs replaced by spaces.
pub fn to_cstring(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}
