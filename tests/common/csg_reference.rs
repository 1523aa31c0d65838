//! An independent reference solution of the continuum Stewart–Gough (CSG)
//! robots' inverse statics, for the tests: the robots built from their
//! published parameters, the Cosserat rod integrated by classical RK4 with
//! Richardson extrapolation, and the boundary-value problem solved by Newton's
//! method with a central-difference Jacobian and a dense LU (with
//! Levenberg–Marquardt steps where Newton's step fails, as at the initial
//! guess: straight rods along the hole axes are a singular configuration).
//!
//! It shares no code with the library (only nalgebra), so that the library's
//! CSG answers are checked against a second implementation of the same model.
//! Test binaries include it with `#[path = "common/csg_reference.rs"] mod
//! csg_reference;`.
//!
//! # Model
//!
//! Units SI, world frame z up. Each of the six legs is one rod, s ∈ [0, L]
//! from the base hole to the platform, with state p (m), R (rod frame to
//! world), n (N) and m (N·m), world frame; n(s) is the force that the material
//! beyond s exerts on the material before it:
//!
//! ```text
//! p' = R v,  v = Kse⁻¹ Rᵀ n + e3,   Kse = diag(G A, G A, E A)
//! R' = R [u]×, u = Kbt⁻¹ Rᵀ m + u*,  Kbt = diag(E I, E I, G J), J = 2 I
//! n' = -ρ A g,  m' = -p' × n
//! ```
//!
//! Platform balance, with W = F + m_e g the external force and M the external
//! moment at the platform origin p_e (world frame): Σ n_i(L) = W and
//! Σ (p_i(L) × n_i(L) + m_i(L)) = p_e × W + M.
//!
//! # Unknowns and residuals of a leg
//!
//! Base joints (the rod leaves the hole at p0 with frame R0, along R0 e3):
//! - `Prismatic`: n(0) (3), m(0) (3, world), L; R(0) = R0.
//! - `PrismaticFreeTwist`: n(0) (3), the bending components (x, y) of m(0) in
//!   the hole frame (m(0) · R0 e3 = 0), L, and the rod's turn ψ about its axis
//!   in the hole, R(0) = R0 Rz(ψ).
//!
//! Tip joints (target position p_e + R_e r, target frame R_t = R_e R_tip):
//! - `Clamped`: p(L) − target (3), ½ vee(E − Eᵀ) with E = R_tᵀ R(L) (3).
//! - `ClampedFreeTwist`: p(L) − target (3), the x, y components of
//!   R_tᵀ R(L) e3 (2), and no moment about the tangent: m(L) · R(L) e3 (1).
//!
//! A straight rod (u* = 0) with its round section free to turn at both ends
//! has a gauge: turning its material frame about the tangent changes nothing,
//! and its twisting moment is constant along it, so zero at both ends. For
//! such a leg ψ and the tip's twisting-moment row are both left out (5
//! residuals, 6 unknowns). Every leg has one unknown more than residuals; the
//! six balance rows close the system.

#![allow(dead_code)]

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// Step of the central differences relative to each unknown's scale.
const FD_RELATIVE_STEP: f64 = 1e-6;

/// How the rod is held in its base hole. The actuator coordinate is the
/// inserted length L (m) from the hole to the platform.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseJoint {
    /// Clamped in the hole (bending and twist held).
    Prismatic,
    /// Free to turn about its own axis in the hole.
    PrismaticFreeTwist,
}

/// How the rod tip is held on the platform.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TipJoint {
    /// Tip frame fixed to the platform.
    Clamped,
    /// Tip position and tangent fixed; free to turn about the tangent.
    ClampedFreeTwist,
}

/// A rod of solid circular section.
#[derive(Debug, Clone, Copy)]
pub struct Rod {
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Shear modulus G, Pa.
    pub shear_modulus: f64,
    /// Radius r, m.
    pub radius: f64,
    /// Density ρ, kg/m³.
    pub density: f64,
    /// Precurvature u*, 1/m, rod frame.
    pub precurvature: Vector3<f64>,
}

impl Rod {
    /// Section area A = π r², m².
    pub fn area(&self) -> f64 {
        PI * self.radius.powi(2)
    }

    /// Second moment of area I = π r⁴ / 4, m⁴.
    pub fn second_moment(&self) -> f64 {
        PI * self.radius.powi(4) / 4.0
    }

    /// Diagonal of Kse = (G A, G A, E A), N.
    pub fn kse(&self) -> Vector3<f64> {
        let a = self.area();
        Vector3::new(
            self.shear_modulus * a,
            self.shear_modulus * a,
            self.youngs_modulus * a,
        )
    }

    /// Diagonal of Kbt = (E I, E I, G J) with J = 2 I, N·m².
    pub fn kbt(&self) -> Vector3<f64> {
        let i = self.second_moment();
        Vector3::new(
            self.youngs_modulus * i,
            self.youngs_modulus * i,
            self.shear_modulus * 2.0 * i,
        )
    }

    /// Weight per unit length ρ A g under gravity `g` (m/s², world), N/m.
    pub fn weight_per_length(&self, g: &Vector3<f64>) -> Vector3<f64> {
        g * (self.density * self.area())
    }
}

/// One leg: a rod from a base hole to an attachment point of the platform.
#[derive(Debug, Clone, Copy)]
pub struct Leg {
    /// Hole position p0, m, world.
    pub base_position: Vector3<f64>,
    /// Hole frame R0 (to world); the rod leaves along R0 e3.
    pub base_rotation: Matrix3<f64>,
    /// Attachment point r, m, platform frame.
    pub tip_position: Vector3<f64>,
    /// Tip frame R_tip in the platform frame.
    pub tip_rotation: Matrix3<f64>,
    /// Base joint kind.
    pub base: BaseJoint,
    /// Tip joint kind.
    pub tip: TipJoint,
    /// The rod.
    pub rod: Rod,
}

impl Leg {
    /// Whether the rod's turn about its axis is a gauge (straight rod free to
    /// turn at both ends): no twist unknown, no twisting-moment row.
    pub fn twist_is_gauge(&self) -> bool {
        self.base == BaseJoint::PrismaticFreeTwist
            && self.tip == TipJoint::ClampedFreeTwist
            && self.rod.precurvature == Vector3::zeros()
    }

    /// Whether ψ (turn in a free-twist hole) is an unknown.
    fn has_twist_unknown(&self) -> bool {
        self.base == BaseJoint::PrismaticFreeTwist && !self.twist_is_gauge()
    }

    /// Number of unknowns of this leg.
    pub fn unknowns(&self) -> usize {
        let moment = match self.base {
            BaseJoint::Prismatic => 3,
            BaseJoint::PrismaticFreeTwist => 2,
        };
        3 + moment + 1 + usize::from(self.has_twist_unknown())
    }

    /// Number of tip residuals of this leg.
    pub fn residuals(&self) -> usize {
        match self.tip {
            TipJoint::Clamped => 6,
            TipJoint::ClampedFreeTwist => 5 + usize::from(!self.twist_is_gauge()),
        }
    }

    /// Index of L among this leg's unknowns.
    fn length_index(&self) -> usize {
        match self.base {
            BaseJoint::Prismatic => 6,
            BaseJoint::PrismaticFreeTwist => 5,
        }
    }

    /// The rod's state at s = 0 and its length from this leg's unknowns.
    fn start(&self, x: &[f64]) -> (RodState, f64) {
        let n = Vector3::new(x[0], x[1], x[2]);
        let m = match self.base {
            BaseJoint::Prismatic => Vector3::new(x[3], x[4], x[5]),
            BaseJoint::PrismaticFreeTwist => self.base_rotation * Vector3::new(x[3], x[4], 0.0),
        };
        let k = self.length_index();
        let psi = if self.has_twist_unknown() {
            x[k + 1]
        } else {
            0.0
        };
        let state = RodState {
            p: self.base_position,
            r: self.base_rotation * rot_z(psi),
            n,
            m,
        };
        (state, x[k])
    }

    /// This leg's unknowns for a straight, unloaded rod to `target` (m, world).
    fn straight_guess(&self, target: &Vector3<f64>) -> Vec<f64> {
        let mut x = vec![0.0; self.unknowns()];
        x[self.length_index()] = (target - self.base_position).norm();
        x
    }

    /// Central-difference steps of this leg's unknowns, scaled by the rod's
    /// bending force EI/ℓ², moment EI/ℓ and length ℓ (ℓ = `length`, m).
    fn fd_steps(&self, length: f64) -> Vec<f64> {
        let ei = self.rod.kbt().x;
        let force = ei / length.powi(2);
        let moment = ei / length;
        let rel = FD_RELATIVE_STEP;
        let mut h = vec![rel * force; 3];
        h.extend(std::iter::repeat_n(rel * moment, self.length_index() - 3));
        h.push(rel * length);
        if self.has_twist_unknown() {
            h.push(rel);
        }
        h
    }

    /// Tip residuals of this leg (appended to `out`) for the tip state `tip`
    /// and the platform pose.
    fn tip_residuals(&self, pose: &Pose, tip: &RodState, out: &mut Vec<f64>) {
        let dp = tip.p - (pose.position + pose.rotation * self.tip_position);
        out.extend(dp.iter());
        let target = pose.rotation * self.tip_rotation;
        match self.tip {
            TipJoint::Clamped => {
                let e = target.transpose() * tip.r;
                out.extend_from_slice(&[
                    0.5 * (e[(2, 1)] - e[(1, 2)]),
                    0.5 * (e[(0, 2)] - e[(2, 0)]),
                    0.5 * (e[(1, 0)] - e[(0, 1)]),
                ]);
            }
            TipJoint::ClampedFreeTwist => {
                let tangent = tip.r.column(2).into_owned();
                let t = target.transpose() * tangent;
                out.extend_from_slice(&[t.x, t.y]);
                if !self.twist_is_gauge() {
                    out.push(tip.m.dot(&tangent));
                }
            }
        }
    }
}

/// A six-legged CSG robot.
#[derive(Debug, Clone, Copy)]
pub struct CsgRobot {
    /// The legs.
    pub legs: [Leg; 6],
    /// Gravity g, m/s², world.
    pub gravity: Vector3<f64>,
    /// Platform mass m_e, kg, at the platform origin.
    pub platform_mass: f64,
}

/// Radius of the hole circles of base and platform, m.
pub const HOLE_CIRCLE_RADIUS: f64 = 0.087;
/// Major angle α1 of the hole pattern, rad.
pub const ALPHA_MAJOR: f64 = 100.0 * PI / 180.0;
/// Minor angle α2 = 120° − α1 of the hole pattern, rad.
pub const ALPHA_MINOR: f64 = 120.0 * PI / 180.0 - ALPHA_MAJOR;

/// The pair terms ((i+1) − (i+1) mod 2, i − i mod 2) of the hole angles.
fn pair_terms(i: usize) -> (f64, f64) {
    (((i + 1) - (i + 1) % 2) as f64, (i - i % 2) as f64)
}

/// Angle θ_b,i of base hole i, rad: (−α2 + k1 α2 + k0 α1) / 2.
pub fn base_hole_angle(i: usize) -> f64 {
    let (k1, k0) = pair_terms(i);
    (-ALPHA_MINOR + k1 * ALPHA_MINOR + k0 * ALPHA_MAJOR) / 2.0
}

/// Angle θ_L,i of platform hole i, rad: (−α1 + k1 α1 + k0 α2) / 2.
pub fn platform_hole_angle(i: usize) -> f64 {
    let (k1, k0) = pair_terms(i);
    (-ALPHA_MAJOR + k1 * ALPHA_MAJOR + k0 * ALPHA_MINOR) / 2.0
}

fn on_hole_circle(angle: f64) -> Vector3<f64> {
    HOLE_CIRCLE_RADIUS * Vector3::new(angle.cos(), angle.sin(), 0.0)
}

impl CsgRobot {
    /// The CSG hole pattern with `rod` in every leg, base holes with frame I,
    /// tips with frame I, joints `prismatic_free_twist` / `clamped_free_twist`.
    pub fn with_rod(rod: Rod, gravity: Vector3<f64>, platform_mass: f64) -> Self {
        let legs = std::array::from_fn(|i| Leg {
            base_position: on_hole_circle(base_hole_angle(i)),
            base_rotation: Matrix3::identity(),
            tip_position: on_hole_circle(platform_hole_angle(i)),
            tip_rotation: Matrix3::identity(),
            base: BaseJoint::PrismaticFreeTwist,
            tip: TipJoint::ClampedFreeTwist,
            rod,
        });
        CsgRobot {
            legs,
            gravity,
            platform_mass,
        }
    }

    /// Till's speed benchmark robot: E = 207 GPa, ν = 0.305, r = 0.65 mm,
    /// weightless rods, no platform mass.
    pub fn benchmark() -> Self {
        let e = 207e9;
        let nu = 0.305;
        let rod = Rod {
            youngs_modulus: e,
            shear_modulus: e / (2.0 * (1.0 + nu)),
            radius: 0.65e-3,
            density: 0.0,
            precurvature: Vector3::zeros(),
        };
        Self::with_rod(rod, Vector3::zeros(), 0.0)
    }

    /// Till's inverse-kinematics example robot: E = 200 GPa, G = 80 GPa,
    /// r = 1 mm, ρ = 8000 kg/m³, g = (0, 0, −9.81) m/s², platform 0.1 kg.
    pub fn ik_example() -> Self {
        let rod = Rod {
            youngs_modulus: 200e9,
            shear_modulus: 80e9,
            radius: 1e-3,
            density: 8000.0,
            precurvature: Vector3::zeros(),
        };
        Self::with_rod(rod, Vector3::new(0.0, 0.0, -9.81), 0.1)
    }

    /// The same robot with every joint set to `base` / `tip`.
    pub fn with_joints(mut self, base: BaseJoint, tip: TipJoint) -> Self {
        for leg in &mut self.legs {
            leg.base = base;
            leg.tip = tip;
        }
        self
    }

    /// The same robot with every joint `prismatic` / `clamped` (42 unknowns).
    pub fn all_clamped(self) -> Self {
        self.with_joints(BaseJoint::Prismatic, TipJoint::Clamped)
    }

    /// Number of unknowns (= number of residuals).
    pub fn unknowns(&self) -> usize {
        self.legs.iter().map(Leg::unknowns).sum()
    }
}

/// Platform pose: origin position (m) and orientation R_e (to world).
#[derive(Debug, Clone, Copy)]
pub struct Pose {
    /// p_e, m, world.
    pub position: Vector3<f64>,
    /// R_e.
    pub rotation: Matrix3<f64>,
}

impl Pose {
    /// The pose at `position` (m) with orientation `rotation`.
    pub fn new(position: Vector3<f64>, rotation: Matrix3<f64>) -> Self {
        Pose { position, rotation }
    }
}

/// External wrench on the platform at its origin, world frame.
#[derive(Debug, Clone, Copy, Default)]
pub struct Wrench {
    /// Force F, N.
    pub force: Vector3<f64>,
    /// Moment M, N·m.
    pub moment: Vector3<f64>,
}

/// Rotation by `a` (rad) about x.
pub fn rot_x(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Rotation by `a` (rad) about y.
pub fn rot_y(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Rotation by `a` (rad) about z.
pub fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Rod state at one arc length: p (m), R (rod frame to world, integrated as
/// nine entries), n (N), m (N·m), world frame.
#[derive(Debug, Clone, Copy)]
pub struct RodState {
    /// Position, m.
    pub p: Vector3<f64>,
    /// Orientation.
    pub r: Matrix3<f64>,
    /// Internal force, N.
    pub n: Vector3<f64>,
    /// Internal moment, N·m.
    pub m: Vector3<f64>,
}

impl RodState {
    /// `self + h d`.
    fn plus(&self, h: f64, d: &RodState) -> RodState {
        RodState {
            p: self.p + d.p * h,
            r: self.r + d.r * h,
            n: self.n + d.n * h,
            m: self.m + d.m * h,
        }
    }
}

fn skew(u: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -u.z, u.y, u.z, 0.0, -u.x, -u.y, u.x, 0.0)
}

/// d/ds of the rod state, with weight `f` (N/m, world) per unit length.
fn derivative(rod: &Rod, f: &Vector3<f64>, y: &RodState) -> RodState {
    let rt = y.r.transpose();
    let v = (rt * y.n).component_div(&rod.kse()) + Vector3::z();
    let u = (rt * y.m).component_div(&rod.kbt()) + rod.precurvature;
    let dp = y.r * v;
    RodState {
        p: dp,
        r: y.r * skew(&u),
        n: -f,
        m: -dp.cross(&y.n),
    }
}

/// The state at s = `length` (m) by `steps` classical RK4 steps.
pub fn rk4(
    rod: &Rod,
    gravity: &Vector3<f64>,
    start: &RodState,
    length: f64,
    steps: usize,
) -> RodState {
    let f = rod.weight_per_length(gravity);
    let h = length / steps as f64;
    let mut y = *start;
    for _ in 0..steps {
        let k1 = derivative(rod, &f, &y);
        let k2 = derivative(rod, &f, &y.plus(0.5 * h, &k1));
        let k3 = derivative(rod, &f, &y.plus(0.5 * h, &k2));
        let k4 = derivative(rod, &f, &y.plus(h, &k3));
        y = y
            .plus(h / 6.0, &k1)
            .plus(h / 3.0, &k2)
            .plus(h / 3.0, &k3)
            .plus(h / 6.0, &k4);
    }
    y
}

/// The state at s = `length` (m): RK4 with `steps` and `2 steps` steps,
/// Richardson-extrapolated, (16 y_2N − y_N) / 15, which cancels RK4's
/// h⁴ error term and leaves O(h⁵). R is not projected onto SO(3) step by
/// step: RK4's drift from it is an error of the same order, cancelled alike.
pub fn integrate(
    rod: &Rod,
    gravity: &Vector3<f64>,
    start: &RodState,
    length: f64,
    steps: usize,
) -> RodState {
    let coarse = rk4(rod, gravity, start, length, steps);
    let fine = rk4(rod, gravity, start, length, 2 * steps);
    let w = 1.0 / 15.0;
    RodState {
        p: fine.p + (fine.p - coarse.p) * w,
        r: fine.r + (fine.r - coarse.r) * w,
        n: fine.n + (fine.n - coarse.n) * w,
        m: fine.m + (fine.m - coarse.m) * w,
    }
}

/// Solver settings.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    /// RK4 steps of the coarse pass of [`integrate`] per rod.
    pub steps: usize,
    /// Acceptance bound on the residual's max-norm (SI units of each row).
    pub tolerance: f64,
    /// Iterations at most.
    pub max_iterations: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            steps: 128,
            tolerance: 1e-12,
            max_iterations: 60,
        }
    }
}

/// A converged inverse solution.
#[derive(Debug, Clone)]
pub struct Solution {
    /// Inserted lengths L_i, m.
    pub lengths: [f64; 6],
    /// Base forces n_i(0), N, world.
    pub base_forces: [Vector3<f64>; 6],
    /// Base moments m_i(0), N·m, world.
    pub base_moments: [Vector3<f64>; 6],
    /// Turn ψ_i of each rod in a free-twist hole, rad (0 where it is a gauge
    /// or the hole is clamped).
    pub twists: [f64; 6],
    /// Rod states at the platform, s = L_i.
    pub tips: [RodState; 6],
    /// Max-norm of the final residual.
    pub residual: f64,
    /// Iterations taken (Newton or Levenberg–Marquardt steps).
    pub iterations: usize,
    /// All unknowns, leg by leg in the order of the module doc.
    pub unknowns: Vec<f64>,
}

/// The inverse problem of `robot` at `pose` under `wrench`.
struct Problem<'a> {
    robot: &'a CsgRobot,
    pose: &'a Pose,
    wrench: &'a Wrench,
    steps: usize,
    /// Offsets of each leg's unknowns (and of its tip residuals).
    x_offsets: [usize; 7],
    r_offsets: [usize; 7],
}

impl<'a> Problem<'a> {
    fn new(robot: &'a CsgRobot, pose: &'a Pose, wrench: &'a Wrench, steps: usize) -> Self {
        let mut x_offsets = [0; 7];
        let mut r_offsets = [0; 7];
        for (i, leg) in robot.legs.iter().enumerate() {
            x_offsets[i + 1] = x_offsets[i] + leg.unknowns();
            r_offsets[i + 1] = r_offsets[i] + leg.residuals();
        }
        Problem {
            robot,
            pose,
            wrench,
            steps,
            x_offsets,
            r_offsets,
        }
    }

    fn size(&self) -> usize {
        self.x_offsets[6]
    }

    fn leg_unknowns<'x>(&self, i: usize, x: &'x [f64]) -> &'x [f64] {
        &x[self.x_offsets[i]..self.x_offsets[i + 1]]
    }

    fn target(&self, leg: &Leg) -> Vector3<f64> {
        self.pose.position + self.pose.rotation * leg.tip_position
    }

    fn guess(&self) -> Vec<f64> {
        self.robot
            .legs
            .iter()
            .flat_map(|leg| leg.straight_guess(&self.target(leg)))
            .collect()
    }

    /// Rod i's state at its tip for its unknowns `xi`.
    fn tip(&self, i: usize, xi: &[f64]) -> RodState {
        let leg = &self.robot.legs[i];
        let (start, length) = leg.start(xi);
        integrate(&leg.rod, &self.robot.gravity, &start, length, self.steps)
    }

    /// Rod i's tip residuals and its share (Σ-term) of the balance rows.
    fn leg_rows(&self, i: usize, tip: &RodState) -> (Vec<f64>, [f64; 6]) {
        let mut rows = Vec::with_capacity(6);
        self.robot.legs[i].tip_residuals(self.pose, tip, &mut rows);
        let moment = tip.p.cross(&tip.n) + tip.m;
        let share = [tip.n.x, tip.n.y, tip.n.z, moment.x, moment.y, moment.z];
        (rows, share)
    }

    /// The full residual from the six tip states.
    fn residual(&self, tips: &[RodState; 6]) -> DVector<f64> {
        let mut r = DVector::zeros(self.size());
        let w = self.wrench.force + self.robot.gravity * self.robot.platform_mass;
        let load = self.pose.position.cross(&w) + self.wrench.moment;
        let mut balance = [-w.x, -w.y, -w.z, -load.x, -load.y, -load.z];
        for (i, tip) in tips.iter().enumerate() {
            let (rows, share) = self.leg_rows(i, tip);
            r.rows_mut(self.r_offsets[i], rows.len())
                .copy_from_slice(&rows);
            for (b, s) in balance.iter_mut().zip(share) {
                *b += s;
            }
        }
        r.rows_mut(self.r_offsets[6], 6).copy_from_slice(&balance);
        r
    }

    fn tips(&self, x: &[f64]) -> [RodState; 6] {
        std::array::from_fn(|i| self.tip(i, self.leg_unknowns(i, x)))
    }

    /// Scales of the residual rows: the length, bending force and bending
    /// moment of leg 0 for positions, forces and moments; 1 for directions.
    fn row_scales(&self, x: &[f64]) -> DVector<f64> {
        let (ell, force, moment) = self.scales(x);
        let mut s = DVector::from_element(self.size(), 1.0);
        for (i, leg) in self.robot.legs.iter().enumerate() {
            let o = self.r_offsets[i];
            s.rows_mut(o, 3).fill(ell);
            if leg.residuals() == 6 && leg.tip == TipJoint::ClampedFreeTwist {
                s[o + 5] = moment;
            }
        }
        let o = self.r_offsets[6];
        s.rows_mut(o, 3).fill(force);
        s.rows_mut(o + 3, 3).fill(moment);
        s
    }

    /// Scales of the unknowns: the finite-difference steps without their
    /// relative factor.
    fn column_scales(&self, x: &[f64]) -> DVector<f64> {
        let mut s = Vec::with_capacity(self.size());
        for (i, leg) in self.robot.legs.iter().enumerate() {
            let xi = self.leg_unknowns(i, x);
            s.extend(leg.fd_steps(xi[leg.length_index()].abs().max(1e-3)));
        }
        DVector::from_vec(s) / FD_RELATIVE_STEP
    }

    /// Length (m), bending force EI/ℓ² (N) and bending moment EI/ℓ (N·m) of
    /// leg 0 at the unknowns `x`.
    fn scales(&self, x: &[f64]) -> (f64, f64, f64) {
        let leg = &self.robot.legs[0];
        let ell = self.leg_unknowns(0, x)[leg.length_index()].abs().max(1e-3);
        let ei = leg.rod.kbt().x;
        (ell, ei / ell.powi(2), ei / ell)
    }

    /// The merit of the line search: the 2-norm of the scaled residual.
    fn merit(&self, r: &DVector<f64>, x: &[f64]) -> f64 {
        r.component_div(&self.row_scales(x)).norm()
    }

    /// Central-difference Jacobian; a leg's unknowns move only its own rows
    /// and the balance rows, so each column integrates one rod, twice.
    fn jacobian(&self, x: &[f64]) -> DMatrix<f64> {
        let size = self.size();
        let mut jac = DMatrix::zeros(size, size);
        for i in 0..6 {
            let leg = &self.robot.legs[i];
            let xi = self.leg_unknowns(i, x).to_vec();
            let steps = leg.fd_steps(xi[leg.length_index()].abs().max(1e-3));
            for (j, h) in steps.iter().enumerate() {
                let mut plus = xi.clone();
                let mut minus = xi.clone();
                plus[j] += h;
                minus[j] -= h;
                let (rows_p, share_p) = self.leg_rows(i, &self.tip(i, &plus));
                let (rows_m, share_m) = self.leg_rows(i, &self.tip(i, &minus));
                let col = self.x_offsets[i] + j;
                for (k, (a, b)) in rows_p.iter().zip(&rows_m).enumerate() {
                    jac[(self.r_offsets[i] + k, col)] = (a - b) / (2.0 * h);
                }
                for (k, (a, b)) in share_p.iter().zip(&share_m).enumerate() {
                    jac[(self.r_offsets[6] + k, col)] = (a - b) / (2.0 * h);
                }
            }
        }
        jac
    }

    fn solution(
        &self,
        x: Vec<f64>,
        tips: [RodState; 6],
        residual: f64,
        iterations: usize,
    ) -> Solution {
        let mut lengths = [0.0; 6];
        let mut base_forces = [Vector3::zeros(); 6];
        let mut base_moments = [Vector3::zeros(); 6];
        let mut twists = [0.0; 6];
        for (i, leg) in self.robot.legs.iter().enumerate() {
            let xi = self.leg_unknowns(i, &x);
            let (start, length) = leg.start(xi);
            lengths[i] = length;
            base_forces[i] = start.n;
            base_moments[i] = start.m;
            if leg.has_twist_unknown() {
                twists[i] = xi[leg.length_index() + 1];
            }
        }
        Solution {
            lengths,
            base_forces,
            base_moments,
            twists,
            tips,
            residual,
            iterations,
            unknowns: x,
        }
    }
}

fn max_norm(r: &DVector<f64>) -> f64 {
    r.iter().fold(0.0, |a: f64, v| {
        if v.is_nan() || a.is_nan() {
            f64::NAN
        } else {
            a.max(v.abs())
        }
    })
}

/// The inserted lengths (and base wrenches) that hold the platform at `pose`
/// under `wrench`, from straight unloaded rods, with the default settings.
pub fn inverse(robot: &CsgRobot, pose: &Pose, wrench: &Wrench) -> Result<Solution, String> {
    inverse_with(robot, pose, wrench, &Settings::default(), None)
}

/// As [`inverse`], with `settings` and, if given, the initial unknowns
/// `guess` (as [`Solution::unknowns`]) in place of the straight rods.
pub fn inverse_with(
    robot: &CsgRobot,
    pose: &Pose,
    wrench: &Wrench,
    settings: &Settings,
    guess: Option<&[f64]>,
) -> Result<Solution, String> {
    let problem = Problem::new(robot, pose, wrench, settings.steps);
    let mut x = match guess {
        Some(g) if g.len() == problem.size() => g.to_vec(),
        Some(g) => {
            return Err(format!(
                "guess has {} unknowns, the robot {}",
                g.len(),
                problem.size()
            ))
        }
        None => problem.guess(),
    };
    let mut tips = problem.tips(&x);
    let mut r = problem.residual(&tips);
    let mut lambda = 1e-6;
    for iteration in 0..=settings.max_iterations {
        let norm = max_norm(&r);
        if norm.is_nan() {
            return Err(format!("residual is NaN at iteration {iteration}"));
        }
        if norm < settings.tolerance {
            return Ok(problem.solution(x, tips, norm, iteration));
        }
        if iteration == settings.max_iterations {
            break;
        }
        let jac = problem.jacobian(&x);
        let merit = problem.merit(&r, &x);
        let trial = |dx: &DVector<f64>| {
            let xt: Vec<f64> = x.iter().zip(dx.iter()).map(|(a, d)| a + d).collect();
            let tt = problem.tips(&xt);
            let rt = problem.residual(&tt);
            let mt = problem.merit(&rt, &xt);
            (xt, tt, rt, mt)
        };
        // Newton's step with backtracking.
        let mut accepted = None;
        if let Some(dx) = jac.clone().lu().solve(&(-&r)) {
            let mut t = 1.0;
            while dx.iter().all(|d| d.is_finite()) && t >= 1.0 / 16.0 {
                let step = trial(&(&dx * t));
                if step.3 <= (1.0 - 1e-4 * t) * merit {
                    accepted = Some(step);
                    break;
                }
                t *= 0.5;
            }
        }
        // Otherwise Levenberg–Marquardt on the scaled system (the straight
        // rods of the initial guess are a singular configuration).
        if accepted.is_none() {
            let rs = problem.row_scales(&x);
            let cs = problem.column_scales(&x);
            let js = DMatrix::from_fn(jac.nrows(), jac.ncols(), |i, j| jac[(i, j)] * cs[j] / rs[i]);
            let g = js.transpose() * r.component_div(&rs);
            let a = js.transpose() * &js;
            let top = a.diagonal().max();
            while accepted.is_none() {
                if lambda > 1e12 {
                    return Err(format!(
                        "no descent at iteration {iteration}: residual max-norm {norm:e}"
                    ));
                }
                let damped = &a + DMatrix::identity(a.nrows(), a.ncols()) * (lambda * top);
                if let Some(dz) = damped.cholesky().map(|c| c.solve(&(-&g))) {
                    let step = trial(&dz.component_mul(&cs));
                    if step.3 < merit {
                        accepted = Some(step);
                        lambda = (lambda * 0.1).max(1e-12);
                        break;
                    }
                }
                lambda *= 10.0;
            }
        }
        let (xt, tt, rt, _) = accepted.expect("a step was accepted");
        x = xt;
        tips = tt;
        r = rt;
    }
    Err(format!(
        "no convergence in {} iterations: residual max-norm {:e}",
        settings.max_iterations,
        max_norm(&r)
    ))
}
