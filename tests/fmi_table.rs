//! The variable table and the generated model descriptions: the committed
//! copies are up to date, the interface spec's names exist, the
//! ModelStructure indices are right, the packaged FMU has its files.

use std::collections::BTreeSet;
use std::path::Path;

use pcr_fmu::fmi::model_description::{guid, xml};
use pcr_fmu::fmi::packaging::{committed_description, documentation, write_fmu};
use pcr_fmu::fmi::variables::{table, Causality, Model, HOME_Q};
use pcr_fmu::{InverseSolver, Pose, Robot, RobotParams, Wrench};
use quick_xml::events::Event;

#[test]
fn committed_model_descriptions_equal_the_generated_ones() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for model in Model::ALL {
        let path = committed_description(root, model);
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == xml(model),
            "{} is stale: run `cargo run --bin pcr-package -- --write-model-descriptions`",
            path.display()
        );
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
    table(model).vars.iter().map(|v| v.name.clone()).collect()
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
        let t = table(model);
        for (name, c) in want {
            let v = t
                .by_name(&name)
                .unwrap_or_else(|| panic!("{model:?}: no {name}"));
            assert_eq!(v.causality, c, "{model:?} {name}");
            assert!(!v.description.is_empty());
        }
        let set: BTreeSet<_> = names(model).into_iter().collect();
        assert_eq!(set.len(), t.vars.len(), "duplicate names");
        let vrs: BTreeSet<_> = t.vars.iter().map(|v| v.vr).collect();
        assert_eq!(vrs.len(), t.vars.len(), "duplicate value references");
    }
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
    for model in Model::ALL {
        let (vars, outs, inits) = parse(xml(model));
        assert_eq!(vars.len(), table(model).vars.len());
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

#[test]
fn guids_are_uuids_derived_from_the_content() {
    for model in Model::ALL {
        let g = guid(model);
        let u = uuid::Uuid::parse_str(g.trim_matches(['{', '}'])).unwrap();
        assert_eq!(u.get_version_num(), 5);
        assert!(xml(model).contains(&format!("guid=\"{g}\"")));
        // Without the GUID the description hashes to it again.
        let unsigned = xml(model).replace(g, "");
        let ns = uuid::Uuid::new_v5(
            &uuid::Uuid::NAMESPACE_URL,
            b"https://crates.io/crates/pcr-fmu",
        );
        assert_eq!(uuid::Uuid::new_v5(&ns, unsigned.as_bytes()), u);
    }
}

#[test]
fn the_fmu_archive_holds_its_files() {
    let dir = std::env::temp_dir().join(format!("pcr-fmu-test-{}", std::process::id()));
    for model in Model::ALL {
        let path = write_fmu(model, b"\x7fELF-not-really", &dir).unwrap();
        let mut zip = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
        let id = model.identifier();
        let mut files: Vec<String> = zip.file_names().map(|n| n.unwrap().to_string()).collect();
        files.sort();
        assert_eq!(
            files,
            vec![
                format!("binaries/linux64/{id}.so"),
                "documentation/index.html".into(),
                "licenses/LICENSE.txt".into(),
                "modelDescription.xml".into(),
            ]
        );
        let mut md = String::new();
        std::io::Read::read_to_string(&mut zip.by_name("modelDescription.xml").unwrap(), &mut md)
            .unwrap();
        assert_eq!(md, xml(model));
        let doc = documentation(model);
        for v in &table(model).vars {
            assert!(
                doc.contains(&format!("<code>{}</code>", v.name)),
                "{}",
                v.name
            );
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
