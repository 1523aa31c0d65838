//! The one shell every exported function with an instance runs in, for all
//! three interfaces: null and magic check of the instance pointer,
//! catch_unwind, state-mask check, the one call, the status (errors logged
//! under `logStatusError`, naming the function). The interface files turn
//! the [`Level`] into their `fmi2Status` / `fmi3Status`.

use crate::ffi::panic_message;
use std::ffi::{c_char, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::instance::{Instance, INSTANCE_MAGIC};
use super::logging::{Category, Level};
use super::state::FmiState;
use super::status::{level, FmiError, FmiResult};

/// Run `body` on the instance `c` if its state is in `mask`.
pub(crate) fn shell(
    c: *mut c_void,
    function: &'static str,
    mask: u16,
    body: impl FnOnce(&mut Instance) -> FmiResult,
) -> Level {
    let ptr = c.cast::<Instance>();
    // SAFETY: a non-null instance is a pointer returned by an instantiate
    // function and not yet freed (the importer's duty); the magic check
    // catches other objects handed in by mistake.
    if ptr.is_null() || unsafe { (*ptr).magic } != INSTANCE_MAGIC {
        return Level::Error;
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `ptr` is a live instance (checked above); the standard
        // allows one call at a time per instance, so this is the only borrow.
        let inst = unsafe { &mut *ptr };
        if inst.log.enabled(Category::Calls) {
            inst.log.log(Level::Ok, Category::Calls, function);
        }
        if mask & inst.data.state.bit() == 0 {
            return Err(FmiError::IllegalCall {
                state: inst.data.state.name(),
            });
        }
        body(inst)
    }));
    let result = result.unwrap_or_else(|p| Err(FmiError::Panic(panic_message(p.as_ref()))));
    // SAFETY: the borrow inside the closure has ended; `ptr` is still live.
    let inst = unsafe { &mut *ptr };
    if let Err(e) = &result {
        if matches!(e, FmiError::Panic(_)) {
            inst.data.state = FmiState::Error;
        }
        let msg = format!("{function}: {e}");
        inst.log.log(Level::Error, Category::StatusError, &msg);
    }
    level(&result)
}

/// Run an instantiate function body: a panic gives NULL.
pub(crate) fn instantiate(body: impl FnOnce() -> *mut c_void) -> *mut c_void {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(std::ptr::null_mut())
}

/// Free the instance `c` (NULL and foreign pointers are ignored).
///
/// # Safety
/// `c` is NULL or an instance from an instantiate function, not used
/// afterwards.
pub(crate) unsafe fn free(c: *mut c_void, function: &'static str) {
    let mut owned = false;
    shell(c, function, super::state::mask::ANY, |_| {
        owned = true;
        Ok(super::status::Outcome::Ok)
    });
    if owned {
        // SAFETY: `c` came from Box::into_raw in an instantiate function
        // (the shell checked its magic) and the importer no longer uses it.
        drop(unsafe { Box::from_raw(c.cast::<Instance>()) });
    }
}

/// `ptr[..n]` as a slice; NULL is allowed only for `n = 0`.
///
/// # Safety
/// A non-null `ptr` must point to `n` initialised elements that stay valid
/// and unaliased by writes for `'a`.
pub(crate) unsafe fn slice<'a, T>(
    ptr: *const T,
    n: usize,
    arg: &'static str,
) -> Result<&'a [T], FmiError> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(FmiError::Null(arg));
    }
    // SAFETY: non-null, and the caller guarantees `n` valid elements.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// `ptr[..n]` as a mutable slice; NULL is allowed only for `n = 0`.
///
/// # Safety
/// A non-null `ptr` must point to `n` writable elements, not aliased for `'a`.
pub(crate) unsafe fn slice_mut<'a, T>(
    ptr: *mut T,
    n: usize,
    arg: &'static str,
) -> Result<&'a mut [T], FmiError> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(FmiError::Null(arg));
    }
    // SAFETY: non-null, and the caller guarantees `n` writable elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// `*ptr` as a mutable reference, an error naming `arg` if NULL.
///
/// # Safety
/// A non-null `ptr` must point to a writable `T`.
pub(crate) unsafe fn out<'a, T>(ptr: *mut T, arg: &'static str) -> Result<&'a mut T, FmiError> {
    // SAFETY: the caller guarantees a non-null `ptr` is valid for writes.
    unsafe { ptr.as_mut() }.ok_or(FmiError::Null(arg))
}

/// A C string as `String` (None for NULL; invalid UTF-8 is replaced).
///
/// # Safety
/// A non-null `s` must be NUL-terminated and valid for the call.
pub(crate) unsafe fn text(s: *const c_char) -> Option<String> {
    if s.is_null() {
        return None;
    }
    // SAFETY: non-null and NUL-terminated (the caller's guarantee).
    Some(unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
}

/// The category names of a `SetDebugLogging` call.
///
/// # Safety
/// `categories` points to `n` NUL-terminated strings (or is NULL with `n = 0`).
pub(crate) unsafe fn categories(
    categories: *const *const c_char,
    n: usize,
) -> Result<Vec<String>, FmiError> {
    // SAFETY: `categories` holds `n` pointers (the caller's guarantee).
    let raw = unsafe { slice(categories, n, "categories") }?;
    raw.iter()
        // SAFETY: each entry is a NUL-terminated string or NULL.
        .map(|&p| unsafe { text(p) }.ok_or(FmiError::Null("categories[i]")))
        .collect()
}
