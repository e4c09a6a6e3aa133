//! The geometric Jacobian, the paper's Eq. 14 generalised to any joint-driven motion.
//!
//! For a motion applied in frame `F` (origin `o`, axis `u` = F's x or z axis, both in the base
//! frame) with coefficient `k` of joint `j` in its value:
//!
//! * rotation (`theta`, `alpha` columns): `k · (u × (p_H − o); u)`,
//! * translation (`a`, `d` columns): `k · (u; 0)`,
//!
//! where `p_H` is the origin of the last frame (tool included); `p_H − o` is built with
//! [`Dag::difference`](crate::expr::Dag::difference), so it is the sum of the steps from `o`
//! to `H` rather than a difference of two long sums. In modified DH this is
//! `Z_i` for `theta_i`/`d_i` and `X_{i-1}` for `alpha_{i-1}`/`a_{i-1}`; in standard DH `Z_{i-1}`
//! for `theta_i`/`d_i` and the x axis of frame `i` for `a_i`/`alpha_i`. A joint driving several
//! motions (Table A.1's repeated θ5, θ6) gets the sum of their columns (the paper's 6×8 → 6×6).

use crate::chain::JointMotion;
use crate::expr::{Dag, NodeId};

/// `a × b`.
pub fn cross(dag: &mut Dag, a: [NodeId; 3], b: [NodeId; 3]) -> [NodeId; 3] {
    let component = |dag: &mut Dag, i: usize, j: usize| {
        let x = dag.mul(a[i], b[j]);
        let y = dag.mul(a[j], b[i]);
        dag.sub(x, y)
    };
    [
        component(dag, 1, 2),
        component(dag, 2, 0),
        component(dag, 0, 1),
    ]
}

/// The 6×`dof` Jacobian, column-major (`out[col * 6 + row]`), rows `(vx, vy, vz, wx, wy, wz)`.
pub fn jacobian(
    dag: &mut Dag,
    dof: usize,
    motions: &[JointMotion],
    p_h: [NodeId; 3],
) -> Vec<NodeId> {
    let zero = dag.zero();
    let mut columns: Vec<Vec<[NodeId; 6]>> = vec![Vec::new(); dof];
    for m in motions {
        let axis = m.frame.axis(m.motion.axis());
        let unit = if m.motion.is_rotation() {
            let arm = [0, 1, 2].map(|i| dag.difference(p_h[i], m.frame.p[i]));
            let v = cross(dag, axis, arm);
            [v[0], v[1], v[2], axis[0], axis[1], axis[2]]
        } else {
            [axis[0], axis[1], axis[2], zero, zero, zero]
        };
        for term in &m.value.terms {
            let k = dag.constant(term.coeff);
            columns[term.joint].push(unit.map(|x| dag.mul(k, x)));
        }
    }
    let mut out = Vec::with_capacity(6 * dof);
    for contributions in columns {
        for row in 0..6 {
            let entries: Vec<NodeId> = contributions.iter().map(|c| c[row]).collect();
            out.push(dag.sum(entries));
        }
    }
    out
}
