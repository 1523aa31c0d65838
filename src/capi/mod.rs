//! The plain C API (`include/pcr.h`): a solver handle made from a robot's
//! parameters, inverse and forward solves into a [`pcr_result`], and the
//! last error's message. It sits beside the FMI layer on the same core
//! solvers and knows nothing of FMI.
//!
//! Every exported function is the same thin shell (`shell`):
//! `catch_unwind`, the null checks, one call into the core, then the
//! status. A failed call leaves a message for [`pcr_last_error`] (per
//! thread) and never changes a solver's last good solution, which the next
//! solve starts from.
//!
//! Threads: a `pcr_solver` belongs to one thread at a time (it holds the
//! warm start of the solves); use one handle per thread. Different handles
//! may be used from different threads at the same time.

mod result;

use std::cell::RefCell;
use std::ffi::{c_char, c_int, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use nalgebra::Vector3;
use thiserror::Error;

pub use result::{pcr_result, pcr_wrench_result, INTEGERS, REALS, SENSED_INTEGERS, SENSED_REALS};

use crate::estimation::wrench::{SensingError, WrenchSensor};
use crate::ffi::panic_message;
use crate::model::{DescriptionError, ParamError, Pose, Robot, RobotParams, Wrench, LEGS};
use crate::solver::{ForwardSolver, InverseSolver, Solution, SolveError};

/// The call succeeded; the result holds a converged solution.
pub const PCR_OK: c_int = 0;
/// The solve failed (out of reach, fold, no convergence, unstable and
/// refused, singular): `result->failure` says why, `result->converged` is
/// 0 and the other outputs are NaN or 0. The solver keeps its last good
/// solution.
pub const PCR_FAILED: c_int = 1;
/// Bad input: a NULL pointer, a non-finite number, invalid parameters or
/// JSON. Nothing was solved.
pub const PCR_INVALID: c_int = 2;
/// An internal error (a bug); the handle should be freed.
pub const PCR_PANIC: c_int = 3;

const SOLVER_MAGIC: u64 = 0x5043_525f_4341_5049; // "PCR_CAPI"

/// A solver of one robot: inverse and forward, each with its warm start.
#[allow(non_camel_case_types)]
pub struct pcr_solver {
    magic: u64,
    inverse: InverseSolver,
    forward: ForwardSolver,
    sensor: WrenchSensor,
}

/// Why a C API call failed.
#[derive(Debug, Error)]
enum CallError {
    /// A pointer argument is NULL (or a freed or foreign solver).
    #[error("argument `{0}` is NULL or not a pcr_solver")]
    Null(&'static str),
    /// The parameters are not valid JSON of the robot's fields.
    #[error("robot parameters: {0}")]
    Json(String),
    /// The parameters are out of range.
    #[error("robot parameters: {0}")]
    Params(#[from] ParamError),
    /// The robot description or preset is invalid or unknown.
    #[error("robot: {0}")]
    Robot(#[from] DescriptionError),
    /// The solve failed.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// The wrench sensing failed.
    #[error(transparent)]
    Sensing(#[from] SensingError),
    /// A panic (a bug).
    #[error("internal error (panic): {0}")]
    Panic(String),
}

impl CallError {
    /// The status of this error: the one place errors become codes.
    fn status(&self) -> c_int {
        match self {
            CallError::Solve(e) if e.is_convergence_failure() => PCR_FAILED,
            CallError::Sensing(e) if e.is_convergence_failure() => PCR_FAILED,
            CallError::Null(_)
            | CallError::Sensing(_)
            | CallError::Json(_)
            | CallError::Params(_)
            | CallError::Robot(_)
            | CallError::Solve(_) => PCR_INVALID,
            CallError::Panic(_) => PCR_PANIC,
        }
    }
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn remember(message: &str) {
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|e| *e.borrow_mut() = text);
}

/// Run `body`: its status, or the status of its error or panic with the
/// message kept for [`pcr_last_error`].
fn shell(function: &str, body: impl FnOnce() -> Result<(), CallError>) -> c_int {
    let outcome = catch_unwind(AssertUnwindSafe(body))
        .unwrap_or_else(|p| Err(CallError::Panic(panic_message(p.as_ref()))));
    match outcome {
        Ok(()) => PCR_OK,
        Err(e) => {
            remember(&format!("{function}: {e}"));
            e.status()
        }
    }
}

/// `p` as a live solver.
///
/// # Safety
/// `p` is NULL or a pointer from [`pcr_solver_new`] not yet freed.
unsafe fn solver<'a>(p: *mut pcr_solver) -> Result<&'a mut pcr_solver, CallError> {
    // SAFETY: non-null pointers are live solvers (the caller's duty); the
    // magic check catches other objects handed in by mistake.
    match unsafe { p.as_mut() } {
        Some(s) if s.magic == SOLVER_MAGIC => Ok(s),
        _ => Err(CallError::Null("solver")),
    }
}

/// The six numbers at `p`.
///
/// # Safety
/// `p` is NULL or points to six readable doubles.
unsafe fn six<'a>(p: *const f64, name: &'static str) -> Result<&'a [f64; 6], CallError> {
    // SAFETY: a non-null pointer holds six doubles (the caller's duty).
    unsafe { p.cast::<[f64; 6]>().as_ref() }.ok_or(CallError::Null(name))
}

fn wrench(w: &[f64; 6]) -> Wrench {
    Wrench::new(
        Vector3::new(w[0], w[1], w[2]),
        Vector3::new(w[3], w[4], w[5]),
    )
}

/// The robot of `pcr_solver_new`'s text: JSON (a description or PACOMA's
/// parameters), or a preset's name.
fn robot_of(text: &str) -> Result<Robot, CallError> {
    let text = text.trim();
    if text.starts_with('{') {
        Ok(Robot::from_json(text)?)
    } else {
        Ok(Robot::preset(text)?)
    }
}

/// Write the result of a solve and pass its error on.
fn report(ending: Result<&Solution, SolveError>, result: &mut pcr_result) -> Result<(), CallError> {
    *result = pcr_result::of(ending.as_ref().copied());
    ending.map(|_| ()).map_err(CallError::from)
}

/// Create a solver for the robot `robot`: a preset name (`"pacoma"`,
/// `"csg_benchmark"`, `"csg_ik"`), a robot description as JSON (an object
/// with `legs`, as `pcr robot show` prints it; docs/robots.md; its
/// `solver.accuracy` as below), or a JSON object with any of PACOMA's
/// parameters (`b`, `D`, `t`, `d`, `l1`, `L`, `r`, `E`, `nu`, `rho`,
/// `kappa`, `m_platform`, `gravity`, `legacy_bcs`, `tolerance`,
/// `max_iterations`, `rod_steps`, `accuracy`; SI units), the others taking
/// the PACOMA defaults; NULL or `"{}"` for PACOMA. On success `*solver` is
/// the new handle (free it with [`pcr_solver_free`]). The actuator
/// coordinates `q` of [`pcr_ik`] and [`pcr_fk`] are crank angles (rad) or
/// inserted lengths (m), by the legs' base joints. `accuracy > 0` keeps
/// every result's `error_estimate` at or below it (rad or m).
///
/// Returns [`PCR_OK`], or [`PCR_INVALID`] (bad JSON, unknown field or
/// preset, value out of range, a rod that cannot reach its platform joint,
/// NULL `solver`) with `*solver` unchanged.
///
/// # Safety
/// `robot` is NULL or a NUL-terminated string; `solver` is NULL or
/// points to a writable pointer.
#[no_mangle]
pub unsafe extern "C" fn pcr_solver_new(
    robot: *const c_char,
    solver: *mut *mut pcr_solver,
) -> c_int {
    shell("pcr_solver_new", || {
        // SAFETY: `solver` is NULL or writable (the caller's duty).
        let out = unsafe { solver.as_mut() }.ok_or(CallError::Null("solver"))?;
        let robot = if robot.is_null() {
            Robot::new(RobotParams::default())?
        } else {
            // SAFETY: a non-null `robot` is NUL-terminated (the caller's duty).
            let text = unsafe { CStr::from_ptr(robot) }
                .to_str()
                .map_err(|e| CallError::Json(e.to_string()))?;
            robot_of(text)?
        };
        *out = Box::into_raw(Box::new(pcr_solver {
            magic: SOLVER_MAGIC,
            inverse: InverseSolver::new(robot.clone()),
            forward: ForwardSolver::new(robot.clone()),
            sensor: WrenchSensor::new(robot),
        }));
        Ok(())
    })
}

/// Free a solver of [`pcr_solver_new`] (NULL: nothing happens).
///
/// # Safety
/// `solver` is NULL or a live handle, not used again afterwards.
#[no_mangle]
pub unsafe extern "C" fn pcr_solver_free(solver: *mut pcr_solver) {
    shell("pcr_solver_free", || {
        if solver.is_null() {
            return Ok(());
        }
        // SAFETY: checks the magic of a live handle (the caller's duty).
        unsafe { self::solver(solver) }?.magic = 0;
        // SAFETY: the handle came from `Box::into_raw` in `pcr_solver_new`.
        drop(unsafe { Box::from_raw(solver) });
        Ok(())
    });
}

/// Inverse statics: the motor angles that hold the platform at `pose`
/// (`x, y, z` in m, world frame; `roll, pitch, yaw` in rad, ZYX:
/// `R = Rz(yaw) Ry(pitch) Rx(roll)`) under the external `wrench`
/// (`Fx, Fy, Fz` in N, `Mx, My, Mz` in N·m, world frame, at the platform
/// origin). Warm from this solver's last converged inverse solution.
///
/// Returns [`PCR_OK`] with `*result` the solution, [`PCR_FAILED`] with
/// `result->failure` saying why, or [`PCR_INVALID`].
///
/// # Safety
/// `solver` is a live handle used by this thread only; `pose` and `wrench`
/// point to six doubles each; `result` points to a writable `pcr_result`.
#[no_mangle]
pub unsafe extern "C" fn pcr_ik(
    solver: *mut pcr_solver,
    pose: *const f64,
    wrench: *const f64,
    result: *mut pcr_result,
) -> c_int {
    shell("pcr_ik", || {
        // SAFETY: the pointers are NULL or valid (the caller's duty).
        let (s, pose, w, result) = unsafe {
            (
                self::solver(solver)?,
                six(pose, "pose")?,
                six(wrench, "wrench")?,
                result.as_mut().ok_or(CallError::Null("result"))?,
            )
        };
        let pose = Pose::from_rpy(
            Vector3::new(pose[0], pose[1], pose[2]),
            Vector3::new(pose[3], pose[4], pose[5]),
        );
        report(s.inverse.solve(&pose, &self::wrench(w)), result)
    })
}

/// Forward statics: the platform pose that the motor angles `q` (rad,
/// legs 1-6) hold under the external `wrench` (as for [`pcr_ik`]). Warm
/// from this solver's last converged forward solution.
///
/// Returns as [`pcr_ik`].
///
/// # Safety
/// As for [`pcr_ik`], with `q` pointing to six doubles.
#[no_mangle]
pub unsafe extern "C" fn pcr_fk(
    solver: *mut pcr_solver,
    q: *const f64,
    wrench: *const f64,
    result: *mut pcr_result,
) -> c_int {
    shell("pcr_fk", || {
        // SAFETY: the pointers are NULL or valid (the caller's duty).
        let (s, q, w, result) = unsafe {
            (
                self::solver(solver)?,
                six(q, "q")?,
                six(wrench, "wrench")?,
                result.as_mut().ok_or(CallError::Null("result"))?,
            )
        };
        let q: [f64; LEGS] = *q;
        report(s.forward.solve(&q, &self::wrench(w)), result)
    })
}

/// Wrench sensing: the external wrench (`F` in N, `M` in N·m, world
/// frame, at the platform origin) that the measured actuator efforts
/// `tau` (N·m for a crank, N for an insertion; legs 1-6) balance at the
/// actuator coordinates `q` (rad or m), with its covariance from the
/// efforts' standard deviations `tau_std` (same units as `tau`; NULL: no
/// covariance, `W_cov` NaN) and the condition number. Warm from this
/// solver's last sensed wrench. `result->solution` is the forward solution
/// at the sensed wrench (pose, leg forces, ...).
///
/// Returns [`PCR_OK`], [`PCR_FAILED`] with `result->failure` saying why
/// (1 not converged, 2 a forward solve failed, 3 ill-conditioned) and the
/// last estimate kept for the next call, or [`PCR_INVALID`] (NULL, a
/// non-finite number, a negative standard deviation).
///
/// # Safety
/// As for [`pcr_ik`], with `q` and `tau` pointing to six doubles each,
/// `tau_std` NULL or pointing to six doubles, and `result` to a writable
/// `pcr_wrench_result`.
#[no_mangle]
pub unsafe extern "C" fn pcr_wrench(
    solver: *mut pcr_solver,
    q: *const f64,
    tau: *const f64,
    tau_std: *const f64,
    result: *mut pcr_wrench_result,
) -> c_int {
    shell("pcr_wrench", || {
        // SAFETY: the pointers are NULL or valid (the caller's duty).
        let (s, q, tau, result) = unsafe {
            (
                self::solver(solver)?,
                six(q, "q")?,
                six(tau, "tau")?,
                result.as_mut().ok_or(CallError::Null("result"))?,
            )
        };
        // SAFETY: `tau_std` is NULL or points to six doubles (the caller's duty).
        let tau_std = unsafe { tau_std.cast::<[f64; 6]>().as_ref() };
        let ending = s.sensor.sense(q, tau, tau_std).copied();
        *result = pcr_wrench_result::of(ending.as_ref());
        ending.map(|_| ()).map_err(CallError::from)
    })
}

/// `sizeof(pcr_wrench_result)` as this library lays it out.
#[no_mangle]
pub extern "C" fn pcr_wrench_result_size() -> usize {
    std::mem::size_of::<pcr_wrench_result>()
}

/// The message of the last call on this thread that did not return
/// [`PCR_OK`] (empty if none): valid until the next failing call on this
/// thread.
#[no_mangle]
pub extern "C" fn pcr_last_error() -> *const c_char {
    LAST_ERROR.with(|e| e.borrow().as_ptr())
}

/// The library's version (`major.minor.patch`), static.
#[no_mangle]
pub extern "C" fn pcr_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

/// `sizeof(pcr_result)` as this library lays it out (a program compiled
/// against another `pcr.h` can check it).
#[no_mangle]
pub extern "C" fn pcr_result_size() -> usize {
    std::mem::size_of::<pcr_result>()
}
