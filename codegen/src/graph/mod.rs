//! The expression graph: hash-consed nodes, simplified on construction.
//!
//! Every constructor first applies algebraic identities (constant folding,
//! `x + 0`, `x * 1`, `x * 0`, `-(-x)`, signs pulled outward so that they
//! become subtractions), then sorts commutative operands, then looks the node
//! up in `memo`: a structurally equal node is never stored twice, so common
//! subexpression elimination holds by construction. Children are always older
//! than their parents, so `nodes` is a topological order.

pub mod count;
pub mod diff;
pub mod eval;
pub mod substitute;
pub mod trig;

use std::collections::HashMap;

/// Index of a node in its [`Graph`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub u32);

impl Id {
    /// The index into [`Graph::nodes`].
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One operation. Constants are stored as bits so nodes can be hashed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant (`f64::to_bits`, with -0 stored as +0).
    Const(u64),
    /// An input or parameter, by index into [`Graph::symbols`].
    Symbol(u32),
    /// `a + b`, operands sorted.
    Add(Id, Id),
    /// `a - b`.
    Sub(Id, Id),
    /// `a * b`, operands sorted (a constant first).
    Mul(Id, Id),
    /// `a / b`.
    Div(Id, Id),
    /// `-a`.
    Neg(Id),
    /// `sin a`.
    Sin(Id),
    /// `cos a`.
    Cos(Id),
    /// `sgn a`: 1, -1, or 0 at 0 (Coulomb friction's direction).
    Sign(Id),
}

impl Node {
    /// The operands, oldest first.
    pub fn children(&self) -> impl Iterator<Item = Id> {
        let (a, b) = match *self {
            Node::Const(_) | Node::Symbol(_) => (None, None),
            Node::Neg(a) | Node::Sin(a) | Node::Cos(a) | Node::Sign(a) => (Some(a), None),
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => {
                (Some(a), Some(b))
            }
        };
        a.into_iter().chain(b)
    }
}

/// Where a symbol's value comes from in a generated function.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SymbolSource {
    /// Entry `index` (0-based) of the argument vector `vector` (`q`, `qd`, `qdd`).
    Input {
        /// The argument name.
        vector: &'static str,
        /// 0-based entry.
        index: usize,
    },
    /// A named model parameter (reserved for identification and symbolic models).
    Parameter,
    /// The seed of one lane of a tangent program (derive/derivatives.rs): 1
    /// in lane `lane` of a [`LANES`](crate::derive::derivatives::LANES)-wide
    /// value, 0 in the others. Only the Rust emitter gives it a value.
    Lane {
        /// 0-based lane.
        lane: usize,
    },
}

/// A named leaf of the graph.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Symbol {
    /// The name in generated code (`q1`, `qd2`).
    pub name: String,
    /// Where its value comes from.
    pub source: SymbolSource,
}

/// A hash-consed expression graph.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    memo: HashMap<Node, Id>,
    symbols: Vec<Symbol>,
    names: HashMap<Id, String>,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// All nodes, children before parents.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The node behind an id.
    pub fn node(&self, id: Id) -> Node {
        self.nodes[id.index()]
    }

    /// All symbols, in creation order.
    pub fn symbols(&self) -> &[Symbol] {
        &self.symbols
    }

    /// The name a derivation gave a node, if any.
    pub fn name_of(&self, id: Id) -> Option<&str> {
        self.names.get(&id).map(String::as_str)
    }

    /// Gives a node a readable name; the first name given wins. Leaves keep theirs.
    pub fn name(&mut self, id: Id, name: impl Into<String>) -> Id {
        if !matches!(self.node(id), Node::Const(_) | Node::Symbol(_)) {
            self.names.entry(id).or_insert_with(|| name.into());
        }
        id
    }

    /// The value of a constant node.
    pub fn constant_value(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.memo.get(&node) {
            return id;
        }
        debug_assert!(node.children().all(|c| c.index() < self.nodes.len()));
        let id = Id(self.nodes.len() as u32);
        self.nodes.push(node);
        self.memo.insert(node, id);
        id
    }

    /// A constant.
    pub fn constant(&mut self, value: f64) -> Id {
        let value = if value == 0.0 { 0.0 } else { value };
        self.intern(Node::Const(value.to_bits()))
    }

    /// A new symbol, or the existing one of that name.
    pub fn symbol(&mut self, name: &str, source: SymbolSource) -> Id {
        let index = match self.symbols.iter().position(|s| s.name == name) {
            Some(index) => index,
            None => {
                self.symbols.push(Symbol {
                    name: name.to_string(),
                    source,
                });
                self.symbols.len() - 1
            }
        };
        self.intern(Node::Symbol(index as u32))
    }

    /// `0`.
    pub fn zero(&mut self) -> Id {
        self.constant(0.0)
    }

    fn negated(&self, id: Id) -> Option<Id> {
        match self.node(id) {
            Node::Neg(inner) => Some(inner),
            _ => None,
        }
    }

    /// `a + b`.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        match (self.constant_value(a), self.constant_value(b)) {
            (Some(x), Some(y)) => return self.constant(x + y),
            (Some(0.0), _) => return b,
            (_, Some(0.0)) => return a,
            (_, Some(y)) if y < 0.0 => {
                let positive = self.constant(-y);
                return self.sub(a, positive);
            }
            (Some(x), _) if x < 0.0 => {
                let positive = self.constant(-x);
                return self.sub(b, positive);
            }
            _ => {}
        }
        match (self.negated(a), self.negated(b)) {
            (Some(x), Some(y)) => {
                let sum = self.add(x, y);
                self.neg(sum)
            }
            (Some(x), None) => self.sub(b, x),
            (None, Some(y)) => self.sub(a, y),
            (None, None) => self.intern(Node::Add(a.min(b), a.max(b))),
        }
    }

    /// `a - b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        if a == b {
            return self.zero();
        }
        match (self.constant_value(a), self.constant_value(b)) {
            (Some(x), Some(y)) => return self.constant(x - y),
            (Some(0.0), _) => return self.neg(b),
            (_, Some(0.0)) => return a,
            (_, Some(y)) if y < 0.0 => {
                let positive = self.constant(-y);
                return self.add(a, positive);
            }
            _ => {}
        }
        match (self.negated(a), self.negated(b)) {
            (Some(x), Some(y)) => self.sub(y, x),
            (Some(x), None) => {
                let sum = self.add(x, b);
                self.neg(sum)
            }
            (None, Some(y)) => self.add(a, y),
            (None, None) => self.intern(Node::Sub(a, b)),
        }
    }

    /// `a * b`.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        let (a, b) = match (self.constant_value(a), self.constant_value(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (None, Some(_)) => (b, a),
            _ => (a, b),
        };
        // From here only `a` may be constant.
        if let Some(x) = self.constant_value(a) {
            if x == 0.0 {
                return self.zero();
            }
            if x == 1.0 {
                return b;
            }
            if x < 0.0 {
                let positive = self.constant(-x);
                let product = self.mul(positive, b);
                return self.neg(product);
            }
            // Gather constants: x * (y * c) = (x y) * c.
            if let Node::Mul(inner_a, inner_b) = self.node(b) {
                if let Some(y) = self.constant_value(inner_a) {
                    let folded = self.constant(x * y);
                    return self.mul(folded, inner_b);
                }
            }
        }
        match (self.negated(a), self.negated(b)) {
            (Some(x), Some(y)) => self.mul(x, y),
            (Some(x), None) => {
                let product = self.mul(x, b);
                self.neg(product)
            }
            (None, Some(y)) => {
                let product = self.mul(a, y);
                self.neg(product)
            }
            (None, None) => {
                let constant_first = self.constant_value(a).is_some();
                let (lo, hi) = if constant_first {
                    (a, b)
                } else {
                    (a.min(b), a.max(b))
                };
                self.intern(Node::Mul(lo, hi))
            }
        }
    }

    /// `a / b`.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        match (self.constant_value(a), self.constant_value(b)) {
            (Some(x), Some(y)) if y != 0.0 => return self.constant(x / y),
            (Some(0.0), _) => return self.zero(),
            (_, Some(1.0)) => return a,
            _ => {}
        }
        if let Some(x) = self.negated(a) {
            let quotient = self.div(x, b);
            return self.neg(quotient);
        }
        self.intern(Node::Div(a, b))
    }

    /// `-a`.
    pub fn neg(&mut self, a: Id) -> Id {
        if let Some(x) = self.constant_value(a) {
            return self.constant(-x);
        }
        match self.node(a) {
            Node::Neg(inner) => inner,
            Node::Sub(x, y) => self.sub(y, x),
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// `sin a`, exact at multiples of pi/2; `sin(-x) = -sin x`.
    pub fn sin(&mut self, a: Id) -> Id {
        if let Some(x) = self.constant_value(a) {
            return self.constant(trig::sin_cos(x).0);
        }
        if let Some(inner) = self.negated(a) {
            let s = self.sin(inner);
            return self.neg(s);
        }
        self.intern(Node::Sin(a))
    }

    /// `cos a`, exact at multiples of pi/2; `cos(-x) = cos x`.
    pub fn cos(&mut self, a: Id) -> Id {
        if let Some(x) = self.constant_value(a) {
            return self.constant(trig::sin_cos(x).1);
        }
        if let Some(inner) = self.negated(a) {
            return self.cos(inner);
        }
        self.intern(Node::Cos(a))
    }

    /// `sgn a`, with sgn(0) = 0; `sgn(-x) = -sgn x`.
    pub fn sign(&mut self, a: Id) -> Id {
        if let Some(x) = self.constant_value(a) {
            let s = if x > 0.0 {
                1.0
            } else if x < 0.0 {
                -1.0
            } else {
                0.0
            };
            return self.constant(s);
        }
        if let Some(inner) = self.negated(a) {
            let s = self.sign(inner);
            return self.neg(s);
        }
        self.intern(Node::Sign(a))
    }

    /// The sum of several terms, left to right (`0` when empty).
    pub fn sum(&mut self, terms: &[Id]) -> Id {
        let zero = self.zero();
        terms.iter().fold(zero, |acc, &t| self.add(acc, t))
    }

    /// `a * b + c * d` written out, the building block of dot products.
    pub fn dot(&mut self, a: &[Id], b: &[Id]) -> Id {
        let products: Vec<Id> = a.iter().zip(b).map(|(&x, &y)| self.mul(x, y)).collect();
        self.sum(&products)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn graph_with_xy() -> (Graph, Id, Id) {
        let mut g = Graph::new();
        let x = g.symbol("x", SymbolSource::Parameter);
        let y = g.symbol("y", SymbolSource::Parameter);
        (g, x, y)
    }

    #[test]
    fn identical_subexpressions_are_stored_once() {
        let (mut g, x, y) = graph_with_xy();
        let a = g.mul(x, y);
        let b = g.mul(y, x);
        assert_eq!(a, b);
        let before = g.nodes().len();
        let s1 = g.add(a, x);
        let s2 = g.add(x, b);
        assert_eq!(s1, s2);
        assert_eq!(g.nodes().len(), before + 1);
    }

    #[test]
    fn identities_fold_away() {
        let (mut g, x, _) = graph_with_xy();
        let (zero, one) = (g.zero(), g.constant(1.0));
        assert_eq!(g.add(x, zero), x);
        assert_eq!(g.mul(one, x), x);
        assert_eq!(g.mul(x, zero), zero);
        let minus_x = g.neg(x);
        assert_eq!(g.neg(minus_x), x);
        assert_eq!(g.sub(x, x), zero);
        let two = g.constant(2.0);
        let three = g.constant(3.0);
        let six = g.constant(6.0);
        let inner = g.mul(two, x);
        let outer = g.mul(three, inner);
        assert_eq!(outer, g.mul(six, x));
    }

    #[test]
    fn negations_become_subtractions() {
        let (mut g, x, y) = graph_with_xy();
        let minus_y = g.neg(y);
        let difference = g.add(x, minus_y);
        assert_eq!(g.node(difference), Node::Sub(x, y));
        let minus_two = g.constant(-2.0);
        let scaled = g.mul(minus_two, y);
        assert!(matches!(g.node(scaled), Node::Neg(_)));
        let sum = g.add(x, scaled);
        assert!(matches!(g.node(sum), Node::Sub(a, _) if a == x));
    }

    #[test]
    fn sin_of_minus_half_pi_is_exactly_minus_one() {
        let mut g = Graph::new();
        let angle = g.constant(-std::f64::consts::FRAC_PI_2);
        let s = g.sin(angle);
        let c = g.cos(angle);
        assert_eq!(g.constant_value(s), Some(-1.0));
        assert_eq!(g.constant_value(c), Some(0.0));
    }
}
