//! FMU states: get/set/free in memory, and their serialization to a
//! self-describing byte blob without pointers.
//!
//! Blob layout (little endian): magic `PCRFMUST`, format version (u32), the
//! model GUID (u16 length + UTF-8), the payload length (u32), the payload
//! (records `name length (u8), name, type tag, value`), CRC-32 of all bytes
//! before it. A blob of another model or format version, or a corrupt one,
//! is refused.
//!
//! In memory a saved state is a clone of the instance data, solver warm
//! start included. Serialized, the warm start is the solver's
//! [`crate::solver::Snapshot`] (JSON, exact floats) in the record `solver`.
//! Either way a restored state reproduces the outputs and the next step bit
//! for bit.

use std::collections::HashMap;

use super::core::{Core, QUALITY};
use super::instance::{Instance, ModelData};
use super::model_description::guid;
use super::state::FmiState;
use super::status::{FmiError, FmiResult, Outcome};
use super::variables::{Model, RealParam};
use crate::model::{Robot, RobotParams};
use crate::solver::{Snapshot, INPUTS, OUTPUTS};

/// Marker of a saved state in memory.
pub const STATE_MAGIC: u64 = 0x5043_525f_5354_4154; // "PCR_STAT"
const BLOB_MAGIC: &[u8; 8] = b"PCRFMUST";
/// Version of the blob format.
pub const FORMAT_VERSION: u32 = 2;

/// A saved FMU state (`fmi2FMUstate` points to one).
#[derive(Clone)]
pub struct SavedState {
    /// Always [`STATE_MAGIC`].
    pub magic: u64,
    /// Model the state belongs to.
    pub model: Model,
    /// The instance data.
    pub data: ModelData,
}

impl Instance {
    /// `fmi2GetFMUstate`.
    pub fn save(&self) -> SavedState {
        let mut data = self.data.clone();
        data.jacobian = None;
        SavedState {
            magic: STATE_MAGIC,
            model: self.model,
            data,
        }
    }

    /// `fmi2SetFMUstate`.
    pub fn restore(&mut self, s: &SavedState) -> FmiResult {
        if s.magic != STATE_MAGIC || s.model != self.model {
            return Err(FmiError::BadFmuState(format!(
                "the state is no state of {}",
                self.model.identifier()
            )));
        }
        self.data = s.data.clone();
        Ok(Outcome::Ok)
    }
}

const PARAMS: [(&str, RealParam); 16] = [
    ("b", RealParam::BaseEdge),
    ("D", RealParam::MotorHalfSpacing),
    ("t", RealParam::PlatformEdge),
    ("d", RealParam::JointHalfSpacing),
    ("l1", RealParam::CrankLength),
    ("L", RealParam::RodLength),
    ("r", RealParam::RodRadius),
    ("E", RealParam::YoungsModulus),
    ("nu", RealParam::PoissonRatio),
    ("rho", RealParam::Density),
    ("kappa", RealParam::Precurvature),
    ("m_platform", RealParam::PlatformMass),
    ("gravity[1]", RealParam::Gravity(0)),
    ("gravity[2]", RealParam::Gravity(1)),
    ("gravity[3]", RealParam::Gravity(2)),
    ("tolerance", RealParam::Tolerance),
];

const STATES: [FmiState; 6] = [
    FmiState::Instantiated,
    FmiState::InitializationMode,
    FmiState::StepComplete,
    FmiState::StepFailed,
    FmiState::Terminated,
    FmiState::Error,
];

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

/// Serialize `s` for `fmi2SerializeFMUstate`.
pub fn serialize(s: &SavedState) -> Vec<u8> {
    let d = &s.data;
    let mut w = Writer::default();
    let state = STATES.iter().position(|x| *x == d.state).unwrap_or(0);
    w.put("state", Value::I(state as i64));
    for (name, p) in PARAMS {
        w.put(name, Value::F(p.get(&d.params)));
    }
    w.put("legacy_bcs", Value::B(d.params.legacy_bcs));
    w.put("max_iterations", Value::I(d.max_iterations.into()));
    w.put("rod_steps", Value::I(d.rod_steps.into()));
    w.put("continue_on_failure", Value::B(d.continue_on_failure));
    w.put("discard_unstable", Value::B(d.discard_unstable));
    w.put("inputs", Value::A(d.inputs.to_vec()));
    let fresh_core = d.core.is_some() && d.core_params == d.robot_params().ok();
    w.put("core", Value::B(fresh_core));
    w.put("outputs", Value::A(d.outputs.to_vec()));
    w.put("quality", Value::A(d.quality.to_vec()));
    w.put("iterations", Value::I(d.iterations.into()));
    w.put("residual_norm", Value::F(d.residual_norm));
    w.put("converged", Value::B(d.converged));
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
    w.put("time", Value::F(d.time));
    if let Some(t) = d.stop_time {
        w.put("stop_time", Value::F(t));
    }
    w.put("last_successful_time", Value::F(d.last_successful_time));
    w.put("terminated", Value::B(d.terminated));

    let g = guid(s.model).as_bytes();
    let mut out = Vec::with_capacity(w.0.len() + 64);
    out.extend_from_slice(BLOB_MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(g.len() as u16).to_le_bytes());
    out.extend_from_slice(g);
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
    fn i32(&self, name: &str) -> Result<i32, FmiError> {
        i32::try_from(self.i(name)?).map_err(|_| bad(name))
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
    fn a<const N: usize>(&self, name: &str) -> Result<[f64; N], FmiError> {
        match self.get(name)? {
            Value::A(x) => x.as_slice().try_into().map_err(|_| bad(name)),
            _ => Err(bad(name)),
        }
    }
}

/// Check and decode a blob of `model` (`fmi2DeSerializeFMUstate`).
pub fn deserialize(model: Model, bytes: &[u8]) -> Result<SavedState, FmiError> {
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
    let n = r.u16()? as usize;
    let g = r.take(n)?;
    if g != guid(model).as_bytes() {
        return Err(bad(&format!(
            "state of the model with GUID {}, not of {} {}",
            String::from_utf8_lossy(g),
            model.identifier(),
            guid(model)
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
        data,
    })
}

fn decode(model: Model, f: &Fields) -> Result<ModelData, FmiError> {
    let mut d = ModelData::start(model);
    let state = usize::try_from(f.i("state")?).map_err(|_| bad("state"))?;
    d.state = *STATES.get(state).ok_or_else(|| bad("state"))?;
    let mut params = RobotParams::default();
    for (name, p) in PARAMS {
        *p.field_mut(&mut params) = f.f(name)?;
    }
    params.legacy_bcs = f.b("legacy_bcs")?;
    d.params = params;
    d.max_iterations = f.i32("max_iterations")?;
    d.rod_steps = f.i32("rod_steps")?;
    d.continue_on_failure = f.b("continue_on_failure")?;
    d.discard_unstable = f.b("discard_unstable")?;
    d.inputs = f.a::<INPUTS>("inputs")?;
    d.outputs = f.a::<OUTPUTS>("outputs")?;
    d.quality = f.a::<QUALITY>("quality")?;
    d.iterations = f.i32("iterations")?;
    d.residual_norm = f.f("residual_norm")?;
    d.converged = f.b("converged")?;
    d.dirty = f.b("dirty")?;
    d.time = f.f("time")?;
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
