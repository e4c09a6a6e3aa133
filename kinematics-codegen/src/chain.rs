//! Symbolic frames and kinematic chains: DH rows as sequences of elementary motions,
//! multiplied out in the DAG.
//!
//! A DH row is four elementary motions (modified: `RotX(alpha) TransX(a) RotZ(theta)
//! TransZ(d)`; standard: `RotZ(theta) TransZ(d) TransX(a) RotX(alpha)`). Post-multiplying the
//! current frame `F` by `RotX`/`RotZ` rotates about `F`'s x/z axis through `F`'s origin, and
//! `TransX`/`TransZ` slides along it; that is all the Jacobian needs to know, for either
//! convention, so every motion whose value holds a joint variable is recorded together with
//! the frame it acts in.

use kinematics_schema::model::{Affine, Convention, DhRow, FixedTransform};

use crate::expr::{Dag, NodeId};
use crate::trig;

/// A symbolic rigid transform `[R | p]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Frame {
    /// Rotation, row-major: `r[i][j]`.
    pub r: [[NodeId; 3]; 3],
    /// Translation.
    pub p: [NodeId; 3],
}

impl Frame {
    /// The identity transform.
    pub fn identity(dag: &mut Dag) -> Self {
        let (zero, one) = (dag.zero(), dag.one());
        Frame {
            r: [[one, zero, zero], [zero, one, zero], [zero, zero, one]],
            p: [zero; 3],
        }
    }

    /// A constant transform; rotation entries within rounding of 0/±1 are snapped to them.
    pub fn fixed(dag: &mut Dag, t: &FixedTransform) -> Self {
        let mut r = [[dag.zero(); 3]; 3];
        for (i, row) in t.rotation.iter().enumerate() {
            for (j, &x) in row.iter().enumerate() {
                r[i][j] = dag.constant(trig::snap_unit(x));
            }
        }
        let p = t.translation.map(|x| dag.constant(x));
        Frame { r, p }
    }

    /// Column `j` of the rotation (the frame's x, y or z axis in the outer frame).
    pub fn axis(&self, j: usize) -> [NodeId; 3] {
        [self.r[0][j], self.r[1][j], self.r[2][j]]
    }

    /// `self · other`.
    pub fn compose(&self, dag: &mut Dag, other: &Frame) -> Frame {
        let mut r = self.r;
        for (i, row) in r.iter_mut().enumerate() {
            for (j, entry) in row.iter_mut().enumerate() {
                let terms: Vec<NodeId> = (0..3)
                    .map(|k| dag.mul(self.r[i][k], other.r[k][j]))
                    .collect();
                *entry = dag.sum(terms);
            }
        }
        let mut p = self.p;
        for (i, entry) in p.iter_mut().enumerate() {
            let terms: Vec<NodeId> = (0..3).map(|k| dag.mul(self.r[i][k], other.p[k])).collect();
            let rotated = dag.sum(terms);
            *entry = dag.add(rotated, self.p[i]);
        }
        Frame { r, p }
    }

    /// `self · motion(value)`.
    pub fn then(&self, dag: &mut Dag, motion: Motion, value: &Affine) -> Frame {
        let mut out = *self;
        match motion {
            Motion::RotX | Motion::RotZ => {
                let (s, c) = trig::angle_sin_cos(dag, value);
                // RotX mixes columns (1, 2); RotZ mixes columns (0, 1).
                let (u, v) = if motion == Motion::RotX {
                    (1, 2)
                } else {
                    (0, 1)
                };
                for i in 0..3 {
                    let (ru, rv) = (self.r[i][u], self.r[i][v]);
                    let cu = dag.mul(c, ru);
                    let sv = dag.mul(s, rv);
                    out.r[i][u] = dag.add(cu, sv);
                    let cv = dag.mul(c, rv);
                    let su = dag.mul(s, ru);
                    out.r[i][v] = dag.sub(cv, su);
                }
            }
            Motion::TransX | Motion::TransZ => {
                let len = trig::length(dag, value);
                let axis = self.axis(motion.axis());
                for (i, a) in axis.into_iter().enumerate() {
                    let step = dag.mul(a, len);
                    out.p[i] = dag.add(self.p[i], step);
                }
            }
        }
        out
    }

    /// The 12 entries of `[R | p]`, row-major (the `fk_array` layout).
    pub fn to_array(&self) -> [NodeId; 12] {
        let mut out = [self.p[0]; 12];
        for i in 0..3 {
            out[4 * i..4 * i + 3].copy_from_slice(&self.r[i]);
            out[4 * i + 3] = self.p[i];
        }
        out
    }
}

/// An elementary motion of a DH row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Rotation about the current x axis.
    RotX,
    /// Rotation about the current z axis.
    RotZ,
    /// Translation along the current x axis.
    TransX,
    /// Translation along the current z axis.
    TransZ,
}

impl Motion {
    /// Index of the axis (0 = x, 2 = z) the motion acts along.
    pub fn axis(self) -> usize {
        match self {
            Motion::RotX | Motion::TransX => 0,
            Motion::RotZ | Motion::TransZ => 2,
        }
    }

    /// Whether the motion is a rotation.
    pub fn is_rotation(self) -> bool {
        matches!(self, Motion::RotX | Motion::RotZ)
    }
}

/// The elementary motions of a DH row, in order.
pub fn row_motions(convention: Convention, row: &DhRow) -> [(Motion, &Affine); 4] {
    match convention {
        Convention::Modified => [
            (Motion::RotX, &row.alpha),
            (Motion::TransX, &row.a),
            (Motion::RotZ, &row.theta),
            (Motion::TransZ, &row.d),
        ],
        Convention::Standard => [
            (Motion::RotZ, &row.theta),
            (Motion::TransZ, &row.d),
            (Motion::TransX, &row.a),
            (Motion::RotX, &row.alpha),
        ],
    }
}

/// A motion driven by joint variables, with the frame it acts in (the frame before it).
#[derive(Clone, Debug)]
pub struct JointMotion {
    /// What the motion is.
    pub motion: Motion,
    /// The motion's DH value (its joint terms give the Jacobian coefficients).
    pub value: Affine,
    /// The frame (in the chain's outer frame) the motion is applied in.
    pub frame: Frame,
}

/// A chain being multiplied out, remembering every joint-driven motion.
#[derive(Clone, Debug)]
pub struct Chain {
    /// The current end frame.
    pub end: Frame,
    /// Joint-driven motions so far, in chain order.
    pub joint_motions: Vec<JointMotion>,
}

impl Chain {
    /// A chain starting at `start`.
    pub fn new(start: Frame) -> Self {
        Chain {
            end: start,
            joint_motions: Vec::new(),
        }
    }

    /// Appends one elementary motion.
    pub fn push(&mut self, dag: &mut Dag, motion: Motion, value: &Affine) {
        if !value.terms.is_empty() {
            self.joint_motions.push(JointMotion {
                motion,
                value: value.clone(),
                frame: self.end,
            });
        }
        self.end = self.end.then(dag, motion, value);
    }

    /// Records a joint motion acting in the current end frame without applying it: the
    /// Jacobian gets its column, the frames stay as if the joint were at zero. Only sound
    /// where the motion moves everything after it rigidly and the result is invariant under
    /// that motion (the determinant, see `compile::determinant_chain`).
    pub fn record(&mut self, motion: Motion, value: &Affine) {
        self.joint_motions.push(JointMotion {
            motion,
            value: value.clone(),
            frame: self.end,
        });
    }

    /// Appends a fixed transform.
    pub fn push_fixed(&mut self, dag: &mut Dag, t: &FixedTransform) {
        let fixed = Frame::fixed(dag, t);
        self.end = self.end.compose(dag, &fixed);
    }
}
