//! The DH-structure checks of the `[ik]` section, shared with the derive macro (which runs
//! them at compile time): see [`kinematics_schema::structure`].

pub use kinematics_schema::structure::*;
