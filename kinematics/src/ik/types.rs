//! Types shared by every IK driver: the target pose, solutions, methods and errors.

use nalgebra::{Matrix3, Matrix4, Vector3};
use thiserror::Error;

use crate::robot::Kinematics;

/// Which algorithm produced a solution (the JSON contract spells these `closed-form`,
/// `iterative`, `complete`, `numeric`, `general-6r`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// A closed form (regional arm + wrist, or a whole-robot form such as Eq. 8).
    ClosedForm,
    /// The paper's iterative method (Section 3.2), possibly with a Newton tail.
    Iterative,
    /// The complete reduced solver (root isolation on the bisector-identity system).
    Complete,
    /// Damped least squares / Levenberg–Marquardt on the full system.
    Numeric,
    /// The general 6R elimination ([`crate::ik::general6r`]): an eigenproblem, each candidate
    /// polished by Newton and verified.
    General6r,
}

impl Method {
    /// The stable name used in JSON and human output.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::ClosedForm => "closed-form",
            Method::Iterative => "iterative",
            Method::Complete => "complete",
            Method::Numeric => "numeric",
            Method::General6r => "general-6r",
        }
    }
}

/// One inverse-kinematics solution, verified by forward kinematics.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// Joint vector (radians / metres), revolute angles wrapped to `[-π, π)` (or, for a joint
    /// whose limits extend beyond ±π, to the equivalent angle inside them).
    pub joints: Vec<f64>,
    /// `|p_fk − p_target|`, metres.
    pub position_error: f64,
    /// Angle of `R_fkᵀ R_target`, radians.
    pub orientation_error: f64,
    /// Iterations the method used (0 for a pure closed form).
    pub iterations: usize,
    /// The method that produced it.
    pub method: Method,
    /// Whether every joint lies inside its hard limits.
    pub within_limits: bool,
    /// `Some` when the pose is singular and this solution is one representative of a
    /// continuum of solutions (e.g. a spherical wrist at θ5 = 0, where only θ4 + θ6 is
    /// fixed): which joints are free and why. `None` for an isolated solution.
    pub continuum: Option<Continuum>,
}

/// A continuum of solutions through a returned representative (a singular pose).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Continuum {
    /// What makes the pose singular.
    pub kind: ContinuumKind,
    /// Joint-vector indices (0-based) that move along the continuum.
    pub joints: Vec<usize>,
}

/// Why solutions form a continuum.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ContinuumKind {
    /// Two wrist axes are aligned (spherical wrist at θ5 = 0 or π): their sum (or
    /// difference) is fixed, each alone is free.
    Wrist,
    /// The wrist point lies on the first axis: the first joint is free.
    Shoulder,
    /// Another alignment of axes (named by the solver).
    Other,
}

impl ContinuumKind {
    /// The stable name used in JSON and human output.
    pub fn as_str(self) -> &'static str {
        match self {
            ContinuumKind::Wrist => "wrist",
            ContinuumKind::Shoulder => "shoulder",
            ContinuumKind::Other => "other",
        }
    }
}

impl std::fmt::Display for Continuum {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let joints: Vec<String> = self
            .joints
            .iter()
            .map(|j| format!("joint {}", j + 1))
            .collect();
        write!(
            f,
            "{} singularity: {} free along a continuum of solutions",
            self.kind.as_str(),
            joints.join(" and ")
        )
    }
}

/// Why an IK call failed.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum IkError {
    /// A pose entry is NaN or infinite.
    #[error("pose entry ({row}, {col}) is not finite: {value}")]
    NonFinitePose {
        /// Row of the 4×4 matrix.
        row: usize,
        /// Column of the 4×4 matrix.
        col: usize,
        /// The offending value.
        value: f64,
    },
    /// The rotation block is not orthonormal with determinant +1.
    #[error(
        "pose rotation is not a proper rotation: |RᵀR − I| = {orthogonality_error:.3e}, det R = {det:.6}"
    )]
    NotARotation {
        /// Frobenius norm of `RᵀR − I`.
        orthogonality_error: f64,
        /// Determinant of the rotation block.
        det: f64,
    },
    /// The last row is not `[0, 0, 0, 1]`.
    #[error("pose last row must be [0, 0, 0, 1], got [{}, {}, {}, {}]", .0[0], .0[1], .0[2], .0[3])]
    NotHomogeneous([f64; 4]),
    /// No real solution exists (or none was found by a method that cannot prove absence).
    #[error("pose unreachable: {reason}")]
    Unreachable {
        /// What ruled it out, with numbers.
        reason: String,
    },
    /// The configuration is singular where the method needs it regular.
    #[error("singular configuration: {0}")]
    Singular(String),
    /// An iterative or numeric method did not converge.
    #[error(
        "did not converge after {iterations} iterations: position error {position_error:.3e} m, orientation error {orientation_error:.3e} rad"
    )]
    NotConverged {
        /// Iterations spent.
        iterations: usize,
        /// Final position error, metres.
        position_error: f64,
        /// Final orientation error, radians.
        orientation_error: f64,
    },
    /// The robot lacks the structure the solver needs (e.g. no `[ik]` section).
    #[error("{0}")]
    Unsupported(String),
    /// Bad joint input (seed of the wrong length, NaN...).
    #[error(transparent)]
    Joints(#[from] crate::error::KinematicsError),
}

/// Tolerance on `|RᵀR − I|` (Frobenius) accepted for a commanded rotation.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// Whether an answer's solution set is certified to contain every real solution of the pose
/// (the solvers' own answer, one solution per solution modulo 2π), and why not. Every
/// `solve_all` answer of the driver has one ([`crate::ik::solver::solve_all_with_completeness`];
/// `kin ik --all --json` prints it as `"complete"`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Completeness {
    /// Whether the solution set is certified complete: a closed form of the structure, the
    /// DUJ complete solver with every box decided, or the general 6R elimination's
    /// certificate (each solver's module docs say what its certificate rests on).
    pub certified: bool,
    /// Why not, one sentence per failed check (empty when certified).
    pub reasons: Vec<String>,
}

impl Completeness {
    /// A certified answer.
    pub fn certified() -> Self {
        Completeness {
            certified: true,
            reasons: Vec::new(),
        }
    }

    /// An answer that is not certified complete, and why.
    pub fn not_certified(reason: impl Into<String>) -> Self {
        Completeness {
            certified: false,
            reasons: vec![reason.into()],
        }
    }
}

/// Checks that `pose` is a finite homogeneous transform with a proper rotation (see
/// [`ValidPose::new`]).
pub fn validate_pose(pose: &Matrix4<f64>) -> Result<(), IkError> {
    ValidPose::new(pose).map(|_| ())
}

/// A target pose checked once at the IK boundary: a finite homogeneous transform whose
/// rotation block is orthonormal with determinant +1 to [`ROTATION_TOLERANCE`]
/// (`T_base_last`, metres). Holds the rotation (row-major) and translation as plain arrays
/// for the solvers, and the largest entry of `RᵀR − I` so that a solver needing a tighter
/// rotation can refuse it without measuring again.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValidPose {
    r: [[f64; 3]; 3],
    p: [f64; 3],
    orthogonality_max: f64,
    orthogonality_error: f64,
    det: f64,
}

impl ValidPose {
    /// Checks `pose`: every entry finite ([`IkError::NonFinitePose`]), last row exactly
    /// `[0, 0, 0, 1]` ([`IkError::NotHomogeneous`]), `‖RᵀR − I‖_F` and `|det R − 1|` at most
    /// [`ROTATION_TOLERANCE`] ([`IkError::NotARotation`]).
    #[inline]
    pub fn new(pose: &Matrix4<f64>) -> Result<ValidPose, IkError> {
        // `x − x` is 0 for a finite entry and NaN for ±∞ or NaN: one test on the usual path;
        // the first offending entry (row-major) is looked up only for the error.
        #[allow(clippy::eq_op)] // `x − x` is the point: NaN exactly for a non-finite `x`.
        let probe: f64 = pose.iter().map(|x| x - x).sum();
        if probe.is_nan() {
            for row in 0..4 {
                for col in 0..4 {
                    let value = pose[(row, col)];
                    if !value.is_finite() {
                        return Err(IkError::NonFinitePose { row, col, value });
                    }
                }
            }
        }
        let last = [pose[(3, 0)], pose[(3, 1)], pose[(3, 2)], pose[(3, 3)]];
        if last != [0.0, 0.0, 0.0, 1.0] {
            return Err(IkError::NotHomogeneous(last));
        }
        let r = [
            [pose[(0, 0)], pose[(0, 1)], pose[(0, 2)]],
            [pose[(1, 0)], pose[(1, 1)], pose[(1, 2)]],
            [pose[(2, 0)], pose[(2, 1)], pose[(2, 2)]],
        ];
        let p = [pose[(0, 3)], pose[(1, 3)], pose[(2, 3)]];
        // RᵀR is symmetric (bit for bit: the products commute, the sums run in one order), so
        // six entries are computed and read in the full 3×3 order.
        let gram = |i: usize, j: usize| r[0][i] * r[0][j] + r[1][i] * r[1][j] + r[2][i] * r[2][j];
        let upper = [
            [gram(0, 0), gram(0, 1), gram(0, 2)],
            [0.0, gram(1, 1), gram(1, 2)],
            [0.0, 0.0, gram(2, 2)],
        ];
        let (mut sq, mut max) = (0.0f64, 0.0f64);
        for i in 0..3 {
            for j in 0..3 {
                let g = upper[i.min(j)][i.max(j)];
                let e = g - if i == j { 1.0 } else { 0.0 };
                sq += e * e;
                max = max.max(e.abs());
            }
        }
        let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
            - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
            + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
        let orthogonality_error = sq.sqrt();
        if orthogonality_error > ROTATION_TOLERANCE || (det - 1.0).abs() > ROTATION_TOLERANCE {
            return Err(IkError::NotARotation {
                orthogonality_error,
                det,
            });
        }
        Ok(ValidPose {
            r,
            p,
            orthogonality_max: max,
            orthogonality_error,
            det,
        })
    }

    /// The rotation block `R`, row-major.
    #[inline]
    pub fn rotation_rows(&self) -> &[[f64; 3]; 3] {
        &self.r
    }

    /// The translation `p`, metres.
    #[inline]
    pub fn translation_array(&self) -> &[f64; 3] {
        &self.p
    }

    /// The pose as a homogeneous matrix.
    pub fn matrix(&self) -> Matrix4<f64> {
        let (r, p) = (&self.r, &self.p);
        Matrix4::new(
            r[0][0], r[0][1], r[0][2], p[0], r[1][0], r[1][1], r[1][2], p[1], r[2][0], r[2][1],
            r[2][2], p[2], 0.0, 0.0, 0.0, 1.0,
        )
    }

    /// Largest entry of `|RᵀR − I|`.
    #[inline]
    pub fn orthogonality_max(&self) -> f64 {
        self.orthogonality_max
    }

    /// The error a solver needing `max |RᵀR − I| ≤ tol` reports for this pose.
    pub(crate) fn not_a_rotation(&self) -> IkError {
        IkError::NotARotation {
            orthogonality_error: self.orthogonality_error,
            det: self.det,
        }
    }
}

/// The rotation block of a homogeneous transform.
pub fn rotation(t: &Matrix4<f64>) -> Matrix3<f64> {
    t.fixed_view::<3, 3>(0, 0).into_owned()
}

/// The translation of a homogeneous transform.
pub fn translation(t: &Matrix4<f64>) -> Vector3<f64> {
    Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)])
}

/// The inverse of a rigid transform: `[Rᵀ, −Rᵀp]`.
pub fn inverse_rigid(t: &Matrix4<f64>) -> Matrix4<f64> {
    let r = rotation(t).transpose();
    let p = -(r * translation(t));
    let mut out = Matrix4::identity();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    out.fixed_view_mut::<3, 1>(0, 3).copy_from(&p);
    out
}

/// Rotation angle of `a`ᵀ`b`, radians, accurate for small angles.
pub fn rotation_angle_between(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let m = a.transpose() * b;
    let sin_half_vec = Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    );
    let s = 0.5 * sin_half_vec.norm();
    let c = 0.5 * (m.trace() - 1.0);
    // The verified solutions' case: atan(s/c) = s/c (1 − (s/c)²/3 + …), so below 1e-6 the
    // quotient is the angle to 1e-12 relative, without the atan2 call.
    if s < 1e-6 && c > 0.5 {
        return s / c;
    }
    s.atan2(c)
}

/// Wraps an angle to `[-π, π)`.
pub fn wrap_angle(x: f64) -> f64 {
    // Most angles are already in range: no division then (and the value is returned exactly).
    if (-std::f64::consts::PI..std::f64::consts::PI).contains(&x) {
        return x;
    }
    let two_pi = std::f64::consts::TAU;
    let y = (x + std::f64::consts::PI).rem_euclid(two_pi) - std::f64::consts::PI;
    if y >= std::f64::consts::PI {
        y - two_pi
    } else {
        y
    }
}

/// Verifies `q` through forward kinematics and builds a [`Solution`]: revolute joints
/// wrapped, errors measured, limits checked.
pub fn verify(
    robot: &dyn Kinematics,
    target: &Matrix4<f64>,
    mut q: Vec<f64>,
    iterations: usize,
    method: Method,
) -> Solution {
    let model = robot.model();
    for (x, joint) in q.iter_mut().zip(&model.joints) {
        if joint.kind == crate::model::JointKind::Revolute {
            *x = wrap_angle(*x);
            // A joint whose limits reach beyond ±π: report the representative inside them.
            if let Some(l) = joint.limits
                && !l.contains(*x)
                && let Some(inside) = (1..=3)
                    .flat_map(|k| {
                        [
                            *x + k as f64 * std::f64::consts::TAU,
                            *x - k as f64 * std::f64::consts::TAU,
                        ]
                    })
                    .find(|y| l.contains(*y))
            {
                *x = inside;
            }
        }
    }
    let t = robot.fk_unchecked(&q);
    let position_error = (translation(&t) - translation(target)).norm();
    let orientation_error = rotation_angle_between(&rotation(&t), &rotation(target));
    let within_limits = q
        .iter()
        .zip(&model.joints)
        .all(|(x, j)| j.limits.is_none_or(|l| l.contains(*x)));
    Solution {
        joints: q,
        position_error,
        orientation_error,
        iterations,
        method,
        within_limits,
        continuum: None,
    }
}
