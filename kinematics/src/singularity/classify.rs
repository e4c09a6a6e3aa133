//! Classification of singular configurations: which known singularity conditions hold, and
//! "coupled" (Williams 1999, §4: position/orientation coupling through the wrist offset) when
//! none does.
//!
//! The conditions a robot can have are read from its model's `[ik]` section (which joints
//! form the regional arm and the wrist, and which arm and wrist they are) — nothing is keyed
//! on robot names:
//!
//! | condition | applies to | residual |
//! |---|---|---|
//! | [`Condition::WristC6`] θ6 = ±90° (c6 = 0) | DUJ wrist (3rd wrist joint) | angle from ±90°, rad |
//! | [`Condition::WristC5`] θ5 = ±90° (c5 = 0) | DUJ wrist (2nd wrist joint) | angle from ±90°, rad |
//! | [`Condition::WristAligned`] axes 4 and 6 parallel | spherical wrist | angle between the axes, rad |
//! | [`Condition::RadialZero`] r = 0 | cylindrical I/II, spherical arms (3rd arm joint) | \|r\|, m |
//! | [`Condition::Pole`] φ = ±90° | spherical arm (2nd arm joint) | angle from ±90°, rad |
//! | [`Condition::Elbow`] axis 2, axis 3 and the wrist centre coplanar in line | articulated, PUMA | angle from straight/folded, rad |
//! | [`Condition::Shoulder`] wrist centre on axis 1 | articulated, PUMA | distance, m |
//!
//! The wrist centre is the origin of the forearm frame `{F}` of the `[ik]` section (for the
//! articulated arm the end of link L3). The elbow residual is the angle at axis 3 between the
//! directions to axis 2 and to the wrist centre, projected on the plane normal to the
//! (parallel) axes 2 and 3, measured from 0° or 180° — for Table A.6 exactly `|θ3|` or
//! `|θ3 ∓ 180°|`. A condition *holds* when its residual is within the tolerance.
//!
//! With an offset wrist the arm's own singular surfaces are shifted: a singular configuration
//! near, but not on, the elbow surface is coupled, and [`Classification::nearest`] says which
//! known condition it is closest to.

use nalgebra::{Matrix4, Vector3};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::error::KinematicsError;
use crate::model::{ArmSolver, Column, Convention, JointKind, RobotModel, WristSolver};
use crate::robot::Kinematics;

/// A known singularity condition (see the module table).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Condition {
    /// DUJ wrist θ6 = ±90° (c6 = 0): a factor of every DUJ robot's determinant.
    WristC6,
    /// DUJ wrist θ5 = ±90° (c5 = 0).
    WristC5,
    /// Spherical wrist: the first and last wrist axes are parallel.
    WristAligned,
    /// Radial prismatic joint r = 0 (cylindrical and spherical arms).
    RadialZero,
    /// Spherical arm pole φ = ±90°: the wrist centre on the base axis.
    Pole,
    /// Elbow straight or folded.
    Elbow,
    /// Wrist centre on the first joint axis.
    Shoulder,
}

impl Condition {
    /// Human description with the convention used.
    pub fn describe(self) -> &'static str {
        match self {
            Condition::WristC6 => "DUJ wrist theta6 = ±90° (c6 = 0)",
            Condition::WristC5 => "DUJ wrist theta5 = ±90° (c5 = 0)",
            Condition::WristAligned => "spherical wrist axes 4 and 6 aligned",
            Condition::RadialZero => "radial joint r = 0",
            Condition::Pole => "spherical arm pole phi = ±90°",
            Condition::Elbow => "elbow straight or folded (arm's own singularity)",
            Condition::Shoulder => "wrist centre on axis 1 (arm's own singularity)",
        }
    }

    /// Unit of the residual: `rad` or `m`.
    pub fn unit(self) -> &'static str {
        match self {
            Condition::RadialZero | Condition::Shoulder => "m",
            _ => "rad",
        }
    }
}

/// One checked condition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConditionCheck {
    /// The condition.
    pub condition: Condition,
    /// Distance from it (`rad` or `m`, see [`Condition::unit`]).
    pub residual: f64,
    /// Whether the residual is within tolerance.
    pub holds: bool,
}

/// Which known conditions a configuration satisfies.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Classification {
    /// Every condition applicable to the robot, with its residual.
    pub checks: Vec<ConditionCheck>,
    /// The conditions that hold.
    pub known: Vec<Condition>,
    /// `true` when no known condition holds (and the robot has an `[ik]` section to define
    /// them): a coupled singularity, if the configuration is singular.
    pub coupled: bool,
    /// The condition with the smallest residual relative to its tolerance, if any applies.
    pub nearest: Option<Condition>,
}

/// Tolerances of [`classify`]. `Default`: 1e-6 rad and 1e-6 m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClassifyOptions {
    /// Tolerance of the angular residuals, rad.
    pub angle_tol: f64,
    /// Tolerance of the length residuals, m.
    pub length_tol: f64,
}

impl Default for ClassifyOptions {
    fn default() -> Self {
        ClassifyOptions {
            angle_tol: 1e-6,
            length_tol: 1e-6,
        }
    }
}

/// Why a classification could not run.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum ClassifyError {
    /// Bad joint vector.
    #[error(transparent)]
    Joints(#[from] KinematicsError),
    /// The model has no `[ik]` section, so no arm/wrist conditions are defined.
    #[error("robot `{0}` has no [ik] section: no known singularity conditions to check")]
    NoIkStructure(String),
    /// A tolerance is not a positive finite number.
    #[error("classification tolerance must be positive and finite, got {0}")]
    BadTolerance(f64),
}

/// The conditions applicable to `model` (empty without an `[ik]` section).
pub fn known_conditions(model: &RobotModel) -> Vec<Condition> {
    let Some(ik) = &model.ik else {
        return Vec::new();
    };
    let mut out = Vec::new();
    match ik.wrist {
        WristSolver::Duj if ik.wrist_joints.len() >= 3 => {
            out.extend([Condition::WristC6, Condition::WristC5]);
        }
        WristSolver::Spherical if ik.wrist_joints.len() >= 3 => out.push(Condition::WristAligned),
        _ => {}
    }
    let prismatic = |n: usize| {
        ik.arm_joints
            .get(n)
            .is_some_and(|&j| model.joints[j].kind == JointKind::Prismatic)
    };
    let revolute = |n: usize| {
        ik.arm_joints
            .get(n)
            .is_some_and(|&j| model.joints[j].kind == JointKind::Revolute)
    };
    match ik.arm {
        ArmSolver::Cartesian => {}
        ArmSolver::Cylindrical1 | ArmSolver::Cylindrical2 => {
            if prismatic(2) {
                out.push(Condition::RadialZero);
            }
        }
        ArmSolver::Spherical => {
            if prismatic(2) {
                out.push(Condition::RadialZero);
            }
            if revolute(1) {
                out.push(Condition::Pole);
            }
        }
        ArmSolver::Articulated | ArmSolver::Puma => {
            if revolute(1) && revolute(2) {
                out.push(Condition::Elbow);
            }
            if revolute(0) {
                out.push(Condition::Shoulder);
            }
        }
    }
    out
}

/// Axis line (point, unit direction) of revolute joint `joint` in the base frame: the z axis
/// of the frame its first `theta` term rotates about.
fn axis_of(
    model: &RobotModel,
    frames: &[Matrix4<f64>],
    joint: usize,
) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let row = model
        .rows
        .iter()
        .position(|r| r.get(Column::Theta).coeff_of(joint) != 0.0)?;
    let f = match model.convention {
        Convention::Modified => &frames[row + 1],
        Convention::Standard => &frames[row],
    };
    Some((
        Vector3::new(f[(0, 3)], f[(1, 3)], f[(2, 3)]),
        Vector3::new(f[(0, 2)], f[(1, 2)], f[(2, 2)]).normalize(),
    ))
}

/// Angle of `c` from `±90°`, i.e. `asin(|cos x|)`, in `[0, π/2]`.
fn from_right_angle(x: f64) -> f64 {
    x.cos().abs().min(1.0).asin()
}

/// Checks every applicable condition at `q` (see the module docs). Meant for singular
/// configurations, e.g. the output of [`super::refine`]; it does not itself test singularity.
pub fn classify<K: Kinematics + ?Sized>(
    robot: &K,
    q: &[f64],
    opts: &ClassifyOptions,
) -> Result<Classification, ClassifyError> {
    robot.check_joints(q)?;
    for t in [opts.angle_tol, opts.length_tol] {
        if !(t.is_finite() && t > 0.0) {
            return Err(ClassifyError::BadTolerance(t));
        }
    }
    let model = robot.model();
    let ik = model
        .ik
        .as_ref()
        .ok_or_else(|| ClassifyError::NoIkStructure(model.name.clone()))?;
    let frames = robot.frames(q)?;
    let centre = robot.forearm(q)?;
    let centre = Vector3::new(centre[(0, 3)], centre[(1, 3)], centre[(2, 3)]);
    let mut checks = Vec::new();
    for condition in known_conditions(model) {
        let residual = match condition {
            Condition::WristC6 => Some(from_right_angle(q[ik.wrist_joints[2]])),
            Condition::WristC5 => Some(from_right_angle(q[ik.wrist_joints[1]])),
            Condition::WristAligned => {
                let a = axis_of(model, &frames, ik.wrist_joints[0]);
                let b = axis_of(model, &frames, ik.wrist_joints[2]);
                a.zip(b)
                    .map(|((_, za), (_, zb))| za.cross(&zb).norm().min(1.0).asin())
            }
            Condition::RadialZero => Some(q[ik.arm_joints[2]].abs()),
            Condition::Pole => Some(from_right_angle(q[ik.arm_joints[1]])),
            Condition::Elbow => {
                let a2 = axis_of(model, &frames, ik.arm_joints[1]);
                let a3 = axis_of(model, &frames, ik.arm_joints[2]);
                a2.zip(a3).and_then(|((p2, z2), (p3, z3))| {
                    if z2.cross(&z3).norm() > 1e-9 {
                        return None; // not a planar elbow
                    }
                    let flat = |v: Vector3<f64>| v - z2 * z2.dot(&v);
                    let back = flat(p2 - p3);
                    let fore = flat(centre - p3);
                    let (nb, nf) = (back.norm(), fore.norm());
                    if nb == 0.0 || nf == 0.0 {
                        return Some(0.0);
                    }
                    Some((back.cross(&fore).norm() / (nb * nf)).min(1.0).asin())
                })
            }
            Condition::Shoulder => axis_of(model, &frames, ik.arm_joints[0]).map(|(p, z)| {
                let d = centre - p;
                (d - z * z.dot(&d)).norm()
            }),
        };
        if let Some(residual) = residual {
            let tol = if condition.unit() == "m" {
                opts.length_tol
            } else {
                opts.angle_tol
            };
            checks.push((
                ConditionCheck {
                    condition,
                    residual,
                    holds: residual <= tol,
                },
                residual / tol,
            ));
        }
    }
    let nearest = checks
        .iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(c, _)| c.condition);
    let checks: Vec<ConditionCheck> = checks.into_iter().map(|(c, _)| c).collect();
    let known: Vec<Condition> = checks
        .iter()
        .filter(|c| c.holds)
        .map(|c| c.condition)
        .collect();
    Ok(Classification {
        coupled: known.is_empty(),
        known,
        checks,
        nearest,
    })
}
