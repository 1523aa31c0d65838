//! `pcr_result`, the C API's result struct, laid out from the solver's
//! output table ([`crate::solver::outputs`]): first every Real output in
//! table order (`double`, arrays row-major), then every Integer and
//! Boolean output in table order (`int32_t`, Booleans 0 or 1). The header
//! `include/pcr.h` names these fields (written by `pcr-package` from the
//! same table); C's layout rules give them the offsets of the two arrays
//! here, which `tests/c/capi.c` checks (the struct's size against
//! `pcr_result_size()`, and the outputs of a solve in their fields).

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
}
