//! Soak and leaks (docs/robustness.md, section 5), in a process of its own so that the
//! memory figures are its own: one instance does `PCR_SOAK_STEPS` doSteps
//! (CI 5,000; the long run 1,000,000) along a closed trajectory, with a
//! solve in every step, and its resident memory stays flat; 10,000
//! instantiate/free cycles (and FMU state get/free cycles) leave no growth.
//! Figures are printed (peak RSS `VmHWM` and current RSS `VmRSS` from
//! `/proc/self/status`).

extern crate pcr_fmu;

#[path = "robust/abi.rs"]
#[allow(dead_code)]
mod abi;
#[path = "common/mod.rs"]
mod common;
#[path = "robust/fmu.rs"]
#[allow(dead_code)]
mod fmu;
#[path = "robust/md.rs"]
#[allow(dead_code)]
mod md;

use fmu::{trajectory, Fmu};
use md::Model;

/// `(VmRSS, VmHWM)` in kB.
fn rss() -> (u64, u64) {
    let s = std::fs::read_to_string("/proc/self/status").expect("procfs");
    let field = |k: &str| {
        s.lines()
            .find(|l| l.starts_with(k))
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|v| v.parse().ok())
            .unwrap_or(0)
    };
    (field("VmRSS:"), field("VmHWM:"))
}

fn env_or(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn instantiate_free_cycles(n: usize) -> (u64, u64) {
    let cycle = |k: usize| {
        let model = Model::ALL[k % 2];
        let mut f = Fmu::new(model);
        if k.is_multiple_of(10) {
            // now and then a full life with a solve and an FMU state
            f.init().expect_ok("init");
            let (s, st) = f.get_state();
            s.expect_ok("get state");
            f.free_state(st).expect_ok("free state");
            f.terminate().expect_ok("terminate");
        }
        f.free();
    };
    for k in 0..n / 10 {
        cycle(k);
    }
    let before = rss().0;
    for k in 0..n {
        cycle(k);
    }
    (before, rss().0)
}

#[test]
fn soak_and_instantiate_free_cycles_keep_memory_flat() {
    let cycles = env_or("PCR_SOAK_CYCLES", 10_000);
    let (a, b) = instantiate_free_cycles(cycles);
    eprintln!("instantiate/free x {cycles}: VmRSS {a} kB -> {b} kB");
    assert!(
        b <= a + 512,
        "instantiate/free cycles grew RSS from {a} kB to {b} kB"
    );

    let steps = env_or("PCR_SOAK_STEPS", 5_000);
    let model = match std::env::var("PCR_SOAK_MODEL").as_deref() {
        Ok("PcrForward") => Model::Forward,
        _ => Model::Inverse,
    };
    let mut f = Fmu::initialized(model);
    let warm = steps / 10;
    let mut samples = Vec::new();
    let t0 = std::time::Instant::now();
    let mut checksum = 0.0;
    for k in 0..steps {
        let u = trajectory(model, k, 1000, 0.05, 0.0);
        f.set_motion(&u).expect_ok("set");
        let s = f.step(1e-3);
        assert!(s.ok_or_warning(), "step {k}: {s:?}");
        if k % 97 == 0 {
            let (s, y) = f.outputs();
            assert!(s.ok_or_warning());
            checksum += y[0];
            // drain the logger (it is on: warnings would pile up here)
            let _ = f.log();
        }
        if k + 1 == warm || (k + 1) % (steps / 10).max(1) == 0 {
            samples.push((k + 1, rss()));
        }
    }
    let secs = t0.elapsed().as_secs_f64();
    let (start, end) = (samples[0].1, samples.last().unwrap().1);
    eprintln!(
        "{model:?}: {steps} doSteps in {secs:.1} s ({:.1} us/step, checksum {checksum:.6}); \
         after {warm} steps VmRSS {} kB VmHWM {} kB; at the end VmRSS {} kB VmHWM {} kB",
        1e6 * secs / steps as f64,
        start.0,
        start.1,
        end.0,
        end.1
    );
    eprintln!("samples (steps, (VmRSS, VmHWM) kB): {samples:?}");
    assert!(
        end.0 <= start.0 + 1024 && end.1 <= start.1 + 1024,
        "memory grew during the soak: {samples:?}"
    );
}
