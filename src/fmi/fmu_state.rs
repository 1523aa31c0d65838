//! FMU states of all three interfaces: get/set/free in memory, and their
//! serialization to a self-describing byte blob without pointers.
//!
//! Blob layout (little endian): magic `PCRFMUST`, format version (u32), the
//! interface (u8), the model's GUID or instantiation token (u16 length +
//! UTF-8), the payload length (u32), the payload (records `name length
//! (u8), name, type tag, value`), CRC-32 of all bytes before it. A blob of
//! another model, interface or format version, or a corrupt one, is refused.
//!
//! The payload has one record per variable of the table (all its elements,
//! by its name: inputs, parameters and outputs; a variable the blob lacks
//! is an error, so a state can never silently fall back to a default), and
//! one per field of the instance that is no variable (FMI state, time,
//! the error of the last solve, the solver's warm start as its
//! [`crate::solver::Snapshot`] in JSON with exact floats, ...). In memory a
//! saved state is a clone of the instance data. Either way a restored state
//! reproduces the outputs, the statuses and the next step bit for bit.

use std::collections::HashMap;

use super::instance::{Instance, Interface, ModelData};
use super::solvers::ModelSolver;
use super::state::FmiState;
use super::status::{FmiError, FmiResult, Outcome};
use super::table::Model;
use super::tokens::token;
use crate::model::Robot;
use crate::rigid::RigidError;
use crate::solver::{Snapshot, SolveError, INPUTS};
use std::ffi::c_void;

/// Marker of a saved state in memory.
pub(crate) const STATE_MAGIC: u64 = 0x5043_525f_5354_4154; // "PCR_STAT"
const BLOB_MAGIC: &[u8; 8] = b"PCRFMUST";
/// Version of the blob format.
pub(crate) const FORMAT_VERSION: u32 = 2;

/// A saved FMU state (`fmi2FMUstate` / `fmi3FMUState` points to one).
#[derive(Clone)]
pub(crate) struct SavedState {
    /// Always [`STATE_MAGIC`].
    pub(crate) magic: u64,
    /// Model the state belongs to.
    pub(crate) model: Model,
    /// Interface the state belongs to.
    pub(crate) interface: Interface,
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
            data,
        }
    }

    /// Set an FMU state.
    pub(crate) fn restore(&mut self, s: &SavedState) -> FmiResult {
        if s.magic != STATE_MAGIC || s.model != self.model || s.interface != self.interface {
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

/// The error of the last solve as numbers: `[tag, fields...]`. Errors that
/// cannot follow a converged solve in this FMU (non-finite input, bad
/// parameters: both refused before a solve) are kept as `NoSolution`, which
/// gives the same statuses and failure code (invalid, not a convergence
/// failure). Every variant is listed: a new one must choose its record.
fn encode_error(e: &SolveError) -> Vec<f64> {
    match *e {
        SolveError::NotConverged {
            iterations,
            residual,
        } => vec![0.0, f64::from(iterations), residual],
        SolveError::Singular { iteration } => vec![1.0, f64::from(iteration)],
        SolveError::NoInitialGuess(RigidError::Unreachable { leg, ratio }) => {
            vec![2.0, leg as f64, ratio]
        }
        SolveError::NoInitialGuess(RigidError::NotConverged {
            iterations,
            residual,
        }) => vec![3.0, f64::from(iterations), residual],
        SolveError::NoInitialGuess(RigidError::Singular) => vec![4.0],
        SolveError::WrongSnapshot => vec![5.0],
        SolveError::Unstable { margin } => vec![7.0, margin],
        SolveError::Fold { fraction } => vec![8.0, fraction],
        SolveError::OutOfReach {
            leg,
            distance,
            reach,
        } => vec![9.0, leg as f64, distance, reach],
        SolveError::NoSolution | SolveError::NonFiniteInput { .. } | SolveError::Params(_) => {
            vec![6.0]
        }
    }
}

fn decode_error(x: &[f64]) -> Result<SolveError, FmiError> {
    let field = |i: usize| x.get(i).copied().ok_or_else(|| bad("last_error"));
    let int = |i: usize| field(i).map(|v| v as u32);
    Ok(match field(0)? as u32 {
        0 => SolveError::NotConverged {
            iterations: int(1)?,
            residual: field(2)?,
        },
        1 => SolveError::Singular { iteration: int(1)? },
        2 => SolveError::NoInitialGuess(RigidError::Unreachable {
            leg: int(1)? as usize,
            ratio: field(2)?,
        }),
        3 => SolveError::NoInitialGuess(RigidError::NotConverged {
            iterations: int(1)?,
            residual: field(2)?,
        }),
        4 => SolveError::NoInitialGuess(RigidError::Singular),
        5 => SolveError::WrongSnapshot,
        6 => SolveError::NoSolution,
        7 => SolveError::Unstable { margin: field(1)? },
        8 => SolveError::Fold {
            fraction: field(1)?,
        },
        9 => SolveError::OutOfReach {
            leg: int(1)? as usize,
            distance: field(2)?,
            reach: field(3)?,
        },
        _ => return Err(bad("last_error")),
    })
}

/// The value of one record, by its type tag.
#[derive(Debug, Clone, PartialEq)]
enum Value {
    /// `f`: one f64.
    Float(f64),
    /// `i`: one i64.
    Int(i64),
    /// `b`: one bool.
    Bool(bool),
    /// `a`: f64 array (u16 length).
    Floats(Vec<f64>),
    /// `s`: bytes (u32 length).
    Bytes(Vec<u8>),
}

#[derive(Default)]
struct Writer(Vec<u8>);

impl Writer {
    fn put(&mut self, name: &str, v: Value) {
        self.0.push(name.len() as u8);
        self.0.extend_from_slice(name.as_bytes());
        match v {
            Value::Float(x) => {
                self.0.push(b'f');
                self.0.extend_from_slice(&x.to_le_bytes());
            }
            Value::Int(x) => {
                self.0.push(b'i');
                self.0.extend_from_slice(&x.to_le_bytes());
            }
            Value::Bool(x) => self.0.extend_from_slice(&[b'b', u8::from(x)]),
            Value::Floats(xs) => {
                self.0.push(b'a');
                self.0.extend_from_slice(&(xs.len() as u16).to_le_bytes());
                for x in xs {
                    self.0.extend_from_slice(&x.to_le_bytes());
                }
            }
            Value::Bytes(bytes) => {
                self.0.push(b's');
                self.0
                    .extend_from_slice(&(bytes.len() as u32).to_le_bytes());
                self.0.extend_from_slice(&bytes);
            }
        }
    }
}

fn header(model: Model, interface: Interface) -> Vec<u8> {
    let g = token(model, !interface.uses_guid()).as_bytes();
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
    let d = &s.data;
    let mut w = Writer::default();
    for v in s.model.vars() {
        w.put(
            v.name,
            Value::Floats((0..v.len()).map(|k| d.read(v, k)).collect()),
        );
    }
    let state = FmiState::ALL
        .iter()
        .position(|x| *x == d.state)
        .unwrap_or(0);
    w.put("state", Value::Int(state as i64));
    let fresh_solver = d.solver.is_some() && d.solver_params == d.robot_params().ok();
    w.put("core", Value::Bool(fresh_solver));
    if let Some(e) = &d.last_error {
        w.put("last_error", Value::Floats(encode_error(e)));
    }
    if let Some(u) = d.solved_inputs.filter(|_| fresh_solver) {
        w.put("solved_inputs", Value::Floats(u.to_vec()));
    }
    let snapshot = d
        .solver
        .as_ref()
        .filter(|_| fresh_solver)
        .and_then(ModelSolver::snapshot);
    if let Some(json) = snapshot.and_then(|s| serde_json::to_vec(&s).ok()) {
        w.put("solver", Value::Bytes(json));
    }
    w.put("dirty", Value::Bool(d.dirty || !fresh_solver));
    if let Some(t) = d.stop_time {
        w.put("stop_time", Value::Float(t));
    }
    w.put("last_successful_time", Value::Float(d.last_successful_time));
    w.put("terminated", Value::Bool(d.terminated));

    let mut out = header(s.model, s.interface);
    out.extend_from_slice(&(w.0.len() as u32).to_le_bytes());
    out.extend_from_slice(&w.0);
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

    fn u64(&mut self) -> Result<u64, FmiError> {
        let mut a = [0u8; 8];
        a.copy_from_slice(self.take(8)?);
        Ok(u64::from_le_bytes(a))
    }
}

fn bad(why: &str) -> FmiError {
    FmiError::BadFmuState(why.to_string())
}

fn records(payload: &[u8]) -> Result<HashMap<String, Value>, FmiError> {
    let mut r = Reader { b: payload };
    let mut map = HashMap::new();
    while !r.b.is_empty() {
        let n = r.u8()? as usize;
        let name = std::str::from_utf8(r.take(n)?).map_err(|_| bad("record name is no UTF-8"))?;
        let v = match r.u8()? {
            b'f' => Value::Float(f64::from_bits(r.u64()?)),
            b'i' => Value::Int(r.u64()? as i64),
            b'b' => Value::Bool(r.u8()? != 0),
            b's' => {
                let len = r.u32()? as usize;
                Value::Bytes(r.take(len)?.to_vec())
            }
            b'a' => {
                let len = r.u16()? as usize;
                Value::Floats(
                    (0..len)
                        .map(|_| r.u64().map(f64::from_bits))
                        .collect::<Result<_, _>>()?,
                )
            }
            _ => return Err(bad("unknown record type")),
        };
        map.insert(name.to_string(), v);
    }
    Ok(map)
}

/// The records of a payload, by name.
struct Records(HashMap<String, Value>);

impl Records {
    fn get(&self, name: &str) -> Result<&Value, FmiError> {
        self.0
            .get(name)
            .ok_or_else(|| bad(&format!("record `{name}` missing")))
    }
    fn float(&self, name: &str) -> Result<f64, FmiError> {
        match self.get(name)? {
            Value::Float(x) => Ok(*x),
            _ => Err(bad(name)),
        }
    }
    fn int(&self, name: &str) -> Result<i64, FmiError> {
        match self.get(name)? {
            Value::Int(x) => Ok(*x),
            _ => Err(bad(name)),
        }
    }
    fn bool(&self, name: &str) -> Result<bool, FmiError> {
        match self.get(name)? {
            Value::Bool(x) => Ok(*x),
            _ => Err(bad(name)),
        }
    }
    fn bytes(&self, name: &str) -> Result<&[u8], FmiError> {
        match self.get(name)? {
            Value::Bytes(x) => Ok(x),
            _ => Err(bad(name)),
        }
    }
    fn floats(&self, name: &str) -> Result<&[f64], FmiError> {
        match self.get(name)? {
            Value::Floats(x) => Ok(x),
            _ => Err(bad(name)),
        }
    }
    fn array<const N: usize>(&self, name: &str) -> Result<[f64; N], FmiError> {
        match self.get(name)? {
            Value::Floats(x) => x.as_slice().try_into().map_err(|_| bad(name)),
            _ => Err(bad(name)),
        }
    }
}

/// Check and decode a blob of `model` for `interface`.
pub(crate) fn deserialize(
    model: Model,
    interface: Interface,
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
        return Err(bad(&format!(
            "format version {version}, this FMU reads version {FORMAT_VERSION}"
        )));
    }
    let from = Interface::ALL.get(r.u8()? as usize).copied();
    let n = r.u16()? as usize;
    let g = r.take(n)?;
    let want = token(model, !interface.uses_guid());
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
    let data = decode(model, &Records(records(payload)?))?;
    Ok(SavedState {
        magic: STATE_MAGIC,
        model,
        interface,
        data,
    })
}

fn decode(model: Model, f: &Records) -> Result<ModelData, FmiError> {
    // Every field is read from the blob: the start values are placeholders.
    let mut d = ModelData::start(model, &super::robot::FmuRobot::Pacoma);
    for v in model.vars() {
        let x = f.floats(v.name)?;
        if x.len() != v.len() {
            return Err(bad(v.name));
        }
        for (k, &x) in x.iter().enumerate() {
            d.write(v, k, x);
        }
    }
    let state = usize::try_from(f.int("state")?).map_err(|_| bad("state"))?;
    d.state = *FmiState::ALL.get(state).ok_or_else(|| bad("state"))?;
    d.last_error = match f.floats("last_error") {
        Ok(x) => Some(decode_error(x)?),
        Err(_) => None,
    };
    d.dirty = f.bool("dirty")?;
    d.stop_time = f.float("stop_time").ok();
    d.last_successful_time = f.float("last_successful_time")?;
    d.terminated = f.bool("terminated")?;
    if f.bool("core")? {
        let p = d
            .robot_params()
            .map_err(|e| bad(&format!("parameters: {e}")))?;
        let robot = Robot::new(p).map_err(|e| bad(&format!("parameters: {e}")))?;
        let mut solver = ModelSolver::new(model, robot);
        if let Ok(json) = f.bytes("solver") {
            let snap: Snapshot =
                serde_json::from_slice(json).map_err(|e| bad(&format!("solver: {e}")))?;
            solver
                .restore(&snap)
                .map_err(|e| bad(&format!("the solver state cannot be restored: {e}")))?;
        }
        d.solved_inputs = f.array::<INPUTS>("solved_inputs").ok();
        d.solver = Some(solver);
        d.solver_params = Some(p);
    }
    Ok(d)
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
