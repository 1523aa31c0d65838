//! The warm state as plain data ([`Snapshot`]): taken after a solve,
//! restored into a solver of the same problem bit for bit.

use super::kept::{KeptBlocks, SolutionBlocks};
use super::state::{Shooting, Warm};
use crate::solver::blocks::Blocks;
use crate::solver::error::SolveError;
use crate::solver::history::History;
use crate::solver::newton::{self, Basis, Factored, Iterate, Origin};
use crate::solver::predictor::Miss;
use crate::solver::solution::Solution;
use crate::solver::system::{Mode, System};
use crate::solver::target::Target;
use crate::solver::two_grid::{GridDefect, Track};
use arrayvec::ArrayVec;
use serde::{Deserialize, Serialize};

/// Everything a solver carries from one solve to the next, as plain data
/// (no pointers): restoring it with `restore` makes the next solve
/// bit-identical to the one the original solver would have made. The Newton
/// matrix is stored as the configuration and load it was built at and is
/// rebuilt on restore.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    mode: Mode,
    target: Target,
    point: Iterate,
    solution: Solution,
    /// Where the kept Newton matrix comes from.
    jacobian: Option<Origin>,
    /// Where the kept blocks of the last solutions were evaluated, newest
    /// first, with the solves from each to `point`.
    #[serde(default)]
    kept: Vec<(Basis, u32)>,
    /// Rod steps of the grid the next solve starts on.
    rod_steps: u32,
    /// Grid defect of the next warm solve ([`two_grid`](crate::solver::two_grid)), if known.
    #[serde(default)]
    defect: Option<GridDefect>,
    /// The last first step's miss, for the next warm solve's predictor.
    #[serde(default)]
    miss: Option<Miss>,
    /// The last solutions on the branch, for the next start.
    #[serde(default)]
    history: History,
}

impl Shooting {
    /// The warm state as plain data (`None` before the first solve).
    pub fn snapshot(&self) -> Option<Snapshot> {
        self.warm.as_ref().map(|w| Snapshot {
            mode: self.mode,
            target: w.target,
            point: w.point,
            solution: w.solution,
            jacobian: w.h.as_ref().map(|h| h.origin),
            kept: w.kept.0.iter().map(|b| (b.basis, b.age)).collect(),
            rod_steps: self.rod_steps(),
            defect: w.track.defect,
            miss: w.track.miss,
            history: w.history.clone(),
        })
    }

    /// Re-evaluate the warm point's rod tips and residual on this solver's
    /// robot and forget the grid defect's prediction: after a restore of a
    /// snapshot taken on a robot with other rod or platform parameters,
    /// the next warm solve then starts from the old configuration but
    /// solves the new robot's equations.
    pub(crate) fn rebase(&mut self) {
        let Some(warm) = self.warm.as_ref() else {
            return;
        };
        let point = Iterate::at(&self.system(warm.target.wrench()), warm.point.x);
        if let Some(warm) = self.warm.as_mut() {
            warm.point = point;
            warm.track = Track::default();
            warm.history.clear();
        }
    }

    /// Restore a [`Snapshot`] taken from a solver of the same problem and
    /// robot; a snapshot of the other problem is refused.
    pub fn restore(&mut self, snap: &Snapshot) -> Result<(), SolveError> {
        if snap.mode != self.mode {
            return Err(SolveError::WrongSnapshot);
        }
        let steps = snap.rod_steps;
        let fixed = self.robot.settings().rod_steps;
        if steps == 0 || steps > 100_000 || (fixed != 0 && steps != fixed) {
            return Err(SolveError::WrongSnapshot);
        }
        self.set_rod_steps(steps);
        // Blocks of one solve twice would make the extrapolation divide by
        // zero.
        let origin_ages = snap.jacobian.iter().flat_map(|o| o.points());
        if snap.kept.len() > 3
            || !increasing(snap.kept.iter().map(|&(_, age)| age))
            || !increasing(origin_ages.map(|(_, age)| age))
        {
            return Err(SolveError::WrongSnapshot);
        }
        let mut kept = KeptBlocks::default();
        for &(basis, age) in &snap.kept {
            kept.0.push(SolutionBlocks {
                blocks: self.blocks_at(&basis)?,
                basis,
                age,
            });
        }
        let h = match &snap.jacobian {
            Some(origin) => Some(self.refactor(origin, &kept)?),
            None => None,
        };
        self.warm = Some(Warm {
            target: snap.target,
            h,
            point: snap.point,
            solution: snap.solution,
            track: Track {
                defect: snap.defect,
                miss: snap.miss,
            },
            kept,
            history: snap.history.clone(),
        });
        Ok(())
    }

    /// The Newton matrix's blocks at `basis` ([`System::jacobian_blocks`]);
    /// a grid of no or absurdly many steps is refused.
    fn blocks_at(&self, basis: &Basis) -> Result<Box<Blocks>, SolveError> {
        if basis.steps == 0 || basis.steps > 100_000 {
            return Err(SolveError::WrongSnapshot);
        }
        let sys = System {
            jacobian_rod: &self.rod.with_steps(basis.steps),
            ..self.system(&basis.wrench)
        };
        Ok(sys.jacobian_blocks(&basis.x))
    }

    /// The factored Newton matrix that `origin` describes, bit for bit,
    /// from the `kept` blocks where they were taken at its points.
    fn refactor(&self, origin: &Origin, kept: &KeptBlocks) -> Result<Factored, SolveError> {
        let wanted = origin.points();
        let mut own = ArrayVec::<Box<Blocks>, 3>::new();
        for (basis, _) in wanted.iter().filter(|(b, _)| kept.at(b).is_none()) {
            own.push(self.blocks_at(basis)?);
        }
        let mut own = own.iter();
        let points: ArrayVec<(&Blocks, u32), 3> = wanted
            .iter()
            .filter_map(|(basis, age)| {
                Some((kept.at(basis).or_else(|| own.next().map(|b| &**b))?, *age))
            })
            .collect();
        let mut blocks = Blocks::zeros();
        blocks.extrapolate(&points);
        newton::factor_blocks(&self.system(&origin.at.wrench), &blocks, *origin)
            .ok_or(SolveError::Singular { iteration: 0 })
    }
}

/// Whether `ages` increase strictly.
fn increasing(mut ages: impl Iterator<Item = u32>) -> bool {
    let Some(mut last) = ages.next() else {
        return true;
    };
    ages.all(|age| {
        let up = age > last;
        last = age;
        up
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Pose, Robot, RobotParams, Wrench};
    use crate::solver::accuracy::Checks;
    use nalgebra::Vector3;

    /// A snapshot whose kept blocks or whose matrix's points repeat a solve
    /// is refused: the extrapolation through them would divide by zero.
    #[test]
    fn a_snapshot_with_repeated_ages_is_refused() {
        let robot = Robot::new(RobotParams::default()).expect("default robot");
        let mut a = Shooting::new(robot.clone(), Mode::Inverse);
        a.set_checks(Checks::NONE);
        for k in 0..8 {
            let pose = Pose::from_rpy(
                Vector3::new(0.003 * f64::from(k), 0.0, 0.45),
                Vector3::zeros(),
            );
            a.solve(Target::inverse(pose, Wrench::default()))
                .expect("IK");
        }
        let snap = a.snapshot().expect("a snapshot");
        assert_eq!(snap.kept.len(), 3);
        let mut b = Shooting::new(robot, Mode::Inverse);
        assert_eq!(b.restore(&snap), Ok(()));
        let mut kept = snap.clone();
        kept.kept[1].1 = kept.kept[0].1;
        assert_eq!(b.restore(&kept), Err(SolveError::WrongSnapshot));
        let mut matrix = snap;
        let path = matrix.jacobian.as_mut().and_then(|o| o.path.as_mut());
        let path = path.expect("an extrapolated matrix");
        path.ages[1] = path.ages[0];
        assert_eq!(b.restore(&matrix), Err(SolveError::WrongSnapshot));
    }
}
