//! The committed FMI 2.0 model descriptions (`modelDescription/fmi2/<Model>.xml`), read
//! as an importer reads them: the GUID and the scalar variables.

use std::path::PathBuf;
use std::sync::OnceLock;

use quick_xml::events::Event;
use quick_xml::Reader;

/// The repository root (the fuzz crate lives one level below it).
pub fn root() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if here.join("modelDescription").is_dir() {
        here
    } else {
        here.join("..")
    }
}

/// The two FMUs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Model {
    /// `PcrForward`.
    Forward,
    /// `PcrInverse`.
    Inverse,
}

impl Model {
    /// Both.
    pub const ALL: [Model; 2] = [Model::Forward, Model::Inverse];

    /// `modelIdentifier`.
    pub fn id(self) -> &'static str {
        match self {
            Model::Forward => "PcrForward",
            Model::Inverse => "PcrInverse",
        }
    }

    /// The other model.
    pub fn other(self) -> Model {
        match self {
            Model::Forward => Model::Inverse,
            Model::Inverse => Model::Forward,
        }
    }

    /// The parsed model description.
    pub fn md(self) -> &'static Md {
        static F: OnceLock<Md> = OnceLock::new();
        static I: OnceLock<Md> = OnceLock::new();
        let cell = match self {
            Model::Forward => &F,
            Model::Inverse => &I,
        };
        cell.get_or_init(|| Md::load(self))
    }
}

/// Base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ty {
    /// `<Real>`.
    Real,
    /// `<Integer>`.
    Integer,
    /// `<Boolean>`.
    Boolean,
    /// `<String>`.
    String,
}

/// One `<ScalarVariable>`.
#[derive(Debug, Clone)]
pub struct Var {
    /// `name`.
    pub name: String,
    /// `valueReference`.
    pub vr: u32,
    /// `causality` (`parameter`, `input`, `output`, `local`, ...).
    pub causality: String,
    /// `variability`.
    pub variability: String,
    /// Base type.
    pub ty: Ty,
    /// `start` as text.
    pub start: Option<String>,
}

/// A model description.
#[derive(Debug)]
pub struct Md {
    /// `guid`.
    pub guid: String,
    /// Variables in document order.
    pub vars: Vec<Var>,
}

impl Md {
    fn load(model: Model) -> Md {
        let path = root()
            .join("modelDescription")
            .join("fmi2")
            .join(format!("{}.xml", model.id()));
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        Md::parse(&text)
    }

    /// Parse the XML text of a model description.
    pub fn parse(text: &str) -> Md {
        let mut reader = Reader::from_str(text);
        let mut guid = String::new();
        let mut vars = Vec::new();
        let mut cur: Option<Var> = None;
        loop {
            match reader.read_event().expect("well-formed model description") {
                Event::Eof => break,
                Event::Start(e) | Event::Empty(e) => {
                    let tag = e.name().as_ref().to_string();
                    let attr = |k: &str| {
                        e.attributes()
                            .flatten()
                            .find_map(|a| (a.key.as_ref() == k).then(|| a.value.to_string()))
                    };
                    match tag.as_str() {
                        "fmiModelDescription" => guid = attr("guid").expect("guid"),
                        "ScalarVariable" => {
                            cur = Some(Var {
                                name: attr("name").expect("name"),
                                vr: attr("valueReference").expect("vr").parse().expect("u32"),
                                causality: attr("causality").unwrap_or_else(|| "local".into()),
                                variability: attr("variability")
                                    .unwrap_or_else(|| "continuous".into()),
                                ty: Ty::Real,
                                start: None,
                            })
                        }
                        "Real" | "Integer" | "Enumeration" | "Boolean" | "String" => {
                            if let Some(v) = cur.as_mut() {
                                v.ty = match tag.as_str() {
                                    "Real" => Ty::Real,
                                    // fmi2GetInteger reads an Enumeration
                                    "Integer" | "Enumeration" => Ty::Integer,
                                    "Boolean" => Ty::Boolean,
                                    _ => Ty::String,
                                };
                                v.start = attr("start");
                            }
                        }
                        _ => {}
                    }
                }
                Event::End(e) if e.name().as_ref() == "ScalarVariable" => {
                    vars.extend(cur.take());
                }
                _ => {}
            }
        }
        assert!(
            !guid.is_empty() && !vars.is_empty(),
            "empty model description"
        );
        Md { guid, vars }
    }

    /// The variable named `name`.
    pub fn var(&self, name: &str) -> &Var {
        self.vars
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
    }

    /// Value reference of `name`.
    pub fn vr(&self, name: &str) -> u32 {
        self.var(name).vr
    }

    /// Value references of `names`.
    pub fn vrs(&self, names: &[&str]) -> Vec<u32> {
        names.iter().map(|n| self.vr(n)).collect()
    }

    /// Variables with `causality` and type `ty`.
    pub fn select(&self, causality: &str, ty: Ty) -> Vec<&Var> {
        self.vars
            .iter()
            .filter(|v| v.causality == causality && v.ty == ty)
            .collect()
    }

    /// Value references of the Real outputs, in document order.
    pub fn real_outputs(&self) -> Vec<u32> {
        self.select("output", Ty::Real)
            .iter()
            .map(|v| v.vr)
            .collect()
    }

    /// Value references of the Real outputs that have directional
    /// derivatives: all but the quality outputs (stability, stiffness,
    /// error estimate, rod base loads; docs/fmu.md).
    pub fn differentiable_real_outputs(&self) -> Vec<u32> {
        const QUALITY: [&str; 5] = ["K[", "stability_margin", "error_estimate", "n0[", "mz["];
        self.select("output", Ty::Real)
            .iter()
            .filter(|v| !QUALITY.iter().any(|q| v.name.starts_with(q)))
            .map(|v| v.vr)
            .collect()
    }

    /// Value references of the Real inputs, in document order.
    pub fn real_inputs(&self) -> Vec<u32> {
        self.select("input", Ty::Real)
            .iter()
            .map(|v| v.vr)
            .collect()
    }

    /// `(name, start)` of the Real inputs.
    pub fn input_starts(&self) -> Vec<(String, f64)> {
        self.select("input", Ty::Real)
            .iter()
            .map(|v| {
                let s = v.start.as_deref().expect("inputs have a start value");
                (v.name.clone(), s.parse().expect("f64 start"))
            })
            .collect()
    }
}
