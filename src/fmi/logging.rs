//! Logging through the importer's logger callback (FMI 2.0's
//! `printf`-style `fmi2CallbackLogger` or FMI 3.0's
//! `fmi3LogMessageCallback`), under the categories declared in the model
//! descriptions, switched by `fmi2SetDebugLogging` / `fmi3SetDebugLogging`.
//!
//! Messages never go to stdout. A NULL logger silently drops them. FMI 2.0
//! messages are handed over as the format string with every `%` doubled,
//! so that a `printf`-style logger prints them verbatim.

use std::ffi::{c_void, CString};

use super::fmi2::types::fmi2CallbackLogger;
use super::fmi3::types::fmi3LogMessageCallback;

/// The status a message is logged with (the same codes in FMI 2.0 and 3.0).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Level {
    /// OK.
    Ok = 0,
    /// Warning.
    Warning = 1,
    /// Discard.
    Discard = 2,
    /// Error.
    Error = 3,
}

/// The importer's logger.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Callback {
    /// FMI 2.0 (may be NULL).
    Fmi2(fmi2CallbackLogger),
    /// FMI 3.0 (may be NULL).
    Fmi3(fmi3LogMessageCallback),
}

/// A log category of `<LogCategories>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Category {
    /// Messages of calls that return a warning.
    StatusWarning,
    /// Messages of calls that return discard.
    StatusDiscard,
    /// Messages of calls that return an error.
    StatusError,
    /// Messages of calls that return fatal (never used).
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
    pub(crate) const ALL: [Category; 7] = [
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::Solver,
        Category::Calls,
        Category::All,
    ];

    /// The declared name.
    pub(crate) fn name(self) -> &'static str {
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
    pub(crate) fn description(self) -> &'static str {
        match self {
            Category::StatusWarning => "calls that return a warning",
            Category::StatusDiscard => "calls that return discard",
            Category::StatusError => "calls that return an error",
            Category::StatusFatal => "calls that return fatal (never used)",
            Category::Solver => "solver iterations and residuals of every solve",
            Category::Calls => "every FMI call",
            Category::All => "all categories",
        }
    }

    /// The category named `name`.
    pub(crate) fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// The logger of one instance: the importer's callback, its environment,
/// the instance name and the switched-on categories.
#[derive(Debug)]
pub(crate) struct Logger {
    callback: Callback,
    env: *mut c_void,
    instance_name: CString,
    enabled: [bool; Category::ALL.len()],
}

impl Logger {
    /// A logger calling `callback` (may be None) with `env`. With
    /// `logging_on` every category is on, otherwise only errors are logged.
    pub(crate) fn new(callback: Callback, env: *mut c_void, name: &str, logging_on: bool) -> Self {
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
    pub(crate) fn set(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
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
    pub(crate) fn enabled(&self, category: Category) -> bool {
        let present = match self.callback {
            Callback::Fmi2(c) => c.is_some(),
            Callback::Fmi3(c) => c.is_some(),
        };
        present && self.enabled[category as usize]
    }

    /// Log `message` under `category` with `status`, if switched on.
    pub(crate) fn log(&self, level: Level, category: Category, message: &str) {
        if !self.enabled(category) || category == Category::All {
            return;
        }
        let cat = to_cstring(category.name());
        match self.callback {
            Callback::Fmi2(Some(cb)) => {
                let msg = to_cstring(&message.replace('%', "%%"));
                // SAFETY: `cb` is the importer's logger from fmi2Instantiate,
                // called with its own environment pointer and NUL-terminated
                // strings that live until it returns; the format string has
                // no conversions left.
                unsafe {
                    cb(
                        self.env,
                        self.instance_name.as_ptr(),
                        level.into(),
                        cat.as_ptr(),
                        msg.as_ptr(),
                    )
                }
            }
            Callback::Fmi3(Some(cb)) => {
                let msg = to_cstring(message);
                // SAFETY: `cb` is the importer's logger from
                // fmi3Instantiate*, called with its own environment pointer
                // and NUL-terminated strings that live until it returns.
                unsafe { cb(self.env, level.into(), cat.as_ptr(), msg.as_ptr()) }
            }
            _ => {}
        }
    }
}

/// `s` as a C string, interior NULs replaced by spaces.
pub(crate) fn to_cstring(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}
