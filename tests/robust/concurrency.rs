//! Concurrency: 8 instances on 8 threads, each along its
//! own trajectory (four PcrInverse, four PcrForward, different phases),
//! give bit for bit the results of the same runs done one after the other
//! on one thread. CI runs 1,000 steps per instance; `PCR_ROBUST_LONG=1`
//! (or `PCR_THREAD_STEPS=n`) runs the full 10,000.

use std::sync::{Arc, Barrier};

use crate::fmu::{trajectory, Fmu};
use crate::md::Model;

const THREADS: usize = 8;

fn steps() -> usize {
    std::env::var("PCR_THREAD_STEPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(if crate::long() { 10_000 } else { 1_000 })
}

fn model_of(i: usize) -> Model {
    if i.is_multiple_of(2) {
        Model::Inverse
    } else {
        Model::Forward
    }
}

/// One instance along trajectory `i`: per step a hash of every output bit
/// (Real outputs, iterations, converged), and the final outputs.
fn run(i: usize, steps: usize, start: Option<&Barrier>) -> (Vec<u64>, Vec<f64>) {
    let model = model_of(i);
    let mut f = Fmu::initialized(model);
    if let Some(b) = start {
        b.wait();
    }
    let mut hashes = Vec::with_capacity(steps);
    let vr = model.md().real_outputs();
    let mut y = Vec::new();
    for k in 0..steps {
        // a closed path of 500 steps, amplitude 0.05 m / 0.05 rad, own phase
        let u = trajectory(model, k, 500, 0.05, i as f64 * 0.7);
        let s = f.set_motion(&u);
        assert!(s.ok_or_warning(), "thread {i} step {k}: set {s:?}");
        let s = f.step(1e-3);
        assert!(s.ok_or_warning(), "thread {i} step {k}: fmi2DoStep {s:?}");
        let (s, out) = f.get_real_vr(&vr);
        assert!(s.ok_or_warning());
        let mut h = 0xcbf2_9ce4_8422_2325u64;
        for x in out
            .iter()
            .map(|x| x.to_bits())
            .chain([f.converged() as u64])
        {
            h = (h ^ x).wrapping_mul(0x0000_0100_0000_01b3);
        }
        hashes.push(h);
        y = out;
    }
    (hashes, y)
}

#[test]
fn eight_instances_on_eight_threads_equal_single_threaded_runs_bit_for_bit() {
    let n = steps();
    let t0 = std::time::Instant::now();
    let serial: Vec<_> = (0..THREADS).map(|i| run(i, n, None)).collect();
    let t_serial = t0.elapsed();
    let barrier = Arc::new(Barrier::new(THREADS));
    let t0 = std::time::Instant::now();
    let handles: Vec<_> = (0..THREADS)
        .map(|i| {
            let b = Arc::clone(&barrier);
            std::thread::spawn(move || run(i, n, Some(&b)))
        })
        .collect();
    let parallel: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    eprintln!(
        "{THREADS} instances x {n} steps: serial {:.1} s, 8 threads {:.1} s",
        t_serial.as_secs_f64(),
        t0.elapsed().as_secs_f64()
    );
    for i in 0..THREADS {
        let (hs, ys) = &serial[i];
        let (hp, yp) = &parallel[i];
        if let Some(k) = (0..n).find(|&k| hs[k] != hp[k]) {
            panic!(
                "instance {i} ({:?}): step {k} differs between threads and serial",
                model_of(i)
            );
        }
        assert_eq!(crate::fmu::bits(ys), crate::fmu::bits(yp));
    }
    // the trajectories are distinct (the test compares different runs)
    assert!(serial.windows(2).all(|w| w[0].1 != w[1].1));
}
