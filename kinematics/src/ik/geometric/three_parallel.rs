//! The solver for three consecutive parallel axes (2, 3, 4) with axes 5 and 6 intersecting:
//! the UR, Techman, Doosan, Kinova Link, Standard Bots and Dobot family.

use super::spherical::admit;
use super::subproblem::{self, Angle, Quality, sp1_angle, sp3_squared, sp4, trig_linear};
use super::vec3::{M3, V3, add, cross, dot, mul_mtv, mul_mv, neg, norm2, rotate, sub};
use super::{
    Continuum, FamilySolver, GeometricError, KinematicForm, Sink, SolutionSet, check_form,
    distinct, parallel,
};

/// Every real solution for axes 2, 3, 4 parallel and axes 5, 6 intersecting (`p56 = 0`
/// exactly; `h3 = ±h2`, `h4 = ±h2` to [`super::PARALLEL_TOL`]; axis 5 not parallel to 2 or 6,
/// axis 1 not parallel to 2).
///
/// With `p16 = p_0T − p01 − R_06 p6t` and `θ14 = q2 ± q3 ± q4` (the total rotation about the
/// parallel axes): `q1` from subproblem 4 on the `h2` component of `p16`, `q5` from subproblem 4
/// on the `h2` component of `R_06 h6`, `q6` from subproblem 1, `θ14` from subproblem 1, then
/// the planar 2R arm: `q3` from subproblem 3, `q2` from subproblem 1, and `q4` from `θ14`. Up
/// to 8 solutions. Flags: [`Continuum::Shoulder`] (`q1` free), [`Continuum::Wrist`] (axis 6
/// parallel to axis 2: `q6` free, `q2`, `q3`, `q4` follow), [`Continuum::Elbow`] (the planar
/// arm degenerate: `q2` or `q3` free). The wrist-singular representatives take the `θ14`
/// that puts the planar arm mid-range, so they exist whenever the family does; the shoulder
/// representative is `q1 = 0`, and if the orientation cannot be reached there the set holds
/// only the flag (an arm with a zero lateral offset `h2ᵀ(p12 + … + p45)` is needed for that
/// continuum at all).
///
/// `r` is `R_0T` (row-major), `p` is `p_0T` (metres), in the form's base frame.
#[inline]
pub fn three_parallel_two_intersecting(
    form: &KinematicForm,
    r: &M3,
    p: &V3,
) -> Result<SolutionSet, GeometricError> {
    ThreeParallelTwoIntersecting::solve(form, r, p)
}

/// The [`FamilySolver`] of [`three_parallel_two_intersecting`].
#[derive(Clone, Copy, Debug)]
pub struct ThreeParallelTwoIntersecting;

impl FamilySolver for ThreeParallelTwoIntersecting {
    const NAME: &'static str = "three-parallel-two-intersecting";

    #[inline(always)]
    fn check(form: &KinematicForm) -> Result<(), GeometricError> {
        check_form(form)?;
        let h = &form.h;
        let pp = &form.p;
        if !parallel(h[1], h[2]) || !parallel(h[1], h[3]) {
            return Err(GeometricError::Structure(
                "axes 2, 3 and 4 are not parallel",
            ));
        }
        if pp[5] != [0.0; 3] {
            return Err(GeometricError::Structure(
                "axes 5 and 6 do not intersect: p56 must be exactly zero",
            ));
        }
        if !distinct(h[0], h[1]) || !distinct(h[1], h[4]) || !distinct(h[4], h[5]) {
            return Err(GeometricError::Structure(
                "axis 1 or 5 is parallel to axis 2, or axis 5 to axis 6",
            ));
        }
        Ok(())
    }

    #[inline(always)]
    fn fill(form: &KinematicForm, r06: &M3, p: &V3, set: &mut impl Sink) {
        let h = &form.h;
        let pp = &form.p;
        // h3 = σ3 h2, h4 = σ4 h2.
        let s3 = dot(h[1], h[2]) < 0.0;
        let s4 = dot(h[1], h[3]) < 0.0;
        let p16 = sub(sub(*p, form.p[0]), mul_mv(r06, pp[6]));
        let target = Target {
            p: *p,
            h6: mul_mv(r06, h[5]),
            h5: mul_mv(r06, h[4]),
        };
        // h2ᵀ R01ᵀ p16 = h2ᵀ (p12 + p23 + p34 + p45).
        let d1 = dot(h[1], add(add(pp[1], pp[2]), add(pp[3], pp[4])));
        let q1s = sp4(h[1], p16, neg(h[0]), d1);
        if !admit(&q1s, set, Continuum::Shoulder, 0b11_1111) {
            return;
        }
        for &q1 in q1s.as_slice() {
            let q1_rad = q1.radians();
            // g = R06ᵀ R01 h2 = R56ᵀ R45ᵀ h2.
            let g = mul_mtv(r06, rotate(h[0], q1.cos, q1.sin, h[1]));
            // h2ᵀ rot(h5, q5) h6 = h2ᵀ R01ᵀ R06 h6 = gᵀ h6.
            let q5s = sp4(h[1], h[5], h[4], dot(g, h[5]));
            if !admit(&q5s, set, Continuum::Wrist, 0b11_1110) {
                continue;
            }
            let b = sub(rotate(h[0], q1.cos, -q1.sin, p16), pp[1]);
            // The first (q5, q6) and their radians: the second pair is often the wrist flip.
            let mut first: Option<([Angle; 2], [f64; 2])> = None;
            for &q5 in q5s.as_slice() {
                // rot(h6, q6)ᵀ rot(h5, q5)ᵀ h2 = g.
                let (q6, free6) = sp1_angle(rotate(h[4], q5.cos, -q5.sin, h[1]), g, neg(h[5]));
                if free6 {
                    // Axis 6 parallel to axis 2: only q6 ∓ θ14 is fixed by the orientation, and
                    // θ14 moves the point the planar arm must reach, so q6 = 0 may be out of
                    // reach. Representatives: the θ14 putting ‖dv‖² mid-range of the planar arm
                    // (reachable whenever any member of the family is), then q6 from θ14.
                    set.flag(Continuum::Wrist, 0b10_1110);
                    let t14 = mid_reach_theta14(form, b);
                    for &th14 in t14.as_slice() {
                        // rot(h6, q6)ᵀ h5 = R06ᵀ R01 rot(h2, θ14) h5.
                        let u = rotate(h[1], th14.cos, th14.sin, h[4]);
                        let u = mul_mtv(r06, rotate(h[0], q1.cos, q1.sin, u));
                        let q6 = sp1_angle(h[4], u, neg(h[5])).0;
                        let node = Node::new(form, q5, q6, [q1_rad, q5.radians(), q6.radians()]);
                        planar(form, q1, th14, b, (s3, s4), &node, &target, set);
                    }
                    continue;
                }
                // rot(h2, θ14) h5 = R01ᵀ R06 rot(h6, q6)ᵀ h5.
                let t = mul_mv(r06, rotate(h[5], q6.cos, -q6.sin, h[4]));
                let t = rotate(h[0], q1.cos, -q1.sin, t);
                let th14 = sp1_angle(h[4], t, h[1]).0;
                let rad = match first {
                    Some((pa, pr)) => {
                        [q5.radians_from(pa[0], pr[0]), q6.radians_from(pa[1], pr[1])]
                    }
                    None => [q5.radians(), q6.radians()],
                };
                first = Some(([q5, q6], rad));
                let node = Node::new(form, q5, q6, [q1_rad, rad[0], rad[1]]);
                planar(form, q1, th14, b, (s3, s4), &node, &target, set);
            }
        }
    }
}

/// The target as the verification compares it: `p_0T`, `R_06 h6`, `R_06 h5`.
struct Target {
    p: V3,
    h6: V3,
    h5: V3,
}

/// The forward kinematics of joints 5 and 6, shared by the leaves below one `(q5, q6)`:
/// `p45 + R45 (p56 + R56 p6t)`, `R45 R56 h6`, `R45 R56 h5`.
struct Node {
    x: V3,
    a: V3,
    b: V3,
    /// Radians of `q1`, `q5`, `q6`.
    rad: [f64; 3],
    /// `q5`, `q6` as cosine and sine.
    q56: [Angle; 2],
}

impl Node {
    #[inline(always)]
    fn new(form: &KinematicForm, q5: Angle, q6: Angle, rad: [f64; 3]) -> Node {
        let (h, pp) = (&form.h, &form.p);
        let x = add(pp[5], rotate(h[5], q6.cos, q6.sin, pp[6]));
        let x = add(pp[4], rotate(h[4], q5.cos, q5.sin, x));
        let a = rotate(h[4], q5.cos, q5.sin, h[5]);
        let b = rotate(h[4], q5.cos, q5.sin, rotate(h[5], q6.cos, q6.sin, h[4]));
        Node {
            x,
            a,
            b,
            rad,
            q56: [q5, q6],
        }
    }
}

/// The planar 2R arm for given `q1`, `θ14` and the node of `q5, q6`: `R12 (p23 + R23 p34) = b − R14 p45`
/// with `b = R01ᵀ p16 − p12`; `q3` by subproblem 3, `q2` by subproblem 1, `q4` from `θ14`.
/// Each candidate's forward kinematics (joints 4 to 1 applied to the node's vectors) must
/// reproduce `p_0T` to [`super::POSITION_TOL`] and `R_06` on `h6` and `h5` to
/// [`super::ORIENTATION_TOL`]; when axes 3 and 4 are exactly `±h2` the orientation part is
/// evaluated once for all leaves of the node as `R01 rot(h2, θ14) R45 R56` (the same product).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn planar(
    form: &KinematicForm,
    q1: Angle,
    th14: Angle,
    b: V3,
    (s3, s4): (bool, bool),
    node: &Node,
    target: &Target,
    set: &mut impl Sink,
) {
    let h = &form.h;
    let pp = &form.p;
    // With h3, h4 exactly ±h2, R12 R23 R34 = rot(h2, θ14) exactly (q4 is built from θ14), so
    // the orientation of every leaf below is checked once here; otherwise per leaf.
    let exact = exactly_parallel(h[1], h[2]) && exactly_parallel(h[1], h[3]);
    // A candidate set is verified by the plan driver with the robot's FK: no check here.
    let verify = set.verifies();
    if verify && exact {
        let a = rotate(h[1], th14.cos, th14.sin, node.a);
        let a = rotate(h[0], q1.cos, q1.sin, a);
        let bb = rotate(h[1], th14.cos, th14.sin, node.b);
        let bb = rotate(h[0], q1.cos, q1.sin, bb);
        let mut ok = true;
        for k in 0..3 {
            ok &= (a[k] - target.h6[k]).abs() <= super::ORIENTATION_TOL;
            ok &= (bb[k] - target.h5[k]).abs() <= super::ORIENTATION_TOL;
        }
        if !ok {
            return;
        }
    }
    let dv = sub(b, rotate(h[1], th14.cos, th14.sin, pp[4]));
    let q3s = sp3_squared(pp[3], neg(pp[2]), h[2], norm2(dv));
    if !admit(&q3s, set, Continuum::Elbow, 0b00_1110) {
        return;
    }
    // θ14 in radians once per node: each leaf's q4 radians follow by addition (no atan2).
    let th14_rad = th14.radians();
    let mut first_q3: Option<(Angle, f64)> = None;
    for &q3 in q3s.as_slice() {
        // The elbow pair is often ±q3 (offsets in the plane of the parallel axes).
        let q3_rad = match first_q3 {
            Some((a, r)) => q3.radians_from(a, r),
            None => q3.radians(),
        };
        first_q3 = Some((q3, q3_rad));
        let w = add(pp[2], rotate(h[2], q3.cos, q3.sin, pp[3]));
        let (q2, free2) = sp1_angle(w, dv, h[1]);
        if free2 {
            set.flag(Continuum::Elbow, 0b00_1110);
        }
        // θ14 = q2 + σ3 q3 + σ4 q4.
        let s3q3 = if s3 { -q3 } else { q3 };
        let rest = th14 - q2 - s3q3;
        let q4: Angle = if s4 { -rest } else { rest };
        let mut ok = true;
        if verify {
            let qs = [q1, q2, q3, q4];
            let (mut x, mut a, mut bb) = (node.x, node.a, node.b);
            for j in (0..4).rev() {
                let (c, s) = (qs[j].cos, qs[j].sin);
                x = add(pp[j], rotate(h[j], c, s, x));
                if !exact {
                    a = rotate(h[j], c, s, a);
                    bb = rotate(h[j], c, s, bb);
                }
            }
            for k in 0..3 {
                ok &= (x[k] - target.p[k]).abs() <= super::POSITION_TOL;
                if !exact {
                    ok &= (a[k] - target.h6[k]).abs() <= super::ORIENTATION_TOL;
                    ok &= (bb[k] - target.h5[k]).abs() <= super::ORIENTATION_TOL;
                }
            }
        }
        if ok {
            let q2_rad = q2.radians();
            let s3q3_rad = if s3 { -q3_rad } else { q3_rad };
            let rest_rad = th14_rad - q2_rad - s3q3_rad;
            let q4_rad = wrap(if s4 { -rest_rad } else { rest_rad });
            set.push(
                [
                    node.rad[0],
                    q2_rad,
                    q3_rad,
                    q4_rad,
                    node.rad[1],
                    node.rad[2],
                ],
                [q1, q2, q3, q4, node.q56[0], node.q56[1]],
            );
        }
    }
}

/// `x` (a sum of a few angles in `[-π, π]`) wrapped to `[-π, π)`.
#[inline(always)]
fn wrap(mut x: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    while x >= PI {
        x -= TAU;
    }
    while x < -PI {
        x += TAU;
    }
    x
}

/// Whether `b = ±a` bit for bit.
#[inline(always)]
fn exactly_parallel(a: V3, b: V3) -> bool {
    a == b || a == neg(b)
}

/// `θ14` values making `‖b − rot(h2, θ14) p45‖²` the middle of the planar arm's range of
/// `‖p23 + rot(h3, q3) p34‖²` (or the closest `θ14` to it).
#[inline(always)]
fn mid_reach_theta14(form: &KinematicForm, b: V3) -> subproblem::Roots {
    let h = &form.h;
    let pp = &form.p;
    // ‖p23 + rot(h3, q3) p34‖² ranges over ‖p23‖² + ‖p34‖² + 2 (h3·p23)(h3·p34) ± …
    let mid = norm2(pp[2]) + norm2(pp[3]) + 2.0 * dot(h[2], pp[2]) * dot(h[2], pp[3]);
    // ‖b − rot p45‖² = ‖b‖² + ‖p45‖² − 2 bᵀ rot(h2, θ) p45 = mid.
    let target = 0.5 * (norm2(b) + norm2(pp[4]) - mid);
    let bk = dot(b, h[1]);
    let kp = dot(h[1], pp[4]);
    let r = trig_linear(
        dot(b, pp[4]) - bk * kp,
        dot(b, cross(h[1], pp[4])),
        target - bk * kp,
        norm2(b) + norm2(pp[4]) + mid,
    );
    match r.quality {
        // Unreachable middle: the closest value is the least-squares angle; a continuum
        // (p45 on axis 2, or b on it) leaves θ14 = 0.
        Quality::LeastSquares | Quality::Continuum { .. } => subproblem::Roots {
            len: 1,
            quality: Quality::Exact,
            ..r
        },
        _ => r,
    }
}
