//! `pcr-package`: writes the FMUs from the release cdylib (built beforehand
//! by `cargo build --release --lib`):
//!
//! - FMI 2.0 (Co-Simulation and Model Exchange): `target/fmu/PcrForward.fmu`,
//!   `target/fmu/PcrInverse.fmu`;
//! - FMI 3.0 Co-Simulation: `target/fmu/fmi3/PcrForward.fmu`,
//!   `target/fmu/fmi3/PcrInverse.fmu`.
//!
//! The model descriptions are generated here, from the library's variable
//! table, and checked against the committed `modelDescription/fmi{2,3}/`
//! copies (`--write-model-descriptions` rewrites them, and the generated
//! variable tables of `docs/fmu.md`); a difference writes no archive. The
//! library reads
//! its GUIDs and instantiation tokens from those copies at build time
//! (`build.rs`), so it carries no XML generator.
//!
//! Every archive carries the binaries of the platforms given with `--lib`
//! (see [`target::Platform`] for their folders):
//!
//! ```text
//! pcr-package [--lib PLATFORM=PATH]... [--out DIR] [--write-model-descriptions] [--check]
//! ```
//!
//! `PLATFORM` is `linux64`, `win64` or `aarch64-linux`; `--lib PATH` is
//! `--lib linux64=PATH`, and with no `--lib` the archives carry the host's
//! `target/release/libpcr_fmu.so`. Each file must exist and be a library of
//! its platform (ELF or PE, and the machine when the header says it), so a
//! missing build is an error, never a smaller FMU. `scripts/build_fmus.sh`
//! builds the libraries and passes them. `--check`: only compare the
//! committed descriptions, write no archive.

mod header;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use pcr_fmu::fmi::Model;

use pcr_fmu::fmi::FmuRobot;
use pcr_fmu::package as docs;
use pcr_fmu::package::{self as archive, description, Platform, Version};

/// Path of the committed model description.
fn committed(root: &Path, version: Version, model: Model) -> PathBuf {
    root.join("modelDescription")
        .join(version.dir())
        .join(format!("{}.xml", model.identifier()))
}

fn usage() -> ExitCode {
    eprintln!(
        "usage: pcr-package [--lib PLATFORM=PATH]... [--out DIR] [--write-model-descriptions] \
         [--check]\n  PLATFORM: {} (--lib PATH: linux64)",
        Platform::ALL.map(Platform::name).join(", ")
    );
    ExitCode::FAILURE
}

/// `PLATFORM=PATH`, or `PATH` for linux64.
fn parse_lib(arg: &str) -> Result<(Platform, PathBuf), String> {
    match arg.split_once('=') {
        Some((name, path)) => match Platform::from_name(name) {
            Some(p) if !path.is_empty() => Ok((p, PathBuf::from(path))),
            Some(p) => Err(format!("--lib {}=: no path", p.name())),
            None => Err(format!(
                "--lib {arg}: unknown platform '{name}' ({})",
                Platform::ALL.map(Platform::name).join(", ")
            )),
        },
        None => Ok((Platform::Linux64, PathBuf::from(arg))),
    }
}

fn main() -> ExitCode {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut libs: Vec<(Platform, PathBuf)> = Vec::new();
    let mut out = root.join("target/fmu");
    let (mut write, mut check_only) = (false, false);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--write-model-descriptions" => write = true,
            "--check" => check_only = true,
            "--lib" => match args.next().as_deref().map(parse_lib) {
                Some(Ok((platform, path))) => {
                    if libs.iter().any(|(p, _)| *p == platform) {
                        eprintln!("--lib {} given twice", platform.name());
                        return ExitCode::FAILURE;
                    }
                    libs.push((platform, path));
                }
                Some(Err(e)) => {
                    eprintln!("{e}");
                    return ExitCode::FAILURE;
                }
                None => return usage(),
            },
            "--out" => match args.next() {
                Some(o) => out = PathBuf::from(o),
                None => return usage(),
            },
            _ => return usage(),
        }
    }
    let mut ok = true;
    for version in Version::ALL {
        for model in Model::ALL {
            let path = committed(&root, version, model);
            let (xml, _) = description(version, model, &FmuRobot::Pacoma);
            if write {
                let written = path
                    .parent()
                    .map_or(Ok(()), std::fs::create_dir_all)
                    .and_then(|_| std::fs::write(&path, &xml));
                if let Err(e) = written {
                    eprintln!("cannot write {}: {e}", path.display());
                    return ExitCode::FAILURE;
                }
                println!("wrote {}", path.display());
            } else if std::fs::read_to_string(&path).unwrap_or_default() != xml {
                eprintln!(
                    "{} differs from the description generated from the table; run \
                     `cargo run --bin pcr-package -- --write-model-descriptions` and rebuild",
                    path.display()
                );
                ok = false;
            }
        }
    }
    let h = root.join("include/pcr.h");
    let text = header::header();
    if std::fs::read_to_string(&h).ok().as_deref() != Some(text.as_str()) {
        if write {
            let written = std::fs::create_dir_all(root.join("include"))
                .and_then(|_| std::fs::write(&h, &text));
            if let Err(e) = written {
                eprintln!("cannot write {}: {e}", h.display());
                return ExitCode::FAILURE;
            }
            println!("wrote {}", h.display());
        } else {
            eprintln!(
                "{} differs from the header generated from the table; run \
                 `cargo run --bin pcr-package -- --write-model-descriptions`",
                h.display()
            );
            ok = false;
        }
    }
    let doc = root.join("docs/fmu.md");
    match std::fs::read_to_string(&doc)
        .ok()
        .and_then(|t| docs::with_markdown_tables(&t).map(|new| (t, new)))
    {
        None => {
            eprintln!(
                "{} lacks the generated part ({} ... {})",
                doc.display(),
                docs::MARKDOWN_BEGIN,
                docs::MARKDOWN_END
            );
            ok = false;
        }
        Some((old, new)) if old != new => {
            if write {
                if let Err(e) = std::fs::write(&doc, new) {
                    eprintln!("cannot write {}: {e}", doc.display());
                    return ExitCode::FAILURE;
                }
                println!("wrote {}", doc.display());
            } else {
                eprintln!(
                    "{}: its variable tables differ from the table; run \
                     `cargo run --bin pcr-package -- --write-model-descriptions`",
                    doc.display()
                );
                ok = false;
            }
        }
        Some(_) => {}
    }
    if !ok {
        // No archive is written from descriptions the library does not know.
        return ExitCode::FAILURE;
    }
    if check_only || write {
        return ExitCode::SUCCESS;
    }
    if libs.is_empty() {
        libs.push((Platform::Linux64, root.join("target/release/libpcr_fmu.so")));
    }
    // In the order of Platform::ALL, whatever the order of the arguments.
    libs.sort_by_key(|(p, _)| Platform::ALL.iter().position(|q| q == p));
    let mut binaries: Vec<(Platform, Vec<u8>)> = Vec::new();
    for (platform, path) in &libs {
        let bytes = match std::fs::read(path) {
            Ok(b) => b,
            Err(e) => {
                eprintln!(
                    "cannot read the {} library {} ({e}); build it first (scripts/build_fmus.sh)",
                    platform.name(),
                    path.display()
                );
                return ExitCode::FAILURE;
            }
        };
        if let Err(e) = platform.check(&bytes) {
            eprintln!(
                "{} is not a shared library for {}: {e}",
                path.display(),
                platform.name()
            );
            return ExitCode::FAILURE;
        }
        binaries.push((*platform, bytes));
    }
    for version in Version::ALL {
        let dir = match version {
            Version::Fmi2 => out.clone(),
            Version::Fmi3 => out.join("fmi3"),
        };
        for model in Model::ALL {
            match archive::write_fmu(model, version, &binaries, &dir) {
                Ok(p) => println!("{}", p.display()),
                Err(e) => {
                    eprintln!("cannot write the {} FMU: {e}", model.identifier());
                    return ExitCode::FAILURE;
                }
            }
        }
    }
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 64-byte ELF header for `machine`.
    fn elf(machine: u16) -> Vec<u8> {
        let mut b = vec![0u8; 64];
        b[..4].copy_from_slice(b"\x7fELF");
        b[18..20].copy_from_slice(&machine.to_le_bytes());
        b
    }

    /// A DOS stub pointing at a PE header for `machine`.
    fn pe(machine: u16) -> Vec<u8> {
        let mut b = vec![0u8; 0x90];
        b[..2].copy_from_slice(b"MZ");
        b[0x3c..0x40].copy_from_slice(&0x80u32.to_le_bytes());
        b[0x80..0x84].copy_from_slice(b"PE\0\0");
        b[0x84..0x86].copy_from_slice(&machine.to_le_bytes());
        b
    }

    #[test]
    fn each_platform_takes_only_its_own_libraries() {
        assert!(Platform::Linux64.check(&elf(62)).is_ok());
        assert!(Platform::Linux64.check(&elf(183)).is_err());
        assert!(Platform::Aarch64Linux.check(&elf(183)).is_ok());
        assert!(Platform::Aarch64Linux.check(&elf(62)).is_err());
        assert!(Platform::Win64.check(&pe(0x8664)).is_ok());
        assert!(Platform::Win64.check(&pe(0xaa64)).is_err());
        assert!(Platform::Win64.check(&elf(62)).is_err());
        assert!(Platform::Linux64.check(&pe(0x8664)).is_err());
        assert!(Platform::Win64.check(b"MZ").is_err());
    }

    #[test]
    fn lib_arguments_name_a_platform_or_default_to_linux64() {
        assert_eq!(
            parse_lib("win64=a/b.dll").unwrap(),
            (Platform::Win64, PathBuf::from("a/b.dll"))
        );
        assert_eq!(
            parse_lib("x.so").unwrap(),
            (Platform::Linux64, PathBuf::from("x.so"))
        );
        assert!(parse_lib("darwin64=x.dylib").is_err());
        assert!(parse_lib("win64=").is_err());
    }

    #[test]
    fn binary_folders_follow_each_fmi_version() {
        let folders = |v| Platform::ALL.map(|p| format!("{}.{}", p.folder(v), p.extension()));
        assert_eq!(
            folders(Version::Fmi2),
            ["linux64.so", "win64.dll", "aarch64-linux.so"]
        );
        assert_eq!(
            folders(Version::Fmi3),
            ["x86_64-linux.so", "x86_64-windows.dll", "aarch64-linux.so"]
        );
    }
}
