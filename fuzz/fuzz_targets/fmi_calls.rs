//! libFuzzer target: the bytes are a program of fmi2 calls, interpreted by
//! the same driver as the seeded `cargo test` (`tests/robust/driver.rs`),
//! which checks the invariants after every call. Any panic (also one the
//! FMU catches) aborts, and AddressSanitizer reports memory errors.

#![no_main]
#![allow(dead_code)]

extern crate pcr_fmu;

#[path = "../../tests/robust/abi.rs"]
mod abi;
#[path = "../../tests/robust/driver.rs"]
mod driver;
#[path = "../../tests/robust/md.rs"]
mod md;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut world = driver::World::new();
    world.run(data);
});
