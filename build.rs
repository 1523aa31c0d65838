//! The GUIDs (FMI 2.0) and instantiation tokens (FMI 3.0) of both FMUs, as
//! constants for the runtime library: read from the committed model
//! descriptions `modelDescription/fmi{2,3}/<Model>.xml`, which the packager
//! (`pcr-package`) writes from the variable table and checks on every
//! build of the FMUs (`tests/fmi_table.rs` checks them too). The runtime
//! library thus carries no XML generator and no process-wide cache.
//!
//! A missing description, or one without its token, stops the build with
//! the command that writes them:
//! `cargo run --bin pcr-package -- --write-model-descriptions`. (A
//! description that no longer matches the table is found by `pcr-package`,
//! which then writes no archive, and by `tests/fmi_table.rs`.)
//!
//! On macOS the shared library's install name is `@rpath/libpcr_fmu.dylib`,
//! so that a program linked to it finds it through its own run paths and
//! never through the folder it was built in; and every binary of the crate
//! is linked with `-dead_strip_dylibs`, so that it loads no library it takes
//! no symbol from (the `libc` crate asks for `libiconv` on macOS, which the
//! crate never calls): `libSystem` alone.

use std::path::Path;

fn token(version: &str, model: &str, attribute: &str) -> String {
    let path = Path::new("modelDescription")
        .join(version)
        .join(format!("{model}.xml"));
    println!("cargo:rerun-if-changed={}", path.display());
    let fix = "run `cargo run --bin pcr-package -- --write-model-descriptions`";
    let xml = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{} cannot be read ({e}): {fix}", path.display()));
    let key = format!("{attribute}=\"");
    let token = xml
        .find(&key)
        .and_then(|i| {
            let rest = &xml[i + key.len()..];
            rest.find('"').map(|j| rest[..j].to_string())
        })
        .unwrap_or_default();
    let braced = token.len() == 38 && token.starts_with('{') && token.ends_with('}');
    assert!(
        braced,
        "{} has no {attribute} of the form {{uuid}} (found {token:?}): {fix}",
        path.display()
    );
    token
}

fn main() {
    let mut out = String::new();
    for (konst, version, attribute) in [
        ("FMI2_GUID", "fmi2", "guid"),
        ("FMI3_TOKEN", "fmi3", "instantiationToken"),
    ] {
        let f = token(version, "PcrForward", attribute);
        let i = token(version, "PcrInverse", attribute);
        let w = token(version, "PcrWrench", attribute);
        out.push_str(&format!(
            "/// `{attribute}` of \
             `modelDescription/{version}/{{PcrForward,PcrInverse,PcrWrench}}.xml`.\n\
             pub(crate) const {konst}: [&str; 3] = [{f:?}, {i:?}, {w:?}];\n"
        ));
    }
    let dir = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    std::fs::write(Path::new(&dir).join("tokens.rs"), out).expect("OUT_DIR is writable");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("macos") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-install_name,@rpath/libpcr_fmu.dylib");
        println!("cargo:rustc-link-arg=-Wl,-dead_strip_dylibs");
    }
    println!("cargo:rerun-if-changed=build.rs");
}
