//! Numeric inverse kinematics for any robot: damped least squares (Whitney's resolved-rate
//! method, the paper's ref. \[14\], made robust) inside a Levenberg–Marquardt loop.
//!
//! # Problem
//! For a target pose `T_target = (R_t, p_t)` (the last frame in the base frame, metres) find
//! joints `q` with `fk(q) = T_target`. The residual is the 6-vector, in the **base frame**,
//!
//! ```text
//! e(q) = [ p_t − p(q) ;  w · log(R_t · R(q)ᵀ) ]
//! ```
//!
//! where `log` is the rotation vector (axis · angle, radians) and `w` is
//! [`NumericOptions::rotation_weight`] (metres per radian). Its first-order model uses the
//! robot's geometric Jacobian (rows `[v; ω]` of the last frame's origin, base frame, from
//! [`Kinematics::jacobian_unchecked`]): `e(q + Δq) ≈ e(q) − W J Δq`, `W = diag(1, 1, 1, w, w, w)`.
//!
//! # Step
//! Each iteration takes the SVD `W J = Σ σ_i u_i v_iᵀ` and the damped least-squares step
//! `Δq = Σ σ_i / (σ_i² + λ²) (u_iᵀ e) v_i`, i.e. the minimiser of `|e − W J Δq|² + λ² |Δq|²`.
//! The damping is `λ² = μ + λ_s²`:
//! - `μ` is the Levenberg–Marquardt parameter, adapted from the gain ratio (actual over
//!   predicted decrease of `½|e|²`, Nielsen's update): small steps are Gauss–Newton, so
//!   convergence is quadratic at regular solutions;
//! - `λ_s² = (1 − (σ_min/ε)²) · min(λ_max², |e|²)` when the smallest singular value `σ_min`
//!   drops below `ε` ([`NumericOptions::singular_threshold`]) and 0 otherwise (the
//!   singular-value damping of Nakamura–Hanafusa / Maciejewski–Klein, scaled down with the
//!   residual as in Sugihara's LM damping): near a singularity the step along the weak
//!   direction stays bounded by `|e| / (2λ)` instead of blowing up, and as the residual
//!   vanishes the damping vanishes with it, so a target at a singular configuration is still
//!   reached quickly (a fixed damping would make the last digits converge linearly).
//!
//! Steps are additionally capped at [`NumericOptions::max_step`] (∞-norm, radians or metres),
//! and a step is only accepted if it decreases the cost.
//!
//! For `dof ≠ 6` the same formula is the damped least-squares solution (minimum-norm step for
//! redundant robots, least-squares fit for deficient ones); a deficient robot converges only if
//! the target is exactly reachable.
//!
//! # Joint limits
//! With [`NumericOptions::respect_limits`] (the default) the seed is clamped into the limits,
//! every trial point is projected onto the limit box, and a joint that sits on a bound while
//! the step pushes it outward is frozen for that step (its Jacobian column removed), so the
//! remaining joints still make progress. Joints without limits are free; revolute results are
//! wrapped to `[−π, π)` by [`types::verify`](crate::ik::verify).
//!
//! # Results
//! [`solve`] returns a [`Solution`] (method [`Method::Numeric`]) re-measured through forward
//! kinematics, or [`IkError::NotConverged`] with the final errors when the iteration cap is
//! hit or the iteration stagnates (a local minimum of the residual, e.g. an unreachable pose).
//! Nothing returned is NaN: a non-finite intermediate ends the iteration with an error.
//!
//! [`many_start`] runs [`solve`] from many deterministic pseudo-random seeds and returns the
//! distinct converged solutions: an independent (if not provably complete) estimate of the full
//! solution set, used to check the complete solver.

use nalgebra::{DMatrix, DVector, Matrix3, Matrix4, Vector3, Vector6};

use crate::ik::types::{
    IkError, Method, Solution, ValidPose, rotation, rotation_angle_between, translation, verify,
    wrap_angle,
};
use crate::model::JointKind;
use crate::robot::Kinematics;

/// Settings of the numeric solver. All lengths in metres, angles in radians.
#[derive(Clone, Debug, PartialEq)]
pub struct NumericOptions {
    /// Iteration cap (each iteration costs one FK, one Jacobian and one SVD, plus one FK per
    /// rejected trial step).
    pub max_iterations: usize,
    /// Converged when `|p_fk − p_target| ≤` this, metres (and the orientation test holds).
    pub position_tolerance: f64,
    /// Converged when the rotation angle of `R_fkᵀ R_target` is `≤` this, radians.
    pub orientation_tolerance: f64,
    /// Weight `w` of the rotation residual, metres per radian (1 suits arms of about a metre).
    pub rotation_weight: f64,
    /// Largest change of any joint in one step (∞-norm), radians or metres.
    pub max_step: f64,
    /// `ε`: singular-value damping starts when the smallest singular value of `W J` is below
    /// this (units of `J`: metres per radian for revolute columns).
    pub singular_threshold: f64,
    /// `λ_max`: the singular-value damping at an exact singularity.
    pub max_damping: f64,
    /// Keep every iterate inside the joint limits declared in the robot model.
    pub respect_limits: bool,
}

impl Default for NumericOptions {
    fn default() -> Self {
        NumericOptions {
            max_iterations: 200,
            position_tolerance: 1e-10,
            orientation_tolerance: 1e-10,
            rotation_weight: 1.0,
            max_step: 0.5,
            singular_threshold: 1e-2,
            max_damping: 1e-2,
            respect_limits: true,
        }
    }
}

impl NumericOptions {
    /// The defaults with [`NumericOptions::respect_limits`] off: what the IK driver searches
    /// with (unconstrained, limits flagged afterwards, [`crate::ik::limits`]).
    pub(crate) fn unconstrained() -> Self {
        NumericOptions {
            respect_limits: false,
            ..NumericOptions::default()
        }
    }

    fn check(&self) -> Result<(), IkError> {
        let positive = [
            ("position_tolerance", self.position_tolerance),
            ("orientation_tolerance", self.orientation_tolerance),
            ("rotation_weight", self.rotation_weight),
            ("max_step", self.max_step),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(IkError::Unsupported(format!(
                    "numeric IK option `{name}` must be finite and positive, got {value}"
                )));
            }
        }
        let non_negative = [
            ("singular_threshold", self.singular_threshold),
            ("max_damping", self.max_damping),
        ];
        for (name, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(IkError::Unsupported(format!(
                    "numeric IK option `{name}` must be finite and non-negative, got {value}"
                )));
            }
        }
        Ok(())
    }
}

/// Rotation vector (axis times angle, radians) of a proper rotation matrix, accurate for
/// every angle in `[0, π]`.
pub fn rotation_log(m: &Matrix3<f64>) -> Vector3<f64> {
    let v = 0.5
        * Vector3::new(
            m[(2, 1)] - m[(1, 2)],
            m[(0, 2)] - m[(2, 0)],
            m[(1, 0)] - m[(0, 1)],
        );
    let s = v.norm();
    let c = 0.5 * (m.trace() - 1.0);
    let angle = s.atan2(c);
    if angle < 3.0 {
        // sin(angle) = s is well conditioned here; angle / sin(angle) -> 1 as s -> 0.
        let factor = if s < 1e-8 {
            1.0 + angle * angle / 6.0
        } else {
            angle / s
        };
        return v * factor;
    }
    // Near π the skew part vanishes: take the axis from the symmetric part
    // (m + mᵀ)/2 − c·I = (1 − c) a aᵀ, its sign from the skew part.
    let b = 0.5 * (m + m.transpose()) - Matrix3::identity() * c;
    let (mut k, mut best) = (0, b[(0, 0)]);
    for i in 1..3 {
        if b[(i, i)] > best {
            best = b[(i, i)];
            k = i;
        }
    }
    let col = Vector3::new(b[(0, k)], b[(1, k)], b[(2, k)]);
    let norm = col.norm();
    if norm == 0.0 {
        return Vector3::zeros();
    }
    let mut axis = col / norm;
    if axis.dot(&v) < 0.0 {
        axis = -axis;
    }
    axis * angle
}

/// Pose residual `[p_t − p; w · log(R_t Rᵀ)]` in the base frame (see the module docs).
fn residual(t: &Matrix4<f64>, target: &Matrix4<f64>, w: f64) -> Vector6<f64> {
    let dp = translation(target) - translation(t);
    let dr = rotation_log(&(rotation(target) * rotation(t).transpose())) * w;
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

fn errors(t: &Matrix4<f64>, target: &Matrix4<f64>) -> (f64, f64) {
    (
        (translation(t) - translation(target)).norm(),
        rotation_angle_between(&rotation(t), &rotation(target)),
    )
}

/// Clamps `q` into the model's joint limits (if `respect` is set).
fn project(robot: &dyn Kinematics, q: &mut [f64], respect: bool) {
    if !respect {
        return;
    }
    for (x, joint) in q.iter_mut().zip(&robot.model().joints) {
        if let Some(l) = joint.limits {
            *x = x.clamp(l.min, l.max);
        }
    }
}

/// One damped least-squares step for the Jacobian `jw` (already row-weighted), residual `e`,
/// LM parameter `mu`, with the columns of `frozen` joints removed. Returns the step and the
/// total damping `λ²`; `None` if the SVD fails or the step is not finite.
fn dls_step(
    jw: &DMatrix<f64>,
    e: &Vector6<f64>,
    mu: f64,
    frozen: &[bool],
    opts: &NumericOptions,
) -> Option<(DVector<f64>, f64)> {
    let mut j = jw.clone();
    for (col, &f) in frozen.iter().enumerate() {
        if f {
            j.column_mut(col).fill(0.0);
        }
    }
    let svd = j.svd(true, true);
    let (u, v_t) = (svd.u.as_ref()?, svd.v_t.as_ref()?);
    let sigma = &svd.singular_values;
    // The smallest singular value that matters: the robot's rank is min(6, active joints).
    let active = frozen.iter().filter(|f| !**f).count();
    let rank = active.min(6).min(sigma.len());
    let mut sorted: Vec<f64> = sigma.iter().copied().collect();
    sorted.sort_by(|a, b| b.total_cmp(a));
    let sigma_min = if rank == 0 {
        0.0
    } else {
        sorted[rank - 1].max(0.0)
    };
    let eps = opts.singular_threshold;
    let lambda_s2 = if eps > 0.0 && sigma_min < eps {
        let cap = (opts.max_damping * opts.max_damping).min(e.norm_squared());
        (1.0 - (sigma_min / eps).powi(2)) * cap
    } else {
        0.0
    };
    let lambda2 = mu + lambda_s2;
    let e_dyn = DVector::from_column_slice(e.as_slice());
    let mut step = DVector::zeros(jw.ncols());
    for i in 0..sigma.len() {
        let s = sigma[i];
        let denom = s * s + lambda2;
        if denom <= 0.0 || s == 0.0 {
            continue;
        }
        let coeff = s / denom * u.column(i).dot(&e_dyn);
        step += v_t.row(i).transpose() * coeff;
    }
    for (col, &f) in frozen.iter().enumerate() {
        if f {
            step[col] = 0.0;
        }
    }
    if step.iter().all(|x| x.is_finite()) {
        Some((step, lambda2))
    } else {
        None
    }
}

/// Solves `fk(q) = target` from `seed` by damped least squares / Levenberg–Marquardt (see the
/// module docs for the algorithm, frames and units).
///
/// `seed` must have `dof` finite entries (radians / metres); with
/// [`NumericOptions::respect_limits`] it is first clamped into the joint limits. The result is
/// verified through forward kinematics ([`verify`], method [`Method::Numeric`],
/// `iterations` = LM iterations used).
///
/// Errors: a bad pose ([`ValidPose::new`]), a bad seed ([`IkError::Joints`]), invalid options
/// ([`IkError::Unsupported`]), or [`IkError::NotConverged`] with the best errors reached.
pub fn solve(
    robot: &dyn Kinematics,
    target: &Matrix4<f64>,
    seed: &[f64],
    opts: &NumericOptions,
) -> Result<Solution, IkError> {
    solve_impl(robot, &ValidPose::new(target)?, seed, opts, None)
}

/// [`solve`] for a pose checked once at the boundary ([`ValidPose`]).
pub(crate) fn solve_valid(
    robot: &dyn Kinematics,
    valid: &ValidPose,
    seed: &[f64],
    opts: &NumericOptions,
) -> Result<Solution, IkError> {
    solve_impl(robot, valid, seed, opts, None)
}

/// One iteration of [`solve_traced`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NumericIteration {
    /// Position error before the step, metres.
    pub position_error: f64,
    /// Orientation error before the step, radians.
    pub orientation_error: f64,
    /// ∞-norm of the (capped, projected) trial step, radians / metres.
    pub step: f64,
    /// Total damping `λ² = μ + λ_s²` used for the step.
    pub damping: f64,
    /// Whether the step decreased the cost and was taken.
    pub accepted: bool,
}

/// [`solve`], also returning one [`NumericIteration`] record per iteration (errors, step
/// size, damping): for convergence plots and for checking that steps stay bounded.
pub fn solve_traced(
    robot: &dyn Kinematics,
    target: &Matrix4<f64>,
    seed: &[f64],
    opts: &NumericOptions,
) -> (Result<Solution, IkError>, Vec<NumericIteration>) {
    let valid = match ValidPose::new(target) {
        Ok(v) => v,
        Err(e) => return (Err(e), Vec::new()),
    };
    let mut trace = Vec::new();
    let result = solve_impl(robot, &valid, seed, opts, Some(&mut trace));
    (result, trace)
}

fn solve_impl(
    robot: &dyn Kinematics,
    valid: &ValidPose,
    seed: &[f64],
    opts: &NumericOptions,
    mut trace: Option<&mut Vec<NumericIteration>>,
) -> Result<Solution, IkError> {
    let target = &valid.matrix();
    robot.check_joints(seed)?;
    opts.check()?;
    let n = robot.dof();
    let model = robot.model();
    let w = opts.rotation_weight;
    let mut q = seed.to_vec();
    project(robot, &mut q, opts.respect_limits);

    let mut t = robot.fk_unchecked(&q);
    let mut e = residual(&t, target, w);
    let mut cost = 0.5 * e.norm_squared();
    let mut jbuf = vec![0.0; 6 * n];
    let mut mu = f64::NAN; // initialised from the first Jacobian
    let mut nu = 2.0;
    let mut iterations = 0;
    let not_converged = |t: &Matrix4<f64>, iterations: usize| {
        let (position_error, orientation_error) = errors(t, target);
        IkError::NotConverged {
            iterations,
            position_error,
            orientation_error,
        }
    };

    loop {
        let (pe, oe) = errors(&t, target);
        if pe <= opts.position_tolerance && oe <= opts.orientation_tolerance {
            return Ok(verify(robot, target, q, iterations, Method::Numeric));
        }
        if iterations >= opts.max_iterations {
            return Err(not_converged(&t, iterations));
        }
        iterations += 1;

        robot.jacobian_unchecked(&q, &mut jbuf);
        let mut jw = DMatrix::from_column_slice(6, n, &jbuf);
        for r in 3..6 {
            jw.row_mut(r).scale_mut(w);
        }
        if !jw.iter().all(|x| x.is_finite()) {
            return Err(not_converged(&t, iterations));
        }
        if mu.is_nan() {
            let max_diag = (0..n)
                .map(|c| jw.column(c).norm_squared())
                .fold(0.0, f64::max);
            mu = 1e-6 * max_diag.max(1e-12);
        }

        // Joints on a bound whose step would leave the box are frozen; repeat until stable.
        let mut frozen = vec![false; n];
        let mut step = None;
        let mut damping = f64::NAN;
        for _ in 0..=n {
            let Some((s, lambda2)) = dls_step(&jw, &e, mu, &frozen, opts) else {
                break;
            };
            damping = lambda2;
            let mut changed = false;
            if opts.respect_limits {
                for (i, joint) in model.joints.iter().enumerate() {
                    if frozen[i] {
                        continue;
                    }
                    if let Some(l) = joint.limits {
                        let at_min = q[i] <= l.min && s[i] < 0.0;
                        let at_max = q[i] >= l.max && s[i] > 0.0;
                        if at_min || at_max {
                            frozen[i] = true;
                            changed = true;
                        }
                    }
                }
            }
            step = Some(s);
            if !changed {
                break;
            }
            step = None;
        }
        let Some(mut step) = step else {
            return Err(not_converged(&t, iterations));
        };
        let max_abs = step.amax();
        if max_abs > opts.max_step {
            step *= opts.max_step / max_abs;
        }

        let mut trial: Vec<f64> = q.iter().zip(step.iter()).map(|(a, b)| a + b).collect();
        project(robot, &mut trial, opts.respect_limits);
        let actual_step = DVector::from_iterator(n, trial.iter().zip(&q).map(|(a, b)| a - b));
        let predicted = {
            let e_dyn = DVector::from_column_slice(e.as_slice());
            let lin = e_dyn.clone() - &jw * &actual_step;
            0.5 * (e_dyn.norm_squared() - lin.norm_squared())
        };
        let t_trial = robot.fk_unchecked(&trial);
        let e_trial = residual(&t_trial, target, w);
        let cost_trial = 0.5 * e_trial.norm_squared();
        if !cost_trial.is_finite() {
            return Err(not_converged(&t, iterations));
        }
        let actual = cost - cost_trial;
        let accepted = actual > 0.0 && predicted > 0.0;
        if let Some(trace) = trace.as_deref_mut() {
            trace.push(NumericIteration {
                position_error: pe,
                orientation_error: oe,
                step: actual_step.amax(),
                damping,
                accepted,
            });
        }
        if accepted {
            let rho = actual / predicted;
            mu *= (1.0_f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3));
            mu = mu.max(1e-300);
            nu = 2.0;
            q = trial;
            t = t_trial;
            e = e_trial;
            cost = cost_trial;
        } else if actual_step.amax()
            <= f64::EPSILON * (1.0 + q.iter().fold(0.0_f64, |m, x| m.max(x.abs())))
        {
            // The step is below round-off (stuck on a bound or at a minimum): accept the
            // current point if it meets the tolerances, else give up.
            let (pe, oe) = errors(&t, target);
            if pe <= opts.position_tolerance && oe <= opts.orientation_tolerance {
                return Ok(verify(robot, target, q, iterations, Method::Numeric));
            }
            return Err(not_converged(&t, iterations));
        } else {
            mu *= nu;
            nu *= 2.0;
            if !mu.is_finite() || mu > 1e30 {
                return Err(not_converged(&t, iterations));
            }
        }
    }
}

/// A small deterministic pseudo-random generator (SplitMix64, Steele et al. 2014): the same
/// `seed` gives the same sequence on every platform.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator started at `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in `[0, 1)` (53 random bits).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform number in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

/// A length scale for sampling prismatic seeds: distance of the target from the base plus
/// every constant link length of the table, plus 0.5 m, metres.
fn prismatic_scale(robot: &dyn Kinematics, target: &Matrix4<f64>) -> f64 {
    let model = robot.model();
    let links: f64 = model
        .rows
        .iter()
        .map(|r| r.a.constant.abs() + r.d.constant.abs())
        .sum();
    let base = model
        .base
        .map(|b| Vector3::from(b.translation).norm())
        .unwrap_or(0.0);
    translation(target).norm() + base + links + 0.5
}

/// A random joint vector: revolute joints uniform in their limits (or `[−π, π)` without
/// limits, or limits wider than a turn), prismatic joints uniform in their limits intersected
/// with `[−scale, scale]`.
pub fn random_joints(robot: &dyn Kinematics, scale: f64, rng: &mut SplitMix64) -> Vec<f64> {
    use std::f64::consts::PI;
    robot
        .model()
        .joints
        .iter()
        .map(|j| {
            let (lo, hi) = match (j.kind, j.limits) {
                (JointKind::Revolute, Some(l)) if l.max - l.min < 2.0 * PI => (l.min, l.max),
                (JointKind::Revolute, _) => (-PI, PI),
                (JointKind::Prismatic, Some(l)) => (l.min.max(-scale), l.max.min(scale)),
                (JointKind::Prismatic, None) => (-scale, scale),
            };
            if hi > lo { rng.uniform(lo, hi) } else { lo }
        })
        .collect()
}

/// Distance between two joint vectors: the largest per-joint difference, revolute
/// differences wrapped to `[−π, π)` (radians / metres mixed, as in the joint vector).
pub fn joint_distance(robot: &dyn Kinematics, a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .zip(&robot.model().joints)
        .map(|((x, y), j)| match j.kind {
            JointKind::Revolute => wrap_angle(x - y).abs(),
            JointKind::Prismatic => (x - y).abs(),
        })
        .fold(0.0, f64::max)
}

/// Adds `s` to `set` unless a solution within `tol` ([`joint_distance`]) is already there;
/// keeps the one with the smaller position error. Returns whether `s` was new.
pub fn insert_distinct(
    robot: &dyn Kinematics,
    set: &mut Vec<Solution>,
    s: Solution,
    tol: f64,
) -> bool {
    let joints = &robot.model().joints;
    // `joint_distance(..) <= tol`, stopping at the first joint farther apart (distinct
    // solutions usually differ in the first joint already).
    let within = |a: &[f64], b: &[f64]| {
        a.iter().zip(b).zip(joints).all(|((x, y), j)| {
            let d = match j.kind {
                JointKind::Revolute => wrap_angle(x - y).abs(),
                JointKind::Prismatic => (x - y).abs(),
            };
            d <= tol
        })
    };
    if let Some(existing) = set.iter_mut().find(|x| within(&x.joints, &s.joints)) {
        if s.position_error < existing.position_error {
            *existing = s;
        }
        return false;
    }
    set.push(s);
    true
}

/// Distinct solutions are those farther apart than this ([`joint_distance`], rad / m).
pub const DEDUPE_TOLERANCE: f64 = 1e-6;

/// Runs [`solve`] from `starts` pseudo-random seeds ([`random_joints`], SplitMix64 seeded with
/// `rng_seed`) and returns the distinct converged solutions (closer than
/// [`DEDUPE_TOLERANCE`] counts as the same), sorted lexicographically by joint vector.
///
/// This is a sampling method: it finds every solution whose basin of attraction is hit by
/// some start, with no guarantee of completeness. An invalid pose or options give an empty
/// vector (use [`solve`] to see the error).
pub fn many_start(
    robot: &dyn Kinematics,
    target: &Matrix4<f64>,
    starts: usize,
    rng_seed: u64,
    opts: &NumericOptions,
) -> Vec<Solution> {
    match ValidPose::new(target) {
        Ok(valid) => many_start_valid(robot, &valid, starts, rng_seed, opts),
        Err(_) => Vec::new(),
    }
}

/// [`many_start`] for a pose checked once at the boundary ([`ValidPose`]): the pose is not
/// checked again per start.
pub(crate) fn many_start_valid(
    robot: &dyn Kinematics,
    valid: &ValidPose,
    starts: usize,
    rng_seed: u64,
    opts: &NumericOptions,
) -> Vec<Solution> {
    if opts.check().is_err() {
        return Vec::new();
    }
    let target = &valid.matrix();
    let scale = prismatic_scale(robot, target);
    let mut rng = SplitMix64::new(rng_seed);
    let mut found: Vec<Solution> = Vec::new();
    for _ in 0..starts {
        let seed = random_joints(robot, scale, &mut rng);
        if let Ok(s) = solve_valid(robot, valid, &seed, opts) {
            insert_distinct(robot, &mut found, s, DEDUPE_TOLERANCE);
        }
    }
    crate::ik::set::sort_lexicographic(&mut found);
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    #[test]
    fn rotation_log_matches_axis_angle_including_near_pi() {
        let mut rng = SplitMix64::new(7);
        for k in 0..200 {
            let axis = Vector3::new(
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
            )
            .normalize();
            let angle = if k % 4 == 0 {
                std::f64::consts::PI - 10f64.powi(-(k % 13))
            } else {
                rng.uniform(0.0, std::f64::consts::PI)
            };
            let r = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
            let w = rotation_log(r.matrix());
            assert!(
                (w - axis * angle).norm() < 1e-9,
                "angle {angle}: {w:?} vs {:?}",
                axis * angle
            );
        }
        assert_eq!(rotation_log(&Matrix3::identity()), Vector3::zeros());
    }

    #[test]
    fn splitmix_is_deterministic_and_uniform_ish() {
        let mut a = SplitMix64::new(42);
        let mut b = SplitMix64::new(42);
        let xs: Vec<f64> = (0..1000).map(|_| a.next_f64()).collect();
        let ys: Vec<f64> = (0..1000).map(|_| b.next_f64()).collect();
        assert_eq!(xs, ys);
        let mean = xs.iter().sum::<f64>() / 1000.0;
        assert!((mean - 0.5).abs() < 0.05);
        assert!(xs.iter().all(|x| (0.0..1.0).contains(x)));
    }
}
