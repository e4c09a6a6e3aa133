//! The IK driver: picks the closed form, the iterative method, the general 6R elimination or
//! the numeric solver from the robot's structure (found from its DH table, and its `[ik]`
//! section where it has one), and returns FK-verified solutions.
//!
//! Strategy ([`strategy`]):
//! - a chain whose table admits a geometric closed form (spherical wrist with two parallel or
//!   two intersecting arm axes or a general arm, three parallel axes next to an intersecting
//!   pair; [`mod@crate::schema::classify`]) → [`crate::ik::geometric_plan::solve`] on the
//!   plan prepared once per robot ([`Kinematics::geometric_plan`]);
//! - `whole = "cartesian-duj"` / `"cylindrical2-duj"` → [`closed_form::cartesian_duj`] /
//!   [`closed_form::cylindrical2_duj`] (Eq. 8, Eqs. 9–10);
//! - an arm with a decoupled wrist (spherical, or DUJ with `L = 0`) →
//!   [`closed_form::decoupled`];
//! - an arm with the offset DUJ wrist ([`SolveOptions::complete`], the default) → the
//!   iterative method ([`iterative::iterate`]) when the fast-path certificate
//!   ([`crate::ik::complete::fast_path_certificate`]) proves it finds every solution and it
//!   found the certified count; otherwise the complete solver
//!   ([`crate::ik::complete::solve_all`]);
//! - the same without `complete`, or where the complete solver does not apply → the
//!   iterative method, every branch; a run that stalls, diverges or loses its branch is
//!   handed to the numeric solver ([`numeric::solve`], damped least squares) seeded with the
//!   run's last iterate, and if no run converges at all, to many-start numeric search;
//! - no `[ik]` section and six revolute joints without a closed form → the general 6R
//!   elimination ([`crate::ik::general6r`]), with the many-start search added when it cannot
//!   certify its answer;
//! - otherwise → many-start numeric search ([`numeric::many_start`]), run unconstrained
//!   (limits are flagged afterwards, [`limits`]).
//!
//! Each strategy's method sits behind one small trait (`family::IkFamily`; the paper's four
//! closed forms share one implementor, `family::PaperClosedForm`); the driver checks the pose
//! once ([`ValidPose`]), selects the family from the strategy and hands it the checked pose.
//!
//! Limits never remove a solution ([`limits`]): every solution carries `within_limits`, and a
//! joint whose limits span more than a turn contributes every representative inside them
//! unless [`SolveOptions::representatives`] asks for one per turn.
//!
//! "All solutions" means: complete for the closed forms and the complete/certified path;
//! without it, the iterative method gives the Table 1 count on typical poses but no proof
//! (ERRATA: near the first joint axis and the outer workspace boundary real solutions can be
//! missed). Each [`Solution`]'s `method` says which method answered.
//!
//! Poses are `T_base_last` (metres); joint vectors are in declaration order (radians /
//! metres), revolute angles wrapped to `[-π, π)`.

use nalgebra::Matrix4;

use crate::ik::closed_form;
use crate::ik::family::{
    CARTESIAN_DUJ, CYLINDRICAL2_DUJ, DECOUPLED, DUJ_WRIST_ALONE, General6rFamily,
    GeometricPlanFamily, IkFamily, NumericFamily, OffsetDujFamily, numeric_accept,
};
use crate::ik::iterative::{self, BranchTrace, IterativeOptions};
use crate::ik::limits;
use crate::ik::numeric;
use crate::ik::prepared::PreparedSolver;
use crate::ik::solutions;
use crate::ik::structure::ik_structure;
use crate::ik::types::{Completeness, IkError, Solution, ValidPose};
use crate::ik::wrist::{OffsetClass, WristGeometry};
use crate::model::WholeSolver;
use crate::robot::Kinematics;
use crate::schema::classify::Family;

/// Which method [`solve_all`] uses for a robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Strategy {
    /// A closed form found from the DH table itself ([`crate::schema::plan::GeometricPlan`]: spherical wrist or
    /// three parallel axes), every real solution.
    Geometric(Family),
    /// A named whole-robot closed form.
    WholeClosedForm(WholeSolver),
    /// Regional arm + decoupled wrist in closed form.
    Decoupled,
    /// The paper's iterative method (offset wrist), with numeric fallback.
    Iterative,
    /// The DUJ wrist alone ([`closed_form::duj_wrist_alone`]).
    DujWristAlone,
    /// The general 6R elimination ([`crate::ik::general6r`]) for a six-revolute chain with
    /// no closed form; where it cannot certify its answer, the many-start numeric search runs
    /// as well and its solutions are added.
    General6r,
    /// No `[ik]` structure: many-start numeric search.
    Numeric,
}

impl Strategy {
    /// Whether the strategy is a closed form (every real solution, no iteration).
    pub fn is_closed_form(self) -> bool {
        matches!(
            self,
            Strategy::Geometric(_)
                | Strategy::WholeClosedForm(_)
                | Strategy::Decoupled
                | Strategy::DujWristAlone
        )
    }

    /// A short description for reports (`kin info`).
    pub fn describe(self) -> String {
        match self {
            Strategy::Geometric(f) => {
                format!("closed form {} (from the DH table)", f.solver_name())
            }
            Strategy::WholeClosedForm(WholeSolver::CartesianDuj) => {
                "whole-robot closed form cartesian-duj, Eq. 8 ([ik] section)".into()
            }
            Strategy::WholeClosedForm(WholeSolver::Cylindrical2Duj) => {
                "whole-robot closed form cylindrical2-duj, Eqs. 9-10 ([ik] section)".into()
            }
            Strategy::Decoupled => {
                "regional arm + spherical wrist in closed form ([ik] section)".into()
            }
            Strategy::Iterative => {
                "the paper's iterative method with the complete solver ([ik] section)".into()
            }
            Strategy::DujWristAlone => {
                "the DUJ wrist alone in closed form (Table A.1, offset direction from the hand position)".into()
            }
            Strategy::General6r => {
                "general 6R elimination (eigenproblem; numeric search added where not certified)"
                    .into()
            }
            Strategy::Numeric => {
                "many-start numeric search (no closed form for this structure)".into()
            }
        }
    }
}

/// The method [`solve_all`] uses for `robot`: a whole-robot closed form named in `[ik]`
/// first, then the closed form the DH table's structure admits ([`Kinematics::geometric_plan`],
/// prepared once per robot), then the `[ik]` section's arm/wrist split, then numeric search.
/// Errors: [`IkError::Unsupported`] if the `[ik]` section names solvers the DH rows do not fit
/// ([`crate::ik::structure::check_structure`]).
pub fn strategy(robot: &dyn Kinematics) -> Result<Strategy, IkError> {
    match robot.ik_cache() {
        Some(cache) => cache.strategy(robot),
        None => strategy_uncached(robot),
    }
}

/// [`strategy`] computed from the robot's model (what its cache keeps).
pub(crate) fn strategy_uncached(robot: &dyn Kinematics) -> Result<Strategy, IkError> {
    if let Some(plan) = robot.geometric_plan() {
        return Ok(Strategy::Geometric(plan.family));
    }
    let Some(structure) = ik_structure(robot.model()).map_err(IkError::Unsupported)? else {
        if closed_form::bare_duj_wrist(robot).is_some() {
            return Ok(Strategy::DujWristAlone);
        }
        if robot.general6r().is_some() {
            return Ok(Strategy::General6r);
        }
        return Ok(Strategy::Numeric);
    };
    if let Some(whole) = structure.whole {
        return Ok(Strategy::WholeClosedForm(whole));
    }
    let wrist = WristGeometry::from_robot(robot)?;
    Ok(if closed_form::is_decoupled(&wrist) {
        Strategy::Decoupled
    } else {
        Strategy::Iterative
    })
}

pub use crate::ik::family::SolveOptions;

/// Every solution the robot's methods find for `pose` (see the module docs), deduplicated,
/// sorted lexicographically by joint vector. With default [`SolveOptions`].
///
/// Errors: a bad pose (non-finite, not a rotation, not homogeneous); [`IkError::Unreachable`]
/// if nothing was found (with the reason: arm out of reach, iteration failures...);
/// [`IkError::Singular`] where a closed form hits a singularity.
pub fn solve_all(robot: &dyn Kinematics, pose: &Matrix4<f64>) -> Result<Vec<Solution>, IkError> {
    solve_all_with(robot, pose, &SolveOptions::default())
}

/// [`solve_all`] with explicit options. Limits never remove a solution: each carries
/// `within_limits`, and joints whose limits span more than a turn contribute every
/// representative inside them unless [`SolveOptions::representatives`] says otherwise.
pub fn solve_all_with(
    robot: &dyn Kinematics,
    pose: &Matrix4<f64>,
    opts: &SolveOptions,
) -> Result<Vec<Solution>, IkError> {
    solve_all_with_valid(robot, &ValidPose::new(pose)?, opts)
}

/// [`solve_all_with`] for a pose checked once at the boundary.
fn solve_all_with_valid(
    robot: &dyn Kinematics,
    valid: &ValidPose,
    opts: &SolveOptions,
) -> Result<Vec<Solution>, IkError> {
    let found = solve_modulo_turns_valid(robot, valid, opts)?.0;
    limits::expand(robot, &valid.matrix(), found, opts.representatives)
}

/// [`solve_all_with`] and its completeness statement: certified for the closed forms (every
/// real solution of the structure), for the DUJ complete solver when every box was decided,
/// and for the general 6R elimination when its certificate holds (when it does not, the
/// many-start search's solutions were added); never certified for the paper's iteration
/// without the complete solver or the many-start numeric search.
pub fn solve_all_with_completeness(
    robot: &dyn Kinematics,
    pose: &Matrix4<f64>,
    opts: &SolveOptions,
) -> Result<(Vec<Solution>, Completeness), IkError> {
    let (found, complete) = solve_modulo_turns(robot, pose, opts)?;
    Ok((
        limits::expand(robot, pose, found, opts.representatives)?,
        complete,
    ))
}

/// Every solution, one per solution modulo 2π (the solvers' own answer).
fn solve_modulo_turns(
    robot: &dyn Kinematics,
    pose: &Matrix4<f64>,
    opts: &SolveOptions,
) -> Result<(Vec<Solution>, Completeness), IkError> {
    solve_modulo_turns_valid(robot, &ValidPose::new(pose)?, opts)
}

/// [`solve_modulo_turns`] for a pose checked once (here, at the boundary): the family the
/// robot's structure selects ([`family`]) answers; its solutions are deduplicated and sorted
/// unless it did so itself.
fn solve_modulo_turns_valid(
    robot: &dyn Kinematics,
    valid: &ValidPose,
    opts: &SolveOptions,
) -> Result<(Vec<Solution>, Completeness), IkError> {
    let answer = family(strategy(robot)?).solve(robot, valid, opts)?;
    if answer.finished {
        return Ok((answer.solutions, answer.completeness));
    }
    let mut found = solutions::dedupe(robot, answer.solutions, opts.dedupe_tolerance);
    solutions::sort_lexicographic(&mut found);
    Ok((found, answer.completeness))
}

/// The solver family of a strategy (selected by structure, [`strategy`]).
fn family(strategy: Strategy) -> &'static dyn IkFamily {
    match strategy {
        Strategy::Geometric(_) => &GeometricPlanFamily,
        Strategy::WholeClosedForm(WholeSolver::CartesianDuj) => &CARTESIAN_DUJ,
        Strategy::WholeClosedForm(WholeSolver::Cylindrical2Duj) => &CYLINDRICAL2_DUJ,
        Strategy::Decoupled => &DECOUPLED,
        Strategy::Iterative => &OffsetDujFamily,
        Strategy::DujWristAlone => &DUJ_WRIST_ALONE,
        Strategy::General6r => &General6rFamily,
        Strategy::Numeric => &NumericFamily,
    }
}

/// The solution nearest to `seed` (Euclidean distance of wrapped joint differences,
/// [`solutions::distance`]), with default options. See [`solve_nearest_with`].
pub fn solve_nearest(
    robot: &dyn Kinematics,
    pose: &Matrix4<f64>,
    seed: &[f64],
) -> Result<Solution, IkError> {
    solve_nearest_with(robot, pose, seed, &SolveOptions::default())
}

/// Below this distance (Euclidean, wrapped joint differences, rad / m) from the seed, a
/// solution on the seed's own branch is returned by [`solve_nearest_with`] without computing
/// the other branches.
pub const NEAREST_SHORTCUT: f64 = 0.1;

/// The solution nearest to `seed`.
///
/// For the iterative strategy the seed's own branch (arm branch and wrist offset class of
/// the seed, [`solutions::branch_of`]) is run first; if it yields a solution within
/// [`NEAREST_SHORTCUT`] of the seed, that one is returned and no other branch is computed
/// (the trajectory case: the seed is the previous solution). Otherwise, and for the other
/// strategies (closed forms are cheap), all solutions are computed and the nearest returned;
/// if there are none, the numeric solver is tried from the seed itself. With default
/// options an offset-DUJ robot takes the prepared path first ([`PreparedSolver`]): the seed's
/// branch when the fast-path certificate proves it contracting, then, where the certificate
/// settles every branch, the nearest of the certified runs — the same answers without the
/// free iteration or the full solve.
///
/// Errors: a bad pose; a seed of the wrong length or with non-finite values
/// ([`IkError::Joints`]); [`IkError::Unreachable`] if nothing was found.
pub fn solve_nearest_with(
    robot: &dyn Kinematics,
    pose: &Matrix4<f64>,
    seed: &[f64],
    opts: &SolveOptions,
) -> Result<Solution, IkError> {
    let valid = ValidPose::new(pose)?;
    robot.check_joints(seed)?;
    // The prepared offset-DUJ path (default options): the certified seed branch, within the
    // shortcut distance; else the nearest of the certified runs (provably the nearest of all).
    // Either is what the path below returns, without running the free iteration or
    // computing every solution.
    let iterative = strategy(robot)? == Strategy::Iterative;
    if iterative
        && *opts == SolveOptions::default()
        && let Ok(prepared) = PreparedSolver::for_robot(robot)
        && let Some(s) = prepared.nearest_with_shortcut(&valid, seed, NEAREST_SHORTCUT)
    {
        return Ok(s);
    }
    if iterative && let Some(branch) = solutions::branch_of(robot, seed) {
        let geometry = iterative::geometry(robot)?;
        let (arm, wrist) = &*geometry;
        let class = wrist
            .classes()
            .get(branch.wrist / 2)
            .copied()
            .unwrap_or(OffsetClass::Principal);
        let trace =
            iterative::run_branch(robot, arm, wrist, pose, branch.arm, class, &opts.iterative);
        if let Some(best) = solutions::nearest(robot, &trace.solutions, seed)
            && solutions::distance(robot, &best.joints, seed) <= NEAREST_SHORTCUT
        {
            return Ok(best.clone());
        }
    }
    match solve_all_with_valid(robot, &valid, opts) {
        Ok(all) => solutions::nearest(robot, &all, seed)
            .cloned()
            .ok_or_else(|| IkError::Unreachable {
                reason: "no solution".into(),
            }),
        Err(err @ (IkError::Unreachable { .. } | IkError::Singular(_))) => {
            match numeric::solve_valid(robot, &valid, seed, &opts.numeric) {
                Ok(s) if numeric_accept(&s, opts.accept_tolerance) => Ok(s),
                _ => Err(err),
            }
        }
        Err(e) => Err(e),
    }
}

/// The paper's Fig. 4: the CPE of every branch run, per iteration, with the iteration as
/// printed ([`IterativeOptions::paper`]: no Newton tail). Errors: a bad pose, or
/// [`IkError::Unsupported`] for a robot without an `[ik]` arm/wrist split.
pub fn converge(robot: &dyn Kinematics, pose: &Matrix4<f64>) -> Result<Vec<BranchTrace>, IkError> {
    converge_with(robot, pose, &IterativeOptions::paper())
}

/// [`converge`] with explicit iterative options.
pub fn converge_with(
    robot: &dyn Kinematics,
    pose: &Matrix4<f64>,
    opts: &IterativeOptions,
) -> Result<Vec<BranchTrace>, IkError> {
    Ok(iterative::iterate(robot, pose, opts)?.traces)
}
