//! `pcr fmu`: an FMU for any robot, from the binaries of the shipped FMUs
//! (no Rust toolchain needed): the model description generated for the
//! robot, the robot as `resources/robot.json` (`pcr_fmu::package`).

use std::io::Read;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use pcr_fmu::fmi::{FmuRobot, Model};
use pcr_fmu::package::{self, Platform, Version};

use crate::failure::Failure;
use crate::problem::robot_from;

/// Which problem the FMU solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    /// Platform pose + wrench -> actuator coordinates (`PcrInverse`).
    Inverse,
    /// Actuator coordinates + wrench -> platform pose (`PcrForward`).
    Forward,
    /// Actuator coordinates + measured efforts -> pose and external wrench (`PcrWrench`).
    Wrench,
}

/// Arguments of `pcr fmu`.
#[derive(Debug, Args)]
pub struct FmuArgs {
    /// The problem: inverse (PcrInverse), forward (PcrForward) or wrench (PcrWrench).
    #[arg(long, value_enum)]
    pub model: ModelArg,
    /// FMI version: 2 (Co-Simulation and Model Exchange) or 3 (Co-Simulation).
    #[arg(long, default_value = "2", value_parser = ["2", "3"])]
    pub fmi: String,
    /// The FMU to write.
    #[arg(long, value_name = "FILE.fmu")]
    pub out: PathBuf,
    /// The folder of the shipped FMUs whose binaries the FMU takes
    /// (`PcrInverse.fmu`, `PcrForward.fmu`, `PcrWrench.fmu`, `fmi3/…`) [default: the release
    /// bundle's `fmus/` beside `bin/`, or `target/fmu` of a build tree].
    #[arg(long, value_name = "DIR")]
    pub from: Option<PathBuf>,
}

/// The folders where the shipped FMUs may lie, relative to the running
/// `pcr`: the release bundle's `bin/<platform>/pcr` → `fmus/`, a build
/// tree's `target/release/pcr` → `target/fmu`.
fn default_sources() -> Vec<PathBuf> {
    let exe = std::env::current_exe().ok();
    let dir = exe.as_deref().and_then(Path::parent);
    let mut out = Vec::new();
    if let Some(d) = dir {
        out.push(d.join("../../fmus"));
        out.push(d.join("../fmu"));
    }
    out
}

/// `pcr --robot R fmu …`: write the FMU and print its path.
pub fn make(args: &FmuArgs, spec: Option<&str>) -> Result<(), Failure> {
    let model = match args.model {
        ModelArg::Inverse => Model::Inverse,
        ModelArg::Forward => Model::Forward,
        ModelArg::Wrench => Model::Wrench,
    };
    let version = if args.fmi == "3" {
        Version::Fmi3
    } else {
        Version::Fmi2
    };
    let robot = robot_from(spec, None, false, None)?;
    let fmu_robot = match spec.unwrap_or("pacoma") {
        "pacoma" => FmuRobot::Pacoma,
        _ => FmuRobot::from_description(robot.description())
            .map_err(|e| Failure::Usage(format!("--robot: {e}")))?,
    };
    let file = match version {
        Version::Fmi2 => format!("{}.fmu", model.identifier()),
        Version::Fmi3 => format!("fmi3/{}.fmu", model.identifier()),
    };
    let sources = match &args.from {
        Some(dir) => vec![dir.clone()],
        None => default_sources(),
    };
    let Some(shipped) = sources.iter().map(|d| d.join(&file)).find(|p| p.is_file()) else {
        let looked: Vec<String> = sources
            .iter()
            .map(|d| d.join(&file).display().to_string())
            .collect();
        return Err(Failure::Usage(format!(
            "no shipped FMU to take the binaries from (looked for {}); give --from DIR, the \
             folder of PcrInverse.fmu, PcrForward.fmu and PcrWrench.fmu",
            looked.join(", ")
        )));
    };
    let binaries = shipped_binaries(&shipped, model, version)?;
    let files: Vec<(Platform, &[u8])> = binaries.iter().map(|(p, b)| (*p, b.as_slice())).collect();
    package::write_fmu_file(&args.out, model, version, &fmu_robot, &files)
        .map_err(|e| Failure::Run(format!("cannot write {}: {e}", args.out.display())))?;
    println!("{}", args.out.display());
    Ok(())
}

/// The binaries of every platform in the shipped FMU `path` of `model` and
/// `version`, which must be of this version of pcr-fmu (its token that of
/// this library's FMUs).
fn shipped_binaries(
    path: &Path,
    model: Model,
    version: Version,
) -> Result<Vec<(Platform, Vec<u8>)>, Failure> {
    let bad = |why: String| Failure::Usage(format!("{}: {why}", path.display()));
    let file = std::fs::File::open(path).map_err(|e| bad(e.to_string()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| bad(format!("not an FMU ({e})")))?;
    let mut read = |name: &str| -> Option<Vec<u8>> {
        let mut entry = zip.by_name(name).ok()?;
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).ok()?;
        Some(bytes)
    };
    let xml = read("modelDescription.xml").ok_or_else(|| bad("no modelDescription.xml".into()))?;
    let token = FmuRobot::Pacoma.token(model, version == Version::Fmi3);
    if !String::from_utf8_lossy(&xml).contains(&format!("\"{token}\"")) {
        return Err(bad(format!(
            "not the {} FMU of pcr-fmu {} (its token differs from {token})",
            model.identifier(),
            env!("CARGO_PKG_VERSION")
        )));
    }
    let id = model.identifier();
    let binaries: Vec<(Platform, Vec<u8>)> = Platform::ALL
        .into_iter()
        .filter_map(|p| {
            let name = format!("binaries/{}/{id}.{}", p.folder(version), p.extension());
            read(&name).map(|b| (p, b))
        })
        .collect();
    if binaries.is_empty() {
        return Err(bad("no binaries".into()));
    }
    Ok(binaries)
}
