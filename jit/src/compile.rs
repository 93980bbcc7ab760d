//! The compiler around the lowering: the host's instruction set, one
//! Cranelift function per generated function, finalized in one module.

use crate::code::{sin_cos, Code, Compiled, Declared};
use crate::error::Error;
use crate::lower::{lower, signature, sin_cos_signature, Lowered, Lowering, STATES};
use cranelift_codegen::settings::{self, Configurable};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{default_libcall_names, Linkage, Module};
use projdyn_codegen::chain::Chain;
use projdyn_codegen::derive::Derivation;
use projdyn_codegen::functions::Function;
use std::time::{Duration, Instant};

/// The name compiled code calls the batched sine and cosine by.
const SIN_COS: &str = "projdyn_jit_sin_cos";

/// The functions whose batch forms (four states a call, on lanes) a
/// loaded robot compiles beside them: those a generated module has.
pub const BATCHED: [Function; 3] = [
    Function::InverseDynamics,
    Function::ForwardDynamics,
    Function::Dynamics,
];

/// What compiling a robot took.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Compilation {
    /// Each function: its lowering's counts and its machine code's size in bytes.
    pub functions: Vec<(Function, Lowered, usize)>,
    /// Each batch form, likewise.
    pub batches: Vec<(Function, Lowered, usize)>,
    /// Cranelift's time, all functions.
    pub time: Duration,
    /// Whether multiply-adds were fused (the host has FMA).
    pub fused: bool,
}

/// Whether this host's CPU has fused multiply-add.
fn host_has_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("fma")
    }
    #[cfg(target_arch = "aarch64")]
    {
        true
    }
    #[cfg(not(any(target_arch = "x86_64", target_arch = "aarch64")))]
    {
        false
    }
}

fn module() -> Result<JITModule, Error> {
    let fail = |e: &dyn std::fmt::Display| Error::Compile {
        function: "(module)",
        message: e.to_string(),
    };
    let mut flags = settings::builder();
    let level = std::env::var("PROJDYN_JIT_OPT").unwrap_or_else(|_| "none".into());
    flags.set("opt_level", &level).map_err(|e| fail(&e))?;
    flags
        .set("use_colocated_libcalls", "false")
        .map_err(|e| fail(&e))?;
    flags.set("is_pic", "false").map_err(|e| fail(&e))?;
    // Cranelift's IR verifier checks what `lower` builds: on in debug
    // builds (every test), off in release, where it would only cost load time.
    let verify = if cfg!(debug_assertions) {
        "true"
    } else {
        "false"
    };
    flags.set("enable_verifier", verify).map_err(|e| fail(&e))?;
    let isa = cranelift_native::builder()
        .map_err(|e| fail(&e))?
        .finish(settings::Flags::new(flags))
        .map_err(|e| fail(&e))?;
    let mut builder = JITBuilder::with_isa(isa, default_libcall_names());
    builder.symbol(SIN_COS, sin_cos as *const u8);
    Ok(JITModule::new(builder))
}

/// A robot's compiled functions: the code, each function's entry, each
/// batch form's, the report.
pub type CompiledRobot = (
    Code,
    Vec<(Function, Compiled)>,
    Vec<(Function, Compiled)>,
    Compilation,
);

/// Compiles `functions` of `derivation` (those its stages built), and with
/// `batches` the batch forms of those of them in [`BATCHED`].
///
/// # Errors
/// A constant of a function that is not finite (the chain's numbers
/// overflow), or a failure of Cranelift.
pub fn compile(
    chain: &Chain,
    derivation: &Derivation,
    functions: &[Function],
    batches: bool,
) -> Result<CompiledRobot, Error> {
    let started = Instant::now();
    let mut module = module()?;
    let call_conv = module.isa().default_call_conv();
    let fuse = host_has_fma();
    let sin_cos_id = module
        .declare_function(SIN_COS, Linkage::Import, &sin_cos_signature(call_conv))
        .map_err(|e| Error::Compile {
            function: "(module)",
            message: e.to_string(),
        })?;
    let mut context = module.make_context();
    let mut builder_context = FunctionBuilderContext::new();
    let mut declared = Vec::new();
    let mut report = Compilation {
        fused: fuse,
        ..Compilation::default()
    };
    let n = chain.dof();
    let parameters = derivation
        .outputs
        .parameters
        .as_ref()
        .map_or((0, 0), |p| (p.standard.len(), p.base.columns.len()));
    let batched = functions.iter().filter(|f| batches && BATCHED.contains(f));
    let forms = functions.iter().map(|&f| (f, false));
    for (function, states) in forms.chain(batched.map(|&f| (f, true))) {
        // Two passes of two lanes each: an operation on four lanes is two
        // instructions (`lower`). A batch form has the lanes for its states.
        let outputs = if states {
            function
                .outputs(derivation)
                .map(|o| o.into_iter().map(Into::into).collect())
        } else {
            function.entries(derivation, 2)
        };
        let Some(outputs) = outputs else {
            continue;
        };
        let fail = |e: &dyn std::fmt::Display| Error::Compile {
            function: function.name(),
            message: e.to_string(),
        };
        let name = if states {
            format!("{}_batch", function.name())
        } else {
            function.name().to_string()
        };
        let id = module
            .declare_function(&name, Linkage::Local, &signature(call_conv))
            .map_err(|e| fail(&e))?;
        context.func.signature = signature(call_conv);
        let part_lengths: Vec<usize> = function
            .parts(n, parameters.0, parameters.1)
            .iter()
            .map(|p| p.len())
            .collect();
        let lowering = Lowering {
            graph: &derivation.graph,
            outputs: &outputs,
            arguments: function.arguments(),
            part_lengths: &part_lengths,
            fuse,
            states,
        };
        let frontend = module.isa().frontend_config();
        let (constants, lowered) = {
            let mut builder = FunctionBuilder::new(&mut context.func, &mut builder_context);
            let sin_cos_ref = module.declare_func_in_func(sin_cos_id, builder.func);
            let lowered = lower(&lowering, &mut builder, sin_cos_ref);
            builder.finalize(frontend);
            lowered
        };
        if let Some(bad) = constants.iter().find(|c| !c.is_finite()) {
            return Err(Error::Overflow {
                function: function.name(),
                value: *bad,
            });
        }
        // PROJDYN_JIT_DISASM=<function> prints that function's machine code
        // (Cranelift's disassembly) to stderr: where the time goes.
        let disasm = std::env::var("PROJDYN_JIT_DISASM").is_ok_and(|f| f == name);
        context.set_disasm(disasm);
        module
            .define_function(id, &mut context)
            .map_err(|e| fail(&e))?;
        if let (true, Some(code)) = (disasm, context.compiled_code()) {
            eprintln!("{}", code.vcode.as_deref().unwrap_or_default());
        }
        let size = context
            .compiled_code()
            .map_or(0, |code| code.code_buffer().len());
        module.clear_context(&mut context);
        let lanes = if states { STATES } else { 1 };
        if states {
            report.batches.push((function, lowered, size));
        } else {
            report.functions.push((function, lowered, size));
        }
        declared.push(Declared {
            function,
            id,
            constants,
            arguments: function.arguments().len(),
            dof: n,
            part_lengths,
            lanes,
        });
    }
    let (code, compiled) = crate::code::finalize(module, declared).map_err(|e| Error::Compile {
        function: "(module)",
        message: e.to_string(),
    })?;
    let (batches, functions) = compiled.into_iter().partition(|(_, c)| c.lanes() > 1);
    report.time = started.elapsed();
    Ok((code, functions, batches, report))
}
