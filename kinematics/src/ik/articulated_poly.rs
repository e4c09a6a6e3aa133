//! The articulated offset-DUJ arm reduced to **one trigonometric polynomial in θ1**, and a
//! certified isolation of all of its real roots on the circle.
//!
//! # The elimination
//! Frame 0 (before the first DH row), `P` the commanded `{H}` origin, `ŷ` its y axis (unit),
//! arm lengths `L1, L2, L3` of Table A.6 and the wrist offset `L`. With
//! `e = (c1, s1, 0)`, `e⊥ = (−s1, c1, 0)`, `ẑ_F = (c1 cψ, s1 cψ, sψ)` (`ψ = θ2 + θ3`), the
//! forearm origin of offset class `σ` is `W = P − k (ẑ_F + ŷ)`, `k = σ L / |ẑ_F + ŷ|`
//! ([`crate::ik::complete`]'s chart 1). With the degree-1 trigonometric polynomials in θ1
//!
//! ```text
//! A = e⊥·P,  B = e·ŷ,  C = e⊥·ŷ,  a = e·P − L1,   and the constants b = P_z, y_z = ŷ_z,
//! ```
//!
//! `g1 = e⊥·W = A − k C = 0` gives `k = A/C` (so `σ = sign(A/C)`), and `k² (2 + 2 ẑ_F·ŷ) = L²`
//! with `ẑ_F·ŷ = B cψ + y_z sψ` is
//!
//! ```text
//! (I)   2A²B cψ + 2A² y_z sψ = L²C² − 2A².
//! ```
//!
//! The elbow closes (`|(e·W − L1 − L3 cψ, W_z − L3 sψ)| = L2`) times `C²` is
//! `(aC − AB)² + (bC − A y_z)² + (A + L3 C)² − L2²C² − 2(A + L3 C)[(aC − AB) cψ + (bC − A y_z) sψ] = 0`;
//! times `A`, with (I) substituted for `A(B cψ + y_z sψ)` and `B² + C² + y_z² = 1`, it is
//! divisible by `C`:
//!
//! ```text
//! (II)  2A(A + L3 C)(a cψ + b sψ) = r2,
//!       r2 = A C (a² + b² − A² + L3² − L2² + L²) − 2A²(aB + b y_z) + L3 L² C².
//! ```
//!
//! Both are linear in `(cψ, sψ)`; by Cramer (one factor `A` removed from each determinant)
//! `cψ = Xc/Dt`, `sψ = Xs/Dt` with
//!
//! ```text
//! Dt = 4A²(A + L3 C)(bB − y_z a)                      (degree 4),
//! Xc = 2b Q (A + L3 C) − 2A y_z r2,   Q = L²C² − 2A²   (degree 5),
//! Xs = 2A B r2 − 2a Q (A + L3 C)                      (degree 6),
//! ```
//!
//! and `cψ² + sψ² = 1` is `F = Xc² + Xs² − Dt² = 0`, nominal degree 12 in θ1.
//! `F = Dt² (|z|² − 1)` with `z = (Xc, Xs)/Dt`, and at `C = 0` (two points on the circle)
//! `z = (−B, −y_z)`; by (I) the component of `z` along `(B, y_z)` (of norm `sqrt(1 − C²)`) is
//! `−1 + O(C²)`, and the perpendicular one is `O(C)`, so `|z|² − 1 = O(C²)`: `C²` divides `F`
//! exactly, and
//!
//! ```text
//! H(θ1) = F(θ1) / C(θ1)²
//! ```
//!
//! is the univariate equation (its coefficients above degree [`H_DEGREE`] = 6 come out at
//! rounding level — the leading terms of `F` cancel — so at most 12 real roots, i.e. at most
//! 24 solutions with the wrist twins, the maximum the ERRATA observed). Each real root with
//! `C ≠ 0` and `Dt ≠ 0` is exactly one root `(θ1, ψ, σ)` of the reduced system: (I) and (II)
//! hold, `A ≠ 0` (else (I) forces `C = 0`), so `k = A/C ≠ 0` and `g1 = g2 = 0`. Conversely
//! every root of the reduced system with `C ≠ 0` is a root of `H`. The arm follows in closed
//! form: `θ2 = atan2(W_z − L3 sψ, e·W − L1 − L3 cψ)`, `θ3 = ψ − θ2`.
//!
//! # The certificate
//! *Where to look.* Every solution has `|A| = |e⊥·(P − W)| ≤ |P − W| = L`, so θ1 lies on the
//! two arcs of half-width `asin(L/ρ)` around the azimuth of `P` and its opposite
//! (`ρ = |P_h|`; the whole circle when `ρ ≤ L`), widened by a relative 1e-6.
//!
//! *Values.* At a point, `H` and its derivatives of orders 1..=5 come first from the
//! coefficients (`HPoly::eval_coefficients`, with pose-constant error bounds), which is
//! cheap; where that leaves an arc undecided, `H` and `H'` are replaced by the scalar
//! formulas above evaluated on first-order jets in θ1 (`sharpen`) with a rigorous running
//! error bound per component (standard model `fl(x ∘ y) = (x ∘ y)(1 + δ)`, `|δ| ≤ u`,
//! second-order terms kept; `sin_cos` within 2u). This matters: on the arcs `F` is of order
//! `L⁴` while its Fourier coefficients are of order `ρ⁴`, so any evaluation through the global
//! coefficients loses about 8 digits and cannot separate the close roots the narrow arcs hold.
//! Both bounds are rigorous, and the smaller is kept. On an arc narrower than 1e-4 rad still
//! undecided, `H` to `H'''` come from the same formulas on third-order Taylor series
//! (`sharpen_deep`): near clustered roots the coefficients' `H''` and `H'''` carry errors of
//! the coefficients' scale (about 1e-7 of it), which would force arcs far narrower than
//! the roots' spacing (a benchmark pose with four roots within 3e-5 rad needed 1,290 arcs
//! with them, 153 with the local ones). Within 1e-3 rad of a zero of `C` (the azimuth of
//! `ŷ_h`, where `F/C²` divides by nearly zero and the local bounds explode) the Taylor
//! coefficients of `H` at the zero itself come from the series of `F` and `C²` shifted by two
//! orders (`F = C² H`, `C² = g₂t² + …`; the rounding-size `g₀`, `g₁` terms bounded with the
//! global norms), and `H` to `H'''` near it from that cubic with the remainder bounded by
//! `M4` (`Expansion`); without it, one random pose in about 3,000 got stuck there and paid
//! the subdivision (2 ms).
//!
//! *Taylor bound.* The third derivative is bounded globally by `M3 = Σ k³ (|c_k| + |s_k| +
//! err_k)` from the coefficients of `H` (products on fixed arrays, exact division by `C` twice
//! in the exponential form; `err_k = COEFF_GAMMA · M_k` with `M_k` the same pipeline on
//! absolute values, `COEFF_GAMMA` = 1e-12 ≈ 4,500u against fewer than 300 dependent operations
//! per coefficient, and the dropped coefficients above degree 6 added in full). It only
//! multiplies `r³`, so its pessimism costs bisections, never correctness.
//!
//! *Isolation.* Each arc is cut into `ARC_GRID` pieces (the whole circle into `GRID`). A
//! piece of half-width `r` whose end expansions keep `|H|` above its error bound (same sign
//! at both ends) holds no root; one whose end expansions keep `H'` away from 0 with one sign
//! is strictly monotone, and so is one whose end expansions keep `H''` of one sign while `H'`
//! has the same certain sign at both ends (`H'` is then monotone between two values of one
//! sign). Other pieces are bisected. A maximal run of consecutive monotone pieces with one
//! sign of `H'` holds at most one root, and exactly one if the signs of `H` at its ends —
//! which must be certain, i.e. beyond the error bound — differ; its bracket is the tightest
//! the certain signs at the run's interior arc ends give. The caller polishes the root on
//! the 2-D reduced system from the bracket's secant point and keeps the result only if it
//! stays in the bracket (then it is the bracket's one root); otherwise θ1 is first refined
//! by safeguarded Newton on `H` inside the bracket ([`refine_root`]).
//!
//! *Windows.* A piece narrower than [`MIN_ARC`] still undecided, or a run end with an
//! uncertain sign (a near-double root, e.g. two solutions merging at a workspace boundary,
//! or roots clustered in θ1), makes the isolation *stuck* at that point: the arc of
//! half-width 1e-4 rad around it (merged with any window it touches) becomes a [`Window`],
//! and the isolation restarts on the rest of that segment, whose pieces must then start and
//! end at certain signs of `H`. At most [`MAX_WINDOWS`] windows; the caller (the complete
//! solver) searches each in 2-D, where such roots are far apart in ψ. A root whose
//! closed-form recovery stays ill-conditioned after refinement (`|C|` or `|Dt|` too small:
//! `k = A/C` or Cramer's rule) is returned without ψ ([`ArmRoot::recovered`]); the caller
//! finds its ψ and σ by Newton in 2-D from the two ψ of equation (I) ([`psi_candidates`])
//! and keeps the limit only if its θ1 stays in the bracket (a simple root of `H` has one ψ
//! and σ). A degenerate `H` (`ŷ` vertical), more windows than allowed, too many roots —
//! each makes [`roots`] give up with a reason, and the caller runs the interval subdivision
//! instead. So an answer from here is certified whenever it is given: every root of `H`
//! outside the windows is listed, and the windows' roots are the caller's.

use std::f64::consts::PI;

/// Highest degree of any intermediate trigonometric polynomial (`F`, degree 12).
const NT: usize = 13;

/// Degree of `H = F / C²` (the nominal degree 10 of the quotient drops to 6: the leading
/// terms of `F` cancel).
pub const H_DEGREE: usize = 6;

/// Most real roots of `H` on the circle (`2 · H_DEGREE`).
pub const MAX_ROOTS: usize = 2 * H_DEGREE;

/// Relative rounding-error bound of a coefficient of `H` (see the module docs).
const COEFF_GAMMA: f64 = 1e-12;

/// Number of arcs of the initial isolation grid when θ1 ranges over the whole circle.
const GRID: usize = 64;

/// Number of arcs of the initial isolation grid on each of the two arcs `|A| ≤ L`.
const ARC_GRID: usize = 8;

/// Phase of the grid: generic, so that no root of a pose with "round" angles sits on a grid
/// point by symmetry.
const GRID_PHASE: f64 = 0.012_345_678_9;

/// An arc narrower than this (radians) still undecided after [`sharpen`] gets the
/// third-order local series ([`sharpen_deep`]); wider arcs are bisected first (the usual
/// poses decide their arcs well above it, so they never pay for the deeper series).
const DEEP_ARC: f64 = 1e-4;

/// An arc narrower than this (radians) that is still undecided makes [`roots`] give up.
pub const MIN_ARC: f64 = 1e-9;

/// A root with `|C| < MIN_C · |ŷ_h|` is given up (the offset `k = A/C` is ill-conditioned).
const MIN_C: f64 = 1e-5;

/// A root with `|Dt|` below this times its magnitude bound is given up.
const MIN_DT: f64 = 1e-9;

/// A trigonometric polynomial `Σ c_k cos kθ + s_k sin kθ` of degree `n` (`s_0` unused).
#[derive(Clone, Copy, Debug)]
struct Tp {
    c: [f64; NT],
    s: [f64; NT],
    n: usize,
}

/// Magnitude bound of a [`Tp`]: `m_k ≥` the sum of `|c| + |s|` of every term entering
/// coefficient `k`.
#[derive(Clone, Copy, Debug)]
struct Mag {
    m: [f64; NT],
    n: usize,
}

impl Tp {
    fn cst(x: f64) -> Tp {
        let mut t = Tp {
            c: [0.0; NT],
            s: [0.0; NT],
            n: 0,
        };
        t.c[0] = x;
        t
    }
    /// `c0 + c1 cos θ + s1 sin θ`.
    fn lin(c0: f64, c1: f64, s1: f64) -> Tp {
        let mut t = Tp::cst(c0);
        t.c[1] = c1;
        t.s[1] = s1;
        t.n = 1;
        t
    }
    fn add(&self, o: &Tp) -> Tp {
        let mut t = *self;
        t.n = self.n.max(o.n);
        for k in 0..=o.n {
            t.c[k] += o.c[k];
            t.s[k] += o.s[k];
        }
        t
    }
    fn sub(&self, o: &Tp) -> Tp {
        self.add(&o.scale(-1.0))
    }
    fn scale(&self, x: f64) -> Tp {
        let mut t = *self;
        for k in 0..=t.n {
            t.c[k] *= x;
            t.s[k] *= x;
        }
        t
    }
    fn mul(&self, o: &Tp) -> Tp {
        let n = self.n + o.n;
        debug_assert!(n < NT);
        let mut t = Tp::cst(0.0);
        t.n = n;
        for j in 0..=self.n {
            let (ac, as_) = (self.c[j], self.s[j]);
            for k in 0..=o.n {
                let (bc, bs) = (o.c[k], o.s[k]);
                // cos j cos k = ½[cos(j+k) + cos(j−k)], sin j sin k = ½[cos(j−k) − cos(j+k)],
                // cos j sin k = ½[sin(j+k) − sin(j−k)], sin j cos k = ½[sin(j+k) + sin(j−k)].
                t.c[j + k] += 0.5 * (ac * bc - as_ * bs);
                t.s[j + k] += 0.5 * (ac * bs + as_ * bc);
                let dc = 0.5 * (ac * bc + as_ * bs);
                let ds = 0.5 * (as_ * bc - ac * bs);
                if j >= k {
                    t.c[j - k] += dc;
                    t.s[j - k] += ds;
                } else {
                    t.c[k - j] += dc;
                    t.s[k - j] -= ds;
                }
            }
        }
        t.s[0] = 0.0;
        t
    }
}

impl Mag {
    fn of(t: &Tp) -> Mag {
        let mut m = Mag {
            m: [0.0; NT],
            n: t.n,
        };
        for k in 0..=t.n {
            m.m[k] = t.c[k].abs() + t.s[k].abs();
        }
        m
    }
    fn add(&self, o: &Mag) -> Mag {
        let mut t = *self;
        t.n = self.n.max(o.n);
        for k in 0..=o.n {
            t.m[k] += o.m[k];
        }
        t
    }
    fn scale(&self, x: f64) -> Mag {
        let mut t = *self;
        for k in 0..=t.n {
            t.m[k] *= x.abs();
        }
        t
    }
    fn mul(&self, o: &Mag) -> Mag {
        let n = self.n + o.n;
        let mut t = Mag { m: [0.0; NT], n };
        for j in 0..=self.n {
            for k in 0..=o.n {
                let p = 0.5 * self.m[j] * o.m[k];
                t.m[j + k] += p;
                t.m[j.abs_diff(k)] += p;
            }
        }
        t
    }
}

/// A trigonometric polynomial with its magnitude bound.
#[derive(Clone, Copy, Debug)]
struct Tm {
    t: Tp,
    m: Mag,
}

impl Tm {
    fn exact(t: Tp) -> Tm {
        Tm { t, m: Mag::of(&t) }
    }
    fn add(&self, o: &Tm) -> Tm {
        Tm {
            t: self.t.add(&o.t),
            m: self.m.add(&o.m),
        }
    }
    fn sub(&self, o: &Tm) -> Tm {
        Tm {
            t: self.t.sub(&o.t),
            m: self.m.add(&o.m),
        }
    }
    fn scale(&self, x: f64) -> Tm {
        Tm {
            t: self.t.scale(x),
            m: self.m.scale(x),
        }
    }
    fn mul(&self, o: &Tm) -> Tm {
        Tm {
            t: self.t.mul(&o.t),
            m: self.m.mul(&o.m),
        }
    }
}

/// The articulated robot's constants (Table A.6 lengths and the wrist offset), metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArticulatedLengths {
    /// Shoulder offset `L1`.
    pub l1: f64,
    /// Upper-arm length `L2`.
    pub l2: f64,
    /// Forearm length `L3`.
    pub l3: f64,
    /// DUJ wrist offset `L`.
    pub l: f64,
}

/// `H`'s coefficients (degree [`H_DEGREE`]) with their error bounds.
#[derive(Clone, Copy, Debug)]
struct HPoly {
    c: [f64; H_DEGREE + 1],
    s: [f64; H_DEGREE + 1],
    /// Error bound of coefficient `k` (of `|Δc_k| + |Δs_k|`).
    err: [f64; H_DEGREE + 1],
    /// `Σ k^j (|c_k| + |s_k| + err_k)`, `j = 0..=6` (bounds on `|H^(j)|` everywhere).
    norms: [f64; 7],
    /// Error bounds of `H^(j)`, `j = 0..=5`, evaluated from the coefficients
    /// ([`HPoly::eval_coefficients`]): the coefficients' own errors plus the evaluation's,
    /// the same at every θ.
    e_coef: [f64; 6],
}

/// Value and first two derivatives of `H` at `θ`, and bounds on their errors.
#[derive(Clone, Copy, Debug)]
struct Eval {
    /// `H` and its derivatives of orders 1..=5.
    d: [f64; 6],
    /// Error bounds of `d`.
    e: [f64; 6],
    /// Whether `H` and `H'` come from the local evaluation ([`sharpen`]).
    sharp: bool,
    /// Whether `H` to `H'''` come from the third-order local evaluation ([`sharpen_deep`]).
    deep: bool,
    /// `sin θ`, `cos θ` (for [`sharpen`]).
    sc: (f64, f64),
    /// `θ` (radians, as given to [`coarse`]).
    theta: f64,
}

impl HPoly {
    /// `H` and its derivatives of orders 1..=5 at the angle whose sine and cosine are `s1`,
    /// `c1`, from the coefficients, with the pose-constant error bounds [`HPoly::e_coef`].
    /// Cheap, but on the arcs only a few digits of `H` and `H'` survive (see the module
    /// docs); [`sharpen`] replaces them by the local evaluation where that matters.
    fn eval_coefficients(&self, s1: f64, c1: f64) -> Eval {
        let (mut ck, mut sk) = (1.0, 0.0);
        let mut d = [0.0; 6];
        d[0] = self.c[0];
        for k in 1..=H_DEGREE {
            (ck, sk) = (ck * c1 - sk * s1, ck * s1 + sk * c1);
            let kf = k as f64;
            let (c, s) = (self.c[k], self.s[k]);
            // d^j/dθ^j (c cos kθ + s sin kθ) = k^j (c cos(kθ + jπ/2) + s sin(kθ + jπ/2)),
            // written out (the powers of k are exact).
            let even = c * ck + s * sk;
            let odd = s * ck - c * sk;
            let (k2, k3) = (kf * kf, kf * kf * kf);
            d[0] += even;
            d[1] += kf * odd;
            d[2] += k2 * -even;
            d[3] += k3 * -odd;
            d[4] += (k3 * kf) * even;
            d[5] += (k3 * k2) * odd;
        }
        Eval {
            d,
            e: self.e_coef,
            sharp: false,
            deep: false,
            sc: (s1, c1),
            theta: f64::NAN,
        }
    }
}

#[cfg(test)]
impl HPoly {
    /// `H(θ)` from the coefficients, one harmonic at a time (tests only: an independent
    /// check of [`HPoly::eval_coefficients`]'s recurrence).
    fn value(&self, theta: f64) -> f64 {
        (0..=H_DEGREE)
            .map(|k| {
                let (s, c) = (k as f64 * theta).sin_cos();
                self.c[k] * c + self.s[k] * s
            })
            .sum()
    }
}

/// Unit roundoff of `f64` (round to nearest).
const U: f64 = f64::EPSILON / 2.0;

/// A truncated Taylor series in θ1 (`v[k]` = k-th derivative / k!, `k < N`) with absolute
/// error bounds on each component, propagated by running error analysis in the standard
/// model of floating-point arithmetic (`fl(x ∘ y) = (x ∘ y)(1 + δ)`, `|δ| ≤ u`),
/// second-order terms included, so the bounds are rigorous for the computed inputs.
/// `N = 2` is the first-order jet of [`sharpen`], `N = 4` the third-order one of
/// [`sharpen_deep`].
#[derive(Clone, Copy, Debug)]
struct J<const N: usize> {
    v: [f64; N],
    e: [f64; N],
}

impl<const N: usize> J<N> {
    /// `c0 + cc cos θ + ss sin θ` from the Taylor series of `cos θ` and `sin θ` (each
    /// component of which is within 3 units roundoff: `sin_cos` within 2, the division by
    /// `k!` one more; the `θ` argument itself is exact).
    fn lin(c0: f64, cc: f64, ss: f64, cj: &[f64; N], sj: &[f64; N]) -> J<N> {
        let mut j = J {
            v: [0.0; N],
            e: [0.0; N],
        };
        for i in 0..N {
            j.v[i] = cc * cj[i] + ss * sj[i];
            let w = if i < 2 { 4.0 } else { 5.0 };
            j.e[i] = w * U * ((cc * cj[i]).abs() + (ss * sj[i]).abs());
        }
        j.v[0] += c0;
        j.e[0] += 2.0 * U * (c0.abs() + j.v[0].abs());
        j
    }
    fn cst(x: f64) -> J<N> {
        let mut j = J {
            v: [0.0; N],
            e: [0.0; N],
        };
        j.v[0] = x;
        j.e[0] = U * x.abs();
        j
    }
    fn add(&self, o: &J<N>) -> J<N> {
        let mut j = *self;
        for i in 0..N {
            j.v[i] += o.v[i];
            j.e[i] += o.e[i] + U * j.v[i].abs();
        }
        j
    }
    fn sub(&self, o: &J<N>) -> J<N> {
        let mut j = *self;
        for i in 0..N {
            j.v[i] -= o.v[i];
            j.e[i] += o.e[i] + U * j.v[i].abs();
        }
        j
    }
    fn scale(&self, x: f64) -> J<N> {
        let mut j = *self;
        for i in 0..N {
            j.v[i] *= x;
            j.e[i] = j.e[i] * x.abs() + U * j.v[i].abs();
        }
        j
    }
    fn mul(&self, o: &J<N>) -> J<N> {
        let (a, b) = (&self.v, &o.v);
        let (ea, eb) = (&self.e, &o.e);
        // Error of one product x·y with errors ex, ey.
        let pe = |x: f64, ex: f64, y: f64, ey: f64| x.abs() * ey + y.abs() * ex + ex * ey;
        let mut j = J {
            v: [0.0; N],
            e: [0.0; N],
        };
        for k in 0..N {
            // Σ_{i+l=k} a_i b_l: k + 1 rounded products and k additions, within (k + 2) u
            // of the sum of the terms' sizes (one u for a single product).
            let (mut v, mut size, mut err) = (0.0, 0.0, 0.0);
            for i in 0..=k {
                let t = a[k - i] * b[i];
                v += t;
                size += t.abs();
                err += pe(a[k - i], ea[k - i], b[i], eb[i]);
            }
            j.v[k] = v;
            let w = if k == 0 { 1.0 } else { (k + 2) as f64 };
            j.e[k] = err + w * U * size;
        }
        j
    }
}

/// `H = F/C²` and its derivatives up to order 5 at `θ`, all from the coefficients
/// ([`HPoly::eval_coefficients`]).
fn coarse(h: &HPoly, theta: f64) -> Eval {
    let (s, c) = theta.sin_cos();
    Eval {
        theta,
        ..h.eval_coefficients(s, c)
    }
}

/// One pose's data for the local evaluations: the `{H}` origin `p` and y axis `y` (frame 0),
/// the lengths, `H`'s coefficients, and the expansions of `H` at the two zeros of `C`
/// (computed on first use: most poses never evaluate near them).
struct Local<'a> {
    p: &'a [f64; 3],
    y: &'a [f64; 3],
    k: &'a ArticulatedLengths,
    h: &'a HPoly,
    /// The two zeros of `C(θ) = e⊥·ŷ`: `atan2(y_y, y_x)` and that plus π.
    zeros: [f64; 2],
    expansions: [std::cell::OnceCell<Option<Expansion>>; 2],
}

impl<'a> Local<'a> {
    fn new(p: &'a [f64; 3], y: &'a [f64; 3], k: &'a ArticulatedLengths, h: &'a HPoly) -> Self {
        let z = y[1].atan2(y[0]);
        Local {
            p,
            y,
            k,
            h,
            zeros: [z, z + PI],
            expansions: Default::default(),
        }
    }

    /// `H` and its derivatives of orders 1..=3 at `θ` from the expansion at the zero of `C`
    /// within [`CZERO_RADIUS`] of `θ`, if there is one (see [`Expansion`]).
    fn near_zero(&self, theta: f64) -> Option<([f64; 4], [f64; 4])> {
        let (i, t) = (0..2)
            .map(|i| (i, crate::ik::types::wrap_angle(theta - self.zeros[i])))
            .find(|(_, t)| t.abs() <= CZERO_RADIUS)?;
        let x = self.expansions[i]
            .get_or_init(|| Expansion::at(self, self.zeros[i]))
            .as_ref()?;
        Some(x.eval(t, self.h))
    }
}

/// Within this distance (radians) of a zero of `C` the local evaluations also try the
/// expansion there ([`Expansion`]); the smaller error bound wins.
const CZERO_RADIUS: f64 = 1e-3;

/// The Taylor coefficients `h_0..h_3` of `H` at a zero `θ*` of `C`, with error bounds. At
/// `θ*` the local evaluation `F/C²` divides by (nearly) zero, but `F = C² H` with
/// `C² = g_2 t² + …` (`g_0 = C(θ*)²`, `g_1` of rounding size), so `f_{k+2} = g_2 h_k +
/// Σ_{i≥3} g_i h_{k+2−i} + g_1 h_{k+1} + g_0 h_{k+2}`: the last two terms are bounded with the
/// global bounds `|h_j| ≤ norms_j / j!` and counted as error, and `h_k` follows from the
/// series of `F` and `C²` (fifth order) without dividing by `C(θ*)`.
#[derive(Clone, Copy, Debug)]
struct Expansion {
    h: [f64; 4],
    e: [f64; 4],
}

impl Expansion {
    fn at(lc: &Local<'_>, theta: f64) -> Option<Expansion> {
        let (s, c) = theta.sin_cos();
        let (f, g) = series_f_g::<6>(lc.p, lc.y, lc.k, s, c);
        let mut bound = [0.0; 6];
        let mut fact = 1.0;
        for (j, (b, norm)) in bound.iter_mut().zip(&lc.h.norms).enumerate() {
            if j > 0 {
                fact *= j as f64;
            }
            *b = norm / fact * (1.0 + 1e-12);
        }
        let g2 = g.v[2];
        // Also refuses NaN.
        if g2.is_nan() || g2 <= g.e[2] {
            return None;
        }
        let mut x = Expansion {
            h: [0.0; 4],
            e: [0.0; 4],
        };
        for kk in 0..4 {
            let (mut num, mut size) = (f.v[kk + 2], f.v[kk + 2].abs());
            let mut err = f.e[kk + 2]
                + (g.v[0].abs() + g.e[0]) * bound[kk + 2]
                + (g.v[1].abs() + g.e[1]) * bound[kk + 1];
            for i in 3..=kk + 2 {
                let t = g.v[i] * x.h[kk + 2 - i];
                num -= t;
                size += t.abs();
                err += g.v[i].abs() * x.e[kk + 2 - i] + g.e[i] * x.h[kk + 2 - i].abs();
            }
            let hk = num / g2;
            x.h[kk] = hk;
            x.e[kk] = 2.0 * (err + hk.abs() * g.e[2] + (kk + 2) as f64 * U * size) / g2
                + 2.0 * U * hk.abs();
        }
        x.h.iter()
            .chain(x.e.iter())
            .all(|v| v.is_finite())
            .then_some(x)
    }

    /// `H^(j)(θ* + t)`, `j = 0..=3`, with error bounds: the cubic Taylor polynomial and its
    /// derivatives, plus the remainder `norms_4 |t|^(4−j)/(4−j)!`.
    fn eval(&self, t: f64, h: &HPoly) -> ([f64; 4], [f64; 4]) {
        let mut d = [0.0; 4];
        let mut e = [0.0; 4];
        let at = t.abs();
        for j in 0..4 {
            // Σ_{k≥j} h_k k!/(k−j)! t^(k−j), by Horner from the top.
            let (mut v, mut err, mut size) = (0.0, 0.0, 0.0);
            for kk in (j..4).rev() {
                let mut w = 1.0;
                for m in 0..j {
                    w *= (kk - m) as f64;
                }
                v = v * t + w * self.h[kk];
                err = err * at + w * self.e[kk];
                size = size * at + (w * self.h[kk]).abs();
            }
            let mut rem = h.norms[4];
            for m in 1..=(4 - j) {
                rem *= at / m as f64;
            }
            d[j] = v;
            e[j] = err + rem + 8.0 * U * size;
        }
        (d, e)
    }
}

/// `e` (an evaluation at `θ`) with `H` and `H'` from the scalar formulas of the module docs
/// on jets: error bounds relative to the *local* size of the terms, which on the arcs
/// `|A| ≤ L` is far below the coefficients' scale. Where `C ≈ 0` makes the local bounds
/// useless, the expansion at the zero of `C` ([`Expansion`]) or the coefficients' are kept
/// (all are rigorous; the smallest bound is taken).
fn sharpen(e: &mut Eval, lc: &Local<'_>) {
    if e.sharp {
        return;
    }
    e.sharp = true;
    let (s, c) = e.sc;
    if let Some((v, ev)) = local_series::<2>(lc.p, lc.y, lc.k, s, c) {
        take_tighter(e, &v, &ev);
    }
    if let Some((v, ev)) = lc.near_zero(e.theta) {
        take_tighter(e, &v[..2], &ev[..2]);
    }
}

/// `e`'s components `0..v.len()` replaced by `v` where `ev` bounds their error tighter.
fn take_tighter(e: &mut Eval, v: &[f64], ev: &[f64]) {
    for j in 0..v.len() {
        if ev[j] < e.e[j] {
            e.d[j] = v[j];
            e.e[j] = ev[j];
        }
    }
}

/// `e` with `H` to `H'''` from the scalar formulas on third-order series where that is
/// tighter: near clustered roots `H''` and `H'''` from the coefficients carry errors of the
/// coefficients' scale, which forces arcs far narrower than the roots' spacing. Near a zero
/// of `C`, the expansion there too ([`Expansion`]).
fn sharpen_deep(e: &mut Eval, lc: &Local<'_>) {
    if e.deep {
        return;
    }
    sharpen(e, lc);
    e.deep = true;
    let (s, c) = e.sc;
    if let Some((v, ev)) = local_series::<4>(lc.p, lc.y, lc.k, s, c) {
        take_tighter(e, &v, &ev);
    }
    if let Some((v, ev)) = lc.near_zero(e.theta) {
        take_tighter(e, &v, &ev);
    }
}

/// The Taylor series (order `N − 1`) of `F = Xc² + Xs² − Dt²` and of `C²` at the angle whose
/// sine and cosine are `s`, `c`, from the scalar formulas of the module docs, with their
/// error bounds.
fn series_f_g<const N: usize>(
    p: &[f64; 3],
    y: &[f64; 3],
    k: &ArticulatedLengths,
    s: f64,
    c: f64,
) -> (J<N>, J<N>) {
    // Taylor coefficients of cos and sin at θ: the derivatives cycle (c, −s, −c, s) / k!.
    let cycle_c = [c, -s, -c, s];
    let cycle_s = [s, c, -s, -c];
    let mut cj = [0.0; N];
    let mut sj = [0.0; N];
    let mut fact = 1.0;
    for i in 0..N {
        if i > 0 {
            fact *= i as f64;
        }
        cj[i] = cycle_c[i % 4] / fact;
        sj[i] = cycle_s[i % 4] / fact;
    }
    let (l, l2, l3) = (k.l, k.l2, k.l3);
    let a_ = J::lin(0.0, p[1], -p[0], &cj, &sj);
    let b_ = J::lin(0.0, y[0], y[1], &cj, &sj);
    let c_ = J::lin(0.0, y[1], -y[0], &cj, &sj);
    let a = J::lin(-k.l1, p[0], p[1], &cj, &sj);
    let (b, yz) = (p[2], y[2]);
    let aa = a_.mul(&a_);
    let cc = c_.mul(&c_);
    let g = a_.add(&c_.scale(l3));
    let q = cc.scale(l * l).sub(&aa.scale(2.0));
    let k0 = b * b + l3 * l3 - l2 * l2 + l * l;
    let inner = a.mul(&a).sub(&aa).add(&J::cst(k0));
    let r2 = a_
        .mul(&c_)
        .mul(&inner)
        .sub(&aa.mul(&a.mul(&b_).add(&J::cst(b * yz))).scale(2.0))
        .add(&cc.scale(l3 * l * l));
    let dt = aa.mul(&g).mul(&b_.scale(b).sub(&a.scale(yz))).scale(4.0);
    let qg = q.mul(&g);
    let xc = qg.scale(2.0 * b).sub(&a_.mul(&r2).scale(2.0 * yz));
    let xs = a_.mul(&b_).mul(&r2).scale(2.0).sub(&a.mul(&qg).scale(2.0));
    let f = xc.mul(&xc).add(&xs.mul(&xs)).sub(&dt.mul(&dt));
    (f, cc)
}

/// `H` and its derivatives of orders `1..N` at the angle whose sine and cosine are `s`, `c`,
/// from the scalar formulas on Taylor series of order `N − 1`, with their error bounds;
/// `None` where `C²` is not above its own error bound.
fn local_series<const N: usize>(
    p: &[f64; 3],
    y: &[f64; 3],
    k: &ArticulatedLengths,
    s: f64,
    c: f64,
) -> Option<([f64; N], [f64; N])> {
    let (f, cc) = series_f_g::<N>(p, y, k, s, c);
    let (ef, eg) = (f.e, cc.e);
    let (f, g) = (f.v, cc.v);
    // Series division H = F/G: h_k = (f_k − Σ_{i<k} h_i g_{k−i}) / g_0. First order in the
    // errors, with a factor 2 for the neglected second-order terms.
    let mut h = [0.0; N];
    let mut e = [0.0; N];
    for kk in 0..N {
        let (mut num, mut size, mut err) = (f[kk], f[kk].abs(), ef[kk]);
        for i in 0..kk {
            let t = h[i] * g[kk - i];
            num -= t;
            size += t.abs();
            err += e[i] * g[kk - i].abs() + h[i].abs() * eg[kk - i];
        }
        h[kk] = num / g[0];
        e[kk] = match kk {
            0 => 2.0 * (ef[0] + h[0].abs() * eg[0]) / g[0] + 4.0 * U * h[0].abs(),
            1 => 2.0 * (err + h[1].abs() * eg[0]) / g[0] + 6.0 * U * h[1].abs(),
            _ => {
                2.0 * (err + h[kk].abs() * eg[0] + (kk + 2) as f64 * U * size) / g[0]
                    + 2.0 * U * h[kk].abs()
            }
        };
    }
    // Derivatives from the Taylor coefficients (×k!, one more rounding).
    let mut fact = 1.0;
    for kk in 2..N {
        fact *= kk as f64;
        h[kk] *= fact;
        e[kk] = e[kk] * fact + U * h[kk].abs();
    }
    (h.iter().chain(e.iter()).all(|x| x.is_finite()) && g[0] > eg[0]).then_some((h, e))
}

/// The scalar quantities of the elimination at θ1 (see the module docs).
#[derive(Clone, Copy, Debug)]
struct AtTheta {
    a_: f64,
    c_: f64,
    dt: f64,
    xc: f64,
    xs: f64,
    /// Magnitude bound of `Dt` (for [`MIN_DT`]).
    dt_mag: f64,
}

fn at_theta(p: &[f64; 3], y: &[f64; 3], k: &ArticulatedLengths, theta: f64) -> AtTheta {
    let (s1, c1) = theta.sin_cos();
    let a_ = -s1 * p[0] + c1 * p[1];
    let b_ = c1 * y[0] + s1 * y[1];
    let c_ = -s1 * y[0] + c1 * y[1];
    let a = c1 * p[0] + s1 * p[1] - k.l1;
    let b = p[2];
    let yz = y[2];
    let (l, l2, l3) = (k.l, k.l2, k.l3);
    let g = a_ + l3 * c_;
    let q = l * l * c_ * c_ - 2.0 * a_ * a_;
    let r2 = a_ * c_ * (a * a + b * b - a_ * a_ + l3 * l3 - l2 * l2 + l * l)
        - 2.0 * a_ * a_ * (a * b_ + b * yz)
        + l3 * l * l * c_ * c_;
    let dt = 4.0 * a_ * a_ * g * (b * b_ - yz * a);
    let dt_mag = 4.0 * a_ * a_ * (a_.abs() + l3 * c_.abs()) * (b * b_).abs().max((yz * a).abs());
    AtTheta {
        a_,
        c_,
        dt,
        xc: 2.0 * b * q * g - 2.0 * a_ * yz * r2,
        xs: 2.0 * a_ * b_ * r2 - 2.0 * a * q * g,
        dt_mag,
    }
}

/// Builds `H = (Xc² + Xs² − Dt²)/C` with error bounds; `None` if `C` is (nearly) identically
/// zero (`ŷ` vertical).
fn build(p: &[f64; 3], y: &[f64; 3], k: &ArticulatedLengths) -> Option<HPoly> {
    let (l, l2, l3) = (k.l, k.l2, k.l3);
    let a_ = Tm::exact(Tp::lin(0.0, p[1], -p[0]));
    let b_ = Tm::exact(Tp::lin(0.0, y[0], y[1]));
    let c_ = Tm::exact(Tp::lin(0.0, y[1], -y[0]));
    let a = Tm::exact(Tp::lin(-k.l1, p[0], p[1]));
    let b = p[2];
    let yz = y[2];
    let one = Tm::exact(Tp::cst(1.0));
    let aa = a_.mul(&a_);
    let cc = c_.mul(&c_);
    let ac = a_.mul(&c_);
    let g = a_.add(&c_.scale(l3));
    let q = cc.scale(l * l).sub(&aa.scale(2.0));
    // a² + b² − A² + L3² − L2² + L²
    let k0 = b * b + l3 * l3 - l2 * l2 + l * l;
    let inner = a.mul(&a).sub(&aa).add(&one.scale(k0));
    let r2 = ac
        .mul(&inner)
        .sub(&aa.mul(&a.mul(&b_).add(&one.scale(b * yz))).scale(2.0))
        .add(&cc.scale(l3 * l * l));
    let bb_ya = b_.scale(b).sub(&a.scale(yz));
    let dt = aa.mul(&g).mul(&bb_ya).scale(4.0);
    let qg = q.mul(&g);
    let xc = qg.scale(2.0 * b).sub(&a_.mul(&r2).scale(2.0 * yz));
    let xs = a_.mul(&b_).mul(&r2).scale(2.0).sub(&a.mul(&qg).scale(2.0));
    let f = xc.mul(&xc).add(&xs.mul(&xs)).sub(&dt.mul(&dt));
    let n = f.t.n;
    debug_assert_eq!(n, 12);
    // Division by C² in the exponential form (see `divide_by_c`), then the coefficients
    // above H_DEGREE (zero in exact arithmetic: the leading terms of Xc² + Xs² − Dt² cancel)
    // are dropped and their size added to the error bound.
    let (gr, gi) = (0.5 * y[1], 0.5 * y[0]); // γ = (C_c − i C_s)/2 = (y_y + i y_x)/2
    let g_abs = gr.hypot(gi);
    if g_abs < 1e-9 {
        return None;
    }
    let mut re = [0.0; NT + 2];
    let mut im = [0.0; NT + 2];
    let mut mg = [0.0; NT + 2];
    re[0] = f.t.c[0];
    mg[0] = f.m.m[0];
    for kk in 1..=n {
        re[kk] = 0.5 * f.t.c[kk];
        im[kk] = -0.5 * f.t.s[kk];
        mg[kk] = f.m.m[kk];
    }
    divide_by_c(&mut re, &mut im, &mut mg, n, gr, gi);
    divide_by_c(&mut re, &mut im, &mut mg, n - 1, gr, gi);
    let mut h = HPoly {
        c: [0.0; H_DEGREE + 1],
        s: [0.0; H_DEGREE + 1],
        err: [0.0; H_DEGREE + 1],
        norms: [0.0; 7],
        e_coef: [0.0; 6],
    };
    for kk in 0..=n - 2 {
        let (c, s_, e) = if kk == 0 {
            (re[0], 0.0, COEFF_GAMMA * mg[0])
        } else {
            (2.0 * re[kk], -2.0 * im[kk], COEFF_GAMMA * 2.0 * mg[kk])
        };
        if kk <= H_DEGREE {
            h.c[kk] = c;
            h.s[kk] = s_;
            h.err[kk] += e;
        } else {
            // Dropped: its value and derivatives up to the third are covered by an error of
            // (k/H_DEGREE)³ times its size on the top coefficient.
            let w = (kk as f64 / H_DEGREE as f64).powi(3);
            h.err[H_DEGREE] += w * (c.abs() + s_.abs() + e);
        }
    }
    for kk in 0..=H_DEGREE {
        let m = h.c[kk].abs() + h.s[kk].abs() + h.err[kk];
        let kf = kk as f64;
        let mut w = m;
        for j in 0..7 {
            h.norms[j] += w;
            w *= kf;
        }
        // The evaluation's own rounding (the harmonics by rotation, the sums): well within
        // 1e-14 of the terms' size for degree 6.
        let mut w = h.err[kk] + 1e-14 * (h.c[kk].abs() + h.s[kk].abs());
        for j in 0..6 {
            h.e_coef[j] += w;
            w *= kf;
        }
    }
    Some(h)
}

/// Divides `Σ_{k=-n}^{n} f_k z^k` (given for `k ≥ 0` as `re + i im`, `f_{−k} = conj f_k`) by
/// `C = γ z + conj(γ) z⁻¹` in place, assuming it divides exactly: `f_k = γ q_{k−1} +
/// conj(γ) q_{k+1}`, solved top-down from `q_n = q_{n+1} = 0` (|conj γ / γ| = 1, so errors
/// are not amplified from one step to the next). `mg` (magnitude bounds) follows the same
/// recursion on absolute values.
fn divide_by_c(
    re: &mut [f64; NT + 2],
    im: &mut [f64; NT + 2],
    mg: &mut [f64; NT + 2],
    n: usize,
    gr: f64,
    gi: f64,
) {
    let g2 = gr * gr + gi * gi;
    let g_abs = g2.sqrt();
    let (mut q1r, mut q1i, mut q1m) = (0.0, 0.0, 0.0); // q_{k+1}
    let (mut q0r, mut q0i, mut q0m) = (0.0, 0.0, 0.0); // q_k
    for kk in (1..=n).rev() {
        let (fr, fi, fm) = (re[kk], im[kk], mg[kk]);
        let tr = fr - (gr * q1r + gi * q1i);
        let ti = fi - (gr * q1i - gi * q1r);
        let qr = (tr * gr + ti * gi) / g2;
        let qi = (ti * gr - tr * gi) / g2;
        let qm = (fm + q1m * g_abs) / g_abs;
        // Shift: q_{k+1} ← q_k, q_k ← q_{k−1}; write q_k into slot k (its f_k is consumed).
        re[kk] = q0r;
        im[kk] = q0i;
        mg[kk] = q0m;
        (q1r, q1i, q1m) = (q0r, q0i, q0m);
        (q0r, q0i, q0m) = (qr, qi, qm);
    }
    // q_0 is real in exact arithmetic.
    re[0] = q0r;
    im[0] = 0.0;
    mg[0] = q0m;
    re[n] = 0.0;
    im[n] = 0.0;
    mg[n] = 0.0;
}

/// Why [`roots`] gave up (the caller then runs the interval subdivision).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GiveUp {
    /// `ŷ` (nearly) vertical or `H` (nearly) identically zero: the elimination degenerates.
    Degenerate,
    /// Two roots of `H` closer than [`MIN_ARC`] (a near-double root), or a root within the
    /// rounding bound of an arc end.
    NearDoubleRoot,
    /// A root with `C ≈ 0` (the `τ = c5 c6 = 0` family) or `Dt ≈ 0` ([`refine_root`]'s
    /// closed-form recovery).
    IllConditionedRoot,
    /// More than [`MAX_ROOTS`] roots (impossible in exact arithmetic).
    TooManyRoots,
}

impl std::fmt::Display for GiveUp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            GiveUp::Degenerate => "the θ1 polynomial degenerates (ŷ vertical or P on axis 1)",
            GiveUp::NearDoubleRoot => "two roots of the θ1 polynomial could not be separated",
            GiveUp::IllConditionedRoot => {
                "a root of the θ1 polynomial is at the wrist singularity c5 c6 = 0 (C ≈ 0) or has Dt ≈ 0"
            }
            GiveUp::TooManyRoots => "more roots than the θ1 polynomial's degree allows",
        })
    }
}

/// What the Taylor tests prove about an arc.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// `|H| >` its error bound on the whole closed arc: no root.
    Excluded,
    /// `H'` keeps this sign (beyond its error bound) on the whole arc: strictly monotone.
    Monotone(bool),
}

/// Classifies the arc `[lo, hi]` from the evaluations at its ends (each end's Taylor
/// expansion with the global bound on the third derivative covers half the arc); `None`:
/// undecided.
fn classify(h: &HPoly, lo: &Eval, hi: &Eval, half: f64) -> Option<Kind> {
    let r = half;
    let m6 = h.norms[6];
    // Lower bound of |H^(j)| on the half-piece from the expansion at `e` to order 5 with the
    // global bound on |H^(6)|: |H^(j)(x)| ≥ |d_j| − e_j − Σ_{i>j} (|d_i| + e_i) r^(i−j)/(i−j)!
    // − M6 r^(6−j)/(6−j)!.
    let lower = |e: &Eval, j: usize| {
        let mut b = e.d[j].abs() - e.e[j];
        let mut w = 1.0;
        for i in j + 1..6 {
            w *= r / (i - j) as f64;
            b -= (e.d[i].abs() + e.e[i]) * w;
        }
        w *= r / (6 - j) as f64;
        b - m6 * w
    };
    if lower(lo, 0) > 0.0 && lower(hi, 0) > 0.0 && (lo.d[0] > 0.0) == (hi.d[0] > 0.0) {
        return Some(Kind::Excluded);
    }
    if lower(lo, 1) > 0.0 && lower(hi, 1) > 0.0 && (lo.d[1] > 0.0) == (hi.d[1] > 0.0) {
        return Some(Kind::Monotone(lo.d[1] > 0.0));
    }
    // H'' of one sign on the whole arc makes H' strictly monotone, so H' keeps the sign it
    // certainly has at both ends: H is strictly monotone.
    let slope_sign = |e: &Eval| (e.d[1].abs() > e.e[1]).then_some(e.d[1] > 0.0);
    if let (Some(a), Some(b)) = (slope_sign(lo), slope_sign(hi))
        && a == b
        && lower(lo, 2) > 0.0
        && lower(hi, 2) > 0.0
        && (lo.d[2] > 0.0) == (hi.d[2] > 0.0)
    {
        return Some(Kind::Monotone(a));
    }
    None
}

/// One classified arc of the sweep: its ends, kind, and `H` with its error bound at the ends.
#[derive(Clone, Copy, Debug)]
struct Arc {
    lo: f64,
    kind: Kind,
    v_lo: (f64, f64),
}

/// An arc still to classify: its ends and the evaluations there.
type Piece = (f64, f64, Eval, Eval);

/// Most classified arcs per segment before its isolation is stuck.
const MAX_ARCS: usize = 512;

/// Deepest bisection stack of [`roots`] before it gives up.
const STACK: usize = 64;

/// The root of `H` in `[lo, hi]` where `H` is strictly monotone with a sign change (`flo`,
/// `fhi`: the computed values at the ends, of certain and opposite signs): safeguarded
/// Newton on the local evaluation from the secant point. A value beyond its rounding bound
/// has a certain sign, so the bracket stays valid throughout.
fn refine(
    p: &[f64; 3],
    y: &[f64; 3],
    k: &ArticulatedLengths,
    (mut lo, flo): (f64, f64),
    (mut hi, fhi): (f64, f64),
) -> f64 {
    let pos_lo = flo > 0.0;
    let mut x = lo + (hi - lo) * (flo / (flo - fhi));
    if !(x > lo && x < hi) {
        x = 0.5 * (lo + hi);
    }
    for _ in 0..60 {
        let (s, c) = x.sin_cos();
        let Some(([v, slope], [ev, _])) = local_series::<2>(p, y, k, s, c) else {
            return x;
        };
        // Within its rounding bound the value says nothing more: the root is as good as H's
        // conditioning allows (the caller polishes on the 2-D system).
        if v.abs() <= ev {
            return x;
        }
        if (v > 0.0) == pos_lo {
            lo = x;
        } else {
            hi = x;
        }
        let mut nx = x - v / slope;
        if !(nx > lo && nx < hi) {
            nx = 0.5 * (lo + hi);
        }
        // Converged to 1e-12 rad (quadratically: the last step was ~1e-6); the caller polishes
        // (θ1, ψ) on the 2-D reduced system to full precision.
        if (nx - x).abs() <= 1e-12 || hi - lo <= 1e-12 {
            return nx;
        }
        x = nx;
    }
    x
}

/// An open run of consecutive monotone arcs with one sign of `H'` during the sweep of
/// [`roots`]: the sign of `H` where it starts (certain), the slope's sign, and the tightest
/// bracket of its possible root known so far — the last arc end where `H` certainly has the
/// start's sign and the first where it certainly has the other (by monotonicity, a root
/// lies between).
#[derive(Clone, Copy, Debug)]
struct Run {
    positive: bool,
    up: bool,
    lo: (f64, f64),
    hi: Option<(f64, f64)>,
}

impl Run {
    fn start(at: f64, v: f64, up: bool) -> Run {
        Run {
            positive: v > 0.0,
            up,
            lo: (at, v),
            hi: None,
        }
    }
    /// Narrows the bracket by an interior arc end with value `v` and error bound `e`.
    fn narrow(&mut self, at: f64, (v, e): (f64, f64)) {
        if v.abs() <= e || self.hi.is_some() {
            return;
        }
        if (v > 0.0) == self.positive {
            self.lo = (at, v);
        } else {
            self.hi = Some((at, v));
        }
    }
}

/// One certified root of the reduced articulated system: reference arm variables
/// `[θ1, θ2, θ3]` (Table A.6, radians) and the offset class `σ = ±1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmRoot {
    /// `[θ1, θ2, θ3]` in the reference variables, recovered in closed form at the θ1 of
    /// [`ArmRoot::refined`]'s state (the bracket's secant point, or the refined root).
    pub x: [f64; 3],
    /// Offset class `σ = sign(c5 c6)`.
    pub sigma: f64,
    /// The isolating bracket: `(θ1, H(θ1))` at its two ends (radians, not wrapped, low end
    /// first). `H` has exactly one root in it, and certain, opposite signs at its ends.
    pub bracket: [(f64, f64); 2],
    /// Whether θ1 was refined by Newton on `H` ([`refine_root`]) or is the bracket's secant
    /// point (for the caller to polish on the 2-D reduced system, checking that the result
    /// stays in the bracket).
    pub refined: bool,
    /// Whether `x[1]`, `x[2]` and `sigma` come from the closed-form recovery; `false` where
    /// that is ill-conditioned at the refined θ1 (`C` or `Dt` near 0): then they are NaN and
    /// the caller finds the root's ψ and σ in 2-D from [`psi_candidates`], keeping only a
    /// root whose θ1 stays in the bracket.
    pub recovered: bool,
}

impl ArmRoot {
    /// A placeholder for output arrays.
    pub const EMPTY: ArmRoot = ArmRoot {
        x: [0.0; 3],
        sigma: 0.0,
        bracket: [(0.0, 0.0); 2],
        refined: false,
        recovered: false,
    };

    /// Whether `theta1` (radians, any turn) lies in [`ArmRoot::bracket`].
    pub fn in_bracket(&self, theta1: f64) -> bool {
        let [(lo, _), (hi, _)] = self.bracket;
        (theta1 - lo).rem_euclid(std::f64::consts::TAU) <= hi - lo
    }
}

/// `r`'s θ1 refined by safeguarded Newton on `H` inside its bracket, and the arm recovered
/// there in closed form. Errors: [`GiveUp::IllConditionedRoot`] at `C ≈ 0` or `Dt ≈ 0`.
pub fn refine_root(
    p: &[f64; 3],
    y: &[f64; 3],
    k: &ArticulatedLengths,
    r: &ArmRoot,
) -> Result<ArmRoot, GiveUp> {
    let out = refined(p, y, k, r);
    if out.recovered {
        Ok(out)
    } else {
        Err(GiveUp::IllConditionedRoot)
    }
}

/// [`refine_root`] without the error: where the closed-form recovery is ill-conditioned at
/// the refined θ1, the root is returned without it ([`ArmRoot::recovered`] false, `x[1]`,
/// `x[2]` and `sigma` NaN).
pub fn refined(p: &[f64; 3], y: &[f64; 3], k: &ArticulatedLengths, r: &ArmRoot) -> ArmRoot {
    let t1 = crate::ik::types::wrap_angle(refine(p, y, k, r.bracket[0], r.bracket[1]));
    match recover(p, y, k, t1) {
        Some(o) => ArmRoot {
            bracket: r.bracket,
            refined: true,
            ..o
        },
        None => ArmRoot {
            x: [t1, f64::NAN, f64::NAN],
            sigma: f64::NAN,
            bracket: r.bracket,
            refined: true,
            recovered: false,
        },
    }
}

/// Whether the arm's closed-form recovery from θ1 is well conditioned there (`C`, `Dt` and
/// `A` away from 0: `MIN_C`, `MIN_DT`).
pub fn conditioned(p: &[f64; 3], y: &[f64; 3], k: &ArticulatedLengths, theta1: f64) -> bool {
    let q = at_theta(p, y, k, theta1);
    let yh = y[0].hypot(y[1]);
    !(q.c_.abs() < MIN_C * yh || q.dt.abs() <= MIN_DT * q.dt_mag || q.a_ == 0.0)
}

/// The root of the reduced system at θ1 (a root of `H`) in closed form: ψ by Cramer's
/// rule, `k = A/C`, then θ2 from the elbow; `None` where that is ill-conditioned.
fn recover(p: &[f64; 3], y: &[f64; 3], k: &ArticulatedLengths, t1: f64) -> Option<ArmRoot> {
    if !conditioned(p, y, k, t1) {
        return None;
    }
    let q = at_theta(p, y, k, t1);
    let (cp, sp) = (q.xc / q.dt, q.xs / q.dt);
    let psi = sp.atan2(cp);
    let (sp, cp) = psi.sin_cos();
    let kk = q.a_ / q.c_;
    let (s1, c1) = t1.sin_cos();
    let z = [c1 * cp, s1 * cp, sp];
    let w = [
        p[0] - kk * (z[0] + y[0]),
        p[1] - kk * (z[1] + y[1]),
        p[2] - kk * (z[2] + y[2]),
    ];
    let reach = c1 * w[0] + s1 * w[1] - k.l1;
    let t2 = (w[2] - k.l3 * sp).atan2(reach - k.l3 * cp);
    Some(ArmRoot {
        x: [t1, t2, psi - t2],
        sigma: kk.signum(),
        bracket: [(t1, 0.0); 2],
        refined: false,
        recovered: true,
    })
}

/// Starting points `(σ, ψ)` for a 2-D search of the root of the reduced system at `theta1`
/// (radians) where the closed-form recovery is ill-conditioned: equation (I),
/// `2A²(B cψ + y_z sψ) = L²C² − 2A²`, i.e. `cos(ψ − φ) = R` with `φ = atan2(y_z, B)`, gives
/// the two ψ (R clamped to [−1, 1]), and `σ = sign(A/C)`. `None` where `A` or `C` is 0.
pub fn psi_candidates(
    p: &[f64; 3],
    y: &[f64; 3],
    k: &ArticulatedLengths,
    theta1: f64,
) -> Option<(f64, [f64; 2])> {
    let q = at_theta(p, y, k, theta1);
    let (s1, c1) = theta1.sin_cos();
    let b_ = c1 * y[0] + s1 * y[1];
    let rb = b_.hypot(y[2]);
    if q.a_ == 0.0 || q.c_ == 0.0 || rb == 0.0 {
        return None;
    }
    let aa = q.a_ * q.a_;
    let r = ((k.l * k.l * q.c_ * q.c_ - 2.0 * aa) / (2.0 * aa * rb)).clamp(-1.0, 1.0);
    let (phi, alpha) = (y[2].atan2(b_), r.acos());
    let sigma = (q.a_ / q.c_).signum();
    (phi.is_finite() && alpha.is_finite()).then_some((sigma, [phi + alpha, phi - alpha]))
}

/// Most θ1 windows per pose that [`roots`] leaves to a 2-D search.
pub const MAX_WINDOWS: usize = 4;

/// Half-width (radians) of the window put around a point where the 1-D isolation is stuck.
/// Near-coincident θ1 roots come where the two linear equations (I), (II) in `(cψ, sψ)` are
/// nearly dependent (`Xc ≈ Xs ≈ Dt ≈ 0`, e.g. two solutions about to merge): there `H` may
/// have roots whose values between them are below its rounding level, while their ψ differ
/// by tenths of a radian, so a 2-D search separates them easily.
const WINDOW_HALF: f64 = 1e-4;

/// Most stuck isolation passes per base segment (each adds or widens one window).
const MAX_PASSES: usize = 2 * MAX_WINDOWS;

/// A closed arc of θ1 (radians, `lo < hi`, not wrapped) where [`roots`] could not isolate the
/// roots of `H`: the caller searches it in 2-D. `H` certainly has no root at either end
/// (each end is a certain-sign end of an isolated neighbour, or an end of the arcs where
/// solutions can lie), so the window's roots and the listed roots are disjoint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    /// Low end (radians).
    pub lo: f64,
    /// High end (radians).
    pub hi: f64,
    /// Which of the two arcs `|A| ≤ L` holds it: 0 around the azimuth of `P`, 1 opposite;
    /// `None` when θ1 ranges over the whole circle.
    pub shoulder: Option<usize>,
}

impl Window {
    /// A placeholder for output arrays.
    pub const EMPTY: Window = Window {
        lo: 0.0,
        hi: 0.0,
        shoulder: None,
    };
}

/// What [`roots`] isolated: how many roots it wrote and how many windows it left.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Isolation {
    /// Roots written to the output array, each alone in its bracket.
    pub roots: usize,
    /// Windows written to the window array (no root of `H` in them is listed).
    pub windows: usize,
}

/// One arc of θ1 isolated on its own (`lo < hi`, not wrapped): its grid and its arc.
#[derive(Clone, Copy, Debug)]
struct Segment {
    lo: f64,
    hi: f64,
    grid: usize,
    shoulder: Option<usize>,
    /// The whole circle (its two ends are one point).
    whole: bool,
}

/// Why a segment's isolation stopped, and at which θ1 if a window there could help.
#[derive(Clone, Copy, Debug)]
struct Stuck {
    why: GiveUp,
    at: Option<f64>,
}

impl From<GiveUp> for Stuck {
    fn from(why: GiveUp) -> Stuck {
        Stuck { why, at: None }
    }
}

/// Every root of the reduced articulated system for `{H}` origin `p` and y axis `y` (frame
/// 0, metres, `y` unit), written to `out`, except those in the windows written to
/// `windows`; returns how many of each. Certified when `Ok` (see the module docs): every
/// root of `H` outside the windows is listed, once; [`GiveUp`] says why not.
///
/// Where the 1-D isolation is stuck (a piece narrower than [`MIN_ARC`] still undecided, or a
/// run end without a certain sign), the arc around that point (half-width 1e-4 rad, merged
/// with a window it touches) becomes a window and the isolation restarts on the rest of that
/// segment; at most [`MAX_WINDOWS`] windows and a few passes, then it gives up.
pub fn roots(
    p: &[f64; 3],
    y: &[f64; 3],
    k: &ArticulatedLengths,
    out: &mut [ArmRoot; MAX_ROOTS],
    windows: &mut [Window; MAX_WINDOWS],
) -> Result<Isolation, GiveUp> {
    let h = build(p, y, k).ok_or(GiveUp::Degenerate)?;
    let scale = h.norms[0];
    if !(scale.is_finite()) || scale <= 1e3 * h.err.iter().sum::<f64>() {
        return Err(GiveUp::Degenerate);
    }
    // Every solution has |A| = |e⊥·(P − W)| ≤ |P − W| = L: θ1 lies on the two arcs of
    // half-width asin(L/ρ) around the azimuth of P and its opposite (ρ = |P_h|), or anywhere
    // when P is within L of axis 1. Widened a little so that a root at |A| = L (u = ±e⊥) is
    // inside; the rest of the circle holds no solution.
    let rho = p[0].hypot(p[1]);
    let mut base = [Segment {
        lo: -PI + GRID_PHASE,
        hi: PI + GRID_PHASE,
        grid: GRID,
        shoulder: None,
        whole: true,
    }; 2];
    let n_base = if rho > k.l * (1.0 + 1e-6) {
        let alpha = p[1].atan2(p[0]);
        let beta = (k.l / rho).asin() * (1.0 + 1e-6) + 1e-9;
        for (s, (b, centre)) in base.iter_mut().zip([alpha, alpha + PI]).enumerate() {
            *b = Segment {
                lo: centre - beta,
                hi: centre + beta,
                grid: ARC_GRID,
                shoulder: Some(s),
                whole: false,
            };
        }
        2
    } else {
        1
    };
    let lc = Local::new(p, y, k, &h);
    let mut n_windows = 0;
    let mut found = [[(0.0f64, 0.0f64); 2]; MAX_ROOTS];
    // Reused across the segments and passes; `MAX_ARCS` and `STACK` bound their growth.
    let mut arcs: Vec<Arc> = Vec::with_capacity(64);
    let mut stack: Vec<Piece> = Vec::with_capacity(STACK);
    let mut nroots = 0;
    for b in &base[..n_base] {
        // Passes over this base segment less its windows; a stuck pass adds (or widens) a
        // window and drops the pass's roots.
        let first_root = nroots;
        let mut pass = 0;
        while let Err(stuck) = isolate_less_windows(
            &lc,
            b,
            &windows[..n_windows],
            (&mut found, &mut nroots),
            (&mut arcs, &mut stack),
        ) {
            nroots = first_root;
            pass += 1;
            let Some(at) = stuck.at.filter(|_| pass <= MAX_PASSES) else {
                return Err(stuck.why);
            };
            n_windows = add_window(windows, n_windows, b, at).ok_or(stuck.why)?;
        }
    }
    // Each root at its bracket's secant point, for the caller to polish; refined here on H
    // first where the closed-form recovery is ill-conditioned at that point (and left to the
    // caller's 2-D search where it still is at the refined root).
    for (o, &[(lo, flo), (hi, fhi)]) in out.iter_mut().zip(&found[..nroots]) {
        let mut t = lo + (hi - lo) * (flo / (flo - fhi));
        if !(t > lo && t < hi) {
            t = 0.5 * (lo + hi);
        }
        let bracket = [(lo, flo), (hi, fhi)];
        *o = match recover(p, y, k, crate::ik::types::wrap_angle(t)) {
            Some(r) => ArmRoot { bracket, ..r },
            None => refined(
                p,
                y,
                k,
                &ArmRoot {
                    bracket,
                    ..ArmRoot::EMPTY
                },
            ),
        };
    }
    Ok(Isolation {
        roots: nroots,
        windows: n_windows,
    })
}

/// The roots of `H` on the base segment `b` less the windows (sorted, disjoint; those of
/// other segments are ignored), appended to `found`: each piece between windows on its own.
fn isolate_less_windows(
    lc: &Local<'_>,
    b: &Segment,
    windows: &[Window],
    (found, nroots): (&mut [[(f64, f64); 2]; MAX_ROOTS], &mut usize),
    (arcs, stack): (&mut Vec<Arc>, &mut Vec<Piece>),
) -> Result<(), Stuck> {
    let mut from = b.lo;
    let mut pieces = [(0.0, 0.0); MAX_WINDOWS + 1];
    let mut n_pieces = 0;
    let mut split = false;
    for w in windows.iter().filter(|w| w.shoulder == b.shoulder) {
        split = true;
        if w.lo > from {
            pieces[n_pieces] = (from, w.lo);
            n_pieces += 1;
        }
        from = w.hi;
    }
    if from < b.hi {
        pieces[n_pieces] = (from, b.hi);
        n_pieces += 1;
    }
    for &(lo, hi) in &pieces[..n_pieces] {
        // A piece of the whole circle keeps the circle's density of grid arcs.
        let grid = if b.whole && split {
            ((GRID as f64 * (hi - lo) / (2.0 * PI)).ceil() as usize).max(ARC_GRID)
        } else {
            b.grid
        };
        let seg = Segment {
            lo,
            hi,
            grid,
            shoulder: b.shoulder,
            whole: b.whole && !split,
        };
        isolate(lc, &seg, found, nroots, arcs, stack)?;
    }
    Ok(())
}

/// `windows[..n]` with a window around `at` (half-width [`WINDOW_HALF`], inside the base
/// segment `b`) merged with every window of `b` it overlaps or touches, kept sorted by
/// segment and low end; the new count, or `None` if [`MAX_WINDOWS`] are already in use.
fn add_window(
    windows: &mut [Window; MAX_WINDOWS],
    n: usize,
    b: &Segment,
    at: f64,
) -> Option<usize> {
    let mut w = Window {
        lo: (at - WINDOW_HALF).max(b.lo),
        hi: (at + WINDOW_HALF).min(b.hi),
        shoulder: b.shoulder,
    };
    let mut kept = [Window::EMPTY; MAX_WINDOWS];
    let mut n_kept = 0;
    for o in &windows[..n] {
        if o.shoulder == w.shoulder && o.lo <= w.hi && w.lo <= o.hi {
            w.lo = w.lo.min(o.lo);
            w.hi = w.hi.max(o.hi);
        } else {
            kept[n_kept] = *o;
            n_kept += 1;
        }
    }
    if n_kept == MAX_WINDOWS {
        return None;
    }
    kept[n_kept] = w;
    n_kept += 1;
    kept[..n_kept].sort_by(|a, b| {
        (a.shoulder, a.lo)
            .partial_cmp(&(b.shoulder, b.lo))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    windows[..n_kept].copy_from_slice(&kept[..n_kept]);
    Some(n_kept)
}

/// The roots of `H` on one segment, appended to `found` (`nroots` of them so far): the grid
/// arcs bisected until excluded or monotone, then the sweep over the classified arcs (see the
/// module docs). `Err` says where it got stuck, if at a point.
fn isolate(
    lc: &Local<'_>,
    seg: &Segment,
    found: &mut [[(f64, f64); 2]; MAX_ROOTS],
    nroots: &mut usize,
    arcs: &mut Vec<Arc>,
    stack: &mut Vec<Piece>,
) -> Result<(), Stuck> {
    let h = lc.h;
    let certain = |v: (f64, f64)| v.0.abs() > v.1;
    let stuck_at = |at: f64| Stuck {
        why: GiveUp::NearDoubleRoot,
        at: Some(at),
    };
    let (seg_lo, seg_hi, n_grid) = (seg.lo, seg.hi, seg.grid);
    // 1. Classify: every grid arc, bisected until excluded or monotone; depth first, left
    // half first, so `arcs` comes out in order.
    arcs.clear();
    stack.clear();
    let step = (seg_hi - seg_lo) / n_grid as f64;
    let mut e_lo = coarse(h, seg_lo);
    let e_end = e_lo;
    let mut carry: Option<(f64, Eval)> = None;
    for j in 0..n_grid {
        let lo = seg_lo + step * j as f64;
        let hi = if j + 1 == n_grid { seg_hi } else { lo + step };
        let e_hi = if j + 1 == n_grid && seg.whole {
            e_end
        } else {
            coarse(h, hi)
        };
        stack.push((lo, hi, e_lo, e_hi));
        while let Some((lo, hi, mut el, mut eh)) = stack.pop() {
            // Depth first, left first: this arc starts where the last classified one ended,
            // whose evaluation there may have been sharpened since it was pushed.
            if let Some(c) = carry
                && c.0 == lo
            {
                el = c.1;
            }
            // The coefficients' values first; the local ones only where those leave the arc
            // undecided (both bounds are rigorous, the local ones tighter on the arcs).
            let mut kind = classify(h, &el, &eh, 0.5 * (hi - lo));
            if kind.is_none() && !(el.sharp && eh.sharp) {
                sharpen(&mut el, lc);
                sharpen(&mut eh, lc);
                kind = classify(h, &el, &eh, 0.5 * (hi - lo));
            }
            // Narrow and still undecided: clustered roots; the third-order local series.
            if kind.is_none() && hi - lo < DEEP_ARC && !(el.deep && eh.deep) {
                sharpen_deep(&mut el, lc);
                sharpen_deep(&mut eh, lc);
                kind = classify(h, &el, &eh, 0.5 * (hi - lo));
            }
            match kind {
                Some(kind) => {
                    if arcs.len() == MAX_ARCS {
                        return Err(stuck_at(lo));
                    }
                    // A run of monotone arcs must start at a certain sign of H.
                    if matches!(kind, Kind::Monotone(_)) && !certain((el.d[0], el.e[0])) {
                        sharpen(&mut el, lc);
                    }
                    arcs.push(Arc {
                        lo,
                        kind,
                        v_lo: (el.d[0], el.e[0]),
                    });
                    carry = Some((hi, eh));
                }
                None => {
                    if hi - lo < MIN_ARC || stack.len() + 2 > STACK {
                        return Err(stuck_at(0.5 * (lo + hi)));
                    }
                    let mid = 0.5 * (lo + hi);
                    let em = coarse(h, mid);
                    stack.push((mid, hi, em, eh));
                    stack.push((lo, mid, el, em));
                }
            }
        }
        e_lo = carry.map_or(e_hi, |c| c.1);
    }
    // 2. Sweep: a maximal run of consecutive monotone arcs with one sign of H' holds at most
    // one root, exactly one if the (certain) signs of H at its ends differ. A run ends at an
    // excluded arc (whose end values are certain by the exclusion test), where H' changes
    // sign, or at the segment's end; the sign of H must be certain at those points (else: a
    // near-double root or a root at the segment's end: stuck there).
    let mut run: Option<Run> = None;
    let mut close = |run: Run, end: f64, v_end: f64, n: &mut usize| {
        if run.positive != (v_end > 0.0) {
            if *n >= MAX_ROOTS {
                return Err(Stuck::from(GiveUp::TooManyRoots));
            }
            found[*n] = [run.lo, run.hi.unwrap_or((end, v_end))];
            *n += 1;
        }
        Ok(())
    };
    for arc in arcs.iter() {
        match (arc.kind, run.as_mut()) {
            (Kind::Excluded, Some(r)) => {
                close(*r, arc.lo, arc.v_lo.0, nroots)?;
                run = None;
            }
            (Kind::Excluded, None) => {}
            (Kind::Monotone(up), Some(r)) if r.up == up => r.narrow(arc.lo, arc.v_lo),
            (Kind::Monotone(up), open) => {
                if !certain(arc.v_lo) {
                    return Err(stuck_at(arc.lo));
                }
                if let Some(r) = open {
                    close(*r, arc.lo, arc.v_lo.0, nroots)?;
                }
                run = Some(Run::start(arc.lo, arc.v_lo.0, up));
            }
        }
    }
    if let Some(r) = run {
        if !certain((e_lo.d[0], e_lo.e[0])) {
            sharpen(&mut e_lo, lc);
        }
        let v_end = (e_lo.d[0], e_lo.e[0]);
        if !certain(v_end) {
            return Err(stuck_at(seg_hi));
        }
        close(r, seg_hi, v_end.0, nroots)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The expansion at a zero of `C` ([`Expansion`]) against the two other evaluations,
    /// each within the sum of the error bounds: the local series of order 3 where it is
    /// accurate (at 1e-4 to 1e-3 rad from the zero) and the coefficients (everywhere within
    /// the expansion's radius); and at the zero itself, where the local series fails, the
    /// expansion's bound stays far below the coefficients'.
    #[test]
    fn expansion_at_the_zeros_of_c_agrees_with_the_other_evaluations() {
        let k = ArticulatedLengths {
            l1: 0.2,
            l2: 1.0,
            l3: 0.8,
            l: 0.041,
        };
        let mut rng = crate::ik::numeric::SplitMix64::new(5);
        let mut next = || rng.next_f64();
        let mut checked = 0;
        for _ in 0..40 {
            let p = [3.0 * next() - 1.5, 3.0 * next() - 1.5, 3.0 * next() - 1.5];
            let v = [2.0 * next() - 1.0, 2.0 * next() - 1.0, 2.0 * next() - 1.0];
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            let y = [v[0] / n, v[1] / n, v[2] / n];
            let Some(h) = build(&p, &y, &k) else {
                continue;
            };
            let lc = Local::new(&p, &y, &k, &h);
            for z in lc.zeros {
                for t in [-9.9e-4, -3e-4, -1e-4, -1e-6, 0.0, 1e-6, 1e-4, 3e-4, 9.9e-4] {
                    let theta = z + t;
                    let Some((d, e)) = lc.near_zero(theta) else {
                        panic!("no expansion at {theta} (zero {z})");
                    };
                    let co = coarse(&h, theta);
                    for j in 0..4 {
                        assert!(
                            (d[j] - co.d[j]).abs() <= e[j] + co.e[j],
                            "order {j} at zero + {t}: {} ± {} vs coefficients {} ± {}",
                            d[j],
                            e[j],
                            co.d[j],
                            co.e[j]
                        );
                    }
                    let (s, c) = theta.sin_cos();
                    if t.abs() >= 1e-4
                        && let Some((v, ev)) = local_series::<4>(&p, &y, &k, s, c)
                    {
                        for j in 0..4 {
                            assert!(
                                (d[j] - v[j]).abs() <= e[j] + ev[j],
                                "order {j} at zero + {t}: {} ± {} vs local {} ± {}",
                                d[j],
                                e[j],
                                v[j],
                                ev[j]
                            );
                        }
                        checked += 1;
                    }
                    if t == 0.0 {
                        assert!(e[0] < 1e-3 * co.e[0], "{} vs {}", e[0], co.e[0]);
                    }
                }
            }
        }
        assert!(checked >= 300, "{checked}");
    }

    /// At every root, one of the two ψ of equation (I) ([`psi_candidates`]) is the root's ψ
    /// from the closed-form recovery, with the same offset class.
    #[test]
    fn psi_candidates_hold_each_roots_psi() {
        let (p, y, k) = setup();
        let mut out = [ArmRoot::EMPTY; MAX_ROOTS];
        let mut windows = [Window::EMPTY; MAX_WINDOWS];
        let n = roots(&p, &y, &k, &mut out, &mut windows).unwrap().roots;
        assert!(n >= 2);
        for r in &out[..n] {
            let r = refine_root(&p, &y, &k, r).unwrap();
            assert!(r.recovered);
            let psi = r.x[1] + r.x[2];
            let (sigma, psis) = psi_candidates(&p, &y, &k, r.x[0]).unwrap();
            assert_eq!(sigma, r.sigma);
            assert!(
                psis.iter()
                    .any(|c| crate::ik::types::wrap_angle(c - psi).abs() < 1e-6),
                "ψ = {psi}, candidates {psis:?}"
            );
        }
    }

    /// Windows stay inside their base segment, sorted and disjoint: a new one merges with
    /// every window of its segment it overlaps or touches, windows of the other segment are
    /// kept apart, and a fifth distinct window is refused.
    #[test]
    fn windows_merge_clip_and_are_bounded() {
        let seg = |lo: f64, hi: f64, s: usize| Segment {
            lo,
            hi,
            grid: ARC_GRID,
            shoulder: Some(s),
            whole: false,
        };
        let (a, b) = (seg(0.0, 0.01, 0), seg(3.0, 3.01, 1));
        let h = WINDOW_HALF;
        let mut w = [Window::EMPTY; MAX_WINDOWS];
        let at = 0.01 - 3.0 * h;
        let mut n = add_window(&mut w, 0, &a, at).unwrap();
        assert_eq!(n, 1);
        assert_eq!((w[0].lo, w[0].hi), (at - h, at + h));
        // Clipped to the segment's end.
        n = add_window(&mut w, n, &a, 0.01).unwrap();
        assert_eq!(n, 2);
        assert_eq!((w[1].lo, w[1].hi), (0.01 - h, 0.01));
        // The other segment's window stays apart.
        n = add_window(&mut w, n, &b, 3.005).unwrap();
        assert_eq!(n, 3);
        assert_eq!(w[2].shoulder, Some(1));
        // Overlapping both windows of segment 0 merges the three into one.
        n = add_window(&mut w, n, &a, 0.01 - 1.5 * h).unwrap();
        assert_eq!(n, 2);
        assert_eq!((w[0].lo, w[0].hi, w[0].shoulder), (at - h, 0.01, Some(0)));
        for at in [0.001, 0.003] {
            n = add_window(&mut w, n, &a, at).unwrap();
        }
        assert_eq!(n, MAX_WINDOWS);
        assert!(
            w[..n]
                .windows(2)
                .all(|p| (p[0].shoulder, p[0].hi) < (p[1].shoulder, p[1].lo))
        );
        assert!(
            w[..n]
                .iter()
                .all(|w| w.lo >= 0.0 && w.hi <= 3.01 && w.lo < w.hi)
        );
        assert_eq!(add_window(&mut w, n, &b, 3.002), None);
    }

    /// The sharpest evaluation at `θ`: coefficients, then the local jets.
    fn local(h: &HPoly, p: &[f64; 3], y: &[f64; 3], k: &ArticulatedLengths, theta: f64) -> Eval {
        let mut e = coarse(h, theta);
        sharpen(&mut e, &Local::new(p, y, k, h));
        e
    }

    fn setup() -> ([f64; 3], [f64; 3], ArticulatedLengths) {
        let p = [0.7, -0.4, 0.9];
        let yv = [0.3f64, 0.5, -0.8];
        let nrm = (yv[0] * yv[0] + yv[1] * yv[1] + yv[2] * yv[2]).sqrt();
        let y = [yv[0] / nrm, yv[1] / nrm, yv[2] / nrm];
        let k = ArticulatedLengths {
            l1: 0.2,
            l2: 1.0,
            l3: 0.8,
            l: 0.041,
        };
        (p, y, k)
    }

    /// The coefficients of `H` times `C²` reproduce `Xc² + Xs² − Dt²` from the scalar
    /// formulas (so the division by `C²` is exact and the dropped coefficients are noise),
    /// and the jets of [`local`] agree with the coefficients and with central differences.
    #[test]
    fn coefficients_jets_and_scalar_formula_agree() {
        let (p, y, k) = setup();
        let h = build(&p, &y, &k).unwrap();
        let scale = h.norms[0];
        for i in 0..50 {
            let th = -3.0 + 0.123 * i as f64;
            let q = at_theta(&p, &y, &k, th);
            let f = q.xc * q.xc + q.xs * q.xs - q.dt * q.dt;
            let hv = h.value(th);
            assert!(
                (f - hv * q.c_ * q.c_).abs() <= 1e-12 * scale,
                "θ = {th}: F = {f}, C²·H = {}",
                hv * q.c_ * q.c_
            );
            // The recurrence of `eval_coefficients` against one harmonic at a time, value
            // and slope, within the pose-constant bounds it claims.
            let co = coarse(&h, th);
            let slope: f64 = (1..=H_DEGREE)
                .map(|kk| {
                    let (s, c) = (kk as f64 * th).sin_cos();
                    kk as f64 * (h.s[kk] * c - h.c[kk] * s)
                })
                .sum();
            assert!(
                (co.d[0] - hv).abs() <= co.e[0],
                "θ = {th}: {} vs {hv}",
                co.d[0]
            );
            assert!(
                (co.d[1] - slope).abs() <= co.e[1],
                "θ = {th}: {} vs {slope}",
                co.d[1]
            );
            let e = local(&h, &p, &y, &k, th);
            assert!((e.d[0] - hv).abs() <= 1e-10 * scale, "θ = {th}");
            if q.c_.abs() < 0.1 {
                // Near C = 0 the pointwise division by C² amplifies rounding beyond what
                // central differences can resolve (the bounds say so); no derivative check.
                continue;
            }
            let step = 1e-5;
            let (lo, hi) = (
                local(&h, &p, &y, &k, th - step),
                local(&h, &p, &y, &k, th + step),
            );
            let d1 = (hi.d[0] - lo.d[0]) / (2.0 * step);
            let d2 = (hi.d[0] - 2.0 * e.d[0] + lo.d[0]) / (step * step);
            assert!(
                (d1 - e.d[1]).abs() <= 1e-6 * scale,
                "θ = {th}: H' {d1} vs {}",
                e.d[1]
            );
            assert!(
                (d2 - e.d[2]).abs() <= 1e-3 * scale,
                "θ = {th}: H'' {d2} vs {}",
                e.d[2]
            );
            // The local bounds (value, slope) are small but not zero; the coefficient-based
            // ones (orders 2..=5) are finite.
            assert!(e.e[..2].iter().all(|x| *x > 0.0 && *x < 1e-9 * scale));
            assert!(e.e.iter().all(|x| x.is_finite()));
        }
    }

    /// Every root `roots` reports satisfies the reduced system `g1 = g2 = 0` of the module
    /// docs, written out here independently from `W = P − σ L (ẑ_F + ŷ)/|ẑ_F + ŷ|`.
    #[test]
    fn roots_solve_the_reduced_system() {
        let (p, y, k) = setup();
        let mut out = [ArmRoot::EMPTY; MAX_ROOTS];
        let mut windows = [Window::EMPTY; MAX_WINDOWS];
        let found = roots(&p, &y, &k, &mut out, &mut windows).unwrap();
        assert_eq!(found.windows, 0);
        let n = found.roots;
        assert!(n >= 2, "{n} roots");
        for r in &out[..n] {
            // The secant point lies in its bracket; refined, it stays there.
            assert!(r.in_bracket(r.x[0]), "{r:?}");
            let r = &refine_root(&p, &y, &k, r).unwrap();
            assert!(r.refined && r.in_bracket(r.x[0]), "{r:?}");
            let [t1, t2, t3] = r.x;
            let psi = t2 + t3;
            let (s1, c1) = t1.sin_cos();
            let (sp, cp) = psi.sin_cos();
            let z = [c1 * cp, s1 * cp, sp];
            let v = [z[0] + y[0], z[1] + y[1], z[2] + y[2]];
            let nn = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            let w: Vec<f64> = (0..3).map(|i| p[i] - r.sigma * k.l * v[i] / nn).collect();
            // Forearm origin of the arm (θ1, θ2, θ3): (L1 + L2 c2 + L3 cψ) e + (L2 s2 + L3 sψ) ẑ0.
            let reach = k.l1 + k.l2 * t2.cos() + k.l3 * cp;
            let f = [c1 * reach, s1 * reach, k.l2 * t2.sin() + k.l3 * sp];
            for i in 0..3 {
                assert!(
                    (w[i] - f[i]).abs() < 1e-10,
                    "root {r:?}: W {w:?} vs arm {f:?}"
                );
            }
        }
    }
}
