//! The pose-independent preparation of the general 6R solver, shared by the derive macro (at
//! compile time) and the runtime interpreter (at load time), so that both prepare a robot with
//! the same code: the chain variants, their left-side coefficient matrices and the linear map
//! that gives the right-side coefficients of a pose.
//!
//! The equations are those of the runtime's `kinematics::ik::general6r` (Raghavan & Roth's 14
//! functions in product-of-exponentials form; derivation in its `elimination` module). With
//! `R_i = rot(h_i, u_i)`, `R_d = R_0T r_6tᵀ`, `p' = p_0T − p01 − R_d p6t` and `z = R_d h6`:
//!
//! ```text
//! left  (u3, u4, u5):  p_L = R3 (p34 + R4 (p45 + R5 p56)),        l_L = R3 R4 R5 h6
//! right (u1, u2):      p_R = R2ᵀ (R1ᵀ p' − p12) − p23,           l_R = R2ᵀ R1ᵀ z
//! ```
//!
//! and the 14 functions `fourteen(p, l) = [p, l, p·p, p·l, p×l, (p·p) l − 2 (p·l) p]` of each
//! side agree. Each side is bilinear in `(1, cos, sin)` of its two outer angles, so its
//! coefficients follow exactly from its values on the grid `{0, π/2, π}²` (cosines and sines
//! taken exactly as 0, ±1).
//!
//! # The right side is linear in the pose's own 14 functions
//!
//! At fixed `(u1, u2)` the right side is `p = M p' + c`, `l = M z` with the rotation
//! `M = R2ᵀ R1ᵀ` and `c = −R2ᵀ p12 − p23`. Because `M` is a rotation,
//!
//! ```text
//! p·p = p'·p' + 2 (Mᵀc)·p' + |c|²          p·l = p'·z + (Mᵀc)·z
//! p×l = M (p'×z) + c × M z
//! (p·p) l − 2 (p·l) p = M ((p'·p') z − 2 (p'·z) p') − 2 c × M (p'×z)
//!                       + |c|² M z − 2 (p'·z) c − 2 c (Mᵀc)·z
//! ```
//!
//! (the cross terms `2 (c·Mp') Mz − 2 (c·Mz) Mp'` are `2 c × (Mz × Mp')` by the triple
//! product). So every right-side function is a *constant linear combination* of
//! `F = [1, fourteen(p', z)]` (15 entries), and so is every right coefficient: `Y = K F`
//! with a pose-independent `K` (14×9×15, [`RightMap`]). The derive macro writes `K F` out as
//! straight-line code with the robot's constants folded; the interpreter evaluates the same
//! `K` as a matrix product. Both replace the 9 evaluations of the right half per pose.

// Index loops over small matrices read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

use crate::classify::{Family, classify};
use crate::geometry::KinematicForm;
use crate::model::RobotModel;
use std::fmt;

/// 3-vector.
pub type V3 = [f64; 3];
/// Row-major 3×3 matrix.
pub type M3 = [[f64; 3]; 3];

/// `a · b`.
#[inline]
pub fn dot(a: &V3, b: &V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
/// `a × b`.
#[inline]
pub fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
/// `a + b`.
#[inline]
pub fn add(a: &V3, b: &V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
/// `a − b`.
#[inline]
pub fn sub(a: &V3, b: &V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
/// `s a`.
#[inline]
pub fn scale(s: f64, a: &V3) -> V3 {
    [s * a[0], s * a[1], s * a[2]]
}
/// `m v`.
#[inline]
pub fn mv(m: &M3, v: &V3) -> V3 {
    [dot(&m[0], v), dot(&m[1], v), dot(&m[2], v)]
}
/// `mᵀ v`.
#[inline]
pub fn mtv(m: &M3, v: &V3) -> V3 {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}
/// `a b`.
#[inline]
pub fn mm(a: &M3, b: &M3) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    r
}
/// `a bᵀ`.
#[inline]
pub fn mmt(a: &M3, b: &M3) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = dot(&a[i], &b[j]);
        }
    }
    r
}
/// `aᵀ b`.
#[inline]
pub fn mtm(a: &M3, b: &M3) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = a[0][i] * b[0][j] + a[1][i] * b[1][j] + a[2][i] * b[2][j];
        }
    }
    r
}
/// `aᵀ`.
#[inline]
pub fn transpose(a: &M3) -> M3 {
    [
        [a[0][0], a[1][0], a[2][0]],
        [a[0][1], a[1][1], a[2][1]],
        [a[0][2], a[1][2], a[2][2]],
    ]
}
/// Skew matrix `[k]×` (`[k]× v = k × v`).
#[inline]
pub fn skew(k: &V3) -> M3 {
    [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]]
}
/// Rotation about the unit axis `k` by the angle whose cosine and sine are `c, s` (Rodrigues).
#[inline]
pub fn rot_cs(k: &V3, c: f64, s: f64) -> M3 {
    let v = 1.0 - c;
    [
        [
            c + k[0] * k[0] * v,
            k[0] * k[1] * v - k[2] * s,
            k[0] * k[2] * v + k[1] * s,
        ],
        [
            k[1] * k[0] * v + k[2] * s,
            c + k[1] * k[1] * v,
            k[1] * k[2] * v - k[0] * s,
        ],
        [
            k[2] * k[0] * v - k[1] * s,
            k[2] * k[1] * v + k[0] * s,
            c + k[2] * k[2] * v,
        ],
    ]
}
/// Rotation by `angle` (radians) about the unit axis `k` (Rodrigues).
#[inline]
pub fn rot(k: &V3, angle: f64) -> M3 {
    let (s, c) = angle.sin_cos();
    rot_cs(k, c, s)
}

/// The 14 Raghavan–Roth functions of a (point, direction) pair: `[p, l, p·p, p·l, p×l,
/// (p·p) l − 2 (p·l) p]`.
#[inline]
pub fn fourteen(p: &V3, l: &V3) -> [f64; 14] {
    let pp = dot(p, p);
    let pl = dot(p, l);
    let c = cross(p, l);
    let r = sub(&scale(pp, l), &scale(2.0 * pl, p));
    [
        p[0], p[1], p[2], l[0], l[1], l[2], pp, pl, c[0], c[1], c[2], r[0], r[1], r[2],
    ]
}

/// The grid `{0, π/2, π}` as exact `(cos, sin)` pairs.
const GRID_CS: [(f64, f64); 3] = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0)];

/// 3-point rule along one angle: values at `0, π/2, π` of `α + β cos u + γ sin u` → `(α, β, γ)`.
#[inline]
fn rule(v0: f64, v90: f64, v180: f64) -> [f64; 3] {
    let a = 0.5 * (v0 + v180);
    [a, 0.5 * (v0 - v180), v90 - a]
}

/// Coefficients over `(1, cos a, sin a) ⊗ (1, cos b, sin b)` (index `3 i + j`) of a bilinear
/// function of `(a, b)` with `N` components, from its values `f[ia][ib]` on the grid `{0, π/2, π}²`.
pub fn bilinear_coefficients<const N: usize>(f: &[[[f64; N]; 3]; 3]) -> [[f64; 9]; N] {
    let mut out = [[0.0; 9]; N];
    for (e, row) in out.iter_mut().enumerate() {
        // First along b for each grid a, then along a.
        let mut along_b = [[0.0; 3]; 3];
        for ia in 0..3 {
            along_b[ia] = rule(f[ia][0][e], f[ia][1][e], f[ia][2][e]);
        }
        for j in 0..3 {
            let c = rule(along_b[0][j], along_b[1][j], along_b[2][j]);
            for i in 0..3 {
                row[3 * i + j] = c[i];
            }
        }
    }
    out
}

/// The monomials `(1, cos a, sin a) ⊗ (1, cos b, sin b)` (index `3 i + j`).
pub fn monomials(a: f64, b: f64) -> [f64; 9] {
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = b.sin_cos();
    let x = [1.0, ca, sa];
    let y = [1.0, cb, sb];
    let mut m = [0.0; 9];
    for i in 0..3 {
        for j in 0..3 {
            m[3 * i + j] = x[i] * y[j];
        }
    }
    m
}

/// Pose-independent coefficients of the left side of one chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeftSide {
    /// `P0, Pc, Ps` (14×9 each, over `(1, cos u4, sin u4) ⊗ (1, cos u5, sin u5)`):
    /// `P(u3) = P0 + cos u3 Pc + sin u3 Ps`, and the left side's 14 functions are `P(u3) m45`.
    pub p: [[[f64; 9]; 14]; 3],
}

/// The pose-independent linear map of the right side: the right coefficient matrix `Y` (14×9,
/// over `(1, cos u1, sin u1) ⊗ (1, cos u2, sin u2)`) of a reduced pose is
/// `Y[e][col] = Σ_k k[e][col][k] F[k]` with `F = [1, fourteen(p', z)]` (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RightMap {
    /// `K`, indexed `[function][monomial][entry of F]`.
    pub k: [[[f64; 15]; 9]; 14],
}

impl RightMap {
    /// `Y = K F` for the reduced pose `(p', z)` (see [`Chain::reduce_pose`]).
    #[inline]
    pub fn apply(&self, pr: &V3, z: &V3) -> [[f64; 9]; 14] {
        let f14 = fourteen(pr, z);
        let mut f = [1.0; 15];
        f[1..].copy_from_slice(&f14);
        std::array::from_fn(|e| {
            std::array::from_fn(|col| {
                let k = &self.k[e][col];
                let mut s = 0.0;
                for j in 0..15 {
                    s += k[j] * f[j];
                }
                s
            })
        })
    }
}

/// Relative size below which a coefficient of a [`RightProgram`] counts as zero: exact zeros of
/// the geometry (zero lengths, axes along frame axes) come out of the preparation as a few ulps.
pub const RIGHT_DROP: f64 = 1e-15;

/// The right side of one chain as a fixed sequence of floating-point operations on the target
/// `(r, p)` (the chain's orientation and scaled length unit): what the derive macro writes out
/// as straight-line code and what the interpreter runs from this data, so that both compute the
/// same bits.
///
/// `p'_i = p_i + Σ point[i]`, `z_i = Σ axis[i]`, `F = [1, fourteen(p', z)]` and
/// `Y[e][col] = Σ terms[starts[n]..starts[n + 1]]` with `n = 9 e + col`: each sum is taken left
/// to right over its terms `(index, coefficient)`, the first term starting the sum. In `point`
/// the index `j < 3` means `r[i][j]` and `3` the constant 1; in `axis` it is `r[i][j]`; in
/// `terms` it is the entry of `F`. Coefficients with magnitude at most [`RIGHT_DROP`] times the
/// largest of their kind are left out.
#[derive(Clone, Debug, PartialEq)]
pub struct RightProgram {
    /// Terms of `p'_i − p_i`: `−p01` (index 3) first, then `−(r_6tᵀ p6t)_j r[i][j]`.
    pub point: [Vec<(usize, f64)>; 3],
    /// Terms of `z_i`: `(r_6tᵀ h6)_j r[i][j]`.
    pub axis: [Vec<(usize, f64)>; 3],
    /// Terms of the 126 entries of `Y`, concatenated in row-major order.
    pub terms: Vec<(usize, f64)>,
    /// `terms[starts[n]..starts[n + 1]]` are those of entry `n = 9 e + col`.
    pub starts: Vec<usize>,
    /// The non-empty entries `(n, start, length)` sorted by length: [`RightProgram::eval`]
    /// runs them in this order so that the inner loop's trip count changes only a few times
    /// per pose (a trip count that changes from entry to entry is mispredicted).
    by_length: Vec<(usize, usize, usize)>,
}

/// A sum taken left to right, the first term starting it (`0.0` when there is none): the
/// evaluation order of generated code.
#[inline]
fn ordered_sum(terms: impl Iterator<Item = f64>) -> f64 {
    let mut acc: Option<f64> = None;
    for t in terms {
        acc = Some(match acc {
            None => t,
            Some(s) => s + t,
        });
    }
    acc.unwrap_or(0.0)
}

impl RightProgram {
    /// The program of `chain` (module docs: `Y = K F`).
    pub fn new(chain: &Chain) -> RightProgram {
        let k = chain.right_map().k;
        let a = mtv(&chain.r_6t, &chain.p[6]);
        let w = mtv(&chain.r_6t, &chain.h[5]);
        let pose_max = a
            .iter()
            .chain(&w)
            .chain(&chain.p[0])
            .fold(1.0f64, |m, v| m.max(v.abs()));
        let keep_pose = |c: f64| c.abs() > RIGHT_DROP * pose_max;
        let point = std::array::from_fn(|i| {
            std::iter::once((3, -chain.p[0][i]))
                .chain((0..3).map(|j| (j, -a[j])))
                .filter(|&(_, c)| keep_pose(c))
                .collect()
        });
        let axis = std::array::from_fn(|_| {
            (0..3)
                .map(|j| (j, w[j]))
                .filter(|&(_, c)| keep_pose(c))
                .collect()
        });
        let kmax = k
            .iter()
            .flatten()
            .flatten()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        let mut terms = Vec::new();
        let mut starts = vec![0];
        for row in &k {
            for entry in row {
                terms.extend(
                    entry
                        .iter()
                        .enumerate()
                        .filter(|&(_, c)| c.abs() > RIGHT_DROP * kmax)
                        .map(|(j, &c)| (j, c)),
                );
                starts.push(terms.len());
            }
        }
        let mut by_length: Vec<(usize, usize, usize)> = (0..126)
            .map(|n| (n, starts[n], starts[n + 1] - starts[n]))
            .filter(|&(_, _, len)| len > 0)
            .collect();
        by_length.sort_by_key(|&(n, _, len)| (len, n));
        RightProgram {
            point,
            axis,
            terms,
            starts,
            by_length,
        }
    }

    /// The reduced pose `(p', z)` of the target `(r, p)`, in the program's order.
    #[inline]
    pub fn reduced(&self, r: &M3, p: &V3) -> (V3, V3) {
        let pr = std::array::from_fn(|i| {
            let mut s = p[i];
            for &(j, c) in &self.point[i] {
                s += if j == 3 { c } else { c * r[i][j] };
            }
            s
        });
        let z =
            std::array::from_fn(|i| ordered_sum(self.axis[i].iter().map(|&(j, c)| c * r[i][j])));
        (pr, z)
    }

    /// The right-side coefficient matrix `Y` (14×9) of the target `(r, p)`.
    pub fn eval(&self, r: &M3, p: &V3) -> [[f64; 9]; 14] {
        let (pr, z) = self.reduced(r, p);
        let f14 = fourteen(&pr, &z);
        let mut f = [1.0; 15];
        f[1..].copy_from_slice(&f14);
        let mut y = [0.0; 126];
        for &(n, start, len) in &self.by_length {
            let terms = &self.terms[start..start + len];
            // `c · 1` is `c` exactly, so the constant needs no branch.
            let mut s = terms[0].1 * f[terms[0].0];
            for &(j, c) in &terms[1..] {
                s += c * f[j];
            }
            y[n] = s;
        }
        std::array::from_fn(|e| std::array::from_fn(|col| y[9 * e + col]))
    }
}

/// A 6R chain in product-of-exponentials form (a [`KinematicForm`]'s data): `R_0T = rot(h1,
/// u1) … rot(h6, u6) r_6t`, `p_0T = p01 + R01 p12 + … + R06 p6t`, base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chain {
    /// Unit axes `h1..h6`.
    pub h: [V3; 6],
    /// Offsets `p01, …, p6t` (the solver's length unit: metres divided by the chain's scale).
    pub p: [V3; 7],
    /// Rotation of the last frame relative to frame 6 (row-major).
    pub r_6t: M3,
}

impl Chain {
    /// `X(u4, u5)`: the left point and direction without `R3`, as their 14 functions.
    fn left_x(&self, c4: f64, s4: f64, c5: f64, s5: f64) -> [f64; 14] {
        let r4 = rot_cs(&self.h[3], c4, s4);
        let r5 = rot_cs(&self.h[4], c5, s5);
        let q = add(&self.p[3], &mv(&r4, &add(&self.p[4], &mv(&r5, &self.p[5]))));
        let m = mv(&r4, &mv(&r5, &self.h[5]));
        fourteen(&q, &m)
    }

    /// The left-side coefficient matrices (pose-independent).
    pub fn left_side(&self) -> LeftSide {
        let mut f = [[[0.0; 14]; 3]; 3];
        for (ia, &(ca, sa)) in GRID_CS.iter().enumerate() {
            for (ib, &(cb, sb)) in GRID_CS.iter().enumerate() {
                f[ia][ib] = self.left_x(ca, sa, cb, sb);
            }
        }
        let x = bilinear_coefficients(&f);
        // R3 = E0 + cos u3 Ec + sin u3 Es with E0 = I + K², Ec = −K², Es = K.
        let k = skew(&self.h[2]);
        let k2 = mm(&k, &k);
        let mut e0 = k2;
        for (i, row) in e0.iter_mut().enumerate() {
            row[i] += 1.0;
        }
        let ec = k2.map(|r| r.map(|v| -v));
        let es = k;
        let mut p = [[[0.0; 9]; 14]; 3];
        for (which, e) in [e0, ec, es].iter().enumerate() {
            // Vector groups at rows 0, 3, 8, 11 are rotated by R3; scalars 6, 7 are not.
            for &g in &[0usize, 3, 8, 11] {
                for i in 0..3 {
                    for col in 0..9 {
                        p[which][g + i][col] = (0..3).map(|j| e[i][j] * x[g + j][col]).sum();
                    }
                }
            }
            if which == 0 {
                p[0][6] = x[6];
                p[0][7] = x[7];
            }
        }
        LeftSide { p }
    }

    /// Rotation of frame 6 `R_d`, the reduced point `p'` and the axis-6 direction `z` of a
    /// pose `(R_0T, p_0T)`.
    #[inline]
    pub fn reduce_pose(&self, r_0t: &M3, p_0t: &V3) -> (M3, V3, V3) {
        let rd = mmt(r_0t, &self.r_6t);
        let pr = sub(&sub(p_0t, &self.p[0]), &mv(&rd, &self.p[6]));
        let z = mv(&rd, &self.h[5]);
        (rd, pr, z)
    }

    /// The right side's 14 functions at `(u1, u2)` (given by cosine and sine) for the reduced
    /// pose `(p', z)`.
    pub fn right_cs(
        &self,
        pr: &V3,
        z: &V3,
        (c1, s1): (f64, f64),
        (c2, s2): (f64, f64),
    ) -> [f64; 14] {
        let r1 = rot_cs(&self.h[0], c1, s1);
        let r2 = rot_cs(&self.h[1], c2, s2);
        let a = sub(&mtv(&r1, pr), &self.p[1]);
        let p = sub(&mtv(&r2, &a), &self.p[2]);
        let l = mtv(&r2, &mtv(&r1, z));
        fourteen(&p, &l)
    }

    /// The right side's 14 functions at `(u1, u2)` (radians) for the reduced pose `(p', z)`.
    pub fn right(&self, pr: &V3, z: &V3, u1: f64, u2: f64) -> [f64; 14] {
        let (s1, c1) = u1.sin_cos();
        let (s2, c2) = u2.sin_cos();
        self.right_cs(pr, z, (c1, s1), (c2, s2))
    }

    /// The right-side coefficient matrix `Y` (14×9) of a reduced pose, from 9 evaluations of
    /// the right side on the grid (the direct method; [`Chain::right_map`] gives the same
    /// matrix as a linear map of the pose).
    pub fn right_side(&self, pr: &V3, z: &V3) -> [[f64; 9]; 14] {
        let mut f = [[[0.0; 14]; 3]; 3];
        for (ia, &a) in GRID_CS.iter().enumerate() {
            for (ib, &b) in GRID_CS.iter().enumerate() {
                f[ia][ib] = self.right_cs(pr, z, a, b);
            }
        }
        bilinear_coefficients(&f)
    }

    /// The pose-independent map `K` with `right_side(p', z) = K [1, fourteen(p', z)]`
    /// (module docs): for each grid point the 14×15 matrix `G` of the right side as a linear
    /// function of `F`, then the grid rule applied to `G`'s columns.
    pub fn right_map(&self) -> RightMap {
        // g[ia][ib][k][e]: column k of G at grid point (ia, ib), as an N = 14 vector per k.
        let mut g = [[[[0.0; 14]; 15]; 3]; 3];
        for (ia, &(c1, s1)) in GRID_CS.iter().enumerate() {
            for (ib, &(c2, s2)) in GRID_CS.iter().enumerate() {
                let r1 = rot_cs(&self.h[0], c1, s1);
                let r2 = rot_cs(&self.h[1], c2, s2);
                // M = R2ᵀ R1ᵀ, c = −R2ᵀ p12 − p23.
                let m = transpose(&mm(&r1, &r2));
                let c = sub(&scale(-1.0, &mtv(&r2, &self.p[1])), &self.p[2]);
                let mtc = mtv(&m, &c);
                let cc = dot(&c, &c);
                let cm = mm(&skew(&c), &m);
                let col = &mut g[ia][ib];
                // F = [1, p'(1..4), z(4..7), p'·p'(7), p'·z(8), p'×z(9..12), last(12..15)].
                for i in 0..3 {
                    col[0][i] = c[i];
                    for j in 0..3 {
                        col[1 + j][i] = m[i][j];
                        col[4 + j][3 + i] = m[i][j];
                        col[9 + j][8 + i] = m[i][j];
                        col[4 + j][8 + i] = cm[i][j];
                        col[12 + j][11 + i] = m[i][j];
                        col[9 + j][11 + i] = -2.0 * cm[i][j];
                        col[4 + j][11 + i] = cc * m[i][j] - 2.0 * c[i] * mtc[j];
                    }
                    col[8][11 + i] = -2.0 * c[i];
                }
                col[7][6] = 1.0;
                col[0][6] = cc;
                col[8][7] = 1.0;
                for j in 0..3 {
                    col[1 + j][6] = 2.0 * mtc[j];
                    col[4 + j][7] = mtc[j];
                }
            }
        }
        let mut k = [[[0.0; 15]; 9]; 14];
        for j in 0..15 {
            let f: [[[f64; 14]; 3]; 3] =
                std::array::from_fn(|ia| std::array::from_fn(|ib| g[ia][ib][j]));
            let y = bilinear_coefficients(&f);
            for e in 0..14 {
                for col in 0..9 {
                    k[e][col][j] = y[e][col];
                }
            }
        }
        RightMap { k }
    }

    /// Forward kinematics in the form's formula: `(R_0T, p_0T)`.
    pub fn fk(&self, u: &[f64; 6]) -> (M3, V3) {
        let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let mut p = self.p[0];
        for i in 0..6 {
            r = mm(&r, &rot(&self.h[i], u[i]));
            p = add(&p, &mv(&r, &self.p[i + 1]));
        }
        (mm(&r, &self.r_6t), p)
    }

    /// The chain read from the tip (module docs of [`crate::geometry`]): base = last frame at
    /// home, axis `k` = −(axis `7 − k`) there, variable `k` = `u_{7−k}`, target `T⁻¹`.
    pub fn reversed(&self) -> Chain {
        let r = self.r_6t;
        let mut o = [[0.0; 3]; 6];
        let mut acc = self.p[0];
        for (i, oi) in o.iter_mut().enumerate() {
            if i > 0 {
                acc = add(&acc, &self.p[i]);
            }
            *oi = acc;
        }
        let tip = add(&o[5], &self.p[6]);
        let to_tip = |x: &V3| mtv(&r, &sub(x, &tip));
        let mut h = [[0.0; 3]; 6];
        let mut orev = [[0.0; 3]; 6];
        for k in 0..6 {
            h[k] = scale(-1.0, &mtv(&r, &self.h[5 - k]));
            orev[k] = to_tip(&o[5 - k]);
        }
        let mut p = [[0.0; 3]; 7];
        p[0] = orev[0];
        for k in 1..6 {
            p[k] = sub(&orev[k], &orev[k - 1]);
        }
        p[6] = sub(&to_tip(&[0.0; 3]), &orev[5]);
        Chain {
            h,
            p,
            r_6t: transpose(&r),
        }
    }

    /// The chain with every axis turned and every inner offset moved by about `eps` (seeded
    /// pseudo-random directions), so that special geometry (intersecting, parallel,
    /// perpendicular axes) becomes generic.
    pub fn perturbed(&self, eps: f64, seed: u64) -> Chain {
        let mut rng = seed;
        let mut next = move || {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((rng >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut out = *self;
        for h in &mut out.h {
            let d = [next() * eps, next() * eps, next() * eps];
            let v = add(h, &d);
            let n = dot(&v, &v).sqrt();
            *h = v.map(|x| x / n);
        }
        for p in &mut out.p[1..6] {
            *p = add(p, &[next() * eps, next() * eps, next() * eps]);
        }
        out
    }
}

/// Sizes of the seeded perturbations of the perturbed variant pairs, tried in this order
/// (radians for the axes, scaled length units for the offsets). A smaller one keeps the
/// perturbed roots closer to the exact ones; a larger one separates roots that the exact
/// geometry makes multiple (measured: 1e-4 certifies the KUKA KR 6 and the CRX-10iA, 1e-3 the
/// PUMA 560).
pub const PERTURBATIONS: [f64; 2] = [1e-4, 1e-3];

/// Seeds of the perturbations of the forward and the reversed chain.
const SEEDS: [u64; 2] = [0x6a09_e667, 0xbb67_ae85];

/// One variant of the chain, prepared: forward or reversed, exact or perturbed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variant {
    /// The variant's chain (scaled lengths).
    pub chain: Chain,
    /// Its left-side coefficients.
    pub left: LeftSide,
    /// Whether this is the reversed chain (elimination joint 4 of the original; target `T⁻¹`,
    /// answers read backwards).
    pub reversed: bool,
    /// Whether the chain is a perturbed copy (candidates only; answers are polished and
    /// verified on the exact chain).
    pub perturbed: bool,
}

impl Variant {
    fn new(chain: Chain, reversed: bool, perturbed: bool) -> Variant {
        Variant {
            chain,
            left: chain.left_side(),
            reversed,
            perturbed,
        }
    }
}

/// Why a general 6R solver could not be prepared.
#[derive(Clone, Debug, PartialEq)]
pub enum General6rError {
    /// An entry of the form is not finite.
    NonFinite,
    /// The model is not a simple chain (one motion per joint, invertible coupling).
    NotSimpleChain(String),
    /// The model does not have six revolute motions.
    NotSixRevolute(String),
    /// Axis `index` (0-based) is not a unit vector (norm given).
    NotUnitAxis {
        /// 0-based axis index.
        index: usize,
        /// Its norm.
        norm: f64,
    },
}

impl fmt::Display for General6rError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            General6rError::NonFinite => write!(f, "the kinematic form has a non-finite entry"),
            General6rError::NotSimpleChain(e) | General6rError::NotSixRevolute(e) => {
                write!(f, "the general 6R solver needs six revolute motions: {e}")
            }
            General6rError::NotUnitAxis { index, norm } => {
                write!(f, "axis {} is not a unit vector (norm {norm})", index + 1)
            }
        }
    }
}

impl std::error::Error for General6rError {}

/// Everything the general 6R solver prepares without a pose: the length scale, the original
/// chain, the six variants (forward, reversed, then a forward and a reversed perturbed copy for
/// each of [`PERTURBATIONS`]) with their left sides, and the joint coupling. Plain data, so
/// generated code holds it in a `static`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prepared6r {
    /// Length scale (metres) dividing every offset of the variants, so the equations are of
    /// order one.
    pub scale: f64,
    /// The original chain (metres), for verification.
    pub original: Chain,
    /// The variants, in the order the solver tries them.
    pub variants: [Variant; 6],
    /// `C⁻¹` (row-major): joints `q = C⁻¹ u`, when prepared from a robot model.
    pub joints_from_motion: Option<[[f64; 6]; 6]>,
}

impl Prepared6r {
    /// Prepares a kinematic form (axes must be unit vectors, entries finite).
    pub fn new(form: &KinematicForm) -> Result<Prepared6r, General6rError> {
        let finite = form.h.iter().flatten().all(|v| v.is_finite())
            && form.p.iter().flatten().all(|v| v.is_finite())
            && form.r_6t.iter().flatten().all(|v| v.is_finite());
        if !finite {
            return Err(General6rError::NonFinite);
        }
        for (index, h) in form.h.iter().enumerate() {
            let norm = dot(h, h).sqrt();
            if (norm - 1.0).abs() > 1e-9 {
                return Err(General6rError::NotUnitAxis { index, norm });
            }
        }
        let original = Chain {
            h: form.h,
            p: form.p,
            r_6t: form.r_6t,
        };
        let total: f64 = form.p.iter().map(|p| dot(p, p).sqrt()).sum();
        let scale = if total > 1e-9 { total / 7.0 } else { 1.0 };
        let mut scaled = original;
        for p in &mut scaled.p {
            *p = p.map(|v| v / scale);
        }
        let rev = scaled.reversed();
        let variants = [
            Variant::new(scaled, false, false),
            Variant::new(rev, true, false),
            Variant::new(scaled.perturbed(PERTURBATIONS[0], SEEDS[0]), false, true),
            Variant::new(rev.perturbed(PERTURBATIONS[0], SEEDS[1]), true, true),
            Variant::new(scaled.perturbed(PERTURBATIONS[1], SEEDS[0]), false, true),
            Variant::new(rev.perturbed(PERTURBATIONS[1], SEEDS[1]), true, true),
        ];
        Ok(Prepared6r {
            scale,
            original,
            variants,
            joints_from_motion: None,
        })
    }

    /// Prepares a validated robot model of six revolute joints whose motion variables are an
    /// invertible linear map of the joints (`u = C q`, e.g. FANUC's `J2 + J3`).
    pub fn from_model(model: &RobotModel) -> Result<Prepared6r, General6rError> {
        let chain = classify(model)
            .chain
            .map_err(|e| General6rError::NotSimpleChain(e.to_string()))?;
        let form = chain
            .kinematic_form()
            .map_err(|e| General6rError::NotSixRevolute(e.to_string()))?;
        let mut prepared = Prepared6r::new(&form)?;
        let mut c = [[0.0; 6]; 6];
        for (row, src) in c.iter_mut().zip(&chain.coupling_inverse) {
            row.copy_from_slice(src);
        }
        prepared.joints_from_motion = Some(c);
        Ok(prepared)
    }

    /// The preparation the IK driver (and the derive macro) uses for `model`: `Some` only for
    /// a six-revolute simple chain with no closed form ([`Family::General`]) whose joint
    /// coupling is an integer matrix with an integer inverse (angles are solved modulo 2π).
    pub fn for_model(model: &RobotModel) -> Option<Prepared6r> {
        let structure = classify(model);
        if structure.family != Family::General {
            return None;
        }
        let chain = structure.chain.as_ref().ok()?;
        let integer = |m: &[Vec<f64>]| m.iter().flatten().all(|c| (c - c.round()).abs() <= 1e-12);
        if !integer(&chain.coupling) || !integer(&chain.coupling_inverse) {
            return None;
        }
        Prepared6r::from_model(model).ok()
    }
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
        Chain {
            h,
            p,
            r_6t: rot(&[0.6, 0.0, 0.8], next() * 3.0),
        }
    }

    /// `K F` reproduces the 9-evaluation right side, and both reproduce the right side's
    /// direct evaluation at random `(u1, u2)` (independent of the grid rule).
    #[test]
    fn right_map_equals_the_grid_evaluation_and_the_direct_right_side() {
        for seed in 1..30 {
            let ch = chain(seed);
            let map = ch.right_map();
            let u = [0.3, -1.2, 2.5 * (seed as f64 / 30.0), 0.7, -2.9, 1.9];
            let (r, p) = ch.fk(&u);
            let (_, pr, z) = ch.reduce_pose(&r, &p);
            let grid = ch.right_side(&pr, &z);
            let linear = map.apply(&pr, &z);
            for e in 0..14 {
                for col in 0..9 {
                    let (a, b) = (grid[e][col], linear[e][col]);
                    assert!(
                        (a - b).abs() < 1e-12 * (1.0 + a.abs()),
                        "{seed} {e} {col}: {a} {b}"
                    );
                }
            }
            for (u1, u2) in [(0.4, -2.2), (1.9, 0.8), (-3.0, 2.7)] {
                let direct = ch.right(&pr, &z, u1, u2);
                let m = monomials(u1, u2);
                for e in 0..14 {
                    let fitted: f64 = (0..9).map(|k| linear[e][k] * m[k]).sum();
                    assert!((fitted - direct[e]).abs() < 1e-12, "{seed} {e}");
                }
            }
        }
    }

    /// The program (zero coefficients left out, fixed order) computes `K F` of the reduced
    /// pose to rounding, on generic chains and on a chain with axes along the frame axes.
    #[test]
    fn right_program_equals_the_dense_map() {
        let mut special = chain(5);
        special.h = [
            [0.0, 0.0, 1.0],
            [0.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
        ];
        special.p[1] = [0.0; 3];
        for ch in (1..20).map(chain).chain([special]) {
            let map = ch.right_map();
            let program = RightProgram::new(&ch);
            assert!(program.terms.len() <= 14 * 9 * 15);
            let u = [0.9, -0.4, 1.3, -2.2, 0.6, 2.8];
            let (r, p) = ch.fk(&u);
            let (_, pr, z) = ch.reduce_pose(&r, &p);
            let (pr2, z2) = program.reduced(&r, &p);
            for i in 0..3 {
                assert!((pr[i] - pr2[i]).abs() < 1e-14 && (z[i] - z2[i]).abs() < 1e-14);
            }
            let dense = map.apply(&pr, &z);
            let sparse = program.eval(&r, &p);
            for (a, b) in dense.iter().flatten().zip(sparse.iter().flatten()) {
                assert!((a - b).abs() < 1e-13 * (1.0 + a.abs()), "{a} {b}");
            }
        }
    }

    /// The left and right sides agree at the generating joint vector (the loop closes).
    #[test]
    fn both_sides_agree_at_a_solution() {
        for seed in 1..20 {
            let ch = chain(seed);
            let left = ch.left_side();
            let map = ch.right_map();
            let u = [0.3, -1.2, 2.5 * (seed as f64 / 20.0), 0.7, -2.9, 1.9];
            let (r, p) = ch.fk(&u);
            let (_, pr, z) = ch.reduce_pose(&r, &p);
            let y = map.apply(&pr, &z);
            let m45 = monomials(u[3], u[4]);
            let m12 = monomials(u[0], u[1]);
            let (s3, c3) = u[2].sin_cos();
            for e in 0..14 {
                let l: f64 = (0..9)
                    .map(|k| {
                        (left.p[0][e][k] + c3 * left.p[1][e][k] + s3 * left.p[2][e][k]) * m45[k]
                    })
                    .sum();
                let rr: f64 = (0..9).map(|k| y[e][k] * m12[k]).sum();
                assert!((l - rr).abs() < 1e-12, "{seed} {e}: {l} {rr}");
            }
        }
    }

    #[test]
    fn bad_forms_are_refused() {
        let ch = chain(3);
        let mut form = KinematicForm {
            h: ch.h,
            p: ch.p,
            r_6t: ch.r_6t,
        };
        assert!(Prepared6r::new(&form).is_ok());
        form.h[2] = [0.0, 0.0, 2.0];
        assert_eq!(
            Prepared6r::new(&form),
            Err(General6rError::NotUnitAxis {
                index: 2,
                norm: 2.0
            })
        );
        form.p[1][0] = f64::NAN;
        assert_eq!(Prepared6r::new(&form), Err(General6rError::NonFinite));
    }
}
