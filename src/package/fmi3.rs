//! `modelDescription.xml` for FMI 3.0 Co-Simulation: the arrays of the
//! table as arrays with `<Dimension>`, row-major.

use crate::fmi::table::{Causality, VarType};
use crate::fmi::{FmuRobot, Model, StartValues};

use crate::solver::outputs::ENUMERATION;

use super::target::Version;
use super::xml::*;

/// The FMI 3.0 description of `model` for `robot` and its instantiation
/// token.
pub fn description(model: Model, robot: &FmuRobot) -> (String, String) {
    let id = model.identifier();
    let (name, about) = names(model, robot);
    let version = env!("CARGO_PKG_VERSION");
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    s.push_str(&format!(
        "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{}\" instantiationToken=\"{TOKEN}\" \
         description=\"{}\" version=\"{version}\" license=\"MIT\" \
         generationTool=\"pcr-fmu {version}\" variableNamingConvention=\"structured\">\n",
        escape(&name),
        escape(&about)
    ));
    s.push_str(&format!(
        "  <CoSimulation modelIdentifier=\"{id}\" needsExecutionTool=\"false\" \
         canBeInstantiatedOnlyOncePerProcess=\"false\" canGetAndSetFMUState=\"true\" \
         canSerializeFMUState=\"true\" providesDirectionalDerivatives=\"true\" \
         providesAdjointDerivatives=\"true\" providesPerElementDependencies=\"false\" \
         canHandleVariableCommunicationStepSize=\"true\" maxOutputDerivativeOrder=\"0\" \
         providesIntermediateUpdate=\"false\" mightReturnEarlyFromDoStep=\"false\" \
         canReturnEarlyAfterIntermediateUpdate=\"false\" hasEventMode=\"false\" \
         providesEvaluateDiscreteStates=\"false\"/>\n"
    ));
    s.push_str(&unit_definitions());
    s.push_str(&type_definitions(Version::Fmi3));
    s.push_str(&log_categories());
    s.push_str(&default_experiment());
    s.push_str("  <ModelVariables>\n");
    let start_values = StartValues::new(model, robot);
    for v in robot.vars(model) {
        let tag = match v.ty {
            VarType::Real => "Float64",
            VarType::Integer => "Int32",
            VarType::Enumeration => "Enumeration",
            VarType::Boolean => "Boolean",
        };
        let mut attrs = format!(
            "name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"",
            escape(v.name),
            v.vr,
            escape(&robot.var_description(v, None)),
            causality(v.causality),
            variability(v.variability),
        );
        if let Some(i) = initial(v.causality) {
            attrs.push_str(&format!(" initial=\"{i}\""));
        }
        if let Some(u) = robot.unit(v) {
            attrs.push_str(&format!(" unit=\"{}\"", escape(u)));
        }
        if v.ty == VarType::Enumeration {
            attrs.push_str(&format!(" declaredType=\"{ENUMERATION}\""));
        }
        if let Some(xs) = starts(&start_values, v) {
            attrs.push_str(&format!(" start=\"{}\"", xs.join(" ")));
        }
        if v.dims.is_empty() {
            s.push_str(&format!("    <{tag} {attrs}/>\n"));
        } else {
            s.push_str(&format!("    <{tag} {attrs}>\n"));
            for d in v.dims {
                s.push_str(&format!("      <Dimension start=\"{d}\"/>\n"));
            }
            s.push_str(&format!("    </{tag}>\n"));
        }
    }
    s.push_str("  </ModelVariables>\n");
    s.push_str(&structure(model, robot));
    s.push_str("</fmiModelDescription>\n");
    sign_for(&s, model, robot, true)
}

fn structure(model: Model, robot: &FmuRobot) -> String {
    let vrs = |pred: &dyn Fn(&crate::fmi::table::Var) -> bool| -> String {
        let v: Vec<String> = robot
            .vars(model)
            .filter(|v| pred(v))
            .map(|v| v.vr.to_string())
            .collect();
        v.join(" ")
    };
    // Every output depends on every input: the 42 equations are coupled.
    let inputs = vrs(&|v| v.causality == Causality::Input);
    // At initialization also on the exact (non-tunable) parameters.
    let knowns = vrs(&|v| {
        v.causality == Causality::Input || (v.causality == Causality::Parameter && !v.is_tunable())
    });
    let mut s = String::from("  <ModelStructure>\n");
    let outputs: Vec<_> = robot
        .vars(model)
        .filter(|v| v.causality == Causality::Output)
        .collect();
    for v in &outputs {
        s.push_str(&format!(
            "    <Output valueReference=\"{}\" dependencies=\"{inputs}\"/>\n",
            v.vr
        ));
    }
    for v in &outputs {
        s.push_str(&format!(
            "    <InitialUnknown valueReference=\"{}\" dependencies=\"{knowns}\"/>\n",
            v.vr
        ));
    }
    s.push_str("  </ModelStructure>\n");
    s
}
