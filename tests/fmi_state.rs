//! FMU state: get/set/free, serialize/deserialize round trips, refused blobs.

mod fmi_common;

use std::ptr::null_mut;

use fmi_common::*;
use pcr_fmu::fmi::fmi2::common::*;
use pcr_fmu::fmi::fmi2::types::fmi2FMUstate;
use pcr_fmu::fmi::{FmuRobot, Model, ROBOT_RESOURCE};

const POSE: [&str; 6] = ["p[1]", "p[2]", "p[3]", "rpy[1]", "rpy[2]", "rpy[3]"];

fn pose(k: usize) -> [f64; 6] {
    let s = k as f64 * 0.1;
    [
        0.01 * s,
        -0.005 * s,
        0.5 - 0.003 * s,
        0.01 * s,
        -0.01 * s,
        0.02 * s,
    ]
}

fn run(f: &Fmu, from: usize, to: usize) -> Vec<u64> {
    let all = f.real_outputs();
    let mut bits = Vec::new();
    for k in from..to {
        assert_eq!(f.set_real(&POSE, &pose(k)), OK);
        assert_eq!(f.step(k as f64 * 0.1, 0.1), OK);
        bits.extend(f.get_real_vr(&all).1.iter().map(|v| v.to_bits()));
    }
    bits
}

fn get_state(f: &Fmu) -> fmi2FMUstate {
    let mut s: fmi2FMUstate = null_mut();
    // SAFETY: live instance, writable slot.
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut s) }, OK);
    s
}

fn blob(f: &Fmu, s: fmi2FMUstate) -> Vec<u8> {
    let mut size = 0;
    // SAFETY: live instance and state; buffer of the reported size.
    unsafe {
        assert_eq!(fmi2SerializedFMUstateSize(f.c, s, &mut size), OK);
        let mut b = vec![0u8; size];
        assert_eq!(
            fmi2SerializeFMUstate(f.c, s, b.as_mut_ptr().cast(), size),
            OK
        );
        assert_eq!(
            fmi2SerializeFMUstate(f.c, s, b.as_mut_ptr().cast(), size - 1),
            ERROR
        );
        b
    }
}

fn deserialize(f: &Fmu, b: &[u8]) -> (fmi2Status, fmi2FMUstate) {
    let mut s: fmi2FMUstate = null_mut();
    // SAFETY: live instance, readable bytes, writable slot.
    let st = unsafe { fmi2DeSerializeFMUstate(f.c, b.as_ptr().cast(), b.len(), &mut s) };
    (st, s)
}

use pcr_fmu::fmi::fmi2::types::fmi2Status;

fn free(f: &Fmu, mut s: fmi2FMUstate) {
    // SAFETY: a live state of this FMU.
    assert_eq!(unsafe { fmi2FreeFMUstate(f.c, &mut s) }, OK);
    assert!(s.is_null());
}

#[test]
fn restored_state_reproduces_outputs_and_next_steps_bit_for_bit() {
    let f = Fmu::new(Model::Inverse);
    assert_eq!(f.init(), OK);
    run(&f, 0, 3);
    let s = get_state(&f);
    let (_, now) = f.get_real_vr(&f.real_outputs());
    let ahead = run(&f, 3, 6);
    // SAFETY: live state.
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, OK);
    assert_eq!(f.get_real_vr(&f.real_outputs()).1, now);
    assert_eq!(run(&f, 3, 6), ahead);
    // Getting into an existing state overwrites it.
    let mut again = s;
    // SAFETY: live instance and state.
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut again) }, OK);
    assert_eq!(again, s);
    free(&f, s);
}

#[test]
fn rollback_after_discard_continues_stepping() {
    let f = Fmu::new(Model::Inverse);
    assert_eq!(f.init(), OK);
    let s = get_state(&f);
    assert_eq!(f.set_real(&["p[3]"], &[1.6]), OK);
    assert_eq!(f.step(0.0, 0.1), DISCARD);
    // SAFETY: live state.
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, OK);
    assert_eq!(f.set_real(&["p[3]"], &[0.49]), OK);
    assert_eq!(f.step(0.0, 0.1), OK);
    assert_eq!(f.get_bool("converged"), (OK, true));
    free(&f, s);
}

#[test]
fn serialized_state_restores_in_another_instance() {
    for model in Model::ALL {
        let a = Fmu::new(model);
        assert_eq!(a.set_real(&["m_platform"], &[0.3]), OK);
        assert_eq!(a.init(), OK);
        if model == Model::Inverse {
            run(&a, 0, 3);
        } else {
            assert_eq!(a.set_real(&["q[2]", "F[1]"], &[0.42, 0.7]), OK);
            assert_eq!(a.step(0.0, 0.3), OK);
        }
        let s = get_state(&a);
        let b1 = blob(&a, s);
        let (_, want) = a.get_real_vr(&a.real_outputs());

        let b = Fmu::new(model);
        let (st, restored) = deserialize(&b, &b1);
        assert_eq!(st, OK, "{:?}", b.lines());
        // SAFETY: live state.
        assert_eq!(unsafe { fmi2SetFMUstate(b.c, restored) }, OK);
        assert_eq!(
            b.get_real_vr(&b.real_outputs()).1,
            want,
            "outputs bit for bit"
        );
        assert_eq!(b.get_real(&["m_platform"]).1, vec![0.3]);
        assert_eq!(blob(&b, restored), b1, "re-serialization is identical");
        // The next steps are bit-identical too.
        if model == Model::Inverse {
            assert_eq!(run(&a, 3, 6), run(&b, 3, 6));
        } else {
            for f in [&a, &b] {
                assert_eq!(f.set_real(&["q[3]", "M[2]"], &[0.37, -0.05]), OK);
                assert_eq!(f.step(0.3, 0.1), OK);
            }
            assert_eq!(
                a.get_real_vr(&a.real_outputs()),
                b.get_real_vr(&b.real_outputs())
            );
        }
        free(&a, s);
        free(&b, restored);
    }
}

#[test]
fn blobs_of_another_model_version_or_corrupt_are_refused() {
    let fwd = Fmu::new(Model::Forward);
    let inv = Fmu::new(Model::Inverse);
    assert_eq!(inv.init(), OK);
    let s = get_state(&inv);
    let good = blob(&inv, s);
    assert_eq!(deserialize(&fwd, &good).0, ERROR);
    assert!(fwd.logged(ERROR, "not of PcrForward"));
    let mut flipped = good.clone();
    let mid = flipped.len() / 2;
    flipped[mid] ^= 0x40;
    assert_eq!(deserialize(&inv, &flipped).0, ERROR);
    let mut version = good.clone();
    version[8] = 99;
    assert_eq!(deserialize(&inv, &version).0, ERROR);
    assert!(inv.logged(ERROR, "format version 99"));
    assert_eq!(deserialize(&inv, &good[..good.len() - 1]).0, ERROR);
    assert_eq!(deserialize(&inv, b"").0, ERROR);
    // An in-memory state of another model is refused too.
    // SAFETY: live state (of the other model).
    assert_eq!(unsafe { fmi2SetFMUstate(fwd.c, s) }, ERROR);
    let (ok, back) = deserialize(&inv, &good);
    assert_eq!(ok, OK);
    free(&inv, back);
    free(&inv, s);
}

/// A state of an FMU for a described robot (the CSG benchmark, its
/// description in the resources) restores in another instance of that FMU:
/// the outputs and the next steps are the original's bit for bit. The
/// shipped PcrInverse refuses the blob by its GUID, and the described FMU
/// refuses a state of the shipped one, serialized or in memory.
#[test]
fn a_described_robots_state_restores_with_its_robot_and_only_there() {
    let description = pcr_fmu::model::presets::csg_benchmark();
    let dir = std::env::temp_dir()
        .join(format!("pcr_fmi_state_{}", std::process::id()))
        .join("resources");
    std::fs::create_dir_all(&dir).unwrap();
    let text = serde_json::to_string_pretty(&description).unwrap();
    std::fs::write(dir.join(ROBOT_RESOURCE), &text).unwrap();
    let guid = FmuRobot::from_text(&text)
        .unwrap()
        .token(Model::Inverse, false);
    assert_ne!(guid, pcr_fmu::fmi::guid(Model::Inverse));
    let uri = format!("file://{}", dir.display());
    let described = || Fmu::with_resources(Model::Inverse, &guid, &uri, true).unwrap();
    let home = description.home;
    let run = |f: &Fmu, from: usize, to: usize| {
        let all = f.real_outputs();
        let mut bits = Vec::new();
        for k in from..to {
            let s = k as f64 * 0.002;
            let [x, y, z] = home.position;
            let [roll, pitch, yaw] = home.rpy;
            let p = [x + s, y - s, z - s, roll, pitch, yaw + 5.0 * s];
            assert_eq!(f.set_real(&POSE, &p), OK);
            assert_eq!(f.step(k as f64 * 0.1, 0.1), OK, "{:?}", f.lines());
            bits.extend(f.get_real_vr(&all).1.iter().map(|v| v.to_bits()));
        }
        bits
    };
    let a = described();
    assert_eq!(a.init(), OK, "{:?}", a.lines());
    run(&a, 0, 3);
    let s = get_state(&a);
    let b1 = blob(&a, s);
    let (_, want) = a.get_real_vr(&a.real_outputs());
    let b = described();
    let (st, restored) = deserialize(&b, &b1);
    assert_eq!(st, OK, "{:?}", b.lines());
    // SAFETY: live state.
    assert_eq!(unsafe { fmi2SetFMUstate(b.c, restored) }, OK);
    assert_eq!(b.get_real_vr(&b.real_outputs()).1, want);
    assert_eq!(run(&a, 3, 6), run(&b, 3, 6));
    free(&a, s);
    free(&b, restored);

    let shipped = Fmu::new(Model::Inverse);
    assert_eq!(deserialize(&shipped, &b1).0, ERROR);
    assert!(shipped.logged(ERROR, "GUID"), "{:?}", shipped.lines());
    assert_eq!(shipped.init(), OK);
    let s = get_state(&shipped);
    let theirs = blob(&shipped, s);
    // SAFETY: a live state (of another instance, which is refused).
    assert_eq!(unsafe { fmi2SetFMUstate(b.c, s) }, ERROR);
    free(&shipped, s);
    assert_eq!(deserialize(&b, &theirs).0, ERROR);
    assert!(b.logged(ERROR, "GUID"), "{:?}", b.lines());
    std::fs::remove_dir_all(dir.parent().unwrap()).unwrap();
}

/// The format version of a blob (after the 8-byte magic).
fn format_version(b: &[u8]) -> u32 {
    u32::from_le_bytes(b[8..12].try_into().unwrap())
}

/// Every PcrInverse FMI 2.0 Co-Simulation state a release wrote
/// (`tests/published/`): one of this FMU's format restores, one of an older
/// format is refused with a message that says so.
#[test]
fn published_blobs_are_read_or_refused_by_their_format() {
    let inv = Fmu::new(Model::Inverse);
    assert_eq!(inv.init(), OK);
    let s = get_state(&inv);
    let current = format_version(&blob(&inv, s));
    free(&inv, s);
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/published");
    let mut seen = 0;
    for release in std::fs::read_dir(&root).unwrap() {
        let path = release.unwrap().path().join("PcrInverse-fmi2cs.fmustate");
        let Ok(b) = std::fs::read(&path) else {
            continue;
        };
        seen += 1;
        let version = format_version(&b);
        assert!(version <= current, "{}: format {version}", path.display());
        let (st, restored) = deserialize(&inv, &b);
        if version == current {
            assert_eq!(st, OK, "{}: {:?}", path.display(), inv.lines());
            free(&inv, restored);
        } else {
            assert_eq!(st, ERROR, "{}", path.display());
            assert!(restored.is_null());
            assert!(
                inv.logged(
                    ERROR,
                    &format!("format version {version}: an earlier release")
                ),
                "{:?}",
                inv.lines()
            );
        }
    }
    assert!(seen > 0, "no published state in {}", root.display());
}

/// With `continue_on_failure`, a failed solve leaves the error of the last
/// solve set; the serialised state keeps it, so after deserialize + set the
/// next step returns fmi2Warning, as after the in-memory restore.
#[test]
fn a_failed_solve_survives_serialisation_with_continue_on_failure() {
    let f = Fmu::new(Model::Inverse);
    assert_eq!(f.set_bool("continue_on_failure", true), OK);
    assert_eq!(f.init(), OK);
    assert_eq!(f.step(0.0, 0.1), OK);
    assert_eq!(f.set_real(&["p[3]"], &[1.6]), OK);
    assert_eq!(f.step(0.1, 0.1), WARNING);
    assert_eq!(f.get_bool("converged"), (OK, false));
    let s = get_state(&f);
    let b = blob(&f, s);
    let (st, restored) = deserialize(&f, &b);
    assert_eq!(st, OK);
    let mut statuses = Vec::new();
    for state in [s, restored] {
        // SAFETY: live instance and state.
        assert_eq!(unsafe { fmi2SetFMUstate(f.c, state) }, OK);
        let step = f.step(0.2, 0.1);
        let (read, y) = f.get_real_vr(&f.real_outputs());
        statuses.push((
            step,
            read,
            y.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        ));
    }
    assert_eq!(statuses[0].0, WARNING, "in memory: {:?}", f.lines());
    assert_eq!(statuses[1], statuses[0], "serialised vs in memory");
    free(&f, s);
    free(&f, restored);
}
