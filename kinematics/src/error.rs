//! Typed errors of the runtime crate.

use thiserror::Error;

/// Everything that can go wrong when calling into the kinematics runtime with bad input.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum KinematicsError {
    /// The joint vector has the wrong length.
    #[error("robot `{robot}` has {expected} joints, got {got} joint values")]
    JointCount {
        /// Robot name.
        robot: String,
        /// Degrees of freedom of the robot.
        expected: usize,
        /// Length of the vector passed in.
        got: usize,
    },
    /// A joint value is NaN or infinite.
    #[error("joint {index} (`{name}`) is not finite: {value}")]
    NonFiniteJoint {
        /// Position in the joint vector.
        index: usize,
        /// Joint name.
        name: String,
        /// The offending value.
        value: f64,
    },
    /// The robot file could not be loaded (every diagnostic, one per line).
    #[error("{0}")]
    Model(String),
    /// The operation needs a square Jacobian (6 joints).
    #[error("robot `{robot}` has {dof} joints; this needs a square 6x6 Jacobian")]
    NotSquare {
        /// Robot name.
        robot: String,
        /// Degrees of freedom.
        dof: usize,
    },
    /// The operation needs an `[ik]` section (arm/wrist split) that the robot file lacks.
    #[error("robot `{robot}` has no [ik] section (arm/wrist split)")]
    NoIkStructure {
        /// Robot name.
        robot: String,
    },
}
