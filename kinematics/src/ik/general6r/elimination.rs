//! The Raghavan–Roth equations of a 6R chain in product-of-exponentials form and their
//! reduction to a 12×12 matrix polynomial, quadratic in the half-angle tangent of the
//! elimination joint (Manocha & Canny 1994), with every coefficient obtained numerically.
//!
//! # The fourteen equations
//!
//! With `R_i = rot(h_i, u_i)`, `R_d = R_0T r_6tᵀ` (the rotation of frame 6),
//! `p' = p_0T − p01 − R_d p6t` and `z = R_d h6`, the loop closes when
//!
//! ```text
//! left  (u3, u4, u5):  p_L = R3 (p34 + R4 (p45 + R5 p56)),        l_L = R3 R4 R5 h6
//! right (u1, u2):      p_R = R2ᵀ (R1ᵀ p' − p12) − p23,           l_R = R2ᵀ R1ᵀ z
//! ```
//!
//! agree (`u6` drops out because `R6 h6 = h6`). Following Raghavan & Roth, the 14 functions
//! `[p, l, p·p, p·l, p×l, (p·p) l − 2 (p·l) p]` of each side agree too, and each is
//! *bilinear*: the right side is affine in `(cos u1, sin u1)` times affine in
//! `(cos u2, sin u2)`, the left side is `R3` (affine in `cos u3, sin u3`) applied to a function
//! `X(u4, u5)` that is bilinear in the same way. (Why the quadratic terms cancel: for
//! `q = a + R b`, `m = R n` with `R` a rotation, `(q·q) m − 2 (q·m) q` equals
//! `|a|² m + R(|b|² n − 2 (b·n) b) + 2 a × R(n × b) − 2 (b·n) a − 2 (a·m) a`, affine in `R`;
//! applied twice on the left and mirrored on the right.) A bilinear function of two angles
//! is fixed by its values on the 3×3 grid `{0, π/2, π}²` (for `f = α + β cos u + γ sin u`:
//! `α = (f(0) + f(π))/2`, `β = (f(0) − f(π))/2`, `γ = f(π/2) − α`), so the coefficient
//! matrices are computed exactly (to rounding) from 9 evaluations: the left ones once (they
//! do not depend on the pose). The right ones are a pose-independent linear map `K` of the
//! pose's own 14 functions `[1, fourteen(p', z)]` (`kinematics_schema::general6r`, module
//! docs), prepared once too: per pose the interpreter evaluates `K F`, and a derived robot
//! runs the same product as generated straight-line code with its constants folded. The
//! chain algebra (this section) lives in `kinematics_schema::general6r`, shared with the
//! derive macro.
//!
//! # Elimination
//!
//! `P(u3) m45 = Y m12` with `m = (1, cos, sin) ⊗ (1, cos, sin)` (9 monomials). The 8
//! non-constant right monomials are eliminated by the left null space of their 14×8
//! coefficient block (6 equations; a random combination of the null space if the block has
//! lower rank), leaving `Σ(u3) m45 = 0`, 6×9, affine in `cos u3, sin u3`. The half-angle
//! substitution `x = tan(u/2)` for `u4, u5` (multiplying by `(1 + x4²)(1 + x5²)`) turns the 9
//! monomials into `x4^a x5^b` (`a, b ≤ 2`); the 6 equations and the same 6 times `x4` give 12
//! equations in the 12 monomials `x4^a x5^b` (`a ≤ 3, b ≤ 2`): `M(t) w = 0`.
//!
//! For the elimination joint we use `u3 = φ + v`, `t = tan(v/2)`, with a seeded offset `φ`
//! (a real linear-fractional change of `tan(u3/2)`): then `M(t) = A t² + B t + C` and
//! `t = ∞` is `u3 = φ + π`, a generic angle, so no solution sits at infinity and `A` is
//! invertible unless the pencil is singular.

// The chain algebra is shared with the derive macro: the same code prepares a robot at
// compile time (kinematics-codegen) and at load time (here).
pub(crate) use kinematics_schema::general6r::{
    Chain, LeftSide, M3, RightProgram, V3, add, cross, dot, mm, monomials, mtm, mv, rot, sub,
    transpose,
};

/// Converts a row over `(1, cos, sin) ⊗ (1, cos, sin)` (multiplied by `(1 + x4²)(1 + x5²)`)
/// into coefficients of `x4^a x5^b` (`a, b ≤ 2`), index `3 a + b`.
pub(crate) fn to_half_angle(row: &[f64; 9]) -> [f64; 9] {
    // (1 + x²)·1 = 1 + x², (1 + x²) cos = 1 − x², (1 + x²) sin = 2x.
    const T: [[f64; 3]; 3] = [[1.0, 0.0, 1.0], [1.0, 0.0, -1.0], [0.0, 2.0, 0.0]];
    let mut out = [0.0; 9];
    for i in 0..3 {
        for j in 0..3 {
            let s = row[3 * i + j];
            if s == 0.0 {
                continue;
            }
            for a in 0..3 {
                for b in 0..3 {
                    out[3 * a + b] += s * T[i][a] * T[j][b];
                }
            }
        }
    }
    out
}

/// The 12×12 matrix (row-major, flat) of 6 half-angle rows and the same rows times `x4`.
pub(crate) fn expand12(rows: &[[f64; 9]; 6]) -> [f64; 144] {
    let mut m = [0.0; 144];
    for (r, row) in rows.iter().enumerate() {
        for a in 0..3 {
            for b in 0..3 {
                m[r * 12 + 3 * a + b] = row[3 * a + b];
                m[(r + 6) * 12 + 3 * (a + 1) + b] = row[3 * a + b];
            }
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A seeded pseudo-random chain (generic geometry).
    fn chain(seed: u64) -> Chain {
        let mut s = seed;
        let mut next = move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut h = [[0.0; 3]; 6];
        for hk in &mut h {
            let v = [next(), next(), next()];
            let n = dot(&v, &v).sqrt();
            *hk = v.map(|x| x / n);
        }
        let p = std::array::from_fn(|_| [next(), next(), next()]);
        let axis = [0.6, 0.0, 0.8];
        Chain {
            h,
            p,
            r_6t: rot(&axis, next() * 3.0),
        }
    }

    #[test]
    fn both_sides_are_reproduced_by_their_coefficients_and_agree_at_a_solution() {
        for seed in 1..20 {
            let ch = chain(seed);
            let left = ch.left_side();
            let u = [0.3, -1.2, 2.5 * (seed as f64 / 20.0), 0.7, -2.9, 1.9];
            let (r, p) = ch.fk(&u);
            let (_, pr, z) = ch.reduce_pose(&r, &p);
            let y = ch.right_side(&pr, &z);
            // Direct evaluation of both sides (the module docs' formulas).
            let r3 = rot(&ch.h[2], u[2]);
            let r4 = rot(&ch.h[3], u[3]);
            let r5 = rot(&ch.h[4], u[4]);
            let pl = mv(
                &r3,
                &add(&ch.p[3], &mv(&r4, &add(&ch.p[4], &mv(&r5, &ch.p[5])))),
            );
            let ll = mv(&r3, &mv(&r4, &mv(&r5, &ch.h[5])));
            let direct_left = kinematics_schema::general6r::fourteen(&pl, &ll);
            let direct_right = ch.right(&pr, &z, u[0], u[1]);
            let m45 = monomials(u[3], u[4]);
            let m12 = monomials(u[0], u[1]);
            let (s3, c3) = u[2].sin_cos();
            for e in 0..14 {
                let fitted_left: f64 = (0..9)
                    .map(|k| {
                        (left.p[0][e][k] + c3 * left.p[1][e][k] + s3 * left.p[2][e][k]) * m45[k]
                    })
                    .sum();
                let fitted_right: f64 = (0..9).map(|k| y[e][k] * m12[k]).sum();
                assert!((fitted_left - direct_left[e]).abs() < 1e-12, "left {e}");
                assert!((fitted_right - direct_right[e]).abs() < 1e-12, "right {e}");
                assert!((direct_left[e] - direct_right[e]).abs() < 1e-12, "loop {e}");
            }
        }
    }

    #[test]
    fn reversed_chain_is_the_inverse_read_backwards() {
        let ch = chain(7);
        let rev = ch.reversed();
        let u = [0.4, 1.1, -0.3, 2.2, -1.7, 0.9];
        let (r, p) = ch.fk(&u);
        let mut ur = u;
        ur.reverse();
        let (rr, pr) = rev.fk(&ur);
        let rt = transpose(&r);
        let pinv = mv(&rt, &p).map(|v| -v);
        for i in 0..3 {
            assert!((pr[i] - pinv[i]).abs() < 1e-12);
            for j in 0..3 {
                assert!((rr[i][j] - rt[i][j]).abs() < 1e-12);
            }
        }
    }
}
