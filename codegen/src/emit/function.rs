//! One generated function: the nodes its outputs reach, a `let` for each
//! node used twice or more, everything else inlined in graph order.
//!
//! The sines and cosines come first, all from one `projdyn::trig::sin_cos`
//! call over every angle, which evaluates them side by side (within 1.2e-16
//! of libm). A sum with a product used nowhere else, `c + x y`, is written
//! `mul_add(x, y, c)`, bound at the top to `projdyn::fma::mul_add::<F>`: one
//! rounding on the fused path (`F`), exactly `c + x y` on the plain one.
//! Parentheses follow the graph exactly (`a + (b + c)` stays so), so on the
//! plain path the compiled code rounds exactly as [`Graph::evaluate`] does; on
//! the fused path a fused step rounds once, and two functions that share a
//! node may differ in its last bits when one of them uses the product
//! elsewhere too.
//!
//! A node that depends on a lane seed (the derivatives' tangents,
//! derive/derivatives.rs) is a `projdyn::generated::Lanes<F>` value: the
//! same text, its operators and `lane_mul_add` taking an `f64` operand as the
//! same value in every lane. An [`Entry`] of the result may pick one lane.
//!
//! A body over values ([`values_body`], the batched functions') is generic
//! over `V: projdyn::generated::Value<F>` instead: whatever an input moves
//! is a `V` (`f64` for one state, four states' `Lanes` for a batch), its
//! operations are `V`'s, and a constant beside a `V` is `filled(c, path)`.

use super::contract;
use crate::functions::Entry;
use crate::graph::{Graph, Id, Node, SymbolSource};
use std::cell::{Cell, RefCell};
use std::collections::{HashMap, HashSet};
use std::fmt::Write;

/// The deepest an expression nests before a sum in it is given a `let`.
/// Sums only: binding a product would keep it from fusing into its sum.
const MAX_INLINE_DEPTH: usize = 48;

/// How a function's outputs become its return value.
#[derive(Clone, Debug)]
pub enum Shape {
    /// `Matrix4::new` with 16 row-major entries.
    Matrix4,
    /// `Vector6::new` with 6 entries.
    Vector6,
    /// `SVector::from([..])`.
    Vector,
    /// An array `[..]`: a body over states returns its entries so.
    Array,
    /// `SMatrix::from([[..]; C])`, outputs given column by column.
    Columns {
        /// Entries per column.
        rows: usize,
    },
    /// A tuple `(.., ..)`, each element taking the next `count` outputs in its own shape.
    Tuple(Vec<(Shape, usize)>),
    /// `function(argument)`: the outputs in `argument`'s shape, passed to a
    /// runtime function (which may name the body's `F`).
    Call {
        /// The function's path.
        function: &'static str,
        /// The shape of its one argument.
        argument: Box<Shape>,
    },
    /// A struct literal `path { field: .. }`, each field taking the next
    /// `count` outputs in its own shape.
    Struct {
        /// The struct's path, e.g. `projdyn::model::Dynamics`.
        path: &'static str,
        /// `(field, shape, count)` in output order.
        fields: Vec<(&'static str, Shape, usize)>,
    },
}

impl Shape {
    /// Whether it passes the outputs to a runtime function, which takes
    /// the body's CPU path `F`.
    fn calls(&self) -> bool {
        match self {
            Shape::Call { .. } => true,
            Shape::Tuple(elements) => elements.iter().any(|(shape, _)| shape.calls()),
            Shape::Struct { fields, .. } => fields.iter().any(|(_, shape, _)| shape.calls()),
            _ => false,
        }
    }

    /// The Rust expression building this shape from rendered entries.
    fn build(&self, entries: &[String]) -> String {
        match self {
            Shape::Matrix4 => format!("Matrix4::new({})", entries.join(", ")),
            Shape::Vector6 => format!("Vector6::new({})", entries.join(", ")),
            Shape::Vector => format!("SVector::from([{}])", entries.join(", ")),
            Shape::Array => format!("[{}]", entries.join(", ")),
            Shape::Columns { rows } => {
                let columns: Vec<String> = entries
                    .chunks(*rows)
                    .map(|column| format!("[{}]", column.join(", ")))
                    .collect();
                format!("SMatrix::from([{}])", columns.join(", "))
            }
            Shape::Tuple(elements) => {
                let mut rest = entries;
                let mut parts = Vec::new();
                for (shape, count) in elements {
                    let (mine, others) = rest.split_at((*count).min(rest.len()));
                    parts.push(shape.build(mine));
                    rest = others;
                }
                format!("({})", parts.join(", "))
            }
            Shape::Call { function, argument } => {
                format!("{function}({})", argument.build(entries))
            }
            Shape::Struct { path, fields } => {
                let mut rest = entries;
                let mut parts = Vec::new();
                for (field, shape, count) in fields {
                    let (mine, others) = rest.split_at((*count).min(rest.len()));
                    parts.push(format!("{field}: {}", shape.build(mine)));
                    rest = others;
                }
                format!("{path} {{ {} }}", parts.join(", "))
            }
        }
    }
}

/// The body of one function, as Rust source, and the arguments it reads.
pub struct Body {
    /// Statements and the final expression, braces excluded.
    pub source: String,
    /// The argument vectors it reads (`q`, `qd`, `qdd`).
    pub used_arguments: HashSet<&'static str>,
    /// Whether it depends on the CPU path (`F`): it calls `mul_add` or
    /// the batched trig. Such a body becomes a function generic over
    /// `const F: bool`, and the public function picks `F` (`projdyn::fma`).
    pub generic: bool,
    /// Whether it holds values on lanes, whose seeds take the proof of the
    /// CPU path (`path`, a `projdyn::generated::Path<F>`).
    pub lanes: bool,
    /// Whether it reads `path`: a seed, or a constant entry of a body on
    /// states filled into every lane.
    pub reads_path: bool,
}

/// The order of the statements: the nodes `first` reaches, then the rest,
/// each part in graph order (children before parents).
fn schedule(reachable: &[bool], first: &[bool]) -> Vec<Id> {
    let part = |early: bool| {
        (0..reachable.len())
            .filter(move |&i| reachable[i] && first[i] == early)
            .map(|i| Id(i as u32))
    };
    part(true).chain(part(false)).collect()
}

/// Renders the body that returns `outputs` in `shape`, the nodes `first`
/// reaches computed before the others.
pub fn body(graph: &Graph, outputs: &[Id], first: &[Id], shape: &Shape) -> Body {
    let entries: Vec<Entry> = outputs.iter().copied().map(Entry::from).collect();
    body_of_entries(graph, &entries, first, shape)
}

/// [`body`] for a result of entries, some of them lanes of a node.
pub fn body_of_entries(graph: &Graph, entries: &[Entry], first: &[Id], shape: &Shape) -> Body {
    body_with(graph, entries, first, shape, false)
}

/// The body of a function generic over its value type `V`, a
/// `projdyn::generated::Value<F>`: `f64` for one state, `Lanes<F>` for
/// four (a `*_batch` function's chunk). Every input, and every node that
/// depends on one, is a `V`; the operations are `V`'s (`V::mul_add`,
/// `V::sin_cos`, `V::sign`), a constant meets a `V` as `filled(c, path)` (the
/// value in every lane), and the result is an array of `V`.
pub fn values_body(graph: &Graph, outputs: &[Id], first: &[Id]) -> Body {
    let entries: Vec<Entry> = outputs.iter().copied().map(Entry::from).collect();
    body_with(graph, &entries, first, &Shape::Array, true)
}

/// The body of `entries`; `values`: generic over its value type ([`values_body`]).
fn body_with(graph: &Graph, entries: &[Entry], first: &[Id], shape: &Shape, values: bool) -> Body {
    // On lanes: what a seed moves, or in a body over values (of one state or
    // four) whatever an input does.
    let on_lanes = if values {
        graph.depending_on(|source| !matches!(source, SymbolSource::Parameter))
    } else {
        graph.on_lanes()
    };
    let outputs: Vec<Id> = entries.iter().map(|e| e.node).collect();
    let outputs = &outputs[..];
    let reachable = graph.reachable(outputs);
    let mut uses = vec![0usize; graph.nodes().len()];
    for (index, node) in graph.nodes().iter().enumerate() {
        if reachable[index] {
            for child in node.children() {
                uses[child.index()] += 1;
            }
        }
    }
    for output in outputs {
        uses[output.index()] += 1;
    }
    let mut emitter = Emitter {
        graph,
        uses_lanes: !values && (0..on_lanes.len()).any(|i| reachable[i] && on_lanes[i]),
        on_lanes,
        values,
        seeds: false,
        lane_fused: Cell::new(false),
        fused: Cell::new(false),
        filled: Cell::new(false),
        trig: false,
        bound: HashMap::new(),
        taken: HashSet::new(),
        next_temporary: 1,
        statements: Vec::new(),
        reads: RefCell::new(Vec::new()),
        used_arguments: HashSet::new(),
    };
    for (index, node) in graph.nodes().iter().enumerate() {
        if let (true, Node::Symbol(s)) = (reachable[index], node) {
            emitter.bind_symbol(Id(index as u32), *s as usize);
        }
    }
    emitter.bind_trig(&trig_angles(graph, &reachable), &uses);
    // How deeply each node's inline expression nests; a sum deeper than
    // MAX_INLINE_DEPTH gets a `let` of its own, so no expression nests
    // without bound (rustc's stack does not survive that on long chains).
    let mut depth = vec![0usize; graph.nodes().len()];
    for id in schedule(&reachable, &graph.reachable(first)) {
        let index = id.index();
        if emitter.wants_let(id, &uses) {
            emitter.bind(id);
        }
        depth[index] = if emitter.bound.contains_key(&id) {
            0
        } else {
            let node = graph.node(id);
            let inner = node.children().map(|c| depth[c.index()]).max().unwrap_or(0);
            let own = inner + usize::from(!matches!(node, Node::Const(_) | Node::Symbol(_)));
            if own > MAX_INLINE_DEPTH && matches!(node, Node::Add(..) | Node::Sub(..)) {
                emitter.bind(id);
                0
            } else {
                own
            }
        };
    }
    let entries: Vec<String> = entries
        .iter()
        .map(|entry| match entry.lane {
            Some(lane) if emitter.on_lanes[entry.node.index()] => {
                format!("{}[{lane}]", emitter.render(entry.node, ATOM))
            }
            None if values && !emitter.on_lanes[entry.node.index()] => {
                emitter.filled(emitter.render(entry.node, 0))
            }
            _ => emitter.render(entry.node, 0),
        })
        .collect();
    let result = shape.build(&entries);
    let result_reads = emitter.reads.take();
    let statements = in_blocks(&emitter.statements, &result_reads);
    let (fused, filled) = (emitter.fused.get(), emitter.filled.get());
    let mut header = String::new();
    match (fused, values) {
        (false, _) => {}
        (true, false) => {
            let _ = writeln!(header, "let mul_add = {}::<F>;", contract::path("mul_add"));
        }
        (true, true) => header.push_str("let mul_add = V::mul_add;\n"),
    }
    if filled {
        // A fn item, not a closure: with `|value| V::filled(value, path)`
        // LLVM took 88 s on the PUMA's module instead of 13 (BENCHMARKS.md).
        header.push_str("let filled = V::filled;\n");
    }
    let lane_items: Vec<&str> = [
        (emitter.lane_fused.get(), "lane_mul_add"),
        (emitter.seeds, "Lanes"),
    ]
    .into_iter()
    .filter_map(|(used, item)| used.then_some(item))
    .collect();
    match lane_items.as_slice() {
        [] => {}
        [one] => {
            let _ = writeln!(header, "use {};", contract::path(one));
        }
        many => {
            let items = format!("{{{}}}", many.join(", "));
            let _ = writeln!(header, "use {};", contract::path(&items));
        }
    }
    Body {
        source: format!("{header}{statements}{result}"),
        used_arguments: emitter.used_arguments,
        generic: values || fused || emitter.trig || emitter.uses_lanes || shape.calls(),
        lanes: emitter.uses_lanes,
        reads_path: filled || emitter.seeds,
    }
}

/// One angle of the batched trig call: its node and the sin and cos nodes of it
/// that the function needs.
struct TrigAngle {
    angle: Id,
    sin: Option<Id>,
    cos: Option<Id>,
}

/// The angles whose sine or cosine the outputs reach, in graph order; an angle
/// that itself contains a sine or cosine stays out (it is rendered inline).
fn trig_angles(graph: &Graph, reachable: &[bool]) -> Vec<TrigAngle> {
    let mut angles: Vec<TrigAngle> = Vec::new();
    for (index, node) in graph.nodes().iter().enumerate() {
        let (angle, is_sin) = match node {
            Node::Sin(a) => (*a, true),
            Node::Cos(a) => (*a, false),
            _ => continue,
        };
        if !reachable[index] {
            continue;
        }
        let id = Id(index as u32);
        let position = match angles.iter().position(|entry| entry.angle == angle) {
            Some(position) => position,
            None if graph.contains_trig(angle) => continue,
            None => {
                angles.push(TrigAngle {
                    angle,
                    sin: None,
                    cos: None,
                });
                angles.len() - 1
            }
        };
        let entry = &mut angles[position];
        if is_sin {
            entry.sin = Some(id);
        } else {
            entry.cos = Some(id);
        }
    }
    angles
}

/// One `let` of a body: the names it binds, the names it reads, its text.
struct Statement {
    binds: Vec<String>,
    reads: Vec<String>,
    text: String,
}

/// The most statements one block of a body holds. rustc's stack overflows
/// on a few thousand `let`s in one block (each opens a scope inside the
/// last); the bodies of long chains are far longer.
const MAX_BLOCK: usize = 1000;

/// The statements as source. Up to [`MAX_BLOCK`] of them stand as they are;
/// more are cut into blocks, each but the last one a
/// `let (a, b) = { ..; (a, b) };` that hands on what later statements read.
fn in_blocks(statements: &[Statement], result_reads: &[String]) -> String {
    if statements.len() <= MAX_BLOCK {
        return statements.iter().map(|s| s.text.as_str()).collect();
    }
    let blocks: Vec<&[Statement]> = statements.chunks(MAX_BLOCK).collect();
    // What the blocks after each one (and the result) read.
    let mut read_later: Vec<HashSet<&str>> = vec![HashSet::new(); blocks.len()];
    let mut reads: HashSet<&str> = result_reads.iter().map(String::as_str).collect();
    for (k, block) in blocks.iter().enumerate().rev() {
        read_later[k] = reads.clone();
        reads.extend(
            block
                .iter()
                .flat_map(|s| s.reads.iter().map(String::as_str)),
        );
    }
    let mut out = String::new();
    let last = blocks.len() - 1;
    for (k, block) in blocks.iter().enumerate() {
        let body: String = block.iter().map(|s| s.text.as_str()).collect();
        if k == last {
            out.push_str(&body);
            continue;
        }
        let handed_on: Vec<&str> = block
            .iter()
            .flat_map(|s| s.binds.iter().map(String::as_str))
            .filter(|name| read_later[k].contains(name))
            .collect();
        let names = match handed_on.as_slice() {
            [one] => one.to_string(),
            many => format!("({})", many.join(", ")),
        };
        let _ = writeln!(out, "let {names} = {{\n{body}{names}\n}};");
    }
    out
}

struct Emitter<'g> {
    graph: &'g Graph,
    /// Which nodes are on lanes ([`Graph::on_lanes`]).
    on_lanes: Vec<bool>,
    /// Whether the body holds any value on lanes.
    uses_lanes: bool,
    /// Whether the body is generic over its value type `V` ([`values_body`]):
    /// what depends on an input is a `V`, and `on_lanes` marks it.
    values: bool,
    /// Whether it binds a lane seed (which reads `path`).
    seeds: bool,
    /// Whether it calls `lane_mul_add`.
    lane_fused: Cell<bool>,
    fused: Cell<bool>,
    /// Whether a constant meets a `V` (as `filled(c, path)`).
    filled: Cell<bool>,
    trig: bool,
    bound: HashMap<Id, String>,
    taken: HashSet<String>,
    next_temporary: usize,
    statements: Vec<Statement>,
    /// The bound names the statement being rendered reads.
    reads: RefCell<Vec<String>>,
    used_arguments: HashSet<&'static str>,
}

/// Binding strength: how tightly an expression holds together.
const SUM: u8 = 1;
const PRODUCT: u8 = 2;
const UNARY: u8 = 3;
const ATOM: u8 = 4;

impl Emitter<'_> {
    /// `text`, an `f64` of a body over values, as a `V`: `filled(.., path)`.
    fn filled(&self, text: String) -> String {
        self.filled.set(true);
        format!("filled({text}, path)")
    }

    /// Whether `id`, an operand of `parent`, is an `f64` beside a `V` in a
    /// body over values, and so is filled.
    fn fills(&self, parent: Id, id: Id) -> bool {
        self.values && self.on_lanes[parent.index()] && !self.on_lanes[id.index()]
    }

    /// `id` as an operand of `parent`, binding at least as tightly as
    /// `strength` (filled where [`Emitter::fills`]).
    fn operand(&self, parent: Id, id: Id, strength: u8) -> String {
        if self.fills(parent, id) {
            self.filled(self.render(id, 0))
        } else {
            self.render(id, strength)
        }
    }

    fn fresh_name(&mut self, hint: Option<&str>) -> String {
        if let Some(hint) = hint {
            if self.taken.insert(hint.to_string()) {
                return hint.to_string();
            }
            for k in 2.. {
                let candidate = format!("{hint}_{k}");
                if self.taken.insert(candidate.clone()) {
                    return candidate;
                }
            }
        }
        loop {
            let candidate = format!("t{}", self.next_temporary);
            self.next_temporary += 1;
            if self.taken.insert(candidate.clone()) {
                return candidate;
            }
        }
    }

    fn bind_symbol(&mut self, id: Id, symbol: usize) {
        let symbol = &self.graph.symbols()[symbol];
        let name = self.fresh_name(Some(&symbol.name));
        let text = match symbol.source {
            SymbolSource::Input { vector, index } => {
                self.used_arguments.insert(vector);
                Some(format!("let {name} = {vector}[{index}];\n"))
            }
            SymbolSource::Lane { lane } => {
                self.seeds = true;
                Some(format!("let {name} = Lanes::unit({lane}, path);\n"))
            }
            SymbolSource::Parameter => None,
        };
        if let Some(text) = text {
            self.statements.push(Statement {
                binds: vec![name.clone()],
                reads: Vec::new(),
                text,
            });
        }
        self.bound.insert(id, name);
    }

    /// A node used twice or more gets a `let`, once; constants stay literals.
    fn wants_let(&self, id: Id, uses: &[usize]) -> bool {
        uses[id.index()] >= 2
            && !self.bound.contains_key(&id)
            && !matches!(self.graph.node(id), Node::Const(_))
    }

    /// `let ([s1, s2], [c1, c2]) = projdyn::trig::sin_cos::<F, _>([q1, q2]);`, after
    /// binding what the angles share with the rest of the function.
    fn bind_trig(&mut self, angles: &[TrigAngle], uses: &[usize]) {
        if angles.is_empty() {
            return;
        }
        for entry in angles {
            for id in self.graph.subtree(entry.angle) {
                if self.wants_let(id, uses) {
                    self.bind(id);
                }
            }
        }
        let arguments: Vec<String> = angles.iter().map(|e| self.render(e.angle, 0)).collect();
        let mut names = |ids: Vec<Option<Id>>| -> Vec<String> {
            ids.into_iter()
                .map(|id| match id {
                    Some(id) => {
                        let name = self.fresh_name(self.graph.name_of(id));
                        self.bound.insert(id, name.clone());
                        name
                    }
                    None => "_".to_string(),
                })
                .collect()
        };
        let sines = names(angles.iter().map(|e| e.sin).collect());
        let cosines = names(angles.iter().map(|e| e.cos).collect());
        self.trig = true;
        let trig = if self.values {
            "V::sin_cos".to_string()
        } else {
            format!("{}::<F, _>", contract::path("sin_cos"))
        };
        let text = format!(
            "let ([{}], [{}]) = {trig}([{}]);\n",
            sines.join(", "),
            cosines.join(", "),
            arguments.join(", ")
        );
        let binds = sines
            .into_iter()
            .chain(cosines)
            .filter(|name| name != "_")
            .collect();
        let reads = self.reads.take();
        self.statements.push(Statement { binds, reads, text });
    }

    fn bind(&mut self, id: Id) {
        let expression = self.render(id, 0);
        let name = self.fresh_name(self.graph.name_of(id));
        self.statements.push(Statement {
            binds: vec![name.clone()],
            reads: self.reads.take(),
            text: format!("let {name} = {expression};\n"),
        });
        self.bound.insert(id, name);
    }

    /// `a op b` for a left-associative operator of binding strength `own`: the right
    /// operand must bind tighter, so `a - (b - c)` and `a * (b * c)` keep their parentheses.
    fn binary(&self, id: Id, (a, op, b): (Id, &str, Id), own: u8) -> String {
        let (a, b) = (self.operand(id, a, own), self.operand(id, b, own + 1));
        format!("{a} {op} {b}")
    }

    /// The factors of `id` if it is a product used once here, which fuses into
    /// the sum that uses it.
    fn product(&self, id: Id) -> Option<(Id, Id)> {
        match self.graph.node(id) {
            Node::Mul(x, y) if !self.bound.contains_key(&id) => Some((x, y)),
            _ => None,
        }
    }

    /// `mul_add(±x, y, ±c)`: `x y + c` with the signs given. Negating is
    /// exact, so without FMA this rounds as `c + x y`, `c - x y` or `x y - c`.
    /// On lanes (`sum` is on lanes) it is `lane_mul_add`; in a body over
    /// values, `V::mul_add` (bound to `mul_add`) where `sum` is a `V`.
    fn mul_add(&self, sum: Id, (x, y): (Id, Id), negate_x: bool, c: Id, negate_c: bool) -> String {
        let function = match (self.on_lanes[sum.index()], self.values) {
            (true, false) => {
                self.lane_fused.set(true);
                "lane_mul_add".to_string()
            }
            (false, true) => format!("{}::<F>", contract::path("mul_add")),
            (true, true) | (false, false) => {
                self.fused.set(true);
                "mul_add".to_string()
            }
        };
        format!(
            "{function}({}, {}, {})",
            self.signed(sum, x, negate_x),
            self.operand(sum, y, 0),
            self.signed(sum, c, negate_c)
        )
    }

    /// `id` or `-id`, an operand of `parent`.
    fn signed(&self, parent: Id, id: Id, negate: bool) -> String {
        let text = match (negate, self.graph.constant_value(id)) {
            (false, _) => return self.operand(parent, id, 0),
            (true, Some(value)) => float_literal(-value),
            (true, _) => format!("-{}", self.render(id, UNARY)),
        };
        if self.fills(parent, id) {
            self.filled(text)
        } else {
            text
        }
    }

    /// Renders `id` so that it binds at least as tightly as `strength`.
    fn render(&self, id: Id, strength: u8) -> String {
        if let Some(name) = self.bound.get(&id) {
            self.reads.borrow_mut().push(name.clone());
            return name.clone();
        }
        let (text, own) = match self.graph.node(id) {
            Node::Const(bits) => {
                let value = f64::from_bits(bits);
                let own = if value < 0.0 { UNARY } else { ATOM };
                (float_literal(value), own)
            }
            Node::Symbol(s) => (self.graph.symbols()[s as usize].name.clone(), ATOM),
            Node::Add(a, b) => match (self.product(b), self.product(a)) {
                (Some(xy), _) => (self.mul_add(id, xy, false, a, false), ATOM),
                (None, Some(xy)) => (self.mul_add(id, xy, false, b, false), ATOM),
                (None, None) => (self.binary(id, (a, "+", b), SUM), SUM),
            },
            Node::Sub(a, b) => match (self.product(b), self.product(a)) {
                (Some(xy), _) => (self.mul_add(id, xy, true, a, false), ATOM),
                (None, Some(xy)) => (self.mul_add(id, xy, false, b, true), ATOM),
                (None, None) => (self.binary(id, (a, "-", b), SUM), SUM),
            },
            Node::Mul(a, b) => (self.binary(id, (a, "*", b), PRODUCT), PRODUCT),
            Node::Div(a, b) => (self.binary(id, (a, "/", b), PRODUCT), PRODUCT),
            Node::Neg(a) => (format!("-{}", self.render(a, UNARY)), UNARY),
            // An angle holding a sine itself (never a joint angle): on a
            // `V`, V's own sines, so one state and four agree.
            Node::Sin(a) if self.values && self.on_lanes[a.index()] => {
                (format!("V::sin_cos([{}]).0[0]", self.render(a, 0)), ATOM)
            }
            Node::Cos(a) if self.values && self.on_lanes[a.index()] => {
                (format!("V::sin_cos([{}]).1[0]", self.render(a, 0)), ATOM)
            }
            Node::Sin(a) => (format!("{}.sin()", self.render(a, ATOM)), ATOM),
            Node::Cos(a) => (format!("{}.cos()", self.render(a, ATOM)), ATOM),
            Node::Sign(a) => {
                let text = match (self.on_lanes[a.index()], self.values) {
                    (true, true) => format!("V::sign({})", self.render(a, 0)),
                    (true, false) => {
                        format!("{}({})", contract::path("lane_sign"), self.render(a, 0))
                    }
                    (false, _) => format!("{}({})", contract::path("sign"), self.render(a, 0)),
                };
                (text, ATOM)
            }
        };
        if own < strength {
            format!("({text})")
        } else {
            text
        }
    }
}

/// The shortest literal that reads back as `value`, always with a `.` or exponent.
pub fn float_literal(value: f64) -> String {
    let text = format!("{value:?}");
    if text.contains(['.', 'e', 'E']) {
        text
    } else {
        format!("{text}.0")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(g: &mut Graph, name: &str, index: usize) -> Id {
        let source = SymbolSource::Input { vector: "q", index };
        g.symbol(name, source)
    }

    /// The inputs a, x, y.
    fn three_inputs(g: &mut Graph) -> (Id, Id, Id) {
        (input(g, "a", 0), input(g, "x", 1), input(g, "y", 2))
    }

    fn source_of(g: &Graph, outputs: &[Id]) -> String {
        body(g, outputs, &[], &Shape::Vector).source
    }

    #[test]
    fn a_product_used_once_fuses_with_the_signs_of_its_sum() {
        let mut g = Graph::new();
        let (a, x, y) = three_inputs(&mut g);
        let xy = g.mul(x, y);
        let plus = g.add(a, xy);
        assert!(source_of(&g, &[plus]).contains("mul_add(x, y, a)"));
        let minus = g.sub(a, xy);
        let text = source_of(&g, &[minus]);
        assert!(text.contains("mul_add(-x, y, a)"), "{text}");
        let reversed = g.sub(xy, a);
        assert!(source_of(&g, &[reversed]).contains("mul_add(x, y, -a)"));
        let two = g.constant(2.0);
        let scaled = g.mul(two, x);
        let constant_side = g.sub(a, scaled);
        assert!(source_of(&g, &[constant_side]).contains("mul_add(-2.0, x, a)"));
    }

    #[test]
    fn a_product_used_twice_keeps_its_let_and_is_not_fused() {
        let mut g = Graph::new();
        let (a, x, y) = three_inputs(&mut g);
        let xy = g.mul(x, y);
        let sum = g.add(a, xy);
        let text = source_of(&g, &[sum, xy]);
        assert!(text.contains("let t1 = x * y;"), "{text}");
        assert!(text.contains("a + t1"), "{text}");
        assert!(!text.contains("mul_add"), "{text}");
    }

    #[test]
    fn every_angle_shares_one_trig_call_and_unused_halves_are_skipped() {
        let mut g = Graph::new();
        let (q1, q2) = (input(&mut g, "q1", 0), input(&mut g, "q2", 1));
        let s1 = g.sin(q1);
        let c1 = g.cos(q1);
        let c2 = g.cos(q2);
        let sum = g.add(s1, c1);
        let text = source_of(&g, &[sum, c2]);
        assert_eq!(
            text.matches("projdyn::generated::sin_cos").count(),
            1,
            "{text}"
        );
        assert!(
            text.contains("= projdyn::generated::sin_cos::<F, _>([q1, q2]);"),
            "{text}"
        );
        assert!(text.contains("], [") && text.contains(", _]"), "{text}");
        assert!(
            !text.contains(".sin()") && !text.contains(".cos()"),
            "{text}"
        );
    }

    #[test]
    fn only_bodies_with_multiply_adds_or_trig_depend_on_the_cpu_path() {
        let mut g = Graph::new();
        let (a, x, y) = three_inputs(&mut g);
        let xy = g.mul(x, y);
        let fused = g.add(a, xy);
        let with_mul_add = body(&g, &[fused], &[], &Shape::Vector);
        assert!(with_mul_add.generic);
        assert!(
            with_mul_add
                .source
                .starts_with("let mul_add = projdyn::generated::mul_add::<F>;\n"),
            "{}",
            with_mul_add.source
        );
        let s = g.sin(x);
        let with_trig = body(&g, &[s], &[], &Shape::Vector);
        assert!(with_trig.generic && !with_trig.source.contains("let mul_add"));
        let plain = g.add(a, x);
        let neither = body(&g, &[plain], &[], &Shape::Vector);
        assert!(!neither.generic && !neither.source.contains("mul_add"));
    }

    #[test]
    fn a_value_on_lanes_is_written_with_lanes_and_its_entries_pick_a_lane() {
        let mut g = Graph::new();
        let (a, x, _) = three_inputs(&mut g);
        let seed = g.symbol("seed1", SymbolSource::Lane { lane: 0 });
        // a + x seed on lanes (fused), a + x x a scalar.
        let xs = g.mul(x, seed);
        let tangent = g.add(a, xs);
        let xx = g.mul(x, x);
        let scalar = g.add(a, xx);
        let entries = [
            Entry {
                node: tangent,
                lane: Some(1),
            },
            Entry {
                node: tangent,
                lane: Some(3),
            },
            Entry::from(scalar),
        ];
        let body = body_of_entries(&g, &entries, &[], &Shape::Vector);
        let text = &body.source;
        assert!(body.lanes && body.generic, "{text}");
        assert!(
            text.contains("use projdyn::generated::{lane_mul_add, Lanes};"),
            "{text}"
        );
        assert!(text.contains("let seed1 = Lanes::unit(0, path);"), "{text}");
        assert!(text.contains("lane_mul_add(x, seed1, a)"), "{text}");
        assert!(text.contains("[1], ") && text.contains("[3], "), "{text}");
        assert!(text.contains("mul_add(x, x, a)"), "{text}");
    }

    /// Over values every input is a `V`: its sums fuse as `V::mul_add`, its
    /// sines come from `V::sin_cos`, its sign from `V::sign`, and every
    /// constant that meets a `V`, a constant entry of the result too, is
    /// `filled(c, path)`, so no `f64` arithmetic is left for `V` to lack.
    #[test]
    fn a_body_over_values_computes_everything_through_v() {
        let mut g = Graph::new();
        let (a, x, y) = three_inputs(&mut g);
        let s = g.sin(x);
        let sy = g.mul(s, y);
        let sum = g.add(a, sy);
        let sign = g.sign(y);
        let two = g.constant(2.0);
        let three = g.constant(3.0);
        let scaled = g.mul(three, x);
        let half = g.constant(0.5);
        let half_y = g.mul(half, y);
        let offset = g.add(a, half_y);
        let body = values_body(&g, &[sum, sign, two, scaled, offset], &[]);
        let text = &body.source;
        assert!(body.generic && body.reads_path && !body.lanes, "{text}");
        for line in [
            "let mul_add = V::mul_add;",
            "let filled = V::filled;",
            "V::sin_cos([x])",
            "V::sign(y)",
            "filled(2.0, path)",
            "filled(3.0, path) * x",
            "mul_add(filled(0.5, path), y, a)",
        ] {
            assert!(text.contains(line), "{line} in {text}");
        }
        assert!(!text.contains("Lanes") && !text.contains("wide"), "{text}");
        assert!(text.trim_end().ends_with(']'), "an array of values: {text}");
    }
}
