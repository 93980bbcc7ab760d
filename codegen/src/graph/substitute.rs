//! Substitution: the graph of `outputs` with some nodes replaced by others,
//! as new nodes of the same graph.
//!
//! Each node that reaches a replaced one is rebuilt through the graph's
//! constructors, so the result is simplified and hash-consed like any other
//! expression; a node that reaches none is kept as it is. The derivatives of
//! forward dynamics are those of inverse dynamics with the qdd symbols
//! replaced by forward dynamics' nodes.

use super::{Graph, Id, Node};
use std::collections::HashMap;

impl Graph {
    /// `outputs` with each key of `replace` replaced by its value.
    pub fn substitute(&mut self, outputs: &[Id], replace: &HashMap<Id, Id>) -> Vec<Id> {
        let reachable = self.reachable(outputs);
        let mut image: HashMap<Id, Id> = replace.clone();
        // Ids are a topological order: children are rebuilt before parents.
        for index in (0..reachable.len()).filter(|&i| reachable[i]) {
            let id = Id(index as u32);
            if image.contains_key(&id) {
                continue;
            }
            let node = self.node(id);
            let rebuilt = {
                let map = |child: Id| image.get(&child).copied().unwrap_or(child);
                if node.children().all(|child| map(child) == child) {
                    continue;
                }
                match node {
                    Node::Const(_) | Node::Symbol(_) => continue,
                    Node::Add(a, b) => self.add(map(a), map(b)),
                    Node::Sub(a, b) => self.sub(map(a), map(b)),
                    Node::Mul(a, b) => self.mul(map(a), map(b)),
                    Node::Div(a, b) => self.div(map(a), map(b)),
                    Node::Neg(a) => self.neg(map(a)),
                    Node::Sin(a) => self.sin(map(a)),
                    Node::Cos(a) => self.cos(map(a)),
                    Node::Sign(a) => self.sign(map(a)),
                }
            };
            image.insert(id, rebuilt);
        }
        outputs
            .iter()
            .map(|id| image.get(id).copied().unwrap_or(*id))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::SymbolSource;

    #[test]
    fn a_substituted_symbol_takes_the_value_of_its_replacement() {
        let mut g = Graph::new();
        let x = g.symbol("x", SymbolSource::Parameter);
        let y = g.symbol("y", SymbolSource::Parameter);
        // f = 3 x sin(y) - x / y, with x := 2 y.
        let s = g.sin(y);
        let three = g.constant(3.0);
        let t = g.mul(three, x);
        let t = g.mul(t, s);
        let d = g.div(x, y);
        let f = g.sub(t, d);
        let two = g.constant(2.0);
        let two_y = g.mul(two, y);
        let sine = g.sin(y);
        let replaced = g.substitute(&[f, sine], &HashMap::from([(x, two_y)]));
        assert_eq!(replaced[1], sine, "what does not reach x is kept");
        let yv: f64 = 0.8;
        let values = g.evaluate(&[0.0, yv]);
        let want = 6.0 * yv * yv.sin() - 2.0;
        assert!((values[replaced[0].index()] - want).abs() < 1e-14);
    }
}
