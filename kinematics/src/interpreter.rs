//! The generic DH interpreter: reads a [`RobotModel`] at run time and evaluates it plainly.
//!
//! This is the oracle every generated robot is tested against and the baseline every
//! benchmark compares with, so it favours obviousness over speed: one 4×4 matrix per row,
//! multiplied in order, and the Jacobian built column by column from the frames (the paper's
//! Eq. 14, generalised to every column a joint variable can sit in).

use kinematics_schema::plan::GeometricPlan;
use std::path::Path;

use nalgebra::{Matrix4, Matrix6, Vector3};

use crate::error::KinematicsError;
use crate::model::{Column, Convention, DhRow, FixedTransform, RobotModel};
use crate::robot::Kinematics;

/// A robot loaded at run time from its TOML description.
#[derive(Clone, Debug)]
pub struct DhRobot {
    model: RobotModel,
    /// The closed-form IK plan, prepared once at load time (as the derive does at compile
    /// time).
    plan: Option<GeometricPlan>,
    /// The plan prepared for [`DhRobot::ik_all`] (whether its form reproduces this FK).
    prepared: Option<crate::ik::geometric_plan::PreparedPlan>,
    /// The general 6R solver, prepared on first use for a chain without a closed form.
    general: std::sync::OnceLock<Option<crate::ik::general6r::General6r>>,
    /// The offset-wrist IK set-up, built on first use ([`Kinematics::ik_cache`]; the model
    /// never changes after loading, so it stays valid).
    ik_cache: crate::ik::prepared::IkCache,
}

impl DhRobot {
    /// Wraps a validated model, classifying its structure once for IK.
    pub fn from_model(model: RobotModel) -> Self {
        let plan = GeometricPlan::for_model(&model);
        let mut robot = DhRobot {
            model,
            plan,
            prepared: None,
            general: std::sync::OnceLock::new(),
            ik_cache: crate::ik::prepared::IkCache::new(),
        };
        robot.prepared = plan.map(|p| crate::ik::geometric_plan::PreparedPlan::new(&robot, p));
        robot
    }

    /// Every real inverse-kinematics solution of `pose` (`T_base_last`, metres) by the
    /// closed-form plan prepared at load time, as a generated robot's `ik_all` returns them:
    /// joint vectors in radians, each verified to 1e-10 m / 1e-10 rad
    /// ([`crate::ik::geometric_plan::PreparedPlan`]), the continua flagged. Errors: a pose
    /// that is not a finite homogeneous transform with a proper rotation;
    /// [`crate::ik::IkError::Unsupported`] if the structure admits no closed form.
    pub fn ik_all(
        &self,
        pose: &Matrix4<f64>,
    ) -> Result<crate::ik::geometric_plan::JointSolutions, crate::ik::IkError> {
        let Some(prepared) = &self.prepared else {
            return Err(crate::ik::IkError::Unsupported(format!(
                "robot `{}` has no closed-form plan",
                self.model.name
            )));
        };
        let pose = crate::ik::ValidPose::new(pose)?;
        prepared.solve_joints(self, &pose)
    }

    /// Parses a TOML robot description; `file` names it in diagnostics.
    pub fn from_toml(source: &str, file: &str) -> Result<Self, KinematicsError> {
        kinematics_schema::parse_str(source, file)
            .map(Self::from_model)
            .map_err(|d| KinematicsError::Model(d.to_string()))
    }

    /// Reads and parses a TOML robot file: a regular file (a device such as `/dev/zero` or
    /// a FIFO is refused before it is opened) of at most
    /// [`kinematics_schema::MAX_FILE_BYTES`] (16 MiB), in UTF-8.
    pub fn from_path(path: &Path) -> Result<Self, KinematicsError> {
        kinematics_schema::parse_file(path)
            .map(Self::from_model)
            .map_err(|d| KinematicsError::Model(d.to_string()))
    }
}

/// A fixed `[base]`/`[tool]` transform as a homogeneous matrix.
pub fn fixed_matrix(t: &FixedTransform) -> Matrix4<f64> {
    let r = &t.rotation;
    let p = &t.translation;
    Matrix4::new(
        r[0][0], r[0][1], r[0][2], p[0], r[1][0], r[1][1], r[1][2], p[1], r[2][0], r[2][1],
        r[2][2], p[2], 0.0, 0.0, 0.0, 1.0,
    )
}

fn rot_x(a: f64) -> Matrix4<f64> {
    let (s, c) = a.sin_cos();
    Matrix4::new(
        1.0, 0.0, 0.0, 0.0, 0.0, c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0,
    )
}

fn rot_z(a: f64) -> Matrix4<f64> {
    let (s, c) = a.sin_cos();
    Matrix4::new(
        c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    )
}

fn trans(x: f64, y: f64, z: f64) -> Matrix4<f64> {
    Matrix4::new(
        1.0, 0.0, 0.0, x, 0.0, 1.0, 0.0, y, 0.0, 0.0, 1.0, z, 0.0, 0.0, 0.0, 1.0,
    )
}

/// The transform of one DH row for joint vector `q`, written out in closed form:
/// modified `RotX(α) TransX(a) RotZ(θ) TransZ(d)` or standard `RotZ(θ) TransZ(d) TransX(a) RotX(α)`.
pub fn row_transform(convention: Convention, row: &DhRow, q: &[f64]) -> Matrix4<f64> {
    let (sa, ca) = row.alpha.eval(q).sin_cos();
    let (st, ct) = row.theta.eval(q).sin_cos();
    let a = row.a.eval(q);
    let d = row.d.eval(q);
    match convention {
        Convention::Modified => Matrix4::new(
            ct,
            -st,
            0.0,
            a, //
            st * ca,
            ct * ca,
            -sa,
            -sa * d, //
            st * sa,
            ct * sa,
            ca,
            ca * d, //
            0.0,
            0.0,
            0.0,
            1.0,
        ),
        Convention::Standard => Matrix4::new(
            ct,
            -st * ca,
            st * sa,
            a * ct, //
            st,
            ct * ca,
            -ct * sa,
            a * st, //
            0.0,
            sa,
            ca,
            d, //
            0.0,
            0.0,
            0.0,
            1.0,
        ),
    }
}

fn base(model: &RobotModel) -> Matrix4<f64> {
    model
        .base
        .as_ref()
        .map_or_else(Matrix4::identity, fixed_matrix)
}

/// Every frame in the base frame: frame 0 (the base transform), the frame after each row, and
/// the tool frame if the model has a tool transform.
pub fn chain_frames(model: &RobotModel, q: &[f64]) -> Vec<Matrix4<f64>> {
    let mut frames = Vec::with_capacity(model.rows.len() + 2);
    let mut t = base(model);
    frames.push(t);
    for row in &model.rows {
        t *= row_transform(model.convention, row, q);
        frames.push(t);
    }
    if let Some(tool) = &model.tool {
        frames.push(t * fixed_matrix(tool));
    }
    frames
}

fn column3(t: &Matrix4<f64>, c: usize) -> Vector3<f64> {
    Vector3::new(t[(0, c)], t[(1, c)], t[(2, c)])
}

/// The 6×n Jacobian (rows `[v; ω]` of the last frame's origin, base frame), column-major.
pub fn jacobian_into(model: &RobotModel, q: &[f64], out: &mut [f64]) {
    let n = model.joints.len();
    assert_eq!(
        out.len(),
        6 * n,
        "Jacobian buffer must hold 6 x dof entries"
    );
    out.fill(0.0);
    let frames = chain_frames(model, q);
    let p_h = column3(frames.last().expect("at least frame 0"), 3);
    let mut add = |joint: usize, coeff: f64, v: Vector3<f64>, w: Vector3<f64>| {
        let col = &mut out[6 * joint..6 * joint + 6];
        for k in 0..3 {
            col[k] += coeff * v[k];
            col[3 + k] += coeff * w[k];
        }
    };
    for (i, row) in model.rows.iter().enumerate() {
        let before = &frames[i];
        let after = &frames[i + 1];
        for column in Column::ALL {
            for term in &row.get(column).terms {
                // (axis, point on the axis, rotation?) of the motion this cell produces.
                let (axis, origin, rotation) = match (model.convention, column) {
                    (Convention::Modified, Column::Alpha) => {
                        (column3(before, 0), column3(before, 3), true)
                    }
                    (Convention::Modified, Column::A) => (column3(before, 0), p_h, false),
                    (Convention::Modified, Column::Theta) => {
                        (column3(after, 2), column3(after, 3), true)
                    }
                    (Convention::Modified, Column::D) => (column3(after, 2), p_h, false),
                    (Convention::Standard, Column::Theta) => {
                        (column3(before, 2), column3(before, 3), true)
                    }
                    (Convention::Standard, Column::D) => (column3(before, 2), p_h, false),
                    (Convention::Standard, Column::A) => (column3(after, 0), p_h, false),
                    (Convention::Standard, Column::Alpha) => {
                        (column3(after, 0), column3(after, 3), true)
                    }
                };
                if rotation {
                    add(term.joint, term.coeff, axis.cross(&(p_h - origin)), axis);
                } else {
                    add(term.joint, term.coeff, axis, Vector3::zeros());
                }
            }
        }
    }
}

/// The base → forearm and forearm → last partial chains of the `[ik]` section.
pub fn partial_chains(model: &RobotModel, q: &[f64]) -> Option<(Matrix4<f64>, Matrix4<f64>)> {
    let ik = model.ik.as_ref()?;
    let mut arm = base(model);
    for row in &model.rows[..ik.forearm_row] {
        arm *= row_transform(model.convention, row, q);
    }
    let split = &model.rows[ik.forearm_row];
    let mut wrist = Matrix4::identity();
    if ik.split_theta {
        arm *= rot_x(split.alpha.eval(q)) * trans(split.a.eval(q), 0.0, split.d.eval(q));
        wrist = rot_z(split.theta.eval(q));
    } else {
        arm *= row_transform(model.convention, split, q);
    }
    for row in &model.rows[ik.forearm_row + 1..] {
        wrist *= row_transform(model.convention, row, q);
    }
    if let Some(tool) = &model.tool {
        wrist *= fixed_matrix(tool);
    }
    Some((arm, wrist))
}

impl Kinematics for DhRobot {
    fn geometric_plan(&self) -> Option<&GeometricPlan> {
        self.plan.as_ref()
    }

    fn general6r(&self) -> Option<&crate::ik::general6r::General6r> {
        if self.plan.is_some() {
            return None;
        }
        self.general
            .get_or_init(|| crate::ik::general6r::General6r::for_model(&self.model))
            .as_ref()
    }

    fn model(&self) -> &RobotModel {
        &self.model
    }

    fn ik_cache(&self) -> Option<&crate::ik::prepared::IkCache> {
        Some(&self.ik_cache)
    }

    fn fk_unchecked(&self, q: &[f64]) -> Matrix4<f64> {
        assert_eq!(q.len(), self.model.joints.len(), "joint vector length");
        let mut t = base(&self.model);
        for row in &self.model.rows {
            t *= row_transform(self.model.convention, row, q);
        }
        if let Some(tool) = &self.model.tool {
            t *= fixed_matrix(tool);
        }
        t
    }

    fn jacobian_unchecked(&self, q: &[f64], out: &mut [f64]) {
        jacobian_into(&self.model, q, out);
    }

    fn det_unchecked(&self, q: &[f64]) -> f64 {
        if self.model.joints.len() != 6 {
            return f64::NAN;
        }
        let mut buf = [0.0; 36];
        jacobian_into(&self.model, q, &mut buf);
        Matrix6::from_column_slice(&buf).lu().determinant()
    }

    fn forearm_unchecked(&self, q: &[f64]) -> Option<Matrix4<f64>> {
        partial_chains(&self.model, q).map(|(arm, _)| arm)
    }

    fn wrist_unchecked(&self, q: &[f64]) -> Option<Matrix4<f64>> {
        partial_chains(&self.model, q).map(|(_, wrist)| wrist)
    }
}
