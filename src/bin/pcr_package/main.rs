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
//! Usage: `pcr-package [--lib PATH] [--out DIR] [--write-model-descriptions] [--check]`
//! (`--check`: only compare the committed descriptions, write no archive).

mod archive;
mod docs;
mod fmi2;
mod fmi3;
mod header;
mod xml;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use pcr_fmu::fmi::Model;

/// The FMI version of an archive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Version {
    /// FMI 2.0: Co-Simulation and Model Exchange.
    Fmi2,
    /// FMI 3.0: Co-Simulation.
    Fmi3,
}

impl Version {
    const ALL: [Version; 2] = [Version::Fmi2, Version::Fmi3];

    /// The platform folder of the binary (FMI 2.0 name, FMI 3.0 tuple).
    fn platform(self) -> &'static str {
        match self {
            Version::Fmi2 => "linux64",
            Version::Fmi3 => "x86_64-linux",
        }
    }

    fn dir(self) -> &'static str {
        match self {
            Version::Fmi2 => "fmi2",
            Version::Fmi3 => "fmi3",
        }
    }

    /// The description of `model` and its GUID / instantiation token.
    fn description(self, model: Model) -> (String, String) {
        match self {
            Version::Fmi2 => fmi2::description(model),
            Version::Fmi3 => fmi3::description(model),
        }
    }
}

/// Path of the committed model description.
fn committed(root: &Path, version: Version, model: Model) -> PathBuf {
    root.join("modelDescription")
        .join(version.dir())
        .join(format!("{}.xml", model.identifier()))
}

fn main() -> ExitCode {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut lib = root.join("target/release/libpcr_fmu.so");
    let mut out = root.join("target/fmu");
    let (mut write, mut check_only) = (false, false);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--write-model-descriptions" => write = true,
            "--check" => check_only = true,
            "--lib" => lib = args.next().map(PathBuf::from).unwrap_or(lib),
            "--out" => out = args.next().map(PathBuf::from).unwrap_or(out),
            _ => {
                eprintln!(
                    "usage: pcr-package [--lib PATH] [--out DIR] [--write-model-descriptions] [--check]"
                );
                return ExitCode::FAILURE;
            }
        }
    }
    let mut ok = true;
    for version in Version::ALL {
        for model in Model::ALL {
            let path = committed(&root, version, model);
            let (xml, _) = version.description(model);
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
    let so = match std::fs::read(&lib) {
        Ok(b) => b,
        Err(e) => {
            eprintln!(
                "cannot read {} ({e}); run `cargo build --release --lib` first",
                lib.display()
            );
            return ExitCode::FAILURE;
        }
    };
    for version in Version::ALL {
        let dir = match version {
            Version::Fmi2 => out.clone(),
            Version::Fmi3 => out.join("fmi3"),
        };
        for model in Model::ALL {
            match archive::write_fmu(model, version, &so, &dir) {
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
