//! The order a function's instructions are emitted in. Cranelift emits
//! them as given and does not reorder a block, so the order decides both
//! how long values stay live (spills) and how much independent work the
//! CPU sees at once (latency).
//!
//! ```text
//! unit      a node computed as an instruction of its own: not a leaf (loaded
//!           at each use) nor a product computed inside its one user
//! height    its latency plus the tallest of its users': the path to the end
//! ready     every unit it reads through is scheduled
//! live      registers held by scheduled units some unscheduled unit still
//!           reads (`registers`: a value kept in memory holds none)
//! pick      live < LIVE_LIMIT: the ready unit of greatest height (start the
//!           long chains early, so they overlap);
//!           else the one that frees the most live values (no spills)
//! ```
//!
//! A list scheduler with a register-pressure switch, the textbook one
//! (e.g. Muchnick, "Advanced Compiler Design and Implementation", 17.1).
//! On the Panda it took inverse dynamics from 1.38x the generated code's
//! time to 1.19x, dynamics from 1.72x to 1.20x (BENCHMARKS.md). Pure
//! height order, without the switch, made them 1.46x and 3.6x: every chain
//! started at once, and spilled.

use projdyn_codegen::graph::{Graph, Id, Node};

/// Live values past which the scheduler picks to free them: the 16 vector
/// registers of x86-64, less a few for the operands in flight. 10 to 16
/// were tried; 12 was best on the Panda's ID, dynamics and M.
pub const LIVE_LIMIT: usize = 12;

/// Latency of a unit, in the units of a multiply or add (4 cycles).
fn latency(node: Node) -> u64 {
    match node {
        Node::Div(..) => 14,
        _ => 4,
    }
}

/// `units` (in graph order: children first) reordered for emission; every
/// unit still comes after the units it reads, through the nodes that are
/// neither units nor leaves (`is_leaf`).
pub fn schedule(
    graph: &Graph,
    units: &[Id],
    is_leaf: impl Fn(Id) -> bool,
    registers: impl Fn(Id) -> usize,
) -> Vec<Id> {
    let mut position = vec![usize::MAX; graph.nodes().len()];
    for (k, unit) in units.iter().enumerate() {
        position[unit.index()] = k;
    }
    // What each unit reads, as positions.
    let reads: Vec<Vec<usize>> = units
        .iter()
        .map(|&unit| {
            let mut out = Vec::new();
            let mut stack: Vec<Id> = graph.node(unit).children().collect();
            while let Some(child) = stack.pop() {
                if position[child.index()] != usize::MAX {
                    out.push(position[child.index()]);
                } else if !is_leaf(child) {
                    stack.extend(graph.node(child).children());
                }
            }
            out.sort_unstable();
            out.dedup();
            out
        })
        .collect();
    let mut readers: Vec<Vec<usize>> = vec![Vec::new(); units.len()];
    for (k, read) in reads.iter().enumerate() {
        for &r in read {
            readers[r].push(k);
        }
    }
    let mut height = vec![0u64; units.len()];
    for k in (0..units.len()).rev() {
        let tallest = readers[k].iter().map(|&r| height[r]).max().unwrap_or(0);
        height[k] = tallest + latency(graph.node(units[k]));
    }
    let mut waiting: Vec<usize> = reads.iter().map(Vec::len).collect();
    let mut unread: Vec<usize> = readers.iter().map(Vec::len).collect();
    let mut ready: Vec<usize> = (0..units.len()).filter(|&k| waiting[k] == 0).collect();
    let mut live = 0usize;
    let mut order = Vec::with_capacity(units.len());
    while !ready.is_empty() {
        let frees = |k: usize| reads[k].iter().filter(|&&r| unread[r] == 1).count();
        // Ties go to the earliest in graph order, so the order is deterministic.
        let pick = if live < LIVE_LIMIT {
            (0..ready.len()).max_by_key(|&i| (height[ready[i]], std::cmp::Reverse(ready[i])))
        } else {
            (0..ready.len()).max_by_key(|&i| (frees(ready[i]), std::cmp::Reverse(ready[i])))
        };
        let Some(i) = pick else { break };
        let k = ready.swap_remove(i);
        order.push(units[k]);
        for &r in &reads[k] {
            unread[r] -= 1;
            if unread[r] == 0 {
                live = live.saturating_sub(registers(units[r]));
            }
        }
        if !readers[k].is_empty() {
            live += registers(units[k]);
        }
        for &reader in &readers[k] {
            waiting[reader] -= 1;
            if waiting[reader] == 0 {
                ready.push(reader);
            }
        }
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use projdyn_codegen::graph::{Graph, SymbolSource};

    /// Every unit is emitted once, after everything it reads.
    #[test]
    fn the_order_is_a_topological_order_of_every_unit() {
        let mut g = Graph::new();
        let x = g.symbol(
            "q1",
            SymbolSource::Input {
                vector: "q",
                index: 0,
            },
        );
        let y = g.symbol(
            "q2",
            SymbolSource::Input {
                vector: "q",
                index: 1,
            },
        );
        let mut units = Vec::new();
        let mut last = vec![x, y];
        for k in 0..200 {
            let a = last[k % last.len()];
            let b = last[(k * 7 + 3) % last.len()];
            let n = if k % 3 == 0 { g.mul(a, b) } else { g.add(a, b) };
            if !units.contains(&n) && n != x && n != y {
                units.push(n);
            }
            last.push(n);
        }
        units.sort_unstable_by_key(|u| u.index());
        let order = schedule(&g, &units, |id| id == x || id == y, |_| 1);
        assert_eq!(order.len(), units.len());
        let mut done = std::collections::HashSet::new();
        for id in &order {
            for child in g.node(*id).children() {
                assert!(
                    child == x || child == y || done.contains(&child),
                    "{id:?} before {child:?}"
                );
            }
            assert!(done.insert(*id));
        }
    }
}
