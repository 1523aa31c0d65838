//! What the two C interfaces ([`crate::fmi`] and [`crate::capi`]) share.

use std::any::Any;

/// The message of a panic caught at the C boundary (empty if it carries no
/// text).
pub(crate) fn panic_message(payload: &(dyn Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_default()
}
