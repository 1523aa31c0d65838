//! Exported FMU-state functions: get, set, free, serialize, deserialize.

use super::api_common::{out, shell, slice, slice_mut};
use super::ffi_types::*;
use super::fmu_state::{deserialize, serialize, SavedState, STATE_MAGIC};
use super::state::Function;
use super::status::{FmiError, Outcome};

/// The saved state behind `s`, checked by its magic.
///
/// # Safety
/// A non-null `s` must be a state from this FMU that was not freed.
unsafe fn saved<'a>(s: fmi2FMUstate) -> Result<&'a SavedState, FmiError> {
    // SAFETY: non-null states come from Box::into_raw below (caller's duty).
    let st = unsafe { s.cast::<SavedState>().as_ref() }.ok_or(FmiError::Null("FMUstate"))?;
    if st.magic != STATE_MAGIC {
        return Err(FmiError::BadFmuState("not an FMU state of this FMU".into()));
    }
    Ok(st)
}

/// Store `s` in `*slot`, reusing an earlier state there.
///
/// # Safety
/// `*slot` is NULL or a live state of this FMU.
unsafe fn put(slot: &mut fmi2FMUstate, s: SavedState) -> Result<(), FmiError> {
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(s)).cast();
        return Ok(());
    }
    // SAFETY: a non-null `*slot` is a live state (caller's duty).
    unsafe { saved(*slot) }?;
    // SAFETY: checked above to be one of our boxed states, so writable.
    unsafe { *slot.cast::<SavedState>() = s };
    Ok(())
}

/// `fmi2GetFMUstate`: a copy of the whole instance state (a new one if
/// `*FMUstate` is NULL, else overwriting that one).
///
/// # Safety
/// `FMUstate` points to NULL or to a state from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    shell(c, Function::GetFMUstate, |inst| {
        // SAFETY: `FMUstate` is writable (importer's duty).
        let slot = unsafe { out(FMUstate, "FMUstate") }?;
        // SAFETY: `*slot` is NULL or a live state (importer's duty).
        unsafe { put(slot, inst.save()) }?;
        Ok(Outcome::Ok)
    })
}

/// `fmi2SetFMUstate`: restore a state of the same model.
///
/// # Safety
/// `FMUstate` is a live state from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    shell(c, Function::SetFMUstate, |inst| {
        // SAFETY: a live state (importer's duty).
        let s = unsafe { saved(FMUstate) }?;
        inst.restore(s)
    })
}

/// `fmi2FreeFMUstate`: free `*FMUstate` and set it to NULL (NULL is ignored).
///
/// # Safety
/// `FMUstate` points to NULL or to a live state from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    shell(c, Function::FreeFMUstate, |_| {
        // SAFETY: `FMUstate` is writable (importer's duty).
        let slot = unsafe { out(FMUstate, "FMUstate") }?;
        if slot.is_null() {
            return Ok(Outcome::Ok);
        }
        // SAFETY: a live state (importer's duty), checked by its magic.
        unsafe { saved(*slot) }?;
        // SAFETY: the state came from Box::into_raw and is freed only here.
        drop(unsafe { Box::from_raw(slot.cast::<SavedState>()) });
        *slot = std::ptr::null_mut();
        Ok(Outcome::Ok)
    })
}

/// `fmi2SerializedFMUstateSize`: bytes of the serialized `FMUstate`.
///
/// # Safety
/// `FMUstate` is a live state; `size` is writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    shell(c, Function::SerializedFMUstateSize, |_| {
        // SAFETY: a live state and a writable size (importer's duty).
        let (s, size) = unsafe { (saved(FMUstate)?, out(size, "size")?) };
        *size = serialize(s).len();
        Ok(Outcome::Ok)
    })
}

/// `fmi2SerializeFMUstate`: write the blob into `serializedState[0..size]`
/// (`size` must be the value from `fmi2SerializedFMUstateSize`).
///
/// # Safety
/// `FMUstate` is a live state; `serializedState` holds `size` bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    shell(c, Function::SerializeFMUstate, |_| {
        // SAFETY: a live state and `size` writable bytes (importer's duty).
        let (s, buf) = unsafe {
            (
                saved(FMUstate)?,
                slice_mut(serializedState.cast::<u8>(), size, "serializedState")?,
            )
        };
        let blob = serialize(s);
        if blob.len() != size {
            return Err(FmiError::Invalid(format!(
                "size = {size}, the serialized state has {} bytes",
                blob.len()
            )));
        }
        buf.copy_from_slice(&blob);
        Ok(Outcome::Ok)
    })
}

/// `fmi2DeSerializeFMUstate`: a state from a blob of the same model and
/// format version (`fmi2Error` otherwise), stored in `*FMUstate`.
///
/// # Safety
/// `serializedState` holds `size` bytes; `FMUstate` points to NULL or to a
/// live state from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    shell(c, Function::DeSerializeFMUstate, |inst| {
        // SAFETY: `size` readable bytes and a writable slot (importer's duty).
        let (bytes, slot) = unsafe {
            (
                slice(serializedState.cast::<u8>(), size, "serializedState")?,
                out(FMUstate, "FMUstate")?,
            )
        };
        let s = deserialize(inst.model, bytes)?;
        // SAFETY: `*slot` is NULL or a live state (importer's duty).
        unsafe { put(slot, s) }?;
        Ok(Outcome::Ok)
    })
}
