//! Link flags of the FMU binary.
//!
//! `-z nodelete`: the library stays mapped after `dlclose`. Its process-wide
//! caches (the variable tables and generated model descriptions, built once
//! on first use) then stay reachable instead of leaking each time an importer
//! such as fmpy unloads and reloads the FMU.
fn main() {
    println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    println!("cargo:rerun-if-changed=build.rs");
}
