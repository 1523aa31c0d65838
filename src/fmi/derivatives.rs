//! Directional and adjoint derivatives from the core's output Jacobian
//! (implicit function theorem on the converged 42×42 system: one
//! factorisation, no finite differences), for all three interfaces, and
//! the refused input/output derivative functions of Co-Simulation
//! (`canInterpolateInputs = false`, `maxOutputDerivativeOrder = 0`: inputs
//! are held constant over a step).
//!
//! Units of a sensitivity are output unit per unit of the seed, e.g. for
//! PcrForward `∂p/∂F` in m/N (the platform compliance).

use super::instance::Instance;
use super::status::{FmiError, FmiResult, Outcome, SolveContext};
use super::table::{Binding, Var, VarType};
use super::values::{count, elements, Accessor, Selection};
use crate::solver::outputs::Derivative;
use crate::solver::OutputJacobian;

/// Which product of the Jacobian `J = ∂unknowns/∂knowns`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Product {
    /// `sensitivity = J · seed` (seed over the knowns).
    Directional,
    /// `sensitivity = Jᵀ · seed` (seed over the unknowns).
    Adjoint,
}

impl Instance {
    /// A product of `J = ∂unknowns/∂knowns`, the value references resolved
    /// through `reals` (the interface's Real accessor): unknowns must be
    /// Real outputs, knowns Real inputs. `residual_norm` has derivative 0.
    /// At a failed solve the derivative is that of the last converged
    /// solution (warning).
    pub(crate) fn derivative(
        &mut self,
        reals: &Accessor<f64>,
        product: Product,
        (unknowns, knowns): (&[u32], &[u32]),
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> FmiResult {
        let unknowns = &reals.resolve(self.model, &self.robot, unknowns)?;
        let knowns = &reals.resolve(self.model, &self.robot, knowns)?;
        if let Some(v) = unknowns
            .iter()
            .map(|s| s.var)
            .find(|v| v.ty == VarType::Real && v.derivative() == Some(Derivative::Undefined))
        {
            return Err(FmiError::Unsupported(format!(
                "`{}` is a quality output (stability, stiffness, error estimate, rod base \
                 loads): it has no directional derivative",
                v.name
            )));
        }
        let rows = map_elements(unknowns, |v, k| match (v.derivative(), v.binding) {
            (Some(Derivative::Jacobian), Binding::Output(at)) => Some(Some(at + k)),
            (Some(Derivative::Zero), _) => Some(None),
            _ => None,
        })
        .map_err(|v| FmiError::Invalid(format!("`{v}` is no Real output (an unknown)")))?;
        let cols = map_elements(knowns, |v, k| match v.binding {
            Binding::Input(at) => Some(at + k),
            _ => None,
        })
        .map_err(|v| FmiError::Invalid(format!("`{v}` is no Real input (a known)")))?;
        let (n_seed, n_sens) = match product {
            Product::Directional => (count(knowns), count(unknowns)),
            Product::Adjoint => (count(unknowns), count(knowns)),
        };
        if seed.len() != n_seed || sensitivity.len() != n_sens {
            return Err(FmiError::Invalid(format!(
                "nSeed = {}, nSensitivity = {}: the variables hold {n_seed} and {n_sens} values",
                seed.len(),
                sensitivity.len()
            )));
        }
        let mut outcome = self.ensure_solved(SolveContext::Read)?;
        if !self.data.converged() {
            outcome = outcome.max(Outcome::Warning);
            self.warn("derivative taken at the last converged solution");
        }
        let jac = self.jacobian()?;
        let entry = |r: &Option<usize>, c: usize| r.map_or(0.0, |r| jac[(r, c)]);
        match product {
            Product::Directional => {
                for (out, r) in sensitivity.iter_mut().zip(&rows) {
                    *out = cols.iter().zip(seed).map(|(&c, &s)| entry(r, c) * s).sum();
                }
            }
            Product::Adjoint => {
                for (out, &c) in sensitivity.iter_mut().zip(&cols) {
                    *out = rows.iter().zip(seed).map(|(r, &s)| entry(r, c) * s).sum();
                }
            }
        }
        Ok(outcome)
    }

    fn jacobian(&mut self) -> Result<&OutputJacobian, FmiError> {
        if self.data.jacobian.is_none() {
            let solver = self.data.solver.as_ref().ok_or_else(|| {
                FmiError::Invalid("no solution yet: the robot is not built".into())
            })?;
            let j = solver.jacobian().map_err(FmiError::Solve)?;
            self.data.jacobian = Some(Box::new(j));
        }
        self.data
            .jacobian
            .as_deref()
            .ok_or_else(|| FmiError::Invalid("no Jacobian".into()))
    }

    /// `fmi2SetRealInputDerivatives`: refused (`canInterpolateInputs =
    /// false`), except the empty call.
    pub(crate) fn set_input_derivatives(&self, vrs: &[u32]) -> FmiResult {
        if vrs.is_empty() {
            return Ok(Outcome::Ok);
        }
        Err(FmiError::Unsupported(
            "input derivatives (canInterpolateInputs = false: inputs are held constant over a step)"
                .into(),
        ))
    }

    /// `fmi2GetRealOutputDerivatives` / `fmi3GetOutputDerivatives`: refused
    /// for any order above `maxOutputDerivativeOrder = 0`, except the empty
    /// call.
    pub(crate) fn get_output_derivatives(&self, vrs: &[u32], orders: &[i32]) -> FmiResult {
        match orders.iter().zip(vrs).next() {
            None => Ok(Outcome::Ok),
            Some((order, vr)) => Err(FmiError::Unsupported(format!(
                "output derivative of order {order} of value reference {vr} \
                 (maxOutputDerivativeOrder = 0)"
            ))),
        }
    }
}

/// The elements of `selections` mapped by `f` (None: the element's name
/// as the error).
fn map_elements<T>(
    selections: &[Selection],
    f: impl Fn(&Var, usize) -> Option<T>,
) -> Result<Vec<T>, String> {
    elements(selections)
        .map(|(v, k)| f(v, k).ok_or_else(|| v.element_name(k)))
        .collect()
}
