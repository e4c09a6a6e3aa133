//! Inverse kinematics: closed-form pieces, the paper's iterative method, a complete solver
//! and numeric fallbacks. Every returned [`Solution`] has been re-checked through forward
//! kinematics; its errors are those measured by that check.
//!
//! Poses are `T_base_last` (homogeneous 4×4, metres); joint vectors are in declaration order
//! (radians / metres).

pub mod arm;
pub mod articulated_poly;
pub mod articulated_vertical;
pub mod closed_form;
pub mod complete;
mod family;
pub mod general6r;
pub mod geometric;
pub mod geometric_plan;
pub mod iterative;
pub mod limits;
pub mod numeric;
pub mod prepared;
pub mod set;
pub mod solutions;
pub mod solver;
pub mod structure;
pub mod trajectory;
mod types;
pub mod wrist;

pub use types::*;

// Layers, bottom up: `types` (poses, solutions, errors; `ValidPose` checked once at the
// boundary) → `set` (dedupe, sort, limits, nearest: no solver imports) → the solver families
// (`geometric` behind `geometric::FamilySolver`, `closed_form`, `iterative`, `complete`,
// `numeric`, `general6r`), each behind one `family::IkFamily` for the driver → the drivers
// (`geometric_plan`, `solver`: validate once, select the family by structure) → `trajectory`
// (following a path, which re-solves). `solutions` (the `set` re-exports and branch labels)
// calls no solver, so every layer above `set` may use it.
