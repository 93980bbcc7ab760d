//! One function of the expression graph as Cranelift IR: the graph after
//! hash-consing is straight-line SSA, so each node it reaches becomes one
//! instruction, in the order [`crate::schedule`] gives (children before
//! parents).
//!
//! ```text
//! fn(a0: *const f64, a1: *const f64, a2: *const f64, parts: *const *mut f64, constants: *const f64)
//!   a0..a2     the argument vectors (q, qd, then qdd or tau), read in place
//!   parts      where each part of the result goes (`Function::parts`), written in place
//!   constants  every literal of the function, loaded where it is used, so
//!              the load can fold into the instruction that reads it
//!              (Cranelift folds it only where that instruction's result
//!              has one use: most literals of a CSE'd graph stay loads)
//!   sines      every angle's sine and cosine before the rest, inline on
//!              pairs of lanes (`trig`); angles past the runtime's LIMIT or
//!              NaN call its batched sin_cos (`code::sin_cos`) instead
//!   operands   the computed ones first, the loaded ones last: a load just
//!              before its user folds into it as a memory operand
//!   order      the instructions list-scheduled (`schedule`): the longest
//!              path first while few values are live, else what frees one
//!   x y + c    one fused multiply-add where the host has FMA and the product
//!              feeds only that sum, the emitter's own rule
//!   outputs    each result entry stored in the order `Function::entries` gives
//!   states     the batch form (`Lowering::states`): every value that depends
//!              on an argument on lanes, one state a lane, in two passes of
//!              two states; arguments and results lane by lane
//!   lanes      a node that depends on a lane seed (the derivatives' tangent
//!              programs, `derivatives::on_lanes`) has four lanes; the body
//!              runs twice, for lanes (0, 1) and then (2, 3), each node on
//!              lanes one f64x2 instruction, a scalar operand splat; an
//!              entry takes its lane out
//! ```
//!
//! The lanes are the generated code's `projdyn::lanes::Lanes`, at half the
//! width (Cranelift's x86-64 vectors are 128-bit): the same operations, so
//! the two agree to the last fused multiply-add. The scalars the lanes read
//! are stored once, in both lanes of a pair, and loaded where read, so the
//! second pass computes none of them again. On the Panda's d tau, one pass
//! of two vectors a value made 2,251 spill moves; the two passes so, 1,189.
//! An operation on lanes costs two instructions here, so a function takes
//! them only where that is still fewer than the columns
//! (`Function::entries` at cost 2): the Panda, not the PUMA 560.

use crate::schedule::schedule;
use crate::trig::{pairs_of, sin_cos_all, Constants, Slots};
use cranelift_codegen::ir::{
    types, AbiParam, FuncRef, InstBuilder, MemFlagsData, Signature, StackSlotData, StackSlotKind,
    Value,
};
use cranelift_frontend::FunctionBuilder;
use projdyn_codegen::functions::Entry;
use projdyn_codegen::graph::{Graph, Id, Node, SymbolSource};
use std::collections::HashMap;

/// What the lowering of one function needs to know besides the graph.
pub struct Lowering<'a> {
    /// The shared graph.
    pub graph: &'a Graph,
    /// The function's result entries, in output order.
    pub outputs: &'a [Entry],
    /// Its argument vectors, in order (`q`, `qd`, ...).
    pub arguments: &'a [&'static str],
    /// Entries of each part of the result, in output order.
    pub part_lengths: &'a [usize],
    /// Whether to fuse `x y + c` (the host has FMA).
    pub fuse: bool,
    /// The batch form: four states at a time, state l in lane l of every
    /// value that depends on one, each argument and part of the result laid
    /// out lane by lane (entry i of state l at `4 i + l`).
    pub states: bool,
}

/// States a batch form takes a call ([`Lowering::states`]).
pub const STATES: usize = 4;

/// The signature every lowered function has, in the host's calling convention.
pub fn signature(call_conv: cranelift_codegen::isa::CallConv) -> Signature {
    let mut signature = Signature::new(call_conv);
    for _ in 0..5 {
        signature.params.push(AbiParam::new(types::I64));
    }
    signature
}

/// The signature of the runtime's batched `sin_cos` helper:
/// `(angles, count, sines, cosines)`.
pub fn sin_cos_signature(call_conv: cranelift_codegen::isa::CallConv) -> Signature {
    let mut signature = Signature::new(call_conv);
    for _ in 0..4 {
        signature.params.push(AbiParam::new(types::I64));
    }
    signature
}

/// Counts of what a lowered function holds, for reports.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Lowered {
    /// Arithmetic instructions emitted (fused multiply-adds count once).
    pub instructions: usize,
    /// Fused multiply-adds among them.
    pub fused: usize,
    /// Distinct angles whose sine and cosine the function takes.
    pub angles: usize,
    /// Of `instructions`, those on lanes: each node on lanes once a pass.
    pub on_lanes: usize,
}

/// The function's constant table, as vector code reads it (the inline
/// trig, the lanes): pairs of numbers, each loaded as one f64x2.
struct Pool<'a> {
    table: &'a mut Vec<f64>,
    /// Each pair's offset in the table, by its numbers' bits.
    index: &'a mut HashMap<[u64; 2], usize>,
    base: Value,
}

impl Constants for Pool<'_> {
    fn splat(&mut self, builder: &mut FunctionBuilder, c: f64) -> Value {
        self.pair(builder, [c, c])
    }
}

impl Pool<'_> {
    /// The vector (a, b), loaded from the table.
    fn pair(&mut self, builder: &mut FunctionBuilder, [a, b]: [f64; 2]) -> Value {
        let table = &mut *self.table;
        let at = *self
            .index
            .entry([a.to_bits(), b.to_bits()])
            .or_insert_with(|| {
                table.extend([a, b]);
                table.len() - 2
            });
        // Not `aligned`: the table is 8-byte aligned, and AVX's memory
        // operands need no more.
        let flags = MemFlagsData::new().with_notrap().with_readonly();
        builder
            .ins()
            .load(types::F64X2, flags, self.base, (8 * at) as i32)
    }
}

/// How each reached node's value is had.
struct State<'a, 'b> {
    lowering: &'a Lowering<'a>,
    builder: &'a mut FunctionBuilder<'b>,
    arguments: [Value; 3],
    constants: Value,
    /// Each literal's slot in the constant table.
    constant_slots: &'a mut Vec<f64>,
    constant_index: HashMap<u64, usize>,
    /// Each pair's slot (the inline trig's, the lanes'), apart from the scalars'.
    pair_index: HashMap<[u64; 2], usize>,
    values: Vec<Option<Value>>,
    /// Which nodes are on lanes ([`Graph::on_lanes`]).
    on_lanes: Vec<bool>,
    /// The pass: 0 for lanes (0, 1), 1 for lanes (2, 3).
    half: usize,
    /// A node on lanes: its value in this pass's two lanes.
    lanes: Vec<Option<Value>>,
    /// A scalar the lanes read: its offset from `memory_base`, where it is
    /// stored in both lanes of a pair once computed and loaded at each use.
    memory: Vec<Option<i32>>,
    memory_base: Option<Value>,
    /// Whether a node of `memory` is stored there yet.
    in_memory: Vec<bool>,
    /// Where each sine and cosine lies: its slot's address and its offset.
    trig_slots: HashMap<Id, (Value, i32)>,
    uses: Vec<usize>,
    lowered: Lowered,
}

/// Lowers the function into `builder`, whose entry block it creates. Returns
/// the constant table the function reads (its third argument) and counts.
pub fn lower(
    lowering: &Lowering,
    builder: &mut FunctionBuilder,
    sin_cos: FuncRef,
) -> (Vec<f64>, Lowered) {
    let graph = lowering.graph;
    let block = builder.create_block();
    builder.append_block_params_for_function_params(block);
    builder.switch_to_block(block);
    builder.seal_block(block);
    let params = builder.block_params(block).to_vec();
    let (arguments, parts, constants) = ([params[0], params[1], params[2]], params[3], params[4]);
    let nodes: Vec<Id> = lowering.outputs.iter().map(|e| e.node).collect();
    let reachable = graph.reachable(&nodes);
    let mut uses = vec![0usize; graph.nodes().len()];
    for (index, node) in graph.nodes().iter().enumerate() {
        if reachable[index] {
            for child in node.children() {
                uses[child.index()] += 1;
            }
        }
    }
    for output in &nodes {
        uses[output.index()] += 1;
    }
    let mut constant_slots = Vec::new();
    let mut state = State {
        lowering,
        builder,
        arguments,
        constants,
        constant_slots: &mut constant_slots,
        constant_index: HashMap::new(),
        pair_index: HashMap::new(),
        values: vec![None; graph.nodes().len()],
        on_lanes: if lowering.states {
            graph.depending_on(|source| matches!(source, SymbolSource::Input { .. }))
        } else {
            graph.on_lanes()
        },
        half: 0,
        lanes: vec![None; graph.nodes().len()],
        memory: vec![None; graph.nodes().len()],
        memory_base: None,
        in_memory: vec![false; graph.nodes().len()],
        trig_slots: HashMap::new(),
        uses,
        lowered: Lowered::default(),
    };
    // On states, each pass takes its own angles' sines and cosines.
    if !lowering.states {
        state.trig(&reachable, sin_cos);
    }
    state.place_in_memory(&reachable);
    // Each output's place: its part's pointer and its offset there (on
    // states, of its first lane).
    let stride = if lowering.states { 8 * STATES } else { 8 };
    let flags = MemFlagsData::trusted().with_readonly();
    let mut places = Vec::with_capacity(lowering.outputs.len());
    for (p, &length) in lowering.part_lengths.iter().enumerate() {
        let part = state
            .builder
            .ins()
            .load(types::I64, flags, parts, (8 * p) as i32);
        places.extend((0..length).map(|k| (part, (stride * k) as i32)));
    }
    let mut destinations: HashMap<Id, Vec<usize>> = HashMap::new();
    for (k, entry) in lowering.outputs.iter().enumerate().take(places.len()) {
        destinations.entry(entry.node).or_default().push(k);
    }
    let store = |state: &mut State, stored: &mut [bool], k: usize| {
        if stored[k] || !state.in_this_pass(lowering.outputs[k]) {
            return;
        }
        let (part, mut offset) = places[k];
        if state.lowering.states {
            offset += (16 * state.half) as i32;
        }
        let value = state.entry(lowering.outputs[k]);
        state
            .builder
            .ins()
            .store(MemFlagsData::trusted(), value, part, offset);
        stored[k] = true;
    };
    // An output is stored as soon as it is computed: held to the end, the
    // many entries of M or of a regressor would all be spilled.
    let units: Vec<Id> = (0..reachable.len())
        .filter(|&i| reachable[i])
        .map(|i| Id(i as u32))
        .filter(|&id| !state.deferred(id) && !state.is_leaf(id))
        .collect();
    let order = schedule(
        state.lowering.graph,
        &units,
        |id| state.is_leaf(id),
        |id| usize::from(state.memory[id.index()].is_none()),
    );
    // A batch form always runs both pairs of states, even where no value
    // depends on them (its results are then stored from the literals).
    let passes =
        if lowering.states || (0..reachable.len()).any(|i| reachable[i] && state.on_lanes[i]) {
            2
        } else {
            1
        };
    for half in 0..passes {
        state.begin_pass(half);
        if lowering.states {
            state.trig(&reachable, sin_cos);
        }
        let mut stored = vec![false; places.len()];
        for &id in &order {
            // The second pass computes the lanes alone: the scalars they
            // read are in memory (`place_in_memory`).
            if half == 0 || state.on_lanes[id.index()] {
                state.compute(id);
                for &k in destinations.get(&id).map_or(&[][..], Vec::as_slice) {
                    store(&mut state, &mut stored, k);
                }
            }
        }
        // The outputs that are literals, arguments, sines or cosines.
        for k in 0..places.len() {
            store(&mut state, &mut stored, k);
        }
    }
    let lowered = state.lowered;
    builder.ins().return_(&[]);
    (constant_slots, lowered)
}

impl State<'_, '_> {
    /// A product used only by the sum it fuses into: computed there, as a
    /// fused multiply-add.
    fn deferred(&self, id: Id) -> bool {
        self.lowering.fuse
            && self.uses[id.index()] == 1
            && matches!(self.lowering.graph.node(id), Node::Mul(..))
    }

    /// The factors of `id` if it is a product that fuses into its user.
    fn product(&self, id: Id) -> Option<(Id, Id)> {
        match self.lowering.graph.node(id) {
            Node::Mul(x, y)
                if self.deferred(id)
                    && self.values[id.index()].is_none()
                    && self.lanes[id.index()].is_none() =>
            {
                Some((x, y))
            }
            _ => None,
        }
    }

    /// Starts pass `half`: every value of the pass before is dropped, so
    /// none stays live into this one; the scalars the lanes read are loaded
    /// from memory (`place_in_memory`), not computed again.
    fn begin_pass(&mut self, half: usize) {
        if half > 0 {
            self.values.fill(None);
            self.lanes.fill(None);
        }
        self.half = half;
    }

    /// Emits `id` (a unit of the schedule) on lanes or not, as it is.
    fn compute(&mut self, id: Id) {
        if self.on_lanes[id.index()] {
            self.lane_value(id);
        } else {
            self.value(id);
        }
    }

    /// Whether this pass stores `entry`: on states every entry (its two
    /// states), else a lane of its two, or a scalar in the first.
    fn in_this_pass(&self, entry: Entry) -> bool {
        if self.lowering.states {
            true
        } else if self.on_lanes[entry.node.index()] {
            entry.lane.unwrap_or(0) / 2 == self.half
        } else {
            self.half == 0
        }
    }

    /// The value one result entry stores: its node's, or its lane of it;
    /// on states, its two states' values.
    fn entry(&mut self, entry: Entry) -> Value {
        if self.lowering.states {
            return self.lane_value(entry.node);
        }
        if !self.on_lanes[entry.node.index()] {
            return self.value(entry.node);
        }
        let lanes = self.lane_value(entry.node);
        let lane = entry.lane.unwrap_or(0) % 2;
        self.builder.ins().extractlane(lanes, lane as u8)
    }

    /// Every angle's sine and cosine before the rest ([`crate::trig`]):
    /// inline, two per vector, into two stack slots each use reads again.
    fn trig(&mut self, reachable: &[bool], sin_cos: FuncRef) {
        let graph = self.lowering.graph;
        let mut angles: Vec<Id> = Vec::new();
        for (index, node) in graph.nodes().iter().enumerate() {
            if let (true, Node::Sin(a) | Node::Cos(a)) = (reachable[index], node) {
                if !angles.contains(a) {
                    angles.push(*a);
                }
            }
        }
        if angles.is_empty() {
            return;
        }
        self.lowered.angles = angles.len();
        // Two angles to a vector; on states, one angle of two states.
        let (pairs, stride) = if self.lowering.states {
            let pairs: Vec<Value> = angles.iter().map(|&a| self.lane_value(a)).collect();
            (pairs, 16)
        } else {
            let values: Vec<Value> = angles.iter().map(|&a| self.value(a)).collect();
            (pairs_of(self.builder, &values), 8)
        };
        let bytes = (16 * pairs.len()) as u32;
        let slot = |b: &mut FunctionBuilder| {
            b.create_sized_stack_slot(StackSlotData::new(StackSlotKind::ExplicitSlot, bytes, 4))
        };
        let slots = Slots {
            angles: slot(self.builder),
            sines: slot(self.builder),
            cosines: slot(self.builder),
        };
        let count = 2 * pairs.len() as i64;
        let mut pool = Pool {
            table: &mut *self.constant_slots,
            index: &mut self.pair_index,
            base: self.constants,
        };
        let slow = |b: &mut FunctionBuilder| {
            let address = |b: &mut FunctionBuilder, slot| b.ins().stack_addr(types::I64, slot, 0);
            let x = address(b, slots.angles);
            let s = address(b, slots.sines);
            let c = address(b, slots.cosines);
            let count = b.ins().iconst(types::I64, count);
            b.ins().call(sin_cos, &[x, count, s, c]);
        };
        sin_cos_all(
            self.builder,
            &mut pool,
            self.lowering.fuse,
            &pairs,
            &slots,
            slow,
        );
        // Read through addresses, not as stack slots: a plain load can fold
        // into the instruction that reads it, a stack slot's never does.
        let sines = self.builder.ins().stack_addr(types::I64, slots.sines, 0);
        let cosines = self.builder.ins().stack_addr(types::I64, slots.cosines, 0);
        for (index, node) in graph.nodes().iter().enumerate() {
            let (angle, base) = match node {
                Node::Sin(a) if reachable[index] => (*a, sines),
                Node::Cos(a) if reachable[index] => (*a, cosines),
                _ => continue,
            };
            let k = angles.iter().position(|&a| a == angle).unwrap_or(0);
            self.trig_slots
                .insert(Id(index as u32), (base, (stride * k) as i32));
        }
    }

    /// The value of `id`, emitting it (and what it needs) on first use.
    /// Leaves (literals, arguments, sines and cosines) are loaded again at
    /// each use instead: a load folds into the instruction that reads it,
    /// and a value held from the top of a long body would be spilled.
    fn value(&mut self, id: Id) -> Value {
        match self.lowering.graph.node(id) {
            Node::Const(bits) => return self.constant(bits),
            Node::Symbol(s) => return self.symbol(s as usize),
            Node::Sin(_) | Node::Cos(_) => {
                if let Some(value) = self.trig_value(id, types::F64) {
                    return value;
                }
            }
            _ => {}
        }
        if let Some(value) = self.values[id.index()] {
            return value;
        }
        if let (Some(offset), Some(base)) = (self.memory[id.index()], self.memory_base) {
            let flags = MemFlagsData::trusted();
            if !self.in_memory[id.index()] {
                let value = self.emit(id, false);
                let both = self.builder.ins().splat(types::F64X2, value);
                self.builder.ins().store(flags, both, base, offset);
                self.in_memory[id.index()] = true;
                return value;
            }
            return self.builder.ins().load(types::F64, flags, base, offset);
        }
        let value = self.emit(id, false);
        self.values[id.index()] = Some(value);
        value
    }

    /// Gives every computed scalar that a node on lanes reads (directly, or
    /// through a product fused into it) a place in memory: held in
    /// registers, the values the tangents read were spilled nearly all,
    /// in 16-byte slots with separate reloads; stored once, the second pass
    /// reads them instead of computing them again, and nothing holds them.
    fn place_in_memory(&mut self, reachable: &[bool]) {
        let graph = self.lowering.graph;
        let mut read = vec![false; graph.nodes().len()];
        for (index, node) in graph.nodes().iter().enumerate() {
            if !(reachable[index] && self.on_lanes[index]) {
                continue;
            }
            for child in node.children() {
                if self.on_lanes[child.index()] {
                    continue;
                }
                if self.deferred(child) {
                    graph
                        .node(child)
                        .children()
                        .for_each(|c| read[c.index()] = true);
                } else {
                    read[child.index()] = true;
                }
            }
        }
        let mut count = 0;
        for (index, &read) in read.iter().enumerate() {
            let id = Id(index as u32);
            if read && !self.is_leaf(id) && !self.deferred(id) && !self.on_lanes[index] {
                self.memory[index] = Some(16 * count);
                count += 1;
            }
        }
        if count > 0 {
            let bytes = 16 * count as u32;
            let data = StackSlotData::new(StackSlotKind::ExplicitSlot, bytes, 4);
            let slot = self.builder.create_sized_stack_slot(data);
            self.memory_base = Some(self.builder.ins().stack_addr(types::I64, slot, 0));
        }
    }

    /// A sine or cosine loaded from where `trig` put it: one (`F64`) or,
    /// on states, two states' (`F64X2`).
    fn trig_value(&mut self, id: Id, ty: cranelift_codegen::ir::Type) -> Option<Value> {
        let &(base, offset) = self.trig_slots.get(&id)?;
        let flags = MemFlagsData::trusted();
        Some(self.builder.ins().load(ty, flags, base, offset))
    }

    /// The values of an instruction's operands, the computed ones first and
    /// the loaded ones (leaves) last: a load emitted just before the
    /// instruction that reads it folds into it as a memory operand
    /// (Cranelift sinks a load only past no other load), and it holds no
    /// register while the other operands are computed.
    fn values_of<const K: usize>(&mut self, ids: [Id; K]) -> [Value; K] {
        // Computed values are kept (`value` emits each once); leaves are
        // loaded at each call, so here, last.
        for &id in &ids {
            if !self.loaded(id) {
                self.value(id);
            }
        }
        ids.map(|id| self.value(id))
    }

    /// The operands of a commutative operation, a loaded one second: x86
    /// folds only an instruction's second operand from memory.
    fn loaded_last(&self, a: Id, b: Id) -> [Id; 2] {
        if self.loaded(a) && !self.loaded(b) {
            [b, a]
        } else {
            [a, b]
        }
    }

    /// Whether a use of `id` loads it: a leaf, or a value stored in memory.
    fn loaded(&self, id: Id) -> bool {
        self.is_leaf(id) || self.in_memory[id.index()]
    }

    /// Whether `id`'s value is loaded at each use (a literal, an argument, a sine or cosine).
    fn is_leaf(&self, id: Id) -> bool {
        matches!(
            self.lowering.graph.node(id),
            Node::Const(_) | Node::Symbol(_) | Node::Sin(_) | Node::Cos(_)
        )
    }

    fn constant(&mut self, bits: u64) -> Value {
        let slots = &mut *self.constant_slots;
        let index = *self.constant_index.entry(bits).or_insert_with(|| {
            slots.push(f64::from_bits(bits));
            slots.len() - 1
        });
        let flags = MemFlagsData::trusted().with_readonly();
        self.builder
            .ins()
            .load(types::F64, flags, self.constants, (8 * index) as i32)
    }

    /// One node as one instruction: scalar, or on lanes (`lanes`: this
    /// pass's two of them, its operands read with [`State::lane_value`]).
    fn emit(&mut self, id: Id, lanes: bool) -> Value {
        let graph = self.lowering.graph;
        let node = graph.node(id);
        if !matches!(node, Node::Symbol(_)) {
            self.lowered.instructions += 1;
        }
        match node {
            Node::Add(a, b) => match (self.product(b), self.product(a)) {
                (Some((x, y)), _) => self.fma([x, y, a], [false, false], lanes),
                (None, Some((x, y))) => self.fma([x, y, b], [false, false], lanes),
                (None, None) => {
                    let [a, b] = self.operands(self.loaded_last(a, b), lanes);
                    self.builder.ins().fadd(a, b)
                }
            },
            Node::Sub(a, b) => match (self.product(b), self.product(a)) {
                (Some((x, y)), _) => self.fma([x, y, a], [true, false], lanes),
                (None, Some((x, y))) => self.fma([x, y, b], [false, true], lanes),
                (None, None) => {
                    let [a, b] = self.operands([a, b], lanes);
                    self.builder.ins().fsub(a, b)
                }
            },
            Node::Mul(a, b) => {
                let [a, b] = self.operands(self.loaded_last(a, b), lanes);
                self.builder.ins().fmul(a, b)
            }
            Node::Div(a, b) => {
                let [a, b] = self.operands([a, b], lanes);
                self.builder.ins().fdiv(a, b)
            }
            Node::Neg(a) => {
                let [a] = self.operands([a], lanes);
                self.builder.ins().fneg(a)
            }
            Node::Sign(a) if lanes => {
                let [a] = self.operands([a], lanes);
                self.lane_sign(a)
            }
            Node::Sign(a) => self.sign(a),
            Node::Const(bits) if !lanes => self.constant(bits),
            Node::Symbol(s) if !lanes => self.symbol(s as usize),
            // `trig` gave every reached sine and cosine its value first,
            // `lane_value` loads what is on lanes without a seed's help.
            Node::Const(_) | Node::Symbol(_) | Node::Sin(_) | Node::Cos(_) => {
                if lanes {
                    self.pair([f64::NAN, f64::NAN])
                } else {
                    self.builder.ins().f64const(f64::NAN)
                }
            }
        }
    }

    /// [`State::values_of`] or [`State::lane_values_of`], as `lanes` says.
    fn operands<const K: usize>(&mut self, ids: [Id; K], lanes: bool) -> [Value; K] {
        if lanes {
            self.lane_values_of(ids)
        } else {
            self.values_of(ids)
        }
    }

    /// sgn(x) with sgn(0) = 0 and NaN kept: 1 above zero, -1 below, else x * 0.
    fn sign(&mut self, a: Id) -> Value {
        use cranelift_codegen::ir::condcodes::FloatCC;
        let x = self.value(a);
        let zero = self.builder.ins().f64const(0.0);
        let one = self.builder.ins().f64const(1.0);
        let minus_one = self.builder.ins().f64const(-1.0);
        let at_zero = self.builder.ins().fmul(x, zero);
        let below = self.builder.ins().fcmp(FloatCC::LessThan, x, zero);
        let low = self.builder.ins().select(below, minus_one, at_zero);
        let above = self.builder.ins().fcmp(FloatCC::GreaterThan, x, zero);
        self.builder.ins().select(above, one, low)
    }

    /// `±x y ± c` as one fused multiply-add (negation is exact).
    fn fma(&mut self, xyc: [Id; 3], [negate_x, negate_c]: [bool; 2], lanes: bool) -> Value {
        self.lowered.fused += 1;
        let [mut x, y, mut c] = self.operands(xyc, lanes);
        if negate_x {
            x = self.builder.ins().fneg(x);
        }
        if negate_c {
            c = self.builder.ins().fneg(c);
        }
        self.builder.ins().fma(x, y, c)
    }

    /// The vector (a, b) from the constant table.
    fn pair(&mut self, numbers: [f64; 2]) -> Value {
        let mut pool = Pool {
            table: &mut *self.constant_slots,
            index: &mut self.pair_index,
            base: self.constants,
        };
        pool.pair(self.builder, numbers)
    }

    /// This pass's two lanes of `id`, emitting it on first use; a node on
    /// none is the same in every lane ([`State::splat`]).
    fn lane_value(&mut self, id: Id) -> Value {
        if !self.on_lanes[id.index()] {
            return self.splat(id);
        }
        match self.lowering.graph.node(id) {
            Node::Symbol(s) => return self.lane_symbol(s as usize),
            Node::Sin(_) | Node::Cos(_) => {
                if let Some(value) = self.trig_value(id, types::F64X2) {
                    return value;
                }
            }
            _ => {}
        }
        if let Some(value) = self.lanes[id.index()] {
            return value;
        }
        self.lowered.on_lanes += 1;
        let value = self.emit(id, true);
        self.lanes[id.index()] = Some(value);
        value
    }

    /// A symbol on lanes, this pass's two of them: an argument's entry of
    /// two states (on states), or a lane seed, 1 in its lane and 0 in the
    /// others, from the constant table.
    fn lane_symbol(&mut self, s: usize) -> Value {
        let lane = match self.lowering.graph.symbols()[s].source {
            SymbolSource::Lane { lane } => lane,
            SymbolSource::Input { vector, index } => {
                let Some(argument) = self.lowering.arguments.iter().position(|&a| a == vector)
                else {
                    return self.pair([f64::NAN, f64::NAN]);
                };
                let pointer = self.arguments[argument.min(2)];
                let offset = 8 * (STATES * index + 2 * self.half);
                let flags = MemFlagsData::trusted().with_readonly();
                return self
                    .builder
                    .ins()
                    .load(types::F64X2, flags, pointer, offset as i32);
            }
            SymbolSource::Parameter => usize::MAX,
        };
        let at = |k: usize| if lane == 2 * self.half + k { 1.0 } else { 0.0 };
        self.pair([at(0), at(1)])
    }

    /// A scalar node in both lanes of a vector: a literal from the
    /// constant table, anything else splat where it is read.
    fn splat(&mut self, id: Id) -> Value {
        if let Node::Const(bits) = self.lowering.graph.node(id) {
            let c = f64::from_bits(bits);
            return self.pair([c, c]);
        }
        if let (true, Some(offset), Some(base)) = (
            self.in_memory[id.index()],
            self.memory[id.index()],
            self.memory_base,
        ) {
            let flags = MemFlagsData::trusted();
            return self.builder.ins().load(types::F64X2, flags, base, offset);
        }
        let value = self.value(id);
        self.builder.ins().splat(types::F64X2, value)
    }

    /// [`State::values_of`] on lanes: the computed operands first.
    fn lane_values_of<const K: usize>(&mut self, ids: [Id; K]) -> [Value; K] {
        for &id in &ids {
            if !self.loaded(id) {
                self.lane_value(id);
            }
        }
        ids.map(|id| self.lane_value(id))
    }

    /// [`State::sign`] of each of two lanes.
    fn lane_sign(&mut self, x: Value) -> Value {
        use cranelift_codegen::ir::condcodes::FloatCC;
        let zero = self.pair([0.0, 0.0]);
        let one = self.pair([1.0, 1.0]);
        let minus_one = self.pair([-1.0, -1.0]);
        let at_zero = self.builder.ins().fmul(x, zero);
        // A compare gives integer lanes of all ones or zeros; as f64 lanes,
        // the mask bitselect takes.
        let mask = |state: &mut Self, cc: FloatCC| {
            let bits = state.builder.ins().fcmp(cc, x, zero);
            state
                .builder
                .ins()
                .bitcast(types::F64X2, MemFlagsData::new(), bits)
        };
        let below = mask(self, FloatCC::LessThan);
        let low = self.builder.ins().bitselect(below, minus_one, at_zero);
        let above = mask(self, FloatCC::GreaterThan);
        self.builder.ins().bitselect(above, one, low)
    }

    fn symbol(&mut self, s: usize) -> Value {
        let graph = self.lowering.graph;
        let place = match graph.symbols()[s].source {
            SymbolSource::Input { vector, index } => self
                .lowering
                .arguments
                .iter()
                .position(|&a| a == vector)
                .map(|v| (v, index)),
            SymbolSource::Parameter | SymbolSource::Lane { .. } => None,
        };
        match place {
            Some((vector, index)) => {
                let flags = MemFlagsData::trusted().with_readonly();
                let pointer = self.arguments[vector.min(2)];
                self.builder
                    .ins()
                    .load(types::F64, flags, pointer, (8 * index) as i32)
            }
            // A symbol the function does not take (a parameter symbol the
            // regressor differentiated away) has no value: NaN, which no
            // output of a well-formed function reaches.
            None => self.builder.ins().f64const(f64::NAN),
        }
    }
}
