//! The dense linear algebra of the general 6R solver, hand-written on fixed-size arrays
//! (no allocation, plain `f64`) because it runs once per pose on small matrices:
//!
//! - the quadratic eigenvalue problem `det(A t² + B t + C) = 0` (12×12 real matrices) by a
//!   companion linearisation: when `A` is invertible (the module's random offset of the
//!   elimination angle makes it so unless the pencil is singular), the 24 roots are the
//!   eigenvalues of `[[0, I], [−A⁻¹C, −A⁻¹B]]`, computed by reduction to Hessenberg form by
//!   stabilised elimination and the Francis double-shift QR iteration, eigenvalues only (the
//!   EISPACK `elmhes`/`hqr` sequence);
//! - LU with partial pivoting (the `A⁻¹` products, the 1-norm condition of `A`, Newton steps);
//! - Householder QR with column pivoting (the left null space and least-squares solve of the
//!   right-hand elimination, the near-null space of `M(t)` at a root).

use nalgebra::{Matrix6, Vector6};

/// LU factors `P A = L U` of an `N×N` matrix with partial pivoting (row-major, `L` unit lower).
pub(crate) struct Lu<const N: usize> {
    lu: [[f64; N]; N],
    perm: [usize; N],
}

impl<const N: usize> Lu<N> {
    /// Factors `a`; `None` when a pivot is exactly zero or not finite.
    pub(crate) fn new(mut lu: [[f64; N]; N]) -> Option<Lu<N>> {
        let mut perm: [usize; N] = std::array::from_fn(|i| i);
        for k in 0..N {
            let mut p = k;
            for i in k + 1..N {
                if lu[i][k].abs() > lu[p][k].abs() {
                    p = i;
                }
            }
            let pivot = lu[p][k];
            if pivot == 0.0 || !pivot.is_finite() {
                return None;
            }
            lu.swap(k, p);
            perm.swap(k, p);
            // The pivot row and the rows below it, borrowed apart so that the update
            // vectorises.
            let (top, below) = lu.split_at_mut(k + 1);
            let pivot_row = &top[k];
            for row in below.iter_mut() {
                let f = row[k] / pivot;
                row[k] = f;
                if f != 0.0 {
                    for (x, &u) in row[k + 1..].iter_mut().zip(&pivot_row[k + 1..]) {
                        *x -= f * u;
                    }
                }
            }
        }
        Some(Lu { lu, perm })
    }

    /// `A⁻¹ b`.
    pub(crate) fn solve(&self, b: &[f64; N]) -> [f64; N] {
        let mut x: [f64; N] = std::array::from_fn(|i| b[self.perm[i]]);
        for i in 0..N {
            for j in 0..i {
                x[i] -= self.lu[i][j] * x[j];
            }
        }
        for i in (0..N).rev() {
            for j in i + 1..N {
                x[i] -= self.lu[i][j] * x[j];
            }
            x[i] /= self.lu[i][i];
        }
        x
    }

    /// `A⁻¹ B` for the `M` columns of `b` (row-major `N×M`) at once: each column gets exactly
    /// the operations of [`Lu::solve`] in the same order (so the same bits), with the loops
    /// over the columns innermost, where they vectorise.
    pub(crate) fn solve_many<const M: usize>(&self, b: &[[f64; M]; N]) -> [[f64; M]; N] {
        let mut x: [[f64; M]; N] = std::array::from_fn(|i| b[self.perm[i]]);
        for i in 0..N {
            let (done, rest) = x.split_at_mut(i);
            let xi = &mut rest[0];
            for (j, xj) in done.iter().enumerate() {
                let l = self.lu[i][j];
                for (v, w) in xi.iter_mut().zip(xj) {
                    *v -= l * w;
                }
            }
        }
        for i in (0..N).rev() {
            let (head, done) = x.split_at_mut(i + 1);
            let xi = &mut head[i];
            for (j, xj) in done.iter().enumerate() {
                let u = self.lu[i][i + 1 + j];
                for (v, w) in xi.iter_mut().zip(xj) {
                    *v -= u * w;
                }
            }
            let d = self.lu[i][i];
            for v in xi.iter_mut() {
                *v /= d;
            }
        }
        x
    }

    /// Smallest over largest pivot magnitude (a cheap singularity indicator).
    pub(crate) fn pivot_ratio(&self) -> f64 {
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        for i in 0..N {
            lo = lo.min(self.lu[i][i].abs());
            hi = hi.max(self.lu[i][i].abs());
        }
        if hi > 0.0 { lo / hi } else { 0.0 }
    }
}

fn to_rows<const N: usize>(m: &[f64]) -> [[f64; N]; N] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[i * N + j]))
}

/// The companion matrix's size.
const N2: usize = 24;

/// Complex roots `(re, im)` of `det(A t² + B t + C)` given the LU factors of `A` and its
/// reciprocal condition `rcond` ([`factor_with_rcond`]), or `None` when `A` is numerically
/// singular (`rcond` below `min_rcond`) or the QR iteration did not converge.
///
/// With a [`Deflation`] (the spurious roots `t = ±i` of the elimination, module docs of
/// [`Deflation`]) and when its subspace is invariant for this pose to rounding, only the
/// other 16 roots are computed and returned; otherwise all 24.
pub(crate) fn quadratic_eigenvalues(
    lu: &Lu<12>,
    rcond: f64,
    b: &[f64; 144],
    c: &[f64; 144],
    min_rcond: f64,
    deflation: Option<&Deflation>,
) -> Option<Vec<(f64, f64)>> {
    if rcond.is_nan() || rcond < min_rcond {
        return None;
    }
    // The lower block rows [−A⁻¹C, −A⁻¹B] of the companion matrix [[0, I], [X, Y]].
    // Right-hand sides [C, B], solved together.
    let rhs: [[f64; N2]; 12] = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            if j < 12 {
                c[i * 12 + j]
            } else {
                b[i * 12 + j - 12]
            }
        })
    });
    let low: [[f64; N2]; 12] = lu.solve_many(&rhs).map(|row| row.map(|v| -v));
    if low
        .as_flattened()
        .iter()
        .fold(false, |bad, v| bad | !v.is_finite())
    {
        return None;
    }
    if let Some(d) = deflation
        && let Some(mut t) = d.reduce(&low)
    {
        return eigenvalues(&mut t).map(|e| e.to_vec());
    }
    let mut comp = [[0.0f64; N2]; N2];
    for i in 0..12 {
        comp[i][12 + i] = 1.0;
        comp[12 + i] = low[i];
    }
    eigenvalues(&mut comp).map(|e| e.to_vec())
}

/// Dimension of the deflated invariant subspace (the roots `t = ±i`, 4 each).
const DEFLATED: usize = 8;
/// Dimension of its orthogonal complement.
const KEPT: usize = N2 - DEFLATED;

/// The spurious roots `t = ±i` of the elimination (module docs of the parent: the factor
/// `(1 + t²)⁴` of `det M(t)`), deflated by an orthogonal similarity prepared once per chain.
///
/// Why it is pose-independent: at `t = i`, `M(i) = 2 e^{−iφ} expand(N (P_c + i P_s) H)`
/// (`H` the half-angle change of monomials, `N` the pose's left null rows), and `P_c + i
/// P_s = (−K² + iK) X` on each rotated vector group, where `−K² + iK` has rank 1 (`K` the
/// skew matrix of joint 3's unit axis: eigenvalues `0, ±i`). Every `w` with `(P_c + i P_s) H
/// w[0..9] = 0` and `(P_c + i P_s) H w[3..12] = 0` — conditions on the left side alone —
/// is a null vector of `M(i)` for every pose, so `[w; i w]` is an eigenvector of the
/// companion matrix at `i` for every pose (its conjugate at `−i`). Their real and imaginary
/// parts span a real invariant subspace `V` (dimension 8 for a chain whose conditions have
/// rank 8); with `W` an orthonormal basis of its complement, the other 16 eigenvalues are
/// those of `Wᵀ C W`. Each pose checks that `V` is invariant to rounding (else the full
/// problem is solved), so the deflation never changes an answer beyond rounding.
#[derive(Clone, Debug)]
pub(crate) struct Deflation {
    /// Orthonormal basis of the invariant subspace (columns, as rows of this array).
    v: [[f64; N2]; DEFLATED],
    /// Orthonormal basis of its complement.
    w: [[f64; N2]; KEPT],
    /// The pose-independent part of `Wᵀ C W` (from the companion's `[0, I]` upper block
    /// rows): `Σ_{k<12} w_i[k] w_j[12 + k]`.
    base_w: [[f64; KEPT]; KEPT],
    /// The same for `Wᵀ C V`.
    base_v: [[f64; DEFLATED]; KEPT],
    /// The lower halves of the complement's basis, transposed: `w_low_t[k][i] = w_i[12 + k]`.
    w_low_t: [[f64; KEPT]; 12],
}

impl Deflation {
    /// From the left side's `P_c`, `P_s` (14×9, over `(1, cos u4, sin u4) ⊗ (1, cos u5, sin
    /// u5)`) and the half-angle map `half` (row over those monomials → row over `x4^a x5^b`).
    /// `None` when the conditions do not have rank exactly 8 (then nothing is deflated).
    pub(crate) fn new(
        pc: &[[f64; 9]; 14],
        ps: &[[f64; 9]; 14],
        half: impl Fn(&[f64; 9]) -> [f64; 9],
    ) -> Option<Deflation> {
        use nalgebra::{DMatrix, SymmetricEigen};
        // Complex conditions Z w = 0 (28×12) in real form [Zr −Zi; Zi Zr] [wr; wi] = 0.
        let mut z = DMatrix::<f64>::zeros(56, 24);
        for e in 0..14 {
            let (hr, hi) = (half(&pc[e]), half(&ps[e]));
            for (block, shift) in [(0usize, 0usize), (14, 3)] {
                let row = block + e;
                for k in 0..9 {
                    let col = k + shift;
                    z[(row, col)] = hr[k];
                    z[(row, 12 + col)] = -hi[k];
                    z[(28 + row, col)] = hi[k];
                    z[(28 + row, 12 + col)] = hr[k];
                }
            }
        }
        let scale = z.amax();
        if scale.is_nan() || scale <= 0.0 || !scale.is_finite() {
            return None;
        }
        let svd = z.svd(false, true);
        let vt = svd.v_t?;
        let sv = &svd.singular_values;
        let null: Vec<usize> = (0..sv.len()).filter(|&k| sv[k] <= 1e-10 * scale).collect();
        if null.len() != DEFLATED {
            return None;
        }
        // v(n) = [wr; −wi] for each real null vector n = (wr, wi): spans V (see above).
        let mut basis = DMatrix::<f64>::zeros(N2, DEFLATED);
        for (c, &k) in null.iter().enumerate() {
            for i in 0..12 {
                basis[(i, c)] = vt[(k, i)];
                basis[(12 + i, c)] = -vt[(k, 12 + i)];
            }
        }
        // Orthonormal bases of V and of its complement: eigenvectors of the projector V Vᵀ
        // computed from an orthonormalised V (thin SVD).
        let bs = basis.svd(true, false);
        let u = bs.u?;
        if bs.singular_values.iter().any(|&s| s < 1e-8) {
            return None;
        }
        let proj = &u * u.transpose();
        let eig = SymmetricEigen::new(proj);
        let mut v = [[0.0; N2]; DEFLATED];
        let mut w = [[0.0; N2]; KEPT];
        let (mut nv, mut nw) = (0, 0);
        for k in 0..N2 {
            let col: [f64; N2] = std::array::from_fn(|i| eig.eigenvectors[(i, k)]);
            if eig.eigenvalues[k] > 0.5 {
                if nv == DEFLATED {
                    return None;
                }
                v[nv] = col;
                nv += 1;
            } else {
                if nw == KEPT {
                    return None;
                }
                w[nw] = col;
                nw += 1;
            }
        }
        if nv != DEFLATED {
            return None;
        }
        let upper = |a: &[f64; N2], b: &[f64; N2]| (0..12).map(|k| a[k] * b[12 + k]).sum::<f64>();
        let base_w = std::array::from_fn(|i| std::array::from_fn(|j| upper(&w[i], &w[j])));
        let base_v = std::array::from_fn(|i| std::array::from_fn(|j| upper(&w[i], &v[j])));
        let w_low_t = std::array::from_fn(|k| std::array::from_fn(|i| w[i][12 + k]));
        Some(Deflation {
            v,
            w,
            base_w,
            base_v,
            w_low_t,
        })
    }

    /// `Wᵀ C W` (16×16) for the companion matrix `C = [[0, I], [low]]`, or `None` when `V` is
    /// not invariant to rounding for this pose (an entry of `Wᵀ C V` above `1e-10 ‖C‖`, max
    /// norm).
    fn reduce(&self, low: &[[f64; N2]; 12]) -> Option<[[f64; KEPT]; KEPT]> {
        // `w_iᵀ C x = Σ_{k<12} w_i[k] x[12 + k] + Σ_{k<12} w_i[12 + k] (low x)[k]`: the first
        // sum is precomputed, the second needs `low x` (12 entries). Each sum is accumulated
        // in index order from the neutral element of `f64: Sum` (so it has the bits of the
        // plain `.sum()`), several side by side so that the loops vectorise.
        let zero: f64 = std::iter::empty::<f64>().sum();
        let low_t: [[f64; 12]; N2] = std::array::from_fn(|k| std::array::from_fn(|i| low[i][k]));
        let low_times = |x: &[f64; N2]| -> [f64; 12] {
            let mut acc = [zero; 12];
            for (col, &xk) in low_t.iter().zip(x) {
                for (a, &l) in acc.iter_mut().zip(col) {
                    *a += l * xk;
                }
            }
            acc
        };
        // `lower(lx)[i] = Σ_k w_i[12 + k] lx[k]` for every `i`.
        let lower = |lx: &[f64; 12]| -> [f64; KEPT] {
            let mut acc = [zero; KEPT];
            for (row, &lk) in self.w_low_t.iter().zip(lx) {
                for (a, &w) in acc.iter_mut().zip(row) {
                    *a += w * lk;
                }
            }
            acc
        };
        // Largest |entry| (the entries are finite): max is exact, so lanes change nothing.
        let mut lanes = [1.0f64; 4];
        for quad in low.as_flattened().chunks_exact(4) {
            for (m, v) in lanes.iter_mut().zip(quad) {
                let a = v.abs();
                *m = if a > *m { a } else { *m };
            }
        }
        let norm = lanes.into_iter().fold(1.0f64, f64::max);
        for (j, x) in self.v.iter().enumerate() {
            let lv = lower(&low_times(x));
            for (i, l) in lv.iter().enumerate() {
                if (self.base_v[i][j] + l).abs() > 1e-10 * norm {
                    return None;
                }
            }
        }
        let mut out = [[0.0; KEPT]; KEPT];
        for (j, wj) in self.w.iter().enumerate() {
            let lw = lower(&low_times(wj));
            for (i, row) in out.iter_mut().enumerate() {
                row[j] = self.base_w[i][j] + lw[i];
            }
        }
        Some(out)
    }
}

/// LU of a 12×12 (row-major flat) matrix and its reciprocal 1-norm condition number
/// `1 / (‖A‖₁ ‖A⁻¹‖₁)` (the inverse formed explicitly: 12 solves, cheap at this size).
#[inline(never)]
pub(crate) fn factor_with_rcond(a: &[f64; 144]) -> Option<(Lu<12>, f64)> {
    let lu = Lu::<12>::new(to_rows::<12>(a))?;
    let identity: [[f64; 12]; 12] =
        std::array::from_fn(|i| std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }));
    let inverse = lu.solve_many(&identity);
    let mut norm_a = 0.0f64;
    let mut norm_inv = 0.0f64;
    for j in 0..12 {
        norm_a = norm_a.max((0..12).map(|i| a[i * 12 + j].abs()).sum());
        norm_inv = norm_inv.max((0..12).map(|i| inverse[i][j].abs()).sum());
    }
    let rc = 1.0 / (norm_a * norm_inv);
    Some((lu, if rc.is_finite() { rc } else { 0.0 }))
}

/// Eigenvalues of a general real `N×N` matrix (destroyed): Hessenberg reduction, Francis
/// double-shift QR. `None` when an eigenvalue needs more than 60 iterations. No balancing:
/// measured on the perturbed special robots (PUMA 560, ABB IRB 120), balancing the companion
/// matrix made near-multiple roots less accurate (fewer certified answers).
pub(crate) fn eigenvalues<const N: usize>(a: &mut [[f64; N]; N]) -> Option<[(f64, f64); N]> {
    hessenberg(a);
    hqr(a)
}

/// Reduction to upper Hessenberg form by Gaussian elimination with pivoting (a similarity;
/// EISPACK `elmhes`); entries below the subdiagonal are set to zero.
#[inline(never)]
fn hessenberg<const N: usize>(a: &mut [[f64; N]; N]) {
    for m in 1..N - 1 {
        let mut x = 0.0f64;
        let mut piv = m;
        for j in m..N {
            if a[j][m - 1].abs() > x.abs() {
                x = a[j][m - 1];
                piv = j;
            }
        }
        if piv != m {
            a.swap(piv, m);
            for row in a.iter_mut() {
                row.swap(piv, m);
            }
        }
        if x != 0.0 {
            for i in m + 1..N {
                let y = a[i][m - 1];
                if y != 0.0 {
                    let y = y / x;
                    a[i][m - 1] = 0.0;
                    let [pivot_row, row_i] = a.get_disjoint_mut([m, i]).expect("m < i < N");
                    for (v, &u) in row_i[m..].iter_mut().zip(&pivot_row[m..]) {
                        *v -= y * u;
                    }
                    for row in a.iter_mut() {
                        row[m] += y * row[i];
                    }
                }
            }
        }
    }
}

/// Eigenvalues of an upper Hessenberg matrix by the Francis double-shift QR iteration with
/// deflation (EISPACK `hqr`, eigenvalues only; exceptional shifts after 10 and 20 steps).
#[inline(never)]
fn hqr<const N: usize>(a: &mut [[f64; N]; N]) -> Option<[(f64, f64); N]> {
    let mut out = [(0.0, 0.0); N];
    let mut anorm = 0.0f64;
    for i in 0..N {
        for j in i.saturating_sub(1)..N {
            anorm += a[i][j].abs();
        }
    }
    if anorm == 0.0 {
        return Some(out);
    }
    let mut nn = N as isize - 1;
    let mut t = 0.0f64;
    while nn >= 0 {
        let n = nn as usize;
        let mut its = 0;
        loop {
            // Look for a single small subdiagonal element.
            let mut l = n;
            while l >= 1 {
                let mut s = a[l - 1][l - 1].abs() + a[l][l].abs();
                if s == 0.0 {
                    s = anorm;
                }
                if a[l][l - 1].abs() + s == s {
                    a[l][l - 1] = 0.0;
                    break;
                }
                l -= 1;
            }
            let mut x = a[n][n];
            if l == n {
                out[n] = (x + t, 0.0);
                nn -= 1;
                break;
            }
            let mut y = a[n - 1][n - 1];
            let mut w = a[n][n - 1] * a[n - 1][n];
            if l == n - 1 {
                // A 2×2 block: two real roots or a complex pair.
                let p = 0.5 * (y - x);
                let q = p * p + w;
                let z = q.abs().sqrt();
                x += t;
                if q >= 0.0 {
                    let z = p + z.copysign(p);
                    let hi = x + z;
                    let lo = if z != 0.0 { x - w / z } else { hi };
                    out[n - 1] = (hi, 0.0);
                    out[n] = (lo, 0.0);
                } else {
                    out[n - 1] = (x + p, z);
                    out[n] = (x + p, -z);
                }
                nn -= 2;
                break;
            }
            if its == 60 {
                return None;
            }
            if its == 10 || its == 20 {
                // Exceptional shift.
                t += x;
                for i in 0..=n {
                    a[i][i] -= x;
                }
                let s = a[n][n - 1].abs() + a[n - 1][n - 2].abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;
            // Look for two consecutive small subdiagonal elements.
            let mut m = n - 2;
            let (mut p, mut q, mut r);
            loop {
                let z = a[m][m];
                let r0 = x - z;
                let s0 = y - z;
                p = (r0 * s0 - w) / a[m + 1][m] + a[m][m + 1];
                q = a[m + 1][m + 1] - z - r0 - s0;
                r = a[m + 2][m + 1];
                let s = p.abs() + q.abs() + r.abs();
                p /= s;
                q /= s;
                r /= s;
                if m == l {
                    break;
                }
                let u = a[m][m - 1].abs() * (q.abs() + r.abs());
                let v = p.abs() * (a[m - 1][m - 1].abs() + z.abs() + a[m + 1][m + 1].abs());
                if u + v == v {
                    break;
                }
                m -= 1;
            }
            for i in m + 2..=n {
                a[i][i - 2] = 0.0;
                if i != m + 2 {
                    a[i][i - 3] = 0.0;
                }
            }
            // Double QR step on rows l..=n, columns m..=n.
            let mut k = m;
            while k < n {
                let mut xk = 0.0;
                if k != m {
                    p = a[k][k - 1];
                    q = a[k + 1][k - 1];
                    r = if k != n - 1 { a[k + 2][k - 1] } else { 0.0 };
                    xk = p.abs() + q.abs() + r.abs();
                    if xk != 0.0 {
                        p /= xk;
                        q /= xk;
                        r /= xk;
                    }
                }
                let s = (p * p + q * q + r * r).sqrt().copysign(p);
                if s != 0.0 {
                    if k == m {
                        if l != m {
                            a[k][k - 1] = -a[k][k - 1];
                        }
                    } else {
                        a[k][k - 1] = -s * xk;
                    }
                    p += s;
                    let xx = p / s;
                    let yy = q / s;
                    let zz = r / s;
                    q /= p;
                    r /= p;
                    // Row and column updates, split by the reflector's size (3, or 2 on
                    // the last step) so that the inner loops have no branch and no bounds
                    // checks (`k + 2 ≤ n < N`).
                    let mmin = if n < k + 3 { n } else { k + 3 };
                    if k + 2 <= n && n < N {
                        let [r0, r1, r2] = a
                            .get_disjoint_mut([k, k + 1, k + 2])
                            .expect("distinct rows in range");
                        // Zipped slices (no inclusive range, no index): the loop vectorises.
                        let (r0, r1, r2) = (&mut r0[k..=n], &mut r1[k..=n], &mut r2[k..=n]);
                        for ((a0, a1), a2) in r0.iter_mut().zip(r1.iter_mut()).zip(r2.iter_mut()) {
                            let pp = *a0 + q * *a1 + r * *a2;
                            *a2 -= pp * zz;
                            *a1 -= pp * yy;
                            *a0 -= pp * xx;
                        }
                        for row in &mut a[l..=mmin] {
                            let t = &mut row[k..k + 3];
                            let pp = xx * t[0] + yy * t[1] + zz * t[2];
                            t[2] -= pp * r;
                            t[1] -= pp * q;
                            t[0] -= pp;
                        }
                    } else {
                        let [r0, r1] = a
                            .get_disjoint_mut([k, k + 1])
                            .expect("distinct rows in range");
                        let (r0, r1) = (&mut r0[k..=n], &mut r1[k..=n]);
                        for (a0, a1) in r0.iter_mut().zip(r1.iter_mut()) {
                            let pp = *a0 + q * *a1;
                            *a1 -= pp * yy;
                            *a0 -= pp * xx;
                        }
                        for row in &mut a[l..=mmin] {
                            let pp = xx * row[k] + yy * row[k + 1];
                            row[k + 1] -= pp * q;
                            row[k] -= pp;
                        }
                    }
                }
                k += 1;
            }
            if l >= n - 1 {
                break;
            }
        }
    }
    if out
        .iter()
        .any(|(re, im)| !re.is_finite() || !im.is_finite())
    {
        return None;
    }
    Some(out)
}

/// Householder QR with column pivoting of an `R×C` matrix (`R ≥ C`): `A P = Q R`. The
/// reflectors are kept (below the diagonal, heads and factors apart) so that `Q` and `Qᵀ`
/// can be applied. Stored by columns, so that the reflector updates run over contiguous
/// memory.
pub(crate) struct Qr<const R: usize, const C: usize> {
    /// Column `j` of the factored matrix: `R` on and above the diagonal, reflector tails
    /// below.
    cols: [[f64; R]; C],
    /// Reflector heads `v[k][k]`.
    head: [f64; C],
    /// Reflector factors `β` (`H = I − β v vᵀ`; 0 for a skipped column).
    beta: [f64; C],
    /// Column `k` of `A P` is column `perm[k]` of `A`.
    pub perm: [usize; C],
}

impl<const R: usize, const C: usize> Qr<R, C> {
    /// Factors `a` (row-major).
    #[inline(never)]
    pub(crate) fn new(a: [[f64; C]; R]) -> Qr<R, C> {
        let mut cols: [[f64; R]; C] = std::array::from_fn(|j| std::array::from_fn(|i| a[i][j]));
        let mut head = [0.0; C];
        let mut beta = [0.0; C];
        let mut perm: [usize; C] = std::array::from_fn(|j| j);
        for k in 0..C {
            // Pivot: the remaining column of largest norm (recomputed: exact, and cheap here).
            let mut best = (k, -1.0);
            for (j, col) in cols.iter().enumerate().skip(k) {
                let n: f64 = col[k..].iter().map(|v| v * v).sum();
                if n > best.1 {
                    best = (j, n);
                }
            }
            let (p, norm2) = best;
            if p != k {
                cols.swap(k, p);
                perm.swap(k, p);
            }
            let alpha = norm2.sqrt();
            if alpha == 0.0 || !alpha.is_finite() {
                head[k] = 0.0;
                beta[k] = 0.0;
                continue;
            }
            let (done, rest) = cols.split_at_mut(k + 1);
            let v = &mut done[k];
            let x0 = v[k];
            let rkk = -alpha.copysign(x0);
            let v0 = x0 - rkk;
            // vᵀv = v0² + (alpha² − x0²).
            let vtv = v0 * v0 + (norm2 - x0 * x0);
            let b = if vtv > 0.0 { 2.0 / vtv } else { 0.0 };
            head[k] = v0;
            beta[k] = b;
            v[k] = rkk;
            let tail = &v[k + 1..];
            for col in rest.iter_mut() {
                let mut w = v0 * col[k];
                for (t, c) in tail.iter().zip(&col[k + 1..]) {
                    w += t * c;
                }
                let w = b * w;
                col[k] -= w * v0;
                for (c, t) in col[k + 1..].iter_mut().zip(tail) {
                    *c -= w * t;
                }
            }
        }
        Qr {
            cols,
            head,
            beta,
            perm,
        }
    }

    /// `|R_kk|`.
    pub(crate) fn diag(&self, k: usize) -> f64 {
        self.cols[k][k].abs()
    }

    /// `R_ij` (`i ≤ j`).
    pub(crate) fn r(&self, i: usize, j: usize) -> f64 {
        self.cols[j][i]
    }

    fn reflect(&self, k: usize, x: &mut [f64; R]) {
        let b = self.beta[k];
        if b == 0.0 {
            return;
        }
        let v = &self.cols[k];
        let mut w = self.head[k] * x[k];
        for i in k + 1..R {
            w += v[i] * x[i];
        }
        let w = b * w;
        x[k] -= w * self.head[k];
        for i in k + 1..R {
            x[i] -= w * v[i];
        }
    }

    /// `Qᵀ x`.
    pub(crate) fn qt(&self, mut x: [f64; R]) -> [f64; R] {
        for k in 0..C {
            self.reflect(k, &mut x);
        }
        x
    }

    /// `Q x`.
    pub(crate) fn q(&self, mut x: [f64; R]) -> [f64; R] {
        for k in (0..C).rev() {
            self.reflect(k, &mut x);
        }
        x
    }
}

/// Two near-null directions of a 12×12 matrix and rank indicators.
pub(crate) struct NullSpace {
    /// Unit vector `x` with `M x ≈ 0` (the direction of the smallest pivot).
    pub first: [f64; 12],
    /// A second unit vector completing the two-dimensional near-null space of the first 10
    /// pivots (meaningful when `second` is small).
    pub next: [f64; 12],
    /// `|R_10,10| / |R_00|` of the column-pivoted QR: the second-smallest singular value over
    /// the largest, to within a small factor.
    pub second: f64,
    /// `|R_99| / |R_00|`: the third-smallest over the largest, likewise.
    pub third: f64,
}

/// The near-null space of a 12×12 matrix (row-major flat) by QR with column pivoting: the
/// null vector solves `R z = 0` with the last pivoted coordinate set to 1.
#[inline(never)]
pub(crate) fn null_space(m: &[f64; 144]) -> NullSpace {
    let qr = Qr::<12, 12>::new(to_rows::<12>(m));
    let r0 = qr.diag(0).max(f64::MIN_POSITIVE);
    // Solves the first `rows[v]` rows of R z_v = 0 for z_v[..rows[v]], with the rest of z_v
    // given, for the three vectors side by side (each in the order of a plain back
    // substitution), then unpivots and normalises them.
    let back = |rows: [usize; 3], mut z: [[f64; 12]; 3]| -> [[f64; 12]; 3] {
        let top = rows.iter().copied().max().unwrap_or(0);
        for i in (0..top).rev() {
            let d = qr.r(i, i);
            for (zv, &rv) in z.iter_mut().zip(&rows) {
                if i < rv {
                    let mut s = 0.0;
                    for j in i + 1..12 {
                        s += qr.r(i, j) * zv[j];
                    }
                    zv[i] = if d != 0.0 { -s / d } else { 0.0 };
                }
            }
        }
        z.map(|zv| {
            let mut x = [0.0; 12];
            for (k, &p) in qr.perm.iter().enumerate() {
                x[p] = zv[k];
            }
            let n = x.iter().map(|v| v * v).sum::<f64>().sqrt();
            if n > 0.0 && n.is_finite() {
                x.map(|v| v / n)
            } else {
                [0.0; 12]
            }
        })
    };
    let unit = |k: usize| -> [f64; 12] { std::array::from_fn(|i| if i == k { 1.0 } else { 0.0 }) };
    let [first, a, b] = back([11, 10, 10], [unit(11), unit(10), unit(11)]);
    // The member of span{a, b} orthogonal to `first`.
    let pick = if a.iter().zip(&first).map(|(x, y)| x * y).sum::<f64>().abs()
        < b.iter().zip(&first).map(|(x, y)| x * y).sum::<f64>().abs()
    {
        a
    } else {
        b
    };
    let d: f64 = pick.iter().zip(&first).map(|(x, y)| x * y).sum();
    let mut next: [f64; 12] = std::array::from_fn(|k| pick[k] - d * first[k]);
    let n = next.iter().map(|v| v * v).sum::<f64>().sqrt();
    if n > 0.0 && n.is_finite() {
        next = next.map(|v| v / n);
    }
    NullSpace {
        first,
        next,
        second: qr.diag(10) / r0,
        third: qr.diag(9) / r0,
    }
}

/// Step `J⁻¹ e` of a 6×6 system by LU; when the Jacobian is nearly singular (pivot ratio
/// below `1e-10`), the least-squares step by SVD with directions below `1e-12` of the largest
/// singular value dropped, so that a singular Jacobian gives a bounded step.
pub(crate) fn solve6(j: &Matrix6<f64>, e: &Vector6<f64>) -> Vector6<f64> {
    let rows: [[f64; 6]; 6] = std::array::from_fn(|r| std::array::from_fn(|c| j[(r, c)]));
    if let Some(lu) = Lu::<6>::new(rows)
        && lu.pivot_ratio() > 1e-10
    {
        let x = lu.solve(&std::array::from_fn(|i| e[i]));
        return Vector6::from_column_slice(&x);
    }
    let svd = j.svd(true, true);
    let smax = svd.singular_values.max();
    svd.solve(e, 1e-12 * smax.max(f64::MIN_POSITIVE))
        .unwrap_or_else(|_| Vector6::zeros())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    fn lcg(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    /// The hand-written QR iteration agrees with nalgebra's real Schur form (a different
    /// implementation: Householder Hessenberg reduction) on random and badly scaled matrices.
    #[test]
    fn eigenvalues_match_nalgebra_schur() {
        for seed in 1..30u64 {
            let mut next = lcg(seed);
            let scale = |i: usize| 10f64.powi((i % 5) as i32 - 2);
            let m: [[f64; N2]; N2] =
                std::array::from_fn(|i| std::array::from_fn(|j| next() * scale(i) / scale(j)));
            let mut ours = m;
            let ev = eigenvalues(&mut ours).expect("converges");
            let reference = DMatrix::from_fn(N2, N2, |i, j| m[i][j])
                .complex_eigenvalues()
                .iter()
                .map(|z| (z.re, z.im))
                .collect::<Vec<_>>();
            for &(re, im) in &ev {
                let d = reference
                    .iter()
                    .map(|(r, i)| ((r - re).powi(2) + (i - im).powi(2)).sqrt())
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    d < 1e-8 * (1.0 + re.abs() + im.abs()),
                    "seed {seed}: {re} {im} off {d}"
                );
            }
            // Same multiset size: the trace is the sum of the eigenvalues.
            let trace: f64 = (0..N2).map(|i| m[i][i]).sum();
            let sum: f64 = ev.iter().map(|e| e.0).sum();
            assert!(
                (trace - sum).abs() < 1e-9 * (1.0 + trace.abs()),
                "seed {seed}"
            );
        }
    }

    #[test]
    fn lu_and_qr_solve_and_find_null_vectors() {
        let mut next = lcg(99);
        let a: [[f64; 12]; 12] = std::array::from_fn(|_| std::array::from_fn(|_| next()));
        let b: [f64; 12] = std::array::from_fn(|_| next());
        let x = Lu::new(a).unwrap().solve(&b);
        for i in 0..12 {
            let r: f64 = (0..12).map(|j| a[i][j] * x[j]).sum::<f64>() - b[i];
            assert!(r.abs() < 1e-12);
        }
        // Rank 11: last row = combination of the others, so one null vector.
        let mut s = a;
        for j in 0..12 {
            s[11][j] = 0.3 * a[0][j] - 1.7 * a[5][j];
        }
        let st: [f64; 144] = std::array::from_fn(|k| s[k % 12][k / 12]); // transpose
        let ns = null_space(&st);
        for i in 0..12 {
            let r: f64 = (0..12).map(|j| st[i * 12 + j] * ns.first[j]).sum();
            assert!(r.abs() < 1e-12, "row {i}: {r}");
        }
        assert!(ns.second > 1e-6);
        // Q is orthogonal and Qᵀ Q x = x.
        let qr = Qr::<14, 8>::new(std::array::from_fn(|_| std::array::from_fn(|_| next())));
        let v: [f64; 14] = std::array::from_fn(|_| next());
        let back = qr.q(qr.qt(v));
        for i in 0..14 {
            assert!((back[i] - v[i]).abs() < 1e-13);
        }
    }
}
