//! Refinement of singularity candidates into (numerically) exactly singular configurations.
//!
//! - [`bisect_sign_change`]: given two configurations whose `det J` have opposite signs (a
//!   scan's [`SignChange`](super::scan::SignChange) bracket), bisects along the straight
//!   joint-space segment between them until the bracket cannot shrink in `f64`.
//! - [`minimize_sigma_min`]: from a near-singular start, drives the smallest singular value of
//!   the scaled Jacobian `J_s` (see [`super::measure`]) to zero by minimum-norm Newton steps on
//!   the signed smallest singular value `s(q) = sign(det J) σ_min(J_s(q))` — smooth across a
//!   simple singular surface — with backtracking on `|s|`, over a chosen subset of joints. Near
//!   a simple singular surface this converges quadratically to a nearby point of the surface;
//!   if `σ_min` has a positive local minimum instead, it stops there and says so.
//!
//! Both report the null direction of joint rates: the right singular vector of `σ_min` mapped
//! back to joint rates (rad/s for revolute, m/s for prismatic joints) and normalised, so that
//! `J v ≈ 0` with the unscaled `J`; and the lost twist, the left singular vector (scaled
//! `[v/ℓ; ω]`, base frame): the end-frame motion no joint rates can produce.
//!
//! Joint limits are not enforced (the refined point may lie slightly outside them); check
//! [`crate::model::Limits`] if that matters.

use nalgebra::{Matrix6, Vector6};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::measure::Scaling;
use super::scan::ScanResult;
use crate::error::KinematicsError;
use crate::robot::Kinematics;

/// Why a refinement could not run.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum RefineError {
    /// A joint vector has the wrong length or a non-finite entry.
    #[error(transparent)]
    Joints(#[from] KinematicsError),
    /// Refinement needs a square 6×6 Jacobian.
    #[error("robot `{robot}` has {dof} joints; refinement needs a square 6x6 Jacobian")]
    NotSquare {
        /// Robot name.
        robot: String,
        /// Degrees of freedom.
        dof: usize,
    },
    /// The two ends of a bracket do not have determinants of opposite signs.
    #[error("no sign change to bisect: det = {det_a:e} and {det_b:e}")]
    NoSignChange {
        /// `det J` at the first end.
        det_a: f64,
        /// `det J` at the second end.
        det_b: f64,
    },
    /// A free-joint index is out of range or repeated.
    #[error("bad free joint index {index} (robot has {dof} joints; indices must be distinct)")]
    BadFreeJoint {
        /// The index.
        index: usize,
        /// Degrees of freedom.
        dof: usize,
    },
    /// A numeric option is out of range.
    #[error("bad refinement option {name} = {value}")]
    BadOption {
        /// Option name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The scan result belongs to another robot.
    #[error("scan result is for robot `{scan}`, not `{robot}`")]
    RobotMismatch {
        /// Robot of the scan.
        scan: String,
        /// Robot given.
        robot: String,
    },
}

/// Options of the refinement methods. `Default`: ℓ = 1 m, all joints free, 100 iterations,
/// tolerance 1e-13, max step 0.1, finite-difference step 1e-6.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RefineOptions {
    /// Characteristic length ℓ of `J_s`, metres (> 0).
    pub length_scale: f64,
    /// Joints [`minimize_sigma_min`] may move (indices; `None`: all). Bisection ignores it.
    pub free: Option<Vec<usize>>,
    /// Iteration limit of [`minimize_sigma_min`].
    pub max_iterations: usize,
    /// Converged when `σ_min ≤ tolerance · σ_max` (both of `J_s`).
    pub tolerance: f64,
    /// Largest joint-space step per iteration (Euclidean norm, rad/m mixed).
    pub max_step: f64,
    /// Central finite-difference step for `∂J/∂q` (rad or m).
    pub fd_step: f64,
}

impl Default for RefineOptions {
    fn default() -> Self {
        RefineOptions {
            length_scale: 1.0,
            free: None,
            max_iterations: 100,
            tolerance: 1e-13,
            max_step: 0.1,
            fd_step: 1e-6,
        }
    }
}

impl RefineOptions {
    fn validate(&self, dof: usize) -> Result<Vec<usize>, RefineError> {
        for (name, value) in [
            ("length_scale", self.length_scale),
            ("tolerance", self.tolerance),
            ("max_step", self.max_step),
            ("fd_step", self.fd_step),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(RefineError::BadOption { name, value });
            }
        }
        let free = self.free.clone().unwrap_or_else(|| (0..dof).collect());
        let mut seen = vec![false; dof];
        for &index in &free {
            if index >= dof || seen[index] {
                return Err(RefineError::BadFreeJoint { index, dof });
            }
            seen[index] = true;
        }
        Ok(free)
    }
}

/// How a [`Singularity`] was obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RefineMethod {
    /// Bisection of a determinant sign change.
    Bisection,
    /// Newton minimisation of the signed smallest singular value.
    SigmaMin,
}

/// A refined (near-)singular configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Singularity {
    /// Joint vector, radians / metres.
    pub q: Vec<f64>,
    /// `det J` there (units `m^(3 − n_p)`).
    pub det: f64,
    /// Smallest singular value of `J_s` (dimensionless).
    pub sigma_min: f64,
    /// Largest singular value of `J_s`.
    pub sigma_max: f64,
    /// Unit null direction of joint rates (rad/s, m/s): `J v ≈ 0`. Sign: largest entry > 0.
    pub null_direction: Vec<f64>,
    /// `|J v|` with the unscaled Jacobian (rows m/s and rad/s) for the null direction.
    pub residual: f64,
    /// Lost twist: left singular vector of `σ_min` of `J_s`, `[v/ℓ; ω]` in the base frame.
    pub lost_twist: [f64; 6],
    /// Iterations used.
    pub iterations: usize,
    /// Whether the method met its criterion (bracket exhausted / `σ_min ≤ tol·σ_max`).
    pub converged: bool,
    /// The method.
    pub method: RefineMethod,
    /// Where it started (for bisection: the first end of the bracket).
    pub start: Vec<f64>,
}

/// SVD facts of `J_s` at one configuration.
struct Svd {
    sigma_min: f64,
    sigma_max: f64,
    u: Vector6<f64>,
    v: Vector6<f64>,
}

fn scaled_jacobian<K: Kinematics + ?Sized>(
    robot: &K,
    scaling: &Scaling,
    q: &[f64],
    buf: &mut [f64; 36],
) -> Matrix6<f64> {
    robot.jacobian_unchecked(q, buf);
    scaling.apply(buf);
    Matrix6::from_column_slice(buf)
}

fn svd_of(js: Matrix6<f64>) -> Svd {
    let svd = js.svd(true, true);
    let (k, _) = svd
        .singular_values
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .expect("six singular values");
    let u = svd.u.expect("requested").column(k).into_owned();
    let v = svd.v_t.expect("requested").row(k).transpose();
    Svd {
        sigma_min: svd.singular_values[k],
        sigma_max: svd.singular_values.max(),
        u,
        v,
    }
}

fn check_square<K: Kinematics + ?Sized>(robot: &K) -> Result<(), RefineError> {
    if robot.dof() != 6 {
        return Err(RefineError::NotSquare {
            robot: robot.name().to_string(),
            dof: robot.dof(),
        });
    }
    Ok(())
}

/// Builds the report for configuration `q`.
fn report<K: Kinematics + ?Sized>(
    robot: &K,
    scaling: &Scaling,
    q: Vec<f64>,
    start: Vec<f64>,
    iterations: usize,
    converged: bool,
    method: RefineMethod,
) -> Singularity {
    let mut buf = [0.0; 36];
    let svd = svd_of(scaled_jacobian(robot, scaling, &q, &mut buf));
    // J_s = R J C  =>  J (C v_s) = R^-1 J_s v_s = R^-1 σ u.
    let mut v: Vec<f64> = (0..6).map(|c| svd.v[c] * scaling.col[c]).collect();
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let big = v
        .iter()
        .copied()
        .max_by(|a, b| a.abs().total_cmp(&b.abs()))
        .unwrap_or(1.0);
    let sign = if big < 0.0 { -1.0 } else { 1.0 };
    for x in &mut v {
        *x *= sign / norm;
    }
    let mut jac = [0.0; 36];
    robot.jacobian_unchecked(&q, &mut jac);
    let residual = (0..6)
        .map(|r| (0..6).map(|c| jac[c * 6 + r] * v[c]).sum::<f64>().powi(2))
        .sum::<f64>()
        .sqrt();
    let mut lost = [0.0; 6];
    for (r, x) in lost.iter_mut().enumerate() {
        *x = sign * svd.u[r];
    }
    Singularity {
        det: robot.det_unchecked(&q),
        q,
        sigma_min: svd.sigma_min,
        sigma_max: svd.sigma_max,
        null_direction: v,
        residual,
        lost_twist: lost,
        iterations,
        converged,
        method,
        start,
    }
}

/// Null direction and singular values at `q` without moving it (a [`Singularity`] with
/// `iterations = 0`; `converged` says whether `σ_min ≤ tolerance · σ_max`).
pub fn analyze<K: Kinematics + ?Sized>(
    robot: &K,
    q: &[f64],
    opts: &RefineOptions,
) -> Result<Singularity, RefineError> {
    check_square(robot)?;
    robot.check_joints(q)?;
    opts.validate(robot.dof())?;
    let scaling = Scaling::new(robot.model(), opts.length_scale);
    let mut s = report(
        robot,
        &scaling,
        q.to_vec(),
        q.to_vec(),
        0,
        false,
        RefineMethod::SigmaMin,
    );
    s.converged = s.sigma_min <= opts.tolerance * s.sigma_max;
    Ok(s)
}

/// Bisects the determinant sign change between `qa` and `qb` along the segment
/// `q(t) = qa + t (qb − qa)`, `t ∈ [0, 1]`, until `t` cannot be split further in `f64` (or an
/// exact zero is hit). Returns the end of the final bracket with the smaller `|det|`.
pub fn bisect_sign_change<K: Kinematics + ?Sized>(
    robot: &K,
    qa: &[f64],
    qb: &[f64],
    opts: &RefineOptions,
) -> Result<Singularity, RefineError> {
    check_square(robot)?;
    robot.check_joints(qa)?;
    robot.check_joints(qb)?;
    opts.validate(robot.dof())?;
    let da = robot.det_unchecked(qa);
    let db = robot.det_unchecked(qb);
    if !((da > 0.0 && db < 0.0) || (da < 0.0 && db > 0.0)) {
        return Err(RefineError::NoSignChange {
            det_a: da,
            det_b: db,
        });
    }
    let at = |t: f64, q: &mut [f64]| {
        for (k, x) in q.iter_mut().enumerate() {
            *x = qa[k] + t * (qb[k] - qa[k]);
        }
    };
    let (mut t_lo, mut t_hi, mut d_lo, mut d_hi) = (0.0f64, 1.0f64, da, db);
    let mut q = vec![0.0; qa.len()];
    let mut iterations = 0;
    let mut exact = None;
    while iterations < 2000 {
        let mid = 0.5 * (t_lo + t_hi);
        if mid <= t_lo || mid >= t_hi {
            break;
        }
        iterations += 1;
        at(mid, &mut q);
        let d = robot.det_unchecked(&q);
        if d == 0.0 {
            exact = Some(mid);
            break;
        }
        if (d > 0.0) == (d_lo > 0.0) {
            t_lo = mid;
            d_lo = d;
        } else {
            t_hi = mid;
            d_hi = d;
        }
    }
    let t = exact.unwrap_or(if d_lo.abs() <= d_hi.abs() { t_lo } else { t_hi });
    at(t, &mut q);
    let scaling = Scaling::new(robot.model(), opts.length_scale);
    Ok(report(
        robot,
        &scaling,
        q,
        qa.to_vec(),
        iterations,
        true,
        RefineMethod::Bisection,
    ))
}

/// Minimises `σ_min(J_s)` from `q0` over the free joints (see the module docs). `converged`
/// means `σ_min ≤ tolerance · σ_max` was reached; otherwise the result is where the descent
/// stopped (a positive local minimum, or the iteration limit).
pub fn minimize_sigma_min<K: Kinematics + ?Sized>(
    robot: &K,
    q0: &[f64],
    opts: &RefineOptions,
) -> Result<Singularity, RefineError> {
    check_square(robot)?;
    robot.check_joints(q0)?;
    let free = opts.validate(robot.dof())?;
    let scaling = Scaling::new(robot.model(), opts.length_scale);
    let mut buf = [0.0; 36];
    let signed = |q: &[f64], buf: &mut [f64; 36]| -> (f64, Svd) {
        let svd = svd_of(scaled_jacobian(robot, &scaling, q, buf));
        let sign = if robot.det_unchecked(q) < 0.0 {
            -1.0
        } else {
            1.0
        };
        (sign * svd.sigma_min, svd)
    };
    let mut q = q0.to_vec();
    let (mut s, mut svd) = signed(&q, &mut buf);
    let mut iterations = 0;
    let mut converged = svd.sigma_min <= opts.tolerance * svd.sigma_max;
    let mut qp = q.clone();
    let mut trial = q.clone();
    while !converged && iterations < opts.max_iterations {
        iterations += 1;
        // g_k = sign · uᵀ (∂J_s/∂q_k) v, central differences of J_s.
        let sign = s.signum();
        let mut g = vec![0.0; free.len()];
        for (n, &k) in free.iter().enumerate() {
            qp.copy_from_slice(&q);
            qp[k] = q[k] + opts.fd_step;
            let jp = scaled_jacobian(robot, &scaling, &qp, &mut buf);
            qp[k] = q[k] - opts.fd_step;
            let jm = scaled_jacobian(robot, &scaling, &qp, &mut buf);
            let dj = (jp - jm) / (2.0 * opts.fd_step);
            g[n] = sign * svd.u.dot(&(dj * svd.v));
        }
        let g2: f64 = g.iter().map(|x| x * x).sum();
        if !(g2 > 0.0 && g2.is_finite()) {
            break;
        }
        // Minimum-norm Newton step to s = 0, clipped.
        let mut step: Vec<f64> = g.iter().map(|gk| -s * gk / g2).collect();
        let len = step.iter().map(|x| x * x).sum::<f64>().sqrt();
        if len > opts.max_step {
            for x in &mut step {
                *x *= opts.max_step / len;
            }
        }
        // Try the Newton step and its double (exact for a double root, e.g. det ∝ c6², where
        // σ_min is quadratic and plain Newton only halves the distance), then backtrack.
        let mut try_step = |alpha: f64, trial: &mut Vec<f64>| {
            trial.copy_from_slice(&q);
            for (n, &k) in free.iter().enumerate() {
                trial[k] += alpha * step[n];
            }
            signed(trial, &mut buf)
        };
        let mut best: Option<(f64, Svd, Vec<f64>)> = None;
        for alpha in [1.0, 2.0] {
            if alpha * len.min(opts.max_step) > 1.0001 * opts.max_step {
                continue;
            }
            let (s_new, svd_new) = try_step(alpha, &mut trial);
            if s_new.abs() < s.abs() && best.as_ref().is_none_or(|b| s_new.abs() < b.0.abs()) {
                best = Some((s_new, svd_new, trial.clone()));
            }
        }
        let mut alpha = 0.5;
        while best.is_none() && alpha > 1e-12 {
            let (s_new, svd_new) = try_step(alpha, &mut trial);
            if s_new.abs() < s.abs() {
                best = Some((s_new, svd_new, trial.clone()));
            }
            alpha *= 0.5;
        }
        let accepted = best.is_some();
        if let Some((s_new, svd_new, q_new)) = best {
            q = q_new;
            s = s_new;
            svd = svd_new;
        }
        converged = svd.sigma_min <= opts.tolerance * svd.sigma_max;
        if !accepted {
            break;
        }
    }
    Ok(report(
        robot,
        &scaling,
        q,
        q0.to_vec(),
        iterations,
        converged,
        RefineMethod::SigmaMin,
    ))
}

/// Refines a scan's candidates: bisects up to `max_each` of its sign-change brackets and
/// minimises `σ_min` from up to `max_each` of its below-threshold points (free joints: the
/// grid's varied joints unless `opts.free` says otherwise). Results closer than `1e-9` (joint
/// space, Euclidean) to an earlier one are dropped; the order is brackets first, then points,
/// each in the scan's list order.
pub fn refine_scan<K: Kinematics + ?Sized>(
    robot: &K,
    scan: &ScanResult,
    opts: &RefineOptions,
    max_each: usize,
) -> Result<Vec<Singularity>, RefineError> {
    if scan.setup.robot != robot.name() {
        return Err(RefineError::RobotMismatch {
            scan: scan.setup.robot.clone(),
            robot: robot.name().to_string(),
        });
    }
    let mut local = opts.clone();
    if local.free.is_none() {
        local.free = Some(scan.setup.grid.axes().iter().map(|a| a.joint).collect());
    }
    let mut out: Vec<Singularity> = Vec::new();
    let push = |s: Singularity, out: &mut Vec<Singularity>| {
        let dup = out.iter().any(|o| {
            o.q.iter()
                .zip(&s.q)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt()
                < 1e-9
        });
        if !dup {
            out.push(s);
        }
    };
    for b in scan.brackets.iter().take(max_each) {
        let s = bisect_sign_change(robot, &b.lower.q, &b.upper.q, &local)?;
        push(s, &mut out);
    }
    for p in scan.below.iter().take(max_each) {
        let s = minimize_sigma_min(robot, &p.q, &local)?;
        push(s, &mut out);
    }
    Ok(out)
}
