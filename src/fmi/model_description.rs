//! `modelDescription.xml` of both FMUs, generated from the variable table
//! ([`super::variables`]) with serde + quick-xml.
//!
//! The GUID is a UUID v5 of the description with an empty `guid`
//! attribute, so it changes exactly when the description changes.

use std::sync::OnceLock;

use serde::Serialize;
use uuid::Uuid;

use super::logging::Category;
use super::variables::{table, Causality, Initial, Model, Start, Table, VarType, Variability};

/// Namespace of the GUID (UUID v5 of `"pcr-fmu"` in the URL namespace).
fn namespace() -> Uuid {
    Uuid::new_v5(&Uuid::NAMESPACE_URL, b"https://crates.io/crates/pcr-fmu")
}

/// Default experiment: start (s), stop (s), communication step (s).
pub const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 1.0, 1e-2);

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct Description {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'static str,
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@license")]
    license: &'static str,
    #[serde(rename = "@generationTool")]
    generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    naming: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    event_indicators: u32,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions")]
    units: UnitDefinitions,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    structure: ModelStructure,
}

#[derive(Serialize)]
struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: bool,
    #[serde(rename = "@canInterpolateInputs")]
    interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    asynchronous: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    no_memory_management: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    get_set_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    serialize_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    directional_derivative: bool,
}

#[derive(Serialize)]
struct UnitDefinitions {
    #[serde(rename = "Unit")]
    units: Vec<Unit>,
}

#[derive(Serialize)]
struct Unit {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "BaseUnit")]
    base: BaseUnit,
}

#[derive(Serialize, Default)]
struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    s: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    rad: i32,
}

fn is_zero(v: &i32) -> bool {
    *v == 0
}

#[derive(Serialize)]
struct LogCategories {
    #[serde(rename = "Category")]
    categories: Vec<CategoryElement>,
}

#[derive(Serialize)]
struct CategoryElement {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
}

#[derive(Serialize)]
struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    start: String,
    #[serde(rename = "@stopTime")]
    stop: String,
    #[serde(rename = "@stepSize")]
    step: String,
}

#[derive(Serialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable")]
    vars: Vec<ScalarVariable>,
}

#[derive(Serialize)]
struct ScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    vr: u32,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "$value")]
    ty: TypeElement,
}

#[derive(Serialize)]
enum TypeElement {
    Real {
        #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
        unit: Option<&'static str>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<String>,
    },
    Integer {
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<String>,
    },
    Boolean {
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<String>,
    },
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Outputs")]
    outputs: Unknowns,
    #[serde(rename = "InitialUnknowns")]
    initial_unknowns: Unknowns,
}

#[derive(Serialize)]
struct Unknowns {
    #[serde(rename = "Unknown")]
    unknowns: Vec<Unknown>,
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@index")]
    index: usize,
    #[serde(rename = "@dependencies")]
    dependencies: String,
}

/// A Real as the shortest decimal that reads back to the same f64.
pub fn format_real(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e6 || v.abs() < 1e-4) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

fn start_string(s: &Option<Start>) -> Option<String> {
    s.map(|s| match s {
        Start::Real(v) => format_real(v),
        Start::Integer(v) => v.to_string(),
        Start::Boolean(v) => v.to_string(),
    })
}

fn units() -> Vec<Unit> {
    let u = |name, kg, m, s, rad| Unit {
        name,
        base: BaseUnit { kg, m, s, rad },
    };
    vec![
        u("m", 0, 1, 0, 0),
        u("rad", 0, 0, 0, 1),
        u("N", 1, 1, -2, 0),
        u("N.m", 1, 2, -2, 0),
        u("kg", 1, 0, 0, 0),
        u("Pa", 1, -1, -2, 0),
        u("kg/m3", 1, -3, 0, 0),
        u("1/m", 0, -1, 0, 0),
        u("m/s2", 0, 1, -2, 0),
        u("N/m", 1, 0, -2, 0),
        u("N/rad", 1, 1, -2, -1),
        u("N.m/m", 1, 1, -2, 0),
        u("N.m/rad", 1, 2, -2, -1),
    ]
}

fn scalar_variable(v: &super::variables::Variable) -> ScalarVariable {
    let start = start_string(&v.start);
    ScalarVariable {
        name: v.name.clone(),
        vr: v.vr,
        description: v.description.clone(),
        causality: match v.causality {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        },
        variability: match v.variability {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        },
        initial: v.initial.map(|i| match i {
            Initial::Exact => "exact",
            Initial::Calculated => "calculated",
        }),
        ty: match v.ty {
            VarType::Real => TypeElement::Real {
                unit: v.unit,
                start,
            },
            VarType::Integer => TypeElement::Integer { start },
            VarType::Boolean => TypeElement::Boolean { start },
        },
    }
}

fn join(indices: &[usize]) -> String {
    let s: Vec<String> = indices.iter().map(|i| i.to_string()).collect();
    s.join(" ")
}

fn structure(t: &Table) -> ModelStructure {
    use super::variables::Binding;
    let outputs = t.indices(|v| v.causality == Causality::Output);
    let inputs = t.indices(|v| v.causality == Causality::Input);
    // Every output depends on every input: the 42 equations are coupled.
    let output_deps = join(&inputs);
    // At initialization the knowns are the inputs and the exact parameters;
    // every output depends on all of them but the tunable failure policies.
    let initial_deps = join(&t.indices(|v| {
        v.causality == Causality::Input
            || (v.causality == Causality::Parameter
                && !matches!(
                    v.binding,
                    Binding::ContinueOnFailure | Binding::DiscardUnstable
                ))
    }));
    let unknowns = |deps: &String| Unknowns {
        unknowns: outputs
            .iter()
            .map(|&index| Unknown {
                index,
                dependencies: deps.clone(),
            })
            .collect(),
    };
    ModelStructure {
        outputs: unknowns(&output_deps),
        initial_unknowns: unknowns(&initial_deps),
    }
}

fn description(model: Model, guid: String) -> Description {
    let t = table(model);
    let (start, stop, step) = DEFAULT_EXPERIMENT;
    Description {
        fmi_version: "2.0",
        model_name: model.identifier(),
        guid,
        description: model.description(),
        version: env!("CARGO_PKG_VERSION"),
        license: "MIT",
        generation_tool: format!("pcr-fmu {}", env!("CARGO_PKG_VERSION")),
        naming: "structured",
        event_indicators: 0,
        co_simulation: CoSimulation {
            model_identifier: model.identifier(),
            needs_execution_tool: false,
            variable_step: true,
            interpolate_inputs: false,
            max_output_derivative_order: 0,
            asynchronous: false,
            once_per_process: false,
            no_memory_management: true,
            get_set_state: true,
            serialize_state: true,
            directional_derivative: true,
        },
        units: UnitDefinitions { units: units() },
        log_categories: LogCategories {
            categories: Category::ALL
                .iter()
                .map(|c| CategoryElement {
                    name: c.name(),
                    description: c.description(),
                })
                .collect(),
        },
        default_experiment: DefaultExperiment {
            start: format_real(start),
            stop: format_real(stop),
            step: format_real(step),
        },
        variables: ModelVariables {
            vars: t.vars.iter().map(scalar_variable).collect(),
        },
        structure: structure(t),
    }
}

fn render(d: &Description) -> String {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    d.serialize(ser)
        .unwrap_or_else(|e| unreachable!("the model description always serialises: {e}"));
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
}

struct Generated {
    guid: String,
    xml: String,
}

fn generated(model: Model) -> &'static Generated {
    static CELLS: [OnceLock<Generated>; 2] = [OnceLock::new(), OnceLock::new()];
    let cell = &CELLS[model as usize];
    cell.get_or_init(|| {
        let unsigned = render(&description(model, String::new()));
        let guid = format!("{{{}}}", Uuid::new_v5(&namespace(), unsigned.as_bytes()));
        let xml = render(&description(model, guid.clone()));
        Generated { guid, xml }
    })
}

/// The GUID of `model`, `{xxxxxxxx-xxxx-5xxx-xxxx-xxxxxxxxxxxx}`.
pub fn guid(model: Model) -> &'static str {
    &generated(model).guid
}

/// The complete `modelDescription.xml` of `model`.
pub fn xml(model: Model) -> &'static str {
    &generated(model).xml
}

/// The model whose GUID is `guid`, if any.
pub fn model_by_guid(guid: &str) -> Option<Model> {
    Model::ALL.into_iter().find(|m| self::guid(*m) == guid)
}
