//! Getters and setters of an instance for all three interfaces, through
//! the variable table: a call names variables (FMI 3.0, whole arrays) or
//! elements (FMI 2.0, scalars), resolved to [`Selection`]s; every value
//! reference (and, for setters, every value) is checked before anything
//! is read or changed.

use std::ops::Range;

use super::instance::{Instance, ModelData};
use super::robot::FmuRobot;
use super::state::settable;
use super::status::{FmiError, FmiResult, Outcome, SolveContext};
use super::table::{Binding, Causality, Model, Var, VarType};
use crate::solver::IN_POSE_OR_Q;

/// The elements of a variable that one value reference of a get/set call
/// names.
#[derive(Debug, Clone)]
pub(crate) struct Selection {
    /// The variable.
    pub(crate) var: &'static Var,
    /// Its elements (row-major indices).
    pub(crate) elements: Range<usize>,
}

/// How value references name variables.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Addressing {
    /// Every value reference is one scalar element (FMI 2.0).
    Elements,
    /// Every value reference is a whole (array) variable (FMI 3.0).
    Variables,
}

/// One typed get/set pair of an interface (`fmi2GetReal`/`fmi2SetReal`,
/// `fmi3GetInt64`/`fmi3SetInt64`, ...): the variables it reaches and the
/// conversion of their values (stored as f64, Integer and Boolean exact)
/// to and from its C type `T`.
pub(crate) struct Accessor<T> {
    /// How its value references name variables.
    pub(crate) addressing: Addressing,
    /// The C type, for messages (`fmi2Real`).
    pub(crate) c_type: &'static str,
    /// The variable types it reads and writes (none: String and the other
    /// types without variables).
    pub(crate) types: &'static [VarType],
    /// A stored value as `T`.
    pub(crate) to_c: fn(f64) -> T,
    /// A `T` as stored.
    pub(crate) from_c: fn(T) -> f64,
}

impl<T> Accessor<T> {
    /// An accessor of `types` through the C type `T` named `c_type`.
    pub(crate) const fn new(
        addressing: Addressing,
        c_type: &'static str,
        types: &'static [VarType],
        to_c: fn(f64) -> T,
        from_c: fn(T) -> f64,
    ) -> Self {
        Self {
            addressing,
            c_type,
            types,
            to_c,
            from_c,
        }
    }

    /// The selections of `vrs` in `model` for `robot` (whose FMUs may lack
    /// some of the model's variables, [`FmuRobot::has`]).
    pub(crate) fn resolve(
        &self,
        model: Model,
        robot: &FmuRobot,
        vrs: &[u32],
    ) -> Result<Vec<Selection>, FmiError> {
        vrs.iter()
            .map(|&vr| {
                let selection = match self.addressing {
                    Addressing::Elements => model.fmi2_element(vr).map(|(var, k)| Selection {
                        var,
                        elements: k..k + 1,
                    }),
                    Addressing::Variables => model.fmi3_var(vr).map(|var| Selection {
                        var,
                        elements: 0..var.len(),
                    }),
                };
                selection
                    .filter(|s| self.types.contains(&s.var.ty) && robot.has(s.var))
                    .ok_or(FmiError::UnknownReference {
                        vr,
                        ty: self.c_type,
                    })
            })
            .collect()
    }
}

/// Number of values the selections hold.
pub(crate) fn count(selections: &[Selection]) -> usize {
    selections.iter().map(|s| s.elements.len()).sum()
}

/// Every element of the selections: (variable, element index).
pub(crate) fn elements(
    selections: &[Selection],
) -> impl Iterator<Item = (&'static Var, usize)> + '_ {
    selections
        .iter()
        .flat_map(|s| s.elements.clone().map(move |k| (s.var, k)))
}

impl ModelData {
    /// Element `k` of `var` (Integer and Boolean as exact f64).
    pub(crate) fn read(&self, var: &Var, k: usize) -> f64 {
        match var.binding {
            Binding::Input(at) => self.inputs[at + k],
            Binding::Output(at) => self.outputs[at + k],
            Binding::Real(p) => p.get(&self.params, k),
            Binding::MaxIterations => f64::from(self.max_iterations),
            Binding::RodSteps => f64::from(self.rod_steps),
            Binding::LegacyBcs => f64::from(u8::from(self.params.legacy_bcs)),
            Binding::ContinueOnFailure => f64::from(u8::from(self.continue_on_failure)),
            Binding::Time => self.time,
            Binding::DiscardUnstable => f64::from(u8::from(self.discard_unstable)),
        }
    }

    /// Store element `k` of `var` (no checks: the setters and the FMU-state
    /// decoder check first). A changed input marks the outputs dirty.
    pub(crate) fn write(&mut self, var: &Var, k: usize, x: f64) {
        let int = |x: f64| x as i32;
        match var.binding {
            Binding::Input(at) => {
                if self.inputs[at + k].to_bits() != x.to_bits() {
                    self.inputs[at + k] = x;
                    self.dirty = true;
                }
            }
            Binding::Output(at) => self.outputs[at + k] = x,
            Binding::Real(p) => *p.field_mut(&mut self.params, k) = x,
            Binding::MaxIterations => self.max_iterations = int(x),
            Binding::RodSteps => self.rod_steps = int(x),
            Binding::LegacyBcs => self.params.legacy_bcs = x != 0.0,
            Binding::ContinueOnFailure => self.continue_on_failure = x != 0.0,
            Binding::Time => self.time = x,
            Binding::DiscardUnstable => self.discard_unstable = x != 0.0,
        }
    }
}

/// The start values of a fresh instance of one model for one robot,
/// computed once (for a described robot's PcrForward they take an inverse
/// solve at its home pose).
pub struct StartValues(ModelData);

impl StartValues {
    /// The start values of `model` for `robot`.
    pub fn new(model: Model, robot: &FmuRobot) -> Self {
        Self(ModelData::start(model, robot))
    }

    /// The start values of `var` (None for outputs).
    pub fn of(&self, var: &Var) -> Option<Vec<f64>> {
        var.has_start()
            .then(|| (0..var.len()).map(|k| self.0.read(var, k)).collect())
    }
}

/// The start values of `var` in `model` for `robot` (None for outputs):
/// the values of a fresh instance ([`StartValues`] for many variables).
pub fn start_values(model: Model, robot: &FmuRobot, var: &Var) -> Option<Vec<f64>> {
    StartValues::new(model, robot).of(var)
}

impl Instance {
    /// The values of the variables `vrs` through `accessor` into `out`,
    /// solving first if an output is read after the inputs changed.
    pub(crate) fn get_values<T>(
        &mut self,
        accessor: &Accessor<T>,
        vrs: &[u32],
        out: &mut [T],
    ) -> FmiResult {
        let selections = accessor.resolve(self.model, &self.robot, vrs)?;
        self.get(&selections, out, accessor.to_c)
    }

    /// Set the variables `vrs` to `values` through `accessor`.
    pub(crate) fn set_values<T: Copy>(
        &mut self,
        accessor: &Accessor<T>,
        vrs: &[u32],
        values: &[T],
    ) -> FmiResult {
        let selections = accessor.resolve(self.model, &self.robot, vrs)?;
        let values: Vec<f64> = values.iter().map(|&x| (accessor.from_c)(x)).collect();
        self.set(&selections, &values)
    }

    /// Read the selections into `out` (converted by `conv`), solving first
    /// if an output is read after the inputs changed.
    fn get<T>(&mut self, selections: &[Selection], out: &mut [T], conv: fn(f64) -> T) -> FmiResult {
        if count(selections) != out.len() {
            return Err(FmiError::Invalid(format!(
                "nValues = {}, the value references hold {} values",
                out.len(),
                count(selections)
            )));
        }
        let reads_outputs = selections
            .iter()
            .any(|s| s.var.causality == Causality::Output);
        let outcome = if reads_outputs {
            self.ensure_solved(SolveContext::Read)?
        } else {
            Outcome::Ok
        };
        for (slot, (v, k)) in out.iter_mut().zip(elements(selections)) {
            *slot = conv(self.data.read(v, k));
        }
        Ok(outcome)
    }

    /// Set the selections to `values`: every variable must be settable in
    /// the current state; non-finite Reals are refused naming the
    /// variable; PcrForward motor angles outside the limits give a warning.
    fn set(&mut self, selections: &[Selection], values: &[f64]) -> FmiResult {
        if count(selections) != values.len() {
            return Err(FmiError::Invalid(format!(
                "nValues = {}, the value references hold {} values",
                values.len(),
                count(selections)
            )));
        }
        let state = self.data.state;
        if let Some(s) = selections.iter().find(|s| !settable(s.var, state)) {
            let name = match s.elements.len() {
                1 => s.var.element_name(s.elements.start),
                _ => s.var.name.to_string(),
            };
            return Err(FmiError::NotSettable {
                name,
                state: state.name(),
            });
        }
        let assignments = || elements(selections).zip(values.iter().copied());
        if let Some(((v, k), x)) = assignments().find(|(_, x)| !x.is_finite()) {
            return Err(FmiError::NonFinite {
                name: v.element_name(k),
                value: x,
            });
        }
        for ((v, k), x) in assignments() {
            self.data.write(v, k, x);
        }
        self.motor_limit_warning(selections)
    }

    fn motor_limit_warning(&self, selections: &[Selection]) -> FmiResult {
        let sets_q = selections
            .iter()
            .any(|s| s.var.causality == Causality::Input && s.var.name == "q");
        if self.model != Model::Forward || !sets_q {
            return Ok(Outcome::Ok);
        }
        let q = &self.data.inputs[IN_POSE_OR_Q..IN_POSE_OR_Q + 6];
        let (legs, limits) = self.robot.legs_outside_limits(q);
        if legs.is_empty() {
            return Ok(Outcome::Ok);
        }
        self.warn(&format!(
            "actuator coordinates of legs {legs:?} lie outside {limits} (q = {q:?}); solving anyway"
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
