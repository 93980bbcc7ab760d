//! Forward-mode differentiation on the graph: the derivative of every node
//! with respect to one symbol, or along a direction (a tangent per symbol),
//! as new nodes of the same graph.
//!
//! ```text
//!   d const = 0          d x = x's tangent (1 for the symbol differentiated by), else 0
//!   d(-a) = -da          d(a +- b) = da +- db
//!   d(a b) = da b + a db d(a / b) = (da - (a / b) db) / b
//!   d sin a = cos a da   d cos a = -sin a da     d sgn a = 0 (away from 0)
//! ```
//!
//! Zero derivatives fold away as they are made (a node that does not depend
//! on the symbol costs nothing), and the new nodes are hash-consed with the
//! old ones: `cos q1` of d(sin q1) is the node the function already has.

use super::{Graph, Id, Node};
use std::collections::HashMap;

/// d output / d `symbol` for each of `outputs`.
pub fn derivatives(g: &mut Graph, outputs: &[Id], symbol: Id) -> Vec<Id> {
    let one = g.constant(1.0);
    directional(g, outputs, &[(symbol, one)])
}

/// The directional derivative of each of `outputs` along `seeds`: the sum
/// over `(symbol, tangent)` of d output / d symbol times tangent (nodes
/// that may be symbols themselves: J-dot = sum_j dJ/dq_j qd_j seeds each
/// q_j with qd_j).
pub fn directional(g: &mut Graph, outputs: &[Id], seeds: &[(Id, Id)]) -> Vec<Id> {
    let mut memo: HashMap<Id, Id> = HashMap::new();
    let seeds: HashMap<Id, Id> = seeds.iter().copied().collect();
    outputs
        .iter()
        .map(|&id| derivative(g, id, &seeds, &mut memo))
        .collect()
}

/// d `id` / d `symbol`, children first (nodes are in topological order, so
/// the recursion is a walk over the older nodes `id` reaches).
fn derivative(g: &mut Graph, id: Id, seeds: &HashMap<Id, Id>, memo: &mut HashMap<Id, Id>) -> Id {
    if let Some(&d) = memo.get(&id) {
        return d;
    }
    // Children first, iteratively: deep graphs would overflow the stack.
    let mut stack = vec![id];
    while let Some(&top) = stack.last() {
        if memo.contains_key(&top) {
            stack.pop();
            continue;
        }
        let pending: Vec<Id> = g
            .node(top)
            .children()
            .filter(|c| !memo.contains_key(c))
            .collect();
        if !pending.is_empty() {
            stack.extend(pending);
            continue;
        }
        stack.pop();
        let d = local(g, top, seeds, memo);
        memo.insert(top, d);
    }
    memo[&id]
}

/// The derivative of node `id` from its children's, already in `memo`.
fn local(g: &mut Graph, id: Id, seeds: &HashMap<Id, Id>, memo: &HashMap<Id, Id>) -> Id {
    let d = |child: Id| memo[&child];
    match g.node(id) {
        Node::Const(_) => g.zero(),
        Node::Symbol(_) => match seeds.get(&id) {
            Some(&tangent) => tangent,
            None => g.zero(),
        },
        Node::Neg(a) => {
            let da = d(a);
            g.neg(da)
        }
        Node::Add(a, b) => {
            let (da, db) = (d(a), d(b));
            g.add(da, db)
        }
        Node::Sub(a, b) => {
            let (da, db) = (d(a), d(b));
            g.sub(da, db)
        }
        Node::Mul(a, b) => {
            let (da, db) = (d(a), d(b));
            let left = g.mul(da, b);
            let right = g.mul(a, db);
            g.add(left, right)
        }
        Node::Div(a, b) => {
            let (da, db) = (d(a), d(b));
            let quotient_db = g.mul(id, db);
            let numerator = g.sub(da, quotient_db);
            g.div(numerator, b)
        }
        Node::Sin(a) => {
            let da = d(a);
            let cos = g.cos(a);
            g.mul(cos, da)
        }
        Node::Cos(a) => {
            let da = d(a);
            let sin = g.sin(a);
            let minus_sin = g.neg(sin);
            g.mul(minus_sin, da)
        }
        Node::Sign(_) => g.zero(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::SymbolSource;

    #[test]
    fn products_quotients_and_trig_differentiate_as_calculus_says() {
        let mut g = Graph::new();
        let x = g.symbol(
            "x",
            SymbolSource::Input {
                vector: "q",
                index: 0,
            },
        );
        let y = g.symbol(
            "y",
            SymbolSource::Input {
                vector: "q",
                index: 1,
            },
        );
        // f = sin(x) y / x + cos(x y)
        let s = g.sin(x);
        let sy = g.mul(s, y);
        let q = g.div(sy, x);
        let xy = g.mul(x, y);
        let c = g.cos(xy);
        let f = g.add(q, c);
        let df = derivatives(&mut g, &[f], x)[0];
        let (xv, yv) = (0.7, -1.3);
        let values = g.evaluate(&[xv, yv]);
        let want = yv * (xv * xv.cos() - xv.sin()) / (xv * xv) - yv * (xv * yv).sin();
        assert!(
            (values[df.index()] - want).abs() < 1e-14,
            "{} vs {want}",
            values[df.index()]
        );
        // Nothing depends on a symbol that is not there: the derivative is 0.
        let z = g.symbol(
            "z",
            SymbolSource::Input {
                vector: "q",
                index: 2,
            },
        );
        let dz = derivatives(&mut g, &[f], z)[0];
        assert_eq!(g.constant_value(dz), Some(0.0));
    }
}
