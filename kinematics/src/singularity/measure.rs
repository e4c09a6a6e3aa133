//! Singularity measures of the geometric Jacobian `J` (rows `[v; ω]` of the last frame's
//! origin, base frame; see [`crate::robot`]).
//!
//! # Units, and the paper's m vs mm warning
//! Williams (1999, §4) warns that Jacobian scaling depends on the length unit: in metres the
//! translational and rotational rows have similar magnitudes, in millimetres they do not. The
//! determinant itself has units: every non-zero term of `det J` takes the prismatic columns in
//! the `v` rows (dimensionless entries) and `3 − n_p` revolute columns in the `v` rows (metres),
//! so `det J` is in `m^(3 − n_p)` ([`det_length_exponent`]): dimensionless for the Cartesian arm,
//! m for the cylindrical arms, m² for the spherical arm, m³ for the articulated arm. A threshold
//! such as "|det| < 1e-6" therefore means different things for different arms, and changes by
//! `1000^(3 − n_p)` between m and mm.
//!
//! The scale-aware measures use a characteristic length `ℓ` (metres): the linear-velocity rows
//! are divided by `ℓ` and the prismatic columns multiplied by `ℓ`, giving the dimensionless
//! `J_s = diag(I/ℓ, I) · J · diag(ℓ for prismatic, 1 for revolute)`. `J_s` is the same matrix
//! whatever the length unit (as long as `ℓ` is expressed in it), so its singular values are
//! unit-independent. `det J_s = det J / ℓ^(3 − n_p)`.

use nalgebra::{DMatrix, Matrix6};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::model::{JointKind, RobotModel};
use crate::robot::Kinematics;

/// What a scan evaluates at each grid point. All are `0` exactly at a singularity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Measure {
    /// The signed Jacobian determinant `det J` (6-joint robots only), in `m^(3 − n_p)`
    /// (see the module docs); computed by [`Kinematics::det_unchecked`].
    Det,
    /// The smallest singular value of the scaled Jacobian `J_s` (dimensionless).
    SigmaMin {
        /// Characteristic length `ℓ`, metres (> 0).
        length_scale: f64,
    },
    /// The inverse condition number `σ_min / σ_max` of `J_s`, in `[0, 1]` (the condition number
    /// is its reciprocal; the inverse is used so that small means near-singular for every
    /// measure).
    InverseCondition {
        /// Characteristic length `ℓ`, metres (> 0).
        length_scale: f64,
    },
    /// Yoshikawa's manipulability `sqrt(det(J_s J_sᵀ))` — the product of the singular values of
    /// `J_s`; for a 6×6 Jacobian `|det J_s|`. (With `ℓ = 1` m it is the classical unscaled
    /// measure in SI units.) For fewer than 6 joints `sqrt(det(J_sᵀ J_s))` is used.
    Manipulability {
        /// Characteristic length `ℓ`, metres (> 0).
        length_scale: f64,
    },
}

/// A measure that cannot be evaluated on a robot.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum MeasureError {
    /// The characteristic length is not a positive finite number.
    #[error("characteristic length must be a positive finite number of metres, got {0}")]
    BadLengthScale(f64),
    /// The determinant needs a square 6×6 Jacobian.
    #[error("robot `{robot}` has {dof} joints; det needs a square 6x6 Jacobian")]
    NotSquare {
        /// Robot name.
        robot: String,
        /// Degrees of freedom.
        dof: usize,
    },
    /// An unknown measure name.
    #[error("unknown measure `{0}` (expected det, sigma-min, inverse-condition or manipulability)")]
    UnknownName(String),
}

impl Measure {
    /// Parses a CLI name (`det`, `sigma-min`, `inverse-condition`, `manipulability`) with the
    /// characteristic length `length_scale` (metres; ignored by `det`).
    pub fn from_name(name: &str, length_scale: f64) -> Result<Measure, MeasureError> {
        let m = match name {
            "det" => Measure::Det,
            "sigma-min" => Measure::SigmaMin { length_scale },
            "inverse-condition" => Measure::InverseCondition { length_scale },
            "manipulability" => Measure::Manipulability { length_scale },
            other => return Err(MeasureError::UnknownName(other.to_string())),
        };
        m.validate_scale()?;
        Ok(m)
    }

    /// Stable name used in JSON and reports.
    pub fn name(&self) -> &'static str {
        match self {
            Measure::Det => "det",
            Measure::SigmaMin { .. } => "sigma-min",
            Measure::InverseCondition { .. } => "inverse-condition",
            Measure::Manipulability { .. } => "manipulability",
        }
    }

    /// Whether the measure has a sign (only the determinant).
    pub fn is_signed(&self) -> bool {
        matches!(self, Measure::Det)
    }

    /// The characteristic length, if the measure uses one.
    pub fn length_scale(&self) -> Option<f64> {
        match *self {
            Measure::Det => None,
            Measure::SigmaMin { length_scale }
            | Measure::InverseCondition { length_scale }
            | Measure::Manipulability { length_scale } => Some(length_scale),
        }
    }

    fn validate_scale(&self) -> Result<(), MeasureError> {
        match self.length_scale() {
            Some(l) if !(l.is_finite() && l > 0.0) => Err(MeasureError::BadLengthScale(l)),
            _ => Ok(()),
        }
    }

    /// Checks that the measure can be evaluated on `model`.
    pub fn validate(&self, model: &RobotModel) -> Result<(), MeasureError> {
        self.validate_scale()?;
        if self.is_signed() && model.dof() != 6 {
            return Err(MeasureError::NotSquare {
                robot: model.name.clone(),
                dof: model.dof(),
            });
        }
        Ok(())
    }
}

/// Exponent `3 − n_p` of the metre in `det J` for `model` (`n_p` = number of prismatic joints).
pub fn det_length_exponent(model: &RobotModel) -> i32 {
    let prismatic = model
        .joints
        .iter()
        .filter(|j| j.kind == JointKind::Prismatic)
        .count() as i32;
    3 - prismatic
}

/// Row and column scale factors of `J_s` for one robot and characteristic length.
#[derive(Clone, Debug)]
pub(crate) struct Scaling {
    /// Multiplier of each column (ℓ for prismatic joints, 1 for revolute).
    pub col: Vec<f64>,
    /// Multiplier of the linear rows (1/ℓ).
    pub linear_row: f64,
}

impl Scaling {
    pub fn new(model: &RobotModel, length_scale: f64) -> Self {
        Scaling {
            col: model
                .joints
                .iter()
                .map(|j| match j.kind {
                    JointKind::Prismatic => length_scale,
                    JointKind::Revolute => 1.0,
                })
                .collect(),
            linear_row: 1.0 / length_scale,
        }
    }

    /// Scales a column-major 6×n Jacobian in place.
    #[inline]
    pub fn apply(&self, j: &mut [f64]) {
        for (c, col) in j.chunks_exact_mut(6).enumerate() {
            let s = self.col[c];
            for (r, x) in col.iter_mut().enumerate() {
                *x *= if r < 3 { s * self.linear_row } else { s };
            }
        }
    }
}

/// Evaluates one [`Measure`] repeatedly on one robot without allocating (6-joint robots; other
/// joint counts fall back to a heap SVD).
#[derive(Clone, Debug)]
pub(crate) struct Evaluator {
    measure: Measure,
    scaling: Option<Scaling>,
    jac: Vec<f64>,
}

impl Evaluator {
    pub fn new(measure: Measure, model: &RobotModel) -> Self {
        Evaluator {
            measure,
            scaling: measure.length_scale().map(|l| Scaling::new(model, l)),
            jac: vec![0.0; 6 * model.dof()],
        }
    }

    /// The measure's value at `q` (signed for `det`, `>= 0` otherwise; NaN propagates).
    #[inline]
    pub fn eval<K: Kinematics + ?Sized>(&mut self, robot: &K, q: &[f64]) -> f64 {
        let Some(scaling) = &self.scaling else {
            return robot.det_unchecked(q);
        };
        robot.jacobian_unchecked(q, &mut self.jac);
        scaling.apply(&mut self.jac);
        let sv = |jac: &[f64], f: &mut dyn FnMut(&[f64]) -> f64| -> f64 {
            if jac.iter().any(|x| !x.is_finite()) {
                return f64::NAN;
            }
            if jac.len() == 36 {
                let s = Matrix6::from_column_slice(jac).singular_values();
                f(s.as_slice())
            } else {
                let m = DMatrix::from_column_slice(6, jac.len() / 6, jac);
                let s = m.singular_values();
                f(s.as_slice())
            }
        };
        match self.measure {
            Measure::Det => unreachable!("det has no scaling"),
            Measure::SigmaMin { .. } => sv(&self.jac, &mut |s| min_of(s)),
            Measure::InverseCondition { .. } => sv(&self.jac, &mut |s| {
                let max = s.iter().copied().fold(0.0, f64::max);
                if max == 0.0 { 0.0 } else { min_of(s) / max }
            }),
            Measure::Manipulability { .. } => sv(&self.jac, &mut |s| s.iter().product()),
        }
    }
}

fn min_of(s: &[f64]) -> f64 {
    s.iter().copied().fold(f64::INFINITY, f64::min)
}

/// Singular values of the scaled Jacobian `J_s` at `q` (descending), with characteristic
/// length `length_scale` metres. For n < 6 joints there are n values.
pub fn singular_values<K: Kinematics + ?Sized>(
    robot: &K,
    q: &[f64],
    length_scale: f64,
) -> Result<Vec<f64>, crate::KinematicsError> {
    let mut j = robot.jacobian(q)?;
    Scaling::new(robot.model(), length_scale).apply(j.as_mut_slice());
    let mut s: Vec<f64> = j.singular_values().iter().copied().collect();
    s.sort_by(|a, b| b.total_cmp(a));
    Ok(s)
}

/// Smallest singular value of `J_s` (dimensionless; `length_scale` in metres).
pub fn sigma_min<K: Kinematics + ?Sized>(
    robot: &K,
    q: &[f64],
    length_scale: f64,
) -> Result<f64, crate::KinematicsError> {
    Ok(min_of(&singular_values(robot, q, length_scale)?))
}

/// Condition number `σ_max / σ_min` of `J_s` (`∞` at a singularity).
pub fn condition_number<K: Kinematics + ?Sized>(
    robot: &K,
    q: &[f64],
    length_scale: f64,
) -> Result<f64, crate::KinematicsError> {
    let s = singular_values(robot, q, length_scale)?;
    Ok(s[0] / min_of(&s))
}

/// Yoshikawa manipulability of `J_s`: the product of its singular values
/// (`sqrt(det(J_s J_sᵀ))` for ≥ 6 joints).
pub fn manipulability<K: Kinematics + ?Sized>(
    robot: &K,
    q: &[f64],
    length_scale: f64,
) -> Result<f64, crate::KinematicsError> {
    Ok(singular_values(robot, q, length_scale)?.iter().product())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interpreter::DhRobot;
    use crate::test_support::robot;

    #[test]
    fn det_exponent_counts_prismatic_joints() {
        assert_eq!(det_length_exponent(robot("cartesian-duj").model()), 0);
        assert_eq!(det_length_exponent(robot("cylindrical2-duj").model()), 1);
        assert_eq!(det_length_exponent(robot("spherical-duj").model()), 2);
        assert_eq!(det_length_exponent(robot("articulated-duj").model()), 3);
    }

    /// Rescaling all lengths of the robot by 1000 (m → mm, via the TOML parameters) multiplies
    /// det by 1000^(3 − n_p) but leaves σ_min of J_s unchanged when ℓ is rescaled too.
    #[test]
    fn scaled_measures_are_unit_independent() {
        let path = format!(
            "{}/../robots/toml/articulated-duj.toml",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(&path).unwrap();
        let mm = text
            .replace("L = 0.041", "L = 41.0")
            .replace("L1 = 0.2", "L1 = 200.0")
            .replace("L2 = 1.0", "L2 = 1000.0")
            .replace("L3 = 0.8", "L3 = 800.0");
        assert_ne!(mm, text);
        let m_robot = DhRobot::from_toml(&text, "m").unwrap();
        let mm_robot = DhRobot::from_toml(&mm, "mm").unwrap();
        let q = [0.3, 0.4, -0.7, 0.2, 0.5, -0.6];
        let d_m = m_robot.det(&q).unwrap();
        let d_mm = mm_robot.det(&q).unwrap();
        assert!((d_mm / d_m / 1e9 - 1.0).abs() < 1e-9, "{d_m} {d_mm}");
        let s_m = sigma_min(&m_robot, &q, 1.0).unwrap();
        let s_mm = sigma_min(&mm_robot, &q, 1000.0).unwrap();
        assert!((s_m - s_mm).abs() < 1e-12 * s_m.max(1.0), "{s_m} {s_mm}");
        let w_m = manipulability(&m_robot, &q, 1.0).unwrap();
        assert!(
            (w_m - d_m.abs()).abs() < 1e-12,
            "manipulability = |det| for ℓ = 1 m"
        );
        let w_mm = manipulability(&mm_robot, &q, 1000.0).unwrap();
        assert!((w_m - w_mm).abs() < 1e-12);
    }

    #[test]
    fn evaluator_agrees_with_checked_functions() {
        let r = robot("cylindrical1-duj");
        let q = [0.1, 0.2, 0.35, 0.4, -0.5, 0.6];
        for l in [0.5, 1.0, 2.0] {
            let mut e = Evaluator::new(Measure::SigmaMin { length_scale: l }, r.model());
            assert!((e.eval(&r, &q) - sigma_min(&r, &q, l).unwrap()).abs() < 1e-14);
            let mut e = Evaluator::new(Measure::InverseCondition { length_scale: l }, r.model());
            let k = condition_number(&r, &q, l).unwrap();
            assert!((e.eval(&r, &q) * k - 1.0).abs() < 1e-12);
            let mut e = Evaluator::new(Measure::Manipulability { length_scale: l }, r.model());
            // det J_s = det J / ℓ^(3 − n_p), n_p = 2.
            let expected = r.det(&q).unwrap().abs() / l;
            assert!((e.eval(&r, &q) - expected).abs() < 1e-12 * expected.max(1.0));
        }
        let mut e = Evaluator::new(Measure::Det, r.model());
        assert_eq!(e.eval(&r, &q), r.det(&q).unwrap());
    }

    #[test]
    fn bad_measures_are_errors() {
        assert_eq!(
            Measure::from_name("sigma-min", 0.0),
            Err(MeasureError::BadLengthScale(0.0))
        );
        assert!(Measure::from_name("sigma-min", f64::NAN).is_err());
        assert!(matches!(
            Measure::from_name("cond", 1.0),
            Err(MeasureError::UnknownName(n)) if n == "cond"
        ));
        assert_eq!(Measure::from_name("det", 0.0), Ok(Measure::Det));
    }
}
