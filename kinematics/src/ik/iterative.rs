//! The paper's iterative inverse (Section 3.2, Fig. 3), every branch tracked on its own, with
//! an optional Newton tail.
//!
//! # Algorithm
//! For a target `T = (B_R_last, B_P_last)` and each (arm branch `b`, wrist offset class `σ`):
//! 1. zero-offset initial guess `B_P_F = B_P_last`;
//! 2. arm branch `b` in closed form for `B_P_F` → arm joints; the robot's forearm chain
//!    (`Kinematics::forearm_unchecked`) gives `B_T_F`; the wrist reaches the *exact*
//!    commanded orientation `F_R_last = B_R_Fᵀ B_R_last` (so the orientation error stays at
//!    round-off in every iteration), and its offset vector `F_P_last` is that of class `σ`;
//! 3. CPE (Eq. 11) `= |B_P_last − (B_P_F + B_R_F F_P_last)|`, which is exactly the position
//!    error of forward kinematics at the current joints; stop below
//!    [`IterativeOptions::tolerance`];
//! 4. Eq. 7: `B_P_F = B_P_last − B_R_F F_P_last`, back to 2.
//!
//! `F_P_last` is computed either as the paper does, from the wrist angles solved in this
//! iteration (`OffsetMode::WristAngles`: wrist closed form, then the wrist chain
//! `Kinematics::wrist_unchecked`), or directly from the ERRATA's bisector identity
//! (`OffsetMode::Bisector`, the default: `F_P_H = σ L normalize(F_R_H ŷ + ẑ)`, no wrist
//! angles in the loop; the wrist is solved once at the end). The two are the same iteration
//! (a test checks that their CPE sequences agree), so the DUJ wrist's four solutions need two
//! runs per arm branch: the twins of a class share the offset and both are returned.
//!
//! CPE after the first iteration is `|F_P_last| = L` (41 mm) whatever the pose: the
//! zero-offset guess puts the forearm origin on the target, and the hand lands one offset
//! away. Thereafter the error contracts by about `L / (2 r)` per iteration (ERRATA), `r` the
//! moment arm of the regional arm.
//!
//! # Newton tail
//! Once CPE is below [`IterativeOptions::newton_threshold`], the remaining steps are Newton
//! steps on the three position residuals with the orientation constraint exact: solve
//! `J Δq = [e; 0]` with the robot's 6×6 Jacobian at the current joints (`e` the position
//! residual, zero angular velocity; the arm part by the Schur complement of the wrist's
//! angular 3×3 block, the full LU where that block is ill-conditioned), move the arm joints
//! by their part of `Δq`, and re-solve the wrist in closed form. That is Newton's method on
//! `g(x) = p_hand(x) − B_P_last` for the arm variables `x`, with `∂g/∂x` the Schur complement
//! of the wrist's rotational block; it converges quadratically. A Newton step that does not decrease CPE is discarded and the
//! branch continues by fixed-point steps.
//!
//! Measured (`tests/ik_convergence.rs`, `newton_tail_savings`: 100 random Table-1 poses per
//! robot, every (branch, class) run that converges both ways, iterations to CPE < 1e-10 m):
//!
//! | robot | pure: median / p90 / max | Newton tail from 1e-3 m: median / p90 / max |
//! |---|---|---|
//! | cylindrical1-duj | 6 / 8 / 9 | 4 / 4 / 5 |
//! | spherical-duj | 6 / 8 / 9 | 4 / 5 / 5 |
//! | articulated-duj | 7 / 10 / 65 | 4 / 5 / 15 |
//!
//! So the tail saves 2–3 iterations on typical runs and removes the long tails of slowly
//! contracting runs (ratio near 1 close to arm singularities), since Newton does not depend
//! on the contraction ratio `L/(2r)`. In wall time (release build, interpreter robots, 100
//! poses × all runs) it is about break-even: 1.20 vs 1.21 ms (cylindrical I), 2.15 vs 2.35 ms
//! (spherical), 4.67 vs 4.20 ms (articulated, where the long tails are): a Newton step costs a
//! 6×6 Jacobian and LU, several fixed-point steps' worth with the interpreter. The pure
//! iteration's answer is also less accurate in joint space when it contracts slowly (CPE
//! 1e-10 m left up to ~1e-8 rad), which the Newton tail fixes. Cartesian and Cylindrical II
//! need no tail: their forearm z axis is constant, so by the bisector identity the second
//! iteration is exact (that is why they have closed forms).
//!
//! # The articulated arm's fixed-point phase
//! [`iterate`] (the robot's own `[ik]` arm and wrist, [`OffsetMode::Bisector`]) on an
//! articulated offset-DUJ robot (its prepared iteration from the robot's cache,
//! [`PreparedIteration::for_robot`]) runs the fixed-point steps of every (branch, class) on the
//! prepared trig-free loop ([`crate::ik::prepared`], all runs evaluated together as lanes)
//! until each run ends or its CPE falls below the Newton threshold, then goes on from there
//! with this module's own steps (the Newton tail, stepped for all runs in lockstep; the
//! stopping tests; the restarts, each led by one lane from its restart point; the FK
//! checks). It is the same iteration: the hand-over state is re-evaluated through the robot's
//! forearm chain and must reproduce the loop's last CPE, failures carry this module's own
//! reasons, and a test compares every trace with [`iterate_with`] on the same arm and wrist
//! (which runs every step here). [`OffsetMode::WristAngles`] (the paper's as printed, used by
//! the paper report) and other arms run every step here.
//!
//! # Failure detection
//! A branch ends, reported in its [`BranchTrace`], when the arm branch becomes unreachable
//! ([`BranchOutcome::Unreachable`], also when the zero-offset guess itself is out of reach),
//! the arm or wrist is singular ([`BranchOutcome::Singular`]), CPE grows for
//! [`IterativeOptions::divergence_window`] consecutive iterations or exceeds 100 × its first
//! value ([`BranchOutcome::Diverged`]), the CPE ratio stays above
//! [`IterativeOptions::stagnation_ratio`] for [`IterativeOptions::stagnation_window`]
//! iterations ([`BranchOutcome::Stagnated`]), or the iteration cap is hit
//! ([`BranchOutcome::IterationLimit`]). Nothing is looped on and nothing NaN is returned.
//!
//! # Restarts
//! With [`IterativeOptions::warm_start`] (default; off in [`IterativeOptions::paper`]) a
//! failed run is retried from other starting forearm positions: the forearm of the same arm
//! branch's converged other-class run, and, when the zero-offset guess itself is out of the
//! branch's reach (the ERRATA's main failure cause, within about `L` of the workspace
//! boundary), points one offset length away from the hand in fixed directions. Over 100
//! random articulated poses this raised the rate at which the generating configuration is
//! found from 87% to 97% (`tests/ik_table1.rs`).

use std::borrow::Cow;

use nalgebra::{Matrix3, Matrix4, Vector3};

use crate::ik::arm::ArmGeometry;
use crate::ik::general6r::eigen::Lu;
use crate::ik::prepared::{Leading, PreparedIteration, RunOutcome};
use crate::ik::types::{
    IkError, Method, Solution, ValidPose, rotation, rotation_angle_between, translation, verify,
};
use crate::ik::wrist::{OffsetClass, WristGeometry, WristSolution};
use crate::robot::Kinematics;

/// A regional-arm position solver the iterative method can drive: given the forearm origin
/// `B_P_F` (metres, robot base frame), the arm joints of one branch.
pub trait ArmInverse {
    /// Number of branches (stable indices `0..branch_count()`).
    fn branch_count(&self) -> usize;
    /// Arm joint values (order of [`ArmInverse::joints`]) of `branch` for `p_f`.
    fn solve_branch(&self, p_f: &Vector3<f64>, branch: usize) -> Result<[f64; 3], IkError>;
    /// Joint-vector indices of the arm joints.
    fn joints(&self) -> [usize; 3];
    /// Whether [`ArmInverse::solve_branch`] succeeds for `p_f` and `branch` (an
    /// implementation may answer without building the error).
    fn reaches(&self, p_f: &Vector3<f64>, branch: usize) -> bool {
        self.solve_branch(p_f, branch).is_ok()
    }
}

impl ArmInverse for ArmGeometry {
    fn branch_count(&self) -> usize {
        ArmGeometry::branch_count(self)
    }
    fn solve_branch(&self, p_f: &Vector3<f64>, branch: usize) -> Result<[f64; 3], IkError> {
        ArmGeometry::solve_branch(self, p_f, branch)
    }
    fn joints(&self) -> [usize; 3] {
        ArmGeometry::joints(self)
    }
    fn reaches(&self, p_f: &Vector3<f64>, branch: usize) -> bool {
        ArmGeometry::reaches(self, p_f, branch)
    }
}

/// A wrist orientation solver the iterative method can drive.
pub trait WristInverse {
    /// The offset classes (one run per class and arm branch).
    fn classes(&self) -> &[OffsetClass];
    /// `F_P_last` (metres, in `{F}`) shared by the class's solutions reaching `f_r_last`.
    fn offset_vector(
        &self,
        f_r_last: &Matrix3<f64>,
        class: OffsetClass,
    ) -> Result<Vector3<f64>, IkError>;
    /// The class's wrist solutions reaching `f_r_last` (joint values, order of
    /// [`WristInverse::joints`]).
    fn solve_class(
        &self,
        f_r_last: &Matrix3<f64>,
        class: OffsetClass,
    ) -> Result<Vec<WristSolution>, IkError>;
    /// The first of [`WristInverse::solve_class`]'s solutions, if any (an implementation may
    /// answer without building the others).
    fn first_of_class(
        &self,
        f_r_last: &Matrix3<f64>,
        class: OffsetClass,
    ) -> Result<Option<[f64; 3]>, IkError> {
        Ok(self.solve_class(f_r_last, class)?.first().map(|s| s.angles))
    }
    /// Calls `visit` with each of [`WristInverse::solve_class`]'s solutions, in its order (an
    /// implementation may answer without building a vector).
    fn visit_class(
        &self,
        f_r_last: &Matrix3<f64>,
        class: OffsetClass,
        visit: &mut dyn FnMut([f64; 3]),
    ) -> Result<(), IkError> {
        for s in self.solve_class(f_r_last, class)? {
            visit(s.angles);
        }
        Ok(())
    }
    /// Joint-vector indices of the wrist joints.
    fn joints(&self) -> [usize; 3];
}

impl WristInverse for WristGeometry {
    fn classes(&self) -> &[OffsetClass] {
        WristGeometry::classes(self)
    }
    fn offset_vector(
        &self,
        f_r_last: &Matrix3<f64>,
        class: OffsetClass,
    ) -> Result<Vector3<f64>, IkError> {
        WristGeometry::offset_vector(self, f_r_last, class)
    }
    fn solve_class(
        &self,
        f_r_last: &Matrix3<f64>,
        class: OffsetClass,
    ) -> Result<Vec<WristSolution>, IkError> {
        WristGeometry::solve_class(self, f_r_last, class)
    }
    fn joints(&self) -> [usize; 3] {
        WristGeometry::joints(self)
    }
    fn first_of_class(
        &self,
        f_r_last: &Matrix3<f64>,
        class: OffsetClass,
    ) -> Result<Option<[f64; 3]>, IkError> {
        WristGeometry::first_of_class(self, f_r_last, class)
    }
    fn visit_class(
        &self,
        f_r_last: &Matrix3<f64>,
        class: OffsetClass,
        visit: &mut dyn FnMut([f64; 3]),
    ) -> Result<(), IkError> {
        WristGeometry::visit_class(self, f_r_last, class, visit)
    }
}

/// How each iteration obtains the wrist offset vector `F_P_last`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OffsetMode {
    /// ERRATA's bisector identity: no wrist angles in the loop (default).
    Bisector,
    /// As printed (Fig. 3): solve the wrist angles, evaluate the wrist chain's position.
    WristAngles,
}

/// Settings of the iterative method. Lengths in metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IterativeOptions {
    /// Stop when CPE is below this, metres (default 1e-10).
    pub tolerance: f64,
    /// Iteration cap per branch run, fixed-point and Newton steps together (default 100).
    pub max_iterations: usize,
    /// Switch to Newton steps below this CPE, metres; `None` for the paper's pure iteration
    /// (default `Some(1e-3)`).
    pub newton_threshold: Option<f64>,
    /// Source of `F_P_last` in each iteration (default [`OffsetMode::Bisector`]).
    pub offset_mode: OffsetMode,
    /// A CPE ratio above this counts as no progress (default 0.95).
    pub stagnation_ratio: f64,
    /// This many no-progress iterations in a row end the run as stagnated (default 8).
    pub stagnation_window: usize,
    /// This many CPE increases in a row end the run as diverged (default 4).
    pub divergence_window: usize,
    /// A converged run's solutions are kept if FK closes to this, metres and radians
    /// (default 1e-9).
    pub accept_tolerance: f64,
    /// Rerun a failed (branch, class) from the forearm of the same arm branch's converged
    /// other-class run (default true; off in [`IterativeOptions::paper`]). Recovers runs whose
    /// zero-offset guess is out of the arm's reach (near the outer workspace boundary).
    pub warm_start: bool,
}

impl Default for IterativeOptions {
    fn default() -> Self {
        IterativeOptions {
            tolerance: 1e-10,
            max_iterations: 100,
            newton_threshold: Some(1e-3),
            offset_mode: OffsetMode::Bisector,
            stagnation_ratio: 0.95,
            stagnation_window: 8,
            divergence_window: 4,
            accept_tolerance: 1e-9,
            warm_start: true,
        }
    }
}

impl IterativeOptions {
    /// The paper's iteration as printed: zero-offset start only, no Newton tail, wrist angles
    /// solved every iteration.
    pub fn paper() -> Self {
        IterativeOptions {
            newton_threshold: None,
            offset_mode: OffsetMode::WristAngles,
            warm_start: false,
            ..Self::default()
        }
    }
}

/// How one branch run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum BranchOutcome {
    /// CPE fell below the tolerance.
    Converged,
    /// The arm branch could not reach the forearm position (at the given iteration, 1-based;
    /// iteration 1 means the zero-offset guess is out of reach).
    Unreachable {
        /// Iteration at which it happened.
        iteration: usize,
        /// The arm solver's reason.
        reason: String,
    },
    /// The arm or wrist was singular.
    Singular {
        /// Iteration at which it happened.
        iteration: usize,
        /// The solver's reason.
        reason: String,
    },
    /// CPE kept growing.
    Diverged,
    /// CPE stopped decreasing.
    Stagnated,
    /// The iteration cap was hit while still making progress.
    IterationLimit,
}

/// The record of one branch run: Fig. 4's curve for one (arm branch, offset class).
#[derive(Clone, Debug, PartialEq)]
pub struct BranchTrace {
    /// Arm branch index (see [`crate::ik::arm`]).
    pub branch: usize,
    /// Wrist offset class.
    pub class: OffsetClass,
    /// CPE after each iteration (Eq. 11), metres: `cpe[0]` is after the zero-offset initial
    /// guess (= `L` for a DUJ wrist).
    pub cpe: Vec<f64>,
    /// FK orientation error (radians) at each iteration's joints, recorded in
    /// [`OffsetMode::WristAngles`] mode (empty in [`OffsetMode::Bisector`] mode, which has no
    /// wrist angles in the loop): round-off in every iteration, as Section 3.2 says.
    pub orientation_error: Vec<f64>,
    /// How many of the iterations were Newton steps (they are the last ones).
    pub newton_steps: usize,
    /// How the run ended.
    pub outcome: BranchOutcome,
    /// The last joint vector (radians / metres; the class's first wrist solution), if the
    /// run got as far as one: a seed for a numeric fallback when the run failed.
    pub last_joints: Option<Vec<f64>>,
    /// FK-verified solutions of a converged run (both twins of a DUJ class).
    pub solutions: Vec<Solution>,
    /// The run did not start from the zero-offset guess but from another run's forearm
    /// ([`IterativeOptions::warm_start`]).
    pub warm_start: bool,
}

impl BranchTrace {
    /// Total iterations of the run.
    pub fn iterations(&self) -> usize {
        self.cpe.len()
    }
}

/// Everything the iterative method found for one pose.
#[derive(Clone, Debug, PartialEq)]
pub struct IterativeResult {
    /// One trace per (arm branch, offset class), in branch-major order.
    pub traces: Vec<BranchTrace>,
}

impl IterativeResult {
    /// All solutions of all converged runs (not deduplicated: distinct runs converge to
    /// distinct solutions except at coincidences).
    pub fn solutions(&self) -> Vec<Solution> {
        self.traces
            .iter()
            .flat_map(|t| t.solutions.iter().cloned())
            .collect()
    }
}

fn split(t: &Matrix4<f64>) -> (Matrix3<f64>, Vector3<f64>) {
    (rotation(t), translation(t))
}

/// Runs the iterative method on every (arm branch, offset class) of `robot` for `pose`
/// (`T_base_last`, metres), with the robot's own `[ik]` arm and wrist.
///
/// Errors: a bad pose ([`ValidPose::new`]), or [`IkError::Unsupported`] if the robot has no
/// (valid) `[ik]` structure. Failed branches are not errors: see each trace's outcome.
pub fn iterate(
    robot: &dyn Kinematics,
    pose: &Matrix4<f64>,
    opts: &IterativeOptions,
) -> Result<IterativeResult, IkError> {
    iterate_valid(robot, &ValidPose::new(pose)?, opts)
}

/// [`iterate`] for a pose checked once at the boundary ([`ValidPose`]).
pub(crate) fn iterate_valid(
    robot: &dyn Kinematics,
    valid: &ValidPose,
    opts: &IterativeOptions,
) -> Result<IterativeResult, IkError> {
    let geometry = geometry(robot)?;
    let (arm, wrist) = &*geometry;
    if opts.offset_mode == OffsetMode::Bisector
        && let Ok(prepared) = PreparedIteration::for_robot(robot)
    {
        check_options(opts)?;
        if let Some(result) = iterate_led(robot, arm, wrist, &prepared, &valid.matrix(), opts) {
            return Ok(result);
        }
    }
    iterate_with_valid(robot, arm, wrist, valid, opts)
}

/// The robot's `[ik]` arm and wrist ([`ArmGeometry::from_robot`], then
/// [`WristGeometry::from_robot`]): borrowed from its set-up cache when it has one
/// ([`Kinematics::ik_cache`], built on its first use), read afresh otherwise.
pub(crate) fn geometry(
    robot: &dyn Kinematics,
) -> Result<Cow<'_, (ArmGeometry, WristGeometry)>, IkError> {
    match robot.ik_cache() {
        Some(cache) => cache.geometry(robot).map(Cow::Borrowed),
        None => Ok(Cow::Owned((
            ArmGeometry::from_robot(robot)?,
            WristGeometry::from_robot(robot)?,
        ))),
    }
}

/// [`iterate_valid`] with the fixed-point phase on the robot's prepared articulated loop (see
/// the module docs); `None` if the loop is not the articulated one. `opts` must be checked.
fn iterate_led(
    robot: &dyn Kinematics,
    arm: &ArmGeometry,
    wrist: &WristGeometry,
    prepared: &PreparedIteration<'_>,
    pose: &Matrix4<f64>,
    opts: &IterativeOptions,
) -> Option<IterativeResult> {
    let switch = opts.newton_threshold.unwrap_or(0.0);
    let mut leads = prepared.leading(pose, opts, switch)?;
    let ctx = Run {
        robot,
        arm,
        wrist,
        pose,
        opts,
    };
    // Every run handed over first, then their Newton tails stepped in lockstep (one step of
    // each run still going per round: the same steps as one run at a time, so the same
    // traces, but independent runs' long dependency chains overlap).
    let mut runs = Vec::with_capacity(arm.branch_count() * wrist.classes().len());
    for branch in 0..arm.branch_count() {
        for &class in wrist.classes() {
            let lead = leads
                .iter_mut()
                .find(|l| {
                    l.as_ref()
                        .is_some_and(|l| l.branch == branch && l.class == class)
                })
                .and_then(Option::take);
            runs.push(match lead.and_then(|l| ctx.handover(l, None)) {
                Some(handed) => Ok(handed),
                None => Err(run_branch(robot, arm, wrist, pose, branch, class, opts)),
            });
        }
    }
    let mut going = true;
    while going {
        going = false;
        for (run, goes_on) in runs.iter_mut().filter_map(|r| r.as_mut().ok()) {
            if *goes_on {
                *goes_on = ctx.step(run);
                going |= *goes_on;
            }
        }
    }
    let mut traces: Vec<BranchTrace> = runs
        .into_iter()
        .map(|r| r.map_or_else(|t| t, |(run, _)| ctx.finish(run)))
        .collect();
    if opts.warm_start {
        let rerun = |branch, class, p_f0: &Vector3<f64>| {
            prepared
                .leading_from(pose, opts, switch, (branch, class), p_f0)
                .and_then(|l| ctx.resume(l, Some(p_f0)))
                .unwrap_or_else(|| {
                    run_branch_from(robot, arm, wrist, pose, branch, class, opts, p_f0)
                })
        };
        warm_restarts(robot, arm, wrist, pose, &mut traces, rerun);
    }
    Some(IterativeResult { traces })
}

/// [`iterate`] with explicit arm and wrist solvers (any [`ArmInverse`] / [`WristInverse`]).
pub fn iterate_with<A, W>(
    robot: &dyn Kinematics,
    arm: &A,
    wrist: &W,
    pose: &Matrix4<f64>,
    opts: &IterativeOptions,
) -> Result<IterativeResult, IkError>
where
    A: ArmInverse + ?Sized,
    W: WristInverse + ?Sized,
{
    iterate_with_valid(robot, arm, wrist, &ValidPose::new(pose)?, opts)
}

/// [`iterate_with`] for a pose checked once at the boundary ([`ValidPose`]).
pub(crate) fn iterate_with_valid<A, W>(
    robot: &dyn Kinematics,
    arm: &A,
    wrist: &W,
    valid: &ValidPose,
    opts: &IterativeOptions,
) -> Result<IterativeResult, IkError>
where
    A: ArmInverse + ?Sized,
    W: WristInverse + ?Sized,
{
    let pose = &valid.matrix();
    check_options(opts)?;
    let mut traces = Vec::with_capacity(arm.branch_count() * wrist.classes().len());
    for branch in 0..arm.branch_count() {
        for &class in wrist.classes() {
            traces.push(run_branch(robot, arm, wrist, pose, branch, class, opts));
        }
    }
    if opts.warm_start {
        warm_restarts(
            robot,
            arm,
            wrist,
            pose,
            &mut traces,
            |branch, class, p_f0| {
                run_branch_from(robot, arm, wrist, pose, branch, class, opts, p_f0)
            },
        );
    }
    Ok(IterativeResult { traces })
}

/// Unit directions (axes and cube diagonals) for restarts whose zero-offset guess is out of
/// reach: the true forearm origin lies about one offset length from the hand, so one of
/// `B_P_last − |F_P_last| d` is usually inside the branch's reach.
const RESTART_DIRECTIONS: [[f64; 3]; 14] = {
    const S: f64 = 0.577_350_269_189_625_8; // 1/sqrt(3)
    [
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
        [S, S, S],
        [S, S, -S],
        [S, -S, S],
        [S, -S, -S],
        [-S, S, S],
        [-S, S, -S],
        [-S, -S, S],
        [-S, -S, -S],
    ]
};

/// At most this many restarts per failed (branch, class) run.
const MAX_RESTARTS: usize = 3;

/// Reruns failed (branch, class) runs from other starting points
/// ([`IterativeOptions::warm_start`]): first from the forearm of a converged run of the same arm branch and the
/// other class (`B_P_F = B_P_last − B_R_F F_P_last(σ)` with that run's forearm), then, if the
/// zero-offset guess itself was out of the branch's reach, from `B_P_last − ℓ d` for the
/// directions `d` of [`RESTART_DIRECTIONS`] that the branch can reach (`ℓ` the offset
/// length). The first rerun that converges replaces the failed trace; otherwise the failed
/// trace keeps its outcome and, if it had no iterate, takes a rerun's last joints as a
/// fallback seed.
///
/// `rerun(branch, class, p_f0)` runs one (branch, class) from `p_f0` ([`run_branch_from`],
/// or the same run led by the prepared loop).
fn warm_restarts<A, W, R>(
    robot: &dyn Kinematics,
    arm: &A,
    wrist: &W,
    pose: &Matrix4<f64>,
    traces: &mut [BranchTrace],
    rerun: R,
) where
    A: ArmInverse + ?Sized,
    W: WristInverse + ?Sized,
    R: Fn(usize, OffsetClass, &Vector3<f64>) -> BranchTrace,
{
    let (r_t, p_t) = split(pose);
    // Offset length: |F_P_last| of any class (the same for every orientation without a tool).
    let offset_len = wrist
        .offset_vector(&Matrix3::identity(), OffsetClass::Principal)
        .map(|o| o.norm())
        .unwrap_or(0.0);
    for i in 0..traces.len() {
        if traces[i].outcome == BranchOutcome::Converged {
            continue;
        }
        let (branch, class) = (traces[i].branch, traces[i].class);
        let mut starts = Vec::new();
        if let Some(donor) = traces
            .iter()
            .find(|t| t.branch == branch && t.class != class && !t.solutions.is_empty())
            .map(|t| t.solutions[0].joints.clone())
            && let Some(t_f) = robot.forearm_unchecked(&donor)
        {
            let (r_f, _) = split(&t_f);
            if let Ok(offset) = wrist.offset_vector(&(r_f.transpose() * r_t), class) {
                starts.push(p_t - r_f * offset);
            }
        }
        let unreachable_start = matches!(
            traces[i].outcome,
            BranchOutcome::Unreachable { iteration: 1, .. }
        );
        if unreachable_start && offset_len > 0.0 {
            starts.extend(
                RESTART_DIRECTIONS
                    .iter()
                    .map(|d| p_t - offset_len * Vector3::new(d[0], d[1], d[2])),
            );
        }
        let mut runs = 0;
        for p_f0 in starts {
            if runs >= MAX_RESTARTS {
                break;
            }
            if !arm.reaches(&p_f0, branch) {
                continue;
            }
            runs += 1;
            let rerun = rerun(branch, class, &p_f0);
            if rerun.outcome == BranchOutcome::Converged {
                traces[i] = rerun;
                break;
            } else if traces[i].last_joints.is_none() {
                traces[i].last_joints = rerun.last_joints;
            }
        }
    }
}

fn check_options(opts: &IterativeOptions) -> Result<(), IkError> {
    let ok = opts.tolerance.is_finite()
        && opts.tolerance > 0.0
        && opts.max_iterations > 0
        && opts
            .newton_threshold
            .is_none_or(|t| t.is_finite() && t > 0.0)
        && opts.stagnation_ratio.is_finite()
        && opts.stagnation_ratio > 0.0
        && opts.stagnation_window > 0
        && opts.divergence_window > 0
        && opts.accept_tolerance.is_finite()
        && opts.accept_tolerance > 0.0;
    if ok {
        Ok(())
    } else {
        Err(IkError::Unsupported(format!(
            "invalid iterative options: tolerance {} m, max_iterations {}, newton_threshold {}, \
             stagnation_ratio {}, stagnation_window {}, divergence_window {}, accept_tolerance {} \
             (tolerances and ratios must be finite and positive, counts at least 1)",
            opts.tolerance,
            opts.max_iterations,
            opts.newton_threshold
                .map_or_else(|| "none".to_string(), |t| t.to_string()),
            opts.stagnation_ratio,
            opts.stagnation_window,
            opts.divergence_window,
            opts.accept_tolerance
        )))
    }
}

/// Current state of a run: forearm pose, hand position error (the joints it was evaluated
/// at stay in the caller's buffer).
struct State {
    r_f: Matrix3<f64>,
    offset: Vector3<f64>,
    p_hand: Vector3<f64>,
    cpe: f64,
    /// FK orientation error at the current joints ([`OffsetMode::WristAngles`] only).
    orientation_error: Option<f64>,
}

/// Arm branch → joints, forearm → wrist offset → CPE, evaluated at `q` with the arm joints
/// set to `x` (and, in [`OffsetMode::WristAngles`], the wrist joints to the class's first
/// solution), written into `q`. `Err((singular?, reason))`.
#[allow(clippy::too_many_arguments)]
fn evaluate<A, W>(
    robot: &dyn Kinematics,
    arm: &A,
    wrist: &W,
    q: &mut [f64],
    x: &[f64; 3],
    target: (&Matrix3<f64>, &Vector3<f64>),
    class: OffsetClass,
    mode: OffsetMode,
) -> Result<State, IkError>
where
    A: ArmInverse + ?Sized,
    W: WristInverse + ?Sized,
{
    for (&j, &v) in arm.joints().iter().zip(x) {
        q[j] = v;
    }
    let t_f = robot
        .forearm_unchecked(q)
        .ok_or_else(|| IkError::Unsupported("robot has no forearm chain".into()))?;
    let (r_f, p_f) = split(&t_f);
    let f_r_last = r_f.transpose() * target.0;
    let mut orientation_error = None;
    let offset = match mode {
        OffsetMode::Bisector => wrist.offset_vector(&f_r_last, class)?,
        OffsetMode::WristAngles => {
            let sols = wrist.solve_class(&f_r_last, class)?;
            let sol = sols.first().ok_or_else(|| IkError::Unreachable {
                reason: "wrist cannot reach the orientation".into(),
            })?;
            for (&j, &v) in wrist.joints().iter().zip(&sol.angles) {
                q[j] = v;
            }
            let t_w = robot
                .wrist_unchecked(q)
                .ok_or_else(|| IkError::Unsupported("robot has no wrist chain".into()))?;
            orientation_error = Some(rotation_angle_between(
                &rotation(&robot.fk_unchecked(q)),
                target.0,
            ));
            translation(&t_w)
        }
    };
    let p_hand = p_f + r_f * offset;
    let cpe = (target.1 - p_hand).norm();
    if !cpe.is_finite() {
        return Err(IkError::Singular("non-finite CPE".into()));
    }
    Ok(State {
        r_f,
        offset,
        p_hand,
        cpe,
        orientation_error,
    })
}

/// Writes the class's first wrist solution for the current forearm into `q`.
fn set_first_wrist<W: WristInverse + ?Sized>(
    wrist: &W,
    q: &mut [f64],
    r_f: &Matrix3<f64>,
    r_target: &Matrix3<f64>,
    class: OffsetClass,
) -> Result<(), IkError> {
    if let Some(angles) = wrist.first_of_class(&(r_f.transpose() * r_target), class)? {
        for (&j, &v) in wrist.joints().iter().zip(&angles) {
            q[j] = v;
        }
    }
    Ok(())
}

/// One Newton step on the arm variables: `J Δq = [e; 0]`, arm part only.
fn newton_arm_step<A: ArmInverse + ?Sized>(
    robot: &dyn Kinematics,
    arm: &A,
    q: &[f64],
    e: &Vector3<f64>,
) -> Option<[f64; 3]> {
    if q.len() != 6 {
        return None;
    }
    let mut buf = [0.0; 36];
    robot.jacobian_unchecked(q, &mut buf);
    let joints = arm.joints();
    let dq = arm_part_of_step(&buf, joints, e)?;
    let x = [
        q[joints[0]] + dq[0],
        q[joints[1]] + dq[1],
        q[joints[2]] + dq[2],
    ];
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// The arm joints' part of `J⁻¹ [e; 0]` for the 6×6 Jacobian `j` (column-major, rows
/// `[v; ω]`) with arm columns `arm`: with the wrist columns `w`, `[e; 0] = [A B; C D] [Δa; Δw]`
/// gives `Δw = −D⁻¹ C Δa` and `(A − B D⁻¹ C) Δa = e` (the Schur complement of the wrist's
/// angular block), two 3×3 inverses by the adjugate. Where `D` or the complement is
/// ill-conditioned ([`inverse3`]), the whole system by LU with partial pivoting.
fn arm_part_of_step(j: &[f64; 36], arm: [usize; 3], e: &Vector3<f64>) -> Option<[f64; 3]> {
    let mut wrist = [0usize; 3];
    let mut n = 0;
    for c in 0..6 {
        if !arm.contains(&c) && n < 3 {
            wrist[n] = c;
            n += 1;
        }
    }
    let at = |r: usize, c: usize| j[c * 6 + r];
    let block = |r0: usize, cols: &[usize; 3]| -> [[f64; 3]; 3] {
        std::array::from_fn(|r| std::array::from_fn(|k| at(r0 + r, cols[k])))
    };
    let (a, b, c, d) = (
        block(0, &arm),
        block(0, &wrist),
        block(3, &arm),
        block(3, &wrist),
    );
    let schur = inverse3(&d).and_then(|di| {
        let x = mul3(&di, &c);
        let bx = mul3(&b, &x);
        let s: [[f64; 3]; 3] = std::array::from_fn(|r| std::array::from_fn(|k| a[r][k] - bx[r][k]));
        inverse3(&s)
    });
    if let Some(si) = schur {
        let e = [e.x, e.y, e.z];
        return Some(std::array::from_fn(|r| {
            si[r][0] * e[0] + si[r][1] * e[1] + si[r][2] * e[2]
        }));
    }
    let rows: [[f64; 6]; 6] = std::array::from_fn(|r| std::array::from_fn(|c| at(r, c)));
    let dq = Lu::<6>::new(rows)?.solve(&[e.x, e.y, e.z, 0.0, 0.0, 0.0]);
    Some(arm.map(|k| dq[k]))
}

/// `m⁻¹` by the adjugate, if `|det m|` is at least `1e-8` of the product of `m`'s column
/// norms (Hadamard's bound on `|det m|`: a scale-free test that `m` is far from singular).
#[inline]
fn inverse3(m: &[[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let cof =
        |r0: usize, r1: usize, c0: usize, c1: usize| m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0];
    // adj[i][k] = cofactor of m[k][i].
    let adj = [
        [cof(1, 2, 1, 2), -cof(0, 2, 1, 2), cof(0, 1, 1, 2)],
        [-cof(1, 2, 0, 2), cof(0, 2, 0, 2), -cof(0, 1, 0, 2)],
        [cof(1, 2, 0, 1), -cof(0, 2, 0, 1), cof(0, 1, 0, 1)],
    ];
    let det = m[0][0] * adj[0][0] + m[0][1] * adj[1][0] + m[0][2] * adj[2][0];
    // Squared, so that no square root is taken.
    let col2 = |k: usize| m[0][k] * m[0][k] + m[1][k] * m[1][k] + m[2][k] * m[2][k];
    let bound2 = col2(0) * col2(1) * col2(2);
    let far_from_singular = det * det >= 1e-16 * bound2 && bound2 > 0.0 && det.is_finite();
    if !far_from_singular {
        return None;
    }
    let inv = 1.0 / det;
    Some(adj.map(|row| row.map(|v| v * inv)))
}

#[inline]
fn mul3(x: &[[f64; 3]; 3], y: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    std::array::from_fn(|r| {
        std::array::from_fn(|k| x[r][0] * y[0][k] + x[r][1] * y[1][k] + x[r][2] * y[2][k])
    })
}

fn failure(err: IkError, iteration: usize) -> BranchOutcome {
    match err {
        IkError::Singular(reason) => BranchOutcome::Singular { iteration, reason },
        other => BranchOutcome::Unreachable {
            iteration,
            reason: other.to_string(),
        },
    }
}

/// One (branch, class) run of the iteration; see the module docs.
pub fn run_branch<A, W>(
    robot: &dyn Kinematics,
    arm: &A,
    wrist: &W,
    pose: &Matrix4<f64>,
    branch: usize,
    class: OffsetClass,
    opts: &IterativeOptions,
) -> BranchTrace
where
    A: ArmInverse + ?Sized,
    W: WristInverse + ?Sized,
{
    let p_t = translation(pose);
    run_branch_from(robot, arm, wrist, pose, branch, class, opts, &p_t)
}

/// [`run_branch`] from an explicit first forearm position `p_f0` (metres, base frame) instead
/// of the zero-offset guess `B_P_F = B_P_last` (then `cpe[0]` is no longer `L`).
#[allow(clippy::too_many_arguments)]
pub fn run_branch_from<A, W>(
    robot: &dyn Kinematics,
    arm: &A,
    wrist: &W,
    pose: &Matrix4<f64>,
    branch: usize,
    class: OffsetClass,
    opts: &IterativeOptions,
    p_f0: &Vector3<f64>,
) -> BranchTrace
where
    A: ArmInverse + ?Sized,
    W: WristInverse + ?Sized,
{
    let p_t = translation(pose);
    let q = vec![0.0; robot.dof()];
    let mut run = Progress {
        trace: BranchTrace {
            branch,
            class,
            cpe: Vec::new(),
            orientation_error: Vec::new(),
            newton_steps: 0,
            outcome: BranchOutcome::IterationLimit,
            last_joints: None,
            solutions: Vec::new(),
            warm_start: *p_f0 != p_t,
        },
        work: q.clone(),
        q,
        p_f: *p_f0,
        newton: opts.newton_threshold,
        growth: 0,
        slow: 0,
        state: None,
    };
    let ctx = Run {
        robot,
        arm,
        wrist,
        pose,
        opts,
    };
    ctx.iterate(&mut run);
    ctx.finish(run)
}

/// A run of the iteration between iterations.
struct Progress {
    trace: BranchTrace,
    /// The joints of the accepted state (zeros before the first).
    q: Vec<f64>,
    /// The candidate step's joints, swapped into `q` when the step is accepted (no allocation
    /// per iteration).
    work: Vec<f64>,
    /// The forearm origin of the next fixed-point step (base frame, metres).
    p_f: Vector3<f64>,
    /// The Newton threshold while Newton steps are still tried.
    newton: Option<f64>,
    growth: usize,
    slow: usize,
    state: Option<State>,
}

/// What every iteration of a run reads.
struct Run<'a, A: ?Sized, W: ?Sized> {
    robot: &'a dyn Kinematics,
    arm: &'a A,
    wrist: &'a W,
    pose: &'a Matrix4<f64>,
    opts: &'a IterativeOptions,
}

impl<A, W> Run<'_, A, W>
where
    A: ArmInverse + ?Sized,
    W: WristInverse + ?Sized,
{
    /// Iterates `run` until it ends (its outcome set, or the iteration cap).
    fn iterate(&self, run: &mut Progress) {
        while self.step(run) {}
    }

    /// One iteration of `run`; `false` once it has ended (its outcome set, or the iteration
    /// cap reached).
    fn step(&self, run: &mut Progress) -> bool {
        let (robot, arm, wrist, opts) = (self.robot, self.arm, self.wrist, self.opts);
        let (r_t, p_t) = split(self.pose);
        let (branch, class) = (run.trace.branch, run.trace.class);
        let trace = &mut run.trace;
        if trace.cpe.len() >= opts.max_iterations {
            return false;
        }
        let iteration = trace.cpe.len() + 1;
        // Newton step if close enough, otherwise a fixed-point step.
        let mut next = None;
        if let (Some(threshold), Some(s)) = (run.newton, run.state.as_ref())
            && s.cpe < threshold
        {
            run.work.copy_from_slice(&run.q);
            let e = p_t - s.p_hand;
            let ok = set_first_wrist(wrist, &mut run.work, &s.r_f, &r_t, class).is_ok();
            match newton_arm_step(robot, arm, &run.work, &e).filter(|_| ok) {
                Some(x) => {
                    match evaluate(
                        robot,
                        arm,
                        wrist,
                        &mut run.work,
                        &x,
                        (&r_t, &p_t),
                        class,
                        opts.offset_mode,
                    ) {
                        Ok(n) if n.cpe < s.cpe => {
                            trace.newton_steps += 1;
                            next = Some(n);
                        }
                        _ => run.newton = None,
                    }
                }
                None => run.newton = None,
            }
        }
        let next = match next {
            Some(n) => n,
            None => {
                let x = match arm.solve_branch(&run.p_f, branch) {
                    Ok(x) => x,
                    Err(e) => {
                        trace.outcome = failure(e, iteration);
                        return false;
                    }
                };
                run.work.copy_from_slice(&run.q);
                match evaluate(
                    robot,
                    arm,
                    wrist,
                    &mut run.work,
                    &x,
                    (&r_t, &p_t),
                    class,
                    opts.offset_mode,
                ) {
                    Ok(n) => n,
                    Err(e) => {
                        trace.outcome = failure(e, iteration);
                        return false;
                    }
                }
            }
        };
        let prev = trace.cpe.last().copied();
        trace.cpe.push(next.cpe);
        if let Some(e) = next.orientation_error {
            trace.orientation_error.push(e);
        }
        std::mem::swap(&mut run.q, &mut run.work);
        run.p_f = p_t - next.r_f * next.offset;
        let cpe = next.cpe;
        run.state = Some(next);
        if cpe < opts.tolerance {
            trace.outcome = BranchOutcome::Converged;
            return false;
        }
        if let Some(prev) = prev {
            run.growth = if cpe > prev { run.growth + 1 } else { 0 };
            run.slow = if cpe > opts.stagnation_ratio * prev {
                run.slow + 1
            } else {
                0
            };
            if run.growth >= opts.divergence_window
                || cpe > 100.0 * trace.cpe[0].max(opts.tolerance)
            {
                trace.outcome = BranchOutcome::Diverged;
                return false;
            }
            if run.slow >= opts.stagnation_window {
                trace.outcome = BranchOutcome::Stagnated;
                return false;
            }
        }
        true
    }

    /// The run that the prepared articulated loop led ([`PreparedIteration::leading`]), with
    /// its fixed-point iterations as they were, ready for this iteration's own steps (the
    /// Newton tail) from its last state, and whether it goes on. The state is re-evaluated
    /// here through the robot's forearm chain and must reproduce the loop's last CPE (to 1e-12 m + 1e-6
    /// relative); a failure's reason is this iteration's own at the same point. `None` (the
    /// caller runs the branch itself) where either does not hold, which only round-off at a
    /// threshold can cause.
    fn handover(&self, lead: Leading, start: Option<&Vector3<f64>>) -> Option<(Progress, bool)> {
        let (robot, arm, wrist, opts) = (self.robot, self.arm, self.wrist, self.opts);
        let (r_t, p_t) = split(self.pose);
        let (branch, class) = (lead.branch, lead.class);
        let mut q = vec![0.0; robot.dof()];
        let mut state = None;
        let mut p_f = start.copied().unwrap_or(p_t);
        if let Some(qa) = &lead.q {
            let x = arm.joints().map(|j| qa[j]);
            let st = evaluate(
                robot,
                arm,
                wrist,
                &mut q,
                &x,
                (&r_t, &p_t),
                class,
                opts.offset_mode,
            )
            .ok()?;
            let last = *lead.cpe.last()?;
            // False for NaN too.
            let agrees = (st.cpe - last).abs() <= 1e-12 + 1e-6 * last;
            if !agrees {
                return None;
            }
            p_f = p_t - st.r_f * st.offset;
            state = Some(st);
        }
        let outcome = match lead.outcome {
            None | Some(RunOutcome::IterationLimit) => BranchOutcome::IterationLimit,
            Some(RunOutcome::Converged) => BranchOutcome::Converged,
            Some(RunOutcome::Diverged) => BranchOutcome::Diverged,
            Some(RunOutcome::Stagnated) => BranchOutcome::Stagnated,
            Some(RunOutcome::Unreachable { iteration } | RunOutcome::Singular { iteration }) => {
                let err = match arm.solve_branch(&p_f, branch) {
                    Err(e) => e,
                    Ok(x) => {
                        let mut w = q.clone();
                        evaluate(
                            robot,
                            arm,
                            wrist,
                            &mut w,
                            &x,
                            (&r_t, &p_t),
                            class,
                            opts.offset_mode,
                        )
                        .err()?
                    }
                };
                failure(err, iteration)
            }
        };
        let run = Progress {
            trace: BranchTrace {
                branch,
                class,
                cpe: lead.cpe,
                orientation_error: Vec::new(),
                newton_steps: 0,
                outcome,
                last_joints: None,
                solutions: Vec::new(),
                warm_start: start.is_some_and(|p| *p != p_t),
            },
            work: q.clone(),
            q,
            p_f,
            newton: opts.newton_threshold,
            growth: lead.growth,
            slow: lead.slow,
            state,
        };
        Some((run, lead.outcome.is_none()))
    }

    /// [`Run::handover`], then the run to its end and its trace.
    fn resume(&self, lead: Leading, start: Option<&Vector3<f64>>) -> Option<BranchTrace> {
        let (mut run, goes_on) = self.handover(lead, start)?;
        if goes_on {
            self.iterate(&mut run);
        }
        Some(self.finish(run))
    }

    /// The ended run's trace: the last joints, and the class's FK-verified solutions if it
    /// converged.
    fn finish(&self, run: Progress) -> BranchTrace {
        let (robot, wrist, pose, opts) = (self.robot, self.wrist, self.pose, self.opts);
        let Progress {
            mut trace,
            mut q,
            state,
            ..
        } = run;
        let Some(state) = state else {
            return trace;
        };
        let r_t = rotation(pose);
        let class = trace.class;
        let converged = trace.outcome == BranchOutcome::Converged;
        let iterations = trace.cpe.len();
        let joints = wrist.joints();
        let mut first = None;
        let mut verified = Vec::new();
        let visited = wrist.visit_class(&(state.r_f.transpose() * r_t), class, &mut |angles| {
            first.get_or_insert(angles);
            if converged {
                let mut qq = q.clone();
                for (&j, &v) in joints.iter().zip(&angles) {
                    qq[j] = v;
                }
                let sol = verify(robot, pose, qq, iterations, Method::Iterative);
                if sol.position_error <= opts.accept_tolerance
                    && sol.orientation_error <= opts.accept_tolerance
                {
                    verified.push(sol);
                }
            }
        });
        // The last joints carry the class's first wrist solution.
        if let Some(angles) = first {
            for (&j, &v) in joints.iter().zip(&angles) {
                q[j] = v;
            }
        }
        match visited {
            Ok(()) => trace.solutions = verified,
            Err(e) if converged => trace.outcome = failure(e, iterations),
            Err(_) => {}
        }
        trace.last_joints = Some(q);
        trace
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::robot;

    /// The Schur-complement step is the arm part of the full 6×6 solve (nalgebra's LU here),
    /// also through its LU fallback when the wrist block is singular.
    #[test]
    fn arm_step_is_the_arm_part_of_the_full_solve() {
        let mut seed = 5u64;
        let mut next = || crate::test_support::lcg(&mut seed);
        let mut fallbacks = 0;
        for k in 0..400 {
            let mut j: [f64; 36] = std::array::from_fn(|_| next());
            let arm = [[0, 1, 2], [3, 4, 5], [0, 2, 4], [1, 3, 5]][k % 4];
            let wrist: Vec<usize> = (0..6).filter(|c| !arm.contains(c)).collect();
            if k % 5 == 0 {
                // The wrist's angular block of rank 2: its third column a sum of the others.
                for r in 3..6 {
                    j[wrist[2] * 6 + r] = j[wrist[0] * 6 + r] + j[wrist[1] * 6 + r];
                }
                fallbacks += 1;
            }
            let e = Vector3::new(next(), next(), next());
            let full = nalgebra::Matrix6::from_column_slice(&j)
                .lu()
                .solve(&nalgebra::Vector6::new(e.x, e.y, e.z, 0.0, 0.0, 0.0))
                .unwrap();
            let got = arm_part_of_step(&j, arm, &e).unwrap();
            let scale = full.amax().max(1.0);
            for i in 0..3 {
                assert!(
                    (got[i] - full[arm[i]]).abs() < 1e-9 * scale,
                    "{k}: {got:?} vs {full:?}"
                );
            }
        }
        assert!(fallbacks > 50);
        assert!(inverse3(&[[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]]).is_none());
    }

    #[test]
    fn first_cpe_is_the_offset_and_runs_converge() {
        let robot = robot("spherical-duj");
        let q = [0.4, 0.3, 0.9, 1.0, 0.3, -0.4];
        let pose = robot.fk_unchecked(&q);
        let res = iterate(&robot, &pose, &IterativeOptions::paper()).unwrap();
        assert_eq!(res.traces.len(), 4);
        for t in &res.traces {
            assert!((t.cpe[0] - 0.041).abs() < 1e-12, "{:?}", t.cpe);
            assert_eq!(t.outcome, BranchOutcome::Converged, "{t:?}");
            assert_eq!(t.solutions.len(), 2);
            assert_eq!(t.newton_steps, 0);
        }
        let all = res.solutions();
        assert!(all.iter().any(|s| {
            s.joints
                .iter()
                .zip(&q)
                .all(|(a, b)| crate::ik::wrap_angle(a - b).abs() < 1e-8)
        }));
    }

    #[test]
    fn bisector_and_wrist_angle_modes_are_the_same_iteration() {
        let robot = robot("articulated-duj");
        let q = [0.3, 0.5, -0.9, 0.7, -0.4, 0.35];
        let pose = robot.fk_unchecked(&q);
        let paper = iterate(&robot, &pose, &IterativeOptions::paper()).unwrap();
        let bisector = iterate(
            &robot,
            &pose,
            &IterativeOptions {
                newton_threshold: None,
                ..IterativeOptions::default()
            },
        )
        .unwrap();
        for (a, b) in paper.traces.iter().zip(&bisector.traces) {
            assert_eq!(a.cpe.len(), b.cpe.len());
            for (x, y) in a.cpe.iter().zip(&b.cpe) {
                assert!(
                    (x - y).abs() < 1e-12 + 1e-9 * x,
                    "{:?} vs {:?}",
                    a.cpe,
                    b.cpe
                );
            }
        }
    }

    #[test]
    fn bad_options_and_poses_are_errors() {
        let robot = robot("cylindrical1-duj");
        let pose = robot.fk_unchecked(&[0.1, 0.2, 0.5, 0.1, 0.1, 0.1]);
        let bad = IterativeOptions {
            tolerance: f64::NAN,
            ..IterativeOptions::default()
        };
        assert!(matches!(
            iterate(&robot, &pose, &bad),
            Err(IkError::Unsupported(_))
        ));
        let mut p = pose;
        p[(0, 0)] = 2.0;
        assert!(matches!(
            iterate(&robot, &p, &IterativeOptions::default()),
            Err(IkError::NotARotation { .. })
        ));
    }

    #[test]
    fn unreachable_initial_guess_is_reported() {
        let robot = robot("articulated-duj");
        // Far outside the reach (L1 + L2 + L3 = 2 m).
        let mut pose = Matrix4::identity();
        pose[(0, 3)] = 3.0;
        let res = iterate(&robot, &pose, &IterativeOptions::default()).unwrap();
        for t in &res.traces {
            assert!(
                matches!(t.outcome, BranchOutcome::Unreachable { iteration: 1, .. }),
                "{t:?}"
            );
            assert!(t.solutions.is_empty() && t.cpe.is_empty());
        }
    }
}
