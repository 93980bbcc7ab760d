//! The crate's one module with `unsafe`: machine code compiled in memory,
//! called, and freed. Everything else forbids `unsafe`.
//!
//! Why calling it is sound:
//!
//! - every function compiled by [`crate::lower`] has the signature
//!   `extern "C" fn(a0, a1, a2: *const f64, parts: *const *mut f64, constants: *const f64)`,
//!   reads `lanes * dof` entries at each of its argument pointers, its
//!   constant table, and writes `lanes` times each part's entries at that
//!   part's pointer (`lanes` 1, or 4 for a batch form);
//!   [`Compiled::call`] checks the argument count, every argument's length
//!   and every part's length against what it was lowered with, before the
//!   call;
//! - the code is pure arithmetic on those pointers and the stack, plus one
//!   call of [`sin_cos`] (for angles past the runtime's trig limit): it does not unwind, allocate or keep a pointer;
//! - the memory it lives in is freed only when [`Code`] is dropped, which
//!   owns every function pointer: nothing can call it afterwards.

#![allow(unsafe_code)]

use cranelift_jit::JITModule;
use cranelift_module::FuncId;
use projdyn_codegen::functions::Function;

/// The signature of every compiled function.
type Entry = unsafe extern "C" fn(*const f64, *const f64, *const f64, *const *mut f64, *const f64);

/// The most parts a result has (`dynamics`: M, b, g, friction).
pub const MAX_PARTS: usize = 4;

/// One compiled function: its entry point, its constant table, the
/// lengths it reads and writes.
#[derive(Debug)]
pub struct Compiled {
    entry: Entry,
    constants: Vec<f64>,
    arguments: usize,
    dof: usize,
    part_lengths: Vec<usize>,
    lanes: usize,
}

/// One function declared in a module and defined by [`crate::lower::lower`].
#[derive(Debug)]
pub struct Declared {
    /// Which function.
    pub function: Function,
    /// Its id in the module.
    pub id: FuncId,
    /// Its constant table.
    pub constants: Vec<f64>,
    /// Its argument vectors' count.
    pub arguments: usize,
    /// Each argument vector's length.
    pub dof: usize,
    /// Entries of each part of its result.
    pub part_lengths: Vec<usize>,
    /// States a call: 1, or 4 for a batch form (its arguments and parts
    /// lane by lane, `lower::Lowering::states`).
    pub lanes: usize,
}

/// Finalizes `module`'s definitions and wraps each declared function.
///
/// # Errors
/// Cranelift's, if the module cannot be finalized.
pub fn finalize(
    mut module: JITModule,
    declared: Vec<Declared>,
) -> Result<(Code, Vec<(Function, Compiled)>), cranelift_module::ModuleError> {
    module.finalize_definitions()?;
    let compiled = declared
        .into_iter()
        .map(|declared| {
            let address = module.get_finalized_function(declared.id);
            // SAFETY: every declared function was defined by `lower`, whose
            // signature is `Entry`, and is now finalized; the module moves
            // into the `Code` its owner keeps beside these pointers.
            let entry = unsafe { std::mem::transmute::<*const u8, Entry>(address) };
            let compiled = Compiled {
                entry,
                constants: declared.constants,
                arguments: declared.arguments,
                dof: declared.dof,
                part_lengths: declared.part_lengths,
                lanes: declared.lanes,
            };
            (declared.function, compiled)
        })
        .collect();
    Ok((Code::new(module), compiled))
}

impl Compiled {
    /// Entries of each part of its result.
    pub fn part_lengths(&self) -> &[usize] {
        &self.part_lengths
    }

    /// States a call: 1, or 4 for a batch form.
    pub fn lanes(&self) -> usize {
        self.lanes
    }

    /// Runs it on `arguments`, writing each part of its result into the
    /// slice of `parts` of the same position. `None` (and nothing called)
    /// if the argument count, an argument's length, the part count or a
    /// part's length is not the function's.
    #[inline]
    pub fn call(&self, arguments: &[&[f64]], parts: &mut [&mut [f64]]) -> Option<()> {
        if arguments.len() != self.arguments
            || arguments.iter().any(|a| a.len() != self.lanes * self.dof)
            || parts.len() != self.part_lengths.len()
            || parts.len() > MAX_PARTS
            || parts
                .iter()
                .zip(&self.part_lengths)
                .any(|(p, &l)| p.len() != self.lanes * l)
        {
            return None;
        }
        // Unused argument pointers point at the first argument (never read).
        let first = arguments.first().map_or(std::ptr::null(), |a| a.as_ptr());
        let pointer = |k: usize| arguments.get(k).map_or(first, |a| a.as_ptr());
        let mut outputs = [std::ptr::null_mut(); MAX_PARTS];
        for (slot, part) in outputs.iter_mut().zip(parts.iter_mut()) {
            *slot = part.as_mut_ptr();
        }
        // SAFETY: every length the code reads or writes was checked above
        // against what it was lowered with (module docs); the constant
        // table is the one it was lowered with.
        unsafe {
            (self.entry)(
                pointer(0),
                pointer(1),
                pointer(2),
                outputs.as_ptr(),
                self.constants.as_ptr(),
            )
        };
        Some(())
    }
}

/// The compiled functions of one robot and the memory they live in.
pub struct Code {
    module: Option<JITModule>,
}

// SAFETY: after `finalize_definitions` the module is never used again but to
// free its memory in `drop`; the compiled code it holds is immutable and
// pure, so calling it from several threads at once is as safe as calling a
// Rust `fn(&[f64], &mut [f64])`.
unsafe impl Send for Code {}
// SAFETY: as for `Send`: nothing mutates the module through a shared reference.
unsafe impl Sync for Code {}
// SAFETY: `Compiled` holds a function pointer into immutable code and an owned table.
unsafe impl Send for Compiled {}
// SAFETY: as for `Send`.
unsafe impl Sync for Compiled {}

impl Code {
    /// Takes ownership of a module whose definitions are finalized.
    pub fn new(module: JITModule) -> Self {
        Code {
            module: Some(module),
        }
    }
}

impl Drop for Code {
    fn drop(&mut self) {
        if let Some(module) = self.module.take() {
            // SAFETY: `Code` is dropped only after every `Compiled` of this
            // module (the owner drops them first; see `crate::robot`), so no
            // pointer into the memory is called after it is freed.
            unsafe { module.free_memory() };
        }
    }
}

impl std::fmt::Debug for Code {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Code { .. }")
    }
}

/// The sines and cosines of `count` angles at `angles`, written to `sines`
/// and `cosines`: the runtime's batched `sin_cos` (the one the generated
/// code calls), four lanes at a time, on the runtime's CPU path (AVX2 and
/// FMA where the CPU has them). Compiled code takes its sines and cosines
/// inline (`crate::trig`) and calls this only when an angle is past the
/// runtime's limit or NaN, with three stack arrays of `count` entries.
///
/// # Safety
/// Each pointer addresses `count` valid `f64`s (compiled code passes its own
/// stack slots).
pub unsafe extern "C" fn sin_cos(
    angles: *const f64,
    count: usize,
    sines: *mut f64,
    cosines: *mut f64,
) {
    // SAFETY: the caller passes `count` entries at each pointer.
    let (x, s, c) = unsafe {
        (
            std::slice::from_raw_parts(angles, count),
            std::slice::from_raw_parts_mut(sines, count),
            std::slice::from_raw_parts_mut(cosines, count),
        )
    };
    #[cfg(all(target_arch = "x86_64", not(target_feature = "fma")))]
    if projdyn::fma::fused() {
        // SAFETY: `fused()` found AVX2 and FMA on this CPU, which is what
        // `sin_cos_fused` is compiled for.
        return unsafe { sin_cos_fused(x, s, c) };
    }
    sin_cos_lanes::<{ projdyn::fma::FUSED }>(x, s, c);
}

/// The fused path, compiled for AVX2 and FMA so that the runtime's
/// `sin_cos::<true, _>` (always inlined) runs its multiply-adds in hardware.
#[cfg(all(target_arch = "x86_64", not(target_feature = "fma")))]
#[target_feature(enable = "avx2,fma")]
unsafe fn sin_cos_fused(x: &[f64], s: &mut [f64], c: &mut [f64]) {
    sin_cos_lanes::<true>(x, s, c);
}

#[inline(always)]
fn sin_cos_lanes<const F: bool>(x: &[f64], s: &mut [f64], c: &mut [f64]) {
    // Eight angles at a time, in one fixed-size call the compiler unrolls
    // and vectorises (a robot has at most eight revolute joints in most
    // cases: one call); the last block repeats its last angle.
    let count = x.len().min(s.len()).min(c.len());
    for start in (0..count).step_by(8) {
        let block: [f64; 8] = std::array::from_fn(|lane| x[(start + lane).min(count - 1)]);
        let (sin8, cos8) = projdyn::trig::sin_cos::<F, 8>(block);
        let width = 8.min(count - start);
        s[start..start + width].copy_from_slice(&sin8[..width]);
        c[start..start + width].copy_from_slice(&cos8[..width]);
    }
}
