//! Getters and setters of an instance for all three interfaces, through
//! the variable table: a call names variables (FMI 3.0, whole arrays) or
//! elements (FMI 2.0, scalars), resolved to [`Sel`]s; every value
//! reference (and, for setters, every value) is checked before anything
//! is read or changed.

use std::ops::Range;

use super::instance::{Instance, ModelData};
use super::solvers::legs_outside_limits;
use super::state::settable;
use super::status::{FmiError, FmiResult, Outcome, SolveContext};
use super::table::{Bind, Causality, Model, Var, VarType};
use crate::solver::IN_POSE_OR_Q;

/// Elements `range` of a variable: one value reference of a get/set call.
pub(crate) type Sel = (&'static Var, Range<usize>);

/// How value references name variables.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Refs {
    /// FMI 2.0: every value reference is one scalar element.
    Fmi2,
    /// FMI 3.0: every value reference is a whole (array) variable.
    Fmi3,
}

impl Refs {
    fn type_name(self, ty: VarType) -> &'static str {
        match (self, ty) {
            (Refs::Fmi2, VarType::Real) => "fmi2Real",
            (Refs::Fmi2, VarType::Integer | VarType::Enumeration) => "fmi2Integer",
            (Refs::Fmi2, VarType::Boolean) => "fmi2Boolean",
            (Refs::Fmi3, VarType::Real) => "fmi3Float64",
            (Refs::Fmi3, VarType::Integer) => "fmi3Int32",
            (Refs::Fmi3, VarType::Enumeration) => "fmi3Int64",
            (Refs::Fmi3, VarType::Boolean) => "fmi3Boolean",
        }
    }

    /// The accessor type of variables of type `ty`: FMI 2.0 reads and
    /// writes an Enumeration as an Integer (FMI 3.0 as an Int64, its own
    /// accessor).
    fn accessor(self, ty: VarType) -> VarType {
        match (self, ty) {
            (Refs::Fmi2, VarType::Enumeration) => VarType::Integer,
            _ => ty,
        }
    }

    /// The selections of `vrs` in `model`, all of type `ty`.
    pub(crate) fn resolve(
        self,
        model: Model,
        vrs: &[u32],
        ty: VarType,
    ) -> Result<Vec<Sel>, FmiError> {
        vrs.iter()
            .map(|&vr| {
                let sel = match self {
                    Refs::Fmi2 => model.fmi2_element(vr).map(|(v, k)| (v, k..k + 1)),
                    Refs::Fmi3 => model.fmi3_var(vr).map(|v| (v, 0..v.len())),
                };
                sel.filter(|(v, _)| self.accessor(v.ty) == self.accessor(ty))
                    .ok_or(FmiError::UnknownReference {
                        vr,
                        ty: self.type_name(ty),
                    })
            })
            .collect()
    }
}

/// Number of values the selections hold.
pub(crate) fn count(sels: &[Sel]) -> usize {
    sels.iter().map(|(_, r)| r.len()).sum()
}

impl ModelData {
    /// Element `k` of `var` (Integer and Boolean as exact f64).
    pub(crate) fn read(&self, var: &Var, k: usize) -> f64 {
        match var.bind {
            Bind::Input(at) => self.inputs[at + k],
            Bind::Output(at) => self.outputs[at + k],
            Bind::Real(p) => p.get(&self.params, k),
            Bind::MaxIterations => f64::from(self.max_iterations),
            Bind::RodSteps => f64::from(self.rod_steps),
            Bind::LegacyBcs => f64::from(u8::from(self.params.legacy_bcs)),
            Bind::ContinueOnFailure => f64::from(u8::from(self.continue_on_failure)),
            Bind::Time => self.time,
            Bind::DiscardUnstable => f64::from(u8::from(self.discard_unstable)),
        }
    }

    /// Store element `k` of `var` (no checks: the setters and the FMU-state
    /// decoder check first). A changed input marks the outputs dirty.
    pub(crate) fn write(&mut self, var: &Var, k: usize, x: f64) {
        let int = |x: f64| x as i32;
        match var.bind {
            Bind::Input(at) => {
                if self.inputs[at + k].to_bits() != x.to_bits() {
                    self.inputs[at + k] = x;
                    self.dirty = true;
                }
            }
            Bind::Output(at) => self.outputs[at + k] = x,
            Bind::Real(p) => *p.field_mut(&mut self.params, k) = x,
            Bind::MaxIterations => self.max_iterations = int(x),
            Bind::RodSteps => self.rod_steps = int(x),
            Bind::LegacyBcs => self.params.legacy_bcs = x != 0.0,
            Bind::ContinueOnFailure => self.continue_on_failure = x != 0.0,
            Bind::Time => self.time = x,
            Bind::DiscardUnstable => self.discard_unstable = x != 0.0,
        }
    }
}

/// The start values of `var` in `model` (None for outputs): the values of
/// a fresh instance.
pub fn start_values(model: Model, var: &Var) -> Option<Vec<f64>> {
    let d = ModelData::start(model);
    var.has_start()
        .then(|| (0..var.len()).map(|k| d.read(var, k)).collect())
}

impl Instance {
    /// Read the selections into `out` (converted by `conv`), solving first
    /// if an output is read after the inputs changed.
    pub(crate) fn get<T>(
        &mut self,
        sels: &[Sel],
        out: &mut [T],
        conv: impl Fn(f64) -> T,
    ) -> FmiResult {
        if count(sels) != out.len() {
            return Err(FmiError::Invalid(format!(
                "nValues = {}, the value references hold {} values",
                out.len(),
                count(sels)
            )));
        }
        let reads_outputs = sels.iter().any(|(v, _)| v.causality == Causality::Output);
        let outcome = if reads_outputs {
            self.ensure_solved(SolveContext::Read)?
        } else {
            Outcome::Ok
        };
        let values = sels
            .iter()
            .flat_map(|(v, r)| r.clone().map(move |k| (v, k)));
        for (slot, (v, k)) in out.iter_mut().zip(values) {
            *slot = conv(self.data.read(v, k));
        }
        Ok(outcome)
    }

    /// Set the selections to `values`: every variable must be settable in
    /// the current state; non-finite Reals are refused naming the
    /// variable; PcrForward motor angles outside the limits give a warning.
    pub(crate) fn set(&mut self, sels: &[Sel], values: &[f64]) -> FmiResult {
        if count(sels) != values.len() {
            return Err(FmiError::Invalid(format!(
                "nValues = {}, the value references hold {} values",
                values.len(),
                count(sels)
            )));
        }
        let state = self.data.state;
        if let Some((v, r)) = sels.iter().find(|(v, _)| !settable(v, state)) {
            let name = match r.len() {
                1 => v.element_name(r.start),
                _ => v.name.to_string(),
            };
            return Err(FmiError::NotSettable {
                name,
                state: state.name(),
            });
        }
        let elements = || {
            sels.iter()
                .flat_map(|(v, r)| r.clone().map(move |k| (*v, k)))
                .zip(values.iter().copied())
        };
        if let Some(((v, k), x)) = elements().find(|(_, x)| !x.is_finite()) {
            return Err(FmiError::NonFinite {
                name: v.element_name(k),
                value: x,
            });
        }
        for ((v, k), x) in elements() {
            self.data.write(v, k, x);
        }
        self.motor_limit_warning(sels)
    }

    fn motor_limit_warning(&self, sels: &[Sel]) -> FmiResult {
        let sets_q = sels
            .iter()
            .any(|(v, _)| v.causality == Causality::Input && v.name == "q");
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

    /// Get/set of a type without variables (String, and in FMI 3.0 the
    /// other integer and float types, Binary, Clock): only the empty call
    /// succeeds.
    pub(crate) fn no_variables(&self, vrs: &[u32], ty: &'static str) -> FmiResult {
        match vrs.first() {
            None => Ok(Outcome::Ok),
            Some(&vr) => Err(FmiError::UnknownReference { vr, ty }),
        }
    }
}
