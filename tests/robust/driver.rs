//! The fuzz driver of the C ABI: an interpreter that turns a byte string
//! into a sequence of fmi2 calls with odd arguments on a small pool of
//! instances, and checks after every call what the FMI 2.0 standard and the
//! FMU's contract promise. The same interpreter runs under libFuzzer
//! (`fuzz/fuzz_targets/fmi_calls.rs`, bytes from the fuzzer) and as a seeded
//! random driver in `cargo test` (bytes from a fixed-seed PRNG).
//!
//! Invariants checked (a violation panics, which libFuzzer reports as a crash
//! and `cargo test` as a failure):
//! - every call returns a valid `fmi2Status`, never `fmi2Fatal`/`fmi2Pending`;
//!   no panic inside the FMU (a panic hook counts even caught ones);
//! - a call the standard's state table forbids in the current state returns
//!   `fmi2Error` and changes nothing; a NULL component gives `fmi2Error`;
//! - every `fmi2Error` of an instance with a logger is logged under
//!   `logStatusError`; every message has a declared category;
//! - well-formed calls in the right state succeed (setup, enter/exit
//!   initialization with default parameters, reset, set inputs, step with the
//!   right time, get, FMU states, serialization of one's own state);
//! - outputs read with `fmi2OK`/`fmi2Warning` are finite;
//! - a blob of the other model, a truncated blob, random bytes, a blob of
//!   another format version are refused with `fmi2Error`;
//! - recovery: after any garbage, `fmi2Reset` and a valid run give outputs
//!   bit-identical to a fresh instance's; without reset, a valid input in
//!   step mode (default parameters) gives the fresh instance's outputs within
//!   the solver tolerance.

use std::collections::HashMap;
use std::ffi::{c_char, c_int, c_void, CString};
use std::ptr;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, Once, OnceLock};

use super::abi::{self, Callbacks, Comp, LogSink, State};
use super::md::{Model, Ty};

// ---------------------------------------------------------------- input ---

/// Bytes consumed front to back; zeros once exhausted.
pub struct Input<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Input<'a> {
    /// Read from `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Self { data, pos: 0 }
    }

    /// Whether every byte was consumed.
    pub fn done(&self) -> bool {
        self.pos >= self.data.len()
    }

    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }

    fn below(&mut self, n: usize) -> usize {
        if n <= 256 {
            self.u8() as usize % n
        } else {
            self.u32() as usize % n
        }
    }

    fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }

    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }

    fn f64_raw(&mut self) -> f64 {
        let mut b = [0u8; 8];
        for x in &mut b {
            *x = self.u8();
        }
        f64::from_le_bytes(b)
    }

    fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| self.u8()).collect()
    }
}

/// Values that break numerical code.
const ODD_F64: [f64; 26] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    -0.5,
    0.49,
    0.2,
    1e-3,
    0.01,
    100.0,
    -100.0,
    1e6,
    1e-300,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    5e-324,
    f64::NAN,
    -f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    std::f64::consts::TAU,
    1e9,
];

const ODD_I32: [c_int; 12] = [
    0,
    1,
    -1,
    2,
    3,
    4,
    8,
    16,
    100_001,
    i32::MAX,
    i32::MIN,
    10_001,
];

/// Integers a fuzzed parameter may take: garbage, and valid values that keep
/// one solve cheap (the valid ranges allow 100,000 rod steps and 10,000
/// iterations, whose solves take seconds: slow, not wrong).
const PARAM_I32: [c_int; 10] = [-1, 0, 3, 4, 8, 16, 20, 100_001, i32::MAX, i32::MIN];

// ------------------------------------------------------------- checking ---

static PANICS: AtomicUsize = AtomicUsize::new(0);

/// Install (once) a panic hook that counts every panic, caught or not, and
/// then runs the default hook.
pub fn install_panic_counter() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let prev = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            PANICS.fetch_add(1, Ordering::SeqCst);
            prev(info);
        }));
    });
}

/// Panics counted so far in this process.
pub fn panics() -> usize {
    PANICS.load(Ordering::SeqCst)
}

/// Counters of one run, for the report.
#[derive(Debug, Default, Clone)]
pub struct Stats {
    /// Executions (byte strings interpreted).
    pub executions: u64,
    /// fmi2 calls made.
    pub calls: u64,
    /// Calls per returned status (OK, Warning, Discard, Error).
    pub by_status: [u64; 4],
    /// Recovery checks done (reset-based, bit-identical).
    pub reset_checks: u64,
    /// Recovery checks without reset (tolerance).
    pub warm_checks: u64,
    /// Warm recoveries that did not converge (allowed: continuation from a
    /// far last-good state may fail; counted and reported).
    pub warm_discards: u64,
    /// Valid blobs of the right model that were refused (their saved
    /// solution could not be rebuilt).
    pub valid_blobs_refused: u64,
    /// Longest execution, ms, and its index.
    pub slowest: (f64, u64),
}

impl Stats {
    /// Add another run's counters.
    pub fn add(&mut self, o: &Stats) {
        self.executions += o.executions;
        self.calls += o.calls;
        for k in 0..4 {
            self.by_status[k] += o.by_status[k];
        }
        self.reset_checks += o.reset_checks;
        self.warm_checks += o.warm_checks;
        self.warm_discards += o.warm_discards;
        self.valid_blobs_refused += o.valid_blobs_refused;
        if o.slowest.0 > self.slowest.0 {
            self.slowest = o.slowest;
        }
    }
}

/// The standard's Co-Simulation states (FMI 2.0, section 4.2.4), as the
/// importer tracks them. `stepInProgress`/`stepCanceled` never occur (no
/// asynchronous steps); `error` is only entered on an internal fault, which
/// the driver reports as a failure first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// After instantiate or reset.
    Instantiated,
    /// Initialization mode.
    Init,
    /// stepComplete.
    Step,
    /// stepFailed (after `fmi2Discard` from `fmi2DoStep`).
    StepFailed,
    /// terminated.
    Terminated,
    /// error (only reachable through a restored state that was saved in it).
    Error,
}

/// Functions, for the state table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum F {
    SetupExperiment,
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    Get,
    Set,
    State,
    DirDer,
    SetInputDer,
    GetOutputDer,
    DoStep,
    CancelStep,
    Status,
    DebugLogging,
}

/// The standard's table: may `f` be called in `p`?
pub fn allowed(f: F, p: Phase) -> bool {
    use Phase::*;
    if p == Error {
        return matches!(
            f,
            F::DebugLogging | F::Reset | F::State | F::Get | F::DirDer | F::GetOutputDer
        );
    }
    match f {
        F::DebugLogging | F::Reset | F::State => true,
        F::SetupExperiment | F::EnterInit => p == Instantiated,
        F::ExitInit => p == Init,
        F::Terminate => matches!(p, Step | StepFailed),
        F::Get | F::DirDer => p != Instantiated,
        F::Set | F::SetInputDer => matches!(p, Instantiated | Init | Step),
        F::GetOutputDer => matches!(p, Step | StepFailed | Terminated),
        F::DoStep => p == Step,
        F::CancelStep => false,
        F::Status => matches!(p, Step | StepFailed | Terminated),
    }
}

// ------------------------------------------------------------ instances ---

struct Inst {
    c: Comp,
    model: Model,
    sink: Box<LogSink>,
    _cb: Box<Callbacks>,
    has_logger: bool,
    phase: Phase,
    /// FMU time as tracked (None: unknown after restoring a state).
    time: Option<f64>,
    /// Stop time of the last successful setup.
    stop: Option<f64>,
    /// A parameter was set (outputs may differ from a default instance's).
    params_changed: bool,
    /// A forged state (checksum made right, content garbage) was restored:
    /// no promise about outputs or steps holds until reset.
    tainted: bool,
    /// fmi2Error messages are switched on (they are unless the importer
    /// switched `logStatusError` off).
    errors_logged: bool,
    /// The stop time is known (unknown after restoring a foreign state).
    stop_known: bool,
    /// Inputs outside the driver's valid sets were accepted.
    inputs_odd: bool,
    /// A solve at such inputs may have converged: the FMU's last converged
    /// solution is no longer one a fresh instance passes through (another
    /// assembly mode may be reached from it), so the warm check is off.
    moved: bool,
    /// Saved states with what the importer knows about them.
    states: Vec<(State, Meta)>,
}

/// What the importer knows about a saved state.
#[derive(Debug, Clone, Copy)]
struct Meta {
    /// Forged, or saved from a tainted instance.
    forged: bool,
    /// FMU time at saving (None: unknown).
    time: Option<f64>,
    /// Stop time at saving.
    stop: Option<f64>,
    /// Whether `stop` is known.
    stop_known: bool,
}

impl Meta {
    const UNKNOWN: Meta = Meta {
        forged: false,
        time: None,
        stop: None,
        stop_known: false,
    };

    fn of(i: &Inst) -> Meta {
        Meta {
            forged: i.tainted,
            time: i.time,
            stop: i.stop,
            stop_known: i.stop_known,
        }
    }
}

/// Interpreter state of one execution.
pub struct World {
    slots: [Option<Inst>; 2],
    blobs: Vec<(Model, Vec<u8>, Meta)>,
    /// Counters.
    pub stats: Stats,
    /// The last calls, for the report of a failure.
    trace: Vec<String>,
    /// Print every call as it is made (replay of one execution).
    pub verbose: bool,
}

const MAX_STATES: usize = 4;
const MAX_BLOBS: usize = 6;
/// Upper bound of operations per execution.
pub const MAX_OPS: usize = 48;

/// Valid inputs (by input name) that any fresh default instance solves:
/// the start values and small moves from them.
fn valid_inputs(model: Model, k: usize) -> Vec<(String, f64)> {
    let starts = model.md().input_starts();
    let offsets: [[f64; 6]; 3] = match model {
        // p[1..3] (m), rpy[1..3] (rad)
        Model::Inverse => [
            [0.0; 6],
            [0.02, -0.01, -0.02, 0.05, -0.03, 0.1],
            [-0.03, 0.02, 0.02, 0.0, 0.08, -0.05],
        ],
        // q[1..6] (rad)
        Model::Forward => [
            [0.0; 6],
            [0.02, -0.01, 0.03, 0.0, -0.02, 0.01],
            [-0.03, 0.02, 0.0, 0.04, 0.01, -0.02],
        ],
    };
    let loads: [[f64; 6]; 3] = [
        [0.0; 6],
        [1.0, -0.5, -2.0, 0.05, 0.0, 0.02],
        [-0.5, 0.8, 1.0, 0.0, -0.03, 0.0],
    ];
    let (mut i_pose, mut i_load) = (0, 0);
    starts
        .into_iter()
        .map(|(name, s)| {
            let v = if name.starts_with('F') || name.starts_with('M') {
                i_load += 1;
                s + loads[k][i_load - 1]
            } else {
                i_pose += 1;
                s + offsets[k][i_pose - 1]
            };
            (name, v)
        })
        .collect()
}

/// Number of valid input sets of [`valid_inputs`].
pub const N_VALID: usize = 3;

fn set_inputs(c: Comp, model: Model, k: usize) -> c_int {
    let inputs = valid_inputs(model, k);
    let md = model.md();
    let vr: Vec<u32> = inputs.iter().map(|(n, _)| md.vr(n)).collect();
    let v: Vec<f64> = inputs.iter().map(|(_, x)| *x).collect();
    // SAFETY: arrays of vr.len() elements, live component.
    unsafe { abi::fmi2SetReal(c, vr.as_ptr(), vr.len(), v.as_ptr()) }
}

/// Everything observable after a solve: Real outputs, `iterations`,
/// `converged`, as bits.
fn observe(c: Comp, model: Model) -> (c_int, Vec<u64>) {
    let md = model.md();
    let vr = md.real_outputs();
    let mut v = vec![0.0f64; vr.len()];
    // SAFETY: arrays of vr.len() elements.
    let s1 = unsafe { abi::fmi2GetReal(c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
    let ivr = [md.vr("iterations")];
    let bvr = [md.vr("converged")];
    let (mut it, mut conv): (c_int, c_int) = (-1, -1);
    // SAFETY: one-element arrays.
    let s2 = unsafe { abi::fmi2GetInteger(c, ivr.as_ptr(), 1, &mut it) };
    // SAFETY: one-element arrays.
    let s3 = unsafe { abi::fmi2GetBoolean(c, bvr.as_ptr(), 1, &mut conv) };
    let mut bits: Vec<u64> = v.iter().map(|x| x.to_bits()).collect();
    bits.push(it as u64);
    bits.push(conv as u64);
    (s1.max(s2).max(s3), bits)
}

/// `converged` as the FMU reports it now (`fmi2GetBoolean`).
fn converged_now(c: Comp, model: Model) -> bool {
    let vr = [model.md().vr("converged")];
    let mut v: c_int = -1;
    // SAFETY: one-element arrays, live component.
    let s = unsafe { abi::fmi2GetBoolean(c, vr.as_ptr(), 1, &mut v) };
    s <= abi::WARNING && v == 1
}

/// The canonical valid run on an instance in state instantiated: setup,
/// initialization with inputs `k1`, a step, inputs `k2`, a step; what is
/// observed after each solve. Panics if a call fails.
fn canonical_run(c: Comp, model: Model, k1: usize, k2: usize) -> Vec<u64> {
    let ok = |s: c_int, what: &str| assert!(s <= abi::WARNING, "canonical run: {what} -> {s}");
    // SAFETY (whole block): live component, valid arguments.
    unsafe {
        ok(abi::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), "setup");
        ok(abi::fmi2EnterInitializationMode(c), "enter");
        ok(set_inputs(c, model, k1), "set k1");
        ok(abi::fmi2ExitInitializationMode(c), "exit");
    }
    let (s, mut all) = observe(c, model);
    ok(s, "observe 1");
    // SAFETY: live component in step mode.
    ok(unsafe { abi::fmi2DoStep(c, 0.0, 0.01, 1) }, "step 1");
    ok(set_inputs(c, model, k2), "set k2");
    // SAFETY: live component in step mode.
    ok(unsafe { abi::fmi2DoStep(c, 0.01, 0.01, 1) }, "step 2");
    let (s, b) = observe(c, model);
    ok(s, "observe 2");
    all.extend(b);
    all
}

/// What a fresh default instance observes on the canonical run (cached).
fn fresh_reference(model: Model, k1: usize, k2: usize) -> Vec<u64> {
    type Cache = Mutex<HashMap<(Model, usize, usize), Vec<u64>>>;
    static CACHE: OnceLock<Cache> = OnceLock::new();
    let cache = CACHE.get_or_init(Default::default);
    if let Some(v) = cache.lock().unwrap().get(&(model, k1, k2)) {
        return v.clone();
    }
    let guid = abi::cstr(&model.md().guid);
    // SAFETY: valid strings; NULL callbacks are allowed.
    let c = unsafe {
        abi::fmi2Instantiate(
            c"ref".as_ptr(),
            abi::CO_SIMULATION,
            guid.as_ptr(),
            ptr::null(),
            ptr::null(),
            0,
            0,
        )
    };
    assert!(!c.is_null(), "reference instance");
    let v = canonical_run(c, model, k1, k2);
    // SAFETY: live component, freed once.
    unsafe { abi::fmi2FreeInstance(c) };
    cache.lock().unwrap().insert((model, k1, k2), v.clone());
    v
}

/// Declared log categories (the same in both models).
fn categories(model: Model) -> &'static [String] {
    static CATS: OnceLock<Vec<String>> = OnceLock::new();
    CATS.get_or_init(|| {
        let path = super::md::root()
            .join("modelDescription")
            .join("fmi2")
            .join(format!("{}.xml", model.id()));
        let text = std::fs::read_to_string(path).expect("model description");
        text.split("<Category")
            .skip(1)
            .filter_map(|s| {
                let s = s.split("name=\"").nth(1)?;
                Some(s.split('"').next()?.to_string())
            })
            .collect()
    })
}

impl Default for World {
    fn default() -> Self {
        Self::new()
    }
}

impl World {
    /// An empty pool.
    pub fn new() -> Self {
        install_panic_counter();
        Self {
            slots: [None, None],
            blobs: Vec::new(),
            stats: Stats::default(),
            trace: Vec::new(),
            verbose: false,
        }
    }

    fn fail(&self, msg: String) -> ! {
        panic!(
            "fuzz invariant violated: {msg}\nlast calls:\n  {}",
            self.trace
                .iter()
                .rev()
                .take(70)
                .rev()
                .cloned()
                .collect::<Vec<_>>()
                .join("\n  ")
        );
    }

    /// Record a call's status and check the common invariants.
    fn status(&mut self, slot: Option<usize>, what: &str, s: c_int) -> c_int {
        self.stats.calls += 1;
        let ph = slot.and_then(|i| self.phase(i));
        self.trace
            .push(format!("[{}:{ph:?}] {what} -> {s}", slot.map_or(9, |i| i)));
        if self.verbose {
            eprintln!("{}", self.trace.last().unwrap());
        }
        if self.trace.len() > 200 {
            self.trace.drain(..100);
        }
        if !(abi::OK..=abi::ERROR).contains(&s) {
            self.fail(format!(
                "{what} returned {s} (no fmi2Status, or Fatal/Pending)"
            ));
        }
        self.stats.by_status[s as usize] += 1;
        if panics() != 0 {
            self.fail(format!("a panic happened inside {what}"));
        }
        if let Some(i) = slot.and_then(|i| self.slots[i].as_ref().map(|_| i)) {
            let inst = self.slots[i].as_ref().unwrap();
            let log = inst.sink.take();
            let model = inst.model;
            let has_logger = inst.has_logger && inst.errors_logged;
            let cats = categories(model);
            for r in &log {
                if r.status != abi::OK {
                    self.trace
                        .push(format!("    log [{}] {}", r.category, r.message));
                }
                if !cats.contains(&r.category) {
                    self.fail(format!("{what}: message under undeclared category {r:?}"));
                }
                if !abi::is_status(r.status) || r.message.is_empty() {
                    self.fail(format!("{what}: bad log record {r:?}"));
                }
            }
            if s == abi::ERROR && has_logger && !log.iter().any(|r| r.category == "logStatusError")
            {
                self.fail(format!("{what} returned fmi2Error without a logged reason"));
            }
        }
        s
    }

    /// After a call that may have solved at odd inputs: did it converge?
    fn note_solve(&mut self, slot: usize, status: c_int) {
        let Some(i) = self.slots[slot].as_ref() else {
            return;
        };
        if !i.inputs_odd || !matches!(i.phase, Phase::Init | Phase::Step) {
            return;
        }
        let moved = status == abi::OK || (status == abi::WARNING && converged_now(i.c, i.model));
        let _ = i.sink.take();
        self.slots[slot].as_mut().unwrap().moved |= moved;
    }

    /// A violation that is a known, reported bug of the FMI layer: fails
    /// unless `PCR_FUZZ_ALLOW` names it (to explore past it).
    fn known_bug(&self, key: &str, msg: &str) {
        let allowed = std::env::var("PCR_FUZZ_ALLOW").unwrap_or_default();
        if !allowed.split(',').any(|k| k == key) {
            self.fail(format!("[{key}] {msg}"));
        }
    }

    fn expect(&self, what: &str, got: c_int, ok: &[c_int]) {
        if !ok.contains(&got) {
            self.fail(format!("{what}: got {got}, expected one of {ok:?}"));
        }
    }

    /// Interpret `data` (one execution) and clean up.
    pub fn run(&mut self, data: &[u8]) {
        self.stats.executions += 1;
        let mut input = Input::new(data);
        let mut ops = 0;
        while !input.done() && ops < MAX_OPS {
            self.op(&mut input);
            ops += 1;
        }
        self.cleanup();
    }

    /// Free every state and instance (as a well-behaved importer does).
    pub fn cleanup(&mut self) {
        for i in 0..2 {
            self.free_slot(i);
        }
        self.blobs.clear();
        self.trace.clear();
    }

    fn free_slot(&mut self, i: usize) {
        if let Some(mut inst) = self.slots[i].take() {
            for (s, _) in inst.states.drain(..) {
                let mut s = s;
                // SAFETY: a live state of this instance.
                let r = unsafe { abi::fmi2FreeFMUstate(inst.c, &mut s) };
                assert_eq!(r, abi::OK, "free own state before fmi2FreeInstance");
            }
            // SAFETY: live component, freed once.
            unsafe { abi::fmi2FreeInstance(inst.c) };
        }
    }

    fn comp(&self, slot: usize) -> Comp {
        self.slots[slot].as_ref().map_or(ptr::null_mut(), |i| i.c)
    }

    fn phase(&self, slot: usize) -> Option<Phase> {
        self.slots[slot].as_ref().map(|i| i.phase)
    }

    fn model(&self, slot: usize) -> Option<Model> {
        self.slots[slot].as_ref().map(|i| i.model)
    }

    fn inst(&mut self, slot: usize) -> &mut Inst {
        self.slots[slot].as_mut().unwrap()
    }

    /// Check the state-table verdict of a call: on an empty slot (NULL
    /// component) or an illegal call, `fmi2Error`. Returns whether the call
    /// was legal on a live instance.
    fn gate(&self, slot: usize, f: F, what: &str, s: c_int) -> bool {
        match self.phase(slot) {
            None => {
                self.expect(&format!("{what} on NULL"), s, &[abi::ERROR]);
                false
            }
            Some(p) if !allowed(f, p) => {
                self.expect(&format!("{what} in {p:?}"), s, &[abi::ERROR]);
                false
            }
            Some(_) => true,
        }
    }

    fn odd_f64(&self, inp: &mut Input, model: Model) -> f64 {
        match inp.below(8) {
            0..=3 => ODD_F64[inp.below(ODD_F64.len())],
            4 => inp.f64_raw(),
            _ => {
                // a valid input value, slightly moved
                let starts = model.md().input_starts();
                let (_, s) = &starts[inp.below(starts.len())];
                s + (inp.u8() as f64 - 128.0) * 1e-3
            }
        }
    }

    fn odd_vr(&self, inp: &mut Input, model: Model) -> u32 {
        let md = model.md();
        match inp.below(6) {
            0..=3 => md.vars[inp.below(md.vars.len())].vr,
            4 => [61, 62, 99, 120, 127, 128, 1000, u32::MAX][inp.below(8)],
            _ => inp.u32(),
        }
    }

    fn model_of(&self, slot: usize, inp: &mut Input) -> Model {
        self.slots[slot]
            .as_ref()
            .map(|i| i.model)
            .unwrap_or(Model::ALL[inp.below(2)])
    }

    // ---------------------------------------------------------- ops ---

    fn op(&mut self, inp: &mut Input) {
        let slot = inp.below(2);
        if self.slots[slot].is_none() && inp.below(8) != 0 {
            return self.op_instantiate(inp, slot, true);
        }
        if inp.below(100) < 40 {
            return self.op_progress(inp, slot);
        }
        match inp.below(24) {
            0 => self.op_instantiate(inp, slot, false),
            1 => self.op_free(inp, slot),
            2 => self.op_setup(inp, slot),
            3 => self.op_enter(slot),
            4 => self.op_exit(slot),
            5 => self.op_terminate(slot),
            6 => self.op_reset(slot),
            7 | 8 => self.op_set_real(inp, slot),
            9 => self.op_get_real(inp, slot),
            10 => self.op_int_bool(inp, slot),
            11 => self.op_string(inp, slot),
            12 | 13 => self.op_do_step(inp, slot),
            14 => self.op_get_state(inp, slot),
            15 => self.op_set_free_state(inp, slot),
            16 => self.op_serialize(inp, slot),
            17 => self.op_deserialize(inp, slot),
            18 => self.op_dir_der(inp, slot),
            19 => self.op_io_derivatives(inp, slot),
            20 => self.op_status(inp, slot),
            21 => self.op_debug_logging(inp, slot),
            22 => self.op_check_reset(inp, slot),
            _ => self.op_check_warm(inp, slot),
        }
    }

    /// The next step of a normal life cycle in the current state (biasing
    /// the random walk towards step mode, where most of the code is).
    fn op_progress(&mut self, inp: &mut Input, slot: usize) {
        let Some(phase) = self.phase(slot) else {
            return self.op_instantiate(inp, slot, true);
        };
        let model = self.model(slot).unwrap();
        let c = self.comp(slot);
        match (phase, inp.below(4)) {
            (Phase::Instantiated, 0) => {
                // SAFETY: live component.
                let r = unsafe { abi::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) };
                let r = self.status(Some(slot), "fmi2SetupExperiment(nice)", r);
                self.expect("fmi2SetupExperiment(nice)", r, &[abi::OK]);
                let i = self.inst(slot);
                (i.time, i.stop, i.stop_known) = (Some(0.0), None, true);
            }
            (Phase::Instantiated, _) => self.op_enter(slot),
            (Phase::Init, 0) | (Phase::Step, 0) => {
                let k = inp.below(N_VALID);
                let r = set_inputs(c, model, k);
                let r = self.status(Some(slot), "fmi2SetReal(valid inputs)", r);
                self.expect("fmi2SetReal(valid inputs)", r, &[abi::OK]);
                self.inst(slot).inputs_odd = false;
            }
            (Phase::Init, _) => self.op_exit(slot),
            (Phase::Step, 1) => self.op_set_real(inp, slot),
            (Phase::Step, 2) => self.op_get_real(inp, slot),
            (Phase::Step, _) => self.op_do_step(inp, slot),
            (Phase::StepFailed, 0) => self.op_terminate(slot),
            (Phase::StepFailed, 1) => self.op_set_free_state(inp, slot),
            (_, _) => self.op_reset(slot),
        }
    }

    fn op_instantiate(&mut self, inp: &mut Input, slot: usize, valid: bool) {
        self.free_slot(slot);
        let model = Model::ALL[inp.below(2)];
        let guid_kind = if valid { 0 } else { inp.below(8) };
        let guid: Option<CString> = match guid_kind {
            0..=2 => Some(abi::cstr(&model.md().guid)),
            3 => None,
            4 => Some(abi::cstr("")),
            5 => {
                let g = &model.md().guid;
                Some(abi::cstr(&g[..g.len() - 1]))
            }
            6 => Some(abi::cstr("{00000000-0000-0000-0000-000000000000}")),
            _ => Some(abi::cstr(&model.md().guid.to_uppercase().replace('{', "("))),
        };
        let ty = match if valid { 5 } else { inp.below(6) } {
            0 => abi::MODEL_EXCHANGE,
            1 => [2, -1, i32::MAX, i32::MIN][inp.below(4)],
            _ => abi::CO_SIMULATION,
        };
        let res: Option<CString> = match inp.below(8) {
            0 => None,
            1 => Some(abi::cstr("")),
            2 => Some(abi::cstr("file:/tmp/pcr%20robust/resources")),
            3 => Some(abi::cstr("file://localhost/tmp/r%C3%A9s/")),
            4 => Some(abi::cstr("http://example.com/x")),
            5 => Some(abi::cstr("file://")),
            6 => Some(abi::cstr("%%%%%ZZ")),
            _ => Some(abi::cstr("file:///tmp/pcr-robust/resources")),
        };
        let name: Option<CString> = match if valid { 5 } else { inp.below(6) } {
            0 => None,
            1 => Some(abi::cstr("")),
            2 => Some(abi::cstr("100% %s %n name")),
            _ => Some(abi::cstr("fuzz")),
        };
        let sink = Box::new(LogSink::default());
        let cb_kind = if valid {
            2 + inp.below(3)
        } else {
            inp.below(5)
        };
        let mut cb = Box::new(abi::callbacks(&sink));
        if cb_kind == 1 {
            cb.logger = None;
        }
        let cbp: *const Callbacks = if cb_kind == 0 { ptr::null() } else { &*cb };
        let has_logger = cb_kind >= 2;
        let (visible, logging_on) = (inp.u8() as c_int - 1, inp.u8() as c_int % 3);
        let p = |s: &Option<CString>| s.as_ref().map_or(ptr::null(), |s| s.as_ptr());
        // SAFETY: NUL-terminated strings or NULL; callbacks struct or NULL.
        let c = unsafe {
            abi::fmi2Instantiate(p(&name), ty, p(&guid), p(&res), cbp, visible, logging_on)
        };
        self.stats.calls += 1;
        self.trace.push(format!(
            "[{slot}] fmi2Instantiate({model:?}, guid#{guid_kind}, type {ty}, cb#{cb_kind}) -> {c:?}"
        ));
        if panics() != 0 {
            self.fail("a panic happened inside fmi2Instantiate".into());
        }
        let log = sink.take();
        if guid_kind <= 2 && ty == abi::MODEL_EXCHANGE {
            // Model Exchange is provided too; this driver models the
            // Co-Simulation state machine, so it frees the instance again.
            if c.is_null() {
                self.fail("fmi2Instantiate refused Model Exchange with a valid GUID".into());
            }
            // SAFETY: `c` came from fmi2Instantiate and is freed once.
            unsafe { abi::fmi2FreeInstance(c) };
            return;
        }
        let valid = guid_kind <= 2 && ty == abi::CO_SIMULATION;
        if !valid {
            if !c.is_null() {
                self.fail("fmi2Instantiate accepted a wrong GUID or type".into());
            }
            if has_logger && !log.iter().any(|r| r.category == "logStatusError") {
                self.fail("fmi2Instantiate refused without a logged reason".into());
            }
            return;
        }
        if c.is_null() {
            self.fail("fmi2Instantiate refused a valid GUID and type".into());
        }
        self.slots[slot] = Some(Inst {
            c,
            model,
            sink,
            _cb: cb,
            has_logger,
            phase: Phase::Instantiated,
            time: Some(0.0),
            stop: None,
            params_changed: false,
            tainted: false,
            errors_logged: true,
            stop_known: true,
            inputs_odd: false,
            moved: false,
            states: Vec::new(),
        });
    }

    fn op_free(&mut self, inp: &mut Input, slot: usize) {
        if inp.u8().is_multiple_of(4) {
            // SAFETY: NULL is ignored by the standard's FMUs.
            unsafe { abi::fmi2FreeInstance(ptr::null_mut()) };
            self.trace.push("fmi2FreeInstance(NULL)".into());
        } else {
            self.trace.push(format!("fmi2FreeInstance(slot {slot})"));
            self.free_slot(slot);
        }
        if panics() != 0 {
            self.fail("a panic happened inside fmi2FreeInstance".into());
        }
    }

    fn op_setup(&mut self, inp: &mut Input, slot: usize) {
        let model = self.model_of(slot, inp);
        let nice = inp.below(3) == 0;
        let (tol_def, tol, start, stop_def, stop) = if nice {
            (1, 1e-6, 0.0, inp.below(2) as c_int, 1e3)
        } else {
            (
                inp.u8() as c_int - 100,
                self.odd_f64(inp, model),
                self.odd_f64(inp, model),
                inp.u8() as c_int % 3,
                self.odd_f64(inp, model),
            )
        };
        let c = self.comp(slot);
        // SAFETY: live component or NULL.
        let s = unsafe { abi::fmi2SetupExperiment(c, tol_def, tol, start, stop_def, stop) };
        let what = format!("fmi2SetupExperiment({tol_def}, {tol}, {start}, {stop_def}, {stop})");
        let s = self.status(Some(slot), &what, s);
        if self.gate(slot, F::SetupExperiment, &what, s) {
            let bad = !start.is_finite() || (stop_def != 0 && (!stop.is_finite() || stop < start));
            if !bad {
                self.expect(&what, s, &[abi::OK]);
            }
            if s == abi::OK {
                let i = self.inst(slot);
                i.time = Some(start);
                i.stop = (stop_def != 0).then_some(stop);
                i.stop_known = true;
            }
        }
    }

    fn op_enter(&mut self, slot: usize) {
        let c = self.comp(slot);
        // SAFETY: live component or NULL.
        let s = unsafe { abi::fmi2EnterInitializationMode(c) };
        let s = self.status(Some(slot), "fmi2EnterInitializationMode", s);
        if self.gate(slot, F::EnterInit, "fmi2EnterInitializationMode", s) {
            self.expect("fmi2EnterInitializationMode", s, &[abi::OK]);
            self.inst(slot).phase = Phase::Init;
        }
    }

    fn op_exit(&mut self, slot: usize) {
        let c = self.comp(slot);
        // SAFETY: live component or NULL.
        let s = unsafe { abi::fmi2ExitInitializationMode(c) };
        let s = self.status(Some(slot), "fmi2ExitInitializationMode", s);
        self.note_solve(slot, s);
        if self.gate(slot, F::ExitInit, "fmi2ExitInitializationMode", s) {
            // bad parameters or unsolvable start inputs: fmi2Error, the
            // instance stays in initialization mode.
            self.expect(
                "fmi2ExitInitializationMode",
                s,
                &[abi::OK, abi::WARNING, abi::ERROR],
            );
            if s <= abi::WARNING {
                self.inst(slot).phase = Phase::Step;
                // step mode starts from a converged solution
                if !self.inst(slot).tainted && !converged_now(c, self.model(slot).unwrap()) {
                    self.known_bug(
                        "exit-init",
                        "fmi2ExitInitializationMode returned OK but converged = false: step \
                         mode without any solution (a retry after a failed exit)",
                    );
                    self.inst(slot).tainted = true;
                }
            }
        }
    }

    fn op_terminate(&mut self, slot: usize) {
        let c = self.comp(slot);
        // SAFETY: live component or NULL.
        let s = unsafe { abi::fmi2Terminate(c) };
        let s = self.status(Some(slot), "fmi2Terminate", s);
        if self.gate(slot, F::Terminate, "fmi2Terminate", s) {
            self.expect("fmi2Terminate", s, &[abi::OK]);
            self.inst(slot).phase = Phase::Terminated;
        }
    }

    fn op_reset(&mut self, slot: usize) {
        let c = self.comp(slot);
        // SAFETY: live component or NULL.
        let s = unsafe { abi::fmi2Reset(c) };
        let s = self.status(Some(slot), "fmi2Reset", s);
        if self.gate(slot, F::Reset, "fmi2Reset", s) {
            self.expect("fmi2Reset", s, &[abi::OK]);
            let i = self.inst(slot);
            i.phase = Phase::Instantiated;
            i.time = Some(0.0);
            i.stop = None;
            i.stop_known = true;
            i.params_changed = false;
            i.tainted = false;
            (i.inputs_odd, i.moved) = (false, false);
        }
    }

    fn odd_count(inp: &mut Input) -> usize {
        match inp.below(10) {
            0 => 0,
            1 => 60 + inp.below(80),
            _ => 1 + inp.below(6),
        }
    }

    fn op_set_real(&mut self, inp: &mut Input, slot: usize) {
        let model = self.model_of(slot, inp);
        let md = model.md();
        let n = Self::odd_count(inp);
        let mut vr: Vec<u32> = Vec::with_capacity(n);
        let mut v: Vec<f64> = Vec::with_capacity(n);
        let all_inputs = inp.below(3) == 0;
        if all_inputs {
            // a whole input vector at once, odd values among valid ones
            for (name, s) in md.input_starts() {
                vr.push(md.vr(&name));
                v.push(if inp.below(4) == 0 {
                    self.odd_f64(inp, model)
                } else {
                    s
                });
            }
        } else {
            for _ in 0..n {
                vr.push(self.odd_vr(inp, model));
                v.push(self.odd_f64(inp, model));
            }
        }
        // The driver keeps parameter magnitudes <= 1e3
        // (`PCR_FUZZ_ALLOW=hang` lifts the bound); a huge but finite
        // geometry (e.g. b = 1e300) is a case of `regressions.rs`.
        let allow_hang = std::env::var("PCR_FUZZ_ALLOW").is_ok_and(|a| a.contains("hang"));
        if !allow_hang {
            for (x, val) in vr.iter().zip(v.iter_mut()) {
                if *x >= 100 && val.is_finite() && val.abs() > 1e3 {
                    *val = val.signum() * 1e3;
                }
            }
        }
        let null = inp.below(12);
        let (pv, pval) = match null {
            0 => (ptr::null(), v.as_ptr()),
            1 => (vr.as_ptr(), ptr::null()),
            _ => (vr.as_ptr(), v.as_ptr()),
        };
        let c = self.comp(slot);
        // SAFETY: arrays of vr.len() elements or NULL.
        let s = unsafe { abi::fmi2SetReal(c, pv, vr.len(), pval) };
        let what = format!("fmi2SetReal({vr:?}, {v:?}, null#{null})");
        let s = self.status(Some(slot), &what, s);
        if !self.gate(slot, F::Set, &what, s) {
            return;
        }
        let p = self.phase(slot).unwrap();
        let vars: Vec<_> = vr
            .iter()
            .map(|&x| md.vars.iter().find(|m| m.vr == x && m.ty == Ty::Real))
            .collect();
        let unknown = vars.iter().any(Option::is_none);
        let settable = vars.iter().flatten().all(|m| {
            m.causality == "input"
                || (m.causality == "parameter" && (p != Phase::Step || m.variability == "tunable"))
        });
        let finite = v.iter().all(|x| x.is_finite());
        if !vr.is_empty() && null < 2 || unknown || !settable || !finite {
            self.expect(&what, s, &[abi::ERROR]);
        } else {
            self.expect(&what, s, &[abi::OK, abi::WARNING]);
            if vars.iter().flatten().any(|m| m.causality == "parameter") {
                self.inst(slot).params_changed = true;
            }
            if vars.iter().flatten().any(|m| m.causality == "input") {
                self.inst(slot).inputs_odd = true;
            }
        }
    }

    fn check_finite_outputs(&self, what: &str, model: Model, vr: &[u32], v: &[f64]) {
        let md = model.md();
        for (x, val) in vr.iter().zip(v) {
            let out = md
                .vars
                .iter()
                .any(|m| m.vr == *x && m.ty == Ty::Real && m.causality == "output");
            if out && !val.is_finite() {
                self.fail(format!("{what}: output {x} = {val} is not finite"));
            }
        }
    }

    fn op_get_real(&mut self, inp: &mut Input, slot: usize) {
        let model = self.model_of(slot, inp);
        let n = Self::odd_count(inp);
        let vr: Vec<u32> = if inp.below(3) == 0 {
            model.md().real_outputs()
        } else {
            (0..n).map(|_| self.odd_vr(inp, model)).collect()
        };
        let mut v = vec![f64::NAN; vr.len()];
        let null = inp.below(12);
        let (pv, pval) = match null {
            0 => (ptr::null(), v.as_mut_ptr()),
            1 => (vr.as_ptr(), ptr::null_mut()),
            _ => (vr.as_ptr(), v.as_mut_ptr()),
        };
        let c = self.comp(slot);
        // SAFETY: arrays of vr.len() elements or NULL.
        let s = unsafe { abi::fmi2GetReal(c, pv, vr.len(), pval) };
        let what = format!("fmi2GetReal({vr:?}, null#{null})");
        let s = self.status(Some(slot), &what, s);
        self.note_solve(slot, s);
        if !self.gate(slot, F::Get, &what, s) {
            return;
        }
        let md = model.md();
        let known = vr
            .iter()
            .all(|&x| md.vars.iter().any(|m| m.vr == x && m.ty == Ty::Real));
        let (p, tainted) = (self.phase(slot).unwrap(), self.inst(slot).tainted);
        if !known || (!vr.is_empty() && null < 2) {
            self.expect(&what, s, &[abi::ERROR]);
        } else if p == Phase::Init || tainted {
            // in initialization mode a read of outputs solves; with bad
            // parameters or no solution yet that is an error
            self.expect(&what, s, &[abi::OK, abi::WARNING, abi::ERROR]);
            let reads_outputs = vr.iter().any(|x| model.md().real_outputs().contains(x));
            if s == abi::OK && reads_outputs && !tainted && !converged_now(c, model) {
                self.known_bug(
                    "init-read",
                    "fmi2GetReal of outputs in initialization mode returned OK with \
                     converged = false: values that were never computed (a retry after a \
                     failed read)",
                );
                self.inst(slot).tainted = true;
            }
        } else {
            // a read that triggers a failed solve warns; never Discard
            self.expect(&what, s, &[abi::OK, abi::WARNING]);
            self.check_finite_outputs(&what, model, &vr, &v);
        }
    }

    fn op_int_bool(&mut self, inp: &mut Input, slot: usize) {
        let model = self.model_of(slot, inp);
        let md = model.md();
        let boolean = inp.bool();
        let set = inp.bool();
        let ty = if boolean { Ty::Boolean } else { Ty::Integer };
        let n = Self::odd_count(inp);
        let vr: Vec<u32> = (0..n).map(|_| self.odd_vr(inp, model)).collect();
        let mut v: Vec<c_int> = (0..n)
            .map(|_| {
                if boolean {
                    [0, 1, 2, -1, 255][inp.below(5)]
                } else if inp.bool() {
                    PARAM_I32[inp.below(PARAM_I32.len())]
                } else {
                    ODD_I32[inp.below(ODD_I32.len())]
                }
            })
            .collect();
        // keep fuzzed runs fast: never set rod_steps / max_iterations to a
        // valid but expensive value
        for (x, val) in vr.iter().zip(v.iter_mut()) {
            let costly = (17..=100_000).contains(val) || *val == 10_001;
            if !boolean && (*x == md.vr("rod_steps") || *x == md.vr("max_iterations")) && costly {
                *val = 16;
            }
        }
        let null = inp.below(12);
        let c = self.comp(slot);
        let (pv, pval) = match null {
            0 => (ptr::null(), v.as_mut_ptr()),
            1 => (vr.as_ptr(), ptr::null_mut()),
            _ => (vr.as_ptr(), v.as_mut_ptr()),
        };
        // SAFETY: arrays of vr.len() elements or NULL.
        let s = unsafe {
            match (boolean, set) {
                (false, false) => abi::fmi2GetInteger(c, pv, n, pval),
                (false, true) => abi::fmi2SetInteger(c, pv, n, pval),
                (true, false) => abi::fmi2GetBoolean(c, pv, n, pval),
                (true, true) => abi::fmi2SetBoolean(c, pv, n, pval),
            }
        };
        let what = format!(
            "fmi2{}{}({vr:?}, {v:?}, null#{null})",
            if set { "Set" } else { "Get" },
            if boolean { "Boolean" } else { "Integer" }
        );
        let s = self.status(Some(slot), &what, s);
        if !set {
            self.note_solve(slot, s);
        }
        if !self.gate(slot, if set { F::Set } else { F::Get }, &what, s) {
            return;
        }
        let p = self.phase(slot).unwrap();
        let vars: Vec<_> = vr
            .iter()
            .map(|&x| md.vars.iter().find(|m| m.vr == x && m.ty == ty))
            .collect();
        let unknown = vars.iter().any(Option::is_none);
        let bad_ptr = n > 0 && null < 2;
        if set {
            let settable = vars.iter().flatten().all(|m| {
                m.causality == "parameter" && (p != Phase::Step || m.variability == "tunable")
            });
            if unknown || bad_ptr || !settable {
                self.expect(&what, s, &[abi::ERROR]);
            } else {
                self.expect(&what, s, &[abi::OK]);
                if n > 0 {
                    self.inst(slot).params_changed = true;
                }
            }
        } else if unknown || bad_ptr {
            self.expect(&what, s, &[abi::ERROR]);
        } else if p == Phase::Init || self.inst(slot).tainted {
            self.expect(&what, s, &[abi::OK, abi::WARNING, abi::ERROR]);
        } else {
            self.expect(&what, s, &[abi::OK, abi::WARNING]);
            if boolean && v.iter().any(|&b| b != 0 && b != 1) {
                self.fail(format!(
                    "{what}: a Boolean that is neither fmi2True nor fmi2False"
                ));
            }
        }
    }

    fn op_string(&mut self, inp: &mut Input, slot: usize) {
        let model = self.model_of(slot, inp);
        let n = if inp.bool() { 0 } else { 1 + inp.below(3) };
        let vr: Vec<u32> = (0..n).map(|_| self.odd_vr(inp, model)).collect();
        let text = abi::cstr("x");
        let mut v: Vec<*const c_char> = vec![text.as_ptr(); n];
        let set = inp.bool();
        let null = inp.bool() && n == 0;
        let c = self.comp(slot);
        let (pv, pval) = if null {
            (ptr::null(), ptr::null_mut())
        } else {
            (vr.as_ptr(), v.as_mut_ptr())
        };
        // SAFETY: arrays of n elements or NULL with n = 0.
        let s = unsafe {
            if set {
                abi::fmi2SetString(c, pv, n, pval)
            } else {
                abi::fmi2GetString(c, pv, n, pval)
            }
        };
        let what = format!("fmi2{}String({vr:?})", if set { "Set" } else { "Get" });
        let s = self.status(Some(slot), &what, s);
        if self.gate(slot, if set { F::Set } else { F::Get }, &what, s) {
            // there are no String variables
            self.expect(&what, s, if n == 0 { &[abi::OK] } else { &[abi::ERROR] });
        }
    }

    fn op_do_step(&mut self, inp: &mut Input, slot: usize) {
        let model = self.model_of(slot, inp);
        let (time, stop, tainted) = self.slots[slot]
            .as_ref()
            .map_or((Some(0.0), None, false), |i| {
                (i.time, i.stop, i.tainted || !i.stop_known)
            });
        let nice = inp.below(3) != 0;
        let t = match time {
            Some(now) if nice || inp.bool() => now,
            _ => self.odd_f64(inp, model),
        };
        let h = if nice {
            [1e-3, 0.01, 0.1][inp.below(3)]
        } else {
            self.odd_f64(inp, model)
        };
        let c = self.comp(slot);
        let flag = inp.u8() as c_int % 3;
        // SAFETY: live component or NULL.
        let s = unsafe { abi::fmi2DoStep(c, t, h, flag) };
        let what = format!("fmi2DoStep({t}, {h}) at time {time:?}");
        let s = self.status(Some(slot), &what, s);
        self.note_solve(slot, s);
        if !self.gate(slot, F::DoStep, &what, s) {
            return;
        }
        if !h.is_finite() || h <= 0.0 || !t.is_finite() {
            self.expect(&what, s, &[abi::ERROR]);
        }
        let mut end = t + h;
        if let Some(stop) = stop {
            if (end - stop).abs() <= 1e-9 * stop.abs().max(h) {
                end = stop;
            }
        }
        let within_stop = stop.is_none_or(|stop| end <= stop);
        let good = Some(t) == time && h.is_finite() && h > 0.0 && end.is_finite() && within_stop;
        if good && !tainted {
            // a solve that fails is fmi2Discard, never fmi2Error
            self.expect(&what, s, &[abi::OK, abi::WARNING, abi::DISCARD]);
        }
        if s <= abi::WARNING && !end.is_finite() {
            self.known_bug(
                "inf-time",
                "fmi2DoStep accepted a step whose end time t + h is not finite; the FMU time is \
                 now +inf and no step is possible any more",
            );
            self.inst(slot).tainted = true;
        }
        let i = self.inst(slot);
        match s {
            abi::OK | abi::WARNING => i.time = Some(end),
            abi::DISCARD => i.phase = Phase::StepFailed,
            _ => {}
        }
    }

    fn pick_state(&self, inp: &mut Input, slot: usize) -> Option<(usize, usize)> {
        let other = 1 - slot;
        let from = if inp.below(5) == 0 { other } else { slot };
        let n = self.slots[from].as_ref().map_or(0, |i| i.states.len());
        (n > 0).then(|| (from, inp.below(n)))
    }

    fn op_get_state(&mut self, inp: &mut Input, slot: usize) {
        if self.slots[slot].is_none() {
            let mut s: State = ptr::null_mut();
            // SAFETY: NULL component.
            let r = unsafe { abi::fmi2GetFMUstate(ptr::null_mut(), &mut s) };
            let r = self.status(None, "fmi2GetFMUstate(NULL)", r);
            self.expect("fmi2GetFMUstate(NULL)", r, &[abi::ERROR]);
            return;
        }
        let c = self.comp(slot);
        let meta = Meta::of(self.inst(slot));
        if inp.below(8) == 0 {
            // SAFETY: live component, NULL out pointer.
            let r = unsafe { abi::fmi2GetFMUstate(c, ptr::null_mut()) };
            let r = self.status(Some(slot), "fmi2GetFMUstate(c, NULL)", r);
            self.expect("fmi2GetFMUstate(c, NULL)", r, &[abi::ERROR]);
            return;
        }
        let own = self.inst(slot).states.len();
        if own > 0 && inp.bool() {
            // overwrite an earlier state
            let k = inp.below(own);
            let mut s = self.inst(slot).states[k].0;
            // SAFETY: live component, a live state of it.
            let r = unsafe { abi::fmi2GetFMUstate(c, &mut s) };
            let r = self.status(Some(slot), "fmi2GetFMUstate(overwrite)", r);
            self.expect("fmi2GetFMUstate(overwrite)", r, &[abi::OK]);
            self.inst(slot).states[k] = (s, meta);
            return;
        }
        if own >= MAX_STATES {
            let (mut s, _) = self.inst(slot).states.remove(0);
            // SAFETY: live component, own state.
            let r = unsafe { abi::fmi2FreeFMUstate(c, &mut s) };
            let r = self.status(Some(slot), "fmi2FreeFMUstate", r);
            self.expect("fmi2FreeFMUstate", r, &[abi::OK]);
        }
        let mut s: State = ptr::null_mut();
        // SAFETY: live component, out pointer to NULL.
        let r = unsafe { abi::fmi2GetFMUstate(c, &mut s) };
        let r = self.status(Some(slot), "fmi2GetFMUstate", r);
        self.expect("fmi2GetFMUstate", r, &[abi::OK]);
        if s.is_null() {
            self.fail("fmi2GetFMUstate OK with a NULL state".into());
        }
        self.inst(slot).states.push((s, meta));
    }

    fn op_set_free_state(&mut self, inp: &mut Input, slot: usize) {
        if self.slots[slot].is_none() {
            // SAFETY: NULL component and state.
            let r = unsafe { abi::fmi2SetFMUstate(ptr::null_mut(), ptr::null_mut()) };
            let r = self.status(None, "fmi2SetFMUstate(NULL)", r);
            self.expect("fmi2SetFMUstate(NULL)", r, &[abi::ERROR]);
            return;
        }
        let c = self.comp(slot);
        let free = inp.below(3) == 0;
        let picked = self.pick_state(inp, slot);
        if free {
            match picked {
                None => {
                    let mut s: State = ptr::null_mut();
                    // SAFETY: pointer to NULL: ignored.
                    let r = unsafe { abi::fmi2FreeFMUstate(c, &mut s) };
                    let r = self.status(Some(slot), "fmi2FreeFMUstate(&NULL)", r);
                    self.expect("fmi2FreeFMUstate(&NULL)", r, &[abi::OK]);
                    // SAFETY: NULL pointer: an error, not a crash.
                    let r = unsafe { abi::fmi2FreeFMUstate(c, ptr::null_mut()) };
                    let r = self.status(Some(slot), "fmi2FreeFMUstate(NULL)", r);
                    self.expect("fmi2FreeFMUstate(NULL)", r, &[abi::ERROR]);
                }
                Some((from, k)) => {
                    let mut s = self.inst(from).states[k].0;
                    // SAFETY: a live state (maybe of the other instance).
                    let r = unsafe { abi::fmi2FreeFMUstate(c, &mut s) };
                    let what = format!("fmi2FreeFMUstate(state of slot {from})");
                    let r = self.status(Some(slot), &what, r);
                    if from == slot {
                        self.expect(&what, r, &[abi::OK]);
                    }
                    if r == abi::OK {
                        if !s.is_null() {
                            self.fail(format!("{what}: the pointer was not set to NULL"));
                        }
                        self.inst(from).states.remove(k);
                    }
                }
            }
            return;
        }
        let (state, meta, what, same_model) = match picked {
            None => (
                ptr::null_mut(),
                Meta::UNKNOWN,
                "fmi2SetFMUstate(NULL)".to_string(),
                false,
            ),
            Some((from, k)) => {
                let same = self.model(from) == self.model(slot);
                let (st, meta) = self.inst(from).states[k];
                (
                    st,
                    meta,
                    format!("fmi2SetFMUstate(state of slot {from})"),
                    same,
                )
            }
        };
        // SAFETY: a live state of this FMU, or NULL.
        let r = unsafe { abi::fmi2SetFMUstate(c, state) };
        let r = self.status(Some(slot), &what, r);
        self.expect(
            &what,
            r,
            if same_model {
                &[abi::OK]
            } else {
                &[abi::ERROR]
            },
        );
        if r == abi::OK {
            self.relearn_phase(slot, meta);
        }
    }

    /// After `fmi2SetFMUstate` the state machine is the saved one: tell it
    /// by three probes that change nothing (`fmi2GetReal` is refused only in
    /// instantiated, `fmi2GetRealStatus` only allowed in step mode, failed
    /// and terminated, an empty `fmi2SetReal` only in instantiated,
    /// initialization and step mode).
    fn relearn_phase(&mut self, slot: usize, meta: Meta) {
        let c = self.comp(slot);
        // a parameter: reading it never solves (an output read in
        // initialization mode may fail on bad parameters)
        let vr = [self.inst(slot).model.md().vr("tolerance")];
        let (mut v, mut lst, mut term) = (0.0, f64::NAN, 0 as c_int);
        // SAFETY (block): live component, valid arrays and out pointers.
        let (get, status, set0, bstat) = unsafe {
            (
                abi::fmi2GetReal(c, vr.as_ptr(), 1, &mut v),
                abi::fmi2GetRealStatus(c, abi::LAST_SUCCESSFUL_TIME, &mut lst),
                abi::fmi2SetReal(c, ptr::null(), 0, ptr::null()),
                abi::fmi2GetBooleanStatus(c, abi::TERMINATED, &mut term),
            )
        };
        self.stats.calls += 4;
        let _ = self.inst(slot).sink.take();
        let e = abi::ERROR;
        let phase = match (get == e, status == e, set0 == e) {
            (true, _, _) => Phase::Instantiated,
            (false, true, false) => Phase::Init,
            (false, true, true) => Phase::Error,
            (false, false, false) => Phase::Step,
            (false, false, true) => {
                // stepFailed or terminated; fmi2Terminate tells them apart
                // and ends in terminated either way
                // SAFETY: live component.
                let r = unsafe { abi::fmi2Terminate(c) };
                self.stats.calls += 1;
                let _ = self.inst(slot).sink.take();
                let _ = (r, bstat, term);
                Phase::Terminated
            }
        };
        let i = self.inst(slot);
        i.phase = phase;
        i.params_changed = true;
        i.tainted = meta.forged;
        i.time = if status == abi::OK {
            Some(lst)
        } else {
            meta.time
        };
        i.stop = meta.stop;
        i.stop_known = meta.stop_known;
    }

    fn op_serialize(&mut self, inp: &mut Input, slot: usize) {
        let c = self.comp(slot);
        let picked = self.pick_state(inp, slot);
        let (state, meta) = picked.map_or((ptr::null_mut(), Meta::UNKNOWN), |(f, k)| {
            self.inst(f).states[k]
        });
        let mut size = usize::MAX;
        let null_size = inp.below(10) == 0;
        // SAFETY: a live state or NULL; size pointer or NULL.
        let r = unsafe {
            abi::fmi2SerializedFMUstateSize(
                c,
                state,
                if null_size {
                    ptr::null_mut()
                } else {
                    &mut size
                },
            )
        };
        let what = "fmi2SerializedFMUstateSize";
        let r = self.status(Some(slot), what, r);
        if c.is_null() || state.is_null() || null_size {
            self.expect(what, r, &[abi::ERROR]);
            return;
        }
        self.expect(what, r, &[abi::OK]);
        if size == 0 || size > 1 << 20 {
            self.fail(format!("{what}: implausible size {size}"));
        }
        let given = match inp.below(6) {
            0 => size - 1 - inp.below(size.min(200)),
            1 => size + 1 + inp.below(64),
            _ => size,
        };
        // exactly `given` bytes: a write past it is a heap overflow that
        // AddressSanitizer (fuzzing) or valgrind reports
        let mut buf = vec![0u8; given];
        let null_buf = inp.below(12) == 0 && given > 0;
        // SAFETY: a buffer of `given` bytes (or NULL).
        let r = unsafe {
            abi::fmi2SerializeFMUstate(
                c,
                state,
                if null_buf {
                    ptr::null_mut()
                } else {
                    buf.as_mut_ptr() as *mut c_char
                },
                given,
            )
        };
        let what = format!("fmi2SerializeFMUstate(size {given} of {size})");
        let r = self.status(Some(slot), &what, r);
        if null_buf || given < size {
            self.expect(&what, r, &[abi::ERROR]);
        } else if given == size {
            self.expect(&what, r, &[abi::OK]);
            let (from, _) = picked.unwrap();
            let model = self.inst(from).model;
            if self.blobs.len() >= MAX_BLOBS {
                self.blobs.remove(0);
            }
            self.blobs.push((model, buf, meta));
        }
    }

    fn op_deserialize(&mut self, inp: &mut Input, slot: usize) {
        let c = self.comp(slot);
        let model = self.model_of(slot, inp);
        // the blob, whether it must be refused, whether it is forged
        let (blob, must_refuse, meta, kind) = if self.blobs.is_empty() || inp.below(5) == 0 {
            let n = inp.below(300);
            let mut b = inp.bytes(n);
            if inp.bool() && b.len() >= 8 {
                b[..8].copy_from_slice(b"PCRFMUST");
            }
            (b, true, Meta::UNKNOWN, "random")
        } else {
            let (m, b, meta) = self.blobs[inp.below(self.blobs.len())].clone();
            let forged = Meta {
                forged: true,
                ..Meta::UNKNOWN
            };
            let n = b.len();
            let fix_crc = |b: &mut Vec<u8>| {
                let n = b.len();
                let crc = crc32(&b[..n - 4]);
                b[n - 4..].copy_from_slice(&crc.to_le_bytes());
            };
            match inp.below(8) {
                0 | 1 => (b, m != model, meta, "valid"),
                2 => {
                    let cut = inp.below(n);
                    (b[..cut].to_vec(), true, Meta::UNKNOWN, "truncated")
                }
                3 => {
                    // CRC-32 detects every single-bit error
                    let mut b = b;
                    let k = inp.below(n);
                    b[k] ^= 1 << inp.below(8);
                    (b, true, Meta::UNKNOWN, "flipped")
                }
                4 => {
                    // another format version, checksum made valid again
                    let mut b = b;
                    let v = u32::from_le_bytes([b[8], b[9], b[10], b[11]]);
                    let v2 = v.wrapping_add(1 + inp.below(5) as u32);
                    b[8..12].copy_from_slice(&v2.to_le_bytes());
                    fix_crc(&mut b);
                    (b, true, Meta::UNKNOWN, "version")
                }
                5 => {
                    let mut b = b;
                    let extra = 1 + inp.below(8);
                    b.extend(inp.bytes(extra));
                    (b, true, Meta::UNKNOWN, "trailing")
                }
                _ => {
                    // forged: bytes of the payload changed, checksum fixed;
                    // may be accepted, must not crash
                    let mut b = b;
                    for _ in 0..1 + inp.below(4) {
                        let k = 12 + inp.below(n - 16);
                        b[k] = if inp.bool() {
                            inp.u8()
                        } else {
                            b[k] ^ (1 << inp.below(8))
                        };
                    }
                    fix_crc(&mut b);
                    (b, m != model, forged, "forged")
                }
            }
        };
        let null_out = inp.below(10) == 0;
        let reuse = inp.below(3) == 0
            && self.slots[slot]
                .as_ref()
                .is_some_and(|i| !i.states.is_empty());
        let mut s: State = if reuse {
            self.inst(slot).states[0].0
        } else {
            ptr::null_mut()
        };
        let null_blob = inp.below(15) == 0;
        // SAFETY: a buffer of blob.len() bytes (or NULL), out pointer or NULL.
        let r = unsafe {
            abi::fmi2DeSerializeFMUstate(
                c,
                if null_blob {
                    ptr::null()
                } else {
                    blob.as_ptr() as *const c_char
                },
                blob.len(),
                if null_out { ptr::null_mut() } else { &mut s },
            )
        };
        let what = format!("fmi2DeSerializeFMUstate({kind}, {} bytes)", blob.len());
        let r = self.status(Some(slot), &what, r);
        if c.is_null() || null_out || (null_blob && !blob.is_empty()) || must_refuse {
            self.expect(&what, r, &[abi::ERROR]);
            return;
        }
        if kind == "valid" {
            // a valid blob of this model restores; its saved solution is
            // rebuilt by a solve, which may fail far from home: counted
            self.expect(&what, r, &[abi::OK, abi::ERROR]);
            if r == abi::ERROR {
                self.stats.valid_blobs_refused += 1;
            }
        }
        if r == abi::OK {
            if reuse {
                self.inst(slot).states[0] = (s, meta);
            } else if self.inst(slot).states.len() < MAX_STATES {
                self.inst(slot).states.push((s, meta));
            } else {
                // SAFETY: the fresh state just created.
                let r = unsafe { abi::fmi2FreeFMUstate(c, &mut s) };
                let r = self.status(Some(slot), "fmi2FreeFMUstate(new)", r);
                self.expect("fmi2FreeFMUstate(new)", r, &[abi::OK]);
            }
        }
    }

    fn op_dir_der(&mut self, inp: &mut Input, slot: usize) {
        let model = self.model_of(slot, inp);
        let md = model.md();
        let good = inp.bool();
        let (unk, kn): (Vec<u32>, Vec<u32>) = if good {
            let o = md.differentiable_real_outputs();
            let i = md.real_inputs();
            let nu = 1 + inp.below(o.len());
            let nk = 1 + inp.below(i.len());
            (
                (0..nu).map(|_| o[inp.below(o.len())]).collect(),
                (0..nk).map(|_| i[inp.below(i.len())]).collect(),
            )
        } else {
            let nu = Self::odd_count(inp);
            let nk = Self::odd_count(inp);
            (
                (0..nu).map(|_| self.odd_vr(inp, model)).collect(),
                (0..nk).map(|_| self.odd_vr(inp, model)).collect(),
            )
        };
        let dk: Vec<f64> = kn.iter().map(|_| self.odd_f64(inp, model)).collect();
        let mut du = vec![f64::NAN; unk.len()];
        let null = inp.below(16);
        let c = self.comp(slot);
        let p = |k: usize, x: *const u32| if null == k { ptr::null() } else { x };
        // SAFETY: arrays of the stated sizes, some NULL.
        let r = unsafe {
            abi::fmi2GetDirectionalDerivative(
                c,
                p(0, unk.as_ptr()),
                unk.len(),
                p(1, kn.as_ptr()),
                kn.len(),
                if null == 2 { ptr::null() } else { dk.as_ptr() },
                if null == 3 {
                    ptr::null_mut()
                } else {
                    du.as_mut_ptr()
                },
            )
        };
        let what = format!("fmi2GetDirectionalDerivative({unk:?}, {kn:?}, {dk:?}, null#{null})");
        let r = self.status(Some(slot), &what, r);
        self.note_solve(slot, r);
        if !self.gate(slot, F::DirDer, &what, r) {
            return;
        }
        let nulls = (null == 0 && !unk.is_empty())
            || (null == 1 && !kn.is_empty())
            || (null == 2 && !kn.is_empty())
            || (null == 3 && !unk.is_empty());
        let step_mode = self.phase(slot) == Some(Phase::Step) && !self.inst(slot).tainted;
        if nulls {
            self.expect(&what, r, &[abi::ERROR]);
        } else if good && step_mode {
            self.expect(&what, r, &[abi::OK, abi::WARNING]);
        }
        if !nulls && r <= abi::WARNING && dk.iter().all(|x| x.is_finite() && x.abs() < 1e100) {
            if let Some(x) = du.iter().find(|x| !x.is_finite()) {
                self.fail(format!("{what}: derivative {x} with a finite seed"));
            }
        }
    }

    fn op_io_derivatives(&mut self, inp: &mut Input, slot: usize) {
        let model = self.model_of(slot, inp);
        let n = Self::odd_count(inp);
        let vr: Vec<u32> = (0..n).map(|_| self.odd_vr(inp, model)).collect();
        let order: Vec<c_int> = (0..n).map(|_| ODD_I32[inp.below(ODD_I32.len())]).collect();
        let mut v: Vec<f64> = (0..n).map(|_| self.odd_f64(inp, model)).collect();
        let set = inp.bool();
        let null = inp.below(8);
        let c = self.comp(slot);
        // SAFETY: arrays of n elements, some NULL.
        let r = unsafe {
            let pv = if null == 0 { ptr::null() } else { vr.as_ptr() };
            let po = if null == 1 {
                ptr::null()
            } else {
                order.as_ptr()
            };
            if set {
                let pval = if null == 2 { ptr::null() } else { v.as_ptr() };
                abi::fmi2SetRealInputDerivatives(c, pv, n, po, pval)
            } else {
                let pval = if null == 2 {
                    ptr::null_mut()
                } else {
                    v.as_mut_ptr()
                };
                abi::fmi2GetRealOutputDerivatives(c, pv, n, po, pval)
            }
        };
        let what = format!(
            "fmi2{}({vr:?}, {order:?})",
            if set {
                "SetRealInputDerivatives"
            } else {
                "GetRealOutputDerivatives"
            }
        );
        let r = self.status(Some(slot), &what, r);
        let f = if set { F::SetInputDer } else { F::GetOutputDer };
        if self.gate(slot, f, &what, r) {
            // not provided (canInterpolateInputs = false,
            // maxOutputDerivativeOrder = 0): only the empty call succeeds
            self.expect(&what, r, if n > 0 { &[abi::ERROR] } else { &[abi::OK] });
        }
        // SAFETY: live component or NULL.
        let r = unsafe { abi::fmi2CancelStep(c) };
        let r = self.status(Some(slot), "fmi2CancelStep", r);
        self.gate(slot, F::CancelStep, "fmi2CancelStep", r);
    }

    fn op_status(&mut self, inp: &mut Input, slot: usize) {
        let kind = match inp.below(4) {
            0 => [-1, 4, 5, i32::MAX, i32::MIN][inp.below(5)],
            _ => inp.below(4) as c_int,
        };
        let which = inp.below(5);
        let null = inp.below(8) == 0;
        let c = self.comp(slot);
        let (mut si, mut sr, mut ss): (c_int, f64, *const c_char) = (-7, f64::NAN, ptr::null());
        // SAFETY: live component or NULL; out pointers or NULL.
        let r = unsafe {
            match (which, null) {
                (0, false) => abi::fmi2GetStatus(c, kind, &mut si),
                (0, true) => abi::fmi2GetStatus(c, kind, ptr::null_mut()),
                (1, false) => abi::fmi2GetRealStatus(c, kind, &mut sr),
                (1, true) => abi::fmi2GetRealStatus(c, kind, ptr::null_mut()),
                (2, false) => abi::fmi2GetIntegerStatus(c, kind, &mut si),
                (2, true) => abi::fmi2GetIntegerStatus(c, kind, ptr::null_mut()),
                (3, false) => abi::fmi2GetBooleanStatus(c, kind, &mut si),
                (3, true) => abi::fmi2GetBooleanStatus(c, kind, ptr::null_mut()),
                (_, false) => abi::fmi2GetStringStatus(c, kind, &mut ss),
                (_, true) => abi::fmi2GetStringStatus(c, kind, ptr::null_mut()),
            }
        };
        let what = format!("fmi2Get*Status#{which}(kind {kind}, null {null})");
        let r = self.status(Some(slot), &what, r);
        if !self.gate(slot, F::Status, &what, r) {
            return;
        }
        if null {
            self.expect(&what, r, &[abi::ERROR]);
            return;
        }
        let supported = (which == 1 && kind == abi::LAST_SUCCESSFUL_TIME)
            || (which == 3 && kind == abi::TERMINATED);
        if supported {
            self.expect(&what, r, &[abi::OK]);
            if which == 1 && !sr.is_finite() {
                self.fail(format!("{what}: last successful time {sr}"));
            }
            if which == 3 && si != 0 && si != 1 {
                self.fail(format!("{what}: fmi2Terminated = {si}"));
            }
        } else {
            self.expect(&what, r, &[abi::DISCARD]);
        }
    }

    fn op_debug_logging(&mut self, inp: &mut Input, slot: usize) {
        let model = self.model_of(slot, inp);
        let cats = categories(model);
        let n = inp.below(5);
        let names: Vec<CString> = (0..n)
            .map(|_| match inp.below(6) {
                0 => abi::cstr("logNoSuchThing"),
                1 => abi::cstr(""),
                _ => abi::cstr(&cats[inp.below(cats.len())]),
            })
            .collect();
        let mut ptrs: Vec<*const c_char> = names.iter().map(|s| s.as_ptr()).collect();
        let null_entry = n > 0 && inp.below(8) == 0;
        if null_entry {
            ptrs[0] = ptr::null();
        }
        let null_array = inp.below(10) == 0;
        let on = [0, 1, 2, -1][inp.below(4)];
        let c = self.comp(slot);
        // SAFETY: n strings or NULL entries, or a NULL array.
        let r = unsafe {
            abi::fmi2SetDebugLogging(
                c,
                on,
                n,
                if null_array {
                    ptr::null()
                } else {
                    ptrs.as_ptr()
                },
            )
        };
        let all_known = names
            .iter()
            .all(|s| cats.iter().any(|c| c.as_bytes() == s.as_bytes()));
        let what = format!("fmi2SetDebugLogging({on}, {names:?}, null {null_entry}/{null_array})");
        let r = self.status(Some(slot), &what, r);
        if self.gate(slot, F::DebugLogging, &what, r) {
            if (null_array && n > 0) || null_entry || !all_known {
                self.expect(&what, r, &[abi::ERROR]);
            } else {
                self.expect(&what, r, &[abi::OK]);
                let hits = n == 0
                    || names
                        .iter()
                        .any(|s| s.as_bytes() == b"logStatusError" || s.as_bytes() == b"logAll");
                if hits {
                    self.inst(slot).errors_logged = on != 0;
                }
            }
        }
        // the version functions need no instance
        // SAFETY: static strings of the FMU.
        let (tp, v) = unsafe { (abi::fmi2GetTypesPlatform(), abi::fmi2GetVersion()) };
        // SAFETY: NUL-terminated static strings.
        let (tp, v) = unsafe { (std::ffi::CStr::from_ptr(tp), std::ffi::CStr::from_ptr(v)) };
        if tp.to_bytes() != b"default" || v.to_bytes() != b"2.0" {
            self.fail(format!("types platform {tp:?}, version {v:?}"));
        }
    }

    /// Recovery after reset: bit-identical to a fresh instance.
    fn op_check_reset(&mut self, inp: &mut Input, slot: usize) {
        if self.slots[slot].is_none() {
            return;
        }
        let (k1, k2) = (inp.below(N_VALID), inp.below(N_VALID));
        let c = self.comp(slot);
        let model = self.inst(slot).model;
        // SAFETY: live component.
        let r = unsafe { abi::fmi2Reset(c) };
        let r = self.status(Some(slot), "fmi2Reset (check)", r);
        self.expect("fmi2Reset (check)", r, &[abi::OK]);
        // the logger may be on; drain it as the run goes
        let got = canonical_run(c, model, k1, k2);
        let _ = self.inst(slot).sink.take();
        self.stats.reset_checks += 1;
        let want = fresh_reference(model, k1, k2);
        if got != want {
            let diff: Vec<usize> = (0..got.len()).filter(|&i| got[i] != want[i]).collect();
            self.fail(format!(
                "after fmi2Reset the canonical run ({k1}->{k2}) of {model:?} differs from a fresh \
                 instance's at observed entries {diff:?}: got {:?} want {:?}",
                diff.iter()
                    .map(|&i| f64::from_bits(got[i]))
                    .collect::<Vec<_>>(),
                diff.iter()
                    .map(|&i| f64::from_bits(want[i]))
                    .collect::<Vec<_>>()
            ));
        }
        let i = self.inst(slot);
        i.phase = Phase::Step;
        i.time = Some(0.02);
        i.stop = None;
        i.stop_known = true;
        i.params_changed = false;
        i.tainted = false;
        (i.inputs_odd, i.moved) = (false, false);
    }

    /// Recovery without reset: a valid input in step mode gives the fresh
    /// instance's outputs within the solver tolerance.
    fn op_check_warm(&mut self, inp: &mut Input, slot: usize) {
        let Some(i) = self.slots[slot].as_ref() else {
            return;
        };
        if i.phase != Phase::Step || i.params_changed || i.tainted || i.moved {
            return;
        }
        let (model, c) = (i.model, i.c);
        let Some(time) = i.time else { return };
        if i.stop.is_some_and(|s| time + 0.01 > s) {
            return;
        }
        let k = inp.below(N_VALID);
        let r = set_inputs(c, model, k);
        let r = self.status(Some(slot), "fmi2SetReal(valid)", r);
        self.expect("fmi2SetReal(valid)", r, &[abi::OK]);
        // SAFETY: live component in step mode.
        let r = unsafe { abi::fmi2DoStep(c, time, 0.01, 0) };
        let r = self.status(Some(slot), "fmi2DoStep(valid)", r);
        self.expect("fmi2DoStep(valid)", r, &[abi::OK, abi::DISCARD]);
        self.stats.warm_checks += 1;
        if r == abi::DISCARD {
            self.stats.warm_discards += 1;
            self.inst(slot).phase = Phase::StepFailed;
            return;
        }
        self.inst(slot).time = Some(time + 0.01);
        let (r, got) = observe(c, model);
        let r = self.status(Some(slot), "observe(valid)", r);
        self.expect("observe(valid)", r, &[abi::OK]);
        // the fresh instance's outputs at inputs k: the end of k -> k
        let want = fresh_reference(model, k, k);
        let want = &want[want.len() / 2..];
        let n = got.len() - 2;
        for j in 0..n {
            let (g, w) = (f64::from_bits(got[j]), f64::from_bits(want[j]));
            if (g - w).abs() > 1e-6 * (1.0 + w.abs()) {
                self.fail(format!(
                    "valid inputs {k} after garbage: output #{j} = {g}, a fresh instance gives {w}"
                ));
            }
        }
        if got[n + 1] != 1 {
            self.fail("valid inputs after garbage: converged = false with fmi2OK".into());
        }
    }
}

impl Drop for World {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            self.cleanup();
        }
    }
}

/// CRC-32 (IEEE 802.3, the zip/PNG polynomial), to forge blobs whose
/// checksum is right but whose content is not.
pub fn crc32(data: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFFu32;
    for &b in data {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// A small, fixed-seed PRNG (SplitMix64) for the seeded driver.
pub struct Rng(pub u64);

impl Rng {
    /// Next 64 random bits.
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Random bytes of a random length up to `max`.
    pub fn bytes(&mut self, max: usize) -> Vec<u8> {
        let n = (self.next() as usize) % (max + 1);
        (0..n).map(|_| self.next() as u8).collect()
    }
}

/// Run `executions` seeded executions; returns the counters.
pub fn seeded(seed: u64, executions: u64) -> Stats {
    let mut rng = Rng(seed);
    let mut world = World::new();
    for i in 0..executions {
        let data = rng.bytes(600);
        if std::env::var_os("PCR_FUZZ_PRINT").is_some() {
            eprintln!("seed {seed} execution {i}");
        }
        if let Ok(only) = std::env::var("PCR_FUZZ_REPLAY") {
            // "seed:execution": replay one execution, printing its calls
            if only != format!("{seed}:{i}") {
                continue;
            }
            world.verbose = true;
        }
        let t0 = std::time::Instant::now();
        world.run(&data);
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        if ms > world.stats.slowest.0 {
            world.stats.slowest = (ms, i);
        }
    }
    world.stats.clone()
}

/// Null pointer of a logger environment (for tests that need one).
pub fn null_env() -> *mut c_void {
    ptr::null_mut()
}
