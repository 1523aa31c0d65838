//! What the archives carry beside the binary: `documentation/index.html`
//! (the model, conventions and every variable) and the licence.

use crate::fmi::table::{Causality, Var, VarType};
use crate::fmi::{FmuRobot, Model, StartValues};

use super::target::Version;
use super::xml::{causality, escape, names, starts};

/// The MIT license shipped in every FMU (the repository's `LICENSE`).
pub const LICENSE: &str = include_str!("../../LICENSE");

/// `documentation/index.html` of `model` for `robot`: what it is, the two
/// problems, conventions, and every variable with unit, start value and
/// meaning.
pub fn documentation(model: Model, version: Version, robot: &FmuRobot, token: &str) -> String {
    // FMI 2.0: one row per scalar (`f_leg[2,3]`); FMI 3.0: one per variable.
    let entries: Vec<(&Var, Option<usize>)> = match version {
        Version::Fmi2 => robot
            .fmi2_scalars(model)
            .map(|(v, k)| (v, Some(k)))
            .collect(),
        Version::Fmi3 => robot.vars(model).map(|v| (v, None)).collect(),
    };
    let start_values = StartValues::new(model, robot);
    let mut rows = String::new();
    for (v, k) in entries {
        let ty = match (version, v.ty) {
            (Version::Fmi2, VarType::Real) => "Real",
            (Version::Fmi2, VarType::Integer) => "Integer",
            (_, VarType::Enumeration) => "Enumeration",
            (_, VarType::Boolean) => "Boolean",
            (Version::Fmi3, VarType::Real) => "Float64",
            (Version::Fmi3, VarType::Integer) => "Int32",
        };
        let starts = starts(&start_values, v);
        let (name, vr, start) = match k {
            Some(k) => (
                v.element_name(k),
                v.vr + k as u32,
                starts.map(|xs| xs[k].clone()),
            ),
            None => {
                let dims: Vec<String> = v.dims.iter().map(|d| d.to_string()).collect();
                let name = match v.dims {
                    [] => v.name.to_string(),
                    _ => format!("{} [{}]", v.name, dims.join(" x ")),
                };
                (name, v.vr, starts.map(|xs| xs.join(" ")))
            }
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{vr}</td><td>{}</td><td>{ty}</td>\
             <td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&name),
            causality(v.causality),
            escape(
                k.map_or(robot.unit(v), |k| robot.element_unit(v, k))
                    .unwrap_or("")
            ),
            start.unwrap_or_default(),
            escape(&robot.var_description(v, k))
        ));
    }
    let id = model.identifier();
    let (_, about) = names(model, robot);
    let robot_html = robot_section(robot);
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{id}</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}td,th{{border:1px solid #ccc;padding:2px 6px}}table{{border-collapse:collapse}}</style>
</head><body>
<h1>{id}</h1>
<p>{desc}.</p>
<p>{interfaces}, {token_name} <code>{token}</code>, built by pcr-fmu {version}.</p>
<h2>The model</h2>
{robot_html}
<h2>The two problems</h2>
<ul>
<li><b>PcrInverse</b>: platform pose <code>p</code>, <code>rpy</code> and external wrench
<code>F</code>, <code>M</code> &rarr; motor angles <code>q</code>, leg forces, motor torques.</li>
<li><b>PcrForward</b>: motor angles <code>q</code> and external wrench &rarr; platform pose
(<code>p</code>, <code>rpy</code>, <code>quat</code>), leg forces, motor torques.</li>
</ul>
<h2>Conventions</h2>
<ul>
<li>SI units (m, N, N.m, kg, Pa, rad). World frame with z up; gravity <code>gravity</code>,
default (0, 0, -9.81) m/s<sup>2</sup>. All vectors in the world frame.</li>
<li>Orientation <code>R_e = Rz(yaw) Ry(pitch) Rx(roll)</code>, <code>rpy = (roll, pitch, yaw)</code>
(ZYX, about fixed axes); <code>quat = (w, x, y, z)</code> with w &ge; 0.</li>
<li>External force and moment act at the platform origin. <code>f_leg[i,:]</code> is the force of
leg i on the platform; <code>tau[i]</code> the torque motor i applies about its axis.</li>
<li>Quasi-static: outputs are an algebraic function of the inputs (direct feedthrough);
outputs read after setting inputs reflect them; a Co-Simulation step advances time; in Model Exchange the importer sets the time.</li>
<li>A solve that fails (unreachable pose, load beyond buckling) keeps the last converged
outputs, sets <code>converged = false</code> and makes a step return discard (and ask to
terminate), or a warning if <code>continue_on_failure</code> is true; a read that solves
returns a warning.</li>
<li>Directional (and in FMI 3.0 adjoint) derivatives are exact (implicit function theorem); for PcrForward,
&part;p/&part;F and &part;rpy/&part;M give the platform compliance.</li>
<li><code>legacy_bcs = true</code> switches to the boundary conditions of the authors' scripts.</li>
</ul>
<h2>Variables</h2>
<p>FMI 2.0 names array elements <code>name[i,j]</code> (1-based) with value references <code>vr, vr+1, ...</code> in row-major order; FMI 3.0 has each array as one variable with value reference <code>vr</code>.</p>
<table><tr><th>name</th><th>value ref.</th><th>causality</th><th>type</th><th>unit</th><th>start</th><th>meaning</th></tr>
{rows}</table>
</body></html>
"#,
        desc = escape(&about),
        interfaces = match version {
            Version::Fmi2 => "FMI 2.0 Co-Simulation and Model Exchange (zero continuous states, zero event indicators)",
            Version::Fmi3 => "FMI 3.0 Co-Simulation (arrays with Dimension, row-major; adjoint derivatives)",
        },
        token_name = match version {
            Version::Fmi2 => "GUID",
            Version::Fmi3 => "instantiation token",
        },
        token = escape(token),
        version = env!("CARGO_PKG_VERSION"),
    )
}

/// The documentation's paragraphs on the robot: PACOMA, or the joints of a
/// described robot's legs.
fn robot_section(robot: &FmuRobot) -> String {
    let solver = "The statics of the coupled rods is solved by shooting: 42 unknowns and 42 \
                  equations (the platform joints' conditions, platform force and moment \
                  balance), Newton with analytic sensitivities, warm-started from the last \
                  converged solution, with continuation when a step is too large.";
    match robot.description() {
        None => format!(
            "<p>A 6-RUS parallel continuum robot (PACOMA): six motors on a base triangle turn \
             rigid cranks; each crank carries a pre-curved Cosserat rod through a universal \
             joint; the rods meet the platform in spherical joints. {solver} Motor limits \
             -20&deg; &le; q &le; 90&deg; (outside: a warning, the solve still runs).</p>"
        ),
        Some(d) => {
            let rows: String = d
                .legs
                .iter()
                .enumerate()
                .map(|(i, l)| {
                    format!(
                        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{} .. {}</td></tr>\n",
                        i + 1,
                        kind_name(&l.base.joint),
                        kind_name(&l.tip.joint),
                        l.base.limits[0],
                        l.base.limits[1]
                    )
                })
                .collect();
            format!(
                "<p>The parallel continuum robot <code>{}</code>: six legs, each one Cosserat \
                 rod between a base joint and a platform joint, described in \
                 <code>resources/{}</code> (the format: pcr-fmu's docs/robots.md). {solver} \
                 Actuator coordinates outside their limits give a warning; the solve still \
                 runs.</p>\n<table><tr><th>leg</th><th>base joint</th><th>platform \
                 joint</th><th>limits (rad or m)</th></tr>\n{rows}</table>",
                escape(&d.name),
                crate::fmi::ROBOT_RESOURCE
            )
        }
    }
}

/// The serde name of a joint kind (`prismatic_free_twist`).
fn kind_name<T: serde::Serialize>(kind: &T) -> String {
    serde_json::to_value(kind)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

/// First line of the generated part of `docs/fmu.md`.
pub const MARKDOWN_BEGIN: &str =
    "<!-- generated from the variable table by pcr-package: do not edit -->";
/// Last line of the generated part of `docs/fmu.md`.
pub const MARKDOWN_END: &str = "<!-- end of the generated part -->";

/// The variables of both FMUs, the parameters and the failure codes as
/// Markdown tables, between [`MARKDOWN_BEGIN`] and [`MARKDOWN_END`].
pub fn markdown_tables() -> String {
    let inverse_starts = StartValues::new(Model::Inverse, &FmuRobot::Pacoma);
    let mut names: Vec<&'static str> = Vec::new();
    for m in [Model::Inverse, Model::Forward] {
        for v in m.vars() {
            if !names.contains(&v.name) {
                names.push(v.name);
            }
        }
    }
    let vr_of = |name: &str| {
        Model::Inverse
            .var(name)
            .or_else(|| Model::Forward.var(name))
            .map(|v| v.vr)
    };
    names.sort_by_key(|n| vr_of(n));
    let shape = |v: &Var| match v.dims {
        [] => format!("`{}`", v.name),
        [n] => format!("`{}[1..{n}]`", v.name),
        [r, c] => format!("`{}[1..{r},1..{c}]`", v.name),
        _ => unreachable!("at most two dimensions"),
    };
    let role = |m: Model, name: &str| {
        m.var(name)
            .map_or(String::new(), |v| causality(v.causality).to_string())
    };
    let unit = |v: &Var| match (v.unit, v.dims) {
        (None, [6, 6]) => "N/m, N/rad, N.m/m, N.m/rad".to_string(),
        (u, _) => u.unwrap_or("").to_string(),
    };
    let ty = |v: &Var| match v.ty {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::Enumeration => "Enumeration (`Failure`)",
    };
    let cell = |s: &str| s.replace('|', "\\|");
    let mut s = format!("{MARKDOWN_BEGIN}\n\n");
    s.push_str("| name | value reference | PcrInverse | PcrForward | type | unit | meaning |\n");
    s.push_str("|---|---|---|---|---|---|---|\n");
    let mut params = String::new();
    for name in names {
        let v = Model::Inverse
            .var(name)
            .or_else(|| Model::Forward.var(name))
            .expect("a name of one of the models");
        if v.causality == Causality::Parameter {
            let start = starts(&inverse_starts, v).unwrap_or_default().join(", ");
            params.push_str(&format!(
                "| {} | {} | {start} | {} | {} | {} |\n",
                shape(v),
                v.vr,
                ty(v),
                unit(v),
                cell(v.description)
            ));
            continue;
        }
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} |\n",
            shape(v),
            v.vr,
            role(Model::Inverse, name),
            role(Model::Forward, name),
            ty(v),
            unit(v),
            cell(v.description)
        ));
    }
    s.push_str("\nParameters (both FMUs; `fixed` unless the meaning says tunable):\n\n");
    s.push_str("| name | value reference | default | type | unit | meaning |\n");
    s.push_str("|---|---|---|---|---|---|\n");
    s.push_str(&params);
    s.push_str("\nThe codes of `failure`:\n\n| code | name | meaning |\n|---|---|---|\n");
    for f in crate::solver::FAILURES {
        s.push_str(&format!(
            "| {} | `{}` | {} |\n",
            f.code,
            f.name,
            cell(f.description)
        ));
    }
    s.push_str(&format!("\n{MARKDOWN_END}"));
    s
}

/// `text` (the contents of `docs/fmu.md`) with its generated part replaced
/// by [`markdown_tables`]; None if it has no generated part.
pub fn with_markdown_tables(text: &str) -> Option<String> {
    let begin = text.find(MARKDOWN_BEGIN)?;
    let end = text[begin..].find(MARKDOWN_END)? + begin + MARKDOWN_END.len();
    Some(format!(
        "{}{}{}",
        &text[..begin],
        markdown_tables(),
        &text[end..]
    ))
}
