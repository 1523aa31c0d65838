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
use super::solvers::Core;
use super::state::FmiState;
use super::status::{FmiError, FmiResult, Outcome};
use super::table::Model;
use super::tokens::token;
use crate::model::Robot;
use crate::rigid::RigidError;
use crate::solver::{Snapshot, SolveError, INPUTS};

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

const INTERFACES: [Interface; 3] = [Interface::Fmi2Cs, Interface::Fmi2Me, Interface::Fmi3Cs];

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

/// One record value.
#[derive(Debug, Clone, PartialEq)]
enum Value {
    F(f64),
    I(i64),
    B(bool),
    A(Vec<f64>),
    S(Vec<u8>),
}

#[derive(Default)]
struct Writer(Vec<u8>);

impl Writer {
    fn put(&mut self, name: &str, v: Value) {
        self.0.push(name.len() as u8);
        self.0.extend_from_slice(name.as_bytes());
        match v {
            Value::F(x) => {
                self.0.push(b'f');
                self.0.extend_from_slice(&x.to_le_bytes());
            }
            Value::I(x) => {
                self.0.push(b'i');
                self.0.extend_from_slice(&x.to_le_bytes());
            }
            Value::B(x) => self.0.extend_from_slice(&[b'b', u8::from(x)]),
            Value::A(xs) => {
                self.0.push(b'a');
                self.0.extend_from_slice(&(xs.len() as u16).to_le_bytes());
                for x in xs {
                    self.0.extend_from_slice(&x.to_le_bytes());
                }
            }
            Value::S(bytes) => {
                self.0.push(b's');
                self.0
                    .extend_from_slice(&(bytes.len() as u32).to_le_bytes());
                self.0.extend_from_slice(&bytes);
            }
        }
    }
}

fn header(model: Model, interface: Interface) -> Vec<u8> {
    let g = token(model, interface).as_bytes();
    let mut out = Vec::with_capacity(64);
    out.extend_from_slice(BLOB_MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.push(INTERFACES.iter().position(|i| *i == interface).unwrap_or(0) as u8);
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
            Value::A((0..v.len()).map(|k| d.read(v, k)).collect()),
        );
    }
    let state = FmiState::ALL
        .iter()
        .position(|x| *x == d.state)
        .unwrap_or(0);
    w.put("state", Value::I(state as i64));
    let fresh_core = d.core.is_some() && d.core_params == d.robot_params().ok();
    w.put("core", Value::B(fresh_core));
    if let Some(e) = &d.last_error {
        w.put("last_error", Value::A(encode_error(e)));
    }
    if let Some(u) = d.solved_inputs.filter(|_| fresh_core) {
        w.put("solved_inputs", Value::A(u.to_vec()));
    }
    let snapshot = d
        .core
        .as_ref()
        .filter(|_| fresh_core)
        .and_then(Core::snapshot);
    if let Some(json) = snapshot.and_then(|s| serde_json::to_vec(&s).ok()) {
        w.put("solver", Value::S(json));
    }
    w.put("dirty", Value::B(d.dirty || !fresh_core));
    if let Some(t) = d.stop_time {
        w.put("stop_time", Value::F(t));
    }
    w.put("last_successful_time", Value::F(d.last_successful_time));
    w.put("terminated", Value::B(d.terminated));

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
            b'f' => Value::F(f64::from_bits(r.u64()?)),
            b'i' => Value::I(r.u64()? as i64),
            b'b' => Value::B(r.u8()? != 0),
            b's' => {
                let len = r.u32()? as usize;
                Value::S(r.take(len)?.to_vec())
            }
            b'a' => {
                let len = r.u16()? as usize;
                Value::A(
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

struct Fields(HashMap<String, Value>);

impl Fields {
    fn get(&self, name: &str) -> Result<&Value, FmiError> {
        self.0
            .get(name)
            .ok_or_else(|| bad(&format!("record `{name}` missing")))
    }
    fn f(&self, name: &str) -> Result<f64, FmiError> {
        match self.get(name)? {
            Value::F(x) => Ok(*x),
            _ => Err(bad(name)),
        }
    }
    fn i(&self, name: &str) -> Result<i64, FmiError> {
        match self.get(name)? {
            Value::I(x) => Ok(*x),
            _ => Err(bad(name)),
        }
    }
    fn b(&self, name: &str) -> Result<bool, FmiError> {
        match self.get(name)? {
            Value::B(x) => Ok(*x),
            _ => Err(bad(name)),
        }
    }
    fn s(&self, name: &str) -> Result<&[u8], FmiError> {
        match self.get(name)? {
            Value::S(x) => Ok(x),
            _ => Err(bad(name)),
        }
    }
    fn v(&self, name: &str) -> Result<&[f64], FmiError> {
        match self.get(name)? {
            Value::A(x) => Ok(x),
            _ => Err(bad(name)),
        }
    }
    fn a<const N: usize>(&self, name: &str) -> Result<[f64; N], FmiError> {
        match self.get(name)? {
            Value::A(x) => x.as_slice().try_into().map_err(|_| bad(name)),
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
    let from = INTERFACES.get(r.u8()? as usize).copied();
    let n = r.u16()? as usize;
    let g = r.take(n)?;
    let want = token(model, interface);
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
    let data = decode(model, &Fields(records(payload)?))?;
    Ok(SavedState {
        magic: STATE_MAGIC,
        model,
        interface,
        data,
    })
}

fn decode(model: Model, f: &Fields) -> Result<ModelData, FmiError> {
    let mut d = ModelData::start(model);
    for v in model.vars() {
        let x = f.v(v.name)?;
        if x.len() != v.len() {
            return Err(bad(v.name));
        }
        for (k, &x) in x.iter().enumerate() {
            d.write(v, k, x);
        }
    }
    let state = usize::try_from(f.i("state")?).map_err(|_| bad("state"))?;
    d.state = *FmiState::ALL.get(state).ok_or_else(|| bad("state"))?;
    d.last_error = match f.v("last_error") {
        Ok(x) => Some(decode_error(x)?),
        Err(_) => None,
    };
    d.dirty = f.b("dirty")?;
    d.stop_time = f.f("stop_time").ok();
    d.last_successful_time = f.f("last_successful_time")?;
    d.terminated = f.b("terminated")?;
    if f.b("core")? {
        let p = d
            .robot_params()
            .map_err(|e| bad(&format!("parameters: {e}")))?;
        let robot = Robot::new(p).map_err(|e| bad(&format!("parameters: {e}")))?;
        let mut core = Core::new(model, robot);
        if let Ok(json) = f.s("solver") {
            let snap: Snapshot =
                serde_json::from_slice(json).map_err(|e| bad(&format!("solver: {e}")))?;
            core.restore(&snap)
                .map_err(|e| bad(&format!("the solver state cannot be restored: {e}")))?;
        }
        d.solved_inputs = f.a::<INPUTS>("solved_inputs").ok();
        d.core = Some(core);
        d.core_params = Some(p);
    }
    Ok(d)
}
