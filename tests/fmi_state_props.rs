//! Property: for random call sequences with reachable,
//! unreachable and NaN inputs, `continue_on_failure` on and off, an FMU
//! state restored from its serialisation behaves call for call like the
//! same state restored in memory: the same statuses and the same output
//! bits. For all three kinds of state: FMI 2.0 Co-Simulation, FMI 2.0 Model
//! Exchange, FMI 3.0 Co-Simulation (PcrInverse through the C ABI).

mod fmi_common;

use std::ffi::CString;
use std::ptr::{null, null_mut};

use fmi_common::vr_of;
use pcr_fmu::fmi::fmi2::common::*;
use pcr_fmu::fmi::fmi2::cs::fmi2DoStep;
use pcr_fmu::fmi::fmi2::me::*;
use pcr_fmu::fmi::fmi2::types::*;
use pcr_fmu::fmi::fmi3::cs::*;
use pcr_fmu::fmi::fmi3::types::*;
use pcr_fmu::fmi::{guid, instantiation_token, Model};
use proptest::prelude::*;

/// One call of a sequence.
#[derive(Debug, Clone, Copy)]
enum Op {
    /// Set a reachable pose near home (index of the offset).
    Reach(u8),
    /// Set an unreachable pose (p_z = 1.6 m).
    Unreach,
    /// Set a NaN input (refused; nothing changes).
    Nan,
    /// Advance time: a step (Co-Simulation) or a new time (Model Exchange).
    Advance,
    /// Read every Real output.
    Read,
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        (0u8..6).prop_map(Op::Reach),
        Just(Op::Unreach),
        Just(Op::Nan),
        Just(Op::Advance),
        Just(Op::Read),
    ]
}

/// The interface under test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Fmi2Cs,
    Fmi2Me,
    Fmi3Cs,
}

/// A PcrInverse instance of one interface: every call returns its status
/// as an integer (the same codes in FMI 2.0 and 3.0).
struct Inst {
    kind: Kind,
    c: *mut std::ffi::c_void,
    t: f64,
}

const H: f64 = 0.01;

fn st2(s: fmi2Status) -> i32 {
    s as i32
}

fn st3(s: fmi3Status) -> i32 {
    s as i32
}

impl Inst {
    fn new(kind: Kind, continue_on_failure: bool) -> Self {
        let name = CString::new("prop").unwrap();
        let c = match kind {
            Kind::Fmi2Cs | Kind::Fmi2Me => {
                let g = CString::new(guid(Model::Inverse)).unwrap();
                let ty = if kind == Kind::Fmi2Cs {
                    fmi2Type::fmi2CoSimulation
                } else {
                    fmi2Type::fmi2ModelExchange
                };
                // SAFETY: valid strings, NULL callbacks (allowed).
                unsafe {
                    fmi2Instantiate(name.as_ptr(), ty as i32, g.as_ptr(), null(), null(), 0, 0)
                }
            }
            Kind::Fmi3Cs => {
                let t = CString::new(instantiation_token(Model::Inverse)).unwrap();
                // SAFETY: valid strings, NULL logger (allowed).
                unsafe {
                    fmi3InstantiateCoSimulation(
                        name.as_ptr(),
                        t.as_ptr(),
                        null(),
                        0,
                        0,
                        0,
                        0,
                        null(),
                        0,
                        null_mut(),
                        None,
                        None,
                    )
                }
            }
        };
        assert!(!c.is_null());
        let cof = vr_of(Model::Inverse, "continue_on_failure");
        // SAFETY: `c` is a live instance of `kind`; arrays of length 1.
        unsafe {
            match kind {
                Kind::Fmi2Cs | Kind::Fmi2Me => {
                    assert_eq!(
                        fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
                        fmi2Status::fmi2OK
                    );
                    assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::fmi2OK);
                    let v = [i32::from(continue_on_failure)];
                    assert_eq!(fmi2SetBoolean(c, &cof, 1, v.as_ptr()), fmi2Status::fmi2OK);
                    assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::fmi2OK);
                    if kind == Kind::Fmi2Me {
                        let mut info = fmi2EventInfo::default();
                        assert_eq!(fmi2NewDiscreteStates(c, &mut info), fmi2Status::fmi2OK);
                        assert_eq!(info.newDiscreteStatesNeeded, 0);
                        assert_eq!(fmi2EnterContinuousTimeMode(c), fmi2Status::fmi2OK);
                    }
                }
                Kind::Fmi3Cs => {
                    assert_eq!(
                        fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0),
                        fmi3Status::fmi3OK
                    );
                    let v = [u8::from(continue_on_failure)];
                    assert_eq!(
                        fmi3SetBoolean(c, &cof, 1, v.as_ptr(), 1),
                        fmi3Status::fmi3OK
                    );
                    assert_eq!(fmi3ExitInitializationMode(c), fmi3Status::fmi3OK);
                }
            }
        }
        Self { kind, c, t: 0.0 }
    }

    fn set_pose(&mut self, pose: [f64; 6]) -> i32 {
        // SAFETY: live instance; arrays of matching lengths.
        unsafe {
            match self.kind {
                Kind::Fmi3Cs => {
                    let vr = [0u32, 3];
                    st3(fmi3SetFloat64(self.c, vr.as_ptr(), 2, pose.as_ptr(), 6))
                }
                _ => {
                    let vr: Vec<u32> = (0..6).collect();
                    st2(fmi2SetReal(self.c, vr.as_ptr(), 6, pose.as_ptr()))
                }
            }
        }
    }

    fn advance(&mut self) -> i32 {
        // SAFETY: live instance; writable outputs.
        let s = unsafe {
            match self.kind {
                Kind::Fmi2Cs => st2(fmi2DoStep(self.c, self.t, H, 1)),
                Kind::Fmi2Me => {
                    let (mut e, mut t) = (0, 0);
                    let a = st2(fmi2SetTime(self.c, self.t + H));
                    let b = st2(fmi2CompletedIntegratorStep(self.c, 1, &mut e, &mut t));
                    a.max(b)
                }
                Kind::Fmi3Cs => {
                    let (mut e, mut t, mut r, mut last) = (0u8, 0u8, 0u8, 0.0);
                    st3(fmi3DoStep(
                        self.c, self.t, H, 1, &mut e, &mut t, &mut r, &mut last,
                    ))
                }
            }
        };
        if s <= 1 {
            self.t += H;
        }
        s
    }

    /// Every Real output (q, tau, f_leg, q_u, residual_norm) as bits.
    fn read(&mut self) -> (i32, Vec<u64>) {
        let mut y = vec![0.0; 43];
        // SAFETY: live instance; arrays of matching lengths.
        let s = unsafe {
            match self.kind {
                Kind::Fmi3Cs => {
                    let vr = [10u32, 16, 22, 40, 58];
                    st3(fmi3GetFloat64(self.c, vr.as_ptr(), 5, y.as_mut_ptr(), 43))
                }
                _ => {
                    let vr: Vec<u32> = (10..52).chain([58]).collect();
                    st2(fmi2GetReal(self.c, vr.as_ptr(), 43, y.as_mut_ptr()))
                }
            }
        };
        (s, y.iter().map(|v| v.to_bits()).collect())
    }

    fn call(&mut self, op: Op) -> (i32, Vec<u64>) {
        let home = [0.0, 0.0, 0.5, 0.0, 0.0, 0.0];
        match op {
            Op::Reach(k) => {
                let d = f64::from(k) * 0.01;
                let mut p = home;
                (p[0], p[2], p[5]) = (d, 0.5 - 0.5 * d, 0.3 * d);
                (self.set_pose(p), Vec::new())
            }
            Op::Unreach => {
                let mut p = home;
                p[2] = 1.6;
                (self.set_pose(p), Vec::new())
            }
            Op::Nan => {
                let mut p = home;
                p[1] = f64::NAN;
                (self.set_pose(p), Vec::new())
            }
            Op::Advance => (self.advance(), Vec::new()),
            Op::Read => self.read(),
        }
    }

    fn get_state(&self) -> *mut std::ffi::c_void {
        let mut s = null_mut();
        // SAFETY: live instance, writable slot.
        let ok = unsafe {
            match self.kind {
                Kind::Fmi3Cs => st3(fmi3GetFMUState(self.c, &mut s)),
                _ => st2(fmi2GetFMUstate(self.c, &mut s)),
            }
        };
        assert_eq!(ok, 0);
        s
    }

    fn set_state(&self, s: *mut std::ffi::c_void) {
        // SAFETY: live instance and state.
        let ok = unsafe {
            match self.kind {
                Kind::Fmi3Cs => st3(fmi3SetFMUState(self.c, s)),
                _ => st2(fmi2SetFMUstate(self.c, s)),
            }
        };
        assert_eq!(ok, 0);
    }

    fn round_trip(&self, s: *mut std::ffi::c_void) -> *mut std::ffi::c_void {
        let (mut size, mut back) = (0usize, null_mut());
        // SAFETY: live instance and state; buffer of the reported size.
        unsafe {
            match self.kind {
                Kind::Fmi3Cs => {
                    assert_eq!(st3(fmi3SerializedFMUStateSize(self.c, s, &mut size)), 0);
                    let mut b = vec![0u8; size];
                    assert_eq!(
                        st3(fmi3SerializeFMUState(self.c, s, b.as_mut_ptr(), size)),
                        0
                    );
                    assert_eq!(
                        st3(fmi3DeserializeFMUState(self.c, b.as_ptr(), size, &mut back)),
                        0
                    );
                }
                _ => {
                    assert_eq!(st2(fmi2SerializedFMUstateSize(self.c, s, &mut size)), 0);
                    let mut b = vec![0u8; size];
                    assert_eq!(
                        st2(fmi2SerializeFMUstate(
                            self.c,
                            s,
                            b.as_mut_ptr().cast(),
                            size
                        )),
                        0
                    );
                    assert_eq!(
                        st2(fmi2DeSerializeFMUstate(
                            self.c,
                            b.as_ptr().cast(),
                            size,
                            &mut back
                        )),
                        0
                    );
                }
            }
        }
        back
    }

    fn free_state(&self, mut s: *mut std::ffi::c_void) {
        // SAFETY: live instance and state.
        unsafe {
            match self.kind {
                Kind::Fmi3Cs => assert_eq!(st3(fmi3FreeFMUState(self.c, &mut s)), 0),
                _ => assert_eq!(st2(fmi2FreeFMUstate(self.c, &mut s)), 0),
            }
        }
    }
}

impl Drop for Inst {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once.
        unsafe {
            match self.kind {
                Kind::Fmi3Cs => fmi3FreeInstance(self.c),
                _ => fmi2FreeInstance(self.c),
            }
        }
    }
}

fn check(kind: Kind, cof: bool, prefix: &[Op], suffix: &[Op]) -> Result<(), TestCaseError> {
    let mut f = Inst::new(kind, cof);
    for &o in prefix {
        f.call(o);
    }
    let (saved, t) = (f.get_state(), f.t);
    let restored = f.round_trip(saved);
    let mut runs = Vec::new();
    for s in [saved, restored] {
        f.set_state(s);
        f.t = t;
        let trace: Vec<_> = suffix.iter().map(|&o| f.call(o)).collect();
        runs.push(trace);
    }
    f.free_state(saved);
    f.free_state(restored);
    prop_assert_eq!(
        &runs[1],
        &runs[0],
        "{:?} cof={} prefix {:?} suffix {:?}",
        kind,
        cof,
        prefix,
        suffix
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    #[test]
    fn serialised_fmi2_cs_states_behave_like_in_memory_ones(
        cof in any::<bool>(),
        prefix in prop::collection::vec(op(), 0..6),
        suffix in prop::collection::vec(op(), 1..6),
    ) {
        check(Kind::Fmi2Cs, cof, &prefix, &suffix)?;
    }

    #[test]
    fn serialised_fmi2_me_states_behave_like_in_memory_ones(
        cof in any::<bool>(),
        prefix in prop::collection::vec(op(), 0..6),
        suffix in prop::collection::vec(op(), 1..6),
    ) {
        check(Kind::Fmi2Me, cof, &prefix, &suffix)?;
    }

    #[test]
    fn serialised_fmi3_cs_states_behave_like_in_memory_ones(
        cof in any::<bool>(),
        prefix in prop::collection::vec(op(), 0..6),
        suffix in prop::collection::vec(op(), 1..6),
    ) {
        check(Kind::Fmi3Cs, cof, &prefix, &suffix)?;
    }
}

/// With `continue_on_failure`, a failed solve in the saved state, then a
/// step.
#[test]
fn a_failed_solve_then_a_step_holds_for_every_kind() {
    for kind in [Kind::Fmi2Cs, Kind::Fmi2Me, Kind::Fmi3Cs] {
        check(
            kind,
            true,
            &[Op::Advance, Op::Unreach, Op::Advance],
            &[Op::Advance, Op::Read],
        )
        .unwrap();
    }
}
