//! Wrist orientation inverses: the double-universal-joint (DUJ) wrist of Table A.1 (offset `L`,
//! four solutions) and generic spherical (Euler) wrists such as the PUMA 560's (two solutions).
//!
//! Frames: `{F}` is the forearm frame of the `[ik]` section, `{H}` the last DH frame of the
//! wrist (Table A.1's `H`), "last" the robot's last frame (`{H}` times the optional `[tool]`
//! transform). All rotations are proper 3×3 matrices `F_R_H` (columns: the axes of `{H}`
//! expressed in `{F}`); angles are radians, wrapped to `[-π, π)`; lengths are metres.
//!
//! # The DUJ wrist (ERRATA, "DUJ wrist inverse")
//! From `F_R_H = [r_ij]`: `θ4 = atan2(r23 − r11, r13 + r21)` (computed in an equivalent,
//! better-conditioned form, see [`duj_principal`]);
//! `u = (r12, r22, r32 + 1)/|·|`; `s5c6 = u_x s4 − u_y c4`; `s6 = u_x c4 + u_y s4`;
//! `c6 = hypot(s5c6, u_z)`; `θ5 = atan2(s5c6, u_z)`; `θ6 = atan2(s6, c6)`. This is the
//! *principal* solution (`c5 c6 > 0`, `|θ5|, |θ6| < 90°`). The other three are its exact twin
//! `(θ4, θ5 + π, π − θ6)` (same `F_H_T`), and the reversed-offset pair `(θ4, θ5, θ6 + π)`,
//! `(θ4, θ5 + π, −θ6)`, which have the same rotation but the opposite offset vector
//! `F_P_H = −L u`. The offset vector needs no angles: `F_P_H = ±L·normalize(F_R_H ŷ + ẑ)` — the
//! bisector of the forearm's z axis and the hand's y axis ([`duj_offset_direction`]).
//!
//! The wrist is singular where `c5 c6 = 0` (θ5 or θ6 = ±90°, outside any physical DUJ wrist's
//! range): `θ4` is undefined there and [`duj_inverse`] returns [`IkError::Singular`] when
//! `c5 c6 <` [`DUJ_SINGULAR_C5C6`]. Accuracy degrades as `c5 c6 → 0` (ERRATA: 4e-12 rad at
//! 0.01 rad from θ6 = 90°); callers verify through forward kinematics.
//!
//! # Spherical wrists
//! [`SphericalWrist`] derives the wrist's Euler structure numerically from the robot's own
//! wrist chain (`Kinematics::wrist_unchecked`): the rotation is the product of exponentials
//! `F_R_last(q) = e^{[ω1] q_a} e^{[ω2] q_b} e^{[ω3] q_c} R0` with the joint axes `ωk` and `R0`
//! taken at `q = 0`, so any DH spelling (PUMA's ZYZ-like `(−90°, 90°, −90°)` twists, offsets,
//! reversed joints with coefficient −1, non-orthogonal axes) is handled without a hard-coded
//! Euler convention. The inverse is Paden–Kahan subproblem 2 followed by subproblem 1.

use crate::ik::geometric::subproblem::atan2;
use nalgebra::{Matrix3, Matrix4, Vector3};

use crate::ik::structure::{WristStructure, ik_structure};
use crate::ik::types::{IkError, wrap_angle};
use crate::model::{FixedTransform, RobotModel};
use crate::robot::Kinematics;

/// Below this value of `|c5 c6|` (= `sqrt((r32 + 1)/2)`) the DUJ wrist is treated as singular
/// (θ4 undefined) and [`duj_inverse`] returns [`IkError::Singular`].
pub const DUJ_SINGULAR_C5C6: f64 = 1e-7;

/// Below this `|sin|` of the angle between a spherical wrist's first and (rotated) third axis
/// the wrist is at its singularity (first and third axes aligned); the first angle is then
/// free and [`SphericalWrist::inverse`] uses the caller's hint for it.
pub const SPHERICAL_SINGULAR_SIN: f64 = 1e-12;

/// Which of the two wrist offset vectors a DUJ solution produces.
///
/// `Principal`: `F_P_H = +L u` with `u = normalize(F_R_H ŷ + ẑ)`, i.e. `c5 c6 > 0` (the
/// principal solution and its twin). `Reversed`: `F_P_H = −L u`, `c5 c6 < 0`. A spherical wrist
/// has a single class, reported as `Principal`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum OffsetClass {
    /// `c5 c6 > 0`, offset `+L u`.
    Principal,
    /// `c5 c6 < 0`, offset `−L u`.
    Reversed,
}

impl OffsetClass {
    /// Both classes, principal first.
    pub const BOTH: [OffsetClass; 2] = [OffsetClass::Principal, OffsetClass::Reversed];

    /// `+1` for `Principal`, `−1` for `Reversed`: the sign of `c5 c6` and of the offset.
    pub fn sign(self) -> f64 {
        match self {
            OffsetClass::Principal => 1.0,
            OffsetClass::Reversed => -1.0,
        }
    }
}

/// `|c5 c6|` from `F_R_H`: `sqrt((r32 + 1)/2)`, computed as `|F_R_H ŷ + ẑ| / 2` (accurate
/// near 0). Never NaN for a finite rotation.
pub fn duj_c5c6(f_r_h: &Matrix3<f64>) -> f64 {
    0.5 * Vector3::new(f_r_h[(0, 1)], f_r_h[(1, 1)], f_r_h[(2, 1)] + 1.0).norm()
}

/// The principal offset direction `u = normalize(F_R_H ŷ + ẑ)` (unit vector in `{F}`): the
/// DUJ wrist's offset is `F_P_H = L u` for the principal class and `−L u` for the reversed
/// one, for every wrist configuration reaching `F_R_H` (ERRATA's bisector identity).
///
/// Errors: [`IkError::Singular`] if `|c5 c6| <` [`DUJ_SINGULAR_C5C6`] (or the input is not
/// finite). The input is assumed to be a rotation: callers validate poses first.
#[inline]
pub fn duj_offset_direction(f_r_h: &Matrix3<f64>) -> Result<Vector3<f64>, IkError> {
    let v = Vector3::new(f_r_h[(0, 1)], f_r_h[(1, 1)], f_r_h[(2, 1)] + 1.0);
    let n = v.norm();
    if !n.is_finite() || 0.5 * n < DUJ_SINGULAR_C5C6 {
        return Err(IkError::Singular(format!(
            "DUJ wrist singularity: c5·c6 = {:.3e} (θ5 or θ6 at ±90°), θ4 undefined",
            0.5 * n
        )));
    }
    // One division, three products.
    Ok(v * (1.0 / n))
}

/// The principal DUJ solution `(θ4, θ5, θ6)` (radians, `|θ5|, |θ6| < 90°`) of `F_R_H`, by the
/// ERRATA's robust algorithm with one refinement: θ4 is taken from the Householder identity
/// `(c4, s4, 0) = (I − 2 u uᵀ) F_R_H ẑ` (the third column is `(c4, s4, 0) − 2 s6 u` and
/// `u·(c4, s4, 0) = s6`), algebraically equal to the ERRATA's `atan2(r23 − r11, r13 + r21)`
/// but accurate to `ε / (c5 c6)` instead of `ε / (c5 c6)²` near the wrist singularity (at
/// 1e-4 rad from θ6 = 90°: 1e-12 rad instead of 1.5e-9). Errors as [`duj_offset_direction`].
#[inline(always)]
pub fn duj_principal(f_r_h: &Matrix3<f64>) -> Result<[f64; 3], IkError> {
    let u = duj_offset_direction(f_r_h)?;
    let rz = Vector3::new(f_r_h[(0, 2)], f_r_h[(1, 2)], f_r_h[(2, 2)]);
    let e = rz - 2.0 * u.dot(&rz) * u;
    // `e` is the unit vector (c4, s4, 0) up to rounding (a reflection of the unit ẑ column),
    // so its normalised first two entries are c4, s4: no sin_cos of θ4. Both square roots
    // take entries of at most 1 (no overflow, so no hypot), and the inlinable atan2 is
    // within 4.5e-16 rad of the library's.
    let t4 = atan2(e.y, e.x);
    let h = (e.x * e.x + e.y * e.y).sqrt();
    let (c4, s4) = if h > 0.0 {
        let inv = 1.0 / h;
        (e.x * inv, e.y * inv)
    } else {
        (1.0, 0.0)
    };
    let s5c6 = u.x * s4 - u.y * c4;
    let s6 = u.x * c4 + u.y * s4;
    let c6 = (s5c6 * s5c6 + u.z * u.z).sqrt();
    let t5 = atan2(s5c6, u.z);
    let t6 = atan2(s6, c6);
    Ok([wrap_angle(t4), wrap_angle(t5), wrap_angle(t6)])
}

/// Below this `|cos θ6|` the DUJ wrist is at its true singularity for a known offset
/// direction: with `c6 = 0` the whole `F_H_T` is independent of θ5 (a continuum of
/// solutions), and [`duj_from_offset`] returns [`IkError::Singular`].
pub const DUJ_SINGULAR_C6: f64 = 1e-8;

/// The two DUJ solutions `(θ4, θ5, θ6)` (radians, wrapped) that reach `F_R_H` **and** put
/// the hand's origin at `F_P_H = L u`, for a unit offset direction `u` in `{F}` (the twin pair
/// `(θ4, θ5, θ6)`, `(θ4, θ5 + π, π − θ6)`, `cos θ6 ≥ 0` first).
///
/// Unlike [`duj_principal`] this needs no division by `c5 c6`, so it stays exact at
/// θ5 = ±90° (where `c5 c6 = 0` but the full robot is regular): with `F_R_H = [x_H y_H z_H]`
/// and `u = (K1, K2, c5 c6)` (Table A.1), `u·x_H = s5 c6`, `u·z_H = −s6` and
/// `z_H + 2 s6 u = (c4, s4, 0)` (identities of the printed `F_H_T`, since `|u| = 1`), so
/// `c6 = ±hypot(s5 c6, c5 c6)`, `θ5 = atan2(s5 c6 / c6, c5 c6 / c6)`, `θ4 = atan2(s4, c4)`.
///
/// The input `u` is normalised first. Errors: [`IkError::Singular`] when
/// `|c6| <` [`DUJ_SINGULAR_C6`] (θ6 = ±90°: θ5 is free, a continuum of solutions) or the
/// input is not finite / `u` is zero. The result reaches `F_R_H` only if `u` is an offset
/// direction compatible with it (`R ŷ = 2 (u·ẑ) u − ẑ`); callers verify by FK.
pub fn duj_from_offset(f_r_h: &Matrix3<f64>, u: &Vector3<f64>) -> Result<[[f64; 3]; 2], IkError> {
    check_finite(f_r_h)?;
    let n = u.norm();
    if !(n.is_finite() && n > 0.0) {
        return Err(IkError::Singular(format!(
            "DUJ wrist: offset direction ({}, {}, {}) is not a finite nonzero vector",
            u[0], u[1], u[2]
        )));
    }
    let u = u / n;
    let x_h = Vector3::new(f_r_h[(0, 0)], f_r_h[(1, 0)], f_r_h[(2, 0)]);
    let z_h = Vector3::new(f_r_h[(0, 2)], f_r_h[(1, 2)], f_r_h[(2, 2)]);
    let s5c6 = u.dot(&x_h);
    let c5c6 = u.z;
    let s6 = -u.dot(&z_h);
    let c6 = s5c6.hypot(c5c6);
    if c6 < DUJ_SINGULAR_C6 {
        return Err(IkError::Singular(format!(
            "DUJ wrist at θ6 = ±90° (|cos θ6| = {c6:.3e}): θ5 is free, the solutions form a continuum"
        )));
    }
    let e = z_h + 2.0 * s6 * u;
    let t4 = e.y.atan2(e.x);
    let t5 = s5c6.atan2(c5c6);
    let t6 = s6.atan2(c6);
    let w = |a: f64, b: f64, c: f64| [wrap_angle(a), wrap_angle(b), wrap_angle(c)];
    Ok([
        w(t4, t5, t6),
        w(t4, t5 + std::f64::consts::PI, std::f64::consts::PI - t6),
    ])
}

/// The two DUJ solutions of one offset class, built from the principal solution `p`:
/// principal class `[p, (θ4, θ5 + π, π − θ6)]` (the twin: identical `F_H_T`), reversed class
/// `[(θ4, θ5, θ6 + π), (θ4, θ5 + π, −θ6)]` (same rotation, offset `−F_P_H`). Angles wrapped.
pub fn duj_class_from_principal(p: &[f64; 3], class: OffsetClass) -> [[f64; 3]; 2] {
    use std::f64::consts::PI;
    let [t4, t5, t6] = *p;
    let w = |a: f64, b: f64, c: f64| [wrap_angle(a), wrap_angle(b), wrap_angle(c)];
    match class {
        OffsetClass::Principal => [w(t4, t5, t6), w(t4, t5 + PI, PI - t6)],
        OffsetClass::Reversed => [w(t4, t5, t6 + PI), w(t4, t5 + PI, -t6)],
    }
}

/// All four DUJ wrist solutions `(θ4, θ5, θ6)` (radians, wrapped to `[-π, π)`) reaching the
/// forearm→hand rotation `F_R_H` of Table A.1, in the order: principal, its twin, reversed,
/// reversed twin (see the module docs). Only the first lies inside ±90°.
///
/// Errors: [`IkError::Singular`] at the wrist singularity (`|c5 c6| <` [`DUJ_SINGULAR_C5C6`]);
/// [`IkError::NonFinitePose`] if an entry is not finite.
pub fn duj_inverse(f_r_h: &Matrix3<f64>) -> Result<[[f64; 3]; 4], IkError> {
    check_finite(f_r_h)?;
    let p = duj_principal(f_r_h)?;
    let [a, b] = duj_class_from_principal(&p, OffsetClass::Principal);
    let [c, d] = duj_class_from_principal(&p, OffsetClass::Reversed);
    Ok([a, b, c, d])
}

fn check_finite(r: &Matrix3<f64>) -> Result<(), IkError> {
    for row in 0..3 {
        for col in 0..3 {
            let value = r[(row, col)];
            if !value.is_finite() {
                return Err(IkError::NonFinitePose { row, col, value });
            }
        }
    }
    Ok(())
}

/// The DUJ offset vector `F_P_H = L (K1, K2, c5 c6)` for wrist angles `θ = (θ4, θ5, θ6)`
/// (Eq. 8's subtrahend; `K1 = c4 s6 + s4 s5 c6`, `K2 = s4 s6 − c4 s5 c6`), metres in `{F}`.
pub fn duj_offset(theta: &[f64; 3], l: f64) -> Vector3<f64> {
    let (s4, c4) = theta[0].sin_cos();
    let (s5, c5) = theta[1].sin_cos();
    let (s6, c6) = theta[2].sin_cos();
    let k1 = c4 * s6 + s4 * s5 * c6;
    let k2 = s4 * s6 - c4 * s5 * c6;
    l * Vector3::new(k1, k2, c5 * c6)
}

/// Table A.1's closed-form `F_H_T(θ4, θ5, θ6)` (printed form, correct per ERRATA), offset
/// `l` metres. Used by the whole-robot closed forms; tests check it against the DH chain.
pub fn duj_forward(theta: &[f64; 3], l: f64) -> Matrix4<f64> {
    let (s4, c4) = theta[0].sin_cos();
    let (s5, c5) = theta[1].sin_cos();
    let (s6, c6) = theta[2].sin_cos();
    let k1 = c4 * s6 + s4 * s5 * c6;
    let k2 = s4 * s6 - c4 * s5 * c6;
    Matrix4::new(
        2.0 * s5 * c6 * k1 - s4,
        2.0 * c5 * c6 * k1,
        -2.0 * s6 * k1 + c4,
        l * k1,
        2.0 * s5 * c6 * k2 + c4,
        2.0 * c5 * c6 * k2,
        -2.0 * s6 * k2 + s4,
        l * k2,
        2.0 * s5 * c5 * c6 * c6,
        2.0 * c5 * c5 * c6 * c6 - 1.0,
        -2.0 * c5 * s6 * c6,
        l * c5 * c6,
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// One wrist solution: joint values for [`WristGeometry::joints`] (radians, wrapped) and the
/// offset class it belongs to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WristSolution {
    /// Values of the three wrist joints, in the order of [`WristGeometry::joints`].
    pub angles: [f64; 3],
    /// Offset class (always `Principal` for a spherical wrist).
    pub class: OffsetClass,
}

/// Rotation and translation of a fixed transform.
fn fixed_parts(t: &FixedTransform) -> (Matrix3<f64>, Vector3<f64>) {
    let r = &t.rotation;
    (
        Matrix3::new(
            r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
        ),
        Vector3::new(t.translation[0], t.translation[1], t.translation[2]),
    )
}

/// A DUJ wrist as it sits in a robot: Table A.1 rows, offset `L`, optional tool transform.
#[derive(Clone, Debug, PartialEq)]
pub struct DujWrist {
    /// Joint-vector indices of θ4, θ5, θ6.
    pub joints: [usize; 3],
    /// Wrist offset `L`, metres.
    pub offset: f64,
    /// The `[tool]` transform `H_T_last` (rotation, translation in `{H}`), if any.
    pub tool: Option<(Matrix3<f64>, Vector3<f64>)>,
}

impl DujWrist {
    /// `F_R_H` from the commanded `F_R_last` (strips the tool rotation).
    pub fn hand_rotation(&self, f_r_last: &Matrix3<f64>) -> Matrix3<f64> {
        match &self.tool {
            Some((r, _)) => f_r_last * r.transpose(),
            None => *f_r_last,
        }
    }

    /// `F_P_last` (metres, in `{F}`) of every wrist solution of offset class `class` reaching
    /// `F_R_last`: `σ L u + F_R_H p_tool`. Errors at the wrist singularity.
    pub fn offset_vector(
        &self,
        f_r_last: &Matrix3<f64>,
        class: OffsetClass,
    ) -> Result<Vector3<f64>, IkError> {
        let f_r_h = self.hand_rotation(f_r_last);
        let mut p = class.sign() * self.offset * duj_offset_direction(&f_r_h)?;
        if let Some((_, t)) = &self.tool {
            p += f_r_h * t;
        }
        Ok(p)
    }
}

/// A spherical wrist in Euler (product-of-exponentials) form, derived from the robot's wrist
/// chain: `F_R_last(q) = e^{[ω1] q1} e^{[ω2] q2} e^{[ω3] q3} R0` for the wrist joints in chain
/// order, and `F_P_last(q) = F_R_last(q) · c` with a constant `c` (the wrist centre is the
/// forearm origin; `c` is the last frame's origin seen from it, in the last frame).
#[derive(Clone, Debug, PartialEq)]
pub struct SphericalWrist {
    /// Joint-vector indices of the three wrist joints, in chain order.
    pub joints: [usize; 3],
    /// Unit joint axes at `q = 0`, in `{F}` (signs include the DH coefficient).
    pub axes: [Vector3<f64>; 3],
    /// `F_R_last` at `q = 0`.
    pub r0: Matrix3<f64>,
    /// `last_R_F · F_P_last`, constant, metres.
    pub centre_offset: Vector3<f64>,
}

/// The solutions of a spherical wrist for one orientation.
#[derive(Clone, Debug, PartialEq)]
pub struct SphericalWristSet {
    /// Joint values in chain order, radians, wrapped (1 or 2 entries, 2 generically; 0 only
    /// for an oblique wrist that cannot reach the orientation, which is an error instead).
    pub solutions: Vec<[f64; 3]>,
    /// The first and third axes are aligned: the solution set is a one-parameter family and
    /// the first angle was set to the caller's hint.
    pub singular: bool,
}

fn rotation_about(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(*axis), angle).into_inner()
}

/// Paden–Kahan subproblem 1: the angle `θ` with `e^{[ω] θ} p = q` (least squares in the plane
/// ⊥ ω); `None` if `p` is (nearly) parallel to `ω`.
fn subproblem1(w: &Vector3<f64>, p: &Vector3<f64>, q: &Vector3<f64>) -> Option<f64> {
    let pp = p - w * w.dot(p);
    let qq = q - w * w.dot(q);
    if pp.norm() < SPHERICAL_SINGULAR_SIN || qq.norm() < SPHERICAL_SINGULAR_SIN {
        return None;
    }
    Some(w.dot(&pp.cross(&qq)).atan2(pp.dot(&qq)))
}

impl SphericalWrist {
    /// Derives the wrist from `robot`'s wrist chain (`wrist_unchecked`), after checking the
    /// DH structure ([`crate::ik::structure`]). Errors: [`IkError::Unsupported`] if the robot
    /// has no `[ik]` section or its wrist is not a spherical wrist.
    pub fn from_robot(robot: &dyn Kinematics) -> Result<Self, IkError> {
        let joints = match ik_structure(robot.model()).map_err(IkError::Unsupported)? {
            Some(s) => match s.wrist {
                WristStructure::Spherical { joints } => joints,
                WristStructure::Duj { .. } => {
                    return Err(IkError::Unsupported(format!(
                        "robot `{}` has a DUJ wrist, not a spherical one",
                        robot.name()
                    )));
                }
            },
            None => return Err(no_ik(robot.model())),
        };
        let n = robot.dof();
        let chain = |q: &[f64]| robot.wrist_unchecked(q).ok_or_else(|| no_ik(robot.model()));
        let q0 = vec![0.0; n];
        let t0 = chain(&q0)?;
        let r0 = t0.fixed_view::<3, 3>(0, 0).into_owned();
        let p0 = Vector3::new(t0[(0, 3)], t0[(1, 3)], t0[(2, 3)]);
        let mut axes = [Vector3::zeros(); 3];
        for (k, &j) in joints.iter().enumerate() {
            let mut q = q0.clone();
            q[j] = std::f64::consts::FRAC_PI_2;
            let t = chain(&q)?;
            let rk = t.fixed_view::<3, 3>(0, 0) * r0.transpose();
            // e^{[ω] π/2} = I + [ω] + [ω]²: the skew part is [ω].
            let w = 0.5
                * Vector3::new(
                    rk[(2, 1)] - rk[(1, 2)],
                    rk[(0, 2)] - rk[(2, 0)],
                    rk[(1, 0)] - rk[(0, 1)],
                );
            let norm = w.norm();
            if (norm - 1.0).abs() > 1e-9 {
                return Err(IkError::Unsupported(format!(
                    "spherical wrist: joint `{}` does not rotate about a fixed axis with unit rate",
                    robot.model().joints[j].name
                )));
            }
            axes[k] = w / norm;
        }
        Ok(SphericalWrist {
            joints,
            axes,
            r0,
            centre_offset: r0.transpose() * p0,
        })
    }

    /// All wrist solutions (joint values in chain order, radians, wrapped) reaching the
    /// forearm→last rotation `F_R_last`. At the singularity (first and third axes aligned)
    /// the first angle is set to `free_hint` and `singular` is set.
    ///
    /// Errors: [`IkError::Unreachable`] if the orientation is outside an oblique wrist's
    /// reach (never for orthogonal axes); [`IkError::NonFinitePose`] for non-finite input.
    pub fn inverse(
        &self,
        f_r_last: &Matrix3<f64>,
        free_hint: f64,
    ) -> Result<SphericalWristSet, IkError> {
        check_finite(f_r_last)?;
        let [w1, w2, w3] = self.axes;
        let g = f_r_last * self.r0.transpose();
        // Subproblem 2: c = e^{[ω2] y} ω3 = e^{−[ω1] x} g ω3.
        let p = w3;
        let q = g * w3;
        let k = w1.dot(&w2);
        let det = 1.0 - k * k;
        let a = (w1.dot(&q) - k * w2.dot(&p)) / det;
        let b = (w2.dot(&p) - k * w1.dot(&q)) / det;
        let n = w1.cross(&w2);
        let n2 = n.norm_squared();
        let g2 = (p.norm_squared() - a * a - b * b - 2.0 * a * b * k) / n2;
        if g2 < -1e-9 {
            return Err(IkError::Unreachable {
                reason: format!(
                    "orientation outside the spherical wrist's reach (subproblem 2 discriminant {g2:.3e})"
                ),
            });
        }
        let gamma = g2.max(0.0).sqrt();
        let candidates: &[f64] = if gamma == 0.0 { &[0.0] } else { &[1.0, -1.0] };
        let mut solutions = Vec::with_capacity(2);
        let mut singular = false;
        for &sign in candidates {
            let c = w1 * a + w2 * b + n * (sign * gamma);
            let y = subproblem1(&w2, &p, &c).unwrap_or(0.0);
            let x = match subproblem1(&w1, &c, &q) {
                Some(x) => x,
                None => {
                    singular = true;
                    free_hint
                }
            };
            let m = rotation_about(&w2, -y) * rotation_about(&w1, -x) * g;
            // A reference vector ⊥ ω3.
            let v = if w3.x.abs() < 0.9 {
                w3.cross(&Vector3::x())
            } else {
                w3.cross(&Vector3::y())
            }
            .normalize();
            let z = subproblem1(&w3, &v, &(m * v)).unwrap_or(0.0);
            let s = [wrap_angle(x), wrap_angle(y), wrap_angle(z)];
            if singular && !solutions.is_empty() {
                // Both branches of the family share the free angle; keep them only if distinct.
                if solutions.iter().any(|t: &[f64; 3]| same_angles(t, &s)) {
                    continue;
                }
            }
            solutions.push(s);
        }
        Ok(SphericalWristSet {
            solutions,
            singular,
        })
    }
}

fn same_angles(a: &[f64; 3], b: &[f64; 3]) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| wrap_angle(x - y).abs() < 1e-12)
}

fn no_ik(model: &RobotModel) -> IkError {
    IkError::Unsupported(format!(
        "robot `{}` has no [ik] section (arm/wrist split)",
        model.name
    ))
}

/// The wrist of a robot, as its `[ik]` section names it.
#[derive(Clone, Debug, PartialEq)]
pub enum WristGeometry {
    /// Table A.1's DUJ wrist.
    Duj(DujWrist),
    /// A spherical wrist.
    Spherical(SphericalWrist),
}

impl WristGeometry {
    /// Reads the wrist of `robot` (checking its DH structure). Errors:
    /// [`IkError::Unsupported`] without an `[ik]` section or with a structure mismatch.
    pub fn from_robot(robot: &dyn Kinematics) -> Result<Self, IkError> {
        let model = robot.model();
        let structure = ik_structure(model)
            .map_err(IkError::Unsupported)?
            .ok_or_else(|| no_ik(model))?;
        match structure.wrist {
            WristStructure::Duj { joints, offset } => Ok(WristGeometry::Duj(DujWrist {
                joints,
                offset,
                tool: model.tool.as_ref().map(fixed_parts),
            })),
            WristStructure::Spherical { .. } => {
                Ok(WristGeometry::Spherical(SphericalWrist::from_robot(robot)?))
            }
        }
    }

    /// Joint-vector indices of the wrist's three joints, in the order of
    /// [`WristSolution::angles`] (DUJ: θ4, θ5, θ6; spherical: chain order).
    pub fn joints(&self) -> [usize; 3] {
        match self {
            WristGeometry::Duj(w) => w.joints,
            WristGeometry::Spherical(w) => w.joints,
        }
    }

    /// The offset classes this wrist has: both for the DUJ wrist, `[Principal]` for a
    /// spherical wrist.
    pub fn classes(&self) -> &'static [OffsetClass] {
        match self {
            WristGeometry::Duj(_) => &OffsetClass::BOTH,
            WristGeometry::Spherical(_) => &[OffsetClass::Principal],
        }
    }

    /// `F_P_last` (metres, in `{F}`) shared by every wrist solution of `class` that reaches
    /// the commanded `F_R_last`: for the DUJ wrist `σ L normalize(F_R_H ŷ + ẑ)` (+ tool), for
    /// a spherical wrist `F_R_last · c`. This is what the iterative method subtracts:
    /// `B_P_F = B_P_last − B_R_F · F_P_last`.
    pub fn offset_vector(
        &self,
        f_r_last: &Matrix3<f64>,
        class: OffsetClass,
    ) -> Result<Vector3<f64>, IkError> {
        match self {
            WristGeometry::Duj(w) => w.offset_vector(f_r_last, class),
            WristGeometry::Spherical(w) => Ok(f_r_last * w.centre_offset),
        }
    }

    /// The wrist solutions of one offset class (DUJ: 2; spherical: 1–2) reaching `F_R_last`.
    pub fn solve_class(
        &self,
        f_r_last: &Matrix3<f64>,
        class: OffsetClass,
    ) -> Result<Vec<WristSolution>, IkError> {
        match self {
            WristGeometry::Duj(w) => {
                let f_r_h = w.hand_rotation(f_r_last);
                check_finite(&f_r_h)?;
                let p = duj_principal(&f_r_h)?;
                Ok(duj_class_from_principal(&p, class)
                    .into_iter()
                    .map(|angles| WristSolution { angles, class })
                    .collect())
            }
            WristGeometry::Spherical(w) => Ok(w
                .inverse(f_r_last, 0.0)?
                .solutions
                .into_iter()
                .map(|angles| WristSolution {
                    angles,
                    class: OffsetClass::Principal,
                })
                .collect()),
        }
    }

    /// Calls `visit` with each of [`WristGeometry::solve_class`]'s solutions, in its order,
    /// without building the vector; same errors.
    pub fn visit_class(
        &self,
        f_r_last: &Matrix3<f64>,
        class: OffsetClass,
        visit: &mut dyn FnMut([f64; 3]),
    ) -> Result<(), IkError> {
        match self {
            WristGeometry::Duj(w) => {
                let f_r_h = w.hand_rotation(f_r_last);
                check_finite(&f_r_h)?;
                let p = duj_principal(&f_r_h)?;
                for angles in duj_class_from_principal(&p, class) {
                    visit(angles);
                }
            }
            WristGeometry::Spherical(_) => {
                for s in self.solve_class(f_r_last, class)? {
                    visit(s.angles);
                }
            }
        }
        Ok(())
    }

    /// The first of [`WristGeometry::solve_class`]'s solutions (the same angles), without
    /// building the others; same errors.
    pub fn first_of_class(
        &self,
        f_r_last: &Matrix3<f64>,
        class: OffsetClass,
    ) -> Result<Option<[f64; 3]>, IkError> {
        match self {
            WristGeometry::Duj(w) => {
                let f_r_h = w.hand_rotation(f_r_last);
                check_finite(&f_r_h)?;
                let p = duj_principal(&f_r_h)?;
                Ok(Some(duj_class_from_principal(&p, class)[0]))
            }
            WristGeometry::Spherical(_) => {
                Ok(self.solve_class(f_r_last, class)?.first().map(|s| s.angles))
            }
        }
    }

    /// The two DUJ wrist solutions reaching `F_R_last` with the hand frame `{H}`'s origin at
    /// `F_P_H = L u` (`u` a unit vector in `{F}`; the `[tool]` is stripped from `F_R_last`);
    /// see [`duj_from_offset`]. The class is that of `sign(c5 c6) = sign(u_z)` (`Principal`
    /// at `u_z = 0`). Errors: [`IkError::Singular`] at θ6 = ±90°; [`IkError::Unsupported`]
    /// for a spherical wrist (it has no offset).
    pub fn solve_with_offset(
        &self,
        f_r_last: &Matrix3<f64>,
        u: &Vector3<f64>,
    ) -> Result<[WristSolution; 2], IkError> {
        match self {
            WristGeometry::Duj(w) => {
                let f_r_h = w.hand_rotation(f_r_last);
                let class = if u.z < 0.0 {
                    OffsetClass::Reversed
                } else {
                    OffsetClass::Principal
                };
                let [a, b] = duj_from_offset(&f_r_h, u)?;
                Ok([
                    WristSolution { angles: a, class },
                    WristSolution { angles: b, class },
                ])
            }
            WristGeometry::Spherical(_) => Err(IkError::Unsupported(
                "a spherical wrist has no offset direction".into(),
            )),
        }
    }

    /// Every wrist solution reaching `F_R_last` (DUJ: 4, principal class first; spherical:
    /// 1–2). Errors: [`IkError::Singular`] at a DUJ wrist singularity.
    pub fn solve(&self, f_r_last: &Matrix3<f64>) -> Result<Vec<WristSolution>, IkError> {
        let mut out = Vec::with_capacity(4);
        for &class in self.classes() {
            out.extend(self.solve_class(f_r_last, class)?);
        }
        Ok(out)
    }

    /// Writes wrist joint values (order of [`WristGeometry::joints`]) into a joint vector.
    pub fn scatter(&self, angles: &[f64; 3], q: &mut [f64]) {
        for (&j, &a) in self.joints().iter().zip(angles) {
            q[j] = a;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_of_class_is_the_first_solution() {
        let robot = crate::test_support::robot("articulated-duj");
        let w = WristGeometry::from_robot(&robot).unwrap();
        for k in 0..50 {
            let x = 0.37 * k as f64;
            let r = nalgebra::Rotation3::from_euler_angles(x.sin(), 0.7 * x.cos(), x).into_inner();
            for class in w.classes().iter().copied() {
                let all = w.solve_class(&r, class);
                let first = w.first_of_class(&r, class);
                match (all, first) {
                    (Ok(all), Ok(first)) => assert_eq!(first, all.first().map(|s| s.angles)),
                    (Err(a), Err(b)) => assert_eq!(a, b),
                    (a, b) => panic!("{a:?} vs {b:?}"),
                }
            }
        }
    }
    use crate::ik::types::{rotation, rotation_angle_between, translation};
    use crate::test_support::{lcg, robot};

    #[test]
    fn duj_from_offset_recovers_the_angles_at_theta5_90() {
        use std::f64::consts::FRAC_PI_2;
        let mut s = 11;
        for i in 0..400 {
            let mut t = [3.0 * lcg(&mut s), 3.0 * lcg(&mut s), 1.4 * lcg(&mut s)];
            // Every other sample exactly at θ5 = ±90° (c5 c6 = 0, where duj_principal fails).
            if i % 2 == 0 {
                t[1] = if i % 4 == 0 { FRAC_PI_2 } else { -FRAC_PI_2 };
            }
            let f = duj_forward(&t, 0.041);
            let u = duj_offset(&t, 0.041) / 0.041;
            let sols = duj_from_offset(&rotation(&f), &u).unwrap();
            let same = |a: &[f64; 3]| (0..3).all(|k| wrap_angle(a[k] - t[k]).abs() < 1e-12);
            assert!(sols.iter().any(same), "{t:?}: {sols:?}");
            for a in &sols {
                let g = duj_forward(a, 0.041);
                assert!((g - f).abs().max() < 1e-13, "{t:?} -> {a:?}");
            }
        }
        // θ6 = 90°: θ5 is free, reported as singular.
        let t = [0.3, 0.2, FRAC_PI_2];
        let f = duj_forward(&t, 0.041);
        let u = duj_offset(&t, 0.041) / 0.041;
        assert!(matches!(
            duj_from_offset(&rotation(&f), &u),
            Err(IkError::Singular(_))
        ));
    }

    #[test]
    fn duj_forward_matches_dh_chain() {
        let wrist = robot("duj-wrist");
        let mut s = 7;
        for _ in 0..200 {
            let t = [3.0 * lcg(&mut s), 3.0 * lcg(&mut s), 3.0 * lcg(&mut s)];
            let a = duj_forward(&t, 0.041);
            let b = wrist.fk_unchecked(&t);
            assert!((a - b).abs().max() < 1e-14, "{t:?}");
            let p = duj_offset(&t, 0.041);
            assert!((p - translation(&b)).norm() < 1e-15);
        }
    }

    #[test]
    fn duj_inverse_gives_four_exact_solutions_with_two_offsets() {
        let wrist = robot("duj-wrist");
        let mut s = 11;
        let limit = 50f64.to_radians();
        for _ in 0..2000 {
            let t = [
                std::f64::consts::PI * lcg(&mut s),
                limit * lcg(&mut s),
                limit * lcg(&mut s),
            ];
            let target = wrist.fk_unchecked(&t);
            let r = rotation(&target);
            let sols = duj_inverse(&r).unwrap();
            // The generating configuration is the principal one (|θ5|, |θ6| < 90°).
            for k in 0..3 {
                assert!(
                    wrap_angle(sols[0][k] - t[k]).abs() < 1e-13,
                    "{t:?} {:?}",
                    sols[0]
                );
            }
            let p0 = translation(&target);
            for (i, sol) in sols.iter().enumerate() {
                let fk = wrist.fk_unchecked(sol);
                assert!(rotation_angle_between(&rotation(&fk), &r) < 1e-14);
                let expected = if i < 2 { p0 } else { -p0 };
                assert!((translation(&fk) - expected).norm() < 1e-15, "solution {i}");
            }
            // Bisector identity.
            let u = duj_offset_direction(&r).unwrap();
            assert!((0.041 * u - p0).norm() < 1e-15);
        }
    }

    #[test]
    fn duj_inverse_beyond_fifty_degrees_and_at_theta4_pi() {
        let wrist = robot("duj-wrist");
        for t in [
            [std::f64::consts::PI, 0.3, -0.2],
            [-std::f64::consts::PI, 1.4, 1.45],
            [0.0, 0.0, 0.0],
            [2.0, -1.5, 0.01],
        ] {
            let r = rotation(&wrist.fk_unchecked(&t));
            let sols = duj_inverse(&r).unwrap();
            for sol in &sols {
                let fk = wrist.fk_unchecked(sol);
                assert!(rotation_angle_between(&rotation(&fk), &r) < 1e-12, "{t:?}");
            }
        }
    }

    /// θ4 against the ERRATA's printed-identity form away from the singularity, and the
    /// accuracy near it (the ERRATA form loses 1.5e-9 rad at 1e-4 rad from θ6 = 90°).
    #[test]
    fn duj_theta4_matches_errata_form_and_is_accurate_near_singularity() {
        let wrist = robot("duj-wrist");
        let mut s = 21;
        for _ in 0..500 {
            let t = [3.0 * lcg(&mut s), 1.2 * lcg(&mut s), 1.2 * lcg(&mut s)];
            let r = rotation(&wrist.fk_unchecked(&t));
            let errata = (r[(1, 2)] - r[(0, 0)]).atan2(r[(0, 2)] + r[(1, 0)]);
            let p = duj_principal(&r).unwrap();
            assert!(wrap_angle(p[0] - errata).abs() < 1e-12, "{t:?}");
        }
        for d in [1e-3, 1e-4, 1e-5] {
            let t = [0.7, 0.3, std::f64::consts::FRAC_PI_2 - d];
            let r = rotation(&wrist.fk_unchecked(&t));
            let p = duj_principal(&r).unwrap();
            let fk = rotation(&wrist.fk_unchecked(&p));
            assert!(
                (p[0] - t[0]).abs() < 1e-10,
                "d = {d}: θ4 error {}",
                p[0] - t[0]
            );
            assert!(rotation_angle_between(&fk, &r) < 1e-10, "d = {d}");
        }
    }

    #[test]
    fn duj_singularity_is_reported_not_nan() {
        let wrist = robot("duj-wrist");
        for t in [
            [0.3, 0.2, std::f64::consts::FRAC_PI_2],
            [0.3, -std::f64::consts::FRAC_PI_2, 0.1],
        ] {
            let r = rotation(&wrist.fk_unchecked(&t));
            assert!(
                matches!(duj_inverse(&r), Err(IkError::Singular(_))),
                "{t:?}"
            );
        }
        let mut r = Matrix3::identity();
        r[(0, 0)] = f64::NAN;
        assert!(matches!(
            duj_inverse(&r),
            Err(IkError::NonFinitePose { .. })
        ));
    }

    #[test]
    fn puma_spherical_wrist_two_solutions() {
        let puma = robot("puma560");
        let wrist = SphericalWrist::from_robot(&puma).unwrap();
        assert_eq!(wrist.joints, [3, 4, 5]);
        assert!(wrist.centre_offset.norm() < 1e-15);
        let mut s = 3;
        for _ in 0..500 {
            let q: Vec<f64> = (0..6).map(|_| 3.0 * lcg(&mut s)).collect();
            let f_r = rotation(&puma.wrist_unchecked(&q).unwrap());
            let set = wrist.inverse(&f_r, 0.0).unwrap();
            assert!(!set.singular);
            assert_eq!(set.solutions.len(), 2);
            let mut found = false;
            for sol in &set.solutions {
                let mut qq = q.clone();
                qq[3..6].copy_from_slice(sol);
                let r2 = rotation(&puma.wrist_unchecked(&qq).unwrap());
                assert!(rotation_angle_between(&r2, &f_r) < 1e-12);
                found |= (0..3).all(|k| wrap_angle(sol[k] - q[3 + k]).abs() < 1e-9);
            }
            assert!(found, "generating wrist angles not found for {q:?}");
        }
    }

    #[test]
    fn puma_wrist_singularity_uses_hint() {
        let puma = robot("puma560");
        let wrist = SphericalWrist::from_robot(&puma).unwrap();
        let q = [0.0, 0.0, 0.0, 0.4, 0.0, -0.3];
        let f_r = rotation(&puma.wrist_unchecked(&q).unwrap());
        let set = wrist.inverse(&f_r, 0.25).unwrap();
        assert!(set.singular);
        for sol in &set.solutions {
            assert!((sol[0] - 0.25).abs() < 1e-15);
            let mut qq = q.to_vec();
            qq[3..6].copy_from_slice(sol);
            let r2 = rotation(&puma.wrist_unchecked(&qq).unwrap());
            assert!(rotation_angle_between(&r2, &f_r) < 1e-12);
        }
    }

    #[test]
    fn geometry_offsets_follow_bisector_identity() {
        let robot = robot("articulated-duj");
        let g = WristGeometry::from_robot(&robot).unwrap();
        let mut s = 5;
        for _ in 0..200 {
            let q: Vec<f64> = (0..6)
                .map(|i| {
                    if i >= 4 {
                        0.8 * lcg(&mut s)
                    } else {
                        3.0 * lcg(&mut s)
                    }
                })
                .collect();
            let t = robot.wrist_unchecked(&q).unwrap();
            let r = rotation(&t);
            let p = g.offset_vector(&r, OffsetClass::Principal).unwrap();
            assert!((p - translation(&t)).norm() < 1e-15);
            let sols = g.solve(&r).unwrap();
            assert_eq!(sols.len(), 4);
            for sol in &sols {
                let mut qq = q.clone();
                g.scatter(&sol.angles, &mut qq);
                let t2 = robot.wrist_unchecked(&qq).unwrap();
                let expect = g.offset_vector(&r, sol.class).unwrap();
                assert!((translation(&t2) - expect).norm() < 1e-14);
                assert!(rotation_angle_between(&rotation(&t2), &r) < 1e-13);
            }
        }
    }
}
