//! `pcr ik --poses` / `fk --qs` with `--jobs N`: the same CSV as the serial
//! run (`--jobs 1`) within 1e-9 on batches that cross chunk boundaries,
//! with an unreachable row at a chunk start and a branch that a cold start
//! at a chunk start would miss; `--jobs 0` is a usage error.

#[path = "common/reference.rs"]
mod reference;
use reference::ReferencePath;
use std::path::PathBuf;
use std::process::{Command, Output};

fn pcr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pcr"))
        .args(args)
        .output()
        .expect("run pcr")
}

fn stderr(out: &Output) -> String {
    String::from_utf8(out.stderr.clone()).unwrap()
}

fn temp_file(name: &str, contents: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&path, contents).unwrap();
    path
}

/// Header and rows (as numbers, NaN for the empty fields of a failed row)
/// of a CSV output, without its last column, `message` (the reasons are
/// compared on stderr).
fn parse_csv(out: &Output) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_reader(out.stdout.as_slice());
    let mut header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header.pop().as_deref(), Some("message"));
    let number = |f: &str| {
        if f.is_empty() {
            f64::NAN
        } else {
            f.parse().unwrap()
        }
    };
    let rows = r
        .records()
        .map(|rec| {
            let rec = rec.unwrap();
            rec.iter().take(header.len()).map(number).collect()
        })
        .collect();
    (header, rows)
}

/// The rows of stderr that name a row (`row K (line L)`), in order, up to
/// the colon: which rows failed or warned, not the numbers in the reason.
fn row_messages(out: &Output) -> Vec<String> {
    stderr(out)
        .lines()
        .filter(|l| l.contains(" row "))
        .map(|l| l.split(':').take(2).collect::<Vec<_>>().join(":"))
        .collect()
}

/// Every output of `b` within 1e-9 of `a` (relative above 1; the stiffness
/// `K` and the stability margin, an eigenvalue of it, relative to the row's
/// largest entry of `K`); `iterations` and
/// `residual_norm` describe the Newton path, not the answer, and are left
/// out. Flags (converged, stable, branch_changed) must be equal.
fn assert_same_answers(what: &str, h: &[String], a: &[Vec<f64>], b: &[Vec<f64>]) {
    assert_eq!(a.len(), b.len(), "{what}: row count");
    for (k, (ra, rb)) in a.iter().zip(b).enumerate() {
        let k_scale = h
            .iter()
            .zip(ra)
            .filter(|(n, _)| n.starts_with("K["))
            .fold(1.0_f64, |m, (_, x)| m.max(x.abs()));
        for (i, name) in h.iter().enumerate() {
            if name == "iterations" || name == "residual_norm" {
                continue;
            }
            let (x, y) = (ra[i], rb[i]);
            if x.is_nan() && y.is_nan() {
                continue;
            }
            let scale = if name.starts_with("K[") || name == "stability_margin" {
                k_scale
            } else {
                1.0_f64.max(x.abs()).max(y.abs())
            };
            assert!(
                (x - y).abs() <= 1e-9 * scale,
                "{what}: row {}, column {name}: {x} vs {y}",
                k + 1
            );
        }
    }
}

/// Run a batch with `--jobs` 1, 2 and 3 (plus `extra` arguments); all must
/// exit with `code`, name the same rows on stderr and give the same
/// answers. Returns the header and the serial rows.
fn serial_and_parallel_agree(args: &[&str], code: i32, what: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let run = |jobs: &str| {
        let mut a = args.to_vec();
        a.extend(["--jobs", jobs]);
        let out = pcr(&a);
        assert_eq!(out.status.code(), Some(code), "{a:?}: {}", stderr(&out));
        out
    };
    let serial = run("1");
    let (h, rows) = parse_csv(&serial);
    for jobs in ["2", "3"] {
        let out = run(jobs);
        let (hp, rp) = parse_csv(&out);
        assert_eq!(hp, h);
        assert_same_answers(&format!("{what}, --jobs {jobs}"), &h, &rows, &rp);
        assert_eq!(
            row_messages(&out),
            row_messages(&serial),
            "{what}, --jobs {jobs}"
        );
        // stderr carries the row messages and the summary only: no bar
        for line in stderr(&out).lines() {
            assert!(line.starts_with("pcr "), "{what}: stray stderr `{line}`");
        }
    }
    (h, rows)
}

fn column(h: &[String], rows: &[Vec<f64>], name: &str) -> Vec<f64> {
    let i = h.iter().position(|n| n == name).unwrap();
    rows.iter().map(|r| r[i]).collect()
}

/// Rows of the helix batch that are the unreachable pose z = 2 m (0-based).
/// The 240 rows make 10 chunks of 24 rows (`MIN_CHUNK`) for `--jobs 2` and
/// `--jobs 3`. Row 121 (1-based) starts a chunk and the eight rows before
/// it fail too, so a worker warming up there finds nothing converged; row
/// 169 starts another chunk, row 151 fails inside one.
const HOLES: [usize; 11] = [112, 113, 114, 115, 116, 117, 118, 119, 120, 150, 168];

/// 240 poses along one turn of the paper's helix (radius 0.25 m, z 0.4 to
/// 0.55 m), with the unreachable rows [`HOLES`].
fn helix_with_holes() -> String {
    let helix = ReferencePath::named("helix");
    let mut s = String::from("x,y,z,roll,pitch,yaw\n");
    for k in 0..240 {
        if HOLES.contains(&k) {
            s.push_str("0,0,2,0,0,0\n");
            continue;
        }
        let [x, y, z] = helix.at(k as f64 / 239.0);
        s.push_str(&format!("{x:e},{y:e},{z:e},0,0,0\n"));
    }
    s
}

#[test]
fn parallel_ik_batch_with_unreachable_rows_at_chunk_starts_is_the_serial_one() {
    let path = temp_file("jobs_helix.csv", &helix_with_holes());
    let path = path.to_str().unwrap();
    let (h, rows) = serial_and_parallel_agree(&["ik", "--poses", path], 1, "ik helix");
    let converged = column(&h, &rows, "converged");
    let failed: Vec<usize> = (0..rows.len()).filter(|&k| converged[k] == 0.0).collect();
    assert_eq!(failed, HOLES);
    // a failed row has no answer, only its failure code
    let q1 = column(&h, &rows, "q[1]");
    let failure = column(&h, &rows, "failure");
    for k in HOLES {
        assert!(q1[k].is_nan() && failure[k] > 0.0, "row {k}");
    }
    assert!(q1[121].is_finite() && failure[121] == 0.0);

    // every row cold: the same agreement
    serial_and_parallel_agree(&["ik", "--poses", path, "--cold"], 1, "ik helix cold");

    // the default (all cores) gives the serial answers too
    let out = pcr(&["ik", "--poses", path]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let (hd, rd) = parse_csv(&out);
    assert_eq!(hd, h);
    assert_same_answers("ik helix, default --jobs", &h, &rows, &rd);

    // --columns: the same rows, only the outputs asked for
    let (hc, rc) = serial_and_parallel_agree(
        &["ik", "--poses", path, "--columns", "q,failure"],
        1,
        "ik helix, --columns",
    );
    let mut names: Vec<String> = (1..=6).map(|k| format!("q[{k}]")).collect();
    names.push("failure".into());
    assert_eq!(hc[..7], names[..]);
    assert_same_answers(
        "ik helix, --columns",
        &hc[..7],
        &rows_of(&h, &rows, &names),
        &rc,
    );
}

/// The columns `names` of `rows` (header `h`).
fn rows_of(h: &[String], rows: &[Vec<f64>], names: &[String]) -> Vec<Vec<f64>> {
    let cols: Vec<Vec<f64>> = names.iter().map(|n| column(h, rows, n)).collect();
    (0..rows.len())
        .map(|k| cols.iter().map(|c| c[k]).collect())
        .collect()
}

/// FK at the home motor angles: the load goes 0 → 80 N down and back (2 N
/// steps, 0.1 N sideways), past the buckling load, then holds 200 rows at
/// zero load while the side force fades (282 rows, 11 chunks of about 25
/// rows): unstable rows, rows that do not converge near the fold, and jumps
/// back to the stable branch.
fn load_cycle(q: &[f64]) -> String {
    let q = q
        .iter()
        .map(|v| format!("{v:e}"))
        .collect::<Vec<_>>()
        .join(",");
    let mut s = String::from("q1,q2,q3,q4,q5,q6,fx,fy,fz,mx,my,mz\n");
    let loads = (0..=40)
        .chain((0..=40).rev())
        .map(|k| (0.1, -2.0 * f64::from(k)));
    let hold = (0..200).map(|k| (0.1 * (1.0 - f64::from(k) / 200.0), 0.0));
    for (fx, fz) in loads.chain(hold) {
        s.push_str(&format!("{q},{fx:e},0,{fz:e},0,0,0\n"));
    }
    s
}

#[test]
fn parallel_fk_batch_through_a_load_cycle_is_the_serial_one() {
    let home = pcr(&["ik", "--pose", "0,0,0.5,0,0,0"]);
    let v: serde_json::Value = serde_json::from_slice(&home.stdout).unwrap();
    let q: Vec<f64> = v["q"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let path = temp_file("jobs_load_cycle.csv", &load_cycle(&q));
    let path = path.to_str().unwrap();
    // Newton tolerance 1e-11: at the default 1e-10 the serial run's own
    // f_leg in the unloaded hold is only good to about 1e-9 N (it reuses its
    // Newton matrix while the residual creeps up to the tolerance), so two
    // equally valid runs differ there by up to 1.1e-9.
    let robot = temp_file("jobs_tolerance.json", r#"{"tolerance": 1e-11}"#);
    let robot = robot.to_str().unwrap();
    let args = ["fk", "--qs", path, "--robot", robot];
    let code = pcr(&[&args[..], &["--jobs", "1"]].concat())
        .status
        .code()
        .unwrap();
    let (h, rows) = serial_and_parallel_agree(&args, code, "fk load cycle");
    assert!(column(&h, &rows, "stable").contains(&0.0));
}

/// IK at z = 0.5 m twisting to yaw 1.75 rad in 150 rows, then holding the
/// twist for 150 rows while x goes to 2 cm (300 rows, 12 chunks of 25
/// rows). Past about 1.55 rad the warm path
/// stays on a branch with the cranks near 78° that a cold start does not
/// find (it lands near 38°), so every chunk that starts in the hold must be
/// continued from the one before.
fn twist_and_hold() -> String {
    let mut s = String::from("x,y,z,roll,pitch,yaw\n");
    for k in 0..150 {
        s.push_str(&format!("0,0,0.5,0,0,{:e}\n", 1.75 * f64::from(k) / 149.0));
    }
    for k in 0..150 {
        s.push_str(&format!(
            "{:e},0,0.5,0,0,1.75\n",
            0.02 * f64::from(k) / 149.0
        ));
    }
    s
}

#[test]
fn parallel_ik_batch_follows_the_serial_branch_that_a_cold_start_misses() {
    let path = temp_file("jobs_twist.csv", &twist_and_hold());
    let path = path.to_str().unwrap();
    let (h, warm) = serial_and_parallel_agree(&["ik", "--poses", path], 0, "ik twist");
    // the batch really needs continuation: cold starts in the hold give
    // another configuration than the warm path
    let (_, cold) = parse_csv(&pcr(&["ik", "--poses", path, "--cold", "--jobs", "1"]));
    let q_warm = column(&h, &warm, "q[1]");
    let q_cold = column(&h, &cold, "q[1]");
    for k in [150, 200, 250, 299] {
        assert!(
            (q_warm[k] - q_cold[k]).abs() > 0.1,
            "row {}: warm {} and cold {} on the same branch",
            k + 1,
            q_warm[k],
            q_cold[k]
        );
    }
}

#[test]
fn jobs_must_be_a_positive_number_and_batch_only() {
    let path = temp_file("jobs_small.csv", "x,y,z,roll,pitch,yaw\n0,0,0.5,0,0,0\n");
    let path = path.to_str().unwrap();
    for (args, needle) in [
        (vec!["ik", "--poses", path, "--jobs", "0"], "at least 1"),
        (vec!["ik", "--poses", path, "--jobs", "two"], "whole number"),
        (vec!["ik", "--poses", path, "--jobs=-1"], "whole number"),
        (
            vec!["ik", "--pose", "0,0,0.5,0,0,0", "--jobs", "2"],
            "batch mode only",
        ),
    ] {
        let out = pcr(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(out.stdout.is_empty(), "{args:?}");
        let err = stderr(&out);
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    // a batch smaller than a chunk with many jobs still runs
    let out = pcr(&["ik", "--poses", path, "--jobs", "16"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(parse_csv(&out).1.len(), 1);
}
