//! `fmi2Get*` / `fmi2Set*` of an instance: value-reference dispatch through
//! the variable table. Every call checks all its value references (and, for
//! setters, every value) before it reads or changes anything.

use super::core::legs_outside_limits;
use super::instance::Instance;
use super::state::{settable, FmiState};
use super::status::{FmiError, FmiResult, Outcome, SolveContext};
use super::variables::{table, Binding, Causality, Model, VarType, Variable};
use crate::solver::IN_POSE_OR_Q;

fn type_name(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "fmi2Real",
        VarType::Integer => "fmi2Integer",
        VarType::Boolean => "fmi2Boolean",
    }
}

impl Instance {
    fn lookup(&self, vrs: &[u32], ty: VarType) -> Result<Vec<&'static Variable>, FmiError> {
        let t = table(self.model);
        vrs.iter()
            .map(|&vr| {
                t.find(vr, ty).ok_or(FmiError::UnknownReference {
                    vr,
                    ty: type_name(ty),
                })
            })
            .collect()
    }

    /// Read `vrs` into `out` with `f`, solving first if an output is read
    /// after the inputs changed.
    fn read<T>(
        &mut self,
        vrs: &[u32],
        ty: VarType,
        out: &mut [T],
        f: impl Fn(&Self, Binding) -> T,
    ) -> FmiResult {
        let vars = self.lookup(vrs, ty)?;
        let outcome = if self.reads_outputs(vrs, ty) {
            self.ensure_solved(SolveContext::Read)?
        } else {
            Outcome::Ok
        };
        for (slot, v) in out.iter_mut().zip(vars) {
            *slot = f(self, v.binding);
        }
        Ok(outcome)
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> FmiResult {
        self.read(vrs, VarType::Real, out, |s, b| {
            let d = &s.data;
            match b {
                Binding::Input(i) => d.inputs[i],
                Binding::Output(k) => d.outputs[k],
                Binding::ResidualNorm => d.residual_norm,
                Binding::Quality(k) => d.quality[k],
                Binding::Real(p) => p.get(&d.params),
                _ => unreachable!("the table has only these Real bindings"),
            }
        })
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> FmiResult {
        self.read(vrs, VarType::Integer, out, |s, b| match b {
            Binding::Iterations => s.data.iterations,
            Binding::MaxIterations => s.data.max_iterations,
            Binding::RodSteps => s.data.rod_steps,
            _ => unreachable!("the table has only these Integer bindings"),
        })
    }

    /// `fmi2GetBoolean` (`fmi2True` = 1, `fmi2False` = 0).
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> FmiResult {
        self.read(vrs, VarType::Boolean, out, |s, b| {
            i32::from(match b {
                Binding::Converged => s.data.converged,
                Binding::LegacyBcs => s.data.params.legacy_bcs,
                Binding::ContinueOnFailure => s.data.continue_on_failure,
                Binding::DiscardUnstable => s.data.discard_unstable,
                Binding::Quality(k) => s.data.quality[k] != 0.0,
                _ => unreachable!("the table has only these Boolean bindings"),
            })
        })
    }

    /// `fmi2GetString`/`fmi2SetString`: there are no String variables.
    pub fn no_strings(&self, vrs: &[u32]) -> FmiResult {
        match vrs.first() {
            None => Ok(Outcome::Ok),
            Some(&vr) => Err(FmiError::UnknownReference {
                vr,
                ty: "fmi2String",
            }),
        }
    }

    fn check_settable(&self, vars: &[&'static Variable]) -> Result<(), FmiError> {
        let state: FmiState = self.data.state;
        match vars.iter().find(|v| !settable(v, state)) {
            Some(v) => Err(FmiError::NotSettable {
                name: v.name.clone(),
                state: state.name(),
            }),
            None => Ok(()),
        }
    }

    /// `fmi2SetReal`: non-finite values are refused naming the variable;
    /// PcrForward motor angles outside the limits give a warning.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> FmiResult {
        let vars = self.lookup(vrs, VarType::Real)?;
        self.check_settable(&vars)?;
        if let Some((v, x)) = vars.iter().zip(values).find(|(_, x)| !x.is_finite()) {
            return Err(FmiError::NonFinite {
                name: v.name.clone(),
                value: *x,
            });
        }
        for (v, &x) in vars.iter().zip(values) {
            match v.binding {
                Binding::Input(i) => {
                    if self.data.inputs[i].to_bits() != x.to_bits() {
                        self.data.inputs[i] = x;
                        self.data.dirty = true;
                    }
                }
                Binding::Real(p) => *p.field_mut(&mut self.data.params) = x,
                _ => unreachable!("only inputs and parameters are settable"),
            }
        }
        self.motor_limit_warning(&vars)
    }

    fn motor_limit_warning(&self, vars: &[&'static Variable]) -> FmiResult {
        let sets_q = vars
            .iter()
            .any(|v| v.causality == Causality::Input && v.name.starts_with("q["));
        if self.model != Model::Forward || !sets_q {
            return Ok(Outcome::Ok);
        }
        let q = &self.data.inputs[IN_POSE_OR_Q..IN_POSE_OR_Q + 6];
        let legs = legs_outside_limits(q);
        if legs.is_empty() {
            return Ok(Outcome::Ok);
        }
        self.warn(&format!(
            "motor angles of legs {legs:?} lie outside -20 deg .. 90 deg (q = {q:?}); solving anyway"
        ));
        Ok(Outcome::Warning)
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> FmiResult {
        let vars = self.lookup(vrs, VarType::Integer)?;
        self.check_settable(&vars)?;
        for (v, &x) in vars.iter().zip(values) {
            match v.binding {
                Binding::MaxIterations => self.data.max_iterations = x,
                Binding::RodSteps => self.data.rod_steps = x,
                _ => unreachable!("only parameters are settable"),
            }
        }
        Ok(Outcome::Ok)
    }

    /// `fmi2SetBoolean` (any non-zero value is true).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> FmiResult {
        let vars = self.lookup(vrs, VarType::Boolean)?;
        self.check_settable(&vars)?;
        for (v, &x) in vars.iter().zip(values) {
            match v.binding {
                Binding::LegacyBcs => self.data.params.legacy_bcs = x != 0,
                Binding::ContinueOnFailure => self.data.continue_on_failure = x != 0,
                Binding::DiscardUnstable => self.data.discard_unstable = x != 0,
                _ => unreachable!("only parameters are settable"),
            }
        }
        Ok(Outcome::Ok)
    }
}
