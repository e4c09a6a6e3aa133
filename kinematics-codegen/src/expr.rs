//! The expression DAG: hash-consed scalar expressions over joint variables, with algebraic
//! simplification done as nodes are built.
//!
//! Leaves are constants, raw joint variables `q[j]` (prismatic joints) and `sin`/`cos` of an
//! [`Angle`] (a linear combination of joint variables without constant part). Inner nodes are
//! `+ - * neg`. Every constructor folds constants, drops zero terms, turns multiplication by
//! `±1` into the operand or its negation, pulls negations outward and orders commutative
//! operands canonically, so structurally equal sub-expressions get the same [`NodeId`]
//! (common-subexpression elimination for free).
//!
//! Node ids are handed out in creation order and a node only refers to older nodes, so the id
//! order is a topological order.

use std::collections::HashMap;

/// Index of a node in a [`Dag`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(u32);

impl NodeId {
    /// Position of the node in creation (topological) order.
    pub fn index(self) -> usize {
        self.0 as usize
    }

    /// The id of the node at creation position `index` (ids are dense).
    pub fn from_index(index: usize) -> Self {
        NodeId(u32::try_from(index).expect("node index out of range"))
    }
}

/// Index of an [`Angle`] in a [`Dag`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct AngleId(u32);

impl AngleId {
    /// Position of the angle in creation order.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A linear combination `sum(coeff * q[joint])` whose sine and cosine are computed once.
///
/// Canonical form: terms sorted by joint, no zero coefficients, first coefficient positive
/// (an angle `-x` is expressed through `x`).
#[derive(Clone, Debug, PartialEq)]
pub struct Angle {
    /// `(joint index, coefficient)`, sorted by joint index.
    pub terms: Vec<(usize, f64)>,
}

impl Angle {
    /// Whether the angle is a single joint variable with coefficient 1.
    pub fn single_joint(&self) -> Option<usize> {
        match self.terms.as_slice() {
            [(joint, coeff)] if *coeff == 1.0 => Some(*joint),
            _ => None,
        }
    }

    /// Value of the angle for the joint vector `q`.
    pub fn eval(&self, q: &[f64]) -> f64 {
        self.terms
            .iter()
            .map(|&(j, c)| if c == 1.0 { q[j] } else { c * q[j] })
            .reduce(|acc, x| acc + x)
            .unwrap_or(0.0)
    }

    fn key(&self) -> Vec<(usize, u64)> {
        self.terms.iter().map(|&(j, c)| (j, c.to_bits())).collect()
    }
}

/// One node of the DAG.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A finite constant, stored as its bit pattern (never `-0.0`).
    Const(u64),
    /// The joint variable `q[j]`.
    Var(usize),
    /// `sin` of an angle.
    Sin(AngleId),
    /// `cos` of an angle.
    Cos(AngleId),
    /// `a + b`.
    Add(NodeId, NodeId),
    /// `a - b`.
    Sub(NodeId, NodeId),
    /// `a * b`.
    Mul(NodeId, NodeId),
    /// `-a`.
    Neg(NodeId),
}

/// A hash-consed expression DAG.
#[derive(Clone, Debug, Default)]
pub struct Dag {
    nodes: Vec<Node>,
    lookup: HashMap<Node, NodeId>,
    angles: Vec<Angle>,
    angle_lookup: HashMap<Vec<(usize, u64)>, AngleId>,
}

impl Dag {
    /// An empty DAG.
    pub fn new() -> Self {
        Self::default()
    }

    /// The node behind `id`.
    pub fn node(&self, id: NodeId) -> Node {
        self.nodes[id.index()]
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the DAG has no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The angle behind `id`.
    pub fn angle(&self, id: AngleId) -> &Angle {
        &self.angles[id.index()]
    }

    /// All angles, in creation order.
    pub fn angles(&self) -> &[Angle] {
        &self.angles
    }

    fn intern(&mut self, node: Node) -> NodeId {
        if let Some(&id) = self.lookup.get(&node) {
            return id;
        }
        let id = NodeId(u32::try_from(self.nodes.len()).expect("expression DAG too large"));
        self.nodes.push(node);
        self.lookup.insert(node, id);
        id
    }

    /// The constant `value` (must be finite; `-0.0` is stored as `0.0`).
    pub fn constant(&mut self, value: f64) -> NodeId {
        assert!(value.is_finite(), "non-finite constant {value} in DH model");
        let value = if value == 0.0 { 0.0 } else { value };
        self.intern(Node::Const(value.to_bits()))
    }

    /// The constant 0.
    pub fn zero(&mut self) -> NodeId {
        self.constant(0.0)
    }

    /// The constant 1.
    pub fn one(&mut self) -> NodeId {
        self.constant(1.0)
    }

    /// The joint variable `q[joint]`.
    pub fn var(&mut self, joint: usize) -> NodeId {
        self.intern(Node::Var(joint))
    }

    /// Registers (or finds) the angle with the given canonical terms.
    pub fn intern_angle(&mut self, angle: Angle) -> AngleId {
        let key = angle.key();
        if let Some(&id) = self.angle_lookup.get(&key) {
            return id;
        }
        let id = AngleId(u32::try_from(self.angles.len()).expect("too many angles"));
        self.angles.push(angle);
        self.angle_lookup.insert(key, id);
        id
    }

    /// `sin` of a registered angle.
    pub fn sin(&mut self, angle: AngleId) -> NodeId {
        self.intern(Node::Sin(angle))
    }

    /// `cos` of a registered angle.
    pub fn cos(&mut self, angle: AngleId) -> NodeId {
        self.intern(Node::Cos(angle))
    }

    /// The value of `id` if it is a constant.
    pub fn as_const(&self, id: NodeId) -> Option<f64> {
        match self.node(id) {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// Whether `id` is the constant 0 (a structural zero).
    pub fn is_zero(&self, id: NodeId) -> bool {
        self.as_const(id) == Some(0.0)
    }

    /// `-a`.
    pub fn neg(&mut self, a: NodeId) -> NodeId {
        match self.node(a) {
            Node::Const(bits) => self.constant(-f64::from_bits(bits)),
            Node::Neg(inner) => inner,
            Node::Sub(x, y) => self.sub(y, x),
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// `a + b`.
    pub fn add(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if self.is_zero(a) {
            return b;
        }
        if self.is_zero(b) {
            return a;
        }
        if a == b {
            // x + x == 2 x exactly.
            let two = self.constant(2.0);
            return self.mul(two, a);
        }
        match (self.node(a), self.node(b)) {
            (Node::Const(x), Node::Const(y)) => {
                return self.constant(f64::from_bits(x) + f64::from_bits(y));
            }
            (_, Node::Neg(y)) => return self.sub(a, y),
            (Node::Neg(x), _) => return self.sub(b, x),
            (_, Node::Const(y)) if f64::from_bits(y) < 0.0 => {
                let c = self.constant(-f64::from_bits(y));
                return self.sub(a, c);
            }
            (Node::Const(x), _) if f64::from_bits(x) < 0.0 => {
                let c = self.constant(-f64::from_bits(x));
                return self.sub(b, c);
            }
            _ => {}
        }
        let (a, b) = self.commutative_order(a, b);
        self.intern(Node::Add(a, b))
    }

    /// `a - b`.
    pub fn sub(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if self.is_zero(b) {
            return a;
        }
        if self.is_zero(a) {
            return self.neg(b);
        }
        if a == b {
            return self.zero();
        }
        match (self.node(a), self.node(b)) {
            (Node::Const(x), Node::Const(y)) => {
                return self.constant(f64::from_bits(x) - f64::from_bits(y));
            }
            (_, Node::Neg(y)) => return self.add(a, y),
            (Node::Neg(x), _) => {
                let sum = self.add(x, b);
                return self.neg(sum);
            }
            (_, Node::Const(y)) if f64::from_bits(y) < 0.0 => {
                let c = self.constant(-f64::from_bits(y));
                return self.add(a, c);
            }
            _ => {}
        }
        self.intern(Node::Sub(a, b))
    }

    /// `a * b`.
    pub fn mul(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if self.is_zero(a) || self.is_zero(b) {
            return self.zero();
        }
        match (self.node(a), self.node(b)) {
            (Node::Const(x), Node::Const(y)) => {
                return self.constant(f64::from_bits(x) * f64::from_bits(y));
            }
            (Node::Const(x), _) if f64::from_bits(x) == 1.0 => return b,
            (_, Node::Const(y)) if f64::from_bits(y) == 1.0 => return a,
            (Node::Const(x), _) if f64::from_bits(x) < 0.0 => {
                let c = self.constant(-f64::from_bits(x));
                let m = self.mul(c, b);
                return self.neg(m);
            }
            (_, Node::Const(y)) if f64::from_bits(y) < 0.0 => {
                let c = self.constant(-f64::from_bits(y));
                let m = self.mul(a, c);
                return self.neg(m);
            }
            (Node::Neg(x), _) => {
                let m = self.mul(x, b);
                return self.neg(m);
            }
            (_, Node::Neg(y)) => {
                let m = self.mul(a, y);
                return self.neg(m);
            }
            _ => {}
        }
        let (a, b) = self.commutative_order(a, b);
        self.intern(Node::Mul(a, b))
    }

    /// `sum(items)`, left to right (an empty sum is 0).
    pub fn sum(&mut self, items: impl IntoIterator<Item = NodeId>) -> NodeId {
        let mut acc = self.zero();
        for item in items {
            acc = self.add(acc, item);
        }
        acc
    }

    /// `a - b` with common summands cancelled: both sides are flattened through `+ - neg`,
    /// terms of `b` that also occur in `a` (same sign) are removed, and the rest is summed in
    /// order. `p_H - p_i` in the Jacobian becomes the sum of the steps from frame `i` to `H`,
    /// which is cheaper and more accurate than the difference of two long sums.
    pub fn difference(&mut self, a: NodeId, b: NodeId) -> NodeId {
        let mut terms = Vec::new();
        self.flatten_sum(a, true, &mut terms);
        let mut rest = Vec::new();
        self.flatten_sum(b, false, &mut rest);
        let mut cancelled = false;
        for (id, positive) in rest {
            match terms.iter().position(|&(t, p)| t == id && p != positive) {
                Some(k) => {
                    terms.remove(k);
                    cancelled = true;
                }
                None => terms.push((id, positive)),
            }
        }
        if !cancelled {
            return self.sub(a, b);
        }
        let mut acc = self.zero();
        for (id, positive) in terms {
            acc = if positive {
                self.add(acc, id)
            } else {
                self.sub(acc, id)
            };
        }
        acc
    }

    fn flatten_sum(&self, id: NodeId, positive: bool, out: &mut Vec<(NodeId, bool)>) {
        match self.node(id) {
            Node::Add(x, y) => {
                self.flatten_sum(x, positive, out);
                self.flatten_sum(y, positive, out);
            }
            Node::Sub(x, y) => {
                self.flatten_sum(x, positive, out);
                self.flatten_sum(y, !positive, out);
            }
            Node::Neg(x) => self.flatten_sum(x, !positive, out),
            Node::Const(0) => {}
            _ => out.push((id, positive)),
        }
    }

    /// Constants first, then by id: a canonical order for commutative operands.
    fn commutative_order(&self, a: NodeId, b: NodeId) -> (NodeId, NodeId) {
        let key = |id: NodeId| (self.as_const(id).is_none(), id);
        if key(a) <= key(b) { (a, b) } else { (b, a) }
    }

    /// Evaluates every node for the joint vector `q`; index the result with [`NodeId::index`].
    ///
    /// This is the generator's self-check: the emitted Rust computes exactly these operations.
    pub fn eval_all(&self, q: &[f64]) -> Vec<f64> {
        let sin_cos: Vec<(f64, f64)> = self.angles.iter().map(|a| a.eval(q).sin_cos()).collect();
        let mut values: Vec<f64> = Vec::with_capacity(self.nodes.len());
        for node in &self.nodes {
            let v = match *node {
                Node::Const(bits) => f64::from_bits(bits),
                Node::Var(j) => q[j],
                Node::Sin(a) => sin_cos[a.index()].0,
                Node::Cos(a) => sin_cos[a.index()].1,
                Node::Add(a, b) => values[a.index()] + values[b.index()],
                Node::Sub(a, b) => values[a.index()] - values[b.index()],
                Node::Mul(a, b) => values[a.index()] * values[b.index()],
                Node::Neg(a) => -values[a.index()],
            };
            values.push(v);
        }
        values
    }

    /// Children of a node (empty for leaves).
    pub fn children(&self, id: NodeId) -> impl Iterator<Item = NodeId> {
        let (a, b) = match self.node(id) {
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) => (Some(a), Some(b)),
            Node::Neg(a) => (Some(a), None),
            Node::Const(_) | Node::Var(_) | Node::Sin(_) | Node::Cos(_) => (None, None),
        };
        a.into_iter().chain(b)
    }

    /// Marks every node reachable from `roots` (indexed by [`NodeId::index`]).
    pub fn reachable(&self, roots: &[NodeId]) -> Vec<bool> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack: Vec<NodeId> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut seen[id.index()], true) {
                continue;
            }
            stack.extend(self.children(id));
        }
        seen
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folds_identities() {
        let mut d = Dag::new();
        let x = d.var(0);
        let zero = d.zero();
        let one = d.one();
        let m1 = d.constant(-1.0);
        assert_eq!(d.add(x, zero), x);
        assert_eq!(d.add(zero, x), x);
        assert_eq!(d.mul(one, x), x);
        assert_eq!(d.mul(x, zero), zero);
        let nx = d.neg(x);
        assert_eq!(d.mul(m1, x), nx);
        assert_eq!(d.neg(nx), x);
        assert_eq!(d.sub(x, x), zero);
        assert_eq!(d.add(x, nx), zero);
        let two = d.constant(2.0);
        assert_eq!(d.add(x, x), d.mul(two, x));
        let neg_zero = d.constant(-0.0);
        assert_eq!(neg_zero, zero);
    }

    #[test]
    fn hash_conses_commutative_operands() {
        let mut d = Dag::new();
        let x = d.var(0);
        let y = d.var(1);
        assert_eq!(d.add(x, y), d.add(y, x));
        assert_eq!(d.mul(x, y), d.mul(y, x));
        let nx = d.neg(x);
        let ny = d.neg(y);
        assert_eq!(d.mul(nx, ny), d.mul(x, y));
        let before = d.len();
        let _ = d.mul(y, x);
        assert_eq!(d.len(), before);
    }

    #[test]
    fn difference_cancels_common_summands() {
        let mut d = Dag::new();
        let (x, y, z, w) = (d.var(0), d.var(1), d.var(2), d.var(3));
        let xy = d.add(x, y);
        let base = d.sub(xy, z); // x + y - z
        let step = d.mul(w, y);
        let long = d.add(base, step); // x + y - z + w y
        let diff = d.difference(long, base);
        assert_eq!(diff, step);
        let nz = d.neg(z);
        let partial = d.difference(long, nz); // long + z: the -z of `long` cancels
        let values = d.eval_all(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(values[partial.index()], 1.0 + 2.0 - 3.0 + 8.0 + 3.0);
        let cancel_x = d.difference(long, x);
        let values = d.eval_all(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(values[cancel_x.index()], 2.0 - 3.0 + 8.0);
    }

    #[test]
    fn negative_constants_become_subtractions() {
        let mut d = Dag::new();
        let x = d.var(0);
        let c = d.constant(-2.5);
        let s = d.add(x, c);
        let two_five = d.constant(2.5);
        assert_eq!(d.node(s), Node::Sub(x, two_five));
        let m = d.mul(c, x);
        assert!(matches!(d.node(m), Node::Neg(_)));
        let values = d.eval_all(&[4.0]);
        assert_eq!(values[s.index()], 1.5);
        assert_eq!(values[m.index()], -10.0);
    }
}
