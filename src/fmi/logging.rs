//! Logging through the importer's logger callback, under the categories
//! declared in the model descriptions, switched by `fmi2SetDebugLogging` /
//! `fmi3SetDebugLogging`. Each interface hands its callback over as a
//! [`LogCallback`]; messages never go to stdout, and a NULL logger silently
//! drops them.

use std::ffi::{CStr, CString};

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

/// The importer's logger as one interface calls it (FMI 2.0's `printf`-style
/// `fmi2CallbackLogger`, FMI 3.0's `fmi3LogMessageCallback`), with the
/// environment pointer and instance name it was given.
pub(crate) trait LogCallback {
    /// Whether the importer gave a logger (NULL: every message is dropped).
    fn is_set(&self) -> bool;
    /// Hand `message` to the logger with `level` under `category`.
    fn call(&self, level: Level, category: &CStr, message: &str);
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

/// The logger of one instance: the importer's callback and the switched-on
/// categories.
pub(crate) struct Logger {
    callback: Box<dyn LogCallback>,
    enabled: [bool; Category::ALL.len()],
}

impl Logger {
    /// A logger calling `callback`. With `logging_on` every category is on,
    /// otherwise only errors are logged.
    pub(crate) fn new(callback: Box<dyn LogCallback>, logging_on: bool) -> Self {
        let mut l = Self {
            callback,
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
        self.callback.is_set() && self.enabled[category as usize]
    }

    /// Log `message` under `category` with `level`, if switched on.
    pub(crate) fn log(&self, level: Level, category: Category, message: &str) {
        if !self.enabled(category) || category == Category::All {
            return;
        }
        self.callback
            .call(level, &to_cstring(category.name()), message);
    }
}

/// `s` as a C string, interior NULs replaced by spaces.
pub(crate) fn to_cstring(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}
