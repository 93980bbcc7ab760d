//! Operation counts of the part of a graph that a set of outputs needs.

use super::{Graph, Id, Node};
use std::fmt;

/// Operations needed to evaluate some outputs, each shared node counted once.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Additions, subtractions, negations and signs (a comparison each).
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Sines and cosines.
    pub trig: usize,
}

impl OpCounts {
    /// All operations together.
    pub fn total(&self) -> usize {
        self.add + self.mul + self.div + self.trig
    }
}

impl fmt::Display for OpCounts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} add, {} mul, {} div, {} trig",
            self.add, self.mul, self.div, self.trig
        )
    }
}

impl Graph {
    /// Marks every node the outputs depend on; indexed like [`Graph::nodes`].
    pub fn reachable(&self, outputs: &[Id]) -> Vec<bool> {
        let mut seen = vec![false; self.nodes().len()];
        let mut stack: Vec<Id> = outputs.to_vec();
        while let Some(id) = stack.pop() {
            if !seen[id.index()] {
                seen[id.index()] = true;
                stack.extend(self.node(id).children());
            }
        }
        seen
    }

    /// The nodes `id` depends on, itself included, children before parents.
    pub fn subtree(&self, id: Id) -> Vec<Id> {
        let seen = self.reachable(&[id]);
        (0..seen.len())
            .filter(|&i| seen[i])
            .map(|i| Id(i as u32))
            .collect()
    }

    /// Whether `id` depends on a sine or cosine.
    pub fn contains_trig(&self, id: Id) -> bool {
        self.subtree(id)
            .into_iter()
            .any(|node| matches!(self.node(node), Node::Sin(_) | Node::Cos(_)))
    }

    /// Marks every node that depends on a lane seed
    /// ([`SymbolSource::Lane`](super::SymbolSource::Lane)): the values a
    /// generated body holds on lanes; indexed like [`Graph::nodes`].
    pub fn on_lanes(&self) -> Vec<bool> {
        self.depending_on(|source| matches!(source, super::SymbolSource::Lane { .. }))
    }

    /// Marks every node that depends on a symbol `which` picks; indexed like
    /// [`Graph::nodes`]. With every input picked, the values a body over
    /// four states at a time holds on lanes (the `*_batch` functions).
    pub fn depending_on(&self, which: impl Fn(&super::SymbolSource) -> bool) -> Vec<bool> {
        let mut marked: Vec<bool> = Vec::with_capacity(self.nodes().len());
        for node in self.nodes() {
            let own = match node {
                Node::Symbol(s) => which(&self.symbols()[*s as usize].source),
                _ => node.children().any(|c| marked[c.index()]),
            };
            marked.push(own);
        }
        marked
    }

    /// Counts the operations of the nodes the outputs depend on.
    pub fn count(&self, outputs: &[Id]) -> OpCounts {
        let mut counts = OpCounts::default();
        for (node, needed) in self.nodes().iter().zip(self.reachable(outputs)) {
            if needed {
                counts.add_node(node);
            }
        }
        counts
    }

    /// The operations of the nodes the outputs depend on (all of them), and
    /// of those among them on lanes.
    pub fn count_split(&self, outputs: &[Id]) -> (OpCounts, OpCounts) {
        let on_lanes = self.on_lanes();
        let (mut all, mut lanes) = (OpCounts::default(), OpCounts::default());
        let needed = self.reachable(outputs);
        for (index, node) in self.nodes().iter().enumerate() {
            if needed[index] {
                all.add_node(node);
                if on_lanes[index] {
                    lanes.add_node(node);
                }
            }
        }
        (all, lanes)
    }
}

impl OpCounts {
    /// Counts `node`'s operation.
    fn add_node(&mut self, node: &Node) {
        match node {
            Node::Const(_) | Node::Symbol(_) => {}
            Node::Add(..) | Node::Sub(..) | Node::Neg(_) | Node::Sign(_) => self.add += 1,
            Node::Mul(..) => self.mul += 1,
            Node::Div(..) => self.div += 1,
            Node::Sin(_) | Node::Cos(_) => self.trig += 1,
        }
    }
}
