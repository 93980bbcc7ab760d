//! Numeric evaluation of a graph, for tests and generation-time checks.

use super::{Graph, Node};

impl Graph {
    /// Evaluates every node; `symbol_values[i]` is the value of symbol `i`.
    pub fn evaluate(&self, symbol_values: &[f64]) -> Vec<f64> {
        let mut values: Vec<f64> = Vec::with_capacity(self.nodes().len());
        for node in self.nodes() {
            let v = |id: super::Id| values[id.index()];
            let value = match *node {
                Node::Const(bits) => f64::from_bits(bits),
                Node::Symbol(i) => symbol_values.get(i as usize).copied().unwrap_or(f64::NAN),
                Node::Add(a, b) => v(a) + v(b),
                Node::Sub(a, b) => v(a) - v(b),
                Node::Mul(a, b) => v(a) * v(b),
                Node::Div(a, b) => v(a) / v(b),
                Node::Neg(a) => -v(a),
                Node::Sin(a) => v(a).sin(),
                Node::Cos(a) => v(a).cos(),
                Node::Sign(a) => {
                    let x = v(a);
                    if x > 0.0 {
                        1.0
                    } else if x < 0.0 {
                        -1.0
                    } else {
                        x * 0.0
                    }
                }
            };
            values.push(value);
        }
        values
    }
}
