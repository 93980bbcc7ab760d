//! Why the loaded models' lanes are two `f64` wide where the generated
//! code's are four: Cranelift's x86-64 back end lowers 128-bit vectors
//! only (BENCHMARKS.md, "Robots loaded at run time"). This test compiles
//! one multiply-add on each width for the host and fails the day a wider
//! one compiles, so that `lower.rs` can take four lanes then.

// A failed set-up is a failed test.
#![allow(missing_docs, clippy::unwrap_used)]
use cranelift_codegen::ir::{
    types, AbiParam, Function, InstBuilder, MemFlagsData, Signature, UserFuncName,
};
use cranelift_codegen::isa::CallConv;
use cranelift_codegen::settings::{self, Configurable};
use cranelift_codegen::Context;
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};

/// The machine code's size of `*p = x * (x + x) + x` on `ty` lanes, or
/// Cranelift's reason for not compiling it.
fn compiled(ty: types::Type) -> Result<usize, String> {
    let mut flags = settings::builder();
    flags.set("opt_level", "speed").unwrap();
    let isa = cranelift_native::builder()
        .unwrap()
        .finish(settings::Flags::new(flags))
        .unwrap();
    let mut sig = Signature::new(CallConv::SystemV);
    sig.params.push(AbiParam::new(types::I64));
    let mut func = Function::with_name_signature(UserFuncName::user(0, 0), sig);
    let mut fctx = FunctionBuilderContext::new();
    let mut b = FunctionBuilder::new(&mut func, &mut fctx);
    let block = b.create_block();
    b.append_block_params_for_function_params(block);
    b.switch_to_block(block);
    let p = b.block_params(block)[0];
    let flags = MemFlagsData::trusted();
    let x = b.ins().load(ty, flags, p, 0);
    let y = b.ins().fadd(x, x);
    let z = b.ins().fma(x, y, x);
    b.ins().store(flags, z, p, 0);
    b.ins().return_(&[]);
    b.seal_all_blocks();
    b.finalize(isa.frontend_config());
    let mut ctx = Context::for_function(func);
    let mut code = cranelift_codegen::control::ControlPlane::default();
    ctx.compile(&*isa, &mut code)
        .map(|c| c.code_buffer().len())
        .map_err(|e| format!("{:?}", e.inner))
}

#[test]
#[cfg(target_arch = "x86_64")]
fn cranelift_compiles_two_f64_lanes_on_x86_64_and_not_four() {
    assert!(compiled(types::F64X2).is_ok_and(|size| size > 0));
    for wide in [types::F64X4, types::F64X8] {
        let error = compiled(wide).expect_err("a wider vector compiled: widen the loaded lanes");
        assert!(error.contains("Unsupported"), "{wide}: {error}");
    }
}
