//! `fmuResourceLocation`: a URI of the FMU's `resources/` folder. Accepted
//! forms: `file:///abs/path`, `file:/abs/path`, `file://host/path`, with
//! percent-encoding, a plain path, empty or NULL. The FMU needs no resource
//! files; the path is only logged.

use std::path::PathBuf;

use percent_encoding::percent_decode_str;

/// The local path of a resource location, None if empty or not a file URI.
pub(crate) fn resource_path(location: &str) -> Option<PathBuf> {
    let loc = location.trim();
    if loc.is_empty() {
        return None;
    }
    let rest = match loc.strip_prefix("file:") {
        Some(r) => match r.strip_prefix("//") {
            // file://host/path or file:///path: drop the (possibly empty) host.
            Some(h) => &h[h.find('/')?..],
            None => r,
        },
        None if loc.contains("://") => return None,
        None => loc,
    };
    let decoded = percent_decode_str(rest).decode_utf8_lossy().into_owned();
    Some(PathBuf::from(decoded))
}
