//! The Paden–Kahan subproblems, numbered as in IK-Geo (Elias & Wen, 2022), each returning every
//! real solution and saying how it was obtained.
//!
//! Conventions: `rot(k, θ)` is the right-handed rotation by `θ` radians about the unit axis `k`
//! (Rodrigues); vectors are in one common frame, lengths in metres (any consistent unit works:
//! every tolerance below is relative to the sizes of the inputs). Angles are returned as
//! [`Angle`] (cosine and sine), so the solvers chain them without trigonometric calls;
//! [`Angle::radians`] gives the angle in `[-π, π)`.
//!
//! Degenerate inputs never produce NaN: a vector on the rotation axis, or an axis parallel to
//! the projection direction, gives a [`Quality::Continuum`] answer (every angle is equally
//! good; the returned representative is `θ = 0`). A discriminant within
//! [`DOUBLE_ROOT_TOL`] of zero (relative to the inputs' scale) is reported as one
//! [`Quality::DoubleRoot`], never dropped.

use super::vec3::{V3, add, cross, dot, norm, norm2, scale, sub};

/// Relative size below which a vector's component perpendicular to an axis counts as zero
/// (the vector lies on the axis, so the rotation leaves it fixed: a continuum).
pub const CONTINUUM_TOL: f64 = 1e-12;

/// Relative size within which `|cos| = 1` (a tangency) counts as a double root. About 450 ulps
/// of the inputs' scale: rounding in the pose and the earlier subproblems of a chain is
/// larger than one ulp, and a tangency must come back as one root, not two nearly equal
/// roots or none.
pub const DOUBLE_ROOT_TOL: f64 = 1e-13;

/// Relative shortfall ([`Roots::excess`], [`Sp2::excess`]) up to which the solvers still try
/// a [`Quality::LeastSquares`] tangent point: a pose on a singular boundary (stretched elbow,
/// tangent cones) can land just outside by more than [`DOUBLE_ROOT_TOL`] when the form's
/// parallel axes are parallel only to tolerance; the forward-kinematics check then decides.
pub const NEAR_TANGENT_TOL: f64 = 1e-9;

/// Relative residual below which an answer is reported [`Quality::Exact`] rather than
/// [`Quality::LeastSquares`] (informational: the solvers verify by forward kinematics).
pub const EXACT_TOL: f64 = 1e-10;

/// An angle stored as its cosine and sine (a unit vector of the plane).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Angle {
    /// `cos θ`.
    pub cos: f64,
    /// `sin θ`.
    pub sin: f64,
}

impl Angle {
    /// `θ = 0`.
    pub const ZERO: Angle = Angle { cos: 1.0, sin: 0.0 };

    /// [`Angle::radians`], taken from a sibling angle `prev` (whose radians are `prev_rad`)
    /// when the two are `θ + π` or `−θ` of each other to 1e-15 per component (as a wrist flip
    /// makes them), saving an `atan2`; the result is then within ~2e-15 rad of `radians()`.
    #[inline(always)]
    pub(crate) fn radians_from(self, prev: Angle, prev_rad: f64) -> f64 {
        const T: f64 = 1e-15;
        use core::f64::consts::{PI, TAU};
        if (self.sin + prev.sin).abs() <= T {
            if (self.cos + prev.cos).abs() <= T {
                let a = prev_rad + PI;
                return if a >= PI { a - TAU } else { a };
            }
            if (self.cos - prev.cos).abs() <= T {
                let a = -prev_rad;
                return if a >= PI { -PI } else { a };
            }
        }
        self.radians()
    }

    /// The angle `theta` (radians).
    #[inline]
    pub fn from_radians(theta: f64) -> Angle {
        let (sin, cos) = theta.sin_cos();
        Angle { cos, sin }
    }

    /// The angle in radians, wrapped to `[-π, π)` (within 2 ulps of `sin.atan2(cos)`, see
    /// [`atan2`]).
    #[inline]
    pub fn radians(self) -> f64 {
        let a = atan2(self.sin, self.cos);
        if a >= core::f64::consts::PI {
            -core::f64::consts::PI
        } else {
            a
        }
    }
}

impl core::ops::Neg for Angle {
    type Output = Angle;
    /// `−θ`.
    #[inline(always)]
    fn neg(self) -> Angle {
        Angle {
            cos: self.cos,
            sin: -self.sin,
        }
    }
}

impl core::ops::Add for Angle {
    type Output = Angle;
    /// `θ + φ`.
    #[inline(always)]
    fn add(self, o: Angle) -> Angle {
        Angle {
            cos: self.cos * o.cos - self.sin * o.sin,
            sin: self.sin * o.cos + self.cos * o.sin,
        }
    }
}

impl core::ops::Sub for Angle {
    type Output = Angle;
    /// `θ − φ`.
    #[inline(always)]
    fn sub(self, o: Angle) -> Angle {
        self + (-o)
    }
}

/// `atan2(y, x)` in `[-π, π]`, inlinable: within a few times 1e-16 radians of
/// [`f64::atan2`] for finite inputs (tested against it), faster because the solvers' many
/// independent calls overlap instead of each going through the C library.
///
/// Reduction: `t = min/max(|x|, |y|) ∈ [0, 1]`, then `atan t = atan c_k + atan u` with
/// `u = (t − c_k)/(1 + t c_k)`, `c_k = tan((2k+1)π/32)` for the quarter of `[0, π/4]` holding
/// `atan t`, so `|u| ≤ tan(π/32) < 0.0985` and the Taylor series to `u¹⁵` is exact to
/// 1e-19. Both zero (or a non-finite input) defers to [`f64::atan2`].
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    const C: [f64; 4] = [
        0.09849140335716425,
        0.3033466836073424,
        0.5345111359507916,
        0.8206787908286602,
    ];
    // atan(C[k]), correctly rounded (≈ (2k+1)π/32).
    const BASE: [f64; 4] = [
        0.09817477042468103,
        0.2945243112740431,
        0.4908738521234052,
        0.6872233929727672,
    ];
    let ax = x.abs();
    let ay = y.abs();
    let swap = ay > ax;
    let (num, den) = if swap { (ax, ay) } else { (ay, ax) };
    // num/den is in [0, 1]; pick the quarter by comparing num with tan(kπ/16) · den.
    let k = usize::from(num > 0.198912367379658 * den)
        + usize::from(num > 0.41421356237309503 * den)
        + usize::from(num > 0.6681786379192989 * den);
    let c = C[k];
    let u = (num - c * den) / (den + c * num);
    // Both zero (0/0), an infinite entry (∞/∞, as c > 0) or a NaN make `u` NaN: one test
    // instead of classifying `den` (which compiles to a dozen integer instructions).
    if u.is_nan() {
        return y.atan2(x);
    }
    let z = u * u;
    let poly = -1.0 / 3.0
        + z * (1.0 / 5.0
            + z * (-1.0 / 7.0
                + z * (1.0 / 9.0 + z * (-1.0 / 11.0 + z * (1.0 / 13.0 - z * (1.0 / 15.0))))));
    let mut a = BASE[k] + (u + u * z * poly);
    if swap {
        a = core::f64::consts::FRAC_PI_2 - a;
    }
    if x < 0.0 {
        a = core::f64::consts::PI - a;
    }
    if y < 0.0 { -a } else { a }
}

/// How a subproblem answer was obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quality {
    /// The equation holds (to [`EXACT_TOL`] relative).
    Exact,
    /// A tangency: the two roots coincide (discriminant within [`DOUBLE_ROOT_TOL`] of zero);
    /// the one returned root satisfies the equation to that tolerance.
    DoubleRoot,
    /// No exact solution; the returned angle minimises the residual.
    LeastSquares,
    /// Every angle gives the same residual (a vector on the rotation axis, or the projection
    /// direction along the axis); the representative `θ = 0` is returned. `exact` says whether
    /// that residual is zero, i.e. whether every angle solves the equation.
    Continuum {
        /// Whether every angle solves the equation exactly.
        exact: bool,
    },
}

impl Quality {
    /// Whether the returned angles solve the equation (exact, double root, or an exact
    /// continuum).
    #[inline]
    pub fn solves(self) -> bool {
        matches!(
            self,
            Quality::Exact | Quality::DoubleRoot | Quality::Continuum { exact: true }
        )
    }
}

/// Subproblem 1: `rot(k, θ) p1 = p2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sp1 {
    /// The angle (least-squares when the lengths or axial components differ).
    pub theta: Angle,
    /// How it was obtained.
    pub quality: Quality,
}

/// Subproblems 3 and 4: up to two angles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Roots {
    /// The angles; only the first `len` are meaningful.
    pub theta: [Angle; 2],
    /// How many angles (1 for a double root, a least-squares answer or a continuum).
    pub len: usize,
    /// How they were obtained.
    pub quality: Quality,
    /// For [`Quality::LeastSquares`]: how far the target is out of reach, relative to the
    /// inputs' scale (0 otherwise).
    pub excess: f64,
}

impl Roots {
    /// The returned angles.
    #[inline]
    pub fn as_slice(&self) -> &[Angle] {
        &self.theta[..self.len]
    }
}

/// Subproblem 2: up to two pairs `(θ1, θ2)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sp2 {
    /// `θ1` of each pair; only the first `len` are meaningful.
    pub theta1: [Angle; 2],
    /// `θ2` of each pair.
    pub theta2: [Angle; 2],
    /// How many pairs.
    pub len: usize,
    /// How they were obtained (for a continuum: whether the non-free angle is exact).
    pub quality: Quality,
    /// `θ1` is free (`p1` on `k1`); the representative is `θ1 = 0`.
    pub free1: bool,
    /// `θ2` is free (`p2` on `k2`, or `k1 ∥ k2`); the representative is `θ2 = 0`.
    pub free2: bool,
    /// For [`Quality::LeastSquares`] when the cones miss: how far apart they are, relative to
    /// `‖p‖²` (0 otherwise).
    pub excess: f64,
}

/// Subproblem 1: the angle `θ` with `rot(k, θ) p1 = p2`, `k` a unit vector.
///
/// Exact when `p1` and `p2` have equal axial components and equal distances from the axis;
/// otherwise the least-squares angle. If either vector lies on the axis every angle gives the
/// same residual: [`Quality::Continuum`] with `θ = 0`.
#[inline(always)]
pub fn sp1(p1: V3, p2: V3, k: V3) -> Sp1 {
    let kp1 = dot(k, p1);
    let kp2 = dot(k, p2);
    let s1 = norm2(p1);
    let s2 = norm2(p2);
    let n1sq = (s1 - kp1 * kp1).max(0.0);
    let n2sq = (s2 - kp2 * kp2).max(0.0);
    let sc = s1.max(s2);
    let ct2 = CONTINUUM_TOL * CONTINUUM_TOL * sc;
    if n1sq <= ct2 || n2sq <= ct2 {
        let exact = norm(sub(p1, p2)) <= EXACT_TOL * sc.sqrt() || sc == 0.0;
        return Sp1 {
            theta: Angle::ZERO,
            quality: Quality::Continuum { exact },
        };
    }
    let x = dot(p1, p2) - kp1 * kp2;
    let y = dot(k, cross(p1, p2));
    let r = (x * x + y * y).sqrt();
    let tol = EXACT_TOL * sc.sqrt();
    let exact = (n1sq.sqrt() - n2sq.sqrt()).abs() <= tol && (kp1 - kp2).abs() <= tol;
    Sp1 {
        theta: Angle {
            cos: x / r,
            sin: y / r,
        },
        quality: if exact {
            Quality::Exact
        } else {
            Quality::LeastSquares
        },
    }
}

/// Subproblem 1 for the solvers: the angle, and whether it is a continuum (the exactness test
/// is left to the solvers' forward-kinematics check).
#[inline(always)]
pub(crate) fn sp1_angle(p1: V3, p2: V3, k: V3) -> (Angle, bool) {
    let kp1 = dot(k, p1);
    let kp2 = dot(k, p2);
    let s1 = norm2(p1);
    let s2 = norm2(p2);
    let ct2 = CONTINUUM_TOL * CONTINUUM_TOL * s1.max(s2);
    if s1 - kp1 * kp1 <= ct2 || s2 - kp2 * kp2 <= ct2 {
        return (Angle::ZERO, true);
    }
    let x = dot(p1, p2) - kp1 * kp2;
    let y = dot(k, cross(p1, p2));
    let inv = 1.0 / (x * x + y * y).sqrt();
    (
        Angle {
            cos: x * inv,
            sin: y * inv,
        },
        false,
    )
}

/// Solves `a cos θ + b sin θ = rhs`; `scale` sets the tolerances (the size of the terms that
/// formed `a`, `b`, `rhs`).
#[inline(always)]
pub(crate) fn trig_linear(a: f64, b: f64, rhs: f64, scale: f64) -> Roots {
    let r2 = a * a + b * b;
    let ct = CONTINUUM_TOL * scale;
    if r2 <= ct * ct {
        return Roots {
            theta: [Angle::ZERO; 2],
            len: 1,
            quality: Quality::Continuum {
                exact: rhs.abs() <= EXACT_TOL * scale,
            },
            excess: 0.0,
        };
    }
    let r = r2.sqrt();
    let ca = a / r;
    let sa = b / r;
    let diff = rhs.abs() - r;
    if diff.abs() <= DOUBLE_ROOT_TOL * scale || diff > 0.0 {
        let v = if rhs < 0.0 { -1.0 } else { 1.0 };
        let t = Angle {
            cos: ca * v,
            sin: sa * v,
        };
        return Roots {
            theta: [t, t],
            len: 1,
            quality: if diff.abs() <= DOUBLE_ROOT_TOL * scale {
                Quality::DoubleRoot
            } else {
                Quality::LeastSquares
            },
            excess: if diff.abs() <= DOUBLE_ROOT_TOL * scale {
                0.0
            } else {
                diff / scale
            },
        };
    }
    let v = rhs / r;
    let w = ((1.0 - v) * (1.0 + v)).sqrt();
    Roots {
        theta: [
            Angle {
                cos: ca * v - sa * w,
                sin: sa * v + ca * w,
            },
            Angle {
                cos: ca * v + sa * w,
                sin: sa * v - ca * w,
            },
        ],
        len: 2,
        quality: Quality::Exact,
        excess: 0.0,
    }
}

/// Subproblem 4: every `θ` with `hᵀ rot(k, θ) p = d`, `k` a unit vector.
///
/// Two roots, one [`Quality::DoubleRoot`] at a tangency, one [`Quality::LeastSquares`] angle
/// when `|d|` is out of reach, or a [`Quality::Continuum`] when the left side does not depend
/// on `θ` (`p` on the axis or `h ∥ k`).
#[inline(always)]
pub fn sp4(h: V3, p: V3, k: V3, d: f64) -> Roots {
    let kp = dot(k, p);
    let hk = dot(h, k);
    let a = dot(h, p) - hk * kp;
    let b = dot(h, cross(k, p));
    let rhs = d - hk * kp;
    trig_linear(a, b, rhs, norm(h) * norm(p) + d.abs())
}

/// Subproblem 3: every `θ` with `‖rot(k, θ) p1 − p2‖ = d` (`d ≥ 0`, only `d²` is used), `k` a
/// unit vector. Outcomes as for [`sp4`]; a continuum when `p1` or `p2` lies on the axis.
#[inline(always)]
pub fn sp3(p1: V3, p2: V3, k: V3, d: f64) -> Roots {
    sp3_squared(p1, p2, k, d * d)
}

/// [`sp3`] given `d²` (the solvers have the squared distance: no square root and squaring
/// back on their critical path).
#[inline(always)]
pub(crate) fn sp3_squared(p1: V3, p2: V3, k: V3, d2: f64) -> Roots {
    let s1 = norm2(p1);
    let s2 = norm2(p2);
    // ‖rot p1 − p2‖² = ‖p1‖² + ‖p2‖² − 2 p2ᵀ rot p1: subproblem 4 with h = p2, p = p1.
    let dd = 0.5 * (s1 + s2 - d2);
    let kp = dot(k, p1);
    let hk = dot(p2, k);
    let a = dot(p2, p1) - hk * kp;
    let b = dot(p2, cross(k, p1));
    let rhs = dd - hk * kp;
    trig_linear(a, b, rhs, 0.5 * (s1 + s2 + d2))
}

/// Subproblem 2: every pair `(θ1, θ2)` with `rot(k1, θ1) p1 = rot(k2, θ2) p2`, `k1`, `k2` unit
/// vectors.
///
/// Up to two pairs; one at a tangency ([`Quality::DoubleRoot`]); a least-squares pair when the
/// cones do not meet or `‖p1‖ ≠ ‖p2‖`. A vector on its axis makes that angle free
/// (`free1` / `free2`, representative 0, [`Quality::Continuum`]); parallel axes make `θ2` free
/// (only `θ1 − ±θ2` is determined).
#[inline(always)]
pub fn sp2(p1: V3, p2: V3, k1: V3, k2: V3) -> Sp2 {
    let s1 = norm2(p1);
    let s2 = norm2(p2);
    let a1 = dot(k1, p1);
    let a2 = dot(k2, p2);
    let sc = s1.max(s2);
    let ct2 = CONTINUUM_TOL * CONTINUUM_TOL * sc;
    let on1 = (s1 - a1 * a1) <= ct2;
    let on2 = (s2 - a2 * a2) <= ct2;
    let c = dot(k1, k2);
    let sin2 = 1.0 - c * c;
    if on1 || on2 || sin2 <= CONTINUUM_TOL * CONTINUUM_TOL {
        // Continuum: the free angle is 0; the other one maps its vector onto the fixed one.
        let (t1, t2, exact) = if on1 && on2 {
            (
                Angle::ZERO,
                Angle::ZERO,
                norm(sub(p1, p2)) <= EXACT_TOL * sc.sqrt(),
            )
        } else if on1 {
            let r = sp1(p2, p1, k2);
            (Angle::ZERO, r.theta, r.quality.solves())
        } else {
            // on2, or parallel axes: θ2 = 0 and θ1 maps p1 onto p2.
            let r = sp1(p1, p2, k1);
            (r.theta, Angle::ZERO, r.quality.solves())
        };
        return Sp2 {
            theta1: [t1; 2],
            theta2: [t2; 2],
            len: 1,
            quality: Quality::Continuum { exact },
            free1: on1,
            free2: on2 || !on1,
            excess: 0.0,
        };
    }
    // x = α k1 + β k2 + γ (k1 × k2) with k1·x = a1, k2·x = a2, ‖x‖² = (‖p1‖² + ‖p2‖²)/2.
    let alpha = (a1 - c * a2) / sin2;
    let beta = (a2 - c * a1) / sin2;
    let x0 = add(scale(k1, alpha), scale(k2, beta));
    let m2 = 0.5 * (s1 + s2);
    let g2num = m2 - norm2(x0);
    let k12 = cross(k1, k2);
    let lengths_equal = (s1.sqrt() - s2.sqrt()).abs() <= EXACT_TOL * sc.sqrt();
    let pair = |x: V3| (sp1_angle(p1, x, k1).0, sp1_angle(p2, x, k2).0);
    if g2num.abs() <= DOUBLE_ROOT_TOL * sc || g2num < 0.0 {
        let (t1, t2) = pair(x0);
        let tangent = g2num.abs() <= DOUBLE_ROOT_TOL * sc;
        return Sp2 {
            theta1: [t1; 2],
            theta2: [t2; 2],
            len: 1,
            quality: if tangent && lengths_equal {
                Quality::DoubleRoot
            } else {
                Quality::LeastSquares
            },
            free1: false,
            free2: false,
            excess: if tangent { 0.0 } else { -g2num / sc },
        };
    }
    let gamma = (g2num / sin2).sqrt();
    let (t1a, t2a) = pair(add(x0, scale(k12, gamma)));
    let (t1b, t2b) = pair(sub(x0, scale(k12, gamma)));
    Sp2 {
        theta1: [t1a, t1b],
        theta2: [t2a, t2b],
        len: 2,
        quality: if lengths_equal {
            Quality::Exact
        } else {
            Quality::LeastSquares
        },
        free1: false,
        free2: false,
        excess: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::atan2;

    #[test]
    fn atan2_matches_the_library() {
        // A deterministic sweep of directions and magnitudes, plus the axes and diagonals.
        let mut worst = 0.0f64;
        let mut x = 0.123f64;
        for i in 0..400_000 {
            x = (x * 9.73 + 0.311).fract();
            let t = (x - 0.5) * 7.0;
            let r = 10f64.powi((i % 13) - 6);
            let (s, c) = t.sin_cos();
            let e = (atan2(r * s, r * c) - (r * s).atan2(r * c)).abs();
            worst = worst.max(e);
        }
        for (y, x) in [
            (0.0, 1.0),
            (1.0, 0.0),
            (0.0, -1.0),
            (-1.0, 0.0),
            (1.0, 1.0),
            (-1.0, -1.0),
            (1e-300, -1.0),
        ] {
            worst = worst.max((atan2(y, x) - f64::atan2(y, x)).abs());
        }
        assert!(worst <= 4.5e-16, "worst {worst:e}");
        assert_eq!(atan2(0.0, 0.0), 0.0);
    }
}
