//! Following a trajectory of poses with the driver: each pose is solved nearest to the previous
//! solution, so the branch stays continuous where it can; branch switches, jumps, near-singular
//! poses and sign changes of `det J` are reported. This sits above the driver
//! ([`crate::ik::solver`]) because it re-solves; [`crate::ik::solutions`] below it does not.
//!
//! Units: poses `T_base_last` in metres, joints in radians / metres; distances as
//! [`crate::ik::solutions::distance`].

use nalgebra::Matrix4;

use crate::ik::solutions::{BranchId, branch_of, distance};
use crate::ik::solver::{self, SolveOptions};
use crate::ik::types::{IkError, Solution};
use crate::robot::Kinematics;

/// Settings of [`follow`].
#[derive(Clone, Debug, PartialEq)]
pub struct TrajectoryOptions {
    /// Driver settings for each pose.
    pub solve: SolveOptions,
    /// `|det J|` below this is reported as [`TrajectoryEvent::NearSingular`] (default 1e-6,
    /// the paper's threshold; units of the 6×6 Jacobian's determinant).
    pub singular_det: f64,
    /// A step larger than this between consecutive solutions ([`distance`], rad / m) is
    /// reported as [`TrajectoryEvent::Jump`] (default 0.5).
    pub max_step: f64,
}

impl Default for TrajectoryOptions {
    fn default() -> Self {
        TrajectoryOptions {
            solve: SolveOptions::default(),
            singular_det: 1e-6,
            max_step: 0.5,
        }
    }
}

/// One solved pose of a trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct TrajectoryPoint {
    /// The solution nearest to the previous one.
    pub solution: Solution,
    /// Its branch ([`branch_of`]), if defined.
    pub branch: Option<BranchId>,
    /// Jacobian determinant there (6-joint robots).
    pub det: Option<f64>,
}

/// Something the follower noticed, with the index of the pose where it happened.
#[derive(Clone, Debug, PartialEq)]
pub enum TrajectoryEvent {
    /// The branch changed from the previous pose (or from the start configuration).
    BranchSwitch {
        /// Pose index.
        index: usize,
        /// Previous branch.
        from: Option<BranchId>,
        /// New branch.
        to: Option<BranchId>,
    },
    /// `|det J|` fell below [`TrajectoryOptions::singular_det`].
    NearSingular {
        /// Pose index.
        index: usize,
        /// The determinant.
        det: f64,
    },
    /// `det J` changed sign since the previous pose: a singularity lies between them.
    SingularityCrossed {
        /// Pose index (the singularity is between `index − 1` and `index`).
        index: usize,
        /// Determinant at the previous pose.
        before: f64,
        /// Determinant at this pose.
        after: f64,
    },
    /// The joints moved more than [`TrajectoryOptions::max_step`].
    Jump {
        /// Pose index.
        index: usize,
        /// The step ([`distance`]).
        distance: f64,
    },
    /// No solution at this pose; the follower keeps the previous configuration as seed.
    Failed {
        /// Pose index.
        index: usize,
        /// Why.
        error: IkError,
    },
}

/// The result of [`follow`].
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// One entry per pose: `None` where solving failed (see the `Failed` event).
    pub points: Vec<Option<TrajectoryPoint>>,
    /// Events in pose order.
    pub events: Vec<TrajectoryEvent>,
}

/// Follows `poses` (`T_base_last`, metres) from the configuration `start`: each pose is
/// solved with [`solver::solve_nearest_with`] seeded by the previous solution, so the branch
/// stays continuous where it can; branch switches, jumps, near-singular poses and sign
/// changes of `det J` are reported as [`TrajectoryEvent`]s.
///
/// Errors: a bad `start` ([`IkError::Joints`]). A bad or unreachable pose is a `Failed` event,
/// not an error.
pub fn follow(
    robot: &dyn Kinematics,
    poses: &[Matrix4<f64>],
    start: &[f64],
    opts: &TrajectoryOptions,
) -> Result<Trajectory, IkError> {
    robot.check_joints(start)?;
    let square = robot.dof() == 6;
    let mut seed = start.to_vec();
    let mut prev_branch = branch_of(robot, start);
    let mut prev_det = square.then(|| robot.det_unchecked(start));
    let mut points = Vec::with_capacity(poses.len());
    let mut events = Vec::new();
    for (index, pose) in poses.iter().enumerate() {
        match solver::solve_nearest_with(robot, pose, &seed, &opts.solve) {
            Ok(solution) => {
                let branch = branch_of(robot, &solution.joints);
                let det = square.then(|| robot.det_unchecked(&solution.joints));
                if branch != prev_branch {
                    events.push(TrajectoryEvent::BranchSwitch {
                        index,
                        from: prev_branch,
                        to: branch,
                    });
                }
                let step = distance(robot, &solution.joints, &seed);
                if step > opts.max_step {
                    events.push(TrajectoryEvent::Jump {
                        index,
                        distance: step,
                    });
                }
                if let Some(d) = det {
                    if d.abs() < opts.singular_det {
                        events.push(TrajectoryEvent::NearSingular { index, det: d });
                    }
                    if let Some(p) = prev_det
                        && p * d < 0.0
                    {
                        events.push(TrajectoryEvent::SingularityCrossed {
                            index,
                            before: p,
                            after: d,
                        });
                    }
                }
                seed.clone_from(&solution.joints);
                prev_branch = branch;
                prev_det = det;
                points.push(Some(TrajectoryPoint {
                    solution,
                    branch,
                    det,
                }));
            }
            Err(error) => {
                events.push(TrajectoryEvent::Failed { index, error });
                points.push(None);
            }
        }
    }
    Ok(Trajectory { points, events })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ik::solutions::max_difference;
    use crate::test_support::robot;

    fn path(a: &[f64; 6], b: &[f64; 6], t: f64) -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect()
    }

    #[test]
    fn follower_keeps_the_branch_along_a_smooth_path() {
        let robot = robot("spherical-duj");
        let (a, b) = (
            [0.2, 0.3, 0.8, -0.4, 0.2, -0.3],
            [1.4, -0.5, 1.1, 0.9, -0.6, 0.5],
        );
        let n = 25;
        let poses: Vec<_> = (0..=n)
            .map(|k| robot.fk_unchecked(&path(&a, &b, k as f64 / n as f64)))
            .collect();
        let traj = follow(&robot, &poses, &a, &TrajectoryOptions::default()).unwrap();
        assert!(traj.events.is_empty(), "{:?}", traj.events);
        for (k, p) in traj.points.iter().enumerate() {
            let p = p.as_ref().unwrap();
            let expect = path(&a, &b, k as f64 / n as f64);
            assert!(
                max_difference(&robot, &p.solution.joints, &expect) < 1e-8,
                "{k}"
            );
            assert_eq!(p.branch, branch_of(&robot, &a));
        }
    }

    #[test]
    fn follower_reports_a_singularity_crossing() {
        // PUMA 560 through its wrist singularity θ5 = 0 (det J ∝ sin θ5).
        let robot = robot("puma560");
        let (a, b) = (
            [0.3, -0.6, 0.5, 0.4, 0.35, 0.2],
            [0.5, -0.4, 0.3, 0.6, -0.37, 0.4],
        );
        let n = 20;
        let poses: Vec<_> = (0..=n)
            .map(|k| robot.fk_unchecked(&path(&a, &b, k as f64 / n as f64)))
            .collect();
        let traj = follow(&robot, &poses, &a, &TrajectoryOptions::default()).unwrap();
        let crossing: Vec<usize> = traj
            .events
            .iter()
            .filter_map(|e| match e {
                TrajectoryEvent::SingularityCrossed { index, .. } => Some(*index),
                _ => None,
            })
            .collect();
        // θ5(k) = 0.35 − 0.036 k vanishes at k = 9.72: between poses 9 and 10. The wrist
        // solution label (sign of the subproblem-2 root) flips there too.
        assert_eq!(crossing, vec![10], "{:?}", traj.events);
        assert!(
            traj.events
                .iter()
                .any(|e| matches!(e, TrajectoryEvent::BranchSwitch { index: 10, .. }))
        );
        assert!(traj.points.iter().all(|p| p.is_some()));
        // An unreachable pose is a Failed event, not an error.
        let mut far = poses[0];
        far[(0, 3)] = 9.0;
        let traj = follow(
            &robot,
            &[poses[0], far, poses[1]],
            &a,
            &TrajectoryOptions::default(),
        )
        .unwrap();
        assert!(matches!(
            traj.events.as_slice(),
            [TrajectoryEvent::Failed { index: 1, .. }]
        ));
        assert!(traj.points[1].is_none() && traj.points[2].is_some());
        assert!(follow(&robot, &poses, &[0.0; 2], &TrajectoryOptions::default()).is_err());
    }
}
