//! Solvers for a spherical wrist (axes 4, 5, 6 through one point) with a 3R positioning arm:
//! the arm places the wrist centre, the wrist takes the orientation.
//!
//! The wrist centre relative to a point on axis 1 is
//! `p_w = p_0T − R_06 p6t − p01 = R01 (p12 + R12 (p23 + R23 p34))`.

use super::polynomial;
use super::subproblem::{self, Angle, Quality, Roots, sp1_angle, sp2, sp3_squared, sp4};
use super::vec3::{M3, V3, add, dot, mul_mv, neg, norm, norm2, rotate, sub};
use super::{
    Continuum, FamilySolver, GeometricError, KinematicForm, Sink, SolutionSet, WristTarget,
    check_spherical_wrist, distinct, parallel, solve_wrist,
};

/// Wrist centre minus the point on axis 1: `p_0T − R_06 p6t − p01`.
#[inline(always)]
fn wrist_point(form: &KinematicForm, r06: &M3, p: &V3) -> V3 {
    sub(sub(*p, mul_mv(r06, form.p[6])), form.p[0])
}

/// Applies the quality of a subproblem-3/4 answer to `set`: `false` when it has no real
/// solution (least squares beyond [`subproblem::NEAR_TANGENT_TOL`], or an inexact
/// continuum); a near-tangent least-squares point is tried as a double root (the FK check
/// decides); a continuum flags `kind` with the joints `mask`.
#[inline(always)]
pub(super) fn admit(r: &Roots, set: &mut impl Sink, kind: Continuum, mask: u8) -> bool {
    match r.quality {
        Quality::Exact => true,
        Quality::DoubleRoot => {
            set.flag_double_root();
            true
        }
        Quality::LeastSquares if r.excess <= subproblem::NEAR_TANGENT_TOL => {
            set.flag_double_root();
            true
        }
        Quality::Continuum { exact: true } => {
            set.flag(kind, mask);
            true
        }
        Quality::LeastSquares | Quality::Continuum { exact: false } => false,
    }
}

/// Every real solution for a spherical wrist with axes 2 and 3 parallel: the OPW family
/// (KUKA, ABB, FANUC M-series, Stäubli, Yaskawa, with shoulder, elbow and lateral offsets) and
/// the PUMA.
///
/// Needs `p45 = p56 = 0` exactly and `h2 ∥ h3` (to [`super::PARALLEL_TOL`]). `q1` from
/// subproblem 4 (the wrist centre's component along `h2` is fixed), `q3` from subproblem 3
/// (the distance from axis 2's point), `q2` from subproblem 1, `q4, q5` from subproblem 2 and
/// `q6` from subproblem 1. Up to 8 solutions. Flags: [`Continuum::Shoulder`] (wrist centre on
/// axis 1, `q1` free), [`Continuum::Elbow`] (a point on axis 2 or 3), [`Continuum::Wrist`]
/// (`q4` free, `q6` follows).
///
/// `r` is `R_0T` (row-major), `p` is `p_0T` (metres), in the form's base frame.
#[inline]
pub fn spherical_two_parallel(
    form: &KinematicForm,
    r: &M3,
    p: &V3,
) -> Result<SolutionSet, GeometricError> {
    SphericalTwoParallel::solve(form, r, p)
}

/// The [`FamilySolver`] of [`spherical_two_parallel`].
#[derive(Clone, Copy, Debug)]
pub struct SphericalTwoParallel;

impl FamilySolver for SphericalTwoParallel {
    const NAME: &'static str = "spherical-two-parallel";

    #[inline(always)]
    fn check(form: &KinematicForm) -> Result<(), GeometricError> {
        check_spherical_wrist(form)?;
        let h = &form.h;
        if !parallel(h[1], h[2]) {
            return Err(GeometricError::Structure("axes 2 and 3 are not parallel"));
        }
        if !distinct(h[0], h[1]) {
            return Err(GeometricError::Structure("axes 1 and 2 are parallel"));
        }
        Ok(())
    }

    #[inline(always)]
    fn fill(form: &KinematicForm, r06: &M3, p: &V3, set: &mut impl Sink) {
        let h = &form.h;
        let pp = &form.p;
        let pw = wrist_point(form, r06, p);
        let target = WristTarget::new(form, r06, pw);
        // h2ᵀ R01ᵀ p_w = h2ᵀ (p12 + p23 + p34): rotations about h2 ∥ h3 keep the h2 component.
        let d1 = dot(h[1], add(add(pp[1], pp[2]), pp[3]));
        let q1s = sp4(h[1], pw, neg(h[0]), d1);
        if !admit(&q1s, set, Continuum::Shoulder, 0b11_1111) {
            return;
        }
        for &q1 in q1s.as_slice() {
            let q1_rad = q1.radians();
            let v = sub(rotate(h[0], q1.cos, -q1.sin, pw), pp[1]);
            let q3s = sp3_squared(pp[3], neg(pp[2]), h[2], norm2(v));
            if !admit(&q3s, set, Continuum::Elbow, 0b11_1110) {
                continue;
            }
            for &q3 in q3s.as_slice() {
                let w = add(pp[2], rotate(h[2], q3.cos, q3.sin, pp[3]));
                let (q2, free2) = sp1_angle(w, v, h[1]);
                if free2 {
                    set.flag(Continuum::Elbow, 0b11_1110);
                }
                solve_wrist(form, [q1, q2, q3], q1_rad, w, &target, set);
            }
        }
    }
}

/// Every real solution for a spherical wrist with axes 1 and 2 intersecting (`p12 = 0`
/// exactly, `p45 = p56 = 0`).
///
/// `q3` from subproblem 3 (`‖p_w‖` is fixed by the elbow), `q1, q2` from subproblem 2, the
/// wrist as in [`spherical_two_parallel`]. Up to 8 solutions. Flags: [`Continuum::Shoulder`]
/// (wrist centre on axis 1), [`Continuum::Elbow`] (the elbow point on axis 2, or `p34` on axis
/// 3), [`Continuum::Wrist`].
#[inline]
pub fn spherical_two_intersecting(
    form: &KinematicForm,
    r: &M3,
    p: &V3,
) -> Result<SolutionSet, GeometricError> {
    SphericalTwoIntersecting::solve(form, r, p)
}

/// The [`FamilySolver`] of [`spherical_two_intersecting`].
#[derive(Clone, Copy, Debug)]
pub struct SphericalTwoIntersecting;

impl FamilySolver for SphericalTwoIntersecting {
    const NAME: &'static str = "spherical-two-intersecting";

    #[inline(always)]
    fn check(form: &KinematicForm) -> Result<(), GeometricError> {
        check_spherical_wrist(form)?;
        if form.p[1] != [0.0; 3] {
            return Err(GeometricError::Structure(
                "axes 1 and 2 do not intersect: p12 must be exactly zero",
            ));
        }
        if !distinct(form.h[0], form.h[1]) {
            return Err(GeometricError::Structure("axes 1 and 2 are parallel"));
        }
        Ok(())
    }

    #[inline(always)]
    fn fill(form: &KinematicForm, r06: &M3, p: &V3, set: &mut impl Sink) {
        let h = &form.h;
        let pp = &form.p;
        let pw = wrist_point(form, r06, p);
        let target = WristTarget::new(form, r06, pw);
        let q3s = sp3_squared(pp[3], neg(pp[2]), h[2], norm2(pw));
        if !admit(&q3s, set, Continuum::Elbow, 0b11_1110) {
            return;
        }
        for &q3 in q3s.as_slice() {
            let w = add(pp[2], rotate(h[2], q3.cos, q3.sin, pp[3]));
            // rot(h1, q1)ᵀ p_w = rot(h2, q2) w.
            let s = sp2(pw, w, neg(h[0]), h[1]);
            match s.quality {
                Quality::Exact => {}
                Quality::DoubleRoot => set.flag_double_root(),
                Quality::LeastSquares if s.excess <= subproblem::NEAR_TANGENT_TOL => {
                    set.flag_double_root()
                }
                Quality::Continuum { exact: true } => {
                    if s.free1 {
                        set.flag(Continuum::Shoulder, 0b11_1111);
                    }
                    if s.free2 {
                        set.flag(Continuum::Elbow, 0b11_1110);
                    }
                }
                Quality::LeastSquares | Quality::Continuum { exact: false } => continue,
            }
            for i in 0..s.len {
                let q1 = s.theta1[i];
                solve_wrist(form, [q1, s.theta2[i], q3], q1.radians(), w, &target, set);
            }
        }
    }
}

/// Normalised determinant below which an elimination system counts as rank-deficient.
const RANK_TOL: f64 = 1e-9;

#[inline(always)]
fn norm2v(a: [f64; 2]) -> f64 {
    a[0] * a[0] + a[1] * a[1]
}

/// `yᵀ rot(k, θ) x = c0 + cc cos θ + cs sin θ`.
#[inline(always)]
fn trig_coeffs(y: V3, k: V3, x: V3) -> (f64, f64, f64) {
    let yk = dot(y, k);
    let kx = dot(k, x);
    (
        yk * kx,
        dot(y, x) - yk * kx,
        dot(y, super::vec3::cross(k, x)),
    )
}

/// Every real solution for a spherical wrist with a general 3R arm (Pieper's case: axes 1, 2
/// neither intersecting nor parallel, nor 2 and 3 parallel), `p45 = p56 = 0`.
///
/// The wrist centre `v = R01ᵀ p_w − p12 = R12 (p23 + R23 p34)` gives two equations, each linear
/// in `(cos q1, sin q1)` and in `(cos q3, sin q3)`: `‖v‖²` and `h2ᵀ v` (both independent of
/// `q2`). Solving the better-conditioned pair for one joint's cosine and sine and imposing
/// `cos² + sin² = 1` leaves a trigonometric polynomial of degree 2 in the other joint: a
/// quartic in the tangent of its half angle, taken about the sampled angle where the
/// polynomial is largest so no root sits at infinity. Its real roots are isolated (double
/// roots kept, see the `polynomial` module); `q2` from subproblem 1; the wrist as in
/// [`spherical_two_parallel`]. Up to 8 solutions.
///
/// Also correct (if slower) for the special arms: it eliminates whichever joint gives the
/// better-conditioned 2×2 system (the `q3` one depends on the form only, the `q1` one on the
/// pose too), and every candidate is verified. Flags: [`Continuum::Shoulder`] (wrist centre on
/// axis 1 where the elimination needs `q1`), [`Continuum::Elbow`] (the arm polynomial vanishes
/// identically, or `q2` free), [`Continuum::Wrist`].
#[inline]
pub fn spherical_general(
    form: &KinematicForm,
    r: &M3,
    p: &V3,
) -> Result<SolutionSet, GeometricError> {
    SphericalGeneral::solve(form, r, p)
}

/// The [`FamilySolver`] of [`spherical_general`].
#[derive(Clone, Copy, Debug)]
pub struct SphericalGeneral;

impl FamilySolver for SphericalGeneral {
    const NAME: &'static str = "spherical-general";

    #[inline(always)]
    fn check(form: &KinematicForm) -> Result<(), GeometricError> {
        check_spherical_wrist(form)
    }

    #[inline(always)]
    fn fill(form: &KinematicForm, r06: &M3, p: &V3, set: &mut impl Sink) {
        let h = &form.h;
        let pp = &form.p;
        let pw = wrist_point(form, r06, p);
        let target = WristTarget::new(form, r06, pw);
        let nh1 = neg(h[0]);

        // E1: ‖v‖² = ‖p23 + R23 p34‖², E2: h2ᵀ v = h2ᵀ (p23 + R23 p34), v = rot(−h1, q1) p_w − p12.
        let (t0, tc, ts) = trig_coeffs(pp[1], nh1, pw);
        let (u0, uc, us) = trig_coeffs(pp[2], h[2], pp[3]);
        let (e0, ec, es) = trig_coeffs(h[1], nh1, pw);
        let (f0, fc, fs) = trig_coeffs(h[1], h[2], pp[3]);
        // E1: 2uc c3 + 2us s3 = G10 + G1c c1 + G1s s1; E2: fc c3 + fs s3 = G20 + G2c c1 + G2s s1.
        let g10 = norm2(pw) + norm2(pp[1]) - 2.0 * t0 - norm2(pp[2]) - norm2(pp[3]) - 2.0 * u0;
        let (g1c, g1s) = (-2.0 * tc, -2.0 * ts);
        let g20 = e0 - dot(h[1], pp[1]) - dot(h[1], pp[2]) - f0;
        let (g2c, g2s) = (ec, es);
        let m = [[2.0 * uc, 2.0 * us], [fc, fs]];
        let n = [[g1c, g1s], [g2c, g2s]];
        // Conditioning of each 2×2 system: |det| over the largest its rows can be for this form
        // and wrist point (not over the rows' actual norms, which vanish together with the
        // determinant when the wrist centre nears axis 1).
        let cond = |a: &[[f64; 2]; 2], s0: f64, s1: f64| {
            let d = a[0][0] * a[1][1] - a[0][1] * a[1][0];
            if s0 * s1 > 0.0 {
                d.abs() / (s0 * s1)
            } else {
                0.0
            }
        };
        let (n12, n23, n34, nw) = (norm(pp[1]), norm(pp[2]), norm(pp[3]), norm(pw));
        let (cm, cn) = (cond(&m, 2.0 * n23 * n34, n34), cond(&n, 2.0 * n12 * nw, nw));
        let arm_scale = norm2(pw) + norm2(pp[1]) + norm2(pp[2]) + norm2(pp[3]);
        let mut arms: [(Angle, Angle); 4] = [(Angle::ZERO, Angle::ZERO); 4];
        let mut n_arms = 0;
        if cm.max(cn) < RANK_TOL {
            // Both systems rank-deficient (e.g. axes 1, 2 intersecting and 2, 3 parallel, or the
            // wrist centre on axis 1 with 2 ∥ 3): a left null vector l of M gives an equation in
            // q1 alone, lᵀ (g0 + N (c1, s1)) = 0, then M's larger row one in q3.
            let g0 = [g10, g20];
            let (bi, oi) = if norm2v(m[0]) >= norm2v(m[1]) {
                (0, 1)
            } else {
                (1, 0)
            };
            let mb = norm2v(m[bi]);
            let lambda = if mb > 0.0 {
                (m[oi][0] * m[bi][0] + m[oi][1] * m[bi][1]) / mb
            } else {
                0.0
            };
            let mut l = [0.0; 2];
            l[bi] = -lambda;
            l[oi] = 1.0;
            if mb <= (subproblem::CONTINUUM_TOL * arm_scale).powi(2) {
                // M = 0: q3 does not enter (p34 on axis 3): q3 free; q1 from E2.
                set.flag(Continuum::Elbow, 0b11_1110);
                l = [0.0, 1.0];
            }
            let q1s = subproblem::trig_linear(
                l[0] * n[0][0] + l[1] * n[1][0],
                l[0] * n[0][1] + l[1] * n[1][1],
                -(l[0] * g0[0] + l[1] * g0[1]),
                arm_scale,
            );
            if !admit(&q1s, set, Continuum::Shoulder, 0b11_1111) {
                return;
            }
            for &q1 in q1s.as_slice() {
                let rhs = g0[bi] + n[bi][0] * q1.cos + n[bi][1] * q1.sin;
                let q3s = if mb <= (subproblem::CONTINUUM_TOL * arm_scale).powi(2) {
                    subproblem::Roots {
                        theta: [Angle::ZERO; 2],
                        len: 1,
                        quality: Quality::Exact,
                        excess: 0.0,
                    }
                } else {
                    subproblem::trig_linear(m[bi][0], m[bi][1], rhs, arm_scale)
                };
                if !admit(&q3s, set, Continuum::Elbow, 0b11_1110) {
                    continue;
                }
                for &q3 in q3s.as_slice() {
                    arms[n_arms] = (q1, q3);
                    n_arms += 1;
                }
            }
        } else if cm >= cn {
            // Solve for (c3, s3) in terms of q1.
            n_arms = eliminate(
                &m,
                [g10, g20],
                [g1c, g2c],
                [g1s, g2s],
                set,
                &mut arms,
                false,
            );
        } else {
            // Solve for (c1, s1) in terms of q3.
            n_arms = eliminate(
                &n,
                [-g10, -g20],
                [2.0 * uc, fc],
                [2.0 * us, fs],
                set,
                &mut arms,
                true,
            );
        }
        for &(q1, q3) in &arms[..n_arms] {
            let v = sub(rotate(h[0], q1.cos, -q1.sin, pw), pp[1]);
            let w = add(pp[2], rotate(h[2], q3.cos, q3.sin, pp[3]));
            let (q2, free2) = sp1_angle(w, v, h[1]);
            if free2 {
                set.flag(Continuum::Elbow, 0b11_1110);
            }
            solve_wrist(form, [q1, q2, q3], q1.radians(), w, &target, set);
        }
    }
}

/// Solves `A (cos a, sin a) = g0 + gc cos b + gs sin b` together with `cos² a + sin² a = 1`:
/// writes the pairs `(q1, q3)` to `arms` (`(b, a)` if `b_is_q3` is false, `(a, b)` if true)
/// and returns how many.
#[inline(always)]
fn eliminate(
    a: &[[f64; 2]; 2],
    g0: [f64; 2],
    gc: [f64; 2],
    gs: [f64; 2],
    set: &mut impl Sink,
    arms: &mut [(Angle, Angle); 4],
    b_is_q3: bool,
) -> usize {
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    // adj(A) g.
    let adj = |g: [f64; 2]| {
        [
            a[1][1] * g[0] - a[0][1] * g[1],
            -a[1][0] * g[0] + a[0][0] * g[1],
        ]
    };
    let (u0, u1, u2) = (adj(g0), adj(gc), adj(gs));
    let d2 = |x: [f64; 2], y: [f64; 2]| x[0] * y[0] + x[1] * y[1];
    // ‖u0 + u1 cos b + u2 sin b‖² − det² = b0 + b1 cos b + b2 sin b + b3 cos 2b + b4 sin 2b.
    let a3 = d2(u1, u1);
    let a5 = d2(u2, u2);
    let coef = [
        d2(u0, u0) - det * det + 0.5 * (a3 + a5),
        2.0 * d2(u0, u1),
        2.0 * d2(u0, u2),
        0.5 * (a3 - a5),
        d2(u1, u2),
    ];
    let scale = coef.iter().map(|c| c.abs()).sum::<f64>();
    // Sample f at kπ/4; parametrise b = δ + 2 atan t with f(δ + π) (the leading coefficient)
    // the largest sample, so no root is near t = ∞.
    const R: f64 = core::f64::consts::FRAC_1_SQRT_2;
    const DIRS: [(f64, f64); 8] = [
        (1.0, 0.0),
        (R, R),
        (0.0, 1.0),
        (-R, R),
        (-1.0, 0.0),
        (-R, -R),
        (0.0, -1.0),
        (R, -R),
    ];
    let f_at = |k: usize| {
        let (c, s) = DIRS[k];
        let (c2, s2) = DIRS[(2 * k) % 8];
        coef[0] + coef[1] * c + coef[2] * s + coef[3] * c2 + coef[4] * s2
    };
    let mut best = 0;
    let mut best_v = 0.0f64;
    for k in 0..8 {
        let v = f_at(k).abs();
        if v > best_v {
            best_v = v;
            best = k;
        }
    }
    let mut roots = [0.0; 4];
    let mut n_roots;
    let delta = DIRS[(best + 4) % 8];
    if best_v <= 1e-14 * scale {
        // f ≡ 0: every b is a root; representative b = 0.
        set.flag(Continuum::Elbow, 0b11_1110);
        n_roots = 0;
    } else {
        let (cd, sd) = delta;
        let (c2d, s2d) = DIRS[((best + 4) * 2) % 8];
        let b0 = coef[0];
        let b1 = coef[1] * cd + coef[2] * sd;
        let b2 = coef[2] * cd - coef[1] * sd;
        let b3 = coef[3] * c2d + coef[4] * s2d;
        let b4 = coef[4] * c2d - coef[3] * s2d;
        let quartic = [
            b0 + b1 + b3,
            2.0 * b2 + 4.0 * b4,
            2.0 * b0 - 6.0 * b3,
            2.0 * b2 - 4.0 * b4,
            b0 - b1 + b3,
        ];
        n_roots = polynomial::quartic(quartic, &mut roots);
    }
    let mut bs = [Angle::ZERO; 4];
    if best_v <= 1e-14 * scale {
        n_roots = 1;
    } else {
        let d = Angle {
            cos: delta.0,
            sin: delta.1,
        };
        for i in 0..n_roots {
            let t = roots[i];
            let t2 = t * t;
            let phi = Angle {
                cos: (1.0 - t2) / (1.0 + t2),
                sin: 2.0 * t / (1.0 + t2),
            };
            bs[i] = d + phi;
        }
    }
    let mut len = 0;
    for &b in &bs[..n_roots] {
        let x = u0[0] + u1[0] * b.cos + u2[0] * b.sin;
        let y = u0[1] + u1[1] * b.cos + u2[1] * b.sin;
        let r = x.hypot(y);
        if r == 0.0 {
            continue;
        }
        let sg = if det < 0.0 { -1.0 } else { 1.0 };
        let aa = Angle {
            cos: sg * x / r,
            sin: sg * y / r,
        };
        arms[len] = if b_is_q3 { (aa, b) } else { (b, aa) };
        len += 1;
    }
    len
}
