//! The crate's one module with `unsafe`: machine code compiled in memory,
//! called, and freed. Everything else forbids `unsafe`.
//!
//! Why calling it is sound:
//!
//! - every function compiled by [`crate::lower`] has the signature
//!   `extern "C" fn(inputs: *const f64, outputs: *mut f64, constants: *const f64)`
//!   and reads exactly `inputs` entries, its constant table, and writes
//!   exactly `outputs` entries; [`Compiled::call`] checks both slice lengths
//!   against the counts recorded when it was lowered, before the call;
//! - the code is pure arithmetic on those pointers and the stack, plus one
//!   call of [`sin_cos`]: it does not unwind, allocate or keep a pointer;
//! - the memory it lives in is freed only when [`Code`] is dropped, which
//!   owns every function pointer: nothing can call it afterwards.

#![allow(unsafe_code)]

use cranelift_jit::JITModule;
use cranelift_module::FuncId;
use projdyn_codegen::functions::Function;

/// The signature of every compiled function.
type Entry = unsafe extern "C" fn(*const f64, *mut f64, *const f64);

/// One compiled function: its entry point, its constant table, the lengths
/// it reads and writes.
#[derive(Debug)]
pub struct Compiled {
    entry: Entry,
    constants: Vec<f64>,
    inputs: usize,
    outputs: usize,
}

/// One function declared in a module and defined from [`crate::lower::lower`]:
/// its name in the table, its id, its constant table, the entries it reads
/// and writes.
pub type Declared = (Function, FuncId, Vec<f64>, usize, usize);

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
        .map(|(function, id, constants, inputs, outputs)| {
            let address = module.get_finalized_function(id);
            // SAFETY: every declared function was defined by `lower`, whose
            // signature is `Entry`, and is now finalized; the module moves
            // into the `Code` its owner keeps beside these pointers.
            let entry = unsafe { std::mem::transmute::<*const u8, Entry>(address) };
            let compiled = Compiled {
                entry,
                constants,
                inputs,
                outputs,
            };
            (function, compiled)
        })
        .collect();
    Ok((Code::new(module), compiled))
}

impl Compiled {
    /// Entries it reads.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// Entries it writes.
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// Runs it on `inputs`, writing `outputs`. `None` (and nothing called)
    /// if either slice has another length than the function's.
    pub fn call(&self, inputs: &[f64], outputs: &mut [f64]) -> Option<()> {
        if inputs.len() != self.inputs || outputs.len() != self.outputs {
            return None;
        }
        // SAFETY: the lengths match what the function reads and writes
        // (module docs); the constant table is the one it was lowered with.
        unsafe {
            (self.entry)(
                inputs.as_ptr(),
                outputs.as_mut_ptr(),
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
/// code calls), four lanes at a time. Compiled code calls it once per
/// function, with three stack arrays of `count` entries.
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
    // The plain path: this function is not compiled for FMA, where the
    // fused one would run its multiply-adds in software. Both paths agree
    // with libm to an ulp.
    for start in (0..count).step_by(4) {
        let chunk: [f64; 4] = std::array::from_fn(|lane| x[(start + lane).min(count - 1)]);
        let (sin4, cos4) = projdyn::trig::sin_cos::<false, 4>(chunk);
        let width = 4.min(count - start);
        s[start..start + width].copy_from_slice(&sin4[..width]);
        c[start..start + width].copy_from_slice(&cos4[..width]);
    }
}
