//! `modelDescription.xml` for FMI 2.0, Co-Simulation and Model Exchange in
//! one description: every array of the table expanded to its scalars.

use crate::fmi::table::{Causality, VarType};
use crate::fmi::{FmuRobot, Model, StartValues};

use crate::solver::outputs::ENUMERATION;

use super::target::Version;
use super::xml::*;

/// The FMI 2.0 description of `model` for `robot` and its GUID.
pub fn description(model: Model, robot: &FmuRobot) -> (String, String) {
    let id = model.identifier();
    let (name, about) = names(model, robot);
    let version = env!("CARGO_PKG_VERSION");
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    s.push_str(&format!(
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{TOKEN}\" \
         description=\"{}\" version=\"{version}\" license=\"MIT\" \
         generationTool=\"pcr-fmu {version}\" variableNamingConvention=\"structured\" \
         numberOfEventIndicators=\"0\">\n",
        escape(&name),
        escape(&about)
    ));
    let common = "needsExecutionTool=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" \
                  canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" \
                  canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"true\"";
    s.push_str(&format!(
        "  <ModelExchange modelIdentifier=\"{id}\" {common} \
         completedIntegratorStepNotNeeded=\"true\"/>\n"
    ));
    s.push_str(&format!(
        "  <CoSimulation modelIdentifier=\"{id}\" {common} \
         canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" \
         maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\"/>\n"
    ));
    s.push_str(&unit_definitions());
    s.push_str(&type_definitions(Version::Fmi2));
    s.push_str(&log_categories());
    s.push_str(&default_experiment());
    s.push_str("  <ModelVariables>\n");
    let start_values = StartValues::new(model, robot);
    for (v, k) in robot.fmi2_scalars(model) {
        let start = starts(&start_values, v).map(|xs| xs[k].clone());
        let mut attrs = format!(
            "name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"",
            escape(&v.element_name(k)),
            v.vr + k as u32,
            escape(&robot.var_description(v, Some(k))),
            causality(v.causality),
            variability(v.variability),
        );
        if let Some(i) = initial(v.causality) {
            attrs.push_str(&format!(" initial=\"{i}\""));
        }
        let mut ty = String::new();
        if let Some(u) = robot.element_unit(v, k) {
            ty.push_str(&format!(" unit=\"{}\"", escape(u)));
        }
        if let Some(x) = start {
            ty.push_str(&format!(" start=\"{x}\""));
        }
        if v.ty == VarType::Enumeration {
            ty.push_str(&format!(" declaredType=\"{ENUMERATION}\""));
        }
        let tag = match v.ty {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Enumeration => "Enumeration",
            VarType::Boolean => "Boolean",
        };
        s.push_str(&format!(
            "    <ScalarVariable {attrs}>\n      <{tag}{ty}/>\n    </ScalarVariable>\n"
        ));
    }
    s.push_str("  </ModelVariables>\n");
    s.push_str(&structure(model, robot));
    s.push_str("</fmiModelDescription>\n");
    sign_for(&s, model, robot, false)
}

fn structure(model: Model, robot: &FmuRobot) -> String {
    let scalars: Vec<_> = robot.fmi2_scalars(model).collect();
    let indices = |pred: &dyn Fn(usize) -> bool| -> Vec<String> {
        (1..=scalars.len())
            .filter(|&i| pred(i - 1))
            .map(|i| i.to_string())
            .collect()
    };
    let outputs = indices(&|i| scalars[i].0.causality == Causality::Output);
    // Every output depends on every input: the 42 equations are coupled.
    let inputs = indices(&|i| scalars[i].0.causality == Causality::Input).join(" ");
    // At initialization the knowns are the inputs and the exact parameters;
    // every output depends on all of them but the tunable ones.
    let knowns = indices(&|i| {
        let v = scalars[i].0;
        v.causality == Causality::Input || (v.causality == Causality::Parameter && !v.is_tunable())
    })
    .join(" ");
    let list = |deps: &str| -> String {
        outputs
            .iter()
            .map(|i| format!("      <Unknown index=\"{i}\" dependencies=\"{deps}\"/>\n"))
            .collect()
    };
    format!(
        "  <ModelStructure>\n    <Outputs>\n{}    </Outputs>\n    <InitialUnknowns>\n{}    </InitialUnknowns>\n  </ModelStructure>\n",
        list(&inputs),
        list(&knowns)
    )
}
