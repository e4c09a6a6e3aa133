//! An inlinable `sin_cos` for the generated forward kinematics.
//!
//! The generated code calls [`sin_cos`] once per joint angle; the C library's `sincos` is an
//! opaque call (about 15–20 ns here), so six of them dominate a generated FK and the many
//! FK checks of an IK answer. This one is a few dozen flops that inline and overlap: the
//! argument reduced by `k π/2` with a three-part Cody–Waite constant (exact products for
//! `|k| < 2²⁰`), then the Taylor series of `sin` to `r¹⁷` and of `cos` to `r²⁰` on
//! `|r| ≤ π/4` (truncation below 1e-19), so the results are within about 2 units in the
//! last place of the correctly rounded values (tested against `f64::sin_cos`). Arguments
//! beyond `|x| ≤ 1e5` rad, and NaN or infinite ones, go to `f64::sin_cos`.

/// `π/2` split as `P1 + P2 + P3`, `P1` and `P2` with 33 significant bits (so `k·P1` and
/// `k·P2` are exact for `|k| < 2²⁰`); the remainder is below 1e-37.
const P1: f64 = 1.570_796_326_734_125_6;
const P2: f64 = 6.077_100_506_303_966e-11;
const P3: f64 = 2.022_266_248_795_950_6e-21;

/// `2/π`.
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;

/// `1.5 · 2⁵²`: adding and subtracting it rounds a double below 2⁵¹ in magnitude to the
/// nearest integer (ties to even) without a library call.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// `(sin x, cos x)` for `x` in radians: within about 2 ulps of `f64::sin_cos` (see the
/// module docs), the same for NaN and infinities.
#[inline(always)]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    // NaN and infinities (and huge arguments) go to the library.
    if x.is_nan() || x.abs() > 1e5 {
        return x.sin_cos();
    }
    let k = (x * TWO_OVER_PI + ROUND) - ROUND;
    let r = ((x - k * P1) - k * P2) - k * P3;
    let z = r * r;
    // sin r = r (1 − z/3! + z²/5! − … + z⁸/17!), cos r = 1 − z/2! + … + z¹⁰/20!.
    let ps = -1.0 / 6.0
        + z * (1.0 / 120.0
            + z * (-1.0 / 5_040.0
                + z * (1.0 / 362_880.0
                    + z * (-1.0 / 39_916_800.0
                        + z * (1.0 / 6_227_020_800.0
                            + z * (-1.0 / 1_307_674_368_000.0
                                + z * (1.0 / 355_687_428_096_000.0)))))));
    let s = r + r * z * ps;
    let pc = 1.0 / 24.0
        + z * (-1.0 / 720.0
            + z * (1.0 / 40_320.0
                + z * (-1.0 / 3_628_800.0
                    + z * (1.0 / 479_001_600.0
                        + z * (-1.0 / 87_178_291_200.0
                            + z * (1.0 / 20_922_789_888_000.0
                                + z * (-1.0 / 6_402_373_705_728_000.0
                                    + z * (1.0 / 2_432_902_008_176_640_000.0))))))));
    let c = 1.0 - 0.5 * z + z * z * pc;
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    /// Against the C library over a deterministic sweep of magnitudes and signs, the
    /// quadrant boundaries and special values.
    #[test]
    fn sin_cos_matches_the_library() {
        let mut worst = 0.0f64;
        let mut check = |x: f64| {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            // Relative to the value's own size where it is small (near a zero of sin or
            // cos the reduction must keep relative accuracy), absolute near 1.
            let es = (s - s0).abs() / s0.abs().clamp(1e-300, 1.0);
            let ec = (c - c0).abs() / c0.abs().clamp(1e-300, 1.0);
            worst = worst.max(es).max(ec);
        };
        let mut u = 0.377f64;
        for i in 0..500_000 {
            u = (u * 7.31 + 0.173).fract();
            let scale = 10f64.powi((i % 11) - 5);
            check((u - 0.5) * 8.0 * scale);
        }
        for k in -200i32..=200 {
            let base = k as f64 * std::f64::consts::FRAC_PI_2;
            for d in [
                0.0,
                1e-12,
                -1e-12,
                1e-6,
                -1e-6,
                0.3,
                -0.3,
                std::f64::consts::FRAC_PI_4,
            ] {
                check(base + d);
            }
        }
        for x in [
            0.0, -0.0, 1e-300, 5e-324, 99_999.9, -99_999.9, 1e5, 3e5, 1e300,
        ] {
            check(x);
        }
        assert!(worst <= 4.5e-16, "worst relative error {worst:e}");
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
    }
}
