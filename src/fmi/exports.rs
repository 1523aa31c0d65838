//! The exported functions that FMI 2.0 and FMI 3.0 share, written once:
//! the body of every instantiate function ([`new_instance`]), debug logging
//! and freeing ([`logging_and_free_functions`]), the functions that are one
//! call on the instance ([`instance_calls`]) and the six FMU-state functions
//! ([`fmu_state_functions`]); each interface invokes the macros with its
//! names, masks and C types.

use std::ffi::c_void;

use super::instance::{Instance, Interface};
use super::logging::{Category, Level, Logger};
use super::resource::resource_path;
use super::robot::{FmuRobot, ROBOT_RESOURCE};

/// The end of an instantiate function: an instance of the model whose
/// token for `interface` is `token`, or NULL with the reason logged under
/// `logStatusError` (`interface` is an error for a request the interface
/// refuses). Runs inside [`super::shell::instantiate`].
pub(crate) fn new_instance(
    function: &'static str,
    interface: Result<Interface, String>,
    log: Logger,
    token: Option<&str>,
    resources: Option<&str>,
) -> *mut c_void {
    let refuse = |why: String| {
        let msg = format!("{function}: {why}");
        log.log(Level::Error, Category::StatusError, &msg);
        std::ptr::null_mut()
    };
    let interface = match interface {
        Ok(i) => i,
        Err(why) => return refuse(why),
    };
    let robot = match robot_of(resources) {
        Ok(r) => r,
        Err(why) => return refuse(why),
    };
    let fmi3 = !interface.uses_guid();
    let Some(model) = token.and_then(|t| robot.model_of_token(fmi3, t)) else {
        let what = interface.token_name();
        return refuse(match (token, &robot) {
            (Some(t), FmuRobot::Pacoma) => format!("unknown {what} {t:?}"),
            (Some(t), FmuRobot::Described(_)) => format!(
                "{what} {t:?} is not that of the robot in resources/{ROBOT_RESOURCE} (the \
                 resource was edited, or the FMU is of another version)"
            ),
            (None, _) => format!("no {what} given (NULL)"),
        });
    };
    let inst = Instance::new(model, interface, robot, log);
    if inst.log.enabled(Category::Calls) {
        let msg = format!(
            "{function}: {} ({interface:?}), resources {:?}",
            model.identifier(),
            resources.and_then(resource_path)
        );
        inst.log.log(Level::Ok, Category::Calls, &msg);
    }
    Box::into_raw(Box::new(inst)).cast()
}

/// The robot of an FMU whose resources are at `resources`: the
/// description in [`ROBOT_RESOURCE`] there, else PACOMA; a resource that
/// cannot be read or is no valid description is the reason to refuse.
fn robot_of(resources: Option<&str>) -> Result<FmuRobot, String> {
    let Some(file) = resources
        .and_then(resource_path)
        .map(|dir| dir.join(ROBOT_RESOURCE))
        .filter(|f| f.exists())
    else {
        return Ok(FmuRobot::Pacoma);
    };
    let text = std::fs::read_to_string(&file)
        .map_err(|e| format!("cannot read the robot {}: {e}", file.display()))?;
    FmuRobot::from_text(&text).map_err(|e| format!("the robot {}: {e}", file.display()))
}

/// `SetDebugLogging` and `FreeInstance` of one interface: `$boolean` and
/// `$string` are its C types, `$mask` the states logging may be switched in.
macro_rules! logging_and_free_functions {
    (
        shell: $shell:ident, status: $status:ty, boolean: $boolean:ty, string: $string:ty;
        $set_debug_logging:ident($mask:expr), $free_instance:ident $(,)?
    ) => {
        #[doc = concat!("`", stringify!($set_debug_logging), "`: switch the named categories")]
        /// (all if none).
        ///
        /// # Safety
        /// `categories` points to `nCategories` NUL-terminated strings (or is
        /// NULL with `nCategories = 0`).
        #[no_mangle]
        pub unsafe extern "C" fn $set_debug_logging(
            instance: *mut ::std::ffi::c_void,
            loggingOn: $boolean,
            nCategories: usize,
            categories: *const $string,
        ) -> $status {
            $shell(instance, stringify!($set_debug_logging), $mask, |inst| {
                // SAFETY: `categories` holds `nCategories` strings (importer's duty).
                let names = unsafe { $crate::fmi::shell::categories(categories, nCategories) }?;
                inst.set_debug_logging(loggingOn != 0, &names)
            })
        }

        #[doc = concat!("`", stringify!($free_instance), "`: free `instance` (NULL is ignored).")]
        ///
        /// # Safety
        /// `instance` is NULL or an instance from this interface's
        /// instantiate function, not used afterwards.
        #[no_mangle]
        pub unsafe extern "C" fn $free_instance(instance: *mut ::std::ffi::c_void) {
            // SAFETY: forwarded from the importer's duty above.
            unsafe { $crate::fmi::shell::free(instance, stringify!($free_instance)) }
        }
    };
}
pub(crate) use logging_and_free_functions;

/// Exported functions whose only argument is the instance, each one call of
/// an [`Instance`] method: `name(mask) => method, "doc";`. `shell` is the
/// interface's shell, returning its status type `$status`.
macro_rules! instance_calls {
    (
        shell: $shell:ident, status: $status:ty;
        $($name:ident($mask:expr) => $method:ident, $doc:literal;)*
    ) => {
        $(
            #[doc = concat!("`", stringify!($name), "`: ", $doc)]
            ///
            /// # Safety
            /// `instance` is NULL or a live instance.
            #[no_mangle]
            pub unsafe extern "C" fn $name(instance: *mut ::std::ffi::c_void) -> $status {
                $shell(instance, stringify!($name), $mask, |inst| inst.$method())
            }
        )*
    };
}
pub(crate) use instance_calls;

/// The six FMU-state functions of one interface: get, set and free a saved
/// state, its serialized size, serialize, deserialize. `shell` is the
/// interface's shell (returning its status type `$status`), `$mask` the
/// states they are allowed in, `$byte` the C byte type of a blob, `$arg`
/// the name of the state argument in messages.
macro_rules! fmu_state_functions {
    (
        shell: $shell:ident, status: $status:ty, mask: $mask:expr, byte: $byte:ty,
        arg: $arg:literal,
        get: $get:ident, set: $set:ident, free: $free:ident,
        size: $size:ident, serialize: $serialize:ident, deserialize: $deserialize:ident $(,)?
    ) => {
        #[doc = concat!("`", stringify!($get), "`: a copy of the whole instance state")]
        /// (a new one if `*state` is NULL, else overwriting that one).
        ///
        /// # Safety
        /// `state` points to NULL or to a state from this FMU.
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            instance: *mut ::std::ffi::c_void,
            state: *mut *mut ::std::ffi::c_void,
        ) -> $status {
            $shell(instance, stringify!($get), $mask, |inst| {
                // SAFETY: `state` is writable and `*state` NULL or a live
                // state (importer's duty).
                let slot = unsafe { $crate::fmi::shell::out(state, $arg) }?;
                // SAFETY: `*slot` is NULL or a live state (importer's duty).
                unsafe { $crate::fmi::fmu_state::put(slot, inst.save()) }
            })
        }

        #[doc = concat!("`", stringify!($set), "`: restore a state of the same model and")]
        /// interface.
        ///
        /// # Safety
        /// `state` is a live state from this FMU.
        #[no_mangle]
        pub unsafe extern "C" fn $set(
            instance: *mut ::std::ffi::c_void,
            state: *mut ::std::ffi::c_void,
        ) -> $status {
            $shell(instance, stringify!($set), $mask, |inst| {
                // SAFETY: a live state (importer's duty).
                inst.restore(unsafe { $crate::fmi::fmu_state::saved(state) }?)
            })
        }

        #[doc = concat!("`", stringify!($free), "`: free `*state` and set it to NULL")]
        /// (NULL is ignored).
        ///
        /// # Safety
        /// `state` points to NULL or to a live state from this FMU.
        #[no_mangle]
        pub unsafe extern "C" fn $free(
            instance: *mut ::std::ffi::c_void,
            state: *mut *mut ::std::ffi::c_void,
        ) -> $status {
            $shell(instance, stringify!($free), $mask, |_| {
                // SAFETY: `state` is writable, `*state` NULL or a live state.
                let slot = unsafe { $crate::fmi::shell::out(state, $arg) }?;
                // SAFETY: `*slot` is NULL or a live state, not used afterwards.
                unsafe { $crate::fmi::fmu_state::free(slot) }
            })
        }

        #[doc = concat!("`", stringify!($size), "`: bytes of the serialized `state`.")]
        ///
        /// # Safety
        /// `state` is a live state; `size` is writable.
        #[no_mangle]
        pub unsafe extern "C" fn $size(
            instance: *mut ::std::ffi::c_void,
            state: *mut ::std::ffi::c_void,
            size: *mut usize,
        ) -> $status {
            $shell(instance, stringify!($size), $mask, |_| {
                // SAFETY: a live state and a writable size (importer's duty).
                let (s, size) = unsafe {
                    (
                        $crate::fmi::fmu_state::saved(state)?,
                        $crate::fmi::shell::out(size, "size")?,
                    )
                };
                *size = $crate::fmi::fmu_state::serialize(s).len();
                Ok($crate::fmi::status::Outcome::Ok)
            })
        }

        #[doc = concat!("`", stringify!($serialize), "`: write the blob into")]
        /// `serializedState[0..size]`
        #[doc = concat!("(`size` must be the value from `", stringify!($size), "`).")]
        ///
        /// # Safety
        /// `state` is a live state; `serializedState` holds `size` bytes.
        #[no_mangle]
        pub unsafe extern "C" fn $serialize(
            instance: *mut ::std::ffi::c_void,
            state: *mut ::std::ffi::c_void,
            serializedState: *mut $byte,
            size: usize,
        ) -> $status {
            $shell(instance, stringify!($serialize), $mask, |_| {
                // SAFETY: a live state and `size` writable bytes (importer's duty).
                let (s, buf) = unsafe {
                    (
                        $crate::fmi::fmu_state::saved(state)?,
                        $crate::fmi::shell::slice_mut(
                            serializedState.cast::<u8>(),
                            size,
                            "serializedState",
                        )?,
                    )
                };
                $crate::fmi::fmu_state::write_blob(s, buf)
            })
        }

        #[doc = concat!("`", stringify!($deserialize), "`: a state from a blob of the same")]
        /// model, interface and format version (an error otherwise), stored in
        /// `*state`.
        ///
        /// # Safety
        /// `serializedState` holds `size` bytes; `state` points to NULL or to a
        /// live state from this FMU.
        #[no_mangle]
        pub unsafe extern "C" fn $deserialize(
            instance: *mut ::std::ffi::c_void,
            serializedState: *const $byte,
            size: usize,
            state: *mut *mut ::std::ffi::c_void,
        ) -> $status {
            $shell(instance, stringify!($deserialize), $mask, |inst| {
                // SAFETY: `size` readable bytes and a writable slot (importer's duty).
                let (bytes, slot) = unsafe {
                    (
                        $crate::fmi::shell::slice(
                            serializedState.cast::<u8>(),
                            size,
                            "serializedState",
                        )?,
                        $crate::fmi::shell::out(state, $arg)?,
                    )
                };
                let s = $crate::fmi::fmu_state::deserialize(
                    inst.model,
                    inst.interface,
                    &inst.robot,
                    bytes,
                )?;
                // SAFETY: `*slot` is NULL or a live state (importer's duty).
                unsafe { $crate::fmi::fmu_state::put(slot, s) }
            })
        }
    };
}
pub(crate) use fmu_state_functions;
