//! The articulated offset-DUJ arm when the hand's y axis `ŷ` is vertical: **one
//! trigonometric polynomial of degree 2 per shoulder**, and a certified isolation of its real
//! roots.
//!
//! # Why a separate reduction
//! Poses with a hand axis along the world vertical are the common case of tasks written in
//! world axes, and they are exactly where the general reductions degenerate: the θ1
//! polynomial of [`crate::ik::articulated_poly`] is `F / C²` with `C = e⊥·ŷ ≡ 0`, and the
//! subdivision's second chart (around `ẑ_F = −ŷ`) must keep away from a vertical forearm, so
//! it is off. Before this module such poses paid the subdivision up to its box cap (22 ms,
//! "not certified") on about a quarter of random positions.
//!
//! # The reduction
//! Frame 0, `P` the `{H}` origin, `ŷ = (0, 0, y_z)` with `y_z = ±1`, arm lengths `L1, L2, L3`
//! of Table A.6 and the wrist offset `L`. The forearm origin is `W = P − L u` with `u` the
//! offset's unit vector. Where `N = |ẑ_F + ŷ| > 0`, `u = σ (ẑ_F + ŷ) / N` (`σ = ±1`, the
//! offset class). Both `ẑ_F = (c1 cψ, s1 cψ, sψ)` and `ŷ` lie in the arm plane spanned by
//! `e = (c1, s1, 0)` and the vertical, so `e⊥·W = e⊥·P` must vanish: **θ1 is the azimuth of
//! `P` or its opposite** (`e = η P_h / ρ`, shoulder `η = ±1`; `P` off the first axis). In
//! the arm plane, with coordinates `(e·x, x_z)`, `ŷ` is at angle `φ_y = y_z π/2` and `ẑ_F` at
//! `ψ`; their sum points along the bisector, at angle `(ψ + φ_y)/2` modulo π. So write
//! `u = (cos μ, sin μ)`: then `ψ = 2μ − φ_y` (mod 2π), and `σ = sign cos(μ − φ_y)` — one
//! unknown `μ` on the whole circle covers both offset classes. With `a = η ρ − L1`, `b = P_z`
//! the elbow closes when `|(a − L cos μ − L3 cψ, b − L sin μ − L3 sψ)| = L2`, and with
//! `cψ = y_z sin 2μ`, `sψ = −y_z cos 2μ` (and `cos μ sin 2μ − sin μ cos 2μ = sin μ`):
//!
//! ```text
//! f(μ) = K0 − 2aL cos μ − 2L(b − L3 y_z) sin μ + 2b L3 y_z cos 2μ − 2a L3 y_z sin 2μ = 0,
//! K0 = a² + b² + L² + L3² − L2²,
//! ```
//!
//! a trigonometric polynomial of degree 2: at most four roots per shoulder, so at most eight
//! arm configurations (each with its wrist solutions). The arm follows in closed form:
//! `θ2 = atan2(W_z − L3 sψ, e·W − L1 − L3 cψ)`, `θ3 = ψ − θ2`.
//!
//! Where `N = 0` (the forearm along `−ŷ`, the wrist singularity `c5 c6 = 0`) `u` is any
//! horizontal unit vector, not only `±e`: that family (the τ = 0 family) is solved in closed
//! form by the caller ([`crate::ik::complete`]); a root of `f` with `cos(μ − φ_y) = 0` is
//! one of its members (`u = ±e`). Every solution is therefore a root of `f` or a member of
//! that family, and `f` is regular at `N = 0` (nothing divides by `N`).
//!
//! # The certificate
//! `f` and `f'` are evaluated from their five coefficients with an absolute rounding bound
//! `E = 32 ε S²`, `S = |a| + |b| + L + L1 + L2 + L3` (every coefficient is a product of two
//! quantities below `S`, each with a few roundings, `ρ = hypot` included; the sum of the
//! coefficients' magnitudes is below `S²`). `|f'| ≤ M1 = |c1| + |s1| + 2(|c2| + |s2|)` and
//! `|f''| ≤ M2 = |c1| + |s1| + 4(|c2| + |s2|)` exactly. The circle is cut into
//! [`GRID`] arcs (from an irrational-looking start, so that symmetric roots do not fall on
//! arc ends); an arc of half-width `r` about `m` holds no root if `|f(m)| > E + M1 r`, and
//! at most one if `|f'(m)| > E + M2 r` (monotone) — exactly one if `f` has certain signs
//! (`|f| > E`) of opposite sign at its ends, none if of the same sign. Other arcs are
//! bisected. A monotone arc with an uncertain end, an arc narrower than [`MIN_ARC`] still
//! undecided (a near-double root: two solutions merging), more than [`MAX_ARCS`] arcs, or
//! a polynomial within its rounding of zero — each makes [`isolate`] give up, and the caller
//! uses the subdivision instead. So every returned bracket holds exactly one root, and the
//! brackets hold every root.

use std::f64::consts::TAU;

/// Number of arcs of the initial isolation grid on the circle.
pub const GRID: usize = 24;

/// An arc narrower than this (radians) still undecided makes the isolation give up.
pub const MIN_ARC: f64 = 1e-10;

/// Most arcs one isolation examines before it gives up.
pub const MAX_ARCS: usize = 2_000;

/// Most real roots of a degree-2 trigonometric polynomial that is not identically zero.
pub const MAX_ROOTS: usize = 4;

/// Start of the isolation grid (radians): not a rational multiple of π, so that the roots
/// of symmetric poses (a = 0, b = 0, multiples of π/4) are not on arc ends.
const GRID_START: f64 = 0.123_456_789;

/// The elbow-closure polynomial `f(μ) = k0 + c1 cos μ + s1 sin μ + c2 cos 2μ + s2 sin 2μ` of
/// one shoulder (see the module docs), with the rounding bound of its evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Closure {
    k0: f64,
    c1: f64,
    s1: f64,
    c2: f64,
    s2: f64,
    /// Absolute bound on the error of [`Closure::value`] and [`Closure::slope`] (metres²).
    err: f64,
}

/// Why [`isolate`] gave up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GiveUp {
    /// `f` is within its rounding of zero everywhere (a continuum of solutions).
    Degenerate,
    /// An arc narrower than [`MIN_ARC`] around this angle stayed undecided.
    Stuck(f64),
    /// A monotone arc ends within the rounding of a root, at this angle.
    UncertainEnd(f64),
    /// More than [`MAX_ARCS`] arcs, or more roots than a degree-2 polynomial has.
    TooMany,
}

impl std::fmt::Display for GiveUp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GiveUp::Degenerate => {
                f.write_str("the vertical-ŷ closure polynomial vanishes identically")
            }
            GiveUp::Stuck(at) => write!(
                f,
                "the vertical-ŷ closure polynomial has a near-double root at μ = {at:.12} rad"
            ),
            GiveUp::UncertainEnd(at) => write!(
                f,
                "a root of the vertical-ŷ closure polynomial within rounding of an arc end (μ = {at:.12} rad)"
            ),
            GiveUp::TooMany => f.write_str("the vertical-ŷ root isolation did not terminate"),
        }
    }
}

impl Closure {
    /// The closure polynomial for `a = η ρ − L1`, `b = P_z` (metres), `ŷ_z = y_z` (its sign is
    /// used), wrist offset `l` and arm lengths `l1, l2, l3` (metres).
    pub fn new(a: f64, b: f64, y_z: f64, l: f64, [l1, l2, l3]: [f64; 3]) -> Closure {
        let yz = if y_z < 0.0 { -1.0 } else { 1.0 };
        let s = a.abs() + b.abs() + l + l1 + l2 + l3;
        Closure {
            k0: a * a + b * b + l * l + l3 * l3 - l2 * l2,
            c1: -2.0 * a * l,
            s1: -2.0 * l * (b - l3 * yz),
            c2: 2.0 * b * l3 * yz,
            s2: -2.0 * a * l3 * yz,
            err: 32.0 * f64::EPSILON * s * s,
        }
    }

    /// `f(μ)`.
    pub fn value(&self, mu: f64) -> f64 {
        let (s, c) = mu.sin_cos();
        let (s2, c2) = (2.0 * s * c, c * c - s * s);
        self.k0 + self.c1 * c + self.s1 * s + self.c2 * c2 + self.s2 * s2
    }

    /// `f'(μ)`.
    pub fn slope(&self, mu: f64) -> f64 {
        let (s, c) = mu.sin_cos();
        let (s2, c2) = (2.0 * s * c, c * c - s * s);
        -self.c1 * s + self.s1 * c + 2.0 * (self.s2 * c2 - self.c2 * s2)
    }

    /// Bounds on `|f'|` and `|f''|` over the circle.
    fn derivative_bounds(&self) -> (f64, f64) {
        let first = self.c1.abs() + self.s1.abs();
        let second = self.c2.abs() + self.s2.abs();
        (first + 2.0 * second, first + 4.0 * second)
    }

    /// The root in the bracket `[lo, hi]` (one root, `f(lo)` and `f(hi)` of certain, opposite
    /// signs, `f` monotone): safeguarded Newton, to the rounding of `μ`.
    pub fn refine(&self, mut lo: f64, mut hi: f64) -> f64 {
        let rising = self.value(hi) > 0.0;
        let mut x = 0.5 * (lo + hi);
        for _ in 0..100 {
            let v = self.value(x);
            if v == 0.0 {
                return x;
            }
            if (v > 0.0) == rising {
                hi = x;
            } else {
                lo = x;
            }
            let d = self.slope(x);
            let newton = x - v / d;
            let next = if newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if (next - x).abs() <= 4.0 * f64::EPSILON * x.abs().max(1.0) || hi - lo <= 0.0 {
                return next;
            }
            x = next;
        }
        x
    }
}

/// Isolates every real root of `f` on the circle: writes one bracket `[lo, hi]` per root to
/// `out` (angles within `[GRID_START, GRID_START + 2π]`) and returns how many, or why it
/// gave up (see the module docs: every bracket returned holds exactly one root, and they
/// hold them all).
pub fn isolate(f: &Closure, out: &mut [(f64, f64); MAX_ROOTS]) -> Result<usize, GiveUp> {
    let (m1, m2) = f.derivative_bounds();
    let scale = f.k0.abs() + m1;
    if !(scale.is_finite()) || scale <= 1e3 * f.err {
        return Err(GiveUp::Degenerate);
    }
    let step = TAU / GRID as f64;
    // Depth-first: the stack holds the grid plus two arcs per bisection level (about 32
    // levels down to MIN_ARC).
    let mut stack: [(f64, f64); 96] = [(0.0, 0.0); 96];
    let mut n_stack = 0;
    // Pushed in reverse so the arcs are examined in increasing angle.
    for k in (0..GRID).rev() {
        let lo = GRID_START + k as f64 * step;
        let hi = if k + 1 == GRID {
            GRID_START + TAU
        } else {
            GRID_START + (k + 1) as f64 * step
        };
        stack[n_stack] = (lo, hi);
        n_stack += 1;
    }
    let mut found = 0;
    let mut examined = 0;
    while n_stack > 0 {
        n_stack -= 1;
        let (lo, hi) = stack[n_stack];
        examined += 1;
        if examined > MAX_ARCS {
            return Err(GiveUp::TooMany);
        }
        let r = 0.5 * (hi - lo);
        let m = lo + r;
        if f.value(m).abs() > f.err + m1 * r {
            continue;
        }
        if f.slope(m).abs() > f.err + m2 * r {
            let (a, b) = (f.value(lo), f.value(hi));
            if a.abs() <= f.err {
                return Err(GiveUp::UncertainEnd(lo));
            }
            if b.abs() <= f.err {
                return Err(GiveUp::UncertainEnd(hi));
            }
            if (a > 0.0) != (b > 0.0) {
                if found == MAX_ROOTS {
                    return Err(GiveUp::TooMany);
                }
                out[found] = (lo, hi);
                found += 1;
            }
            continue;
        }
        if r < 0.5 * MIN_ARC {
            return Err(GiveUp::Stuck(m));
        }
        if n_stack + 2 > stack.len() {
            return Err(GiveUp::TooMany);
        }
        stack[n_stack] = (m, hi);
        stack[n_stack + 1] = (lo, m);
        n_stack += 2;
    }
    Ok(found)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `f` straight from its definition (the elbow-closure residual), for comparison with
    /// the expanded coefficients.
    fn closure_direct(a: f64, b: f64, yz: f64, l: f64, [_, l2, l3]: [f64; 3], mu: f64) -> f64 {
        let psi = 2.0 * mu - yz * std::f64::consts::FRAC_PI_2;
        let x = a - l * mu.cos() - l3 * psi.cos();
        let y = b - l * mu.sin() - l3 * psi.sin();
        x * x + y * y - l2 * l2
    }

    #[test]
    fn expanded_polynomial_is_the_elbow_closure() {
        let lengths = [0.2, 1.0, 0.8];
        for &(a, b, yz) in &[(0.7, -0.3, 1.0), (-1.2, 0.5, -1.0), (0.0, 0.0, 1.0)] {
            let f = Closure::new(a, b, yz, 0.041, lengths);
            for k in 0..50 {
                let mu = -3.0 + 0.13 * k as f64;
                let direct = closure_direct(a, b, yz, 0.041, lengths, mu);
                assert!((f.value(mu) - direct).abs() < 1e-14, "{a} {b} {yz} {mu}");
                let h = 1e-6;
                let fd = (f.value(mu + h) - f.value(mu - h)) / (2.0 * h);
                assert!((f.slope(mu) - fd).abs() < 1e-8, "slope at {mu}");
            }
        }
    }

    #[test]
    fn isolation_brackets_every_sign_change_of_a_fine_scan() {
        // Random closures against a dense scan (a root missed by the scan would need two
        // roots within 1e-4 rad, which the certified isolation reports as stuck).
        let lengths = [0.2, 1.0, 0.8];
        let mut seed = 5u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut total = 0;
        for _ in 0..300 {
            let a = 4.0 * next() - 2.0;
            let b = 4.0 * next() - 2.0;
            let yz = if next() < 0.5 { -1.0 } else { 1.0 };
            let f = Closure::new(a, b, yz, 0.041, lengths);
            let mut out = [(0.0, 0.0); MAX_ROOTS];
            let Ok(n) = isolate(&f, &mut out) else {
                continue;
            };
            let steps = 60_000;
            let mut changes = 0;
            let at = |k: usize| GRID_START + TAU * k as f64 / steps as f64;
            for k in 0..steps {
                if (f.value(at(k)) > 0.0) != (f.value(at(k + 1)) > 0.0) {
                    changes += 1;
                }
            }
            assert_eq!(n, changes, "a = {a}, b = {b}");
            for &(lo, hi) in &out[..n] {
                let mu = f.refine(lo, hi);
                assert!(mu >= lo && mu <= hi);
                assert!(f.value(mu).abs() < 1e-12, "residual at {mu}");
            }
            total += n;
        }
        assert!(
            total > 100,
            "the random closures should have roots ({total})"
        );
    }

    #[test]
    fn a_double_root_is_not_certified() {
        // f = 1 − cos μ has a double root at 0 (inside the grid's last arc).
        let f = Closure {
            k0: 1.0,
            c1: -1.0,
            s1: 0.0,
            c2: 0.0,
            s2: 0.0,
            err: 1e-15,
        };
        let mut out = [(0.0, 0.0); MAX_ROOTS];
        // Given up on either way: stuck at the root, or a monotone arc beside it ending
        // within rounding of it.
        assert!(matches!(
            isolate(&f, &mut out),
            Err(GiveUp::Stuck(_) | GiveUp::UncertainEnd(_))
        ));
        let zero = Closure {
            k0: 0.0,
            c1: 0.0,
            s1: 0.0,
            c2: 0.0,
            s2: 0.0,
            err: 1e-15,
        };
        assert_eq!(isolate(&zero, &mut out), Err(GiveUp::Degenerate));
    }
}
