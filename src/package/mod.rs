//! The FMU packager: model descriptions generated from the variable table
//! ([`crate::fmi::table`]) for FMI 2.0 and FMI 3.0, the archives' other
//! files, and the archives themselves, for PACOMA (the shipped FMUs, by
//! `pcr-package`) or a described robot (`pcr fmu`, [`FmuRobot`]).
//!
//! A layer above the FMI layer: the runtime library's FMI functions never
//! call it (they read their tokens from the committed descriptions, see
//! `build.rs`).
//!
//! [`FmuRobot`]: crate::fmi::FmuRobot

mod archive;
mod description;
mod docs;
mod fmi2;
mod fmi3;
mod target;
mod xml;

pub use archive::{write_fmu, write_fmu_file};
pub use description::description;
pub use docs::{
    documentation, markdown_tables, with_markdown_tables, LICENSE, MARKDOWN_BEGIN, MARKDOWN_END,
};
pub use target::{universal_cpus, Platform, Version};
pub use xml::{causality, escape, format_real, DEFAULT_EXPERIMENT, UNITS};
