//! The one shell every exported function with an instance runs in:
//! catch_unwind, null check of the component, state check, the call, the
//! status (errors logged under `logStatusError`, naming the function).

use std::panic::{catch_unwind, AssertUnwindSafe};

use super::ffi_types::{fmi2Component, fmi2Status};
use super::instance::{Instance, INSTANCE_MAGIC};
use super::logging::Category;
use super::state::{FmiState, Function};
use super::status::{to_status, FmiError, FmiResult};

/// Run `body` on the instance `c` if `function` is allowed in its state.
pub(crate) fn shell(
    c: fmi2Component,
    function: Function,
    body: impl FnOnce(&mut Instance) -> FmiResult,
) -> fmi2Status {
    let ptr = c.cast::<Instance>();
    // SAFETY: a non-null component is a pointer returned by fmi2Instantiate
    // and not yet freed (the importer's duty); the magic check catches other
    // objects handed in by mistake.
    if ptr.is_null() || unsafe { (*ptr).magic } != INSTANCE_MAGIC {
        return fmi2Status::fmi2Error;
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `ptr` is a live instance (checked above); the standard
        // allows one call at a time per instance, so this is the only borrow.
        let inst = unsafe { &mut *ptr };
        if inst.log.enabled(Category::Calls) {
            inst.log
                .log(fmi2Status::fmi2OK, Category::Calls, &function.name());
        }
        if !function.allowed_in(inst.data.state) {
            return Err(FmiError::IllegalCall {
                state: inst.data.state.name(),
            });
        }
        body(inst)
    }));
    let result = result.unwrap_or_else(|p| {
        let msg = p
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        Err(FmiError::Panic(msg))
    });
    // SAFETY: the borrow inside the closure has ended; `ptr` is still live.
    let inst = unsafe { &mut *ptr };
    if let Err(e) = &result {
        if matches!(e, FmiError::Panic(_)) {
            inst.data.state = FmiState::Error;
        }
        let msg = format!("{}: {e}", function.name());
        inst.log
            .log(fmi2Status::fmi2Error, Category::StatusError, &msg);
    }
    to_status(&result)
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
