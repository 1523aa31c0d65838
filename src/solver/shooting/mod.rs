//! The stateful shooting solver shared by [`super::InverseSolver`] and
//! [`super::ForwardSolver`]: warm starts, continuation, cold starts.
//!
//! - `state`: the solver ([`Shooting`]), its warm state and the accessors;
//! - `solve`: the solves: warm walks, the start from the solution history,
//!   continuation and the cold solves;
//! - `checks`: the checks of a converged point (stability, error
//!   estimate, an automatic grid refined or coarsened, Newton taken on to a
//!   requested accuracy);
//! - `commit`: an accepted answer kept as the next solve's warm start, with
//!   the Newton matrix it extrapolates;
//! - `kept`: the Newton matrix's blocks at the last solutions;
//! - `snapshot`: the warm state as plain data ([`Snapshot`]), and back.

mod checks;
mod commit;
mod kept;
mod snapshot;
mod solve;
mod state;

pub use snapshot::Snapshot;
pub(crate) use state::Shooting;
