//! The outputs of a solve: ONE table, [`OUTPUTS`], read by every interface.
//!
//! Each row names an output, its type, shape, unit and meaning (with its
//! frame), and how its values are read from a [`Solution`] or from how the
//! solve ended. The FMU variables of all three interfaces, the CLI's JSON
//! keys and CSV columns, the C API's result struct (`include/pcr.h`), the
//! layout of [`super::OutputJacobian`] and the variable table of
//! `docs/fmu.md` all follow from it: a new output is one new row here.
//!
//! Flat layout: the rows one after another, each row's elements row-major
//! (`f_leg[i,j]` at `offset("f_leg") + 3 (i - 1) + (j - 1)`), Integers and
//! Booleans as exact `f64` (Booleans 0 or 1). The offsets follow from the
//! order of the rows ([`offset`]); the [`Group::Motion`] rows come first and
//! are the rows of the output Jacobian.

use super::error::{SolveError, FAILURES};
use super::solution::Solution;
use crate::model::LEGS;

/// The base type of an output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A real number (`double`).
    Real,
    /// A 32-bit integer.
    Integer,
    /// A flag, 0 or 1.
    Boolean,
    /// An integer code, one of the items of [`ENUMERATION`] (the only
    /// enumeration: the failure codes).
    Enumeration,
}

/// The name of the declared type of the [`Kind::Enumeration`] outputs; its
/// items are [`FAILURES`].
pub const ENUMERATION: &str = "Failure";

/// What an output describes; also its block of FMI value references.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// Pose, motor angles, joint angles and loads: smooth functions of the
    /// inputs, the rows of the output Jacobian.
    Motion,
    /// Scalars that say how the solve ended and how good its answer is.
    Quality,
    /// The platform stiffness and the rods' base loads (arrays).
    Loads,
}

/// Where the values of an output come from.
#[derive(Debug, Clone, Copy)]
pub enum Source {
    /// A function of the converged solution: writes all its elements.
    Solution(fn(&Solution, &mut [f64])),
    /// A function of how the solve ended: `None` if it converged, else its
    /// error. Scalars only.
    Ending(fn(Option<&SolveError>) -> f64),
}

/// How an output's derivative with respect to the inputs is defined.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Derivative {
    /// The rows of the output Jacobian (implicit function theorem).
    Jacobian,
    /// Zero (a residual, which is zero to the tolerance at every solution).
    Zero,
    /// Not defined (stability, stiffness, flags, counts).
    Undefined,
}

/// One output: a scalar or a row-major array of at most two dimensions.
#[derive(Debug, Clone, Copy)]
pub struct Output {
    /// Name (the FMU variable, the JSON key, the C field).
    pub name: &'static str,
    /// Base type.
    pub kind: Kind,
    /// What the output describes.
    pub group: Group,
    /// Array dimensions, row-major (empty for a scalar).
    pub dims: &'static [usize],
    /// Unit of every element (None: dimensionless or mixed, see
    /// [`Output::element_unit`]).
    pub unit: Option<&'static str>,
    /// Meaning, with units and frames.
    pub description: &'static str,
    /// Where the values come from.
    pub source: Source,
    /// Its derivative with respect to the inputs.
    pub derivative: Derivative,
}

impl Output {
    /// Number of scalar elements.
    pub const fn len(&self) -> usize {
        element_count(self.dims)
    }

    /// Whether the output has no elements (never).
    pub const fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Name of element `k`: `name` for a scalar, else `name[i]` or
    /// `name[i,j]`, 1-based (the FMI 2.0 and CSV names).
    pub fn element_name(&self, k: usize) -> String {
        element_name(self.name, self.dims, k)
    }

    /// Unit of element `k`: the output's unit, but for the stiffness `K`
    /// the unit of its 3×3 block (N/m, N/rad; N.m/m, N.m/rad).
    pub fn element_unit(&self, k: usize) -> Option<&'static str> {
        const BLOCKS: [[&str; 2]; 2] = [["N/m", "N/rad"], ["N.m/m", "N.m/rad"]];
        match (self.unit, self.dims) {
            (None, [6, 6]) => Some(BLOCKS[k / 6 / 3][k % 6 / 3]),
            _ => self.unit,
        }
    }

    /// Write this output's values for a solve that ended with `solution`
    /// (`Err`: the solve failed with that error, and `fallback` is the
    /// solution whose values the output keeps, if any; NaN without one).
    pub fn read(
        &self,
        ending: Result<&Solution, (&SolveError, Option<&Solution>)>,
        out: &mut [f64],
    ) {
        match (self.source, ending) {
            (Source::Solution(f), Ok(s) | Err((_, Some(s)))) => f(s, out),
            (Source::Solution(_), Err((_, None))) => out.fill(f64::NAN),
            (Source::Ending(f), Ok(_)) => out[0] = f(None),
            (Source::Ending(f), Err((e, _))) => out[0] = f(Some(e)),
        }
    }
}

/// Number of scalar elements of an array of `dims` (1 for a scalar).
pub const fn element_count(dims: &[usize]) -> usize {
    let mut n = 1;
    let mut i = 0;
    while i < dims.len() {
        n *= dims[i];
        i += 1;
    }
    n
}

/// Name of element `k` of an array `name` of `dims`, 1-based.
pub fn element_name(name: &str, dims: &[usize], k: usize) -> String {
    match dims {
        [] => name.to_string(),
        [_] => format!("{name}[{}]", k + 1),
        [_, n] => format!("{name}[{},{}]", k / n + 1, k % n + 1),
        _ => unreachable!("outputs have at most two dimensions"),
    }
}

fn flag(b: bool) -> f64 {
    f64::from(u8::from(b))
}

fn rows<const N: usize>(a: &[[f64; N]], out: &mut [f64]) {
    for (chunk, r) in out.chunks_exact_mut(N).zip(a) {
        chunk.copy_from_slice(r);
    }
}

fn vectors(a: &[nalgebra::Vector3<f64>; LEGS], out: &mut [f64]) {
    for (chunk, v) in out.chunks_exact_mut(3).zip(a) {
        chunk.copy_from_slice(v.as_slice());
    }
}

const fn real(
    name: &'static str,
    group: Group,
    dims: &'static [usize],
    unit: Option<&'static str>,
    description: &'static str,
    read: fn(&Solution, &mut [f64]),
) -> Output {
    Output {
        name,
        kind: Kind::Real,
        group,
        dims,
        unit,
        description,
        source: Source::Solution(read),
        derivative: match group {
            Group::Motion => Derivative::Jacobian,
            _ => Derivative::Undefined,
        },
    }
}

const fn scalar(
    name: &'static str,
    kind: Kind,
    description: &'static str,
    source: Source,
) -> Output {
    Output {
        name,
        kind,
        group: Group::Quality,
        dims: &[],
        unit: None,
        description,
        source,
        derivative: Derivative::Undefined,
    }
}

use Group::{Loads, Motion, Quality};

/// Every output of a solve, in layout order.
pub const OUTPUTS: &[Output] = &[
    real(
        "p",
        Motion,
        &[3],
        Some("m"),
        "platform position p_e (x, y, z), world frame",
        |s, y| y.copy_from_slice(s.pose.position.as_slice()),
    ),
    real(
        "rpy",
        Motion,
        &[3],
        Some("rad"),
        "platform orientation (roll about world x, pitch about world y, yaw about world z), \
         ZYX convention R_e = Rz(yaw) Ry(pitch) Rx(roll)",
        |s, y| y.copy_from_slice(s.rpy().as_slice()),
    ),
    real(
        "quat",
        Motion,
        &[4],
        None,
        "platform orientation R_e as a unit quaternion (w, x, y, z), w >= 0",
        |s, y| y.copy_from_slice(&s.quat()),
    ),
    real(
        "q",
        Motion,
        &[6],
        Some("rad"),
        "motor angles q1 of legs 1-6 about the motor axes (0: crank horizontal, pointing \
         outwards; limits -20 deg .. 90 deg)",
        |s, y| y.copy_from_slice(&s.q),
    ),
    real(
        "tau",
        Motion,
        &[6],
        Some("N.m"),
        "torques of motors 1-6 about their axes a_i = Rm_i e_x holding the cranks in equilibrium",
        |s, y| y.copy_from_slice(&s.tau),
    ),
    real(
        "f_leg",
        Motion,
        &[6, 3],
        Some("N"),
        "force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame",
        |s, y| vectors(&s.f_leg, y),
    ),
    real(
        "q_u",
        Motion,
        &[6, 2],
        Some("rad"),
        "universal-joint angles (q2, q3) of leg i (row i)",
        |s, y| rows(&s.q_u, y),
    ),
    Output {
        derivative: Derivative::Zero,
        ..real(
            "residual_norm",
            Quality,
            &[],
            None,
            "max-norm of the residual of the solve (mixed units m, N, N.m)",
            |s, y| y[0] = s.residual_norm,
        )
    },
    scalar(
        "iterations",
        Kind::Integer,
        "Newton iterations of the solve",
        Source::Solution(|s, y| y[0] = f64::from(s.iterations)),
    ),
    scalar(
        "converged",
        Kind::Boolean,
        "true if the last solve met the tolerance; false: it failed (see failure)",
        Source::Ending(|e| flag(e.is_none())),
    ),
    scalar(
        "stable",
        Kind::Boolean,
        "true if the solution is a stable equilibrium with the motors held: platform \
         stiffness K positive definite and no rod unstable under its end constraints (false \
         when the stability check is off)",
        Source::Solution(|s, y| y[0] = flag(s.stable() == Some(true))),
    ),
    Output {
        unit: Some("N/m"),
        ..real(
            "stability_margin",
            Quality,
            &[],
            None,
            "smallest eigenvalue of the symmetric part of K with rotations scaled by the \
             platform radius t/sqrt(3) (negative: unstable; NaN when the check is off)",
            |s, y| y[0] = s.quality.stability.map_or(f64::NAN, |st| st.margin),
        )
    },
    real(
        "error_estimate",
        Quality,
        &[],
        None,
        "estimated error of the primary outputs (discretisation plus the solver's residual), \
         max-norm: q (rad) for the inverse problem, p (m) and rpy (rad) for the forward problem; \
         at most the parameter accuracy where that is set",
        |s, y| y[0] = s.quality.error_estimate,
    ),
    scalar(
        "branch_changed",
        Kind::Boolean,
        "true if the solve did not continue the branch of the previous solution (a cold \
         restart or a jump of a joint angle by more than 0.5 rad)",
        Source::Solution(|s, y| y[0] = flag(s.quality.branch_changed)),
    ),
    scalar(
        "failure",
        Kind::Enumeration,
        "why the last solve failed: a failure code, 0 if it converged",
        Source::Ending(|e| f64::from(e.map_or(FAILURES[0].code, SolveError::code))),
    ),
    real(
        "K",
        Loads,
        &[6, 6],
        None,
        "platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the \
         external wrench (at the platform origin, world frame) per platform displacement along \
         equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, \
         columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, \
         N.m/rad (rows 4-6); NaN when the stability check is off",
        |s, y| match s.quality.stability {
            Some(st) => {
                for (k, v) in y.iter_mut().enumerate() {
                    *v = st.stiffness[(k / 6, k % 6)];
                }
            }
            None => y.fill(f64::NAN),
        },
    ),
    real(
        "n0",
        Loads,
        &[6, 3],
        Some("N"),
        "base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), \
         world frame",
        |s, y| vectors(&s.base_force, y),
    ),
    real(
        "mz",
        Loads,
        &[6],
        Some("N.m"),
        "base moment magnitude mz of rods 1-6: m_i(0) = mz Rm_i Ry(q2) e_z (world frame)",
        |s, y| {
            for (v, l) in y.iter_mut().zip(s.legs()) {
                *v = l.mz;
            }
        },
    ),
];

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// Index in [`OUTPUTS`] of the output named `name` (panics at compile time
/// in a constant if there is none).
pub const fn index(name: &str) -> usize {
    let mut i = 0;
    while i < OUTPUTS.len() {
        if same(OUTPUTS[i].name, name) {
            return i;
        }
        i += 1;
    }
    panic!("no output of that name")
}

/// Offset of the output named `name` in the flat layout.
pub const fn offset(name: &str) -> usize {
    offset_of_index(index(name))
}

/// Offset of output `i` of [`OUTPUTS`] in the flat layout.
pub const fn offset_of_index(i: usize) -> usize {
    let mut at = 0;
    let mut k = 0;
    while k < i {
        at += OUTPUTS[k].len();
        k += 1;
    }
    at
}

/// Number of values of all outputs.
pub const LEN: usize = offset_of_index(OUTPUTS.len());

const fn motion_len() -> usize {
    let mut n = 0;
    let mut k = 0;
    while k < OUTPUTS.len() && matches!(OUTPUTS[k].group, Group::Motion) {
        n += OUTPUTS[k].len();
        k += 1;
    }
    // The motion rows come first: no motion row after another group.
    while k < OUTPUTS.len() {
        assert!(!matches!(OUTPUTS[k].group, Group::Motion));
        k += 1;
    }
    n
}

/// Number of values of the [`Group::Motion`] outputs, which come first: the
/// rows of the output Jacobian.
pub const MOTION_LEN: usize = motion_len();

/// The flat values of every output for a solve that ended as `ending` (see
/// [`Output::read`]).
pub fn values(ending: Result<&Solution, (&SolveError, Option<&Solution>)>) -> [f64; LEN] {
    let mut y = [0.0; LEN];
    let mut at = 0;
    for o in OUTPUTS {
        o.read(ending, &mut y[at..at + o.len()]);
        at += o.len();
    }
    y
}

/// Rewrite only the outputs that describe how the solve ended
/// ([`Source::Ending`]) in the flat values `y`: a failed solve that keeps
/// the last converged values.
pub fn write_ending(y: &mut [f64; LEN], error: Option<&SolveError>) {
    let mut at = 0;
    for o in OUTPUTS {
        if let Source::Ending(f) = o.source {
            y[at] = f(error);
        }
        at += o.len();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_offsets_ascend() {
        for (i, a) in OUTPUTS.iter().enumerate() {
            assert_eq!(index(a.name), i, "{} is listed twice", a.name);
            assert!(a.dims.len() <= 2 && !a.is_empty());
            if let Source::Ending(_) = a.source {
                assert!(
                    a.dims.is_empty(),
                    "{}: an ending output is a scalar",
                    a.name
                );
            }
        }
        assert_eq!(offset("p"), 0);
        assert_eq!(offset("rpy"), 3);
        assert_eq!(offset("f_leg") + 18, offset("q_u"));
        assert_eq!(LEN, offset("mz") + 6);
    }

    #[test]
    fn motion_outputs_are_the_differentiable_prefix() {
        assert_eq!(MOTION_LEN, offset("residual_norm"));
        for o in OUTPUTS {
            assert_eq!(
                o.group == Group::Motion,
                o.derivative == Derivative::Jacobian,
                "{}",
                o.name
            );
        }
    }

    #[test]
    fn element_names_and_block_units() {
        let k = &OUTPUTS[index("K")];
        assert_eq!(k.element_name(7), "K[2,2]");
        assert_eq!(k.element_unit(0), Some("N/m"));
        assert_eq!(k.element_unit(5), Some("N/rad"));
        assert_eq!(k.element_unit(6 * 3), Some("N.m/m"));
        assert_eq!(k.element_unit(35), Some("N.m/rad"));
        assert_eq!(OUTPUTS[index("q")].element_name(5), "q[6]");
    }
}
