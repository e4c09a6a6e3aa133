//! The [`Kinematics`] trait: what every robot offers, generated or interpreted.
//!
//! Frames: the base frame is the frame before the first DH row (times the optional fixed
//! `[base]` transform); the last frame is the last DH row's frame (times the optional `[tool]`
//! transform), the paper's `{H}`. Units: metres and radians. Poses are homogeneous 4×4
//! matrices `T_base_last` (the last frame expressed in the base frame).
//!
//! The geometric Jacobian is 6×n, rows `(vx, vy, vz, ωx, ωy, ωz)`: the linear velocity of the
//! last frame's origin and the angular velocity, both in the base frame; columns in joint
//! declaration order. Buffers are column-major (nalgebra's layout): entry `(row, col)` is at
//! `col * 6 + row`.

use nalgebra::{Dyn, Matrix4, OMatrix, U6};

use crate::error::KinematicsError;
use crate::model::RobotModel;
use crate::schema::plan::GeometricPlan;

/// A 6×n geometric Jacobian (rows `[v; ω]`, base frame).
pub type Jacobian = OMatrix<f64, U6, Dyn>;

/// Forward kinematics, Jacobian and determinant of one robot.
///
/// The `*_unchecked` methods are the hot-path primitives: they require `q.len() == self.dof()`
/// (and `out.len() == 6 * self.dof()`), and panic on a length mismatch as slice indexing does.
/// Non-finite joint values propagate as NaN. The checked methods ([`Kinematics::fk`],
/// [`Kinematics::jacobian`], [`Kinematics::det`], ...) validate their input and return a
/// [`KinematicsError`] instead.
pub trait Kinematics: Send + Sync {
    /// The validated model: name, joints, limits, named ranges, DH table, `[ik]` section.
    fn model(&self) -> &RobotModel;

    /// Pose of the last frame in the base frame, `T_base_last`. See the trait docs for the
    /// precondition on `q`.
    fn fk_unchecked(&self, q: &[f64]) -> Matrix4<f64>;

    /// Writes the 6×n Jacobian, column-major, into `out` (`out.len() == 6 * dof`).
    fn jacobian_unchecked(&self, q: &[f64], out: &mut [f64]);

    /// Determinant of the 6×6 Jacobian. Meaningless (NaN) if `dof != 6`.
    fn det_unchecked(&self, q: &[f64]) -> f64;

    /// `det J` along one joint: `out[t]` is [`Kinematics::det_unchecked`] at `q` with joint
    /// `joint` set to `values[t]` (radians or metres), bit for bit. Requires
    /// `values.len() == out.len()`, `joint < q.len()` and `q.len() == self.dof()`.
    ///
    /// The default body is compiled for each implementing type, so even through
    /// `&dyn Kinematics` it costs one dynamic call per run and calls `det_unchecked`
    /// statically; with the varied joint a constant the optimiser can hoist the terms of the
    /// other joints (their sines and cosines) out of the loop. Used by the singularity scans.
    fn det_along(&self, q: &[f64], joint: usize, values: &[f64], out: &mut [f64]) {
        det_along_with(self, q, joint, values, out);
    }

    /// Pose of the forearm frame `{F}` in the base frame (`T_base_F`, base transform included),
    /// over the arm rows of the `[ik]` section; `None` without one.
    fn forearm_unchecked(&self, q: &[f64]) -> Option<Matrix4<f64>>;

    /// Pose of the last frame in the forearm frame (`T_F_last`, tool transform included),
    /// over the wrist rows of the `[ik]` section; `None` without one.
    fn wrist_unchecked(&self, q: &[f64]) -> Option<Matrix4<f64>>;

    /// The closed-form IK plan found from the DH table (family, kinematic form, joint map),
    /// prepared once: at compile time for generated robots, at load time for [`crate::DhRobot`].
    /// `None` when the structure admits no geometric closed form (the default).
    fn geometric_plan(&self) -> Option<&GeometricPlan> {
        None
    }

    /// The general 6R solver ([`crate::ik::general6r::General6r`]) for a six-revolute chain
    /// whose structure admits no closed form (the FANUC CRX), prepared once on first use.
    /// `None` for every other robot (the default).
    fn general6r(&self) -> Option<&crate::ik::general6r::General6r> {
        None
    }

    /// The robot's IK set-up cache ([`crate::ik::prepared::IkCache`]): the prepared data the
    /// offset-wrist solvers derive from the model alone, built on first use and kept, so
    /// that repeated driver calls ([`crate::ik::solver::solve_all`], the free
    /// [`crate::ik::iterative::iterate`]) do no per-call set-up. `None` (the default): every
    /// call prepares afresh.
    ///
    /// An implementation must return a cache that belongs to this robot's model alone
    /// (never one shared with a robot of another model): the derive's robots use a `static`
    /// per type, [`crate::DhRobot`] a field.
    fn ik_cache(&self) -> Option<&crate::ik::prepared::IkCache> {
        None
    }

    /// Robot name.
    fn name(&self) -> &str {
        &self.model().name
    }

    /// Number of joints.
    fn dof(&self) -> usize {
        self.model().joints.len()
    }

    /// Checks length and finiteness of a joint vector.
    fn check_joints(&self, q: &[f64]) -> Result<(), KinematicsError> {
        let model = self.model();
        if q.len() != model.joints.len() {
            return Err(KinematicsError::JointCount {
                robot: model.name.clone(),
                expected: model.joints.len(),
                got: q.len(),
            });
        }
        if let Some((index, &value)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(KinematicsError::NonFiniteJoint {
                index,
                name: model.joints[index].name.clone(),
                value,
            });
        }
        Ok(())
    }

    /// Checked forward kinematics: `T_base_last` for the joint vector `q` (metres, radians).
    fn fk(&self, q: &[f64]) -> Result<Matrix4<f64>, KinematicsError> {
        self.check_joints(q)?;
        Ok(self.fk_unchecked(q))
    }

    /// Checked 6×n geometric Jacobian (rows `[v; ω]` of the last frame's origin, base frame).
    fn jacobian(&self, q: &[f64]) -> Result<Jacobian, KinematicsError> {
        self.check_joints(q)?;
        let mut j = Jacobian::zeros(q.len());
        self.jacobian_unchecked(q, j.as_mut_slice());
        Ok(j)
    }

    /// Checked Jacobian determinant; an error unless the robot has 6 joints.
    fn det(&self, q: &[f64]) -> Result<f64, KinematicsError> {
        self.check_joints(q)?;
        if self.dof() != 6 {
            return Err(KinematicsError::NotSquare {
                robot: self.name().to_string(),
                dof: self.dof(),
            });
        }
        Ok(self.det_unchecked(q))
    }

    /// Checked `T_base_F` (forearm frame), an error without an `[ik]` section.
    fn forearm(&self, q: &[f64]) -> Result<Matrix4<f64>, KinematicsError> {
        self.check_joints(q)?;
        self.forearm_unchecked(q)
            .ok_or_else(|| KinematicsError::NoIkStructure {
                robot: self.name().to_string(),
            })
    }

    /// Checked `T_F_last` (wrist chain), an error without an `[ik]` section.
    fn wrist(&self, q: &[f64]) -> Result<Matrix4<f64>, KinematicsError> {
        self.check_joints(q)?;
        self.wrist_unchecked(q)
            .ok_or_else(|| KinematicsError::NoIkStructure {
                robot: self.name().to_string(),
            })
    }

    /// Every frame of the chain in the base frame: `frames[0]` is frame 0 (the base transform,
    /// identity without one), `frames[i]` the frame after DH row `i`, and, if the robot has a
    /// tool transform, one more entry for the tool frame. The last entry equals [`Kinematics::fk`].
    fn frames(&self, q: &[f64]) -> Result<Vec<Matrix4<f64>>, KinematicsError> {
        self.check_joints(q)?;
        Ok(crate::interpreter::chain_frames(self.model(), q))
    }
}

/// The default [`Kinematics::det_along`]: dispatches on the varied joint so that, for 6-joint
/// robots, the loop sees a constant index into a local joint array.
#[inline]
fn det_along_with<K: Kinematics + ?Sized>(
    robot: &K,
    q: &[f64],
    joint: usize,
    values: &[f64],
    out: &mut [f64],
) {
    assert_eq!(values.len(), out.len(), "det_along: one output per value");
    /// The loop for the varied joint `J` of a 6-joint robot.
    #[inline(always)]
    fn along<K: Kinematics + ?Sized, const J: usize>(
        robot: &K,
        base: &[f64; 6],
        values: &[f64],
        out: &mut [f64],
    ) {
        let mut q = *base;
        for (o, &v) in out.iter_mut().zip(values) {
            q[J] = v;
            *o = robot.det_unchecked(&q);
        }
    }
    if let Ok(base) = <&[f64; 6]>::try_from(q) {
        match joint {
            0 => along::<K, 0>(robot, base, values, out),
            1 => along::<K, 1>(robot, base, values, out),
            2 => along::<K, 2>(robot, base, values, out),
            3 => along::<K, 3>(robot, base, values, out),
            4 => along::<K, 4>(robot, base, values, out),
            5 => along::<K, 5>(robot, base, values, out),
            _ => panic!("det_along: joint {joint} out of range for 6 joints"),
        }
    } else {
        let mut q = q.to_vec();
        for (o, &v) in out.iter_mut().zip(values) {
            q[joint] = v;
            *o = robot.det_unchecked(&q);
        }
    }
}
