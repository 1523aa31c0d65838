//! The variable table and the model descriptions the packager writes from
//! it: the committed copies (FMI 2.0 and FMI 3.0) are up to date and carry
//! the library's tokens, the interface spec's names exist, value references
//! do not overlap and keep those of every release (`tests/published/`), the
//! ModelStructure is right, the packaged FMUs have their files.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use pcr_fmu::fmi::table::Causality;
use pcr_fmu::fmi::{guid, instantiation_token, Model, HOME_Q};
use pcr_fmu::{InverseSolver, Pose, Robot, RobotParams, Wrench};
use quick_xml::events::Event;

fn committed(version: &str, model: Model) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription")
        .join(version)
        .join(format!("{}.xml", model.identifier()));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn xml(model: Model) -> String {
    committed("fmi2", model)
}

#[test]
fn committed_model_descriptions_equal_the_generated_ones() {
    let out = Command::new(env!("CARGO_BIN_EXE_pcr-package"))
        .arg("--check")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "stale model descriptions: run `cargo run --bin pcr-package -- \
         --write-model-descriptions`: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The model descriptions of every release in `tests/published/`: (release,
/// FMI version, model, text).
fn published() -> Vec<(String, &'static str, Model, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/published");
    let mut releases: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap_or_else(|e| panic!("{}: {e}", root.display()))
        .map(|d| d.unwrap().path())
        .filter(|p| p.is_dir())
        .collect();
    releases.sort();
    let mut out = Vec::new();
    for dir in releases {
        let release = dir.file_name().unwrap().to_string_lossy().into_owned();
        for version in ["fmi2", "fmi3"] {
            for model in Model::ALL {
                let path = dir
                    .join("modelDescription")
                    .join(version)
                    .join(format!("{}.xml", model.identifier()));
                let text = std::fs::read_to_string(&path)
                    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                out.push((release.clone(), version, model, text));
            }
        }
    }
    out
}

/// (name, value reference, type) of every variable of an FMI 3.0 model
/// description or every scalar of an FMI 2.0 one; the type as the table
/// names it (`Real`, `Integer`, `Boolean`, `Enumeration`).
fn value_references(xml: &str) -> Vec<(String, u32, String)> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut found: Vec<(String, u32, String)> = Vec::new();
    loop {
        match reader.read_event().unwrap() {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let attr = |k: &str| {
                    e.attributes()
                        .flatten()
                        .find(|a| a.key.as_ref() == k)
                        .map(|a| a.value.to_string())
                };
                let ty = match e.name().as_ref() {
                    "Float64" | "Real" => "Real",
                    "Int32" | "Integer" => "Integer",
                    "Boolean" => "Boolean",
                    "Enumeration" => "Enumeration",
                    _ => "",
                };
                match (attr("name"), attr("valueReference")) {
                    // FMI 2.0: the type is the next element.
                    (Some(name), Some(vr)) => {
                        found.push((name, vr.parse().unwrap(), ty.to_string()))
                    }
                    _ => {
                        if let Some(last) = found.last_mut().filter(|l| l.2.is_empty()) {
                            last.2 = ty.to_string();
                        }
                    }
                }
            }
            _ => {}
        }
    }
    found
}

#[test]
fn every_published_variable_keeps_its_value_reference_and_type() {
    let published = published();
    assert!(!published.is_empty(), "no release in tests/published");
    for (release, version, model, xml) in published {
        let vars = value_references(&xml);
        assert!(
            !vars.is_empty(),
            "{release} {version} {model:?}: no variables"
        );
        for (name, vr, ty) in vars {
            let now = if version == "fmi2" {
                model
                    .fmi2_scalar(&name)
                    .map(|(v, k)| (v.vr + k as u32, v.ty))
            } else {
                model.var(&name).map(|v| (v.vr, v.ty))
            };
            let (now_vr, now_ty) = now.unwrap_or_else(|| {
                panic!("{version} {model:?}: `{name}` of release {release} is gone")
            });
            assert_eq!(
                (now_vr, format!("{now_ty:?}")),
                (vr, ty),
                "{version} {model:?}: `{name}` had value reference {vr} in release {release}: \
                 a published variable keeps its value reference and type"
            );
        }
    }
}

#[test]
fn home_motor_angles_are_the_inverse_solution_of_the_home_pose() {
    let mut ik = InverseSolver::new(Robot::new(RobotParams::default()).unwrap());
    let sol = ik.solve(&Pose::home(), &Wrench::default()).unwrap();
    for (a, b) in sol.q.iter().zip(HOME_Q) {
        assert!((a - b).abs() < 1e-9, "{:?} vs {HOME_Q:?}", sol.q);
    }
}

fn names(model: Model) -> Vec<String> {
    model
        .fmi2_scalars()
        .map(|(v, k)| v.element_name(k))
        .collect()
}

#[test]
fn every_name_of_the_interface_spec_exists_with_its_causality() {
    let mut common: Vec<(String, Causality)> = Vec::new();
    for k in 1..=3 {
        common.push((format!("F[{k}]"), Causality::Input));
        common.push((format!("M[{k}]"), Causality::Input));
        common.push((format!("gravity[{k}]"), Causality::Parameter));
    }
    for i in 1..=6 {
        common.push((format!("tau[{i}]"), Causality::Output));
        for k in 1..=3 {
            common.push((format!("f_leg[{i},{k}]"), Causality::Output));
        }
        for k in 1..=2 {
            common.push((format!("q_u[{i},{k}]"), Causality::Output));
        }
    }
    for n in ["converged", "iterations", "residual_norm"] {
        common.push((n.into(), Causality::Output));
    }
    for n in [
        "m_platform",
        "legacy_bcs",
        "b",
        "D",
        "t",
        "d",
        "l1",
        "L",
        "r",
        "E",
        "nu",
        "rho",
        "kappa",
        "tolerance",
        "max_iterations",
        "rod_steps",
    ] {
        common.push((n.into(), Causality::Parameter));
    }
    for model in Model::ALL {
        let mut want = common.clone();
        let (q, pose) = match model {
            Model::Forward => (Causality::Input, Causality::Output),
            Model::Inverse => (Causality::Output, Causality::Input),
            Model::Wrench => unreachable!("PcrWrench has its own test"),
        };
        for i in 1..=6 {
            want.push((format!("q[{i}]"), q));
        }
        for k in 1..=3 {
            want.push((format!("p[{k}]"), pose));
            want.push((format!("rpy[{k}]"), pose));
        }
        if model == Model::Forward {
            for k in 1..=4 {
                want.push((format!("quat[{k}]"), Causality::Output));
            }
        }
        for (name, c) in want {
            let (v, _) = model
                .fmi2_scalar(&name)
                .unwrap_or_else(|| panic!("{model:?}: no {name}"));
            assert_eq!(v.causality, c, "{model:?} {name}");
            assert!(!v.description.is_empty());
        }
        let n = model.fmi2_scalars().count();
        let set: BTreeSet<_> = names(model).into_iter().collect();
        assert_eq!(set.len(), n, "duplicate names");
        // FMI 2.0: element k of a variable has vr + k; no two overlap.
        let vrs: BTreeSet<_> = model.fmi2_scalars().map(|(v, k)| v.vr + k as u32).collect();
        assert_eq!(vrs.len(), n, "overlapping FMI 2.0 value references");
        // FMI 3.0: one value reference per variable, each found again.
        for v in model.vars() {
            assert_eq!(model.fmi3_var(v.vr), Some(v));
            for k in 0..v.len() {
                assert_eq!(model.fmi2_element(v.vr + k as u32), Some((v, k)));
            }
        }
    }
}

#[test]
fn pcr_wrench_has_the_efforts_as_inputs_and_the_wrench_as_outputs() {
    let m = Model::Wrench;
    let mut want: Vec<(String, Causality)> = Vec::new();
    for i in 1..=6 {
        want.push((format!("q[{i}]"), Causality::Input));
        want.push((format!("tau[{i}]"), Causality::Input));
        want.push((format!("tau_std[{i}]"), Causality::Parameter));
        for j in 1..=6 {
            want.push((format!("W_cov[{i},{j}]"), Causality::Output));
        }
    }
    for k in 1..=3 {
        for n in ["F", "M", "F_std", "M_std", "p", "rpy"] {
            want.push((format!("{n}[{k}]"), Causality::Output));
        }
    }
    for n in [
        "condition",
        "ill_conditioned",
        "converged",
        "failure",
        "stable",
    ] {
        want.push((n.into(), Causality::Output));
    }
    for (name, c) in want {
        let (v, _) = m.fmi2_scalar(&name).unwrap_or_else(|| panic!("no {name}"));
        assert_eq!(v.causality, c, "{name}");
    }
    // The wrench keeps the value references of the other models' inputs.
    for n in ["F", "M", "q", "tau", "converged"] {
        assert_eq!(
            m.var(n).unwrap().vr,
            Model::Forward.var(n).unwrap().vr,
            "{n}"
        );
    }
    assert!(!m.provides_derivatives());
    let vrs: BTreeSet<_> = m.fmi2_scalars().map(|(v, k)| v.vr + k as u32).collect();
    assert_eq!(vrs.len(), m.fmi2_scalars().count());
}

/// (name, causality) of every ScalarVariable, and the Unknown elements
/// (index, dependencies) of Outputs and InitialUnknowns, from the XML.
type Parsed = (
    Vec<(String, String)>,
    Vec<(usize, Vec<usize>)>,
    Vec<(usize, Vec<usize>)>,
);

fn parse(xml: &str) -> Parsed {
    let mut reader = quick_xml::Reader::from_str(xml);
    let (mut vars, mut outs, mut inits) = (Vec::new(), Vec::new(), Vec::new());
    let mut section = "";
    loop {
        match reader.read_event().unwrap() {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let attr = |k: &str| {
                    e.attributes()
                        .flatten()
                        .find(|a| a.key.as_ref() == k)
                        .map(|a| a.value.to_string())
                };
                match e.name().as_ref() {
                    "ScalarVariable" => {
                        vars.push((attr("name").unwrap(), attr("causality").unwrap()))
                    }
                    "Outputs" => section = "out",
                    "InitialUnknowns" => section = "init",
                    "Unknown" => {
                        let index = attr("index").unwrap().parse().unwrap();
                        let deps = attr("dependencies")
                            .unwrap()
                            .split_whitespace()
                            .map(|d| d.parse().unwrap())
                            .collect();
                        if section == "out" {
                            outs.push((index, deps))
                        } else {
                            inits.push((index, deps))
                        }
                    }
                    _ => {}
                }
            }
            _ => {}
        }
    }
    (vars, outs, inits)
}

#[test]
fn model_structure_indices_are_positions_sorted_and_complete() {
    for model in Model::SHIPPED {
        let (vars, outs, inits) = parse(&xml(model));
        assert_eq!(vars.len(), model.fmi2_scalars().count());
        let outputs: Vec<usize> = (1..=vars.len())
            .filter(|&i| vars[i - 1].1 == "output")
            .collect();
        let inputs: Vec<usize> = (1..=vars.len())
            .filter(|&i| vars[i - 1].1 == "input")
            .collect();
        let listed: Vec<usize> = outs.iter().map(|u| u.0).collect();
        assert_eq!(listed, outputs, "every output, in order");
        let listed: Vec<usize> = inits.iter().map(|u| u.0).collect();
        assert_eq!(
            listed, outputs,
            "initial unknowns: the calculated outputs, sorted"
        );
        for (_, deps) in &outs {
            assert_eq!(deps, &inputs, "outputs depend on every input");
        }
        for (_, deps) in &inits {
            assert!(deps.windows(2).all(|w| w[0] < w[1]));
            assert!(deps
                .iter()
                .all(|&d| vars[d - 1].1 == "input" || vars[d - 1].1 == "parameter"));
        }
    }
}

fn uuid_of_content(xml: &str, token: &str) -> uuid::Uuid {
    let ns = uuid::Uuid::new_v5(
        &uuid::Uuid::NAMESPACE_URL,
        b"https://crates.io/crates/pcr-fmu",
    );
    uuid::Uuid::new_v5(&ns, xml.replace(token, "").as_bytes())
}

#[test]
fn tokens_are_uuids_derived_from_the_content_and_built_into_the_library() {
    for model in Model::SHIPPED {
        for (version, attr, token) in [
            ("fmi2", "guid", guid(model)),
            ("fmi3", "instantiationToken", instantiation_token(model)),
        ] {
            let xml = committed(version, model);
            let u = uuid::Uuid::parse_str(token.trim_matches(['{', '}'])).unwrap();
            assert_eq!(u.get_version_num(), 5);
            assert!(
                xml.contains(&format!("{attr}=\"{token}\"")),
                "{version} {model:?}"
            );
            // Without the token the description hashes to it again.
            assert_eq!(uuid_of_content(&xml, token), u);
        }
    }
    assert_ne!(guid(Model::Forward), guid(Model::Inverse));
    assert_ne!(guid(Model::Wrench), guid(Model::Inverse));
    assert_ne!(guid(Model::Forward), instantiation_token(Model::Forward));
}

#[test]
fn fmi3_descriptions_declare_the_arrays_with_their_dimensions() {
    for model in Model::SHIPPED {
        let xml = committed("fmi3", model);
        let mut reader = quick_xml::Reader::from_str(&xml);
        let mut found: Vec<(String, u32, Vec<usize>)> = Vec::new();
        loop {
            match reader.read_event().unwrap() {
                Event::Eof => break,
                Event::Start(e) | Event::Empty(e) => {
                    let attr = |k: &str| {
                        e.attributes()
                            .flatten()
                            .find(|a| a.key.as_ref() == k)
                            .map(|a| a.value.to_string())
                    };
                    match e.name().as_ref() {
                        "Float64" | "Int32" | "Boolean" | "Enumeration" => found.push((
                            attr("name").unwrap(),
                            attr("valueReference").unwrap().parse().unwrap(),
                            Vec::new(),
                        )),
                        "Dimension" => found
                            .last_mut()
                            .unwrap()
                            .2
                            .push(attr("start").unwrap().parse().unwrap()),
                        _ => {}
                    }
                }
                _ => {}
            }
        }
        let want: Vec<_> = model
            .vars()
            .iter()
            .map(|v| (v.name.to_string(), v.vr, v.dims.to_vec()))
            .collect();
        assert_eq!(found, want, "{model:?}");
        let f_leg = model.var("f_leg").unwrap();
        assert_eq!(f_leg.dims, &[6, 3]);
    }
}

#[test]
fn the_fmu_archives_hold_their_files() {
    let dir = std::env::temp_dir().join(format!("pcr-fmu-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let so = dir.join("lib.so");
    std::fs::write(&so, b"\x7fELF-not-really").unwrap();
    let status = Command::new(env!("CARGO_BIN_EXE_pcr-package"))
        .arg("--lib")
        .arg(&so)
        .arg("--out")
        .arg(&dir)
        .status()
        .unwrap();
    assert!(status.success());
    for (version, sub, platform) in [("fmi2", "", "linux64"), ("fmi3", "fmi3", "x86_64-linux")] {
        for model in Model::SHIPPED {
            let id = model.identifier();
            let path: PathBuf = dir.join(sub).join(format!("{id}.fmu"));
            let mut zip = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
            let mut files: Vec<String> = zip.file_names().map(|n| n.unwrap().to_string()).collect();
            files.sort();
            assert_eq!(
                files,
                vec![
                    format!("binaries/{platform}/{id}.so"),
                    "documentation/index.html".into(),
                    "licenses/LICENSE.txt".into(),
                    "modelDescription.xml".into(),
                ]
            );
            let read = |zip: &mut zip::ZipArchive<std::fs::File>, name: &str| {
                let mut s = String::new();
                std::io::Read::read_to_string(&mut zip.by_name(name).unwrap(), &mut s).unwrap();
                s
            };
            assert_eq!(
                read(&mut zip, "modelDescription.xml"),
                committed(version, model)
            );
            let doc = read(&mut zip, "documentation/index.html");
            for v in model.vars() {
                assert!(doc.contains(&format!("<code>{}", v.name)), "{}", v.name);
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
