//! The solver families behind the IK driver ([`crate::ik::solver`]): one small trait,
//! [`IkFamily`], implemented once per family, which the driver selects from the robot's
//! structure ([`crate::ik::solver::strategy`]) and calls with the pose it checked once
//! ([`ValidPose`]).
//!
//! - [`GeometricPlanFamily`]: the closed form found from the DH table
//!   ([`geometric_plan::solve`], whose own solvers sit behind
//!   [`crate::ik::geometric::FamilySolver`]);
//! - [`PaperClosedForm`]: the paper's closed forms ([`closed_form`]);
//! - [`OffsetDujFamily`]: the offset DUJ wrist, certified path first (the prepared solver:
//!   fast-path certificate, prepared iteration, complete solver), else the paper's iterative
//!   method with the numeric fallback;
//! - [`General6rFamily`]: the general 6R elimination, with the many-start search where it
//!   cannot certify its answer;
//! - [`NumericFamily`]: the many-start numeric search.
//!
//! A family answers one joint vector per solution modulo 2π (the driver expands wide-limit
//! representatives, [`crate::ik::limits`]) with its completeness statement. Poses are
//! `T_base_last` (metres); joint vectors in declaration order (radians / metres).
//!
//! Layering: this module uses the solvers and the solution-set layer below it, never the
//! driver ([`crate::ik::solver`] re-exports [`SolveOptions`] from here).

use nalgebra::Matrix4;

use crate::ik::closed_form;
use crate::ik::complete::CompleteSolver;
use crate::ik::geometric_plan;
use crate::ik::iterative::{self, BranchOutcome, BranchTrace, IterativeOptions};
use crate::ik::limits::Representatives;
use crate::ik::numeric::{self, NumericOptions};
use crate::ik::prepared::PreparedSolver;
use crate::ik::set::{self as solutions, DEDUPE_TOLERANCE};
use crate::ik::types::{Completeness, IkError, Method, Solution, ValidPose, rotation, verify};
use crate::ik::wrist::{OffsetClass, WristGeometry};
use crate::robot::Kinematics;

/// Settings of the driver.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveOptions {
    /// The iterative method's settings.
    pub iterative: IterativeOptions,
    /// The numeric solver's settings (fallback and robots without `[ik]`).
    pub numeric: NumericOptions,
    /// Hand failed iterative runs to the numeric solver (default true).
    pub numeric_fallback: bool,
    /// Starts of the many-start numeric search (robots without `[ik]`, or when no iterative
    /// run converged), default 64.
    pub numeric_starts: usize,
    /// Seed of the many-start search's pseudo-random generator.
    pub rng_seed: u64,
    /// Solutions closer than this (largest wrapped joint difference, rad / m) are one.
    pub dedupe_tolerance: f64,
    /// A numeric result is kept only if FK closes to this, metres and radians.
    pub accept_tolerance: f64,
    /// For offset-wrist robots, return a provably complete set: the iterative method's
    /// solutions only when [`crate::ik::complete::fast_path_certificate`] holds and they
    /// reach its count, otherwise [`crate::ik::complete::solve_all`] (default true). With
    /// `false`, the paper's iterative method plus the numeric fallback answers, without a
    /// completeness claim.
    pub complete: bool,
    /// Revolute joints whose limits span more than a turn: every representative inside the
    /// limits (default) or one per solution modulo 2π ([`crate::ik::limits`]).
    pub representatives: Representatives,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            iterative: IterativeOptions::default(),
            // Search unconstrained and flag limits afterwards: clamping inside the search
            // loses in-limit solutions whose basin crosses a bound ([`crate::ik::limits`]).
            numeric: NumericOptions::unconstrained(),
            numeric_fallback: true,
            numeric_starts: 64,
            rng_seed: 0x5eed,
            dedupe_tolerance: DEDUPE_TOLERANCE,
            accept_tolerance: 1e-9,
            complete: true,
            representatives: Representatives::default(),
        }
    }
}

/// What a family found for one pose: one joint vector per solution modulo 2π, the
/// completeness statement, and whether the list is already distinct and sorted
/// lexicographically (the driver then returns it as is; otherwise it deduplicates with
/// [`SolveOptions::dedupe_tolerance`] and sorts).
#[derive(Clone, Debug)]
pub(crate) struct FamilyAnswer {
    pub(crate) solutions: Vec<Solution>,
    pub(crate) completeness: Completeness,
    pub(crate) finished: bool,
}

impl FamilyAnswer {
    /// A closed form's answer: complete for its structure, not yet deduplicated.
    fn closed_form(solutions: Vec<Solution>) -> FamilyAnswer {
        FamilyAnswer {
            solutions,
            completeness: Completeness::certified(),
            finished: false,
        }
    }
}

/// One solver family: every solution it finds for a checked pose (see the module docs).
/// Errors: [`IkError::Unsupported`] when the robot does not fit the family,
/// [`IkError::Unreachable`] / [`IkError::Singular`] as the family reports them.
pub(crate) trait IkFamily: Sync {
    fn solve(
        &self,
        robot: &dyn Kinematics,
        pose: &ValidPose,
        opts: &SolveOptions,
    ) -> Result<FamilyAnswer, IkError>;
}

/// The closed form found from the DH table, on the plan prepared once per robot
/// ([`Kinematics::geometric_plan`]).
pub(crate) struct GeometricPlanFamily;

impl IkFamily for GeometricPlanFamily {
    fn solve(
        &self,
        robot: &dyn Kinematics,
        pose: &ValidPose,
        _opts: &SolveOptions,
    ) -> Result<FamilyAnswer, IkError> {
        match robot.geometric_plan() {
            Some(plan) => Ok(FamilyAnswer::closed_form(geometric_plan::solve(
                robot, plan, pose,
            )?)),
            None => Err(IkError::Unsupported(format!(
                "{}: the geometric closed form needs the robot's prepared plan",
                robot.name()
            ))),
        }
    }
}

/// One of the paper's closed forms ([`closed_form`]), complete wherever it answers: Eq. 8
/// ([`CARTESIAN_DUJ`]), Eqs. 9–10 ([`CYLINDRICAL2_DUJ`]), a regional arm with a decoupled wrist
/// ([`DECOUPLED`]), the DUJ wrist alone ([`DUJ_WRIST_ALONE`]).
pub(crate) struct PaperClosedForm(
    fn(&dyn Kinematics, &ValidPose) -> Result<Vec<Solution>, IkError>,
);

/// Eq. 8 ([`closed_form::cartesian_duj`]).
pub(crate) const CARTESIAN_DUJ: PaperClosedForm = PaperClosedForm(closed_form::cartesian_duj_valid);
/// Eqs. 9–10 ([`closed_form::cylindrical2_duj`]).
pub(crate) const CYLINDRICAL2_DUJ: PaperClosedForm =
    PaperClosedForm(closed_form::cylindrical2_duj_valid);
/// Regional arm + decoupled wrist ([`closed_form::decoupled`]).
pub(crate) const DECOUPLED: PaperClosedForm = PaperClosedForm(closed_form::decoupled_valid);
/// The DUJ wrist alone ([`closed_form::duj_wrist_alone`]).
pub(crate) const DUJ_WRIST_ALONE: PaperClosedForm =
    PaperClosedForm(closed_form::duj_wrist_alone_valid);

impl IkFamily for PaperClosedForm {
    fn solve(
        &self,
        robot: &dyn Kinematics,
        pose: &ValidPose,
        _opts: &SolveOptions,
    ) -> Result<FamilyAnswer, IkError> {
        Ok(FamilyAnswer::closed_form((self.0)(robot, pose)?))
    }
}

/// The offset DUJ wrist: with [`SolveOptions::complete`] the certified path
/// ([`complete_path`]) where the complete solver covers the robot; otherwise the paper's
/// iterative method, every branch, a failed run handed to the numeric solver seeded with its
/// last iterate, and many-start search if no run converged (no completeness claim).
pub(crate) struct OffsetDujFamily;

impl IkFamily for OffsetDujFamily {
    fn solve(
        &self,
        robot: &dyn Kinematics,
        valid: &ValidPose,
        opts: &SolveOptions,
    ) -> Result<FamilyAnswer, IkError> {
        if opts.complete {
            match complete_path(robot, valid, opts) {
                Ok((solutions, completeness)) => {
                    return Ok(FamilyAnswer {
                        solutions,
                        completeness,
                        finished: true,
                    });
                }
                Err(IkError::Unsupported(_)) => {}
                Err(e) => return Err(e),
            }
        }
        let completeness = Completeness::not_certified(if opts.complete {
            "the paper's iterative method (no complete solver for this robot): it misses \
             solutions on some poses"
        } else {
            "the paper's iterative method (complete solver switched off): it misses \
             solutions on some poses"
        });
        let pose = &valid.matrix();
        let res = iterative::iterate_valid(robot, valid, &opts.iterative)?;
        let mut out = res.solutions();
        if opts.numeric_fallback {
            let geometry = iterative::geometry(robot)?;
            let wrist = &geometry.1;
            for t in &res.traces {
                if t.outcome == BranchOutcome::Converged {
                    continue;
                }
                if let Some(seed) = &t.last_joints
                    && let Ok(s) = numeric::solve_valid(robot, valid, seed, &opts.numeric)
                    && numeric_accept(&s, opts.accept_tolerance)
                {
                    out.extend(with_wrist_twins(robot, wrist, pose, s, opts));
                }
            }
            if out.is_empty() {
                out = accepted_many_start(robot, valid, opts);
            }
        }
        if out.is_empty() {
            return Err(IkError::Unreachable {
                reason: format!(
                    "no solution found by the iterative method ({}){}",
                    describe(&res.traces),
                    if opts.numeric_fallback {
                        " nor by the numeric fallback"
                    } else {
                        ""
                    }
                ),
            });
        }
        Ok(FamilyAnswer {
            solutions: out,
            completeness,
            finished: false,
        })
    }
}

/// The general 6R elimination ([`general_6r`]).
pub(crate) struct General6rFamily;

impl IkFamily for General6rFamily {
    fn solve(
        &self,
        robot: &dyn Kinematics,
        pose: &ValidPose,
        opts: &SolveOptions,
    ) -> Result<FamilyAnswer, IkError> {
        let (solutions, completeness) = general_6r(robot, pose, opts)?;
        Ok(FamilyAnswer {
            solutions,
            completeness,
            finished: false,
        })
    }
}

/// Many-start numeric search ([`numeric::many_start`]), unconstrained.
pub(crate) struct NumericFamily;

impl IkFamily for NumericFamily {
    fn solve(
        &self,
        robot: &dyn Kinematics,
        pose: &ValidPose,
        opts: &SolveOptions,
    ) -> Result<FamilyAnswer, IkError> {
        let completeness = Completeness::not_certified(format!(
            "many-start numeric search ({} starts): no completeness guarantee",
            opts.numeric_starts
        ));
        let out = accepted_many_start(robot, pose, opts);
        if out.is_empty() {
            return Err(IkError::Unreachable {
                reason: format!(
                    "numeric search from {} starts found no solution",
                    opts.numeric_starts
                ),
            });
        }
        Ok(FamilyAnswer {
            solutions: out,
            completeness,
            finished: false,
        })
    }
}

/// Whether a numeric solution closes FK to `tol` (metres and radians).
pub(crate) fn numeric_accept(s: &Solution, tol: f64) -> bool {
    s.position_error <= tol && s.orientation_error <= tol
}

/// The many-start numeric search of `opts` (starts, seed, options), keeping only the solutions
/// [`numeric_accept`] passes.
fn accepted_many_start(
    robot: &dyn Kinematics,
    valid: &ValidPose,
    opts: &SolveOptions,
) -> Vec<Solution> {
    let pose = &valid.matrix();
    numeric::many_start_valid(
        robot,
        valid,
        opts.numeric_starts,
        opts.rng_seed,
        &opts.numeric,
    )
    .into_iter()
    .filter(|s| numeric_accept(s, opts.accept_tolerance))
    .fold(Vec::new(), |mut kept: Vec<Solution>, s| {
        match kept.iter_mut().find(|k| same_cluster(robot, pose, k, &s)) {
            Some(k)
                if s.position_error + s.orientation_error
                    < k.position_error + k.orientation_error =>
            {
                *k = s;
            }
            Some(_) => {}
            None => kept.push(s),
        }
        kept
    })
}

/// Whether two numeric solutions are one root met twice: near a singular configuration the
/// search stops anywhere inside a thin valley of residual below its tolerance, so one root
/// comes back as several points a little apart. They are one if they are within
/// [`CLUSTER_RADIUS`] (largest wrapped joint difference) and the configuration halfway between
/// them closes FK to [`CLUSTER_RESIDUAL`] as well (between two distinct roots the residual
/// rises). Used for the numeric search only: closed forms keep exact deduplication, so that
/// near-double roots stay two.
fn same_cluster(robot: &dyn Kinematics, pose: &Matrix4<f64>, a: &Solution, b: &Solution) -> bool {
    let d = solutions::joint_difference(robot, &b.joints, &a.joints);
    if d.iter().any(|x| x.abs() > CLUSTER_RADIUS) {
        return false;
    }
    let mid: Vec<f64> = a
        .joints
        .iter()
        .zip(&d)
        .map(|(x, dx)| x + 0.5 * dx)
        .collect();
    let m = verify(robot, pose, mid, 0, Method::Numeric);
    m.position_error <= CLUSTER_RESIDUAL && m.orientation_error <= CLUSTER_RESIDUAL
}

/// Numeric solutions closer than this (rad / m, largest joint difference) may be one root.
const CLUSTER_RADIUS: f64 = 1e-2;
/// ... if the midpoint between them closes FK to this (m / rad).
const CLUSTER_RESIDUAL: f64 = 1e-8;

fn describe(traces: &[BranchTrace]) -> String {
    let mut parts = Vec::new();
    for t in traces {
        let what = match &t.outcome {
            BranchOutcome::Converged => "converged".to_string(),
            BranchOutcome::Unreachable { iteration, .. } => {
                format!("out of reach at iteration {iteration}")
            }
            BranchOutcome::Singular { iteration, .. } => {
                format!("singular at iteration {iteration}")
            }
            BranchOutcome::Diverged => "diverged".into(),
            BranchOutcome::Stagnated => "stagnated".into(),
            BranchOutcome::IterationLimit => "iteration cap".into(),
        };
        let class = match t.class {
            OffsetClass::Principal => "+",
            OffsetClass::Reversed => "-",
        };
        parts.push(format!("branch {}{class}: {what}", t.branch));
    }
    parts.join(", ")
}

/// A numeric solution and every other wrist solution on its forearm that closes FK as well
/// (for the DUJ wrist: its twin `(θ4, θ5 + π, π − θ6)`, same pose).
fn with_wrist_twins(
    robot: &dyn Kinematics,
    wrist: &WristGeometry,
    pose: &Matrix4<f64>,
    s: Solution,
    opts: &SolveOptions,
) -> Vec<Solution> {
    let mut out = Vec::with_capacity(2);
    if let Some(t_f) = robot.forearm_unchecked(&s.joints)
        && let Ok(all) = wrist.solve(&(rotation(&t_f).transpose() * rotation(pose)))
    {
        for w in all {
            let mut q = s.joints.clone();
            wrist.scatter(&w.angles, &mut q);
            let v = verify(robot, pose, q, s.iterations, Method::Numeric);
            if numeric_accept(&v, opts.accept_tolerance) {
                out.push(v);
            }
        }
    }
    out.push(s);
    out
}

/// The certified path for an offset DUJ robot: [`PreparedSolver`] (the fast-path certificate
/// per arm branch, the prepared iteration for the settled branches, the complete solver for
/// the rest), prepared once per robot ([`PreparedSolver::for_robot`]: the robot's set-up
/// cache); with non-default iteration options the same path through the free functions.
fn complete_path(
    robot: &dyn Kinematics,
    valid: &ValidPose,
    opts: &SolveOptions,
) -> Result<(Vec<Solution>, Completeness), IkError> {
    if opts.iterative == IterativeOptions::default() && opts.dedupe_tolerance == DEDUPE_TOLERANCE {
        return PreparedSolver::for_robot(robot)?.solve_modulo_turns_valid(valid);
    }
    // `fast_path_certificate` and `solve_all_detailed` for the checked pose.
    let certified = CompleteSolver::for_robot(robot)?.certificate_valid(valid)?;
    if certified.holds
        && let Some(count) = certified.solutions
    {
        let res = iterative::iterate_valid(robot, valid, &opts.iterative)?;
        let mut fast = solutions::dedupe(robot, res.solutions(), opts.dedupe_tolerance);
        if fast.len() == count {
            if count == 0 {
                return Err(IkError::Unreachable {
                    reason: format!(
                        "no real solution (fast-path certificate: {})",
                        certified.reason
                    ),
                });
            }
            solutions::sort_lexicographic(&mut fast);
            return Ok((fast, Completeness::certified()));
        }
    }
    let detailed = CompleteSolver::for_robot(robot)?.solve_except_valid(valid, [false; 4])?;
    let completeness = detailed.completeness();
    let mut all = detailed.into_result()?;
    all = solutions::dedupe(robot, all, opts.dedupe_tolerance);
    solutions::sort_lexicographic(&mut all);
    Ok((all, completeness))
}

/// The general 6R path: the elimination's candidates as joint vectors, verified by the robot's
/// FK; when the answer is not certified, the many-start numeric search's solutions are added
/// (so that an uncertified answer is never smaller than the numeric one).
fn general_6r(
    robot: &dyn Kinematics,
    valid: &ValidPose,
    opts: &SolveOptions,
) -> Result<(Vec<Solution>, Completeness), IkError> {
    let pose = &valid.matrix();
    let Some(g) = robot.general6r() else {
        return Err(IkError::Unsupported(format!(
            "{}: no general 6R solver prepared",
            robot.name()
        )));
    };
    let answer = g.solve_pose(pose);
    let mut out: Vec<Solution> = answer
        .solutions
        .iter()
        .map(|u| {
            verify(
                robot,
                pose,
                g.joint_variables(u).to_vec(),
                0,
                Method::General6r,
            )
        })
        .filter(|s| numeric_accept(s, opts.accept_tolerance))
        .collect();
    if !answer.certified {
        for s in accepted_many_start(robot, valid, opts) {
            if !out.iter().any(|k| same_cluster(robot, pose, k, &s)) {
                out.push(s);
            }
        }
    }
    if out.is_empty() {
        return Err(IkError::Unreachable {
            reason: if answer.certified {
                "general 6R elimination (certified): no real solution".into()
            } else {
                format!(
                    "general 6R elimination (not certified) and numeric search from {} starts: no solution found",
                    opts.numeric_starts
                )
            },
        });
    }
    Ok((out, answer.completeness()))
}
