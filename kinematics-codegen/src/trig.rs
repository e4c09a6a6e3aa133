//! Sines and cosines of DH angles, folded at generation time.
//!
//! A DH angle is an affine expression `c + sum(k_j q_j)`. Its linear part becomes an
//! [`Angle`] whose `sin_cos` the generated code computes once; the constant offset is applied
//! with the angle-sum identity using `cos c` and `sin c` computed here, and snapped to exact
//! `0`/`±1` when `c` is a multiple of 90° (f64 `cos(pi/2)` is `6e-17`, which would otherwise
//! survive as a spurious term).

use kinematics_schema::model::Affine;

use crate::expr::{Angle, Dag, NodeId};

/// How close (radians) an angle constant must be to a multiple of `pi/2` to be folded.
pub const RIGHT_ANGLE_TOLERANCE: f64 = 1e-12;

/// How close a fixed-transform entry must be to 0 or ±1 to be snapped to it.
pub const UNIT_TOLERANCE: f64 = 1e-14;

/// `(sin c, cos c)`, exact when `c` is within [`RIGHT_ANGLE_TOLERANCE`] of a multiple of 90°.
pub fn const_sin_cos(c: f64) -> (f64, f64) {
    let quarter = (c / std::f64::consts::FRAC_PI_2).round();
    if (c - quarter * std::f64::consts::FRAC_PI_2).abs() <= RIGHT_ANGLE_TOLERANCE {
        // rem_euclid of an integral f64 is exact; the quadrant is 0..=3.
        match quarter.rem_euclid(4.0) as u8 {
            0 => (0.0, 1.0),
            1 => (1.0, 0.0),
            2 => (0.0, -1.0),
            _ => (-1.0, 0.0),
        }
    } else {
        c.sin_cos()
    }
}

/// Snaps `x` to 0 or ±1 if it is within [`UNIT_TOLERANCE`] of it (rotation matrix entries
/// computed from roll/pitch/yaw multiples of 90°).
pub fn snap_unit(x: f64) -> f64 {
    for target in [0.0, 1.0, -1.0] {
        if (x - target).abs() <= UNIT_TOLERANCE {
            return target;
        }
    }
    x
}

/// `(sin, cos)` nodes of the DH angle `angle` (radians).
///
/// The linear part is canonicalised (first coefficient positive), so `theta` and `-theta`
/// share one `sin_cos`.
pub fn angle_sin_cos(dag: &mut Dag, angle: &Affine) -> (NodeId, NodeId) {
    let (sc, cc) = const_sin_cos(angle.constant);
    let sin_c = dag.constant(sc);
    let cos_c = dag.constant(cc);
    if angle.terms.is_empty() {
        return (sin_c, cos_c);
    }
    let mut terms: Vec<(usize, f64)> = angle.terms.iter().map(|t| (t.joint, t.coeff)).collect();
    terms.sort_by_key(|&(joint, _)| joint);
    let sigma = if terms[0].1 < 0.0 { -1.0 } else { 1.0 };
    for term in &mut terms {
        term.1 *= sigma;
    }
    let id = dag.intern_angle(Angle { terms });
    let sx = dag.sin(id);
    let cx = dag.cos(id);
    // angle = sigma * x + c:
    //   sin = sigma * sin(x) * cos(c) + cos(x) * sin(c)
    //   cos = cos(x) * cos(c) - sigma * sin(x) * sin(c)
    let sigma = dag.constant(sigma);
    let ssx = dag.mul(sigma, sx);
    let a = dag.mul(ssx, cos_c);
    let b = dag.mul(cx, sin_c);
    let sin = dag.add(a, b);
    let a = dag.mul(cx, cos_c);
    let b = dag.mul(ssx, sin_c);
    let cos = dag.sub(a, b);
    (sin, cos)
}

/// The node of a length expression `c + sum(k_j q_j)` (metres), terms first.
pub fn length(dag: &mut Dag, value: &Affine) -> NodeId {
    let mut acc = dag.zero();
    for term in &value.terms {
        let k = dag.constant(term.coeff);
        let v = dag.var(term.joint);
        let kv = dag.mul(k, v);
        acc = dag.add(acc, kv);
    }
    let c = dag.constant(value.constant);
    dag.add(acc, c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use kinematics_schema::model::Term;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn right_angles_are_exact() {
        assert_eq!(const_sin_cos(0.0), (0.0, 1.0));
        assert_eq!(const_sin_cos(FRAC_PI_2), (1.0, 0.0));
        assert_eq!(const_sin_cos(-FRAC_PI_2), (-1.0, 0.0));
        assert_eq!(const_sin_cos(std::f64::consts::PI), (0.0, -1.0));
        assert_eq!(const_sin_cos(90f64.to_radians()), (1.0, 0.0));
        assert_eq!(const_sin_cos(-270f64.to_radians()), (1.0, 0.0));
        let (s, c) = const_sin_cos(0.3);
        assert_eq!((s, c), 0.3f64.sin_cos());
    }

    #[test]
    fn offset_angles_share_one_atom() {
        let mut dag = Dag::new();
        let theta = |coeff: f64, constant: f64| Affine {
            constant,
            terms: vec![Term { joint: 2, coeff }],
        };
        let cases = [
            theta(1.0, 0.0),
            theta(1.0, FRAC_PI_2),
            theta(1.0, -FRAC_PI_2),
            theta(-1.0, 0.4),
            theta(-1.0, 0.0),
        ];
        let nodes: Vec<_> = cases.iter().map(|a| angle_sin_cos(&mut dag, a)).collect();
        assert_eq!(dag.angles().len(), 1);
        for q2 in [-2.0, 0.1, 1.3] {
            let q = [0.0, 0.0, q2];
            let values = dag.eval_all(&q);
            for (case, (s, c)) in cases.iter().zip(&nodes) {
                let (es, ec) = case.eval(&q).sin_cos();
                assert!((values[s.index()] - es).abs() < 1e-15);
                assert!((values[c.index()] - ec).abs() < 1e-15);
            }
        }
        // theta + 90°: sin = cos(theta) exactly, cos = -sin(theta).
        let (s, c) = nodes[1];
        let id = dag.intern_angle(Angle {
            terms: vec![(2, 1.0)],
        });
        let (sx, cx) = (dag.sin(id), dag.cos(id));
        assert_eq!(s, cx);
        assert_eq!(c, dag.neg(sx));
    }
}
