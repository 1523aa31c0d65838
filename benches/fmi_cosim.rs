//! Co-simulation through the FMI 2.0 C ABI against the bare core solver
//! (criterion), one thread.
//!
//! The paper's helix (radius 0.25 m, z 0.40 -> 0.55 m, one turn, zero
//! orientation) at 1 ms communication steps over 0.5 s: 500 steps of about
//! 3 mm, the inputs of `benches/solver.rs`. One iteration is the 500 steps:
//!
//! - `inverse_fmi`: per step `fmi2SetReal` (p, rpy) + `fmi2DoStep` +
//!   `fmi2GetReal` (q, tau) on a PcrInverse instance;
//! - `forward_fmi`: per step `fmi2SetReal` (q) + `fmi2DoStep` + `fmi2GetReal`
//!   (p, rpy, tau) on a PcrForward instance, fed the IK motor angles;
//! - `inverse_core`, `forward_core`: the warm `InverseSolver::solve` /
//!   `ForwardSolver::solve` on the same inputs.
//!
//! Every iteration starts from the converged helix start: the FMU is rolled
//! back with `fmi2SetFMUstate`, the solver cloned, outside the timing.
//! Time / 500 is the time per step (criterion's throughput is steps/s). The
//! exported `extern "C"` functions are called in-process through the rlib:
//! the same code and calling convention as `binaries/linux64/*.so`, without
//! the dynamic loader's PLT indirection (a few ns).
//!
//! Run: `cargo bench --bench fmi_cosim` (about 30 s).

#[path = "../tests/common/reference.rs"]
mod reference;
use reference::ReferencePath;
use std::ffi::CString;
use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, SamplingMode, Throughput};
use nalgebra::Vector3;
use pcr_fmu::fmi::fmi2::common::{
    fmi2EnterInitializationMode, fmi2ExitInitializationMode, fmi2FreeFMUstate, fmi2FreeInstance,
    fmi2GetFMUstate, fmi2GetReal, fmi2Instantiate, fmi2SetFMUstate, fmi2SetReal,
    fmi2SetupExperiment,
};
use pcr_fmu::fmi::fmi2::cs::fmi2DoStep;
use pcr_fmu::fmi::fmi2::types::{
    fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Status, fmi2Type, FMI2_FALSE, FMI2_TRUE,
};
use pcr_fmu::fmi::{guid, Model};
use pcr_fmu::{ForwardSolver, InverseSolver, Pose, Robot, RobotParams, Wrench, LEGS};

/// Communication steps along the helix.
const STEPS: usize = 500;
/// Communication step size, s.
const H: f64 = 1e-3;

/// Pose inputs `[x, y, z, roll, pitch, yaw]` (m, rad) at `STEPS + 1`
/// points; point 0 is the converged start.
fn helix() -> Vec<[f64; 6]> {
    let helix = ReferencePath::named("helix");
    (0..=STEPS)
        .map(|k| {
            let [x, y, z] = helix.at(k as f64 / STEPS as f64);
            [x, y, z, 0.0, 0.0, 0.0]
        })
        .collect()
}

fn pose(x: &[f64; 6]) -> Pose {
    Pose::from_rpy(
        Vector3::new(x[0], x[1], x[2]),
        Vector3::new(x[3], x[4], x[5]),
    )
}

fn robot() -> Robot {
    Robot::new(RobotParams::default()).expect("default robot")
}

fn ok(s: fmi2Status, what: &str) {
    assert_eq!(s, fmi2Status::fmi2OK, "{what}");
}

/// One FMU instance (no logger: what an importer with logging off costs),
/// initialized at `start`, with its state saved there.
struct Slave {
    c: fmi2Component,
    start: fmi2FMUstate,
    inputs: Vec<u32>,
    outputs: Vec<u32>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl Slave {
    fn new(model: Model, inputs: &[&str], outputs: &[&str], start: &[f64]) -> Self {
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        });
        let name = CString::new("bench").unwrap();
        let g = CString::new(guid(model)).unwrap();
        let vrs = |names: &[&str]| -> Vec<u32> {
            names
                .iter()
                .map(|n| {
                    let (v, k) = model.fmi2_scalar(n).expect("variable");
                    v.vr + k as u32
                })
                .collect()
        };
        let (inputs, outputs) = (vrs(inputs), vrs(outputs));
        let mut start_state: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: valid C strings, callbacks that outlive the instance,
        // arrays of the stated lengths, the instance used from one thread.
        let c = unsafe {
            let c = fmi2Instantiate(
                name.as_ptr(),
                fmi2Type::fmi2CoSimulation as i32,
                g.as_ptr(),
                std::ptr::null(),
                &*callbacks,
                FMI2_FALSE,
                FMI2_FALSE,
            );
            assert!(!c.is_null(), "fmi2Instantiate");
            ok(
                fmi2SetupExperiment(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0),
                "setup",
            );
            ok(fmi2EnterInitializationMode(c), "enter init");
            ok(
                fmi2SetReal(c, inputs.as_ptr(), inputs.len(), start.as_ptr()),
                "start inputs",
            );
            ok(fmi2ExitInitializationMode(c), "exit init");
            ok(fmi2GetFMUstate(c, &mut start_state), "get state");
            c
        };
        Self {
            c,
            start: start_state,
            inputs,
            outputs,
            _callbacks: callbacks,
        }
    }

    /// Back to the converged start (time 0).
    fn rewind(&self) {
        // SAFETY: a live instance and its own saved state.
        ok(unsafe { fmi2SetFMUstate(self.c, self.start) }, "set state");
    }

    /// The co-simulation: per step set the inputs, step, read the outputs.
    fn run(&self, inputs: &[impl AsRef<[f64]>], out: &mut [f64]) {
        let mut t = 0.0;
        for u in inputs {
            let u = u.as_ref();
            // SAFETY: arrays of the stated lengths, a live instance.
            unsafe {
                ok(
                    fmi2SetReal(self.c, self.inputs.as_ptr(), u.len(), u.as_ptr()),
                    "set",
                );
                ok(fmi2DoStep(self.c, t, H, FMI2_TRUE), "step");
                ok(
                    fmi2GetReal(self.c, self.outputs.as_ptr(), out.len(), out.as_mut_ptr()),
                    "get",
                );
            }
            black_box(&out);
            t += H;
        }
    }
}

impl Drop for Slave {
    fn drop(&mut self) {
        // SAFETY: the instance and its state are live and freed once.
        unsafe {
            fmi2FreeFMUstate(self.c, &mut self.start);
            fmi2FreeInstance(self.c);
        }
    }
}

const POSE: [&str; 6] = ["p[1]", "p[2]", "p[3]", "rpy[1]", "rpy[2]", "rpy[3]"];
const Q: [&str; 6] = ["q[1]", "q[2]", "q[3]", "q[4]", "q[5]", "q[6]"];
const TAU: [&str; 6] = ["tau[1]", "tau[2]", "tau[3]", "tau[4]", "tau[5]", "tau[6]"];

fn cosim_benches(c: &mut Criterion) {
    let poses = helix();
    let none = Wrench::default();
    let mut ik0 = InverseSolver::new(robot());
    let qs: Vec<[f64; LEGS]> = poses
        .iter()
        .map(|p| ik0.solve(&pose(p), &none).expect("helix IK").q)
        .collect();
    let mut ik0 = InverseSolver::new(robot());
    ik0.solve(&pose(&poses[0]), &none)
        .expect("IK at the helix start");
    let mut fk0 = ForwardSolver::new(robot());
    fk0.solve(&qs[0], &none).expect("FK at the helix start");

    let inv = Slave::new(
        Model::Inverse,
        &POSE,
        &[&Q[..], &TAU[..]].concat(),
        &poses[0],
    );
    let fwd = Slave::new(Model::Forward, &Q, &[&POSE[..], &TAU[..]].concat(), &qs[0]);

    let mut g = c.benchmark_group("cosim_helix_1ms");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .throughput(Throughput::Elements(STEPS as u64));

    g.bench_function("inverse_fmi", |b| {
        let mut out = [0.0; 12];
        b.iter_batched(
            || inv.rewind(),
            |_| inv.run(&poses[1..], &mut out),
            BatchSize::PerIteration,
        )
    });
    g.bench_function("inverse_core", |b| {
        b.iter_batched(
            || ik0.clone(),
            |mut ik| {
                for p in &poses[1..] {
                    black_box(ik.solve(&pose(p), &none).expect("warm IK").q);
                }
                ik
            },
            BatchSize::PerIteration,
        )
    });
    g.bench_function("forward_fmi", |b| {
        let mut out = [0.0; 12];
        b.iter_batched(
            || fwd.rewind(),
            |_| fwd.run(&qs[1..], &mut out),
            BatchSize::PerIteration,
        )
    });
    g.bench_function("forward_core", |b| {
        b.iter_batched(
            || fk0.clone(),
            |mut fk| {
                for q in &qs[1..] {
                    black_box(fk.solve(q, &none).expect("warm FK").pose);
                }
                fk
            },
            BatchSize::PerIteration,
        )
    });
    g.finish();
}

criterion_group!(benches, cosim_benches);
criterion_main!(benches);
