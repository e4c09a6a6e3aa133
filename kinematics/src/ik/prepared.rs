//! Prepared offset-wrist solvers: the paper's iteration with no per-call set-up and no
//! allocation ([`PreparedIteration`]), and the certified all-solutions / nearest-solution
//! driver built on it ([`PreparedSolver`]).
//!
//! # The prepared iteration
//! The same fixed-point map as [`crate::ik::iterative`] in its bisector form
//! ([`crate::ik::iterative::OffsetMode::Bisector`]), without the Newton tail: for the target
//! `{H}` origin `P` and y axis `ŷ` (the `[tool]` stripped, in frame 0 — the frame before the
//! first DH row, `[base]` undone), one run per (arm branch `b`, offset class `σ`) iterates
//!
//! ```text
//! W ← P − σ L (ẑ_F(arm_b(W)) + ŷ) / |ẑ_F(arm_b(W)) + ŷ|,     W₀ = P (zero-offset guess),
//! ```
//!
//! (ERRATA, "the offset vector needs no wrist angles"); CPE (Eq. 11) is `|W_next − W|`, which
//! is exactly the hand-position error of the arm configuration `arm_b(W)` with the wrist that
//! reaches the commanded orientation. The robot's `[ik]` structure is read once by
//! [`PreparedIteration::new`], so a call does no parsing, no allocation and no FK in the loop.
//!
//! For the **articulated** arm (Table A.6 with the ERRATA's corrected θ23) the loop is
//! trig-free: `(c1, s1) = ±W_h/|W_h|`, `K3 = ±|W_h| − L1`, and
//! `(cψ, sψ)` for `ψ = atan2(W_z, K3) ± acos(M/D)` from `(K3, W_z)/D` and
//! `(M/D, sqrt(1 − M²/D²))` by the angle-sum formulas, `ẑ_F = (c1 cψ, s1 cψ, sψ)`: one
//! square root for `|W_h|`, one for `D`, one for `sqrt(1 − ·)`, one for `|ẑ_F + ŷ|` per
//! iteration. That reference geometry is cross-checked against the robot's own forearm chain
//! at prepare time. The runs of one pose are evaluated together as lanes (structure of arrays,
//! packed square roots and divisions; a narrower kernel once half of the runs have ended), each
//! lane doing exactly its run's scalar operations, so a run gives the same bits together or
//! alone. Other regional arms use [`ArmGeometry::solve_branch`] and the robot's
//! (generated or interpreted) forearm chain in the loop.
//!
//! A converged run takes its arm angles in closed form (three `atan2`) and its two wrist
//! solutions (the twins of class `σ`) from the DUJ closed form ([`duj_principal`],
//! [`duj_class_from_principal`]), with one forearm-chain evaluation for `B_R_F`; the
//! orientation is then reached exactly and the position error is the last CPE.
//! [`PreparedIteration::iterate`] does *not* run full forward kinematics on its answers;
//! [`PreparedSolver`] does, before it returns any [`Solution`].
//!
//! # The prepared driver
//! [`PreparedSolver::solve_all`] is [`crate::ik::solver::solve_all`]'s certified path for an
//! offset DUJ robot with everything prepared once, per arm branch: the fast-path certificate
//! ([`CompleteSolver::articulated_certificate`], no report strings) settles a branch when its
//! fixed-point map provably contracts on the ball `|W − P| ≤ L` (exactly one solution per
//! offset class, which the iteration from the zero-offset guess finds) or when it cannot reach
//! the ball (no solution). The settled branches' solutions come from the prepared iteration
//! (FK-verified, and only if they are as many as the certificate says); the other branches'
//! from the complete solver restricted to them ([`CompleteSolver::solve_except`]: interval
//! boxes lying wholly on a settled branch are dropped). With every branch settled no
//! subdivision runs at all. For the articulated arm, when not every branch is settled, the
//! θ1 polynomial ([`crate::ik::articulated_poly`], [`CompleteSolver::solve_polynomial`])
//! answers first — certified, all branches at once — and the restricted subdivision runs only
//! on the poses where it gives up (a near-double root, a root at `c5 c6 ≈ 0`).
//! [`PreparedSolver::nearest`] picks the nearest of the certified runs' raw joint vectors and
//! verifies only that one when every branch is settled (no complete solve); otherwise it is
//! the nearest of [`PreparedSolver::solve_all`].
//!
//! # The per-robot cache
//! [`IkCache`] keeps what the `new` constructors compute from a robot's model (owned data, no
//! robot reference), built on a robot's first use and returned to every later call, failures
//! included: [`Kinematics::ik_cache`] hands it out (a `static` per generated robot type, a
//! field of [`crate::DhRobot`]). [`PreparedSolver::for_robot`],
//! [`PreparedIteration::for_robot`] and [`CompleteSolver::for_robot`] rebuild the prepared
//! solvers from it by a copy; the driver ([`crate::ik::solver`]) and the free iterative method
//! ([`crate::ik::iterative::iterate`]: its arm and wrist geometry) use it, so that a driver
//! call on an offset-DUJ robot costs what a call on a held [`PreparedSolver`] costs.

use nalgebra::{Matrix3, Matrix4, Vector3};

use crate::ik::arm::ArmGeometry;
use std::borrow::Cow;
use std::sync::OnceLock;

use crate::ik::complete::{BranchStatus, CompleteParts, CompleteSolver};
use crate::ik::geometric::subproblem::atan2;
use crate::ik::iterative::IterativeOptions;
use crate::ik::limits::{self, Representatives};
use crate::ik::solutions::{self, DEDUPE_TOLERANCE};
use crate::ik::solver::Strategy;
use crate::ik::structure::{ArmLengths, WristStructure, ik_structure};
use crate::ik::types::{
    Completeness, IkError, Method, Solution, ValidPose, inverse_rigid, rotation, translation,
    validate_pose, verify, wrap_angle,
};
use crate::ik::wrist::WristGeometry;
use crate::ik::wrist::{DUJ_SINGULAR_C5C6, OffsetClass, duj_class_from_principal, duj_principal};
use crate::interpreter::fixed_matrix;
use crate::model::{ArmSolver, JointKind};
use crate::robot::Kinematics;

mod lanes;

/// Most arm branches of any regional arm (articulated and PUMA: 4).
pub const MAX_BRANCHES: usize = 4;

/// Most solutions one [`PreparedIteration::iterate`] call can return: 4 arm branches × 2
/// offset classes × 2 wrist twins.
pub const MAX_SOLUTIONS: usize = 16;

/// How one run of the prepared iteration ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunOutcome {
    /// CPE fell below the tolerance.
    Converged,
    /// The arm branch could not reach the forearm position (at `iteration`, 1-based;
    /// iteration 1 means the zero-offset guess is out of reach).
    Unreachable {
        /// Iteration at which it happened.
        iteration: usize,
    },
    /// The arm (forearm origin on the first axis) or the wrist (`|c5 c6|` below
    /// [`DUJ_SINGULAR_C5C6`]) was singular.
    Singular {
        /// Iteration at which it happened.
        iteration: usize,
    },
    /// CPE grew for [`IterativeOptions::divergence_window`] iterations in a row or exceeded
    /// 100 × its first value.
    Diverged,
    /// The CPE ratio stayed above [`IterativeOptions::stagnation_ratio`] for
    /// [`IterativeOptions::stagnation_window`] iterations.
    Stagnated,
    /// [`IterativeOptions::max_iterations`] was reached while still making progress.
    IterationLimit,
}

/// One run of the prepared iteration: (arm branch, offset class), outcome, iterations, final
/// CPE, and (if converged) the two wrist-twin joint vectors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Run {
    /// Arm branch index (see [`crate::ik::arm`]).
    pub branch: usize,
    /// Wrist offset class.
    pub class: OffsetClass,
    /// How the run ended.
    pub outcome: RunOutcome,
    /// Iterations done (CPE evaluations).
    pub iterations: usize,
    /// Last CPE, metres (the hand-position error of the returned configurations).
    pub cpe: f64,
    /// The class's two wrist twins on the converged arm configuration, joint order of the
    /// robot (radians / metres, revolute joints wrapped to `[−π, π)`); meaningful only when
    /// `outcome` is [`RunOutcome::Converged`].
    pub joints: [[f64; 6]; 2],
}

/// Every run of one [`PreparedIteration::iterate`] call, in (branch, class) order, on the
/// stack.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSet {
    runs: [Run; 2 * MAX_BRANCHES],
    len: usize,
}

impl RunSet {
    /// The runs done.
    pub fn runs(&self) -> &[Run] {
        &self.runs[..self.len]
    }

    /// Joint vectors of every converged run (two per run: the wrist twins).
    pub fn solutions(&self) -> impl Iterator<Item = &[f64; 6]> + '_ {
        self.runs()
            .iter()
            .filter(|r| r.outcome == RunOutcome::Converged)
            .flat_map(|r| r.joints.iter())
    }

    /// Number of converged runs.
    pub fn converged(&self) -> usize {
        self.runs()
            .iter()
            .filter(|r| r.outcome == RunOutcome::Converged)
            .count()
    }
}

/// The regional arm's inverse, as the loop evaluates it.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Loop {
    /// Trig-free articulated arm in frame 0, link lengths in metres; `c0 = L3² − L2²`,
    /// `inv_2l3 = 1/(2 L3)`.
    Articulated {
        l1: f64,
        l2: f64,
        l3: f64,
        c0: f64,
        inv_2l3: f64,
    },
    /// [`ArmGeometry::solve_branch`] + the robot's forearm chain, base frame.
    Chain,
}

/// Per-pose target: `{H}` origin and y axis in the loop's frame (frame 0 for the
/// articulated loop, the base frame for the chain loop), and the commanded pose.
struct Target {
    p: [f64; 3],
    y: [f64; 3],
    /// `{H}`'s rotation in the loop's frame.
    r_h: Matrix3<f64>,
    pose: Matrix4<f64>,
}

/// `F_R_0` (the transpose of the ERRATA's corrected articulated forearm rotation in frame 0)
/// from `(c1, s1)` and `(cψ, sψ)`, `ψ = θ2 + θ3` (reference variables).
fn reference_rotation(c1: f64, s1: f64, cp: f64, sp: f64) -> Matrix3<f64> {
    Matrix3::new(-c1 * sp, -s1 * sp, cp, s1, -c1, 0.0, c1 * cp, s1 * cp, sp)
}

/// The paper's iteration prepared once for a robot with the offset DUJ wrist (see the module
/// docs). Frames and units as everywhere: poses `T_base_last` in metres, joints radians /
/// metres, Craig's modified DH.
pub struct PreparedIteration<'a> {
    robot: &'a dyn Kinematics,
    /// What [`PreparedIteration::new`] read and checked from the robot's model: owned, or
    /// borrowed from the robot's cache ([`PreparedIteration::for_robot`]).
    parts: Cow<'a, IterationParts>,
}

/// A [`PreparedIteration`] without its robot reference: everything
/// [`PreparedIteration::new`] reads and checks from the robot's model, owned, held by the
/// per-robot cache ([`IkCache`]).
#[derive(Clone, Debug)]
pub(crate) struct IterationParts {
    arm: ArmGeometry,
    kind: Loop,
    arm_joints: [usize; 3],
    /// `q = x − offsets[k]` (reference variable `x`).
    offsets: [f64; 3],
    revolute: [bool; 3],
    wrist_joints: [usize; 3],
    /// Wrist offset `L`, metres (> 0).
    l: f64,
    /// `last_T_H` (the tool transform's inverse), if any.
    tool_inv: Option<Matrix4<f64>>,
    /// `frame0_T_base`, if the robot has a `[base]` transform.
    base_inv: Option<Matrix4<f64>>,
    /// Articulated: the forearm rotation in frame 0 is the ERRATA's corrected
    /// `B_F_R = [(−c1 sψ, −s1 sψ, cψ), (s1, −c1, 0), (c1 cψ, s1 cψ, sψ)]` (checked against the
    /// chain at prepare time), so a converged run needs no forearm-chain evaluation.
    reference_rotation: bool,
}

impl std::fmt::Debug for PreparedIteration<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PreparedIteration")
            .field("robot", &self.robot.name())
            .field("loop", &self.parts.kind)
            .field("l", &self.parts.l)
            .finish()
    }
}

impl<'a> PreparedIteration<'a> {
    /// Reads and checks `robot`'s `[ik]` structure once. Errors: [`IkError::Unsupported`]
    /// without an `[ik]` section, without an offset DUJ wrist (a spherical wrist or `L = 0`
    /// decouples: use [`crate::ik::closed_form::decoupled`]), with other than six joints, or
    /// if the articulated reference geometry disagrees with the robot's forearm chain.
    pub fn new(robot: &'a dyn Kinematics) -> Result<Self, IkError> {
        let model = robot.model();
        let structure = ik_structure(model)
            .map_err(IkError::Unsupported)?
            .ok_or_else(|| {
                IkError::Unsupported(format!(
                    "robot `{}` has no [ik] section (arm/wrist split)",
                    model.name
                ))
            })?;
        let (wrist_joints, l) = match structure.wrist {
            WristStructure::Duj { joints, offset } if offset != 0.0 => (joints, offset),
            _ => {
                return Err(IkError::Unsupported(format!(
                    "robot `{}`: the prepared iteration needs an offset DUJ wrist (its wrist decouples)",
                    model.name
                )));
            }
        };
        if robot.dof() != 6 {
            return Err(IkError::Unsupported(format!(
                "robot `{}` has {} joints; the prepared iteration handles 6",
                model.name,
                robot.dof()
            )));
        }
        let arm_s = &structure.arm;
        let kind = match (arm_s.solver, arm_s.lengths) {
            (ArmSolver::Articulated, ArmLengths::Articulated { l1, l2, l3 }) => Loop::Articulated {
                l1,
                l2,
                l3,
                c0: l3 * l3 - l2 * l2,
                inv_2l3: 0.5 / l3,
            },
            _ => Loop::Chain,
        };
        let parts = IterationParts {
            arm: ArmGeometry::from_model(model)?,
            kind,
            arm_joints: arm_s.joints,
            offsets: arm_s.offsets,
            revolute: arm_s
                .joints
                .map(|j| model.joints[j].kind == JointKind::Revolute),
            wrist_joints,
            l,
            tool_inv: model.tool.as_ref().map(|t| inverse_rigid(&fixed_matrix(t))),
            base_inv: model.base.as_ref().map(|b| inverse_rigid(&fixed_matrix(b))),
            reference_rotation: false,
        };
        let mut prepared = PreparedIteration {
            robot,
            parts: Cow::Owned(parts),
        };
        let reference_rotation = prepared.check_reference()?;
        if let Cow::Owned(parts) = &mut prepared.parts {
            parts.reference_rotation = reference_rotation;
        }
        Ok(prepared)
    }

    /// [`PreparedIteration::new`] through the robot's cache ([`Kinematics::ik_cache`]): the
    /// set-up runs on the robot's first call only (its failure, too, is kept and returned
    /// again); later calls copy the prepared data. Without a cache, [`PreparedIteration::new`].
    /// Same errors as [`PreparedIteration::new`].
    pub fn for_robot(robot: &'a dyn Kinematics) -> Result<Self, IkError> {
        match robot.ik_cache() {
            Some(cache) => Ok(Self::from_parts(robot, cache.iteration_parts(robot)?)),
            None => Self::new(robot),
        }
    }

    /// The owned data of this iteration (see [`IterationParts`]).
    pub(crate) fn to_parts(&self) -> IterationParts {
        self.parts.clone().into_owned()
    }

    /// The iteration [`PreparedIteration::new`] gives for `robot`, on the parts it computed
    /// for that same robot (borrowed: no set-up, no copy). The caller guarantees that `parts`
    /// came from `robot` (the cache is owned by the robot).
    pub(crate) fn from_parts(robot: &'a dyn Kinematics, parts: &'a IterationParts) -> Self {
        PreparedIteration {
            robot,
            parts: Cow::Borrowed(parts),
        }
    }

    /// The robot this iteration was prepared for.
    pub fn robot(&self) -> &'a dyn Kinematics {
        self.robot
    }

    /// Number of arm branches (runs per offset class).
    pub fn branch_count(&self) -> usize {
        self.parts.arm.branch_count()
    }

    /// Articulated only: the trig-free reference forearm (z axis and origin in frame 0) must
    /// match the robot's forearm chain at two configurations; returns whether the whole
    /// reference rotation matches too.
    fn check_reference(&self) -> Result<bool, IkError> {
        let Loop::Articulated { l1, l2, l3, .. } = self.parts.kind else {
            return Ok(false);
        };
        let mut rotation_matches = true;
        for x in [[0.31, -0.73, 0.52], [-1.9, 2.3, 0.87]] {
            let mut q = [0.0; 6];
            for k in 0..3 {
                q[self.parts.arm_joints[k]] = x[k] - self.parts.offsets[k];
            }
            let (s1, c1) = x[0].sin_cos();
            let (s2, c2) = x[1].sin_cos();
            let (sp, cp) = (x[1] + x[2]).sin_cos();
            let reach = l1 + l2 * c2 + l3 * cp;
            let z = Vector3::new(c1 * cp, s1 * cp, sp);
            let p = Vector3::new(c1 * reach, s1 * reach, l2 * s2 + l3 * sp);
            let mut t = self
                .robot
                .forearm_unchecked(&q)
                .ok_or_else(|| IkError::Unsupported("robot has no forearm chain".into()))?;
            if let Some(b) = &self.parts.base_inv {
                t = b * t;
            }
            let z_chain = Vector3::new(t[(0, 2)], t[(1, 2)], t[(2, 2)]);
            let err = (z_chain - z).norm() + (translation(&t) - p).norm();
            if err.is_nan() || err >= 1e-9 {
                return Err(IkError::Unsupported(format!(
                    "robot `{}`: forearm chain does not match the articulated reference geometry (error {err:.3e})",
                    self.robot.name()
                )));
            }
            let r = reference_rotation(c1, s1, cp, sp).transpose();
            rotation_matches &= (r - rotation(&t)).amax() < 1e-12;
        }
        Ok(rotation_matches)
    }

    fn target(&self, pose: &Matrix4<f64>) -> Target {
        let mut t_h = *pose;
        if let Some(tool_inv) = &self.parts.tool_inv {
            t_h *= tool_inv;
        }
        if self.parts.kind != Loop::Chain
            && let Some(base_inv) = &self.parts.base_inv
        {
            t_h = base_inv * t_h;
        }
        Target {
            p: [t_h[(0, 3)], t_h[(1, 3)], t_h[(2, 3)]],
            y: [t_h[(0, 1)], t_h[(1, 1)], t_h[(2, 1)]],
            r_h: rotation(&t_h),
            pose: *pose,
        }
    }

    /// Every (arm branch, offset class) run for `pose` (`T_base_last`, metres). Uses from
    /// `opts` the tolerance, iteration cap, stagnation and divergence settings; the Newton
    /// tail, the offset mode, warm starts and `accept_tolerance` do not apply (see the module
    /// docs). Errors: a bad pose ([`validate_pose`]) or bad options.
    pub fn iterate(&self, pose: &Matrix4<f64>, opts: &IterativeOptions) -> Result<RunSet, IkError> {
        validate_pose(pose)?;
        check_options(opts)?;
        let target = self.target(pose);
        let every = ((1u16 << (2 * self.branch_count())) - 1) as u8;
        Ok(self.iterate_masked(&target, every, opts))
    }

    /// Only the runs whose mask bit `(2 branch + class index)` is set (`class index` 0 for
    /// principal, 1 for reversed), in (branch, class) order.
    fn iterate_masked(&self, target: &Target, mask: u8, opts: &IterativeOptions) -> RunSet {
        let (list, len) = self.masked_list(mask);
        let mut set = RunSet {
            runs: [EMPTY_RUN; 2 * MAX_BRANCHES],
            len,
        };
        self.run_many(target, &list[..len], opts, &mut set.runs[..len]);
        set
    }

    /// The (branch, class) runs whose mask bit `(2 branch + class index)` is set, in (branch,
    /// class) order, and how many.
    fn masked_list(&self, mask: u8) -> ([(usize, OffsetClass); 2 * MAX_BRANCHES], usize) {
        let mut list = [(0usize, OffsetClass::Principal); 2 * MAX_BRANCHES];
        let mut len = 0;
        for branch in 0..self.branch_count() {
            for (ci, class) in OffsetClass::BOTH.into_iter().enumerate() {
                if mask & (1 << (2 * branch + ci)) != 0 {
                    list[len] = (branch, class);
                    len += 1;
                }
            }
        }
        (list, len)
    }

    /// One (branch, class) run for `pose`. Errors: a bad pose or options, or a branch index
    /// `>=` [`PreparedIteration::branch_count`] ([`IkError::Unsupported`]).
    pub fn run(
        &self,
        pose: &Matrix4<f64>,
        branch: usize,
        class: OffsetClass,
        opts: &IterativeOptions,
    ) -> Result<Run, IkError> {
        validate_pose(pose)?;
        check_options(opts)?;
        if branch >= self.branch_count() {
            return Err(IkError::Unsupported(format!(
                "arm has {} branches, branch {branch} requested",
                self.branch_count()
            )));
        }
        Ok(self.run_on(&self.target(pose), branch, class, opts))
    }

    fn run_on(
        &self,
        t: &Target,
        branch: usize,
        class: OffsetClass,
        opts: &IterativeOptions,
    ) -> Run {
        let mut out = [EMPTY_RUN];
        self.run_many(t, &[(branch, class)], opts, &mut out);
        out[0]
    }

    /// The leading fixed-point phase of every (arm branch, offset class) run for `pose`, for
    /// the free iteration ([`crate::ik::iterative::iterate`] in its bisector form): each run
    /// evaluated as a lane until it ends or goes on with a CPE below `switch` (where the
    /// free iteration's Newton tail takes over; `0` for none). `None` unless the loop is the
    /// articulated one (the other arms' loop is the free iteration's own). `pose` must be
    /// valid and `opts` checked.
    pub(crate) fn leading(
        &self,
        pose: &Matrix4<f64>,
        opts: &IterativeOptions,
        switch: f64,
    ) -> Option<[Option<Leading>; 2 * MAX_BRANCHES]> {
        let (list, n) = self.masked_list(u8::MAX);
        self.lead(pose, opts, switch, &list[..n], &[])
    }

    /// [`PreparedIteration::leading`] for one (branch, class) run from the forearm origin
    /// `start` (base frame, metres) instead of the zero-offset guess (the free iteration's
    /// restarts).
    pub(crate) fn leading_from(
        &self,
        pose: &Matrix4<f64>,
        opts: &IterativeOptions,
        switch: f64,
        (branch, class): (usize, OffsetClass),
        start: &Vector3<f64>,
    ) -> Option<Leading> {
        let mut w = [start.x, start.y, start.z];
        if let Some(b) = &self.parts.base_inv {
            w = std::array::from_fn(|r| {
                b[(r, 0)] * start.x + b[(r, 1)] * start.y + b[(r, 2)] * start.z + b[(r, 3)]
            });
        }
        self.lead(pose, opts, switch, &[(branch, class)], &[w])?[0].take()
    }

    /// The leading phase of `list`'s runs (from `starts`, loop frame, where given).
    fn lead(
        &self,
        pose: &Matrix4<f64>,
        opts: &IterativeOptions,
        switch: f64,
        list: &[(usize, OffsetClass)],
        starts: &[[f64; 3]],
    ) -> Option<[Option<Leading>; 2 * MAX_BRANCHES]> {
        let Loop::Articulated {
            l1, c0, inv_2l3, ..
        } = self.parts.kind
        else {
            return None;
        };
        let t = self.target(pose);
        let n = list.len().min(2 * MAX_BRANCHES);
        let mut history: [Vec<f64>; 2 * MAX_BRANCHES] = std::array::from_fn(|i| {
            if i < n {
                Vec::with_capacity(8)
            } else {
                Vec::new()
            }
        });
        let mut states =
            [RunState::new(&t, 0, OffsetClass::Principal, self.parts.l); 2 * MAX_BRANCHES];
        let g = lanes::Articulated { l1, c0, inv_2l3 };
        let lanes = lanes::Lanes {
            switch,
            starts,
            history: &mut history[..n],
        };
        lanes::run(
            &g,
            &t,
            self.parts.l,
            &list[..n],
            opts,
            lanes,
            &mut states[..n],
        );
        let mut out: [Option<Leading>; 2 * MAX_BRANCHES] = std::array::from_fn(|_| None);
        for ((o, st), cpe) in out.iter_mut().zip(&states[..n]).zip(history) {
            *o = Some(Leading {
                branch: st.run.branch,
                class: st.run.class,
                outcome: (!st.switched).then_some(st.run.outcome),
                growth: st.growth,
                slow: st.slow,
                q: (!cpe.is_empty()).then(|| self.arm_joints(&st.x).0),
                cpe,
            });
        }
        Some(out)
    }

    /// The runs of `list`, each to its end. The articulated loop evaluates them as lanes
    /// ([`lanes`]); the chain loop steps them in lockstep, one iteration of each active run
    /// per round. Either way every run does exactly its own operations (the same bits as
    /// alone), but the runs' independent dependency chains (square roots and divisions)
    /// overlap instead of waiting on each other.
    fn run_many(
        &self,
        t: &Target,
        list: &[(usize, OffsetClass)],
        opts: &IterativeOptions,
        out: &mut [Run],
    ) {
        let mut states =
            [RunState::new(t, 0, OffsetClass::Principal, self.parts.l); 2 * MAX_BRANCHES];
        let n = self.run_states(t, list, opts, &mut states);
        for (o, st) in out.iter_mut().zip(&states[..n]) {
            *o = self.end(t, *st);
        }
    }

    /// [`PreparedIteration::run_many`] without the converged runs' finish: the ended states
    /// of `list`'s runs in `states`; returns how many.
    fn run_states(
        &self,
        t: &Target,
        list: &[(usize, OffsetClass)],
        opts: &IterativeOptions,
        states: &mut [RunState; 2 * MAX_BRANCHES],
    ) -> usize {
        let n = list.len().min(states.len());
        match self.parts.kind {
            Loop::Articulated {
                l1, c0, inv_2l3, ..
            } => {
                let g = lanes::Articulated { l1, c0, inv_2l3 };
                let plain = lanes::Lanes {
                    switch: 0.0,
                    starts: &[],
                    history: &mut [],
                };
                lanes::run(
                    &g,
                    t,
                    self.parts.l,
                    &list[..n],
                    opts,
                    plain,
                    &mut states[..n],
                );
            }
            Loop::Chain => {
                for (st, &(branch, class)) in states.iter_mut().zip(&list[..n]) {
                    *st = RunState::new(t, branch, class, self.parts.l);
                }
                let mut active = n;
                while active > 0 {
                    active = 0;
                    for st in &mut states[..n] {
                        if st.active && self.chain_step(t, st, opts) {
                            active += 1;
                        }
                    }
                }
            }
        }
        n
    }

    /// One iteration of `st`'s run on the chain loop; `false` once the run has ended (its
    /// outcome set).
    #[inline(always)]
    fn chain_step(&self, t: &Target, st: &mut RunState, opts: &IterativeOptions) -> bool {
        if !st.begin(opts) {
            return false;
        }
        let iteration = st.run.iterations + 1;
        let z = match self.chain_forearm_z(&st.w, st.run.branch, &mut st.x) {
            Ok(z) => z,
            Err(e) => return st.fail(e.at(iteration)),
        };
        let v = [z[0] + t.y[0], z[1] + t.y[1], z[2] + t.y[2]];
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let k = st.sl / n;
        let next = [t.p[0] - k * v[0], t.p[1] - k * v[1], t.p[2] - k * v[2]];
        let d = [next[0] - st.w[0], next[1] - st.w[1], next[2] - st.w[2]];
        let cpe = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let going = st.advance(iteration, n, cpe, opts);
        if going {
            st.w = next;
        }
        going
    }

    /// The ended run of `st`: the arm and wrist twins where it converged.
    fn end(&self, t: &Target, st: RunState) -> Run {
        let mut run = st.run;
        if st.failed || run.outcome != RunOutcome::Converged {
            return run;
        }
        match self.finish(t, &st.x, run.class) {
            Some(joints) => run.joints = joints,
            None => {
                run.outcome = RunOutcome::Singular {
                    iteration: run.iterations,
                }
            }
        }
        run
    }

    /// The chain loop's ẑ_F for arm branch `branch` placing the forearm origin at `w` (base
    /// frame); writes the branch's three joint values into `x`.
    #[inline]
    fn chain_forearm_z(
        &self,
        w: &[f64; 3],
        branch: usize,
        x: &mut [f64; 6],
    ) -> Result<[f64; 3], Fail> {
        let p = Vector3::new(w[0], w[1], w[2]);
        let joints = self
            .parts
            .arm
            .solve_branch(&p, branch)
            .map_err(|e| match e {
                IkError::Singular(_) => Fail::Singular,
                _ => Fail::Unreachable,
            })?;
        *x = [joints[0], joints[1], joints[2], 0.0, 0.0, 0.0];
        let mut q = [0.0; 6];
        for k in 0..3 {
            q[self.parts.arm_joints[k]] = joints[k];
        }
        let t_f = self.robot.forearm_unchecked(&q).ok_or(Fail::Singular)?;
        Ok([t_f[(0, 2)], t_f[(1, 2)], t_f[(2, 2)]])
    }

    /// The robot's joint vector with the arm joints of the evaluated arm `x` (see
    /// [`RunState`]; the wrist joints zero), and, for the articulated reference geometry,
    /// `F_R_0` from the same `x`.
    #[inline(always)]
    fn arm_joints(&self, x: &[f64; 6]) -> ([f64; 6], Option<Matrix3<f64>>) {
        let mut q = [0.0; 6];
        match self.parts.kind {
            Loop::Articulated { l3, .. } => {
                let [c1, s1, k3, cp, sp, wz] = *x;
                // The inlinable atan2 (within 4.5e-16 rad of the library's): the eight runs'
                // finishing calls overlap instead of each going through libm.
                let t1 = atan2(s1, c1);
                let psi = atan2(sp, cp);
                let t2 = atan2(wz - l3 * sp, k3 - l3 * cp);
                let xs = [t1, t2, psi - t2];
                for k in 0..3 {
                    let v = xs[k] - self.parts.offsets[k];
                    q[self.parts.arm_joints[k]] = if self.parts.revolute[k] {
                        wrap_angle(v)
                    } else {
                        v
                    };
                }
                let r = self
                    .parts
                    .reference_rotation
                    .then(|| reference_rotation(c1, s1, cp, sp));
                (q, r)
            }
            Loop::Chain => {
                for k in 0..3 {
                    q[self.parts.arm_joints[k]] = x[k];
                }
                (q, None)
            }
        }
    }

    /// Arm joints of the converged run and the class's two wrist twins.
    fn finish(&self, t: &Target, x: &[f64; 6], class: OffsetClass) -> Option<[[f64; 6]; 2]> {
        let (q, f_r_0) = self.arm_joints(x);
        self.wrist_twins(t, q, f_r_0, class)
    }

    /// [`PreparedIteration::finish`] from the run's arm joints `q` and reference `F_R_0`
    /// ([`PreparedIteration::arm_joints`]).
    #[inline(always)]
    fn wrist_twins(
        &self,
        t: &Target,
        q: [f64; 6],
        f_r_0: Option<Matrix3<f64>>,
        class: OffsetClass,
    ) -> Option<[[f64; 6]; 2]> {
        let f_r_h = f_r_0.map(|r| r * t.r_h);
        let f_r_h = match f_r_h {
            Some(r) => r,
            None => {
                let t_f = self.robot.forearm_unchecked(&q)?;
                let f_r_last = rotation(&t_f).transpose() * rotation(&t.pose);
                match &self.parts.tool_inv {
                    Some(ti) => f_r_last * rotation(ti),
                    None => f_r_last,
                }
            }
        };
        let p = duj_principal(&f_r_h).ok()?;
        let twins = duj_class_from_principal(&p, class);
        let mut out = [q; 2];
        for (o, angles) in out.iter_mut().zip(&twins) {
            for (k, &j) in self.parts.wrist_joints.iter().enumerate() {
                o[j] = angles[k];
            }
        }
        Some(out)
    }
}

/// Where one run's leading fixed-point phase ([`PreparedIteration::leading`]) left it.
#[derive(Clone, Debug)]
pub(crate) struct Leading {
    pub(crate) branch: usize,
    pub(crate) class: OffsetClass,
    /// CPE after each successful evaluation, metres.
    pub(crate) cpe: Vec<f64>,
    /// How the run ended; `None` if it goes on (its CPE fell below the switch).
    pub(crate) outcome: Option<RunOutcome>,
    /// The stopping tests' counters (see [`IterativeOptions`]).
    pub(crate) growth: usize,
    pub(crate) slow: usize,
    /// The robot's joint vector at the last successful evaluation (the arm joints; the wrist
    /// joints zero), if there was one.
    pub(crate) q: Option<[f64; 6]>,
}

/// The state of one run of [`PreparedIteration`] between iterations.
#[derive(Clone, Copy, Debug)]
struct RunState {
    run: Run,
    /// `σ L`.
    sl: f64,
    /// The forearm origin being iterated.
    w: [f64; 3],
    /// The arm at the last evaluated forearm origin: articulated `(c1, s1, K3, cψ, sψ, W_z)`,
    /// or the chain's three joint values.
    x: [f64; 6],
    first: f64,
    prev: f64,
    growth: usize,
    slow: usize,
    /// Still iterating.
    active: bool,
    /// Stopped going on below the switch CPE of [`PreparedIteration::leading`] (no outcome).
    switched: bool,
    /// Ended by a failure (its outcome says which).
    failed: bool,
}

impl RunState {
    /// The articulated shoulder sign of the run's arm branch (`±|W_h|`).
    fn shoulder(&self) -> f64 {
        if self.run.branch >> 1 == 0 { 1.0 } else { -1.0 }
    }

    /// The articulated elbow sign of the run's arm branch (`ψ = β ± δ`).
    fn elbow(&self) -> f64 {
        if self.run.branch & 1 == 0 { 1.0 } else { -1.0 }
    }

    /// Whether the run may do another iteration; ends it at the iteration cap.
    #[inline(always)]
    fn begin(&mut self, opts: &IterativeOptions) -> bool {
        if self.run.iterations >= opts.max_iterations {
            self.active = false;
            return false;
        }
        true
    }

    /// Ends the run by a failure; `false`.
    #[inline(always)]
    fn fail(&mut self, outcome: RunOutcome) -> bool {
        self.run.outcome = outcome;
        self.active = false;
        self.failed = true;
        false
    }

    /// Records iteration `iteration`'s evaluation (`n = |ẑ_F + ŷ|` and CPE) and applies the stopping tests of [`IterativeOptions`]; `true` if the run goes on
    /// (the caller then moves its forearm origin to `next`).
    #[inline(always)]
    fn advance(&mut self, iteration: usize, n: f64, cpe: f64, opts: &IterativeOptions) -> bool {
        // Also catches NaN.
        if 0.5 * n < DUJ_SINGULAR_C5C6 || n.is_nan() {
            return self.fail(RunOutcome::Singular { iteration });
        }
        let run = &mut self.run;
        run.iterations = iteration;
        run.cpe = cpe;
        if cpe < opts.tolerance {
            run.outcome = RunOutcome::Converged;
            self.active = false;
            return false;
        }
        if iteration == 1 {
            self.first = cpe;
        } else {
            self.growth = if cpe > self.prev { self.growth + 1 } else { 0 };
            self.slow = if cpe > opts.stagnation_ratio * self.prev {
                self.slow + 1
            } else {
                0
            };
            if self.growth >= opts.divergence_window || cpe > 100.0 * self.first.max(opts.tolerance)
            {
                return self.fail(RunOutcome::Diverged);
            }
            if self.slow >= opts.stagnation_window {
                return self.fail(RunOutcome::Stagnated);
            }
        }
        self.prev = cpe;
        true
    }

    fn new(t: &Target, branch: usize, class: OffsetClass, l: f64) -> RunState {
        RunState {
            run: Run {
                branch,
                class,
                outcome: RunOutcome::IterationLimit,
                iterations: 0,
                cpe: f64::INFINITY,
                joints: [[0.0; 6]; 2],
            },
            sl: class.sign() * l,
            w: t.p,
            x: [0.0; 6],
            first: 0.0,
            prev: f64::INFINITY,
            growth: 0,
            slow: 0,
            active: true,
            switched: false,
            failed: false,
        }
    }
}

/// Why the arm evaluation stopped a run.
#[derive(Clone, Copy, Debug)]
enum Fail {
    Singular,
    Unreachable,
}

impl Fail {
    fn at(self, iteration: usize) -> RunOutcome {
        match self {
            Fail::Singular => RunOutcome::Singular { iteration },
            Fail::Unreachable => RunOutcome::Unreachable { iteration },
        }
    }
}

const EMPTY_RUN: Run = Run {
    branch: 0,
    class: OffsetClass::Principal,
    outcome: RunOutcome::IterationLimit,
    iterations: 0,
    cpe: f64::INFINITY,
    joints: [[0.0; 6]; 2],
};

fn check_options(opts: &IterativeOptions) -> Result<(), IkError> {
    let ok = opts.tolerance.is_finite()
        && opts.tolerance > 0.0
        && opts.max_iterations > 0
        && opts.stagnation_ratio.is_finite()
        && opts.stagnation_ratio > 0.0
        && opts.stagnation_window > 0
        && opts.divergence_window > 0;
    if ok {
        Ok(())
    } else {
        Err(IkError::Unsupported(format!(
            "invalid iterative options: tolerance {} m, max_iterations {}, stagnation_ratio {}, \
             stagnation_window {}, divergence_window {} (tolerances and ratios must be finite \
             and positive, counts at least 1)",
            opts.tolerance,
            opts.max_iterations,
            opts.stagnation_ratio,
            opts.stagnation_window,
            opts.divergence_window
        )))
    }
}

/// [`crate::ik::solver::solve_all`]'s certified path and [`crate::ik::solver::solve_nearest`]
/// for an offset DUJ robot, prepared once (see the module docs): the complete solver, the
/// prepared iteration, and default [`IterativeOptions`].
pub struct PreparedSolver<'a> {
    complete: CompleteSolver<'a>,
    iteration: PreparedIteration<'a>,
    opts: IterativeOptions,
    /// Some revolute joint's limits span a full turn or more: solutions get every
    /// representative inside them ([`limits::expand`]), so [`PreparedSolver::nearest`]
    /// takes the full path.
    widens: bool,
}

impl std::fmt::Debug for PreparedSolver<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PreparedSolver")
            .field("iteration", &self.iteration)
            .finish()
    }
}

/// What the fast-path certificate proved per arm branch: the (branch, class) runs that hold
/// every solution of the contracting branches (bit `2 branch + class index`), which branches
/// are settled (contracting or unreachable), their exact solution count, and whether every
/// branch is settled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Certified {
    mask: u8,
    known: [bool; 4],
    count: usize,
    all: bool,
}

impl Certified {
    /// What the branch statuses settle: the contracting branches' runs (mask bits), the
    /// branches known (contracting or unreachable), the solution count (4 per contracting
    /// branch), and whether every branch is settled.
    fn of(statuses: &[BranchStatus]) -> Certified {
        let mut cert = Certified {
            mask: 0,
            known: [false; 4],
            count: 0,
            all: true,
        };
        for (b, s) in statuses.iter().enumerate() {
            match s {
                BranchStatus::Contracting { .. } => {
                    cert.mask |= 0b11 << (2 * b);
                    cert.known[b] = true;
                    cert.count += 4;
                }
                BranchStatus::Unreachable => cert.known[b] = true,
                BranchStatus::Inconclusive => cert.all = false,
            }
        }
        cert
    }
}

impl<'a> PreparedSolver<'a> {
    /// Prepares `robot`. Errors: [`IkError::Unsupported`] as [`CompleteSolver::new`] and
    /// [`PreparedIteration::new`] (an offset DUJ wrist on an arm the complete solver covers).
    pub fn new(robot: &'a dyn Kinematics) -> Result<Self, IkError> {
        let widens = widens(robot);
        Ok(PreparedSolver {
            complete: CompleteSolver::new(robot)?,
            iteration: PreparedIteration::new(robot)?,
            opts: IterativeOptions::default(),
            widens,
        })
    }

    /// [`PreparedSolver::new`] through the robot's cache ([`Kinematics::ik_cache`]): the
    /// set-up (complete solver and iteration) runs on the robot's first call only — a failed
    /// one too: its error is kept and returned on every later call — and later calls copy the
    /// prepared data (about a kilobyte, no allocation). Without a cache (a robot type that
    /// does not provide one), [`PreparedSolver::new`]. This is what the driver
    /// ([`crate::ik::solver::solve_all`]) uses. Same errors as [`PreparedSolver::new`].
    pub fn for_robot(robot: &'a dyn Kinematics) -> Result<Self, IkError> {
        let Some(cache) = robot.ik_cache() else {
            return Self::new(robot);
        };
        let parts = cache.solver_parts(robot)?;
        Ok(PreparedSolver {
            complete: CompleteSolver::from_parts(robot, &parts.complete),
            iteration: PreparedIteration::from_parts(robot, &parts.iteration),
            opts: IterativeOptions::default(),
            widens: parts.widens,
        })
    }

    /// The prepared complete solver.
    pub fn complete(&self) -> &CompleteSolver<'a> {
        &self.complete
    }

    /// The prepared iteration.
    pub fn iteration(&self) -> &PreparedIteration<'a> {
        &self.iteration
    }

    /// The fast-path certificate per branch; `None` where nothing is settled (for arms other
    /// than the articulated one: where the whole certificate does not hold).
    fn certified(&self, pose: &ValidPose) -> Result<Option<Certified>, IkError> {
        let art;
        let owned;
        let statuses: &[BranchStatus] = match self.complete.articulated_certificate_valid(pose)? {
            Some(s) => {
                art = s;
                &art
            }
            None => {
                let c = self.complete.certificate_valid(pose)?;
                if !c.holds || c.solutions.is_none() || c.branches.len() > MAX_BRANCHES {
                    return Ok(None);
                }
                owned = c.branches;
                &owned
            }
        };
        let cert = Certified::of(statuses);
        Ok(cert.known.iter().any(|&k| k).then_some(cert))
    }

    /// Every real solution for `pose` (`T_base_last`, metres), FK-verified, deduplicated,
    /// sorted lexicographically, limits flagged and wide-limit representatives expanded as
    /// [`crate::ik::solver::solve_all`] does. Where the fast-path certificate settles every
    /// arm branch, the iteration's solutions ([`Method::Iterative`]) once they reach its
    /// count; where it settles some branches, those branches' solutions from the iteration and
    /// the others' from the complete solver restricted to them
    /// ([`CompleteSolver::solve_except`]); otherwise the complete solver's.
    ///
    /// Errors: a bad pose; [`IkError::Unreachable`] if there is no real solution (a proof
    /// when certified); [`IkError::Singular`] for a pose reached by a singular continuum.
    pub fn solve_all(&self, pose: &Matrix4<f64>) -> Result<Vec<Solution>, IkError> {
        self.solve_all_valid(&ValidPose::new(pose)?)
    }

    /// [`PreparedSolver::solve_all`] for a pose checked once at the boundary.
    fn solve_all_valid(&self, valid: &ValidPose) -> Result<Vec<Solution>, IkError> {
        let pose = &valid.matrix();
        let (found, _) = self.solve_modulo_turns_valid(valid)?;
        limits::expand(
            self.iteration.robot,
            pose,
            found,
            Representatives::default(),
        )
    }

    /// [`PreparedSolver::solve_all`] before the wide-limit representatives are expanded (one
    /// solution per solution modulo 2π), with its completeness statement: certified when the
    /// fast-path certificate settles every branch or the complete solver decided every box.
    pub fn solve_modulo_turns(
        &self,
        pose: &Matrix4<f64>,
    ) -> Result<(Vec<Solution>, Completeness), IkError> {
        self.solve_modulo_turns_valid(&ValidPose::new(pose)?)
    }

    /// [`PreparedSolver::solve_modulo_turns`] for a pose checked once at the boundary.
    pub(crate) fn solve_modulo_turns_valid(
        &self,
        valid: &ValidPose,
    ) -> Result<(Vec<Solution>, Completeness), IkError> {
        let robot = self.iteration.robot;
        let (mut found, distinct, completeness) = self.found(valid)?;
        if !distinct {
            found = solutions::dedupe(robot, found, DEDUPE_TOLERANCE);
        }
        solutions::sort_lexicographic(&mut found);
        Ok((found, completeness))
    }

    /// The FK-verified iteration solutions of the certified runs, if they are as many as
    /// the certificate says.
    fn fast_runs(&self, pose: &Matrix4<f64>, cert: &Certified) -> Option<Vec<Solution>> {
        let robot = self.iteration.robot;
        let target = self.iteration.target(pose);
        let set = self
            .iteration
            .iterate_masked(&target, cert.mask, &self.opts);
        let mut out = Vec::with_capacity(cert.count);
        for r in set.runs() {
            if r.outcome != RunOutcome::Converged {
                continue;
            }
            for q in &r.joints {
                let s = verify(robot, pose, q.to_vec(), r.iterations, Method::Iterative);
                if s.position_error <= self.opts.accept_tolerance
                    && s.orientation_error <= self.opts.accept_tolerance
                {
                    out.push(s);
                }
            }
        }
        // Distinct by the certificate (one configuration per contracting (branch, class),
        // two wrist twins each); a count short of it (a twin failing FK) means fall back.
        (out.len() == cert.count).then_some(out)
    }

    /// Every solution, not sorted, and whether the set is already distinct (the
    /// all-certified path: one configuration per contracting (branch, class) and wrist twin).
    fn found(&self, valid: &ValidPose) -> Result<(Vec<Solution>, bool, Completeness), IkError> {
        let pose = &valid.matrix();
        let cert = self.certified(valid)?;
        if let Some(cert) = cert
            && cert.all
            && let Some(fast) = self.fast_runs(pose, &cert)
        {
            if fast.is_empty() {
                return Err(IkError::Unreachable {
                    reason: "no real solution (fast-path certificate: every arm branch is out of reach of the ball |W − P| ≤ L)".into(),
                });
            }
            return Ok((fast, true, Completeness::certified()));
        }
        // Articulated, not every branch settled: the θ1 polynomial (certified, distinct,
        // sorted); the restricted subdivision only where it gives up.
        if matches!(self.iteration.parts.kind, Loop::Articulated { .. })
            && let Ok(all) = self.complete.solve_polynomial_valid(valid)?
        {
            let completeness = all.completeness();
            return Ok((all.into_result()?, true, completeness));
        }
        if let Some(cert) = cert
            && let Some(fast) = self.fast_runs(pose, &cert)
        {
            let mut rest = self.complete.solve_except_valid(valid, cert.known)?;
            rest.solutions.extend(fast);
            let completeness = rest.completeness();
            return Ok((rest.into_result()?, false, completeness));
        }
        let all = self.complete.solve_except_valid(valid, [false; 4])?;
        let completeness = all.completeness();
        Ok((all.into_result()?, false, completeness))
    }

    /// The nearest solution to `seed` where the fast-path certificate settles every branch
    /// and the robot has no limits spanning a turn: the certified runs give the complete set,
    /// the nearest raw joint vector is picked and only it is FK-verified. `None` where that
    /// does not apply (then [`PreparedSolver::solve_all`] decides). `seed` must have been
    /// checked ([`Kinematics::check_joints`]).
    pub(crate) fn nearest_certified(&self, valid: &ValidPose, seed: &[f64]) -> Option<Solution> {
        let cert = self.certified(valid).ok()??;
        self.nearest_of_runs(valid, seed, &cert)
    }

    /// [`PreparedSolver::nearest_certified`] on a certificate already computed for `valid`.
    fn nearest_of_runs(
        &self,
        valid: &ValidPose,
        seed: &[f64],
        cert: &Certified,
    ) -> Option<Solution> {
        self.nearest_pruned(valid, seed, cert, None)?
    }

    /// The FK-verified nearest (to `seed`, [`solutions::seed_distance`]) of the certified
    /// runs' solutions — every solution, when `cert` settles every branch and every run
    /// converges; `None` where that does not apply, `Some(None)` if the nearest fails its FK
    /// check. With `shortcut = Some(((branch, class), d))`, that run's nearer twin is returned
    /// instead if it is verified and within `d` of the seed ([`solutions::distance`]).
    ///
    /// Only the runs that can hold the nearest are finished (wrist solved): a run's arm joints
    /// alone give a lower bound on the distance of both its twins (the wrist terms left out of
    /// the sum of squares), so runs are finished in the order of that bound until it exceeds
    /// the best distance found; the others cannot be nearer. Ties go to the first run and
    /// twin in branch order, as without the pruning.
    fn nearest_pruned(
        &self,
        valid: &ValidPose,
        seed: &[f64],
        cert: &Certified,
        shortcut: Option<((usize, OffsetClass), f64)>,
    ) -> Option<Option<Solution>> {
        if self.widens || !cert.all || cert.count == 0 {
            return None;
        }
        let it = &self.iteration;
        let robot = it.robot;
        let pose = &valid.matrix();
        let t = it.target(pose);
        let (list, n) = it.masked_list(cert.mask);
        let mut states =
            [RunState::new(&t, 0, OffsetClass::Principal, it.parts.l); 2 * MAX_BRANCHES];
        let n = it.run_states(&t, &list[..n], &self.opts, &mut states);
        if 2 * n != cert.count
            || states[..n]
                .iter()
                .any(|st| st.failed || st.run.outcome != RunOutcome::Converged)
        {
            return None;
        }
        // (bound, run index, arm joints, F_R_0) per run.
        type Candidate = (f64, usize, [f64; 6], Option<Matrix3<f64>>);
        let mut order: [Candidate; 2 * MAX_BRANCHES] = [(0.0, 0, [0.0; 6], None); 2 * MAX_BRANCHES];
        for (i, st) in states[..n].iter().enumerate() {
            let (q, f_r_0) = it.arm_joints(&st.x);
            let mut arm_only = q;
            for &j in &it.parts.wrist_joints {
                arm_only[j] = seed[j];
            }
            order[i] = (
                solutions::seed_distance(robot, &arm_only, seed),
                i,
                q,
                f_r_0,
            );
        }
        // Best so far: (distance, run, twin, joints).
        let mut best: Option<(f64, usize, usize, [f64; 6])> = None;
        let consider =
            |best: &mut Option<(f64, usize, usize, [f64; 6])>, i: usize, twins: &[[f64; 6]; 2]| {
                for (k, q) in twins.iter().enumerate() {
                    let d = solutions::seed_distance(robot, q, seed);
                    if best.is_none_or(|b| (d, i, k) < (b.0, b.1, b.2)) {
                        *best = Some((d, i, k, *q));
                    }
                }
            };
        let mut done = [false; 2 * MAX_BRANCHES];
        if let Some(((branch, class), d)) = shortcut
            && let Some(i) = (0..n).find(|&i| list[i] == (branch, class))
        {
            let (_, _, q, f_r_0) = order[i];
            let twins = it.wrist_twins(&t, q, f_r_0, class)?;
            let [a, b] = &twins;
            let nearer = if solutions::seed_distance(robot, a, seed)
                <= solutions::seed_distance(robot, b, seed)
            {
                a
            } else {
                b
            };
            // The distance first: an FK check only for a twin that can answer (`verify` wraps
            // the joints, which leaves the distance as it is without wide limits).
            if solutions::distance(robot, nearer, seed) <= d
                && let Some(s) = self.accepted(pose, nearer, states[i].run.iterations)
                && solutions::distance(robot, &s.joints, seed) <= d
            {
                return Some(Some(s));
            }
            consider(&mut best, i, &twins);
            done[i] = true;
        }
        order[..n].sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        for &(bound, i, q, f_r_0) in &order[..n] {
            if best.is_some_and(|b| bound > b.0) {
                break;
            }
            if done[i] {
                continue;
            }
            let twins = it.wrist_twins(&t, q, f_r_0, list[i].1)?;
            consider(&mut best, i, &twins);
        }
        let (_, i, _, q) = best?;
        Some(self.accepted(pose, &q, states[i].run.iterations))
    }

    /// The driver's prepared nearest ([`crate::ik::solver::solve_nearest_with`] with default
    /// options) on one certificate: the certified seed branch's solution if it lies within
    /// `shortcut` of the seed ([`solutions::distance`]), else the nearest of the certified
    /// runs ([`PreparedSolver::nearest_certified`]); `None` where neither applies. `seed` must
    /// have been checked ([`Kinematics::check_joints`]).
    ///
    /// Which runs are done first only changes the cost, not the answer (a run gives the same
    /// bits alone or with the others): a seed whose own pose is near the target (a controller
    /// tracking a path) has its branch run alone first; any other seed (the zero seed of the
    /// command line) has every certified run done at once, its branch's among them.
    pub(crate) fn nearest_with_shortcut(
        &self,
        valid: &ValidPose,
        seed: &[f64],
        shortcut: f64,
    ) -> Option<Solution> {
        let cert = self.certified(valid).ok()??;
        if !self.tracking(valid, seed) {
            let own = self
                .seed_branch(seed)
                .filter(|&(b, _)| cert.mask & (0b11 << (2 * b)) != 0)
                .map(|bc| (bc, shortcut));
            if let Some(answer) = self.nearest_pruned(valid, seed, &cert, own) {
                return answer;
            }
        }
        if let Some(s) = self.seed_run(valid, seed, &cert)
            && solutions::distance(self.iteration.robot, &s.joints, seed) <= shortcut
        {
            return Some(s);
        }
        self.nearest_of_runs(valid, seed, &cert)
    }

    /// Whether `seed`'s own pose is within [`TRACKING_POSITION`] and [`TRACKING_ROTATION`]
    /// of the target: then a solution within the driver's shortcut distance on the seed's
    /// branch is likely (only a cost heuristic).
    fn tracking(&self, valid: &ValidPose, seed: &[f64]) -> bool {
        let t = self.iteration.robot.fk_unchecked(seed);
        let target = valid.matrix();
        (translation(&t) - translation(&target)).norm() <= TRACKING_POSITION
            && (rotation(&t) - rotation(&target)).amax() <= TRACKING_ROTATION
    }

    /// The FK-verified solution `q` of a run, if it passes the acceptance tolerance.
    fn accepted(&self, pose: &Matrix4<f64>, q: &[f64; 6], iterations: usize) -> Option<Solution> {
        let s = verify(
            self.iteration.robot,
            pose,
            q.to_vec(),
            iterations,
            Method::Iterative,
        );
        (s.position_error <= self.opts.accept_tolerance
            && s.orientation_error <= self.opts.accept_tolerance)
            .then_some(s)
    }

    /// Branch following for a controller: the solution on the seed's own branch (articulated
    /// arm branch from the seed's shoulder sign `L1 + L2 c2 + L3 cψ` and elbow sign `sin θ3`
    /// in reference variables, offset class from the sign of `c5 c6`, and the nearer of the
    /// class's two wrist twins), returned when the fast-path certificate proves that branch
    /// contracting — then that (branch, class) holds exactly one arm configuration, found by
    /// one run of the iteration, and no other branch is computed. This is *not* necessarily
    /// the nearest of all solutions ([`PreparedSolver::nearest`] is).
    ///
    /// `Ok(None)` when it does not apply: an arm other than the articulated one, a seed with
    /// its forearm origin on the first axis, a branch not certified, or a run that failed (use
    /// [`PreparedSolver::nearest`] then). Errors: a bad pose or seed.
    pub fn on_seed_branch(
        &self,
        pose: &Matrix4<f64>,
        seed: &[f64],
    ) -> Result<Option<Solution>, IkError> {
        let valid = ValidPose::new(pose)?;
        self.iteration.robot.check_joints(seed)?;
        if self.seed_branch(seed).is_none() {
            return Ok(None);
        }
        let Some(statuses) = self.complete.articulated_certificate_valid(&valid)? else {
            return Ok(None);
        };
        Ok(self.seed_run(&valid, seed, &Certified::of(&statuses)))
    }

    /// The articulated (arm branch, offset class) of `seed` (see
    /// [`PreparedSolver::on_seed_branch`]); `None` for another arm or a seed whose forearm
    /// origin is on the first axis.
    fn seed_branch(&self, seed: &[f64]) -> Option<(usize, OffsetClass)> {
        let Loop::Articulated { l1, l2, l3, .. } = self.iteration.parts.kind else {
            return None;
        };
        let it = &self.iteration;
        let x: [f64; 3] =
            std::array::from_fn(|k| seed[it.parts.arm_joints[k]] + it.parts.offsets[k]);
        let reach = l1 + l2 * x[1].cos() + l3 * (x[1] + x[2]).cos();
        let s3 = x[2].sin();
        let (t5, t6) = (
            seed[it.parts.wrist_joints[1]],
            seed[it.parts.wrist_joints[2]],
        );
        let c5c6 = t5.cos() * t6.cos();
        if reach == 0.0 || !(reach.is_finite() && s3.is_finite() && c5c6.is_finite()) {
            return None;
        }
        // On an elbow or offset-class boundary (sin θ3 = 0, c5 c6 = 0) the seed is in the
        // closure of both branches; take the `+` one, as the closed forms do there.
        let branch = 2 * usize::from(reach < 0.0) + usize::from(s3 < 0.0);
        let class = if c5c6 >= 0.0 {
            OffsetClass::Principal
        } else {
            OffsetClass::Reversed
        };
        Some((branch, class))
    }

    /// [`PreparedSolver::on_seed_branch`] on a certificate already computed for `valid`: the
    /// seed's branch must be contracting in `cert` (its mask bits set).
    fn seed_run(&self, valid: &ValidPose, seed: &[f64], cert: &Certified) -> Option<Solution> {
        let (branch, class) = self.seed_branch(seed)?;
        if cert.mask & (0b11 << (2 * branch)) == 0 {
            return None;
        }
        let pose = &valid.matrix();
        let it = &self.iteration;
        let run = it.run_on(&it.target(pose), branch, class, &self.opts);
        self.seed_twin(pose, &run, seed)
    }

    /// The FK-verified nearer (to `seed`) of a converged run's two wrist twins.
    fn seed_twin(&self, pose: &Matrix4<f64>, run: &Run, seed: &[f64]) -> Option<Solution> {
        if run.outcome != RunOutcome::Converged {
            return None;
        }
        let robot = self.iteration.robot;
        let [a, b] = &run.joints;
        let q = if solutions::seed_distance(robot, a, seed)
            <= solutions::seed_distance(robot, b, seed)
        {
            a
        } else {
            b
        };
        self.accepted(pose, q, run.iterations)
    }

    /// The solution nearest to `seed` ([`solutions::seed_distance`]), as
    /// [`crate::ik::solver::solve_nearest`] defines it but provably the nearest of *every*
    /// solution: where the fast-path certificate holds, the certified runs give the complete
    /// set, the nearest is picked from their raw joint vectors and only it is FK-verified (no
    /// complete solve); otherwise the nearest of [`PreparedSolver::solve_all`]. If there is
    /// no solution, the numeric solver is tried from the seed (as the driver does).
    ///
    /// Errors: a bad pose; a seed of the wrong length or with non-finite values
    /// ([`IkError::Joints`]); [`IkError::Unreachable`] if nothing was found.
    pub fn nearest(&self, pose: &Matrix4<f64>, seed: &[f64]) -> Result<Solution, IkError> {
        let robot = self.iteration.robot;
        let valid = ValidPose::new(pose)?;
        robot.check_joints(seed)?;
        if let Some(s) = self.nearest_certified(&valid, seed) {
            return Ok(s);
        }
        match self.solve_all_valid(&valid) {
            Ok(all) => solutions::nearest(robot, &all, seed)
                .cloned()
                .ok_or_else(|| IkError::Unreachable {
                    reason: "no solution".into(),
                }),
            Err(err @ (IkError::Unreachable { .. } | IkError::Singular(_))) => {
                let numeric = crate::ik::numeric::NumericOptions::unconstrained();
                match crate::ik::numeric::solve_valid(robot, &valid, seed, &numeric) {
                    Ok(s)
                        if s.position_error <= self.opts.accept_tolerance
                            && s.orientation_error <= self.opts.accept_tolerance =>
                    {
                        Ok(s)
                    }
                    _ => Err(err),
                }
            }
            Err(e) => Err(e),
        }
    }
}

/// A seed whose forward kinematics lies within this distance (metres) of the target, and
/// within [`TRACKING_ROTATION`] in orientation, is taken to be tracking the target
/// ([`PreparedSolver::nearest_with_shortcut`]: its branch is run first). A joint-space
/// shortcut of 0.1 moves the hand of a 2 m arm by at most about 0.2 m.
const TRACKING_POSITION: f64 = 0.5;

/// The orientation part of the tracking test: the largest rotation-matrix entry difference.
const TRACKING_ROTATION: f64 = 0.5;

/// Some revolute joint's limits span a full turn or more.
fn widens(robot: &dyn Kinematics) -> bool {
    robot.model().joints.iter().any(|j| {
        j.kind == JointKind::Revolute
            && j.limits
                .is_some_and(|l| l.max - l.min >= std::f64::consts::TAU)
    })
}

/// A [`PreparedSolver`] without its robot reference: the complete solver's and the
/// iteration's owned data (the iteration's may be an error while the complete solver's is
/// not, so the two are cached apart).
#[derive(Clone, Debug)]
pub(crate) struct SolverParts {
    complete: CompleteParts,
    iteration: IterationParts,
    widens: bool,
}

/// The IK set-up of one robot, computed from its model on first use and kept: the prepared
/// complete solver ([`CompleteSolver::new`]), the prepared iteration
/// ([`PreparedIteration::new`]), the `[ik]` arm and wrist geometry the free iterative method
/// reads ([`ArmGeometry::from_robot`], [`WristGeometry::from_robot`]) and the driver's
/// strategy ([`crate::ik::solver::strategy`]). Each entry is built once, by the first call
/// that needs it, and a failed set-up is kept as its error (returned again, never
/// recomputed). The entries hold owned data only (no robot reference), so the cache is
/// `Send + Sync` and can live in a `static`.
///
/// A robot provides one through [`Kinematics::ik_cache`]: the derive's robots a `static` per
/// type (every value of a generated type has the same model), [`crate::DhRobot`] a field (its
/// model cannot change after loading). A cache must belong to one robot model alone: the
/// entries are used for whichever robot hands the cache out, without comparing models.
/// Cloning copies the entries built so far (valid for a clone of the same robot).
#[derive(Clone, Default)]
pub struct IkCache {
    complete: OnceLock<Result<CompleteParts, IkError>>,
    iteration: OnceLock<Result<IterationParts, IkError>>,
    solver: OnceLock<Result<SolverParts, IkError>>,
    geometry: OnceLock<Result<(ArmGeometry, WristGeometry), IkError>>,
    strategy: OnceLock<Result<Strategy, IkError>>,
}

impl std::fmt::Debug for IkCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let state = |built: bool| if built { "built" } else { "empty" };
        f.debug_struct("IkCache")
            .field("complete", &state(self.complete.get().is_some()))
            .field("iteration", &state(self.iteration.get().is_some()))
            .field("solver", &state(self.solver.get().is_some()))
            .field("geometry", &state(self.geometry.get().is_some()))
            .field("strategy", &self.strategy.get())
            .finish()
    }
}

/// The entry of `cell`, built by `build` on first use; a failed build is kept as its error.
fn cached<T>(
    cell: &OnceLock<Result<T, IkError>>,
    build: impl FnOnce() -> Result<T, IkError>,
) -> Result<&T, IkError> {
    cell.get_or_init(build).as_ref().map_err(Clone::clone)
}

impl IkCache {
    /// An empty cache (for a `static`: `static CACHE: IkCache = IkCache::new();`).
    pub const fn new() -> Self {
        IkCache {
            complete: OnceLock::new(),
            iteration: OnceLock::new(),
            solver: OnceLock::new(),
            geometry: OnceLock::new(),
            strategy: OnceLock::new(),
        }
    }

    /// [`CompleteSolver::new`]'s data for `robot` (the robot owning this cache).
    pub(crate) fn complete_parts(&self, robot: &dyn Kinematics) -> Result<&CompleteParts, IkError> {
        cached(&self.complete, || {
            CompleteSolver::new(robot).map(|c| c.to_parts())
        })
    }

    /// [`PreparedIteration::new`]'s data for `robot` (the robot owning this cache).
    pub(crate) fn iteration_parts(
        &self,
        robot: &dyn Kinematics,
    ) -> Result<&IterationParts, IkError> {
        cached(&self.iteration, || {
            PreparedIteration::new(robot).map(|p| p.to_parts())
        })
    }

    /// [`PreparedSolver::new`]'s data for `robot`: the complete solver's error first, as
    /// [`PreparedSolver::new`] reports it.
    pub(crate) fn solver_parts(&self, robot: &dyn Kinematics) -> Result<&SolverParts, IkError> {
        cached(&self.solver, || {
            Ok(SolverParts {
                complete: self.complete_parts(robot)?.clone(),
                iteration: self.iteration_parts(robot)?.clone(),
                widens: widens(robot),
            })
        })
    }

    /// The arm and wrist of `robot`'s `[ik]` section ([`ArmGeometry::from_robot`] then
    /// [`WristGeometry::from_robot`], the first error reported).
    pub(crate) fn geometry(
        &self,
        robot: &dyn Kinematics,
    ) -> Result<&(ArmGeometry, WristGeometry), IkError> {
        cached(&self.geometry, || {
            Ok((
                ArmGeometry::from_robot(robot)?,
                WristGeometry::from_robot(robot)?,
            ))
        })
    }

    /// The driver's strategy for `robot` ([`crate::ik::solver::strategy`]).
    pub(crate) fn strategy(&self, robot: &dyn Kinematics) -> Result<Strategy, IkError> {
        cached(&self.strategy, || {
            crate::ik::solver::strategy_uncached(robot)
        })
        .copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::robot;

    #[test]
    fn articulated_reference_rotation_is_the_chains() {
        let r = robot("articulated-duj");
        let p = PreparedIteration::new(&r).unwrap();
        assert!(matches!(p.parts.kind, Loop::Articulated { .. }));
        assert!(
            p.parts.reference_rotation,
            "ERRATA's forearm rotation should match the chain"
        );
        let c = robot("cylindrical1-duj");
        let p = PreparedIteration::new(&c).unwrap();
        assert_eq!(p.parts.kind, Loop::Chain);
    }
}
