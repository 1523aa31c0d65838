//! Writing the `.fmu` archives (zip): `modelDescription.xml`,
//! `binaries/linux64/<modelIdentifier>.so`, `documentation/index.html`,
//! `licenses/LICENSE.txt`. Used by the `pcr-package` binary.

use std::io::Write;
use std::path::{Path, PathBuf};

use zip::write::SimpleFileOptions;

use super::model_description::{guid, xml};
use super::variables::{table, Causality, Model, Start, VarType};

/// The MIT license shipped in every FMU.
pub const LICENSE: &str = "MIT License

Copyright (c) the pcr-fmu developers

Permission is hereby granted, free of charge, to any person obtaining a copy
of this software and associated documentation files (the \"Software\"), to deal
in the Software without restriction, including without limitation the rights
to use, copy, modify, merge, publish, distribute, sublicense, and/or sell
copies of the Software, and to permit persons to whom the Software is
furnished to do so, subject to the following conditions:

The above copyright notice and this permission notice shall be included in all
copies or substantial portions of the Software.

THE SOFTWARE IS PROVIDED \"AS IS\", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR
IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY,
FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE
AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER
LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM,
OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN THE
SOFTWARE.
";

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn start_text(s: &Option<Start>) -> String {
    match s {
        None => String::new(),
        Some(Start::Real(v)) => super::model_description::format_real(*v),
        Some(Start::Integer(v)) => v.to_string(),
        Some(Start::Boolean(v)) => v.to_string(),
    }
}

/// `documentation/index.html` of `model`: what it is, the two problems,
/// conventions, and every variable with unit, start value and meaning.
pub fn documentation(model: Model) -> String {
    let mut rows = String::new();
    for v in &table(model).vars {
        let causality = match v.causality {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        };
        let ty = match v.ty {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{causality}</td><td>{ty}</td>\
             <td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name),
            v.vr,
            escape(v.unit.unwrap_or("")),
            start_text(&v.start),
            escape(&v.description)
        ));
    }
    let id = model.identifier();
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{id}</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}td,th{{border:1px solid #ccc;padding:2px 6px}}table{{border-collapse:collapse}}</style>
</head><body>
<h1>{id}</h1>
<p>{desc}.</p>
<p>FMI 2.0 Co-Simulation, GUID <code>{guid}</code>, built by pcr-fmu {version}.</p>
<h2>The model</h2>
<p>A 6-RUS parallel continuum robot (PACOMA): six motors on a base triangle turn rigid
cranks; each crank carries a pre-curved Cosserat rod through a universal joint; the rods
meet the platform in spherical joints. The statics of the coupled rods is solved by
shooting: 42 unknowns and 42 equations (tip positions, free tip moments, platform force
and moment balance), Newton with analytic sensitivities, warm-started from the last
converged solution, with continuation when a step is too large.</p>
<h2>The two problems</h2>
<ul>
<li><b>PcrInverse</b>: platform pose <code>p</code>, <code>rpy</code> and external wrench
<code>F</code>, <code>M</code> &rarr; motor angles <code>q</code>, leg forces, motor torques.</li>
<li><b>PcrForward</b>: motor angles <code>q</code> and external wrench &rarr; platform pose
(<code>p</code>, <code>rpy</code>, <code>quat</code>), leg forces, motor torques.</li>
</ul>
<h2>Conventions</h2>
<ul>
<li>SI units (m, N, N.m, kg, Pa, rad). World frame with z up; gravity <code>gravity[1..3]</code>,
default (0, 0, -9.81) m/s<sup>2</sup>. All vectors in the world frame.</li>
<li>Orientation <code>R_e = Rz(yaw) Ry(pitch) Rx(roll)</code>, <code>rpy = (roll, pitch, yaw)</code>
(ZYX, about fixed axes); <code>quat = (w, x, y, z)</code> with w &ge; 0.</li>
<li>External force and moment act at the platform origin. <code>f_leg[i,:]</code> is the force of
leg i on the platform; <code>tau[i]</code> the torque motor i applies about its axis.</li>
<li>Motor limits -20&deg; &le; q &le; 90&deg; (outside: a warning, the solve still runs).</li>
<li>Quasi-static: outputs are an algebraic function of the inputs (direct feedthrough);
outputs read after setting inputs reflect them; <code>fmi2DoStep</code> advances time.</li>
<li>A solve that fails (unreachable pose, load beyond buckling) keeps the last converged
outputs, sets <code>converged = false</code> and makes <code>fmi2DoStep</code> return
fmi2Discard with <code>fmi2Terminated</code> = true (or fmi2Warning and go on if
<code>continue_on_failure</code> is true).</li>
<li>Directional derivatives are exact (implicit function theorem); for PcrForward,
&part;p/&part;F and &part;rpy/&part;M give the platform compliance.</li>
<li><code>legacy_bcs = true</code> switches to the boundary conditions of the authors' scripts.</li>
</ul>
<h2>Variables</h2>
<table><tr><th>name</th><th>value ref.</th><th>causality</th><th>type</th><th>unit</th><th>start</th><th>meaning</th></tr>
{rows}</table>
</body></html>
"#,
        desc = escape(model.description()),
        guid = guid(model),
        version = env!("CARGO_PKG_VERSION"),
    )
}

/// Write `<out_dir>/<modelIdentifier>.fmu` with the shared library `so`
/// (the bytes of `libpcr_fmu.so`). Returns the path written.
pub fn write_fmu(model: Model, so: &[u8], out_dir: &Path) -> std::io::Result<PathBuf> {
    std::fs::create_dir_all(out_dir)?;
    let id = model.identifier();
    let path = out_dir.join(format!("{id}.fmu"));
    let file = std::fs::File::create(&path)?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let doc = documentation(model);
    let entries: [(String, &[u8]); 4] = [
        ("modelDescription.xml".into(), xml(model).as_bytes()),
        (format!("binaries/linux64/{id}.so"), so),
        ("documentation/index.html".into(), doc.as_bytes()),
        ("licenses/LICENSE.txt".into(), LICENSE.as_bytes()),
    ];
    for (name, bytes) in entries {
        let o = if name.ends_with(".so") {
            opts.unix_permissions(0o755)
        } else {
            opts
        };
        zip.start_file(name, o).map_err(std::io::Error::other)?;
        zip.write_all(bytes)?;
    }
    zip.finish().map_err(std::io::Error::other)?;
    Ok(path)
}

/// Path of the committed model description of `model` under `root`.
pub fn committed_description(root: &Path, model: Model) -> PathBuf {
    root.join("modelDescription")
        .join(format!("{}.xml", model.identifier()))
}
