//! The runtime's batched sine and cosine (`projdyn::trig::sin_cos`) as
//! Cranelift IR, two angles per 128-bit vector, inline in the function that
//! needs them: the same reduction, the same fdlibm kernels, the same
//! multiply-adds, so an angle gets the bits the generated code gives it.
//!
//! ```text
//! x = (x0, x1)                       two angles per f64x2 (the last repeated if odd)
//! shifted = x 2/pi + 1.5 2^52        k = shifted - 1.5 2^52, k mod 4 in shifted's low bits
//! r = x - k PIO2_1 - k PIO2_1T       Cody and Waite
//! s, c = kernel_sin r, kernel_cos r  fdlibm's polynomials
//! odd k: swap s and c; the signs from bits 1 of k and of k + 1
//! ```
//!
//! Angles past `projdyn::trig::LIMIT` or NaN take the runtime's own
//! function instead (which goes to libm there), through a cold block: the
//! check is one compare per pair. Calling out for every function cost
//! about a third of the short functions' time (the call, the angles and
//! results through memory, a loop written for any count).

use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::{types, InstBuilder, MemFlagsData, StackSlot, Value};
use cranelift_frontend::FunctionBuilder;
use projdyn::trig::{COS, LIMIT, PIO2_1, PIO2_1T, SHIFTER, SIN};

/// Vector constants: each coefficient as a splat f64x2, loaded from the
/// function's constant table.
pub trait Constants {
    /// A value holding `c` in both lanes.
    fn splat(&mut self, builder: &mut FunctionBuilder, c: f64) -> Value;
}

/// `a b + c` in each lane, fused or not as the function's other sums are.
fn mul_add(b: &mut FunctionBuilder, fuse: bool, x: Value, y: Value, z: Value) -> Value {
    if fuse {
        b.ins().fma(x, y, z)
    } else {
        let p = b.ins().fmul(x, y);
        b.ins().fadd(p, z)
    }
}

/// `p[0] + z p[1] + z^2 p[2] + ... + z^5 p[5]`, grouped as the runtime's kernels group it.
fn polynomial<C: Constants>(
    b: &mut FunctionBuilder,
    k: &mut C,
    fuse: bool,
    p: &[f64; 6],
    [z, z2, z4]: [Value; 3],
) -> Value {
    let mut pair = |b: &mut FunctionBuilder, high: f64, low: f64| {
        let (high, low) = (k.splat(b, high), k.splat(b, low));
        mul_add(b, fuse, high, z, low)
    };
    let p01 = pair(b, p[1], p[0]);
    let p23 = pair(b, p[3], p[2]);
    let p45 = pair(b, p[5], p[4]);
    let low = mul_add(b, fuse, z2, p23, p01);
    mul_add(b, fuse, z4, p45, low)
}

/// `(sin x, cos x)` of both lanes of `x`, |x| <= LIMIT.
pub fn sin_cos_pair<C: Constants>(
    b: &mut FunctionBuilder,
    k: &mut C,
    fuse: bool,
    x: Value,
) -> (Value, Value) {
    let i64x2 = types::I64X2;
    let flags = MemFlagsData::new();
    let (two_over_pi, shifter) = (
        k.splat(b, core::f64::consts::FRAC_2_PI),
        k.splat(b, SHIFTER),
    );
    let shifted = mul_add(b, fuse, x, two_over_pi, shifter);
    let quadrant = b.ins().bitcast(i64x2, flags, shifted);
    let whole = b.ins().fsub(shifted, shifter);
    let minus_k = b.ins().fneg(whole);
    let (high, low) = (k.splat(b, PIO2_1), k.splat(b, PIO2_1T));
    let partial = mul_add(b, fuse, minus_k, high, x);
    let r = mul_add(b, fuse, minus_k, low, partial);
    let z = b.ins().fmul(r, r);
    let z2 = b.ins().fmul(z, z);
    let z4 = b.ins().fmul(z2, z2);
    // sin r = r + r z P(z)
    let p = polynomial(b, k, fuse, &SIN, [z, z2, z4]);
    let rz = b.ins().fmul(r, z);
    let s = mul_add(b, fuse, rz, p, r);
    // cos r = (1 - z/2) + (z^2 Q(z) + ((1 - (1 - z/2)) - z/2)), fdlibm's exact split
    let q = polynomial(b, k, fuse, &COS, [z, z2, z4]);
    let (half_c, one) = (k.splat(b, 0.5), k.splat(b, 1.0));
    let half = b.ins().fmul(half_c, z);
    let one_minus_half = b.ins().fsub(one, half);
    let lost = b.ins().fsub(one, one_minus_half);
    let lost = b.ins().fsub(lost, half);
    let tail = mul_add(b, fuse, z2, q, lost);
    let c = b.ins().fadd(one_minus_half, tail);
    // Rotate by k quarter turns: swap on odd k, signs from bit 1 of k and of k + 1.
    let lane = |b: &mut FunctionBuilder, v: i64| {
        let v = b.ins().iconst(types::I64, v);
        b.ins().splat(i64x2, v)
    };
    let (one_bit, two_bit) = (lane(b, 1), lane(b, 2));
    let odd = b.ins().band(quadrant, one_bit);
    let swap = b.ins().ineg(odd);
    let (s_bits, c_bits) = (
        b.ins().bitcast(i64x2, flags, s),
        b.ins().bitcast(i64x2, flags, c),
    );
    let sin_bits = b.ins().bitselect(swap, c_bits, s_bits);
    let cos_bits = b.ins().bitselect(swap, s_bits, c_bits);
    let sin_sign = b.ins().band(quadrant, two_bit);
    let sin_sign = b.ins().ishl_imm_u(sin_sign, 62);
    let next = b.ins().iadd(quadrant, one_bit);
    let cos_sign = b.ins().band(next, two_bit);
    let cos_sign = b.ins().ishl_imm_u(cos_sign, 62);
    let sin = b.ins().bxor(sin_bits, sin_sign);
    let cos = b.ins().bxor(cos_bits, cos_sign);
    (
        b.ins().bitcast(types::F64X2, flags, sin),
        b.ins().bitcast(types::F64X2, flags, cos),
    )
}

/// Where the sines and cosines go, and how the slow path is had.
pub struct Slots {
    /// The angles, for the slow path's call, a pair at a time.
    pub angles: StackSlot,
    /// The sines, in the angles' order and layout.
    pub sines: StackSlot,
    /// The cosines, likewise.
    pub cosines: StackSlot,
}

/// Scalar angles two to a vector, the last repeated if their count is odd.
pub fn pairs_of(b: &mut FunctionBuilder, angles: &[Value]) -> Vec<Value> {
    angles
        .chunks(2)
        .map(|pair| {
            let v = b.ins().scalar_to_vector(types::F64X2, pair[0]);
            b.ins().insertlane(v, pair[pair.len() - 1], 1)
        })
        .collect()
}

/// The sines and cosines of `pairs` of angles into `slots`, pair j at byte
/// 16 j: inline, or, if an angle is past LIMIT or NaN, through `slow`
/// (which calls the runtime on the `2 pairs.len()` angles this stored).
/// Leaves the builder in the block after both.
pub fn sin_cos_all<C: Constants>(
    b: &mut FunctionBuilder,
    k: &mut C,
    fuse: bool,
    pairs: &[Value],
    slots: &Slots,
    slow: impl FnOnce(&mut FunctionBuilder),
) {
    // Any lane past LIMIT or NaN (`ugt` is true for NaN) takes the cold block.
    let limit = k.splat(b, LIMIT);
    let mut bad: Option<Value> = None;
    for &pair in pairs {
        let magnitude = b.ins().fabs(pair);
        let out = b
            .ins()
            .fcmp(FloatCC::UnorderedOrGreaterThan, magnitude, limit);
        bad = Some(match bad {
            Some(previous) => b.ins().bor(previous, out),
            None => out,
        });
    }
    let Some(bad) = bad else {
        return;
    };
    let (fast, cold, after) = (b.create_block(), b.create_block(), b.create_block());
    b.set_cold_block(cold);
    let any = b.ins().vany_true(bad);
    b.ins().brif(any, cold, &[], fast, &[]);
    b.seal_block(fast);
    b.seal_block(cold);
    b.switch_to_block(fast);
    for (j, &pair) in pairs.iter().enumerate() {
        let (sin, cos) = sin_cos_pair(b, k, fuse, pair);
        let offset = (16 * j) as i32;
        b.ins().stack_store(types::I64, sin, slots.sines, offset);
        b.ins().stack_store(types::I64, cos, slots.cosines, offset);
    }
    b.ins().jump(after, &[]);
    b.switch_to_block(cold);
    for (j, &pair) in pairs.iter().enumerate() {
        b.ins()
            .stack_store(types::I64, pair, slots.angles, (16 * j) as i32);
    }
    slow(b);
    b.ins().jump(after, &[]);
    b.seal_block(after);
    b.switch_to_block(after);
}
