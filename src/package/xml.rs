//! What the FMI 2.0 and FMI 3.0 model descriptions share: escaping, number
//! formatting, units, the GUID / instantiation token, the header attributes.

use crate::fmi::table::{Causality, Var, VarType, Variability};
use crate::fmi::{FmuRobot, Model, StartValues};
use uuid::Uuid;

use super::target::Version;

/// Default experiment: start (s), stop (s), communication step (s).
pub const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 1.0, 1e-2);

/// `s` with the five XML special characters escaped.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

/// A Real as the shortest decimal that reads back to the same f64.
pub fn format_real(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e6 || v.abs() < 1e-4) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Element `k` of a start value of type `ty` as XML text.
pub fn start_text(ty: VarType, x: f64) -> String {
    match ty {
        VarType::Real => format_real(x),
        VarType::Integer | VarType::Enumeration => (x as i64).to_string(),
        VarType::Boolean => (x != 0.0).to_string(),
    }
}

/// The start values `starts` of `var` (None for outputs), as XML text.
pub fn starts(starts: &StartValues, var: &Var) -> Option<Vec<String>> {
    starts
        .of(var)
        .map(|xs| xs.iter().map(|&x| start_text(var.ty, x)).collect())
}

/// `causality` attribute value.
pub fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Independent => "independent",
    }
}

/// `variability` attribute value.
pub fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// `initial` attribute value (None for inputs).
pub fn initial(c: Causality) -> Option<&'static str> {
    match c {
        Causality::Parameter => Some("exact"),
        Causality::Output => Some("calculated"),
        Causality::Input | Causality::Independent => None,
    }
}

/// `UnitDefinitions`: (name, kg, m, s, rad exponents).
pub const UNITS: [(&str, i32, i32, i32, i32); 14] = [
    ("N/m", 1, 0, -2, 0),
    ("N/rad", 1, 1, -2, -1),
    ("N.m/m", 1, 1, -2, 0),
    ("N.m/rad", 1, 2, -2, -1),
    ("s", 0, 0, 1, 0),
    ("m", 0, 1, 0, 0),
    ("rad", 0, 0, 0, 1),
    ("N", 1, 1, -2, 0),
    ("N.m", 1, 2, -2, 0),
    ("kg", 1, 0, 0, 0),
    ("Pa", 1, -1, -2, 0),
    ("kg/m3", 1, -3, 0, 0),
    ("1/m", 0, -1, 0, 0),
    ("m/s2", 0, 1, -2, 0),
];

/// The `<UnitDefinitions>` element, indented by two spaces.
pub fn unit_definitions() -> String {
    let mut s = String::from("  <UnitDefinitions>\n");
    for (name, kg, m, sec, rad) in UNITS {
        let mut base = String::new();
        for (k, e) in [("kg", kg), ("m", m), ("s", sec), ("rad", rad)] {
            if e != 0 {
                base.push_str(&format!(" {k}=\"{e}\""));
            }
        }
        s.push_str(&format!(
            "    <Unit name=\"{}\">\n      <BaseUnit{base}/>\n    </Unit>\n",
            escape(name)
        ));
    }
    s.push_str("  </UnitDefinitions>\n");
    s
}

/// The `<TypeDefinitions>` element: the enumeration of the failure codes
/// (FMI 2.0 `SimpleType`, FMI 3.0 `EnumerationType`).
pub fn type_definitions(version: Version) -> String {
    let items: String = crate::solver::FAILURES
        .iter()
        .map(|f| {
            format!(
                "      <Item name=\"{}\" value=\"{}\" description=\"{}\"/>\n",
                f.name,
                f.code,
                escape(f.description)
            )
        })
        .collect();
    let name = crate::solver::outputs::ENUMERATION;
    let desc = "why a solve failed (0: it converged)";
    match version {
        Version::Fmi2 => format!(
            "  <TypeDefinitions>\n    <SimpleType name=\"{name}\" description=\"{desc}\">\n      \
             <Enumeration>\n{}      </Enumeration>\n    </SimpleType>\n  </TypeDefinitions>\n",
            items.replace("      <Item", "        <Item")
        ),
        Version::Fmi3 => format!(
            "  <TypeDefinitions>\n    <EnumerationType name=\"{name}\" description=\"{desc}\">\n\
             {items}    </EnumerationType>\n  </TypeDefinitions>\n"
        ),
    }
}

/// The `<LogCategories>` element.
pub fn log_categories() -> String {
    let mut s = String::from("  <LogCategories>\n");
    for (name, d) in crate::fmi::log_categories() {
        s.push_str(&format!(
            "    <Category name=\"{name}\" description=\"{}\"/>\n",
            escape(d)
        ));
    }
    s.push_str("  </LogCategories>\n");
    s
}

/// The `<DefaultExperiment>` element.
pub fn default_experiment() -> String {
    let (start, stop, step) = DEFAULT_EXPERIMENT;
    format!(
        "  <DefaultExperiment startTime=\"{}\" stopTime=\"{}\" stepSize=\"{}\"/>\n",
        format_real(start),
        format_real(stop),
        format_real(step)
    )
}

/// The token placeholder in an unsigned description.
pub const TOKEN: &str = "@TOKEN@";

/// Namespace of the GUIDs (UUID v5 of the crate's URL).
fn namespace() -> Uuid {
    Uuid::new_v5(&Uuid::NAMESPACE_URL, b"https://crates.io/crates/pcr-fmu")
}

/// Sign an unsigned description: the token is the UUID v5 of the text with
/// the token left empty, so it changes exactly when the description does.
pub fn sign(unsigned: &str) -> (String, String) {
    let token = format!(
        "{{{}}}",
        Uuid::new_v5(&namespace(), unsigned.replace(TOKEN, "").as_bytes())
    );
    (unsigned.replace(TOKEN, &token), token)
}

/// Sign the unsigned description `unsigned` of `model` for `robot`: PACOMA's
/// token follows from the text ([`sign`]); a described robot's from the
/// shipped one and its resource ([`FmuRobot::token`]).
pub fn sign_for(unsigned: &str, model: Model, robot: &FmuRobot, fmi3: bool) -> (String, String) {
    match robot {
        FmuRobot::Pacoma => sign(unsigned),
        FmuRobot::Described(_) => {
            let token = robot.token(model, fmi3);
            (unsigned.replace(TOKEN, &token), token)
        }
    }
}

/// `modelName` and `description` of `model` for `robot`.
pub fn names(model: Model, robot: &FmuRobot) -> (String, String) {
    match robot.description() {
        None => (
            model.identifier().to_string(),
            model.description().to_string(),
        ),
        Some(d) => {
            let problem = match model {
                Model::Inverse => {
                    "Inverse kinetostatics: platform pose and external wrench -> actuator \
                     coordinates, leg forces, actuator efforts"
                }
                Model::Forward => {
                    "Forward kinetostatics: actuator coordinates and external wrench -> \
                     platform pose, leg forces, actuator efforts"
                }
            };
            (
                format!("{} ({})", model.identifier(), d.name),
                format!(
                    "{problem}, of the parallel continuum robot `{}` (six Cosserat rods, \
                     described in resources/{})",
                    d.name,
                    crate::fmi::ROBOT_RESOURCE
                ),
            )
        }
    }
}
