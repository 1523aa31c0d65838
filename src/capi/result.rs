//! `pcr_result`, the C API's result struct, laid out from the solver's
//! output table ([`crate::solver::outputs`]): first every Real output in
//! table order (`double`, arrays row-major), then every Integer and
//! Boolean output in table order (`int32_t`, Booleans 0 or 1). The header
//! `include/pcr.h` names these fields (written by `pcr-package` from the
//! same table); C's layout rules give them the offsets of the two arrays
//! here, which `tests/c/capi.c` checks (the struct's size against
//! `pcr_result_size()`, and the outputs of a solve in their fields).

use crate::estimation::wrench::{sensed_values, SensingError, WrenchEstimate, SENSED, SENSED_LEN};
use crate::solver::outputs::{self, Kind, OUTPUTS};
use crate::solver::{Solution, SolveError};

const fn count(real: bool) -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < OUTPUTS.len() {
        if matches!(OUTPUTS[i].kind, Kind::Real) == real {
            n += OUTPUTS[i].len();
        }
        i += 1;
    }
    n
}

/// Number of `double` values in [`pcr_result`].
pub const REALS: usize = count(true);
/// Number of `int32_t` values in [`pcr_result`].
pub const INTEGERS: usize = count(false);

/// The outputs of one solve (see the module documentation for the layout;
/// `include/pcr.h` declares the named fields). SI units, world frame, as
/// the outputs' descriptions say.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
#[allow(non_camel_case_types)]
pub struct pcr_result {
    /// The Real outputs, in table order.
    pub reals: [f64; REALS],
    /// The Integer and Boolean outputs, in table order.
    pub integers: [i32; INTEGERS],
}

impl pcr_result {
    /// The result of a solve that ended as `ending`: a solution, or an
    /// error with every output but `converged` and `failure` NaN (Reals)
    /// or 0 (Integers and Booleans).
    pub(crate) fn of(ending: Result<&Solution, &SolveError>) -> Self {
        let values = outputs::values(ending.map_err(|e| (e, None)));
        let mut r = Self {
            reals: [0.0; REALS],
            integers: [0; INTEGERS],
        };
        let (mut at, mut real, mut int) = (0, 0, 0);
        for o in OUTPUTS {
            for &x in &values[at..at + o.len()] {
                if o.kind == Kind::Real {
                    r.reals[real] = x;
                    real += 1;
                } else {
                    r.integers[int] = if x.is_nan() { 0 } else { x as i32 };
                    int += 1;
                }
            }
            at += o.len();
        }
        r
    }
}

const fn sensed_count(real: bool) -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < SENSED.len() {
        if matches!(SENSED[i].kind, Kind::Real) == real {
            n += SENSED[i].len();
        }
        i += 1;
    }
    n
}

/// Number of `double` sensing values in [`pcr_wrench_result`].
pub const SENSED_REALS: usize = sensed_count(true);
/// Number of `int32_t` sensing values in [`pcr_wrench_result`].
pub const SENSED_INTEGERS: usize = sensed_count(false);

/// The outputs of one wrench sensing: the forward solution at the sensed
/// wrench ([`pcr_result`]), then the sensing outputs of
/// [`crate::estimation::wrench::SENSED`], Reals in table order, then
/// Integers and Booleans in table order (`include/pcr.h` names them).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
#[allow(non_camel_case_types)]
pub struct pcr_wrench_result {
    /// The forward solution at the sensed wrench (every output NaN or 0
    /// but `converged` and `failure` if the sensing failed).
    pub solution: pcr_result,
    /// The Real sensing outputs, in table order.
    pub reals: [f64; SENSED_REALS],
    /// The Integer and Boolean sensing outputs, in table order.
    pub integers: [i32; SENSED_INTEGERS],
}

impl pcr_wrench_result {
    /// The result of a sensing that ended as `ending`.
    pub(crate) fn of(ending: Result<&WrenchEstimate, &SensingError>) -> Self {
        let solution = match ending {
            Ok(e) => pcr_result::of(Ok(&e.solution)),
            Err(SensingError::Solve { source, .. }) => pcr_result::of(Err(source)),
            Err(_) => pcr_result::of(Err(&SolveError::NoSolution)),
        };
        let values: [f64; SENSED_LEN] = sensed_values(ending);
        let mut r = Self {
            solution,
            reals: [0.0; SENSED_REALS],
            integers: [0; SENSED_INTEGERS],
        };
        let (mut at, mut real, mut int) = (0, 0, 0);
        for s in SENSED {
            for &x in &values[at..at + s.len()] {
                if s.kind == Kind::Real {
                    r.reals[real] = x;
                    real += 1;
                } else {
                    r.integers[int] = if x.is_nan() { 0 } else { x as i32 };
                    int += 1;
                }
            }
            at += s.len();
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_value_has_a_slot() {
        assert_eq!(REALS + INTEGERS, outputs::LEN);
        let r = pcr_result::of(Err(&SolveError::Fold { fraction: 0.5 }));
        assert!(r.reals.iter().all(|x| x.is_nan()));
        // iterations, converged, stable, branch_changed, failure
        assert_eq!(r.integers, [0, 0, 0, 0, 2]);
    }

    #[test]
    fn a_failed_sensing_has_its_code_and_no_wrench() {
        assert_eq!(SENSED_REALS + SENSED_INTEGERS, SENSED_LEN);
        let e = SensingError::IllConditioned {
            condition: 1e9,
            limit: 1e8,
        };
        let r = pcr_wrench_result::of(Err(&e));
        // ill_conditioned, sensing_iterations, converged, failure
        assert_eq!(r.integers, [1, 0, 0, 3]);
        assert!(r.reals[..6].iter().all(|x| x.is_nan()));
    }
}
