//! The Newton matrix's blocks at the last solutions that took them, which
//! the next solves' matrices are extrapolated from.

use crate::solver::blocks::Blocks;
use crate::solver::newton::{Basis, Origin, Path};
use arrayvec::ArrayVec;

/// The Newton matrix's blocks at a solution, for the next solves'
/// extrapolated matrices: from the tangents of its stability test (no
/// integration of their own), or with the test off from the sensitivities
/// on the Newton matrix's grid ([`System::jacobian_blocks`]).
///
/// [`System::jacobian_blocks`]: crate::solver::system::System::jacobian_blocks
#[derive(Clone)]
pub(super) struct SolutionBlocks {
    pub(super) blocks: Box<Blocks>,
    /// Where they were evaluated: [`System::jacobian_blocks`](crate::solver::system::System::jacobian_blocks) there gives
    /// them bit for bit.
    pub(super) basis: Basis,
    /// Solves from the one that took them to the last one (0: the last
    /// answer's own).
    pub(super) age: u32,
}

/// The blocks of the last solutions that took them, newest first, all on
/// one grid: with the stability test, which takes them at every solve, the
/// last two, extrapolated linearly; without it, where a warm solve takes
/// them at every [`BLOCKS_EVERY`](super::commit::BLOCKS_EVERY)th answer (every
/// [`HISTORY_BLOCKS_EVERY`](super::commit::HISTORY_BLOCKS_EVERY)th from the solution history,
/// [`Shooting::commit`](super::Shooting::commit)), the last three, extrapolated quadratically
/// ([`Blocks::extrapolate`]).
#[derive(Clone, Default)]
pub(super) struct KeptBlocks(pub(super) ArrayVec<SolutionBlocks, 3>);

impl KeptBlocks {
    /// The blocks one solve older, with `fresh` (of age 0) in front, the
    /// oldest dropped beyond `len` and any on another grid than `fresh`.
    pub(super) fn push(mut self, fresh: Option<SolutionBlocks>, len: usize) -> Self {
        for b in &mut self.0 {
            b.age += 1;
        }
        if let Some(f) = fresh {
            self.0.retain(|b| b.basis.steps == f.basis.steps);
            self.0.truncate(len - 1);
            self.0.insert(0, f);
        }
        self.0.truncate(len);
        self
    }

    /// Whether the newest blocks are less than `every` solves older than
    /// the next answer, and there are enough to extrapolate from without
    /// that one's.
    pub(super) fn skip_next(&self, every: u32) -> bool {
        self.0.len() >= 2 && self.0[0].age + 1 < every
    }

    /// Where the next solve's matrix comes from: the blocks extrapolated
    /// to it (none from fewer than two).
    pub(super) fn origin(&self) -> Option<Origin> {
        let [at, before, rest @ ..] = &self.0[..] else {
            return None;
        };
        let earlier = rest.first();
        Some(Origin {
            at: at.basis,
            path: Some(Path {
                before: before.basis,
                earlier: earlier.map(|e| e.basis),
                ages: [at.age + 1, before.age + 1, earlier.map_or(0, |e| e.age + 1)],
            }),
        })
    }

    /// The kept blocks with their ages at the next solve: the points of
    /// its extrapolation ([`KeptBlocks::origin`]).
    pub(super) fn next_points(&self) -> ArrayVec<(&Blocks, u32), 3> {
        self.0.iter().map(|b| (&*b.blocks, b.age + 1)).collect()
    }

    /// Whether `h` is the extrapolation of the same blocks as the next
    /// solve's ([`KeptBlocks::origin`]) to an earlier solve.
    pub(super) fn lags(&self, h: &Origin) -> bool {
        let (Some(path), [at, before, rest @ ..]) = (&h.path, &self.0[..]) else {
            return false;
        };
        at.basis == h.at
            && before.basis == path.before
            && rest.first().map(|e| e.basis) == path.earlier
            && at.age + 1 != path.ages[0]
    }

    /// The kept blocks at `basis`, if any.
    pub(super) fn at(&self, basis: &Basis) -> Option<&Blocks> {
        self.0
            .iter()
            .find(|b| b.basis == *basis)
            .map(|b| &*b.blocks)
    }
}
