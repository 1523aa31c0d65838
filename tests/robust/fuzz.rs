//! The seeded fuzz driver, short run (fixed seeds, fixed number of
//! executions). The long run is the libFuzzer target (`fuzz/`) or
//! `PCR_FUZZ_EXECS=1000000 cargo test --release --test robust fuzz::`.

use crate::driver::{self, Stats};

fn executions() -> u64 {
    std::env::var("PCR_FUZZ_EXECS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(if crate::long() { 1_000_000 } else { 1_500 })
}

#[test]
fn seeded_fuzz_of_the_c_abi_keeps_every_invariant() {
    let n = executions();
    let base = std::env::var("PCR_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5EED_0000u64);
    let seeds = [base + 1, base + 2];
    let mut total = Stats::default();
    let t0 = std::time::Instant::now();
    for &seed in &seeds {
        total.add(&driver::seeded(seed, n / seeds.len() as u64));
    }
    eprintln!(
        "seeded fuzz: {} executions, {} calls in {:.1} s; statuses OK/Warning/Discard/Error = \
         {:?}; reset checks {}, warm checks {} ({} discarded), valid blobs refused {}, slowest execution {:.0} ms (#{})",
        total.executions,
        total.calls,
        t0.elapsed().as_secs_f64(),
        total.by_status,
        total.reset_checks,
        total.warm_checks,
        total.warm_discards,
        total.valid_blobs_refused,
        total.slowest.0,
        total.slowest.1
    );
    assert_eq!(driver::panics(), 0, "a panic happened");
    // the driver reaches the interesting places
    assert!(
        total.reset_checks > 10,
        "too few recovery checks: {total:?}"
    );
    assert!(
        total.by_status.iter().all(|&n| n > 0),
        "some status never seen: {total:?}"
    );
}
