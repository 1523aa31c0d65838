//! The one model instance behind an `fmi2Component` or `fmi3Instance`,
//! shared by FMI 2.0 Co-Simulation, FMI 2.0 Model Exchange and FMI 3.0
//! Co-Simulation: its data (everything an FMU state captures), its logger,
//! the life cycle and the lazy solve.
//!
//! Quasi-static semantics: outputs are an algebraic function of the inputs.
//! Setting an input marks the outputs dirty; the first read (or a step, or
//! the exit from initialization mode) solves once, warm from the last
//! converged solution. Time advances in a Co-Simulation step, or by the
//! importer's `fmi2SetTime` in Model Exchange.

use super::logging::{Category, Level, Logger};
use super::robot::FmuRobot;
use super::solvers::ModelSolver;
use super::state::FmiState;
use super::status::{self, FmiError, FmiResult, Outcome, SolveContext};
use super::table::{Model, IN_TAU};
use crate::estimation::wrench::{sensed_offset, SENSED_LEN};
use crate::model::{ParamError, RobotParams, LEGS};
use crate::solver::outputs;
use crate::solver::{
    OutputJacobian, Solution, SolveError, INPUTS, IN_F, IN_M, IN_POSE_OR_Q, IN_RPY,
};

/// Marker at the start of every [`Instance`], checked on each call.
pub(crate) const INSTANCE_MAGIC: u64 = 0x5043_525f_494e_5354; // "PCR_INST"

/// Motor angles `q1` (rad) of the unloaded home pose `p = (0, 0, 0.5)` m,
/// `rpy = 0`, default (PACOMA) parameters: the start values of PcrForward's
/// input `q`, and `PCR_HOME_Q` of the C header `include/pcr.h` (the one
/// definition: the tests in C, Python and shell read it from the header or
/// the model description). `tests/fmi_table.rs` checks that they equal the
/// inverse solution of the home pose.
pub const HOME_Q: [f64; LEGS] = [0.394_959_328_711_836_5; LEGS];

/// Home platform position (m, world frame), PcrInverse's start of `p`.
pub const HOME_P: [f64; 3] = [0.0, 0.0, 0.5];

/// The interface an instance was created for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Interface {
    /// FMI 2.0 Co-Simulation.
    Fmi2Cs,
    /// FMI 2.0 Model Exchange.
    Fmi2Me,
    /// FMI 3.0 Co-Simulation.
    Fmi3Cs,
}

impl Interface {
    /// Every interface, in the order of the serialized FMU state's
    /// interface byte.
    pub(crate) const ALL: [Interface; 3] =
        [Interface::Fmi2Cs, Interface::Fmi2Me, Interface::Fmi3Cs];

    /// Whether the model is identified by its FMI 2.0 GUID (else by its
    /// FMI 3.0 instantiation token).
    pub(crate) fn uses_guid(self) -> bool {
        matches!(self, Interface::Fmi2Cs | Interface::Fmi2Me)
    }

    /// The name of the token in messages.
    pub(crate) fn token_name(self) -> &'static str {
        if self.uses_guid() {
            "GUID"
        } else {
            "instantiation token"
        }
    }

    /// Whether initialization ends in event mode (Model Exchange) rather
    /// than step mode (Co-Simulation).
    pub(crate) fn is_model_exchange(self) -> bool {
        self == Interface::Fmi2Me
    }

    /// Whether a discarded step enters the state stepFailed (FMI 2.0
    /// Co-Simulation; FMI 3.0 stays in step mode).
    pub(crate) fn has_step_failed(self) -> bool {
        self == Interface::Fmi2Cs
    }
}

/// Everything an FMU state holds: the FMI state, parameters, inputs, time,
/// the last converged outputs and the solver with its warm start.
#[derive(Clone)]
pub(crate) struct ModelData {
    /// FMI state.
    pub(crate) state: FmiState,
    /// Real parameters and `legacy_bcs` (the integer fields are below).
    pub(crate) params: RobotParams,
    /// `max_iterations` as set (may be invalid until checked).
    pub(crate) max_iterations: i32,
    /// `rod_steps` as set (may be invalid until checked).
    pub(crate) rod_steps: i32,
    /// `continue_on_failure` (tunable).
    pub(crate) continue_on_failure: bool,
    /// `discard_unstable` (tunable).
    pub(crate) discard_unstable: bool,
    /// Inputs in the solver's `IN_*` layout.
    pub(crate) inputs: [f64; INPUTS],
    /// The solver, built from `solver_params` once the parameters are known.
    pub(crate) solver: Option<ModelSolver>,
    /// Parameters the solver was built from.
    pub(crate) solver_params: Option<RobotParams>,
    /// The outputs in the flat layout of [`outputs`]: the values of the
    /// last converged solution, with `converged` and `failure` of the last
    /// solve.
    pub(crate) outputs: [f64; outputs::LEN],
    /// PcrWrench: the sensing outputs in the flat layout of
    /// [`crate::estimation::wrench::SENSED`], of the last good estimate
    /// with `converged`, `failure`, `ill_conditioned` and `condition` of
    /// the last sensing (NaN in the other models).
    pub(crate) sensed: [f64; SENSED_LEN],
    /// PcrWrench: the efforts' standard deviations (N·m or N), the
    /// parameter `tau_std`.
    pub(crate) tau_std: [f64; LEGS],
    /// Error of the last solve, if it failed.
    pub(crate) last_error: Option<SolveError>,
    /// Inputs of the last converged solve (None before the first).
    pub(crate) solved_inputs: Option<[f64; INPUTS]>,
    /// Inputs (or parameters) changed since the last solve attempt.
    pub(crate) dirty: bool,
    /// Current communication point, s.
    pub(crate) time: f64,
    /// Stop time of `fmi2SetupExperiment`, s.
    pub(crate) stop_time: Option<f64>,
    /// End of the last successful step, s.
    pub(crate) last_successful_time: f64,
    /// The slave asks the master to end the simulation.
    pub(crate) terminated: bool,
    /// Cache of `∂outputs/∂inputs` at the last converged solution.
    pub(crate) jacobian: Option<Box<OutputJacobian>>,
}

impl ModelData {
    /// The data right after `fmi2Instantiate` / `fmi2Reset`: start values
    /// (for a described robot, its home pose and the actuator coordinates
    /// there).
    pub(crate) fn start(model: Model, robot: &FmuRobot) -> Self {
        let params = robot.start_params();
        let mut inputs = [0.0; INPUTS];
        match (model, robot.description()) {
            (Model::Forward, None) => {
                inputs[IN_POSE_OR_Q..IN_POSE_OR_Q + 6].copy_from_slice(&HOME_Q)
            }
            (Model::Inverse, None) => {
                inputs[IN_POSE_OR_Q..IN_POSE_OR_Q + 3].copy_from_slice(&HOME_P)
            }
            (Model::Forward, Some(_)) => {
                inputs[IN_POSE_OR_Q..IN_POSE_OR_Q + 6].copy_from_slice(&home_q(robot, params))
            }
            (Model::Inverse, Some(d)) => {
                inputs[IN_POSE_OR_Q..IN_POSE_OR_Q + 3].copy_from_slice(&d.home.position);
                inputs[IN_RPY..IN_RPY + 3].copy_from_slice(&d.home.rpy);
            }
            (Model::Wrench, _) => {
                let (q, tau) = home_q_tau(robot, params);
                inputs[IN_POSE_OR_Q..IN_POSE_OR_Q + 6].copy_from_slice(&q);
                inputs[IN_TAU..IN_TAU + 6].copy_from_slice(&tau);
            }
        }
        Self {
            state: FmiState::Instantiated,
            params,
            max_iterations: params.max_iterations as i32,
            rod_steps: params.rod_steps as i32,
            continue_on_failure: false,
            discard_unstable: false,
            inputs,
            solver: None,
            solver_params: None,
            outputs: [0.0; outputs::LEN],
            sensed: [f64::NAN; SENSED_LEN],
            tau_std: [0.0; LEGS],
            last_error: None,
            solved_inputs: None,
            dirty: true,
            time: 0.0,
            stop_time: None,
            last_successful_time: 0.0,
            terminated: false,
            jacobian: None,
        }
    }

    /// Whether the last solve converged (the `converged` output).
    pub(crate) fn converged(&self) -> bool {
        self.outputs[outputs::offset("converged")] != 0.0
    }

    /// The complete, checked robot parameters.
    pub(crate) fn robot_params(&self) -> Result<RobotParams, ParamError> {
        let int = |name: &'static str, v: i32| {
            u32::try_from(v).map_err(|_| ParamError::OutOfRange {
                name,
                value: f64::from(v),
                min: 0.0,
                max: f64::from(u32::MAX),
            })
        };
        let p = RobotParams {
            max_iterations: int("max_iterations", self.max_iterations)?,
            rod_steps: int("rod_steps", self.rod_steps)?,
            ..self.params
        };
        p.validate()?;
        Ok(p)
    }
}

/// The actuator coordinates of a described robot at its home pose without
/// load (NaN where the robot does not build or the solve fails: the
/// description was checked when the FMU was made and instantiated).
fn home_q(robot: &FmuRobot, params: RobotParams) -> [f64; LEGS] {
    home_q_tau(robot, params).0
}

/// The actuator coordinates and efforts (N·m or N) of the robot at its
/// home pose without external load (NaN as for [`home_q`]): PcrWrench's
/// start inputs.
fn home_q_tau(robot: &FmuRobot, params: RobotParams) -> ([f64; LEGS], [f64; LEGS]) {
    let nan = ([f64::NAN; LEGS], [f64::NAN; LEGS]);
    let Ok(r) = robot.build(params) else {
        return nan;
    };
    let home = r.home();
    let mut ik = crate::solver::InverseSolver::new(r);
    ik.solve(&home, &crate::model::Wrench::default())
        .map_or(nan, |s| (s.q, s.tau))
}

/// One FMU instance.
pub(crate) struct Instance {
    /// Always [`INSTANCE_MAGIC`].
    pub(crate) magic: u64,
    /// Which FMU.
    pub(crate) model: Model,
    /// Which interface.
    pub(crate) interface: Interface,
    /// The robot it serves.
    pub(crate) robot: FmuRobot,
    /// The importer's logger.
    pub(crate) log: Logger,
    /// The state-carrying data.
    pub(crate) data: ModelData,
}

impl Instance {
    /// A fresh instance of `model` for `interface` serving `robot`.
    pub(crate) fn new(model: Model, interface: Interface, robot: FmuRobot, log: Logger) -> Self {
        Self {
            magic: INSTANCE_MAGIC,
            model,
            interface,
            data: ModelData::start(model, &robot),
            robot,
            log,
        }
    }

    /// Log a warning (also used by the accessors).
    pub(crate) fn warn(&self, message: &str) {
        self.log
            .log(Level::Warning, Category::StatusWarning, message);
    }

    /// `fmi2SetupExperiment` (and the times of `fmi3EnterInitializationMode`):
    /// start and stop time, s.
    pub(crate) fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> FmiResult {
        if !start.is_finite() || stop.is_some_and(|s| !s.is_finite() || s < start) {
            return Err(FmiError::Invalid(format!(
                "startTime = {start}, stopTime = {stop:?}: times must be finite, stop >= start"
            )));
        }
        self.data.time = start;
        self.data.last_successful_time = start;
        self.data.stop_time = stop;
        Ok(Outcome::Ok)
    }

    /// `SetDebugLogging`: switch `categories` (all if empty) on or off.
    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> FmiResult {
        let refs: Vec<&str> = categories.iter().map(String::as_str).collect();
        self.log
            .set(on, &refs)
            .map_err(|n| FmiError::Invalid(format!("unknown log category `{n}`")))?;
        Ok(Outcome::Ok)
    }

    /// Enter initialization mode.
    pub(crate) fn enter_initialization(&mut self) -> FmiResult {
        self.data.state = FmiState::InitializationMode;
        Ok(Outcome::Ok)
    }

    /// Exit initialization mode: build the robot (a bad parameter is an
    /// error naming it; the instance stays in initialization mode) and solve
    /// at the start inputs. Co-Simulation goes to step mode, Model Exchange
    /// to event mode.
    pub(crate) fn exit_initialization(&mut self) -> FmiResult {
        self.ensure_solver()?;
        let outcome = self.ensure_solved(SolveContext::Read)?;
        if !self.data.converged() {
            // Initialization ends only on a solution of the current inputs,
            // whatever an earlier read in initialization mode solved; a
            // retry solves again.
            self.data.dirty = true;
            let e = self.data.last_error.unwrap_or(SolveError::NoSolution);
            return Err(FmiError::InitialSolve(e));
        }
        self.data.state = if self.interface.is_model_exchange() {
            FmiState::EventMode
        } else {
            FmiState::StepMode
        };
        self.data.last_successful_time = self.data.time;
        Ok(outcome)
    }

    /// Terminate.
    pub(crate) fn terminate(&mut self) -> FmiResult {
        self.data.state = FmiState::Terminated;
        Ok(Outcome::Ok)
    }

    /// Reset: back to the start values in state instantiated.
    pub(crate) fn reset(&mut self) -> FmiResult {
        self.data = ModelData::start(self.model, &self.robot);
        Ok(Outcome::Ok)
    }

    /// Build (or rebuild, after a parameter change) the solver.
    fn ensure_solver(&mut self) -> Result<(), FmiError> {
        let p = self.data.robot_params()?;
        if self.data.solver.is_some() && self.data.solver_params == Some(p) {
            return Ok(());
        }
        let robot = self.robot.build(p)?;
        self.data.solver = Some(ModelSolver::new(self.model, robot));
        self.data.solver_params = Some(p);
        self.data.solved_inputs = None;
        self.data.dirty = true;
        Ok(())
    }

    /// Solve if inputs or parameters changed since the last attempt. A
    /// failure keeps the last converged outputs (`converged = false`) and is
    /// mapped by [`status::solve_failure`]; without any converged solution it
    /// is an error.
    pub(crate) fn ensure_solved(&mut self, ctx: SolveContext) -> FmiResult {
        let can_solve = self.data.state.can_solve();
        if can_solve {
            self.ensure_solver()?;
        }
        if !self.data.dirty || !can_solve {
            return Ok(Outcome::Ok);
        }
        self.data.dirty = false;
        self.data.jacobian = None;
        let u = self.data.inputs;
        let tau_std = self.data.tau_std;
        let discard_unstable = self.data.discard_unstable;
        let Some(solver) = self.data.solver.as_mut() else {
            unreachable!("ensure_solver built the solver")
        };
        let before = discard_unstable.then(|| solver.clone());
        match solver.solve(&u, &tau_std) {
            Ok(s) if s.stable() != Some(true) && discard_unstable => {
                if let Some(b) = before {
                    *solver = b;
                }
                self.log_unstable(&s, Level::Discard);
                let margin = s.quality.stability.map_or(f64::NAN, |st| st.margin);
                self.reject(ctx, SolveError::Unstable { margin })
            }
            Ok(s) => Ok(self.accept(s, u)),
            Err(e) => self.reject(ctx, e),
        }
    }

    /// The inputs, named, for log messages.
    fn describe_inputs(&self) -> String {
        let u = &self.data.inputs;
        if self.model == Model::Wrench {
            return format!(
                "q = {:?}, tau = {:?}",
                &u[IN_POSE_OR_Q..IN_POSE_OR_Q + 6],
                &u[IN_TAU..IN_TAU + 6]
            );
        }
        let wrench = format!(
            "F = {:?} N, M = {:?} N.m",
            &u[IN_F..IN_F + 3],
            &u[IN_M..IN_M + 3]
        );
        match self.model {
            Model::Forward => format!("q = {:?} rad, {wrench}", &u[IN_POSE_OR_Q..IN_POSE_OR_Q + 6]),
            Model::Inverse | Model::Wrench => format!(
                "p = {:?} m, rpy = {:?} rad, {wrench}",
                &u[IN_POSE_OR_Q..IN_POSE_OR_Q + 3],
                &u[IN_RPY..IN_RPY + 3]
            ),
        }
    }

    /// Log an unstable solution (kept with a warning, or refused).
    fn log_unstable(&self, s: &Solution, level: Level) {
        let conjugate_points = s.quality.stability.map(|st| st.conjugate_points);
        let rods: Vec<String> = conjugate_points
            .unwrap_or_default()
            .iter()
            .enumerate()
            .filter_map(|(i, c)| c.map(|c| format!("rod {} at s = {c:.4} m", i + 1)))
            .collect();
        let rods = if rods.is_empty() {
            String::new()
        } else {
            format!("; conjugate points: {}", rods.join(", "))
        };
        let (what, cat) = if level == Level::Discard {
            (
                "refused (discard_unstable = true); outputs keep the last stable solution",
                Category::StatusDiscard,
            )
        } else {
            ("returned with stable = false", Category::StatusWarning)
        };
        let msg = format!(
            "t = {}: the equilibrium at {} is unstable with the motors held: stability margin \
             {:.4} N/m{rods}; {what}",
            self.data.time,
            self.describe_inputs(),
            s.quality.stability.map_or(f64::NAN, |st| st.margin),
        );
        self.log.log(level, cat, &msg);
    }

    fn accept(&mut self, s: Solution, u: [f64; INPUTS]) -> Outcome {
        let unstable = s.stable() != Some(true);
        let branch_changed = s.quality.branch_changed;
        if unstable {
            self.log_unstable(&s, Level::Warning);
        }
        if branch_changed {
            self.warn(&format!(
                "t = {}: the solve at {} did not continue the previous solution's branch (a \
                 cold restart or a jump); branch_changed = true",
                self.data.time,
                self.describe_inputs()
            ));
        }
        let quality = status::quality_warning(unstable, branch_changed);
        self.accept_solution(s, u).max(quality)
    }

    fn accept_solution(&mut self, s: Solution, u: [f64; INPUTS]) -> Outcome {
        let d = &mut self.data;
        d.outputs = outputs::values(Ok(&s));
        if let Some((sensed, _)) = d.solver.as_ref().and_then(ModelSolver::sensing) {
            d.sensed = *sensed;
        }
        d.last_error = None;
        d.solved_inputs = Some(u);
        if self.log.enabled(Category::Solver) {
            let msg = format!(
                "t = {}: converged in {} iterations, residual max-norm {:e}",
                d.time, s.iterations, s.residual_norm
            );
            self.log.log(Level::Ok, Category::Solver, &msg);
        }
        if self.model == Model::Inverse {
            let (legs, limits) = self.robot.legs_outside_limits(&s.q);
            if !legs.is_empty() {
                self.warn(&format!(
                    "actuator coordinates of legs {legs:?} lie outside {limits}: q = {:?}",
                    s.q
                ));
                return Outcome::Warning;
            }
        }
        Outcome::Ok
    }

    fn reject(&mut self, ctx: SolveContext, e: SolveError) -> FmiResult {
        self.data.last_error = Some(e);
        outputs::write_ending(&mut self.data.outputs, Some(&e));
        self.write_sensing_ending();
        if self.data.solved_inputs.is_none() {
            // Nothing has converged yet, so there are no outputs to keep: a
            // retried call must solve again (and fail again), not read
            // outputs that were never computed.
            self.data.dirty = true;
            return Err(FmiError::Solve(e));
        }
        let outcome = status::solve_failure(ctx, &e)?;
        self.log_failure(outcome, &e);
        Ok(outcome)
    }

    /// PcrWrench after a failed sensing: the outputs that say how it ended
    /// (`converged`, `failure`, `ill_conditioned`, `condition`) from it,
    /// the others kept from the last good estimate; the sensing error
    /// logged.
    fn write_sensing_ending(&mut self) {
        let Some((sensed, error)) = self.data.solver.as_ref().and_then(ModelSolver::sensing) else {
            return;
        };
        for name in ["converged", "failure", "ill_conditioned", "condition"] {
            let at = sensed_offset(name).expect("a sensing output");
            self.data.sensed[at] = sensed[at];
        }
        if let Some(e) = error {
            let msg = format!("t = {}: wrench sensing failed: {e}", self.data.time);
            self.log.log(Level::Warning, Category::StatusWarning, &msg);
        }
    }

    /// Log a failed solve that left the last converged outputs in place.
    pub(crate) fn log_failure(&self, outcome: Outcome, e: &SolveError) {
        let (st, cat) = match outcome {
            Outcome::Discard => (Level::Discard, Category::StatusDiscard),
            _ => (Level::Warning, Category::StatusWarning),
        };
        let msg = format!(
            "t = {}: solve failed ({e}); outputs keep the last converged values, converged = false",
            self.data.time
        );
        self.log.log(st, cat, &msg);
    }
}
