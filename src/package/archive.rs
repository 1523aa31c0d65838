//! Writing one `.fmu` archive (zip): `modelDescription.xml`, one binary per
//! platform (`binaries/<folder>/<modelIdentifier>.<so|dll|dylib>`, the
//! folders of [`Platform::folder`]: `linux64`, `win64`, `aarch64-linux`,
//! `darwin64`, `aarch64-darwin` in FMI 2.0, `x86_64-linux`,
//! `x86_64-windows`, `aarch64-linux`, `x86_64-darwin`, `aarch64-darwin` in
//! FMI 3.0), `documentation/index.html`, `licenses/LICENSE.txt`.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::fmi::{FmuRobot, Model, ROBOT_RESOURCE};
use zip::write::SimpleFileOptions;

use super::description::description;
use super::docs::{documentation, LICENSE};
use super::target::{Platform, Version};

/// Write `<out_dir>/<modelIdentifier>.fmu` of `version` with the shared
/// libraries `binaries` (the bytes of `libpcr_fmu.so` / `pcr_fmu.dll` /
/// `libpcr_fmu.dylib` of each platform). Returns the path written.
pub fn write_fmu(
    model: Model,
    version: Version,
    binaries: &[(Platform, &[u8])],
    out_dir: &Path,
) -> std::io::Result<PathBuf> {
    std::fs::create_dir_all(out_dir)?;
    let path = out_dir.join(format!("{}.fmu", model.identifier()));
    write_fmu_file(&path, model, version, &FmuRobot::Pacoma, binaries)?;
    Ok(path)
}

/// Write the archive of `model` for `version` and `robot` to `path`, with
/// the binaries `binaries` (a file per platform, its bytes): for a
/// described robot also `resources/robot.json`, its description.
pub fn write_fmu_file(
    path: &Path,
    model: Model,
    version: Version,
    robot: &FmuRobot,
    binaries: &[(Platform, &[u8])],
) -> std::io::Result<()> {
    let id = model.identifier();
    let file = std::fs::File::create(path)?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let (xml, token) = description(version, model, robot);
    let doc = documentation(model, version, robot, &token);
    let mut entries: Vec<(String, &[u8])> = vec![("modelDescription.xml".into(), xml.as_bytes())];
    for (platform, bytes) in binaries {
        let (dir, ext) = (platform.folder(version), platform.extension());
        entries.push((format!("binaries/{dir}/{id}.{ext}"), *bytes));
    }
    entries.push(("documentation/index.html".into(), doc.as_bytes()));
    if let FmuRobot::Described(d) = robot {
        entries.push((format!("resources/{ROBOT_RESOURCE}"), d.text.as_bytes()));
    }
    entries.push(("licenses/LICENSE.txt".into(), LICENSE.as_bytes()));
    for (name, bytes) in entries {
        let o = if name.starts_with("binaries/") {
            opts.unix_permissions(0o755)
        } else {
            opts
        };
        zip.start_file(name, o).map_err(std::io::Error::other)?;
        zip.write_all(bytes)?;
    }
    zip.finish().map_err(std::io::Error::other)?;
    Ok(())
}
