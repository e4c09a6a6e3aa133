//! Solving a robot's [`GeometricPlan`]: a pose in, every real solution out, each verified by
//! the robot's own forward kinematics.
//!
//! The plan (family, kinematic form, joint map) is prepared once per robot: at compile time
//! by `#[derive(Robot)]`, at load time by [`crate::DhRobot`] ([`PreparedPlan`]). A call does
//! no classification of the chain and no allocation. The pose is checked once
//! ([`ValidPose`]); the family's solver is selected by type ([`solve_joints_for`], which
//! generated code calls with the plan as a `const`, so the solver inlines with the robot's
//! constants) or, for a plan known only at run time, by the plan's family ([`solve_joints`]).
//! The target is handed to the family's solver ([`crate::ik::geometric`]), for a reversed
//! family as `T⁻¹`; each candidate's motion variables are mapped back to joint values
//! (`q = C⁻¹ u`, joint couplings included) and checked once through the robot's FK as it
//! arrives (the solver's own check along its tree is skipped on this path, not repeated),
//! kept only if it closes to [`ACCEPT_TOLERANCE`] (metres and radians).
//!
//! Frames: the pose is `T_base_last` of the robot (base and tool transforms included), metres.

use nalgebra::Matrix4;

use crate::ik::geometric::{
    self, Continuum as SetContinuum, FamilySolver, KinematicForm, Sink, SphericalGeneral,
    SphericalTwoIntersecting, SphericalTwoParallel, ThreeParallelTwoIntersecting,
};
use crate::ik::types::{Continuum, ContinuumKind, IkError, Method, Solution, ValidPose, verify};
use crate::robot::Kinematics;
use crate::schema::classify::Family;
use crate::schema::plan::GeometricPlan;

/// A candidate is a solution when its FK matches the target to this, metres and radians.
pub const ACCEPT_TOLERANCE: f64 = 1e-10;

/// Most Newton steps given to a candidate that misses [`ACCEPT_TOLERANCE`] (a table whose
/// axes meet or run parallel only to within the classification's tolerance, or a tangent
/// candidate next to a singular configuration, where the damped steps converge only
/// linearly, after wandering for a dozen steps).
pub const POLISH_STEPS: usize = 30;

/// Joint vectors the plan's solver found for `pose`, each verified by `fk` (row-major 3×4
/// `[R | p]`, as the generated `fk_array`), plus the continua met: [`solve_joints_for`] with
/// the family read from the plan at run time. `pose` is validated here ([`ValidPose::new`]).
pub fn solve_joints(
    plan: &GeometricPlan,
    pose: &Matrix4<f64>,
    fk: impl Fn(&[f64; 6], &[[f64; 2]; 6]) -> [f64; 12],
    jacobian: impl Fn(&[f64; 6]) -> [f64; 36],
) -> Result<JointSolutions, IkError> {
    let pose = ValidPose::new(pose)?;
    solve_valid(plan, &pose, fk, jacobian)
}

/// [`solve_joints`] for an already validated pose.
fn solve_valid(
    plan: &GeometricPlan,
    pose: &ValidPose,
    fk: impl Fn(&[f64; 6], &[[f64; 2]; 6]) -> [f64; 12],
    jacobian: impl Fn(&[f64; 6]) -> [f64; 36],
) -> Result<JointSolutions, IkError> {
    match plan.family {
        Family::SphericalTwoParallel { .. } => {
            solve_joints_for::<SphericalTwoParallel>(plan, pose, fk, jacobian)
        }
        Family::SphericalTwoIntersecting { .. } => {
            solve_joints_for::<SphericalTwoIntersecting>(plan, pose, fk, jacobian)
        }
        Family::SphericalGeneral { .. } => {
            solve_joints_for::<SphericalGeneral>(plan, pose, fk, jacobian)
        }
        Family::ThreeParallelTwoIntersecting { .. } => {
            solve_joints_for::<ThreeParallelTwoIntersecting>(plan, pose, fk, jacobian)
        }
        Family::General | Family::NotSixRevolute | Family::Coupled => Ok(JointSolutions::empty(
            plan.family.is_reversed(),
            geometric::Continua::default(),
        )),
    }
}

/// Joint vectors the family `F`'s solver finds for `pose` through `plan` (whose family must be
/// `F`'s), each verified by `fk`, plus the continua met. No allocation, no classification.
///
/// `fk` returns the robot's `T_base_last` as row-major 3×4 `[R | p]` (as the generated
/// `fk_array`); it receives the joint vector and, consistent with it, `[cos, sin]` of each
/// motion variable in chain order (the solver computed them: the generated
/// `fk_motion_trig_array` uses them and makes no trigonometric call). This is the one
/// forward-kinematics check of each answer (the solver's own check along its tree is skipped
/// here): a candidate that misses [`ACCEPT_TOLERANCE`] (position distance, largest rotation
/// entry) gets up to [`POLISH_STEPS`] Newton steps with `jacobian` (6×6 column-major, rows
/// `[v; ω]`, as the generated `jacobian_array`); one that still misses is counted in
/// [`JointSolutions::rejected`], never returned. Errors: [`IkError::NotARotation`] when the
/// rotation misses orthonormality by more than [`geometric::ROTATION_TOL`] per entry (the
/// closed forms' tighter bound), [`IkError::Unsupported`] if the plan's form lacks `F`'s
/// structure.
#[inline(always)]
pub fn solve_joints_for<F: FamilySolver>(
    plan: &GeometricPlan,
    pose: &ValidPose,
    fk: impl Fn(&[f64; 6], &[[f64; 2]; 6]) -> [f64; 12],
    jacobian: impl Fn(&[f64; 6]) -> [f64; 36],
) -> Result<JointSolutions, IkError> {
    let reversed = plan.family.is_reversed();
    // A `ValidPose` is finite, so the measure is not NaN.
    if pose.orthogonality_max() > geometric::ROTATION_TOL {
        return Err(pose.not_a_rotation());
    }
    F::check(&plan.form)
        .map_err(|e| IkError::Unsupported(format!("closed form {}: {e}", F::NAME)))?;
    let mut r = *pose.rotation_rows();
    let mut p = *pose.translation_array();
    if reversed {
        // T⁻¹ = [Rᵀ, −Rᵀ p].
        let rt = [
            [r[0][0], r[1][0], r[2][0]],
            [r[0][1], r[1][1], r[2][1]],
            [r[0][2], r[1][2], r[2][2]],
        ];
        p = [
            -(rt[0][0] * p[0] + rt[0][1] * p[1] + rt[0][2] * p[2]),
            -(rt[1][0] * p[0] + rt[1][1] * p[1] + rt[1][2] * p[2]),
            -(rt[2][0] * p[0] + rt[2][1] * p[1] + rt[2][2] * p[2]),
        ];
        r = rt;
    }
    let r06 = geometric::r06_of(&plan.form, &r);
    let mut out = JointSolutions::empty(reversed, geometric::Continua::default());
    // The sink is a few pointers and flags, so it lives in registers once `fill` is inlined
    // and the plan pointer stays a known constant (the solutions, indexed at run time, stay
    // in memory: held in the sink, they would take the plan pointer there with them).
    let mut sink = Verifier {
        plan,
        target: pose,
        fk: &fk,
        jacobian: &jacobian,
        reversed,
        out: &mut out,
        double_root: false,
    };
    F::fill(&plan.form, &r06, &p, &mut sink);
    Ok(out)
}

/// The plan driver's [`Sink`]: maps each candidate to joint values, checks it with the
/// robot's FK (polishing a near miss) and keeps it if it closes and is new.
struct Verifier<'a, Fk, Jac> {
    plan: &'a GeometricPlan,
    target: &'a ValidPose,
    fk: &'a Fk,
    jacobian: &'a Jac,
    /// Whether the plan's family is reversed (the motion order is backwards).
    reversed: bool,
    out: &'a mut JointSolutions,
    double_root: bool,
}

impl<Fk, Jac> Sink for Verifier<'_, Fk, Jac>
where
    Fk: Fn(&[f64; 6], &[[f64; 2]; 6]) -> [f64; 12],
    Jac: Fn(&[f64; 6]) -> [f64; 36],
{
    #[inline(always)]
    fn verifies(&self) -> bool {
        false
    }

    #[inline(always)]
    fn push(&mut self, u: [f64; 6], trig: [geometric::subproblem::Angle; 6]) {
        let plan = self.plan;
        let q = plan.joints(&u);
        // Spelled out: `map` goes through an out-of-line `try_map` and a copy per candidate.
        let [t0, t1, t2, t3, t4, t5] = trig;
        let mut cs = [
            [t0.cos, t0.sin],
            [t1.cos, t1.sin],
            [t2.cos, t2.sin],
            [t3.cos, t3.sin],
            [t4.cos, t4.sin],
            [t5.cos, t5.sin],
        ];
        if self.reversed {
            cs.reverse();
        }
        let t = (self.fk)(&q, &cs);
        let q = if closes(&t, self.target) {
            q
        } else if let Some(q) = polish(plan, q, t, self.target, self.fk, self.jacobian) {
            q
        } else {
            self.out.rejected += 1;
            return;
        };
        let out = &mut *self.out;
        // `out.q[..out.len]`, not `as_slice`: nothing here may take the sink's address, or the
        // plan (a `const` in generated code) is read through memory instead of folded.
        if out.len < geometric::CAPACITY && !out.q[..out.len].iter().any(|o| same(o, &q)) {
            out.q[out.len] = q;
            out.len += 1;
        }
    }

    #[inline(always)]
    fn flag(&mut self, kind: SetContinuum, joints: u8) {
        self.out.set_continua.insert(kind, joints);
    }

    #[inline(always)]
    fn flag_double_root(&mut self) {
        self.double_root = true;
    }
}

/// Up to [`POLISH_STEPS`] Newton steps from `q` (whose FK is `t`); the polished vector if it
/// then closes. Out of line: only a table structured to within the classification's
/// tolerance, or a tangent candidate, gets here.
#[cold]
#[inline(never)]
fn polish(
    plan: &GeometricPlan,
    mut q: [f64; 6],
    mut t: [f64; 12],
    target: &ValidPose,
    fk: &impl Fn(&[f64; 6], &[[f64; 2]; 6]) -> [f64; 12],
    jacobian: &impl Fn(&[f64; 6]) -> [f64; 36],
) -> Option<[f64; 6]> {
    for _ in 0..POLISH_STEPS {
        let jac = jacobian(&q);
        if !newton_step(&mut q, &t, target, &jac) {
            return None;
        }
        let cs = plan.motions(&q).map(|x| {
            let (s, c) = x.sin_cos();
            [c, s]
        });
        t = fk(&q, &cs);
        if closes(&t, target) {
            return Some(q);
        }
        // Near a singular configuration the steps wander before they converge (the error
        // rising tenfold and falling again for a dozen steps): only a non-finite pose stops
        // the polish early.
        if !t.iter().all(|v| v.is_finite()) {
            return None;
        }
    }
    None
}

/// Whether `a` and `b` are one solution: every joint within
/// [`geometric::set::DUPLICATE_TOL`] modulo 2π (the solvers' duplicate test; cheap, as it runs
/// for every pair of answers).
#[inline(always)]
fn same(a: &[f64; 6], b: &[f64; 6]) -> bool {
    use core::f64::consts::TAU;
    const TOL: f64 = geometric::set::DUPLICATE_TOL;
    a.iter().zip(b).all(|(x, y)| {
        let d = (x - y).abs();
        if d < TOL {
            return true;
        }
        if d <= TAU - TOL {
            // The usual answer, decided without a remainder.
            return false;
        }
        // Nearest multiple of 2π by truncation (`d ≥ 0`; `round` is a library call on the
        // default x86-64 target).
        let k = (d * (1.0 / TAU) + 0.5) as i64 as f64;
        (d - TAU * k).abs() < TOL
    })
}

/// One Newton step on the pose error `[p_target − p; ω]` (ω the small rotation taking `R` to
/// `R_target`, base frame). `false` if the Jacobian is singular.
fn newton_step(q: &mut [f64; 6], t: &[f64; 12], target: &ValidPose, jac: &[f64; 36]) -> bool {
    let (tr, tp) = (target.rotation_rows(), target.translation_array());
    // E = R_target Rᵀ ≈ I + [ω]×.
    let e = |i: usize, j: usize| -> f64 { (0..3).map(|k| tr[i][k] * t[4 * j + k]).sum() };
    let rhs = [
        tp[0] - t[3],
        tp[1] - t[7],
        tp[2] - t[11],
        0.5 * (e(2, 1) - e(1, 2)),
        0.5 * (e(0, 2) - e(2, 0)),
        0.5 * (e(1, 0) - e(0, 1)),
    ];
    // Dense 6×6 solve by Gaussian elimination with partial pivoting.
    let mut a = [[0.0; 7]; 6];
    for (r, row) in a.iter_mut().enumerate() {
        for c in 0..6 {
            row[c] = jac[c * 6 + r];
        }
        row[6] = rhs[r];
    }
    for col in 0..6 {
        let pivot = (col..6)
            .max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))
            .unwrap_or(col);
        if a[pivot][col].abs() < 1e-12 {
            // A singular Jacobian (a tangent candidate at a stretched or folded arm, e.g.
            // next to a UR's home pose): a damped least-squares step instead, which still
            // converges where solutions merge; giving up here answered "unreachable" for
            // poses 1e-9 from the home pose.
            return damped_step(q, &rhs, jac);
        }
        a.swap(col, pivot);
        let pivot_row = a[col];
        for row in a.iter_mut().skip(col + 1) {
            let f = row[col] / pivot_row[col];
            for (x, p) in row.iter_mut().zip(pivot_row).skip(col) {
                *x -= f * p;
            }
        }
    }
    let dq = back_substitute(&a);
    for (x, d) in q.iter_mut().zip(dq) {
        *x += d;
    }
    true
}

/// The solution of the upper-triangular system left in `a` (six columns and the right-hand
/// side) by the eliminations of [`newton_step`] and [`damped_step`].
fn back_substitute(a: &[[f64; 7]; 6]) -> [f64; 6] {
    let mut dq = [0.0; 6];
    for r in (0..6).rev() {
        let tail: f64 = (r + 1..6).map(|c| a[r][c] * dq[c]).sum();
        dq[r] = (a[r][6] - tail) / a[r][r];
    }
    dq
}

/// One damped least-squares step `(JᵀJ + μ I) dq = Jᵀ rhs` (`μ` = 1e-12 of `JᵀJ`'s largest
/// diagonal entry: far below any regular direction's curvature, enough to make the system
/// positive definite), for [`newton_step`] at a singular Jacobian. `false` if even that
/// system is singular (a zero or non-finite Jacobian).
#[cold]
#[inline(never)]
fn damped_step(q: &mut [f64; 6], rhs: &[f64; 6], jac: &[f64; 36]) -> bool {
    // jac is column-major: J[r][c] = jac[c * 6 + r].
    let j = |r: usize, c: usize| jac[c * 6 + r];
    let mut a = [[0.0; 7]; 6];
    for (i, row) in a.iter_mut().enumerate() {
        for (k, x) in row.iter_mut().take(6).enumerate() {
            *x = (0..6).map(|r| j(r, i) * j(r, k)).sum();
        }
        row[6] = (0..6).map(|r| j(r, i) * rhs[r]).sum();
    }
    let scale = (0..6).map(|i| a[i][i]).fold(0.0, f64::max);
    if !(scale.is_finite() && scale > 0.0) {
        return false;
    }
    for (i, row) in a.iter_mut().enumerate() {
        row[i] += 1e-12 * scale;
    }
    // Symmetric positive definite: elimination without pivoting is stable.
    for col in 0..6 {
        let pivot_row = a[col];
        if pivot_row[col].is_nan() || pivot_row[col] <= 0.0 {
            return false;
        }
        for row in a.iter_mut().skip(col + 1) {
            let f = row[col] / pivot_row[col];
            for (x, p) in row.iter_mut().zip(pivot_row).skip(col) {
                *x -= f * p;
            }
        }
    }
    let dq = back_substitute(&a);
    if !dq.iter().all(|d| d.is_finite()) {
        return false;
    }
    for (x, d) in q.iter_mut().zip(dq) {
        *x += d;
    }
    true
}

/// Whether the row-major `[R | p]` matches `target` to [`ACCEPT_TOLERANCE`]: position by
/// distance, rotation by the largest entry of `R − R_target` (≥ half the rotation angle's
/// sine, so a tight bound on the angle for small errors).
#[inline(always)]
fn closes(t: &[f64; 12], target: &ValidPose) -> bool {
    closes_within(t, target, ACCEPT_TOLERANCE)
}

#[inline(always)]
fn closes_within(t: &[f64; 12], target: &ValidPose, tol: f64) -> bool {
    let (tr, tp) = (target.rotation_rows(), target.translation_array());
    let mut dp = 0.0;
    let mut ok = true;
    for i in 0..3 {
        let e = t[4 * i + 3] - tp[i];
        dp += e * e;
        for j in 0..3 {
            ok &= (t[4 * i + j] - tr[i][j]).abs() <= tol;
        }
    }
    ok && dp <= tol * tol
}

/// Largest entry-wise difference (metres, rotation entries) between the plan's form and the
/// robot's FK below which [`PreparedPlan`] verifies with the form: far above the rounding of
/// either (~1e-15 for arms of a few metres), far below the classification's tolerances
/// (1e-9), which are what a form built from a table structured only to tolerance misses by.
pub const FORM_EXACT_TOLERANCE: f64 = 1e-12;

/// A robot's plan prepared for solving without generated code ([`crate::DhRobot`]): the plan
/// and whether its product-of-exponentials form reproduces the robot's forward kinematics
/// (measured once, at preparation, against the robot's FK at 32 seeded configurations and the
/// home configuration). When it does, answers are verified with the form's FK evaluated from
/// the solver's own cosines and sines (no trigonometric call, no DH matrix product), at
/// `ACCEPT_TOLERANCE − FORM_EXACT_TOLERANCE` so the robot's FK closes to [`ACCEPT_TOLERANCE`];
/// otherwise with the robot's FK (and Newton polishing through its Jacobian).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreparedPlan {
    plan: GeometricPlan,
    form_is_exact: bool,
}

impl PreparedPlan {
    /// Prepares `plan` for `robot` (the plan the robot's structure gives).
    pub fn new(robot: &dyn Kinematics, plan: GeometricPlan) -> PreparedPlan {
        let mut worst = 0.0f64;
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        for k in 0..33 {
            let q: [f64; 6] = core::array::from_fn(|_| {
                if k == 0 {
                    return 0.0;
                }
                // SplitMix64, mapped to [-π, π).
                state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
                let mut z = state;
                z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
                z ^= z >> 31;
                ((z >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * core::f64::consts::TAU
            });
            let t = robot.fk_unchecked(&q);
            let cs = plan.motions(&q).map(|x| {
                let (s, c) = x.sin_cos();
                [c, s]
            });
            let f = form_fk(&plan, &cs);
            for i in 0..3 {
                for j in 0..4 {
                    let d = (t[(i, j)] - f[4 * i + j]).abs();
                    // `max` would skip a NaN; a NaN discrepancy means not exact.
                    worst = if d.is_nan() {
                        f64::INFINITY
                    } else {
                        worst.max(d)
                    };
                }
            }
        }
        PreparedPlan {
            plan,
            form_is_exact: worst <= FORM_EXACT_TOLERANCE,
        }
    }

    /// The plan.
    pub fn plan(&self) -> &GeometricPlan {
        &self.plan
    }

    /// Whether answers are verified with the form's FK (see the type's docs).
    pub fn form_is_exact(&self) -> bool {
        self.form_is_exact
    }

    /// Every real solution of `pose` (`T_base_last`, metres) by the plan's family, each
    /// verified as the type's docs say: what a generated robot's `ik_all` returns, prepared at
    /// run time.
    pub fn solve_joints(
        &self,
        robot: &dyn Kinematics,
        pose: &ValidPose,
    ) -> Result<JointSolutions, IkError> {
        let plan = &self.plan;
        let jacobian = |q: &[f64; 6]| {
            let mut j = [0.0; 36];
            robot.jacobian_unchecked(q, &mut j);
            j
        };
        if self.form_is_exact {
            let tight = ACCEPT_TOLERANCE - FORM_EXACT_TOLERANCE;
            // The form's FK closes to `tight`, so the robot's closes to ACCEPT_TOLERANCE; a
            // candidate that misses gets the robot's FK, as in the other branch.
            let fk = |q: &[f64; 6], cs: &[[f64; 2]; 6]| {
                let t = form_fk(plan, cs);
                if closes_within(&t, pose, tight) {
                    t
                } else {
                    robot_fk(robot, q)
                }
            };
            solve_valid(plan, pose, fk, jacobian)
        } else {
            solve_valid(plan, pose, |q, _| robot_fk(robot, q), jacobian)
        }
    }
}

/// The robot's FK as row-major `[R | p]`.
fn robot_fk(robot: &dyn Kinematics, q: &[f64; 6]) -> [f64; 12] {
    let t = robot.fk_unchecked(q);
    core::array::from_fn(|k| t[(k / 4, k % 4)])
}

/// `T_base_last` from the plan's form, as row-major `[R | p]`, for motion variables given as
/// `[cos, sin]` in chain order (for a reversed plan the form is the reversed chain's: its FK
/// is `T⁻¹`, inverted here).
#[inline(always)]
fn form_fk(plan: &GeometricPlan, cs: &[[f64; 2]; 6]) -> [f64; 12] {
    let form: &KinematicForm = &plan.form;
    let reversed = plan.family.is_reversed();
    let a: [geometric::subproblem::Angle; 6] = core::array::from_fn(|i| {
        let [cos, sin] = if reversed { cs[5 - i] } else { cs[i] };
        geometric::subproblem::Angle { cos, sin }
    });
    let (r, p) = geometric::forward_from_angles(form, &a);
    if reversed {
        // T = (R, p)⁻¹ = (Rᵀ, −Rᵀ p).
        let mut t = [0.0; 12];
        for i in 0..3 {
            for j in 0..3 {
                t[4 * i + j] = r[j][i];
            }
            t[4 * i + 3] = -(r[0][i] * p[0] + r[1][i] * p[1] + r[2][i] * p[2]);
        }
        t
    } else {
        [
            r[0][0], r[0][1], r[0][2], p[0], r[1][0], r[1][1], r[1][2], p[1], r[2][0], r[2][1],
            r[2][2], p[2],
        ]
    }
}

/// Verified joint vectors of one pose (fixed capacity, no allocation).
#[derive(Clone, Copy, Debug)]
pub struct JointSolutions {
    q: [[f64; 6]; geometric::CAPACITY],
    len: usize,
    rejected: usize,
    set_continua: geometric::Continua,
    plan_reversed: bool,
}

impl JointSolutions {
    #[inline(always)]
    fn empty(plan_reversed: bool, set_continua: geometric::Continua) -> JointSolutions {
        JointSolutions {
            q: [[0.0; 6]; geometric::CAPACITY],
            len: 0,
            rejected: 0,
            set_continua,
            plan_reversed,
        }
    }

    /// The verified joint vectors (radians; angles as the solver wrapped them).
    #[inline]
    pub fn as_slice(&self) -> &[[f64; 6]] {
        &self.q[..self.len]
    }

    /// Number of verified solutions.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no solution was found.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// How many candidates did not close FK even after Newton polishing: the solvers' tangent
    /// (double-root) and least-squares answers for a pose just outside the workspace, which are
    /// not solutions. Kept for diagnostics.
    #[inline]
    pub fn rejected(&self) -> usize {
        self.rejected
    }

    /// The continuum the solutions belong to, if the pose is singular (in joint indices).
    pub fn continuum(&self) -> Option<Continuum> {
        let c = self.set_continua;
        if c.is_empty() {
            return None;
        }
        let kind = if c.contains(SetContinuum::Wrist) {
            ContinuumKind::Wrist
        } else if c.contains(SetContinuum::Shoulder) {
            ContinuumKind::Shoulder
        } else {
            ContinuumKind::Other
        };
        let free = c.free_joints();
        let joints = (0..6)
            .filter(|&k| {
                let motion = if self.plan_reversed { 5 - k } else { k };
                free[motion]
            })
            .collect();
        Some(Continuum { kind, joints })
    }
}

/// Every real solution of `pose` through the robot's plan, as verified [`Solution`]s with
/// method `closed-form`. Errors: [`IkError::Unsupported`] if the robot has no plan;
/// [`IkError::Unreachable`] if no solution exists (with the family named); the pose was
/// checked once by the caller ([`ValidPose`]).
pub fn solve(
    robot: &dyn Kinematics,
    plan: &GeometricPlan,
    valid: &ValidPose,
) -> Result<Vec<Solution>, IkError> {
    let pose = &valid.matrix();
    let found = solve_valid(
        plan,
        valid,
        |q, _| robot_fk(robot, q),
        |q| {
            let mut j = [0.0; 36];
            robot.jacobian_unchecked(q, &mut j);
            j
        },
    )?;
    let mut out: Vec<Solution> = Vec::with_capacity(found.len());
    let continuum = found.continuum();
    for q in found.as_slice() {
        let mut s = verify(robot, pose, q.to_vec(), 0, Method::ClosedForm);
        s.continuum.clone_from(&continuum);
        out.push(s);
    }
    if out.is_empty() {
        let near = if found.rejected() == 0 {
            String::new()
        } else {
            format!(
                " ({} tangent or least-squares candidates miss FK by more than {ACCEPT_TOLERANCE:e})",
                found.rejected()
            )
        };
        return Err(IkError::Unreachable {
            reason: format!(
                "closed form {} (complete for this structure): no real solution{near}",
                plan.family.solver_name()
            ),
        });
    }
    Ok(out)
}
