//! `pcr-package`: writes `target/fmu/PcrForward.fmu` and
//! `target/fmu/PcrInverse.fmu` from the release cdylib (built beforehand by
//! `cargo build --release --lib`), and checks (or, with
//! `--write-model-descriptions`, rewrites) the committed
//! `modelDescription/*.xml`.
//!
//! Usage: `pcr-package [--lib PATH] [--out DIR] [--write-model-descriptions]`

use std::path::PathBuf;
use std::process::ExitCode;

use pcr_fmu::fmi::model_description::xml;
use pcr_fmu::fmi::packaging::{committed_description, write_fmu};
use pcr_fmu::fmi::variables::Model;

fn main() -> ExitCode {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut lib = root.join("target/release/libpcr_fmu.so");
    let mut out = root.join("target/fmu");
    let mut write = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--write-model-descriptions" => write = true,
            "--lib" => lib = args.next().map(PathBuf::from).unwrap_or(lib),
            "--out" => out = args.next().map(PathBuf::from).unwrap_or(out),
            _ => {
                eprintln!(
                    "usage: pcr-package [--lib PATH] [--out DIR] [--write-model-descriptions]"
                );
                return ExitCode::FAILURE;
            }
        }
    }
    let mut ok = true;
    for model in Model::ALL {
        let path = committed_description(&root, model);
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        if write {
            if let Err(e) = std::fs::create_dir_all(root.join("modelDescription"))
                .and_then(|_| std::fs::write(&path, xml(model)))
            {
                eprintln!("cannot write {}: {e}", path.display());
                return ExitCode::FAILURE;
            }
            println!("wrote {}", path.display());
        } else if committed != xml(model) {
            eprintln!(
                "{} differs from the generated description; run with --write-model-descriptions",
                path.display()
            );
            ok = false;
        }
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
    for model in Model::ALL {
        match write_fmu(model, &so, &out) {
            Ok(p) => println!("{}", p.display()),
            Err(e) => {
                eprintln!("cannot write the {} FMU: {e}", model.identifier());
                return ExitCode::FAILURE;
            }
        }
    }
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
