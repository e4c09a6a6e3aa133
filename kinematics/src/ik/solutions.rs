//! Solutions as users need them: deduplication with wrapped angles, joint-limit filtering,
//! ordering by distance to a seed (re-exported from [`crate::ik::set`]) and branch labels.
//! Nothing here calls a solver, so the solvers and the driver may use it; the trajectory
//! follower, which re-solves, lives above the driver in [`crate::ik::trajectory`].
//!
//! Distances between joint vectors use wrapped differences for revolute joints (radians) and
//! plain differences for prismatic joints (metres): [`distance`] is the Euclidean norm of
//! those differences, [`max_difference`] their largest absolute value.

use crate::ik::types::{rotation, translation, wrap_angle};
use crate::model::JointKind;
use crate::robot::Kinematics;

pub use crate::ik::set::{
    DEDUPE_TOLERANCE, dedupe, distance, joint_difference, max_difference, nearest, seed_distance,
    sort_by_distance, sort_lexicographic, within_limits,
};

/// Which branch a configuration is on: the arm branch index (see [`crate::ik::arm`]) and
/// the wrist solution index (DUJ: 0 principal, 1 its twin, 2 reversed offset, 3 reversed
/// twin; spherical wrist: 0 or 1, the order of [`crate::ik::wrist::SphericalWrist::inverse`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BranchId {
    /// Arm branch index.
    pub arm: usize,
    /// Wrist solution index.
    pub wrist: usize,
}

/// The branch of configuration `q` (radians / metres), found by re-solving the arm for `q`'s
/// own forearm origin and the wrist for its own forearm→last rotation and matching `q`
/// (to 1e-6). `None` without an `[ik]` structure, for a wrong-length or non-finite `q`, or
/// at a singularity where the branch is undefined.
pub fn branch_of(robot: &dyn Kinematics, q: &[f64]) -> Option<BranchId> {
    robot.check_joints(q).ok()?;
    let geometry = crate::ik::iterative::geometry(robot).ok()?;
    let (arm, wrist) = &*geometry;
    let model = robot.model();
    let close = |joints: &[usize; 3], values: &[f64; 3]| {
        joints.iter().zip(values).all(|(&j, &v)| {
            let d = v - q[j];
            let d = match model.joints[j].kind {
                JointKind::Revolute => wrap_angle(d),
                JointKind::Prismatic => d,
            };
            d.abs() < 1e-6
        })
    };
    let t_f = robot.forearm_unchecked(q)?;
    let arm_branch = arm
        .solve(&translation(&t_f))
        .ok()?
        .into_iter()
        .find(|b| close(&arm.joints(), &b.joints))?
        .branch;
    let f_r_last = rotation(&robot.wrist_unchecked(q)?);
    let wrist_index = wrist
        .solve(&f_r_last)
        .ok()?
        .iter()
        .position(|s| close(&wrist.joints(), &s.angles))?;
    Some(BranchId {
        arm: arm_branch,
        wrist: wrist_index,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ik::types::{Method, Solution};
    use crate::test_support::robot;

    fn sol(joints: Vec<f64>, err: f64) -> Solution {
        Solution {
            joints,
            position_error: err,
            orientation_error: 0.0,
            iterations: 0,
            method: Method::ClosedForm,
            within_limits: true,
            continuum: None,
        }
    }

    #[test]
    fn dedupe_wraps_revolute_angles_only() {
        let robot = robot("cylindrical1-duj");
        let pi = std::f64::consts::PI;
        let a = sol(vec![0.5, pi - 1e-9, 0.3, 0.0, 0.0, 0.0], 1e-12);
        let b = sol(vec![0.5, -pi + 1e-9, 0.3, 0.0, 0.0, 0.0], 1e-13);
        let c = sol(vec![0.5 + 2.0 * pi, 0.0, 0.3, 0.0, 0.0, 0.0], 1e-13);
        let out = dedupe(&robot, vec![a.clone(), b.clone(), c.clone()], 1e-6);
        // a and b are the same angle across the wrap; h (prismatic) is not wrapped.
        assert_eq!(out.len(), 2);
        assert_eq!(out[0], b);
        assert_eq!(out[1], c);
    }

    #[test]
    fn sorting_and_nearest() {
        let robot = robot("spherical-duj");
        let seed = [3.1, 0.0, 1.0, 0.0, 0.0, 0.0];
        let mut v = vec![
            sol(vec![0.0, 0.0, 1.0, 0.0, 0.0, 0.0], 0.0),
            sol(vec![-3.1, 0.0, 1.0, 0.0, 0.0, 0.0], 0.0),
            sol(vec![1.0, 0.0, 1.0, 0.0, 0.0, 0.0], 0.0),
        ];
        // -3.1 is 0.083 rad from 3.1 across the wrap.
        assert_eq!(nearest(&robot, &v, &seed).unwrap().joints[0], -3.1);
        sort_by_distance(&robot, &mut v, &seed);
        let firsts: Vec<f64> = v.iter().map(|s| s.joints[0]).collect();
        assert_eq!(firsts, vec![-3.1, 1.0, 0.0]);
        sort_lexicographic(&mut v);
        let firsts: Vec<f64> = v.iter().map(|s| s.joints[0]).collect();
        assert_eq!(firsts, vec![-3.1, 0.0, 1.0]);
        let mut out = v.clone();
        out[1].within_limits = false;
        assert_eq!(within_limits(out).len(), 2);
    }

    #[test]
    fn branch_labels_match_solver_order() {
        let robot = robot("articulated-duj");
        let q = [0.4, 0.6, -0.8, 0.3, 0.2, -0.1];
        assert_eq!(branch_of(&robot, &q).map(|b| b.wrist), Some(0));
        // The twin (θ5 + π, π − θ6) is wrist solution 1.
        let pi = std::f64::consts::PI;
        let twin = [0.4, 0.6, -0.8, 0.3, 0.2 + pi, pi + 0.1];
        assert_eq!(branch_of(&robot, &twin).map(|b| b.wrist), Some(1));
        assert_eq!(branch_of(&robot, &[0.0; 5]), None);
        assert_eq!(branch_of(&self::robot("ur5e"), &[0.0; 6]), None);
    }
}
