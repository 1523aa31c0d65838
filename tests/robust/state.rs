//! Corrupt FMU states: a blob of the other model, of
//! another format version, random bytes, every truncation and every single
//! bit flip are refused with `fmi2Error`; forged blobs (content changed,
//! checksum recomputed) are refused or restore into a well-defined state;
//! a valid blob restores in another instance (the other-process case is the
//! C harness, `tests/c/robust_harness.c`).
//!
//! The blob layout is the one documented in `src/fmi/fmu_state.rs`: magic
//! `PCRFMUST`, version u32, interface u8, GUID (u16 length + bytes), payload length u32,
//! the payload in CBOR (a map: `variables` by name, `state` by name, ...), CRC-32 of
//! all before it.

use ciborium::Value;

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

/// Where the payload of a blob starts, and the payload decoded.
fn payload(b: &[u8]) -> (usize, Value) {
    let glen = u16::from_le_bytes([b[13], b[14]]) as usize;
    let at = 15 + glen + 4;
    let v = ciborium::from_reader(&b[at..b.len() - 4]).expect("a CBOR payload");
    (at, v)
}

/// `b` with the payload `v` (its length and the checksum made to fit).
fn with_payload(b: &[u8], v: &Value) -> Vec<u8> {
    let (at, _) = payload(b);
    let mut p = Vec::new();
    ciborium::into_writer(v, &mut p).expect("CBOR");
    let mut out = b[..at - 4].to_vec();
    out.extend_from_slice(&(p.len() as u32).to_le_bytes());
    out.extend_from_slice(&p);
    out.extend_from_slice(&[0; 4]);
    fix_crc(&mut out);
    out
}

/// The entry `name` of the CBOR map `v`.
fn entry<'a>(v: &'a mut Value, name: &str) -> &'a mut Value {
    let Value::Map(m) = v else {
        panic!("not a map: {v:?}")
    };
    &mut m
        .iter_mut()
        .find(|(k, _)| k.as_text() == Some(name))
        .unwrap_or_else(|| panic!("no entry {name}"))
        .1
}

/// `b` with its payload changed by `change`.
fn forged(b: &[u8], change: impl FnOnce(&mut Value)) -> Vec<u8> {
    let (_, mut v) = payload(b);
    change(&mut v);
    with_payload(b, &v)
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
        let current = u32::from_le_bytes(blob[8..12].try_into().unwrap());
        for v in [0, current - 1, current + 1, current + 4, u32::MAX] {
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
        // the unchanged payload, encoded again, restores
        let (s, st) = f.deserialize(&forged(&blob, |_| {}));
        s.expect_ok("the same payload");
        f.free_state(st).expect_ok("free");
        // a state that does not exist, by name and by number
        let b = forged(&blob, |v| {
            *entry(v, "state") = Value::Text("Sleeping".into())
        });
        refused(&mut f, &b, "state Sleeping");
        let b = forged(&blob, |v| *entry(v, "state") = Value::Integer(99.into()));
        refused(&mut f, &b, "state 99");
        // a variable of the wrong length, and one missing
        let b = forged(&blob, |v| {
            let Value::Array(x) = entry(entry(v, "variables"), "F") else {
                panic!("F is no array")
            };
            x.pop();
        });
        refused(&mut f, &b, "F one short");
        let b = forged(&blob, |v| {
            let Value::Map(m) = entry(v, "variables") else {
                panic!("no variables")
            };
            m.retain(|(k, _)| k.as_text() != Some("M"));
        });
        let msgs = refused(&mut f, &b, "M missing");
        assert!(msgs.iter().any(|m| m.contains("`M`")), "{msgs:?}");
        // a field of the wrong type, and one the format does not have
        let b = forged(&blob, |v| *entry(v, "dirty") = Value::Text("yes".into()));
        refused(&mut f, &b, "dirty = \"yes\"");
        let b = forged(&blob, |v| {
            let Value::Map(m) = v else { panic!("no map") };
            m.push((Value::Text("extra".into()), Value::Bool(true)));
        });
        refused(&mut f, &b, "an unknown field");
        // an invalid parameter inside a blob whose solver is to be rebuilt
        let b = forged(&blob, |v| {
            *entry(entry(v, "variables"), "nu") = Value::Array(vec![Value::Float(0.7)]);
        });
        let msgs = refused(&mut f, &b, "nu = 0.7 inside the blob");
        assert!(msgs.iter().any(|m| m.contains("nu")), "{msgs:?}");
    }
}

#[test]
fn a_state_restored_in_the_error_state_accepts_only_what_the_standard_allows() {
    for model in Model::ALL {
        let (mut f, blob) = moved(model, 3);
        // forge the saved state machine state to `Error`
        let b = forged(&blob, |v| *entry(v, "state") = Value::Text("Error".into()));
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
