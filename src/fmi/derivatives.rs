//! `fmi2GetDirectionalDerivative` from the core's output Jacobian (implicit
//! function theorem on the converged 42×42 system: one factorisation, no
//! finite differences), and the input/output derivative functions of
//! Co-Simulation (`canInterpolateInputs = false`,
//! `maxOutputDerivativeOrder = 0`: inputs are held constant over a step).
//!
//! Units of `dvUnknown` are output unit per unit of the seed `dvKnown`, e.g.
//! for PcrForward `∂p/∂F` in m/N (the platform compliance).

use super::instance::Instance;
use super::status::{FmiError, FmiResult, Outcome, SolveContext};
use super::variables::{table, Binding, VarType};

impl Instance {
    /// `dvUnknown = (∂unknowns/∂knowns) · dvKnown`; unknowns must be Real
    /// outputs, knowns Real inputs. `residual_norm` has derivative 0. At a
    /// failed solve the derivative is that of the last converged solution
    /// (`fmi2Warning`).
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> FmiResult {
        let t = table(self.model);
        let rows = unknowns
            .iter()
            .map(|&vr| match t.find(vr, VarType::Real).map(|v| v.binding) {
                Some(Binding::Output(k)) => Ok(Some(k)),
                Some(Binding::ResidualNorm) => Ok(None),
                Some(Binding::Quality(_)) => Err(FmiError::Unsupported(format!(
                    "value reference {vr} is a quality output (stability, stiffness, error \
                     estimate, rod base loads): it has no directional derivative"
                ))),
                _ => Err(FmiError::Invalid(format!(
                    "value reference {vr} is no Real output (an unknown of a directional derivative)"
                ))),
            })
            .collect::<Result<Vec<_>, _>>()?;
        let cols = knowns
            .iter()
            .map(|&vr| match t.find(vr, VarType::Real).map(|v| v.binding) {
                Some(Binding::Input(i)) => Ok(i),
                _ => Err(FmiError::Invalid(format!(
                    "value reference {vr} is no Real input (a known of a directional derivative)"
                ))),
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut outcome = self.ensure_solved(SolveContext::Read)?;
        if !self.data.converged {
            outcome = outcome.max(Outcome::Warning);
            self.warn("directional derivative taken at the last converged solution");
        }
        let jac = self.jacobian()?;
        for (out, row) in dv_unknown.iter_mut().zip(&rows) {
            *out = match row {
                Some(r) => cols
                    .iter()
                    .zip(dv_known)
                    .map(|(&c, &dv)| jac[(*r, c)] * dv)
                    .sum(),
                None => 0.0,
            };
        }
        Ok(outcome)
    }

    fn jacobian(&mut self) -> Result<&crate::solver::OutputJacobian, FmiError> {
        if self.data.jacobian.is_none() {
            let core = self.data.core.as_ref().ok_or_else(|| {
                FmiError::Invalid("no solution yet: the robot is not built".into())
            })?;
            let j = core.jacobian().map_err(FmiError::Solve)?;
            self.data.jacobian = Some(Box::new(j));
        }
        self.data
            .jacobian
            .as_deref()
            .ok_or_else(|| FmiError::Invalid("no Jacobian".into()))
    }

    /// `fmi2SetRealInputDerivatives`: refused (`canInterpolateInputs =
    /// false`), except the empty call.
    pub fn set_input_derivatives(&self, vrs: &[u32]) -> FmiResult {
        if vrs.is_empty() {
            return Ok(Outcome::Ok);
        }
        Err(FmiError::Unsupported(
            "input derivatives (canInterpolateInputs = false: inputs are held constant over a step)"
                .into(),
        ))
    }

    /// `fmi2GetRealOutputDerivatives`: refused for any order above
    /// `maxOutputDerivativeOrder = 0`, except the empty call.
    pub fn get_output_derivatives(&self, vrs: &[u32], orders: &[i32]) -> FmiResult {
        match orders.iter().zip(vrs).next() {
            None => Ok(Outcome::Ok),
            Some((order, vr)) => Err(FmiError::Unsupported(format!(
                "output derivative of order {order} of value reference {vr} \
                 (maxOutputDerivativeOrder = 0)"
            ))),
        }
    }
}
