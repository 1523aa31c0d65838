//! FMU states of all three interfaces: get/set/free in memory, and their
//! serialization to a self-describing byte blob without pointers.
//!
//! Blob layout (little endian): magic `PCRFMUST`, format version (u32), the
//! interface (u8), the model's GUID or instantiation token for its robot
//! (u16 length + UTF-8; a described robot's FMU has its own), the payload
//! length (u32), the payload, CRC-32 of all bytes before it. A blob of
//! another model, interface, robot or format version, or a corrupt one, is
//! refused.
//!
//! The payload is one [`Payload`] in CBOR: every variable of the table by
//! name (all its elements: inputs, parameters, outputs, time; a variable
//! the blob lacks is an error, so a state can never silently fall back to
//! a default), and the fields of the instance that are no variable (FMI
//! state, the error of the last solve, the solver's warm start as its
//! [`Snapshot`], ...). Its shape, the solver's snapshot included, is that
//! of [`FORMAT_VERSION`]: `fmu_state_shape.json` beside this file records
//! it, and a test fails when the shape changes while the version does not.
//! The set of variables is the table's, which the GUID/token covers: a blob
//! of another table is refused by its GUID.
//! In memory a saved state is a clone of the instance data. Either way a
//! restored state reproduces the outputs, the statuses and the next step
//! bit for bit.

use std::collections::BTreeMap;
use std::ffi::c_void;

use serde::{Deserialize, Serialize};

use super::instance::{Instance, Interface, ModelData};
use super::robot::FmuRobot;
use super::solvers::ModelSolver;
use super::state::FmiState;
use super::status::{FmiError, FmiResult, Outcome};
use super::table::Model;
use crate::rigid::RigidError;
use crate::solver::{Snapshot, SolveError, INPUTS};

/// Marker of a saved state in memory.
pub(crate) const STATE_MAGIC: u64 = 0x5043_525f_5354_4154; // "PCR_STAT"
const BLOB_MAGIC: &[u8; 8] = b"PCRFMUST";
/// Version of the blob format: a new one for every change of the shape of
/// [`Payload`].
pub(crate) const FORMAT_VERSION: u32 = 4;

/// A saved FMU state (`fmi2FMUstate` / `fmi3FMUState` points to one).
#[derive(Clone)]
pub(crate) struct SavedState {
    /// Always [`STATE_MAGIC`].
    pub(crate) magic: u64,
    /// Model the state belongs to.
    pub(crate) model: Model,
    /// Interface the state belongs to.
    pub(crate) interface: Interface,
    /// Robot the state belongs to.
    pub(crate) robot: FmuRobot,
    /// The instance data.
    pub(crate) data: ModelData,
}

impl Instance {
    /// Get an FMU state.
    pub(crate) fn save(&self) -> SavedState {
        let mut data = self.data.clone();
        data.jacobian = None;
        SavedState {
            magic: STATE_MAGIC,
            model: self.model,
            interface: self.interface,
            robot: self.robot.clone(),
            data,
        }
    }

    /// Set an FMU state.
    pub(crate) fn restore(&mut self, s: &SavedState) -> FmiResult {
        if s.magic != STATE_MAGIC
            || s.model != self.model
            || s.interface != self.interface
            || s.robot != self.robot
        {
            return Err(FmiError::BadFmuState(format!(
                "the state is no {:?} state of {}",
                self.interface,
                self.model.identifier()
            )));
        }
        self.data = s.data.clone();
        Ok(Outcome::Ok)
    }
}

/// The saved fields of an instance: the payload of a serialized state, the
/// one description of what a state holds beside the table's variables.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Payload {
    /// Every variable of the table, by name: its elements, row-major.
    variables: BTreeMap<String, Vec<f64>>,
    /// The FMI state.
    state: FmiState,
    /// The error of the last solve, if it failed.
    last_error: Option<SavedError>,
    /// Inputs or parameters changed since the last solve attempt (also set
    /// when the solver is not saved).
    dirty: bool,
    /// Stop time of the experiment, s.
    stop_time: Option<f64>,
    /// End of the last successful step, s.
    last_successful_time: f64,
    /// The slave asked the master to end the simulation.
    terminated: bool,
    /// The solver, when it was built from the current parameters (a
    /// restore builds it anew from them).
    solver: Option<SavedSolver>,
}

/// The solver of a saved state.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SavedSolver {
    /// Inputs of the last converged solve (None before the first).
    solved_inputs: Option<[f64; INPUTS]>,
    /// Its warm start (None before the first converged solve).
    warm: Option<Snapshot>,
}

/// The error of the last solve as a state saves it: the variants of
/// [`SolveError`] (and of its [`RigidError`]) that can follow a solve in
/// this FMU. The errors refused before a solve (non-finite input, bad
/// parameters) are kept as `NoSolution`, which gives the same statuses and
/// failure code (invalid, not a convergence failure).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
enum SavedError {
    NotConverged {
        iterations: u32,
        residual: f64,
    },
    Fold {
        fraction: f64,
    },
    OutOfReach {
        leg: usize,
        distance: f64,
        reach: f64,
    },
    Singular {
        iteration: u32,
    },
    RigidUnreachable {
        leg: usize,
        ratio: f64,
    },
    RigidNotConverged {
        iterations: u32,
        residual: f64,
    },
    RigidSingular,
    WrongSnapshot,
    Unstable {
        margin: f64,
    },
    NoSolution,
}

impl From<&SolveError> for SavedError {
    /// Every variant is listed: a new one must choose its saved form.
    fn from(e: &SolveError) -> Self {
        match *e {
            SolveError::NotConverged {
                iterations,
                residual,
            } => SavedError::NotConverged {
                iterations,
                residual,
            },
            SolveError::Fold { fraction } => SavedError::Fold { fraction },
            SolveError::OutOfReach {
                leg,
                distance,
                reach,
            } => SavedError::OutOfReach {
                leg,
                distance,
                reach,
            },
            SolveError::Singular { iteration } => SavedError::Singular { iteration },
            SolveError::NoInitialGuess(RigidError::Unreachable { leg, ratio }) => {
                SavedError::RigidUnreachable { leg, ratio }
            }
            SolveError::NoInitialGuess(RigidError::NotConverged {
                iterations,
                residual,
            }) => SavedError::RigidNotConverged {
                iterations,
                residual,
            },
            SolveError::NoInitialGuess(RigidError::Singular) => SavedError::RigidSingular,
            SolveError::WrongSnapshot => SavedError::WrongSnapshot,
            SolveError::Unstable { margin } => SavedError::Unstable { margin },
            SolveError::NoSolution | SolveError::NonFiniteInput { .. } | SolveError::Params(_) => {
                SavedError::NoSolution
            }
        }
    }
}

impl From<SavedError> for SolveError {
    fn from(e: SavedError) -> Self {
        match e {
            SavedError::NotConverged {
                iterations,
                residual,
            } => SolveError::NotConverged {
                iterations,
                residual,
            },
            SavedError::Fold { fraction } => SolveError::Fold { fraction },
            SavedError::OutOfReach {
                leg,
                distance,
                reach,
            } => SolveError::OutOfReach {
                leg,
                distance,
                reach,
            },
            SavedError::Singular { iteration } => SolveError::Singular { iteration },
            SavedError::RigidUnreachable { leg, ratio } => {
                SolveError::NoInitialGuess(RigidError::Unreachable { leg, ratio })
            }
            SavedError::RigidNotConverged {
                iterations,
                residual,
            } => SolveError::NoInitialGuess(RigidError::NotConverged {
                iterations,
                residual,
            }),
            SavedError::RigidSingular => SolveError::NoInitialGuess(RigidError::Singular),
            SavedError::WrongSnapshot => SolveError::WrongSnapshot,
            SavedError::Unstable { margin } => SolveError::Unstable { margin },
            SavedError::NoSolution => SolveError::NoSolution,
        }
    }
}

impl Payload {
    /// The saved fields of `d`, an instance of `model`.
    fn of(model: Model, d: &ModelData) -> Self {
        // Every field of the instance data, so that a new one is saved here
        // or said not to be.
        let ModelData {
            state,
            // Variables of the table: saved by name in `variables`.
            params: _,
            max_iterations: _,
            rod_steps: _,
            continue_on_failure: _,
            discard_unstable: _,
            inputs: _,
            outputs: _,
            sensed: _,
            tau_std: _,
            time: _,
            solver,
            solver_params,
            last_error,
            solved_inputs,
            dirty,
            stop_time,
            last_successful_time,
            terminated,
            // A cache, computed again when asked for.
            jacobian: _,
        } = d;
        let fresh_solver = solver.is_some() && *solver_params == d.robot_params().ok();
        Payload {
            variables: model
                .vars()
                .iter()
                .map(|v| {
                    (
                        v.name.to_string(),
                        (0..v.len()).map(|k| d.read(v, k)).collect(),
                    )
                })
                .collect(),
            state: *state,
            last_error: last_error.as_ref().map(SavedError::from),
            dirty: *dirty || !fresh_solver,
            stop_time: *stop_time,
            last_successful_time: *last_successful_time,
            terminated: *terminated,
            solver: solver
                .as_ref()
                .filter(|_| fresh_solver)
                .map(|s| SavedSolver {
                    solved_inputs: *solved_inputs,
                    warm: s.snapshot(),
                }),
        }
    }

    /// The instance data of `model` for `robot` these fields describe.
    fn into_data(self, model: Model, robot: &FmuRobot) -> Result<ModelData, FmiError> {
        let Payload {
            variables,
            state,
            last_error,
            dirty,
            stop_time,
            last_successful_time,
            terminated,
            solver,
        } = self;
        // Every field is read from the blob: the start values are placeholders.
        let mut d = ModelData::start(model, &FmuRobot::Pacoma);
        for v in model.vars() {
            let x = variables
                .get(v.name)
                .ok_or_else(|| bad(&format!("variable `{}` missing", v.name)))?;
            if x.len() != v.len() {
                return Err(bad(&format!(
                    "variable `{}` has {} elements, not {}",
                    v.name,
                    x.len(),
                    v.len()
                )));
            }
            for (k, &x) in x.iter().enumerate() {
                d.write(v, k, x);
            }
        }
        d.state = state;
        d.last_error = last_error.map(SolveError::from);
        d.dirty = dirty;
        d.stop_time = stop_time;
        d.last_successful_time = last_successful_time;
        d.terminated = terminated;
        if let Some(SavedSolver {
            solved_inputs,
            warm,
        }) = solver
        {
            let p = d
                .robot_params()
                .map_err(|e| bad(&format!("parameters: {e}")))?;
            let robot = robot
                .build(p)
                .map_err(|e| bad(&format!("parameters: {e}")))?;
            let mut solver = ModelSolver::new(model, robot);
            if let Some(snap) = &warm {
                solver
                    .restore(snap)
                    .map_err(|e| bad(&format!("the solver state cannot be restored: {e}")))?;
            }
            solver.restore_warm_wrench(&d.sensed);
            d.solved_inputs = solved_inputs;
            d.solver = Some(solver);
            d.solver_params = Some(p);
        }
        Ok(d)
    }
}

fn header(model: Model, interface: Interface, robot: &FmuRobot) -> Vec<u8> {
    let g = robot.token(model, !interface.uses_guid());
    let g = g.as_bytes();
    let mut out = Vec::with_capacity(64);
    out.extend_from_slice(BLOB_MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.push(
        Interface::ALL
            .iter()
            .position(|i| *i == interface)
            .unwrap_or(0) as u8,
    );
    out.extend_from_slice(&(g.len() as u16).to_le_bytes());
    out.extend_from_slice(g);
    out
}

/// Serialize `s`.
pub(crate) fn serialize(s: &SavedState) -> Vec<u8> {
    let mut payload = Vec::new();
    ciborium::into_writer(&Payload::of(s.model, &s.data), &mut payload)
        .expect("CBOR into memory cannot fail");
    let mut out = header(s.model, s.interface, &s.robot);
    out.extend_from_slice(&(payload.len() as u32).to_le_bytes());
    out.extend_from_slice(&payload);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

struct Reader<'a> {
    b: &'a [u8],
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], FmiError> {
        if self.b.len() < n {
            return Err(bad("truncated"));
        }
        let (h, t) = self.b.split_at(n);
        self.b = t;
        Ok(h)
    }

    fn u8(&mut self) -> Result<u8, FmiError> {
        Ok(self.take(1)?[0])
    }

    fn u16(&mut self) -> Result<u16, FmiError> {
        Ok(u16::from_le_bytes([self.u8()?, self.u8()?]))
    }

    fn u32(&mut self) -> Result<u32, FmiError> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
}

fn bad(why: &str) -> FmiError {
    FmiError::BadFmuState(why.to_string())
}

/// Why a blob of format `version` is refused.
fn wrong_version(version: u32) -> FmiError {
    let why = if version < FORMAT_VERSION {
        "an earlier release of this FMU serialized it, in a format this release cannot read; \
         serialize the state again with this release"
    } else {
        "a later release of this FMU serialized it"
    };
    bad(&format!(
        "format version {version}: {why} (this FMU reads version {FORMAT_VERSION})"
    ))
}

/// Check and decode a blob of `model` for `interface` serving `robot`.
pub(crate) fn deserialize(
    model: Model,
    interface: Interface,
    robot: &FmuRobot,
    bytes: &[u8],
) -> Result<SavedState, FmiError> {
    if bytes.len() < 4 {
        return Err(bad("truncated"));
    }
    let (body, crc) = bytes.split_at(bytes.len() - 4);
    let mut r = Reader { b: body };
    if r.take(8)? != BLOB_MAGIC {
        return Err(bad("not a serialized state of this FMU (magic)"));
    }
    let version = r.u32()?;
    if version != FORMAT_VERSION {
        return Err(wrong_version(version));
    }
    let from = Interface::ALL.get(r.u8()? as usize).copied();
    let n = r.u16()? as usize;
    let g = r.take(n)?;
    let want = robot.token(model, !interface.uses_guid());
    if from != Some(interface) || g != want.as_bytes() {
        return Err(bad(&format!(
            "state of {from:?} with GUID/token {}, not of {} ({interface:?}) {want}",
            String::from_utf8_lossy(g),
            model.identifier(),
        )));
    }
    if crc32fast::hash(body).to_le_bytes() != crc {
        return Err(bad("checksum mismatch (corrupt)"));
    }
    let len = r.u32()? as usize;
    let payload = r.take(len)?;
    if !r.b.is_empty() {
        return Err(bad("trailing bytes"));
    }
    let payload: Payload =
        ciborium::from_reader(payload).map_err(|e| bad(&format!("payload: {e}")))?;
    Ok(SavedState {
        magic: STATE_MAGIC,
        model,
        interface,
        robot: robot.clone(),
        data: payload.into_data(model, robot)?,
    })
}

/// The saved state behind the FMU-state pointer `s`, checked by its magic.
///
/// # Safety
/// A non-null `s` must be a state from this FMU that was not freed.
pub(crate) unsafe fn saved<'a>(s: *mut c_void) -> Result<&'a SavedState, FmiError> {
    // SAFETY: non-null states come from Box::into_raw in `put` (caller's duty).
    let st = unsafe { s.cast::<SavedState>().as_ref() }.ok_or(FmiError::Null("FMUstate"))?;
    if st.magic != STATE_MAGIC {
        return Err(FmiError::BadFmuState("not an FMU state of this FMU".into()));
    }
    Ok(st)
}

/// Store `s` in `*slot`, reusing an earlier state there.
///
/// # Safety
/// `*slot` is NULL or a live state of this FMU.
pub(crate) unsafe fn put(slot: &mut *mut c_void, s: SavedState) -> FmiResult {
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(s)).cast();
        return Ok(Outcome::Ok);
    }
    // SAFETY: a non-null `*slot` is a live state (caller's duty).
    unsafe { saved(*slot) }?;
    // SAFETY: checked above to be one of our boxed states, so writable.
    unsafe { *slot.cast::<SavedState>() = s };
    Ok(Outcome::Ok)
}

/// Free `*slot` and set it to NULL (NULL is ignored).
///
/// # Safety
/// `*slot` is NULL or a live state of this FMU, not used afterwards.
pub(crate) unsafe fn free(slot: &mut *mut c_void) -> FmiResult {
    if slot.is_null() {
        return Ok(Outcome::Ok);
    }
    // SAFETY: a live state (caller's duty), checked by its magic.
    unsafe { saved(*slot) }?;
    // SAFETY: the state came from Box::into_raw and is freed only here.
    drop(unsafe { Box::from_raw(slot.cast::<SavedState>()) });
    *slot = std::ptr::null_mut();
    Ok(Outcome::Ok)
}

/// Copy the serialization of `s` into `buf` (which must fit exactly).
pub(crate) fn write_blob(s: &SavedState, buf: &mut [u8]) -> FmiResult {
    let blob = serialize(s);
    if blob.len() != buf.len() {
        return Err(FmiError::Invalid(format!(
            "size = {}, the serialized state has {} bytes",
            buf.len(),
            blob.len()
        )));
    }
    buf.copy_from_slice(&blob);
    Ok(Outcome::Ok)
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;

    use serde_reflection::{ContainerFormat, Format, Registry, Samples, Tracer, TracerConfig};
    use serde_reflection::{Named, VariantFormat};

    use super::*;

    /// The committed record of the shape of [`Payload`] and its format
    /// version.
    const SHAPE_FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/src/fmi/fmu_state_shape.json");

    /// One pass of the tracer over a type.
    type TraceOnce = fn(&mut Tracer, &Samples);

    /// The types traced from the top, by their serde names: the payload,
    /// and the types inside it whose enums it reaches only within an
    /// option, a sequence or a map (which the tracer enters once only).
    const ROOTS: [(&str, TraceOnce); 3] = [
        ("Payload", |t, s| {
            drop(t.trace_type_once::<Payload>(s).expect("traces"))
        }),
        ("Snapshot", |t, s| {
            drop(t.trace_type_once::<Snapshot>(s).expect("traces"))
        }),
        ("SavedError", |t, s| {
            drop(t.trace_type_once::<SavedError>(s).expect("traces"))
        }),
    ];

    /// Trace the roots until every variant of the enums named `enums` is
    /// reached (each pass reaches one more).
    fn trace(enums: &BTreeSet<String>) -> Tracer {
        let samples = Samples::new();
        let mut tracer = Tracer::new(TracerConfig::default());
        loop {
            for (_, root) in ROOTS {
                root(&mut tracer, &samples);
            }
            let mut more = false;
            for name in enums {
                more |= tracer.check_incomplete_enum(name).is_some();
            }
            if !more {
                return tracer;
            }
        }
    }

    /// The container names in `f` outside options, sequences and maps.
    fn direct(f: &Format, out: &mut Vec<String>) {
        match f {
            Format::TypeName(name) => out.push(name.clone()),
            Format::Tuple(fs) => fs.iter().for_each(|f| direct(f, out)),
            Format::TupleArray { content, .. } => direct(content, out),
            _ => {}
        }
    }

    /// The containers that every pass of [`trace`] enters: the roots and
    /// what their fields reach outside options, sequences and maps.
    fn entered(registry: &Registry) -> BTreeSet<String> {
        let mut seen = BTreeSet::new();
        let mut todo: Vec<String> = ROOTS.iter().map(|(n, _)| n.to_string()).collect();
        while let Some(name) = todo.pop() {
            if !seen.insert(name.clone()) {
                continue;
            }
            let fields = |fs: &[Named<Format>], out: &mut Vec<String>| {
                fs.iter().for_each(|f| direct(&f.value, out))
            };
            match &registry[&name] {
                ContainerFormat::UnitStruct => {}
                ContainerFormat::NewTypeStruct(f) => direct(f, &mut todo),
                ContainerFormat::TupleStruct(fs) => fs.iter().for_each(|f| direct(f, &mut todo)),
                ContainerFormat::Struct(fs) => fields(fs, &mut todo),
                ContainerFormat::Enum(variants) => {
                    for v in variants.values() {
                        match &v.value {
                            VariantFormat::NewType(f) => direct(f, &mut todo),
                            VariantFormat::Tuple(fs) => {
                                fs.iter().for_each(|f| direct(f, &mut todo))
                            }
                            VariantFormat::Struct(fs) => fields(fs, &mut todo),
                            _ => {}
                        }
                    }
                }
            }
        }
        seen
    }

    /// The shape of [`Payload`] as serde sees it: every struct, enum and
    /// field inside (the solver's snapshot too), with its format.
    fn shape() -> Registry {
        let mut enums = BTreeSet::new();
        loop {
            let found: BTreeSet<String> = trace(&enums)
                .registry_unchecked()
                .into_iter()
                .filter(|(_, f)| matches!(f, ContainerFormat::Enum(_)))
                .map(|(name, _)| name)
                .collect();
            if found == enums {
                let registry = trace(&enums).registry().expect("every variant traced");
                let entered = entered(&registry);
                for name in &enums {
                    assert!(
                        entered.contains(name),
                        "the enum {name} lies inside an option, a sequence or a map only, \
                         where the tracer sees one of its variants: add the type that holds \
                         it to ROOTS"
                    );
                }
                return registry;
            }
            enums = found;
        }
    }

    fn record() -> serde_json::Value {
        serde_json::json!({ "format_version": FORMAT_VERSION, "shape": shape() })
    }

    #[test]
    fn the_shape_of_a_state_is_that_of_its_format_version() {
        let now = record();
        let text = std::fs::read_to_string(SHAPE_FILE).unwrap_or_default();
        let committed: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
        if committed == now {
            return;
        }
        let version = committed["format_version"].as_u64();
        let rewrite = format!(
            "rewrite {SHAPE_FILE} with `PCR_WRITE_STATE_SHAPE=1 cargo test --lib fmi::fmu_state`"
        );
        let changed = committed["shape"] != now["shape"];
        if changed && version == Some(u64::from(FORMAT_VERSION)) {
            panic!(
                "the shape of a serialized FMU state (Payload in src/fmi/fmu_state.rs, or the \
                 solver's Snapshot inside it) changed while FORMAT_VERSION stayed \
                 {FORMAT_VERSION}: raise FORMAT_VERSION, make sure a blob of the old version is \
                 refused with a clear message (or read), then {rewrite}"
            );
        }
        if std::env::var_os("PCR_WRITE_STATE_SHAPE").is_some() {
            let text = serde_json::to_string_pretty(&now).expect("JSON") + "\n";
            std::fs::write(SHAPE_FILE, text).expect("write the shape record");
            return;
        }
        panic!("FORMAT_VERSION is {FORMAT_VERSION}, {SHAPE_FILE} records version {version:?}: {rewrite}");
    }

    #[test]
    fn the_shape_holds_the_solver_snapshot_and_every_saved_field() {
        let shape = shape();
        let fields = |name: &str| -> Vec<String> {
            match &shape[name] {
                ContainerFormat::Struct(fields) => fields.iter().map(|f| f.name.clone()).collect(),
                other => panic!("{name}: {other:?}"),
            }
        };
        assert!(fields("Snapshot").contains(&"miss".to_string()));
        assert_eq!(
            fields("Payload"),
            [
                "variables",
                "state",
                "last_error",
                "dirty",
                "stop_time",
                "last_successful_time",
                "terminated",
                "solver"
            ]
        );
        match &shape["SavedError"] {
            ContainerFormat::Enum(variants) => assert_eq!(variants.len(), 10),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn every_solve_error_survives_its_saved_form() {
        use crate::model::ParamError;
        let all = [
            SolveError::NotConverged {
                iterations: 7,
                residual: 1e-3,
            },
            SolveError::Fold { fraction: 0.25 },
            SolveError::OutOfReach {
                leg: 2,
                distance: 0.6,
                reach: 0.53,
            },
            SolveError::Singular { iteration: 3 },
            SolveError::NoInitialGuess(RigidError::Unreachable { leg: 4, ratio: 1.5 }),
            SolveError::NoInitialGuess(RigidError::NotConverged {
                iterations: 9,
                residual: 2e-4,
            }),
            SolveError::NoInitialGuess(RigidError::Singular),
            SolveError::WrongSnapshot,
            SolveError::Unstable { margin: -3.0 },
            SolveError::NoSolution,
        ];
        for e in all {
            assert_eq!(SolveError::from(SavedError::from(&e)), e);
        }
        for e in [
            SolveError::NonFiniteInput {
                name: "p[1]",
                value: f64::NAN,
            },
            SolveError::Params(ParamError::NotPositive {
                name: "L",
                value: -1.0,
            }),
        ] {
            assert_eq!(SavedError::from(&e), SavedError::NoSolution);
        }
    }
}
