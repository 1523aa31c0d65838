//! `pcr rigid-fk` and `pcr urdf`: the rigid 6-RUS baseline of model.md
//! (straight chord legs), its forward kinematics and its URDF.

use std::io::Write;
use std::process::ExitCode;

use pcr_fmu::rigid::urdf::Urdf;
use pcr_fmu::rigid::{RigidError, RigidRobot};
use pcr_fmu::{Pose, Wrench, LEGS};
use serde::Serialize;

use crate::args::{RigidFkArgs, UrdfArgs};
use crate::batch;
use crate::output::{self, number};
use crate::problem::{robot_from, Failure};

/// `pcr urdf`: the URDF of the rigid robot on stdout.
pub fn urdf(args: &UrdfArgs, robot: Option<&str>) -> Result<ExitCode, Failure> {
    let robot = robot_from(robot, args.platform_mass, false, None)?;
    rus_only(&robot)?;
    let text = Urdf::new(&RigidRobot::new(&robot)).xml();
    let mut stdout = std::io::stdout().lock();
    stdout.write_all(text.as_bytes())?;
    stdout.flush()?;
    Ok(ExitCode::SUCCESS)
}

/// Pose reached by the rigid robot, SI units, world frame; the field order is
/// the JSON key order and the CSV column order.
#[derive(Debug, Clone, Serialize)]
struct RigidOutputs {
    /// Motor angles q1 of legs 1–6, rad (the input).
    q: [f64; LEGS],
    /// Platform position, m.
    p: [f64; 3],
    /// Platform roll, pitch, yaw (ZYX), rad.
    rpy: [f64; 3],
    /// Platform orientation, unit quaternion (w, x, y, z).
    quat: [f64; 4],
    /// Universal-joint angles q2, q3 of leg i (model.md, motor frame), rad.
    q_u: [[f64; 2]; LEGS],
    /// Newton met the leg-length tolerance.
    converged: bool,
}

impl RigidOutputs {
    fn of(rigid: &RigidRobot, q: [f64; LEGS], pose: &Pose) -> Result<Self, RigidError> {
        let legs = rigid.ik(pose)?;
        let rpy = pose.rpy();
        Ok(Self {
            q,
            p: pose.position.into(),
            rpy: rpy.into(),
            quat: pose.quat(),
            q_u: legs.map(|a| [a.q2, a.q3]),
            converged: true,
        })
    }

    fn failed(q: [f64; LEGS]) -> Self {
        let n = f64::NAN;
        Self {
            q,
            p: [n; 3],
            rpy: [n; 3],
            quat: [n; 4],
            q_u: [[n; 2]; LEGS],
            converged: false,
        }
    }

    fn csv_header() -> Vec<String> {
        let mut h = Vec::new();
        for (name, n) in [("q", LEGS), ("p", 3), ("rpy", 3), ("quat", 4)] {
            h.extend((1..=n).map(|i| format!("{name}[{i}]")));
        }
        for i in 1..=LEGS {
            h.extend((1..=2).map(|j| format!("q_u[{i},{j}]")));
        }
        h.push("converged".into());
        h
    }

    fn csv_record(&self) -> Vec<String> {
        let nums = self
            .q
            .iter()
            .chain(&self.p)
            .chain(&self.rpy)
            .chain(&self.quat)
            .chain(self.q_u.iter().flatten());
        let mut r: Vec<String> = nums.map(|x| number(*x)).collect();
        r.push(if self.converged { "1" } else { "0" }.to_owned());
        r
    }
}

/// Rigid FK of `q` from `guess`; the solved pose and its outputs.
fn solve(
    rigid: &RigidRobot,
    q: [f64; LEGS],
    guess: &Pose,
) -> Result<(Pose, RigidOutputs), RigidError> {
    let pose = rigid.fk(&q, guess)?;
    Ok((pose, RigidOutputs::of(rigid, q, &pose)?))
}

/// `pcr rigid-fk`: one JSON object (`--q`) or a CSV (`--qs`).
pub fn fk(args: &RigidFkArgs, robot: Option<&str>) -> Result<ExitCode, Failure> {
    let robot = robot_from(robot, None, false, None)?;
    rus_only(&robot)?;
    let rigid = RigidRobot::new(&robot);
    if let Some(path) = &args.qs {
        let rows = batch::read(path, &batch::Q_COLUMNS, Wrench::default(), false)?;
        if rows.iter().any(|r| r.wrench != Wrench::default()) {
            return Err(Failure::Usage(format!(
                "{}: rigid-fk is kinematics only, the file must not load the platform",
                path.display()
            )));
        }
        return batch_fk(&rigid, &rows);
    }
    let q = args
        .q
        .ok_or_else(|| Failure::Usage("no input given".into()))?;
    let (_, out) = solve(&rigid, q, &Pose::home())
        .map_err(|e| Failure::Run(format!("rigid-fk failed: {e}")))?;
    output::print_json(&out, args.pretty)?;
    Ok(ExitCode::SUCCESS)
}

fn batch_fk(rigid: &RigidRobot, rows: &[batch::Row]) -> Result<ExitCode, Failure> {
    let io = |e: csv::Error| match e.into_kind() {
        csv::ErrorKind::Io(e) => Failure::from(e),
        other => Failure::Run(format!("writing stdout: {other:?}")),
    };
    let mut writer = csv::Writer::from_writer(std::io::stdout().lock());
    writer
        .write_record(RigidOutputs::csv_header())
        .map_err(io)?;
    let mut guess = Pose::home();
    let mut failed = 0;
    for (k, row) in rows.iter().enumerate() {
        let out = match solve(rigid, row.input, &guess) {
            Ok((pose, out)) => {
                guess = pose;
                out
            }
            Err(e) => {
                failed += 1;
                eprintln!(
                    "pcr rigid-fk: row {} (line {}) failed: {e}",
                    k + 1,
                    row.line
                );
                RigidOutputs::failed(row.input)
            }
        };
        writer.write_record(out.csv_record()).map_err(io)?;
    }
    writer.flush()?;
    if failed > 0 {
        eprintln!(
            "pcr rigid-fk: {failed} of {} rows did not converge",
            rows.len()
        );
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

/// The rigid model is that of a 6-RUS robot (revolute bases, spherical tips).
fn rus_only(robot: &pcr_fmu::Robot) -> Result<(), Failure> {
    if robot.is_rus() {
        Ok(())
    } else {
        Err(Failure::Usage(
            "the rigid model is a 6-RUS robot's (revolute_universal bases, spherical tips)".into(),
        ))
    }
}
