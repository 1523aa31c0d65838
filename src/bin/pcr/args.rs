//! Command-line arguments of `pcr` (clap derive) and their value parsers.
//!
//! Every vector argument is a comma-separated list of finite numbers in SI
//! units (m, rad, N, N·m); a wrong count, a non-number or a NaN/inf is a
//! usage error (exit code 2).

use std::path::PathBuf;

use clap::{ArgGroup, Args, Parser, Subcommand, ValueEnum};
use nalgebra::Vector3;
use pcr_fmu::solver::Checks;
use pcr_fmu::{Robot, Wrench};

use crate::failure::Failure;
use crate::problem::robot_from;

const ABOUT: &str =
    "Statics of six-legged parallel continuum robots with Cosserat rods (PACOMA by default)";

const LONG_ABOUT_HEAD: &str = "\
Statics (kinetostatics) of six-legged parallel continuum robots with coupled
Cosserat rods (the 6-RUS PACOMA by default, any robot with --robot): inverse
(pose + wrench -> actuator coordinates) and forward (actuator coordinates +
wrench -> pose), tolerance 1e-10 by default.

Units are SI: m, rad, N, N.m, kg. Angles are in radians.

Frames: the world frame has z up, its origin at the centre of the base
triangle (the motors lie in the plane z = 0); gravity is (0, 0, -9.81) m/s^2.
The platform pose is the position p (m, world) of the platform origin and the
orientation R = Rz(yaw) Ry(pitch) Rx(roll) (roll, pitch, yaw about the fixed
world axes x, y, z: the ZYX convention). The external force F (N) and moment
M (N.m) act on the platform at its origin, world frame; the platform weight
m_platform * g is added to F.

Output of a single solve: one JSON object whose keys are the outputs (the FMU
variable names; arrays nested row-major, flags as true/false, NaN as null):
";

const LONG_ABOUT_TAIL: &str = "\
  centerlines[6][N][3], m: (with --centerlines) rod centre lines, world frame

A solve that fails prints the same object with converged = false, its failure
code, a message, and every other output null (see FAILURES below). With
--checks off the outputs of the checks are null: stable, stability_margin and
K (no stability test) and error_estimate (no error estimate).

Batch mode (ik --poses, fk --qs) writes CSV; see `pcr ik --help`.

Wrench sensing: `pcr wrench --q ... --tau ...` finds the external wrench
that the measured actuator efforts tau balance; see `pcr wrench --help`.

The rigid 6-RUS of model.md (straight chord legs): `pcr rigid-fk --q ...`
is its forward kinematics, `pcr urdf > pcr_rigid.urdf` its URDF (PyBullet,
ROS/RViz); see their --help.

Calibration from measured poses: `pcr calibrate --data samples.csv --fit
E,precurvature,lengths,mass,offsets` fits the --robot model to them, `pcr
calibrate --synthesize N` writes synthetic samples; see its --help.

Examples:
  pcr ik --pose 0,0,0.5,0.1745,0,0 --legacy-bcs
  pcr fk --q 0.39,0.39,0.39,0.39,0.39,0.39 --force=0,0,-5 --pretty
  pcr ik --poses path.csv > solution.csv

Exit codes: 0 success; 1 a solve did not converge (the reason on stderr; in
batch mode after all rows are written) or stdout could not be written; 2 bad arguments, robot file or input
file (one line on stderr).";

/// The failure codes, one line each.
fn failure_help() -> String {
    let mut s = String::from("\n\nFAILURES (the failure output):\n");
    for f in pcr_fmu::solver::FAILURES {
        s.push_str(&format!("  {} {}: {}\n", f.code, f.name, f.description));
    }
    s
}

/// `--help` of `pcr`: the outputs from the solver's output table.
fn long_about() -> String {
    format!(
        "{LONG_ABOUT_HEAD}{}{LONG_ABOUT_TAIL}{}",
        crate::output::help_table(),
        failure_help()
    )
}

const BATCH_HELP: &str = "\
Batch mode: the rows of the input CSV are solved in order, each warm-started
from the last converged row (--cold: every row from the rigid-model guess).
The CSV output on stdout has one row per input row, with one column per
element of every output of `pcr --help` in its order (p[1]..p[3], ...,
f_leg[1,1]..f_leg[6,3] leg-major, ..., converged, ..., failure, K[1,1]..K[6,6],
n0[1,1]..n0[6,3], mz[1]..mz[6]), then message
(units as for the JSON output; names containing a comma are quoted, as CSV
requires). --columns q,tau,stable writes only the outputs named (in the
table's order), then message (always written, and accepted in the list). The optional wrench columns fx,fy,fz (N) and mx,my,mz (N.m) are
world-frame, at the platform origin. Without wrench columns in the input, every
row uses --force/--moment (default zero); with them, --force/--moment are not
allowed.

--jobs N solves contiguous chunks of rows on N threads (default: all cores;
--jobs 1 is the serial run). The result is the serial run's: where a chunk
starts, the serial warm path is continued into it until the two agree, and
the chunk is re-solved along that path where they do not, so every row is on
the same branch and grid and within 1e-9 of --jobs 1 (K and the stability
margin relative to the largest entry of K; iterations may differ where a
thread reuses its Newton matrix a row longer). Rows are
written in input order. On a terminal, a progress bar appears on stderr once
a batch has run for a second.

--checks off solves without the stability test and the error estimate:
stable, stability_margin, K and error_estimate are then empty fields (null in
the JSON of a single solve). Without the estimate an automatic grid
(rod_steps = 0) keeps the rods resolved: the fewest steps, from 4 up, on which
no step spans more than 2.5 rad of a rod's bending (docs/model.md); their error
is not known. For a grid of your choice set rod_steps in a robot file (`pcr
robot show NAME`), one that a finer grid or a run with --checks on shows to be
fine enough; on the same grid the answers are those of --checks on within the
solver tolerance. An accuracy (--accuracy, below) needs the estimate: with
one, --checks off leaves out the stability test alone, and the estimate is
written and refines the grid. --checks on (the default) computes both for
every row. Any output without a value is an empty field: those of the checks
with --checks off, and K and
stability_margin where a rod's Jacobi matrix is singular at its tip.

A row that does not converge is written with converged = 0, its failure code
and the reason in message; every other field of the row is empty (stable and
stability_margin too), so no failed row passes for an answer. The reason is
also printed on stderr, the later rows are still solved (warm from the last
converged row), and the exit code is 1.

Robot (--robot NAME|FILE.json, before or after the subcommand): a preset
(`pcr robots` lists them; default pacoma), a robot description (a JSON object
with `legs`, as `pcr robot show NAME` prints it; docs/robots.md), or PACOMA
parameters (a JSON object with any of the fields b, D, t, d, l1, L, r, E, nu,
rho, kappa, m_platform, gravity, legacy_bcs, tolerance, max_iterations,
rod_steps, accuracy; SI units, defaults: PACOMA). Unknown fields are an error.
--platform-mass, --legacy-bcs and --accuracy override the robot's. The
actuator coordinates q are crank angles (rad) or inserted lengths (m), and
tau their efforts (N.m or N), by the legs' base joints.

Accuracy (--accuracy A, the field accuracy of PACOMA parameters, or
solver.accuracy of a description): the error_estimate output of every solve
(q in rad or m for ik; p in m and rpy in rad for fk) is kept at or below A
(1e-12 to 1e-3): the automatic rod grid (rod_steps = 0, which it needs)
refines until the discretisation part is at most A/2, and Newton stops at a
residual of at most A/10 (m, N, N.m) and goes on where the solver's part
exceeds A/2. The default, 0, keeps the discretisation part at most 1e-9 with
the residual at most tolerance (1e-10): the fastest grid, its estimate
reported as it is.";

/// `pcr`: command line of the statics solver of six-legged PCRs.
#[derive(Debug, Parser)]
#[command(name = "pcr", version, about = ABOUT, long_about = long_about())]
pub struct Cli {
    /// The problem to solve.
    #[command(subcommand)]
    pub command: Command,
    /// The robot: a preset name (`pcr robots`) or a JSON file (a description or PACOMA parameters) [default: pacoma].
    #[arg(long, global = true, value_name = "NAME|FILE.json")]
    pub robot: Option<String>,
}

/// The two problems, and the rigid 6-RUS baseline.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Inverse statics: platform pose (+ wrench) -> actuator coordinates.
    #[command(after_long_help = BATCH_HELP)]
    Ik(IkArgs),
    /// Forward statics: actuator coordinates (+ wrench) -> platform pose.
    #[command(after_long_help = BATCH_HELP)]
    Fk(FkArgs),
    /// Forward kinematics of the rigid 6-RUS (straight chord legs): motor angles -> pose.
    #[command(after_long_help = RIGID_FK_HELP)]
    RigidFk(RigidFkArgs),
    /// URDF of the rigid 6-RUS on stdout (PyBullet, ROS/RViz).
    #[command(after_long_help = URDF_HELP)]
    Urdf(UrdfArgs),
    /// Robot parameters as JSON: the PACOMA defaults, or a --robot file completed.
    Params(crate::params::ParamsArgs),
    /// The preset robots, one per line: name and summary.
    Robots,
    /// A robot's full description as JSON (`pcr robot show NAME > my.json`, then `--robot my.json`).
    #[command(subcommand)]
    Robot(RobotCommand),
    /// Fit model parameters (E, precurvature, lengths, mass, actuator offsets) to measured poses.
    #[command(after_long_help = CALIBRATE_HELP)]
    Calibrate(CalibrateArgs),
    /// An FMU for the --robot robot, with the binaries of the shipped FMUs (docs/robots.md).
    Fmu(crate::fmu::FmuArgs),
    /// Wrench sensing: actuator coordinates + measured efforts -> external wrench (docs/estimation.md).
    Wrench(WrenchArgs),
}

/// `pcr robot …`.
#[derive(Debug, Subcommand)]
pub enum RobotCommand {
    /// Print the description of preset NAME (or of --robot) as pretty JSON.
    Show {
        /// A preset name (`pcr robots`); without it, the --robot robot.
        name: Option<String>,
    },
}

const RIGID_FK_HELP: &str = "\
The rigid 6-RUS of model.md (\"Rigid 6-RUS\"): straight rigid legs, the chords
2 sin(kappa L / 2) / kappa of the stress-free rods, from the crank tips to the
spherical joints; pure kinematics (no load, no elasticity), solved by Newton
on the six leg lengths to 1e-13 m starting from the home pose.

Output: JSON with q[6] (rad), p[3] (m), rpy[3] (rad, ZYX), quat[4] (w,x,y,z)
and q_u[6][2] (universal-joint angles q2, q3 of model.md, rad). With
--qs FILE.csv (header q1,...,q6) a CSV with the columns q[1]..q[6], p[1]..p[3],
rpy[1]..rpy[3], quat[1]..quat[4], q_u[1,1]..q_u[6,2], converged; each row
starts from the last converged pose. A row that does not converge is written
with converged = 0 and NaN values, the reason on stderr, exit code 1.";

const URDF_HELP: &str = "\
Writes the URDF of the rigid 6-RUS to stdout (pcr urdf > pcr_rigid.urdf):
base, six cranks on the revolute joints motor1..motor6 (limits -20..90 deg),
universal joints ujoint<i>_y / ujoint<i>_x, straight legs of the chord length,
and the platform carried by leg 1 through the ball joint leg1_ball_x/y/z.
URDF has no closed chains: the links leg<i>_end and platform_joint<i>,
i = 2..6, are ball joints that a simulator closes with a point-to-point
constraint (their origins coincide). Frames are those of model.md; the
platform link frame is the platform frame. Masses: the rod mass rho pi r^2 L
per leg, m_platform on the platform (at least 0.05 kg), aluminium cranks.";

/// Arguments of `pcr rigid-fk`.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("input").required(true).args(["q", "batch"])))]
pub struct RigidFkArgs {
    /// Motor angles q1 of legs 1-6, rad (q1 = 0: crank horizontal, outwards).
    #[arg(
        long,
        value_name = "Q1,...,Q6",
        value_parser = parse_vec::<6>,
        allow_hyphen_values = true
    )]
    pub q: Option<[f64; 6]>,
    /// Batch: CSV with header q1,q2,q3,q4,q5,q6.
    #[arg(long = "qs", id = "batch", value_name = "FILE.csv")]
    pub qs: Option<PathBuf>,
    /// Single solve only: pretty-print the JSON.
    #[arg(long, conflicts_with = "batch")]
    pub pretty: bool,
}

/// Arguments of `pcr urdf`.
#[derive(Debug, Args)]
pub struct UrdfArgs {
    /// Platform mass m_platform, kg (overrides --robot).
    #[arg(long, value_name = "KG", value_parser = parse_number, allow_hyphen_values = true)]
    pub platform_mass: Option<f64>,
}

/// Arguments of `pcr ik`.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("input").required(true).args(["pose", "batch"])))]
pub struct IkArgs {
    /// Platform pose: position x,y,z (m, world) and roll,pitch,yaw (rad, ZYX).
    #[arg(
        long,
        value_name = "X,Y,Z,ROLL,PITCH,YAW",
        value_parser = parse_vec::<6>,
        allow_hyphen_values = true
    )]
    pub pose: Option<[f64; 6]>,
    /// Batch: CSV with header x,y,z,roll,pitch,yaw, optionally then fx,fy,fz,mx,my,mz.
    #[arg(long = "poses", id = "batch", value_name = "FILE.csv")]
    pub poses: Option<PathBuf>,
    /// Options shared with `fk`.
    #[command(flatten)]
    pub common: Common,
}

/// Arguments of `pcr fk`.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("input").required(true).args(["q", "batch"])))]
pub struct FkArgs {
    /// Actuator coordinates of legs 1-6: crank angles (rad; PACOMA's q1 = 0
    /// is the crank horizontal, outwards) or inserted lengths (m, prismatic legs).
    #[arg(
        long,
        value_name = "Q1,...,Q6",
        value_parser = parse_vec::<6>,
        allow_hyphen_values = true
    )]
    pub q: Option<[f64; 6]>,
    /// Batch: CSV with header q1,q2,q3,q4,q5,q6, optionally then fx,fy,fz,mx,my,mz.
    #[arg(long = "qs", id = "batch", value_name = "FILE.csv")]
    pub qs: Option<PathBuf>,
    /// Options shared with `ik`.
    #[command(flatten)]
    pub common: Common,
}

const WRENCH_HELP: &str = "\
Solves the forward problem at the actuator coordinates q together with the
external wrench (F, M) at the platform origin (world frame) that makes the
actuator efforts equal the measured tau: Newton on the wrench, each step one
forward solve warm from the last, with the exact sensitivity dtau/d(F, M)
(docs/estimation.md). Units: q in rad (crank) or m (insertion); tau and
tau_std in N.m (crank) or N (insertion); F in N, M in N.m; the platform
weight m_platform * g is part of the model, not of F.

Output of one sample: a JSON object with the forward solution's outputs of
`pcr --help` (p, rpy, quat, q, tau (the model's efforts at the estimate),
f_leg, q_u, residual_norm, iterations, stable, ... K, n0, mz) and then:
F[3], M[3], F_std[3], M_std[3], W_cov[6][6] (null without --tau-std),
condition, ill_conditioned, effort_residual, sensing_iterations, converged,
failure; message when it failed.

Batch (--samples FILE.csv): header q1..q6,tau1..tau6, optionally then
tau_std1..tau_std6 (without them every row uses --tau-std). CSV output: one
row per sample, the columns of the JSON keys with FMI element names (p[1],
..., W_cov[6,6]), then message. A row that fails is written with converged
= 0, its failure code and message, every other field empty; the exit code
is then 1.";

/// `pcr wrench --help`'s tail: the method and the failure codes of sensing.
fn wrench_help() -> String {
    let mut s = format!("{WRENCH_HELP}\n\nFAILURES (the failure output):\n");
    for f in pcr_fmu::estimation::wrench::SENSING_FAILURES {
        s.push_str(&format!("  {} {}: {}\n", f.code, f.name, f.description));
    }
    s
}

/// Arguments of `pcr wrench`.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("input").required(true).args(["q", "samples"])))]
#[command(after_long_help = wrench_help())]
pub struct WrenchArgs {
    /// Actuator coordinates of legs 1-6: crank angles (rad) or inserted lengths (m).
    #[arg(long, value_name = "Q1,...,Q6", value_parser = parse_vec::<6>,
          allow_hyphen_values = true, requires = "tau")]
    pub q: Option<[f64; 6]>,
    /// Measured actuator efforts of legs 1-6: motor torques (N.m) or insertion forces (N).
    #[arg(long, value_name = "T1,...,T6", value_parser = parse_vec::<6>,
          allow_hyphen_values = true, conflicts_with = "samples")]
    pub tau: Option<[f64; 6]>,
    /// Standard deviations of the efforts (N.m or N): the wrench covariance W_cov.
    #[arg(long, value_name = "S1,...,S6", value_parser = parse_vec::<6>)]
    pub tau_std: Option<[f64; 6]>,
    /// Batch: CSV with header q1..q6,tau1..tau6, optionally then tau_std1..tau_std6.
    #[arg(long, value_name = "FILE.csv")]
    pub samples: Option<PathBuf>,
    /// Platform mass m_platform, kg, acting at the platform origin (overrides --robot).
    #[arg(long, value_name = "KG", value_parser = parse_number, allow_hyphen_values = true)]
    pub platform_mass: Option<f64>,
    /// Requested accuracy of the forward solves (as for `pcr fk`; overrides --robot).
    #[arg(long, value_name = "A", value_parser = parse_number)]
    pub accuracy: Option<f64>,
    /// The stability test and the error estimate of the forward solves: on or off.
    #[arg(long, value_enum, value_name = "on|off", default_value_t = Switch::On)]
    pub checks: Switch,
    /// Single sample only: pretty-print the JSON.
    #[arg(long, conflicts_with = "samples")]
    pub pretty: bool,
}

/// Options of both problems.
#[derive(Debug, Args)]
pub struct Common {
    /// External force F on the platform at its origin, N (world) [default: 0,0,0].
    #[arg(
        long,
        value_name = "FX,FY,FZ",
        value_parser = parse_vec::<3>,
        allow_hyphen_values = true
    )]
    pub force: Option<[f64; 3]>,
    /// External moment M on the platform, N.m (world) [default: 0,0,0].
    #[arg(
        long,
        value_name = "MX,MY,MZ",
        value_parser = parse_vec::<3>,
        allow_hyphen_values = true
    )]
    pub moment: Option<[f64; 3]>,
    /// Platform mass m_platform, kg, acting at the platform origin (overrides --robot).
    #[arg(long, value_name = "KG", value_parser = parse_number, allow_hyphen_values = true)]
    pub platform_mass: Option<f64>,
    /// Use the authors' script boundary conditions (model.md; overrides --robot).
    #[arg(long)]
    pub legacy_bcs: bool,
    /// Requested accuracy of the primary outputs (q in rad or m for ik; p in m and rpy in rad for fk): every solve's error_estimate at most A, on a grid refined to meet it; 0 (default): the automatic grid's discretisation part at most 1e-9 (overrides --robot).
    #[arg(long, value_name = "A", value_parser = parse_number)]
    pub accuracy: Option<f64>,
    /// Batch only: solve every row cold (from the rigid-model guess), no warm start.
    #[arg(long)]
    pub cold: bool,
    /// Batch only: solve on N threads (default: all cores); the results are the serial run's.
    #[arg(long, value_name = "N", value_parser = parse_jobs)]
    pub jobs: Option<usize>,
    /// The stability test (stable, stability_margin, K) and the error estimate (error_estimate) of every solve: on, or off (those outputs empty, null in JSON; an automatic grid then keeps the rods resolved, without an estimate of its error; with --accuracy the estimate is still made).
    #[arg(long, value_enum, value_name = "on|off", default_value_t = Switch::On)]
    pub checks: Switch,
    /// Batch only: write only these outputs (comma-separated names of `pcr --help`, e.g. `q,tau,stable`), in table order, then `message` (always written; it may be named); default all.
    #[arg(long, value_name = "NAMES")]
    pub columns: Option<String>,
    /// Single solve only: add the rods' centre lines (6 x N x 3, m, world) as `centerlines`.
    #[arg(long, conflicts_with = "batch")]
    pub centerlines: bool,
    /// Single solve only: pretty-print the JSON.
    #[arg(long, conflicts_with = "batch")]
    pub pretty: bool,
}

/// A two-way choice, `on` or `off`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Switch {
    /// Enabled.
    On,
    /// Disabled.
    Off,
}

impl Common {
    /// The solver checks of `--checks`: the default ones (stability test and
    /// error estimate) for `on`, [`Checks::NONE`] for `off`.
    pub fn checks(&self) -> Checks {
        match self.checks {
            Switch::On => Checks::default(),
            Switch::Off => Checks::NONE,
        }
    }

    /// The robot `robot` (`--robot`: a preset or a file; default pacoma),
    /// with `--platform-mass`, `--legacy-bcs` and `--accuracy` applied,
    /// validated.
    pub fn robot(&self, robot: Option<&str>) -> Result<Robot, Failure> {
        robot_from(robot, self.platform_mass, self.legacy_bcs, self.accuracy)
    }

    /// The wrench of `--force` and `--moment` (N, N·m, world), zero if absent.
    pub fn wrench(&self) -> Wrench {
        let v = |a: Option<[f64; 3]>| Vector3::from(a.unwrap_or([0.0; 3]));
        Wrench::new(v(self.force), v(self.moment))
    }
}

/// Long help of `pcr calibrate`.
pub const CALIBRATE_HELP: &str = "\
Fits parameters of the --robot model to measured samples by weighted
Levenberg-Marquardt on the forward statics (docs/estimation.md).

Input (--data FILE.csv), one row per sample, header
  q1,q2,q3,q4,q5,q6,x,y,z,roll,pitch,yaw[,fx,fy,fz,mx,my,mz]
  q1..q6            actuators as read: crank angles (rad) or inserted lengths (m)
  x,y,z             measured platform origin, world frame, m
  roll,pitch,yaw    measured platform orientation, ZYX, rad
  fx,fy,fz          (optional) applied force at the platform origin, world, N
  mx,my,mz          (optional) applied moment, world, N.m
The platform's own weight is the model's (platform_mass * gravity); without
the wrench columns no other load is applied.

Parameters (--fit, comma-separated groups):
  E             Young's modulus of all rods, Pa (G follows E where the rod gives nu)
  precurvature  x component of all rods' precurvature u*, 1/m
  lengths       stress-free length L[i] of each fixed-length rod, m (6 values;
                revolute legs only: a prismatic leg's length offset is its offset)
  mass          platform mass, kg
  offsets       actuator zero offsets offset[i] (6 values; rad or m):
                q_model = q_measured + offset
Residual of a sample: measured - model position (m) and the rotation vector
log(R_measured R_model^T) (rad, world), divided by --std. The Jacobian columns
of the offsets come from the solver's sensitivities dpose/dq, the others from
central finite differences (step 1e-4 of the value); the output says which.

Output (stdout, JSON): parameters (name, unit, jacobian, initial, value,
std_error), correlation (matrix in the order of parameters), before/after
(RMS and largest position error in m, orientation error in rad), cost_before,
cost_after (1/2 sum of squared weighted residuals), residual_variance
(s^2 = sum r^2 / dof; about 1 where --std are the true deviations), dof,
min_relative_eigenvalue, iterations, converged. The standard errors are
sqrt(diag(s^2 (J^T J)^-1)). --out FILE.json writes the fitted robot
description (`--robot FILE.json` reads it; the offsets are not part of a
description: add them to the encoder readings). --residuals FILE.csv writes
each sample's errors before and after (columns sample, before_dx, before_dy,
before_dz, before_rx, before_ry, before_rz, after_dx, ..., after_rz; m, rad).

Parameters that the data cannot identify (a relative eigenvalue of the
column-normalised information matrix below --identifiability, default 1e-8)
are named on stderr and nothing is fitted (exit code 1).

Synthetic data (--synthesize N): N samples of the --robot robot taken as the
truth, written as the CSV above to stdout: poses uniform within --spread of
its home pose, the actuators of its inverse solution minus --offsets (an
encoder whose zero is off), loads uniform within --load, the pose with
Gaussian noise --noise. Example:
  pcr robot show pacoma > truth.json   # edit E, kappa, lengths, ...
  pcr calibrate --robot truth.json --synthesize 40 --load 2,0.1 > samples.csv
  pcr calibrate --robot pacoma --data samples.csv --fit E,precurvature,lengths,mass,offsets \\
      --out fitted.json --residuals residuals.csv --pretty

Exit codes: 0 fitted; 1 a solve failed, the data cannot identify a parameter,
or no convergence; 2 bad arguments, robot or data file.";

/// Arguments of `pcr calibrate`.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("input").required(true).args(["data", "synthesize"])))]
pub struct CalibrateArgs {
    /// The measured samples: CSV with header q1..q6,x,y,z,roll,pitch,yaw, optionally then fx,fy,fz,mx,my,mz (rad or m, m, rad, N, N.m).
    #[arg(long, value_name = "FILE.csv")]
    pub data: Option<PathBuf>,
    /// The parameters to fit: comma-separated groups of E, precurvature, lengths, mass, offsets.
    #[arg(long, value_name = "GROUPS", required_unless_present = "synthesize")]
    pub fit: Option<String>,
    /// Standard deviations of the measured position (m) and orientation (rad) [default: 1e-4,1e-3].
    #[arg(long, value_name = "M,RAD", value_parser = parse_vec::<2>)]
    pub std: Option<[f64; 2]>,
    /// Write the fitted robot description (JSON, for --robot) to this file.
    #[arg(long, value_name = "FILE.json", conflicts_with = "synthesize")]
    pub out: Option<PathBuf>,
    /// Write each sample's pose errors before and after the fit (CSV, m and rad) to this file.
    #[arg(long, value_name = "FILE.csv", conflicts_with = "synthesize")]
    pub residuals: Option<PathBuf>,
    /// Levenberg-Marquardt iteration limit.
    #[arg(long, value_name = "N", default_value_t = 50)]
    pub max_iterations: u32,
    /// Smallest accepted relative eigenvalue of the normalised information matrix.
    #[arg(long, value_name = "R", value_parser = parse_number, default_value_t = 1e-8)]
    pub identifiability: f64,
    /// Pretty-print the JSON report.
    #[arg(long)]
    pub pretty: bool,
    /// Write N synthetic samples of the --robot robot (the truth) as CSV to stdout instead of fitting.
    #[arg(long, value_name = "N", conflicts_with_all = ["data", "fit"])]
    pub synthesize: Option<usize>,
    /// Synthesis: half-widths of the uniform spread of the position (m) and of roll, pitch, yaw (rad) about home [default: 0.02,0.1].
    #[arg(long, value_name = "M,RAD", value_parser = parse_vec::<2>, requires = "synthesize")]
    pub spread: Option<[f64; 2]>,
    /// Synthesis: half-widths of the uniform spread of each applied force (N) and moment (N.m) component [default: 0,0].
    #[arg(long, value_name = "N,NM", value_parser = parse_vec::<2>, requires = "synthesize")]
    pub load: Option<[f64; 2]>,
    /// Synthesis: standard deviations of the noise on the position (m) and orientation (rad) [default: 1e-4,1e-3].
    #[arg(long, value_name = "M,RAD", value_parser = parse_vec::<2>, requires = "synthesize")]
    pub noise: Option<[f64; 2]>,
    /// Synthesis: the true actuator offsets (rad or m; the CSV holds q_true - offset) [default: 0].
    #[arg(long, value_name = "O1,...,O6", value_parser = parse_vec::<6>, allow_hyphen_values = true, requires = "synthesize")]
    pub offsets: Option<[f64; 6]>,
    /// Synthesis: seed of the random draws.
    #[arg(long, value_name = "S", default_value_t = 1, requires = "synthesize")]
    pub seed: u64,
}

/// Parse `N` comma-separated finite numbers, e.g. `0,0,0.5,0,0,0`.
pub fn parse_vec<const N: usize>(s: &str) -> Result<[f64; N], String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != N {
        return Err(format!(
            "expected {N} comma-separated numbers, got {}",
            parts.len()
        ));
    }
    let mut out = [0.0; N];
    for (slot, part) in out.iter_mut().zip(parts) {
        *slot = parse_number(part)?;
    }
    Ok(out)
}

/// Parse `--jobs`: a whole number of threads, at least 1.
pub fn parse_jobs(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(0) => Err("--jobs must be at least 1 (1 = serial; default: all cores)".into()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("`{}` is not a whole number of threads", s.trim())),
    }
}

/// Parse one finite number (surrounding blanks allowed).
pub fn parse_number(s: &str) -> Result<f64, String> {
    let t = s.trim();
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("`{t}` is not finite")),
        Err(_) => Err(format!("`{t}` is not a number")),
    }
}

/// A clap error as one line: the message part, its lines joined (the usage
/// and tip paragraphs are left out).
pub fn one_line(err: &clap::Error) -> String {
    let text = err.to_string();
    let head = text.split("\n\n").next().unwrap_or("");
    let line = head
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ");
    if line.is_empty() {
        "error: invalid arguments (see pcr --help)".to_owned()
    } else {
        line
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn cli_definition_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn vectors_need_the_right_count_and_finite_numbers() {
        assert_eq!(parse_vec::<3>("1, -2,3e-1"), Ok([1.0, -2.0, 0.3]));
        assert!(parse_vec::<3>("1,2").is_err());
        assert!(parse_vec::<3>("1,2,x").is_err());
        assert!(parse_vec::<3>("1,2,NaN").is_err());
        assert!(parse_vec::<3>("1,2,inf").is_err());
    }

    #[test]
    fn jobs_are_a_positive_whole_number() {
        assert_eq!(parse_jobs("3"), Ok(3));
        assert_eq!(parse_jobs(" 1 "), Ok(1));
        assert!(parse_jobs("0").unwrap_err().contains("at least 1"));
        assert!(parse_jobs("-1").is_err());
        assert!(parse_jobs("2.5").is_err());
    }
}
