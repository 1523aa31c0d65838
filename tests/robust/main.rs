//! Robustness of the FMI 2.0 C ABI, driven as a C importer drives
//! it (declarations of `tests/robust/abi.rs`, no Rust types of the crate):
//! the seeded fuzz driver, bad parameters, solver faults, concurrency,
//! corrupt FMU states. The soak test is `tests/robust_soak.rs` (its own
//! process, so that its memory figures are its own); the C harness under
//! valgrind and the libFuzzer target run from `scripts/robustness.sh`.
//!
//! Long versions: `PCR_ROBUST_LONG=1 cargo test --release --test robust`
//! (see `docs/robustness.md`).

#![allow(dead_code)] // helpers are shared with the soak test and the fuzz target

// Link the library that exports the fmi2 symbols.
extern crate pcr_fmu;

mod abi;
#[path = "../common/mod.rs"]
mod common;
mod driver;
mod fmu;
mod md;

mod concurrency;
mod faults;
mod fuzz;
mod params;
mod regressions;
mod state;

/// Whether the long versions were asked for.
pub fn long() -> bool {
    std::env::var_os("PCR_ROBUST_LONG").is_some_and(|v| v != "0")
}
