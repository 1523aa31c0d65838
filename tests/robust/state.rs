//! Corrupt FMU states: a blob of the other model, of
//! another format version, random bytes, every truncation and every single
//! bit flip are refused with `fmi2Error`; forged blobs (content changed,
//! checksum recomputed) are refused or restore into a well-defined state;
//! a valid blob restores in another instance (the other-process case is the
//! C harness, `tests/c/robust_harness.c`).
//!
//! The blob layout is the one documented in `src/fmi/fmu_state.rs`: magic
//! `PCRFMUST`, version u32, interface u8, GUID (u16 length + bytes), payload length u32,
//! records `name length u8, name, tag, value`, CRC-32 of all before it.

use crate::abi;
use crate::driver::{crc32, Rng};
use crate::fmu::{bits, max_rel, trajectory, Fmu};
use crate::md::Model;

/// An instance moved along a trajectory for `steps` steps, and its blob.
fn moved(model: Model, steps: usize) -> (Fmu, Vec<u8>) {
    let mut f = Fmu::initialized(model);
    for k in 0..steps {
        f.set_motion(&trajectory(model, k, 200, 0.04, 0.3))
            .expect_ok("set");
        f.step(0.01).expect_ok("step");
    }
    let blob = f.serialize();
    (f, blob)
}

fn fix_crc(b: &mut [u8]) {
    let n = b.len();
    let c = crc32(&b[..n - 4]);
    b[n - 4..].copy_from_slice(&c.to_le_bytes());
}

/// Offset of the value of record `name` in the blob, and its tag.
fn record(b: &[u8], name: &str) -> (usize, u8) {
    let glen = u16::from_le_bytes([b[13], b[14]]) as usize;
    let mut at = 15 + glen + 4;
    let end = b.len() - 4;
    while at < end {
        let n = b[at] as usize;
        let rname = &b[at + 1..at + 1 + n];
        let tag = b[at + 1 + n];
        let v = at + 2 + n;
        if rname == name.as_bytes() {
            return (v, tag);
        }
        at = v + match tag {
            b'f' | b'i' => 8,
            b'b' => 1,
            b'a' => 2 + 8 * u16::from_le_bytes([b[v], b[v + 1]]) as usize,
            b's' => 4 + u32::from_le_bytes([b[v], b[v + 1], b[v + 2], b[v + 3]]) as usize,
            t => panic!("unknown tag {t}"),
        };
    }
    panic!("no record {name}");
}

fn refused(f: &mut Fmu, blob: &[u8], what: &str) -> Vec<String> {
    let _ = f.log();
    let (s, st) = f.deserialize(blob);
    assert_eq!(s.0, abi::ERROR, "{what}: accepted ({s:?})");
    assert!(st.is_null(), "{what}: a state was handed out");
    let msgs = f.messages();
    assert!(!msgs.is_empty(), "{what}: refused without a message");
    msgs
}

#[test]
fn blobs_of_the_other_model_and_another_version_are_refused() {
    for model in Model::ALL {
        let (_, blob) = moved(model.other(), 5);
        let mut f = Fmu::initialized(model);
        let msgs = refused(
            &mut f,
            &blob,
            &format!("{:?} blob into {model:?}", model.other()),
        );
        assert!(msgs.iter().any(|m| m.contains("GUID")), "{msgs:?}");
        let (_, mut blob) = moved(model, 5);
        for v in [0u32, 1, 3, 7, u32::MAX] {
            blob[8..12].copy_from_slice(&v.to_le_bytes());
            fix_crc(&mut blob);
            let msgs = refused(&mut f, &blob, &format!("{model:?} version {v}"));
            assert!(msgs.iter().any(|m| m.contains("version")), "{msgs:?}");
        }
    }
}

#[test]
fn random_bytes_every_truncation_and_every_bit_flip_are_refused() {
    let mut rng = Rng(0xB10B);
    for model in Model::ALL {
        let (mut f, blob) = moved(model, 3);
        for n in [0usize, 1, 3, 4, 7, 8, 12, 64, 1000, 100_000] {
            let mut b: Vec<u8> = (0..n).map(|_| rng.next() as u8).collect();
            refused(&mut f, &b, &format!("{n} random bytes"));
            if n >= 8 {
                b[..8].copy_from_slice(b"PCRFMUST");
                refused(&mut f, &b, &format!("{n} random bytes after the magic"));
            }
        }
        for cut in 0..blob.len() {
            refused(
                &mut f,
                &blob[..cut],
                &format!("{model:?} cut at {cut} of {}", blob.len()),
            );
        }
        let mut b = blob.clone();
        b.push(0);
        refused(&mut f, &b, "a trailing byte");
        for k in 0..blob.len() {
            for bit in 0..8 {
                let mut b = blob.clone();
                b[k] ^= 1 << bit;
                refused(
                    &mut f,
                    &b,
                    &format!("{model:?} bit {bit} of byte {k} flipped"),
                );
            }
        }
        // the instance is unharmed: its own blob still restores
        let (s, st) = f.deserialize(&blob);
        s.expect_ok("own blob");
        f.free_state(st).expect_ok("free");
    }
}

#[test]
fn forged_blobs_with_a_valid_checksum_are_refused_or_well_defined() {
    for model in Model::ALL {
        let (mut f, blob) = moved(model, 3);
        // a state index out of range
        let (at, tag) = record(&blob, "state");
        assert_eq!(tag, b'i');
        let mut b = blob.clone();
        b[at..at + 8].copy_from_slice(&99i64.to_le_bytes());
        fix_crc(&mut b);
        refused(&mut f, &b, "state index 99");
        // an array record of the wrong length: change the u16 length
        let (at, tag) = record(&blob, "F");
        assert_eq!(tag, b'a');
        let mut b = blob.clone();
        b[at] = b[at].wrapping_sub(1);
        fix_crc(&mut b);
        refused(&mut f, &b, "F array one short");
        // a record type tag that does not exist
        let mut b = blob.clone();
        b[at - 1] = b'z';
        fix_crc(&mut b);
        refused(&mut f, &b, "unknown record tag");
        // an invalid parameter inside a blob whose solver is to be rebuilt
        let (at, tag) = record(&blob, "nu");
        assert_eq!(tag, b'a');
        let mut b = blob.clone();
        b[at + 2..at + 10].copy_from_slice(&0.7f64.to_le_bytes());
        fix_crc(&mut b);
        let msgs = refused(&mut f, &b, "nu = 0.7 inside the blob");
        assert!(msgs.iter().any(|m| m.contains("nu")), "{msgs:?}");
    }
}

#[test]
fn a_state_restored_in_the_error_state_accepts_only_what_the_standard_allows() {
    for model in Model::ALL {
        let (mut f, blob) = moved(model, 3);
        // forge the saved state machine state to `error` (index 5 of the
        // documented state list)
        let (at, _) = record(&blob, "state");
        let mut b = blob.clone();
        b[at..at + 8].copy_from_slice(&5i64.to_le_bytes());
        fix_crc(&mut b);
        let (s, st) = f.deserialize(&b);
        s.expect_ok("deserialize a state saved in error");
        f.set_state(st).expect_ok("restore it");
        f.free_state(st).expect_ok("free");
        // refused in the error state
        f.step(0.01).expect_error("fmi2DoStep in error");
        f.set_motion(&trajectory(model, 0, 10, 0.0, 0.0))
            .expect_error("fmi2SetReal in error");
        f.terminate().expect_error("fmi2Terminate in error");
        f.enter_init()
            .expect_error("fmi2EnterInitializationMode in error");
        f.exit_init()
            .expect_error("fmi2ExitInitializationMode in error");
        // allowed: reads for diagnostics, FMU states, reset
        let (s, y) = f.outputs();
        s.expect_ok("fmi2GetReal in error");
        assert!(y.iter().all(|x| x.is_finite()));
        let (s, st) = f.get_state();
        s.expect_ok("fmi2GetFMUstate in error");
        f.free_state(st).expect_ok("free");
        f.reset().expect_ok("fmi2Reset in error");
        f.init().expect_ok("a normal life after reset");
    }
}

#[test]
fn a_valid_blob_restores_in_another_instance() {
    for model in Model::ALL {
        let (mut a, blob) = moved(model, 40);
        let (_, ya) = a.outputs();
        let mut b = Fmu::initialized(model);
        let (s, st) = b.deserialize(&blob);
        s.expect_ok("deserialize in another instance");
        b.set_state(st).expect_ok("set");
        b.free_state(st).expect_ok("free");
        b.time = a.time;
        let (_, yb) = b.outputs();
        assert_eq!(bits(&ya), bits(&yb), "{model:?}: restored outputs differ");
        // the same next step in both
        let u = trajectory(model, 40, 200, 0.04, 0.3);
        a.set_motion(&u).expect_ok("a");
        b.set_motion(&u).expect_ok("b");
        a.step(0.01).expect_ok("a step");
        b.step(0.01).expect_ok("b step");
        let d = max_rel(&b.outputs().1, &a.outputs().1);
        eprintln!("{model:?}: next step after restore in another instance: max rel diff {d:e}");
        assert!(d < 1e-9, "{model:?}: next step differs by {d:e}");
    }
}
