//! Rust source for a robot: one self-contained module body (no `mod`, no inner
//! attributes), deterministic, formatted by prettyplease.
//!
//! ```text
//! Derivation --function table (crate::functions)--> FunctionSpec per function
//!            --function::body--> statements --quote--> items --prettyplease--> source
//! ```
//!
//! The file holds the runtime contract check ([`contract`]), `DOF`,
//! `JOINT_NAMES`, the limits (`POSITION_LIMITS`, `VELOCITY_LIMITS`,
//! `EFFORT_LIMITS`), `FRICTION`, `GRAVITY`, the standard and base parameters
//! with their combinations, one function per entry of the function table
//! that the derivation built (kinematics, dynamics, forward dynamics and
//! M^-1, the derivatives, the regressors, the one-pass `dynamics` and
//! `kinematics`), and a unit struct implementing `projdyn::RobotModel`,
//! `LinearInParameters` and `CarriesPayload`, one method per function of
//! each trait (`trait_methods` writes them all). Adding a function is
//! adding an entry to the table and its Rust form here (`rust_form`).
//! `mod arm { include!("arm.rs"); }` compiles in any crate that depends on
//! `projdyn`: every runtime item the module names is
//! `projdyn::generated::<item>` (the nalgebra types too, whatever nalgebra
//! version the crate uses).
//!
//! A function whose body has multiply-adds or sines is two items: the body,
//! a `Body` type (`NameBody`, generic over the CPU path `F`), and the public
//! `name`, one call of `run` (both `projdyn::fma`), which runs the body on
//! the CPU path of this process (compiled for AVX2 and FMA where the CPU has
//! them). The body's static `#[inline(always)]` call is inlined into the
//! AVX2 and FMA copy however long it is; a closure (which cannot be marked
//! so) LLVM leaves out of line once it is long, compiled without FMA, where
//! every fused step becomes a software routine: the derivatives of the
//! Panda, and the regressors of random chains from 9 joints on, did. The
//! generated code holds no `unsafe`: a crate with `#![forbid(unsafe_code)]`
//! can include it. The `Body` of inverse and forward dynamics calls their
//! body over values (`name_values::<F, f64>`), which their `*_batch`
//! chunk runs on four states (batch.rs) and their `*_f32` form on `f32`
//! (single.rs).

mod batch;
pub mod contract;
pub mod function;
pub mod names;
mod single;

use crate::chain::Chain;
use crate::derive::{Derivation, ParameterOutputs, Stages};
use crate::functions::{Entry, Function, Trait};
use crate::graph::count::OpCounts;
use crate::graph::Id;
use function::Shape;
use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use std::collections::HashSet;

/// One generated function, before it becomes tokens: its entry of the
/// function table, its result's Rust form and nodes, and how to schedule
/// and wrap its body ([`FunctionSpec::new`] sets the defaults).
#[derive(Clone)]
struct FunctionSpec {
    function: Function,
    name: &'static str,
    arguments: &'static [&'static str],
    returns: TokenStream,
    outputs: Vec<Id>,
    /// The result's entries: `outputs`, or lanes of them for a function
    /// whose tangents run on lanes ([`FunctionSpec::on_lanes`]).
    entries: Vec<Entry>,
    shape: Shape,
    /// Nodes to compute before the rest (with what they need), so that a
    /// latency-bound chain starts early; the rest follow in graph order.
    first: Vec<Id>,
}

impl FunctionSpec {
    /// `function`'s spec with the defaults: graph order, a short body.
    fn new(function: Function, outputs: Vec<Id>, returns: TokenStream, shape: Shape) -> Self {
        FunctionSpec {
            function,
            name: function.name(),
            arguments: function.arguments(),
            returns,
            entries: outputs.iter().copied().map(Entry::from).collect(),
            outputs,
            shape,
            first: vec![],
        }
    }

    /// Computes `nodes` (with what they need) before the rest.
    fn first(mut self, nodes: Vec<Id>) -> Self {
        self.first = nodes;
        self
    }

    /// Its result from `entries` ([`Function::entries`]).
    fn with_entries(mut self, entries: Vec<Entry>) -> Self {
        self.outputs = entries.iter().map(|e| e.node).collect();
        self.entries = entries;
        self
    }

    /// The trait whose method of the same name calls it.
    fn method_of(&self) -> Trait {
        self.function.method_of()
    }
}

/// The operation count of each generated function, in emission order.
pub type FunctionCounts = Vec<(&'static str, OpCounts)>;

/// How a function's result is written in Rust: its return type and the
/// shape its outputs are built into.
fn rust_form(function: Function, n: usize) -> (TokenStream, Shape) {
    let square = || Shape::Columns { rows: n };
    match function {
        Function::ForwardKinematics => (quote!(Matrix4<f64>), Shape::Matrix4),
        Function::Jacobian | Function::JacobianDerivative => {
            (quote!(SMatrix<f64, 6, DOF>), Shape::Columns { rows: 6 })
        }
        Function::JacobianDotQd => (quote!(Vector6<f64>), Shape::Vector6),
        Function::MassMatrix | Function::MassMatrixInverse => {
            (quote!(SMatrix<f64, DOF, DOF>), square())
        }
        Function::Coriolis
        | Function::Gravity
        | Function::Friction
        | Function::InverseDynamics
        | Function::ForwardDynamics => (quote!(SVector<f64, DOF>), Shape::Vector),
        Function::Dynamics => (
            quote!(projdyn::generated::Dynamics<DOF>),
            Shape::Struct {
                path: "projdyn::generated::Dynamics",
                fields: vec![
                    ("mass_matrix", square(), n * n),
                    ("coriolis", Shape::Vector, n),
                    ("gravity", Shape::Vector, n),
                    ("friction", Shape::Vector, n),
                ],
            },
        ),
        Function::Kinematics => (
            quote!(projdyn::generated::Kinematics<DOF>),
            Shape::Struct {
                path: "projdyn::generated::Kinematics",
                fields: vec![
                    ("pose", Shape::Matrix4, 16),
                    ("jacobian", Shape::Columns { rows: 6 }, 6 * n),
                    ("jacobian_dot_qd", Shape::Vector6, 6),
                ],
            },
        ),
        Function::InverseDynamicsDerivatives => (
            quote!((SMatrix<f64, DOF, DOF>, SMatrix<f64, DOF, DOF>)),
            Shape::Tuple(vec![(square(), n * n), (square(), n * n)]),
        ),
        Function::ForwardDynamicsDerivatives => (
            quote!((
                SMatrix<f64, DOF, DOF>,
                SMatrix<f64, DOF, DOF>,
                SMatrix<f64, DOF, DOF>
            )),
            Shape::Call {
                function: "projdyn::generated::forward_from_inverse::<F, DOF>",
                argument: Box::new(Shape::Tuple(vec![
                    (square(), n * n),
                    (square(), n * n),
                    (square(), n * n),
                ])),
            },
        ),
        Function::Regressor => (
            quote!(SMatrix<f64, DOF, STANDARD_PARAMETER_COUNT>),
            square(),
        ),
        Function::BaseRegressor => (quote!(SMatrix<f64, DOF, BASE_PARAMETER_COUNT>), square()),
        Function::PayloadRegressor => (quote!(SMatrix<f64, DOF, 10>), square()),
    }
}

/// The specs of every function the derivation built, in emission order.
fn function_specs(derivation: &Derivation) -> Vec<FunctionSpec> {
    let n = derivation.inputs.q.len();
    Function::ALL
        .into_iter()
        .filter_map(|function| {
            let outputs = function.outputs(derivation)?;
            let (returns, shape) = rust_form(function, n);
            let spec = FunctionSpec::new(function, outputs, returns, shape)
                .with_entries(function.entries(derivation, 1)?);
            Some(match function {
                // The factorisation is a chain of dependent divisions: started
                // first, the derivatives' independent arithmetic overlaps it
                // (0.77 us against 1.19 us in graph order, on the Panda).
                Function::ForwardDynamicsDerivatives => {
                    spec.first(Function::MassMatrixInverse.outputs(derivation)?)
                }
                _ => spec,
            })
        })
        .collect()
}

/// The first function whose outputs reach a constant that is not finite
/// (a product of huge numbers folded to infinity), if any.
pub fn non_finite_function(derivation: &Derivation) -> Option<&'static str> {
    let graph = &derivation.graph;
    function_specs(derivation).into_iter().find_map(|spec| {
        let reachable = graph.reachable(&spec.outputs);
        let bad = graph.nodes().iter().zip(&reachable).any(|(node, &needed)| {
            needed && matches!(node, crate::graph::Node::Const(bits) if !f64::from_bits(*bits).is_finite())
        });
        bad.then_some(spec.name)
    })
}

fn doc_lines(lines: &[String]) -> TokenStream {
    let attributes = lines.iter().map(|line| {
        let line = if line.is_empty() {
            String::new()
        } else {
            format!(" {line}")
        };
        quote!(#[doc = #line])
    });
    quote!(#(#attributes)*)
}

fn function_tokens(
    spec: &FunctionSpec,
    derivation: &Derivation,
    chain: &Chain,
) -> Result<(TokenStream, OpCounts), syn::Error> {
    let (counts, on_lanes) = derivation.graph.count_split(&spec.outputs);
    let (block, body) = match batch::scalar_block(spec.function) {
        // A batched function's body is the one it shares with its batch
        // (batch.rs), run on `f64`: it reads every argument, and the path.
        Some(call) => {
            let body = function::Body {
                source: String::new(),
                used_arguments: spec.arguments.iter().copied().collect(),
                generic: true,
                lanes: false,
                reads_path: true,
            };
            (syn::parse2::<syn::Block>(call)?, body)
        }
        None => {
            let graph = &derivation.graph;
            let body = function::body_of_entries(graph, &spec.entries, &spec.first, &spec.shape);
            (syn::parse_str(&format!("{{\n{}\n}}", body.source))?, body)
        }
    };
    let docs = doc_lines(&[
        spec.function.summary().to_string(),
        String::new(),
        format!(
            "Robot `{}` from `{}`, by {}.",
            chain.name,
            chain.source,
            spec.function.algorithm()
        ),
        if on_lanes.total() == 0 {
            format!("Operations: {counts}.")
        } else {
            format!(
                "Operations: {counts}; of them {on_lanes} on 4 lanes, each lane {}.",
                spec.function.lane_meaning()
            )
        },
        String::new(),
        "Generated by projdyn-codegen; do not edit.".to_string(),
    ]);
    let signature = Signature {
        spec,
        used: &body.used_arguments,
        reads_path: body.reads_path,
    };
    let tokens = if body.generic {
        dispatched_function(&docs, &signature, &block)
    } else {
        plain_function(&docs, &signature, &block)
    };
    Ok((tokens, counts))
}

/// The public function, which runs the body on this process's CPU path
/// through `projdyn::fma::run`, and the body as a `projdyn::fma::Body` type,
/// generic over that path: inlined into its AVX2 and FMA copy however long
/// it is (the module's doc).
fn dispatched_function(
    docs: &TokenStream,
    signature: &Signature,
    block: &syn::Block,
) -> TokenStream {
    let (name, returns) = (signature.name(), &signature.spec.returns);
    let body_type = format_ident!("{}Body", names::type_name(signature.spec.name));
    let body_doc = format!(
        " The body of [`{}`], its multiply-adds fused when `F`.",
        signature.spec.name
    );
    let parameters = signature.parameters(false);
    let arguments = signature.arguments();
    let argument_types: Vec<TokenStream> = arguments
        .iter()
        .map(|_| quote!(&'a SVector<f64, DOF>))
        .collect();
    let pattern = signature
        .spec
        .arguments
        .iter()
        .map(|a| names::binding(a, signature.used.contains(a)));
    let allow = allow_literals();
    // The proof of the CPU path, which the lanes' seeds and filled
    // constants take.
    let path = names::binding("path", signature.reads_path);
    quote! {
        #docs
        #[must_use]
        pub fn #name(#(#parameters),*) -> #returns {
            projdyn::generated::run::<#body_type, _>((#(#arguments,)*))
        }

        #[doc = #body_doc]
        struct #body_type;

        impl<'a> projdyn::generated::Body<(#(#argument_types,)*)> for #body_type {
            type Output = #returns;

            #allow
            #[inline(always)]
            fn run<const F: bool>((#(#pattern,)*): (#(#argument_types,)*), #path: projdyn::generated::Path<F>) -> #returns #block
        }
    }
}

/// A generated function's name, parameters and return type.
struct Signature<'a> {
    spec: &'a FunctionSpec,
    /// The arguments its body reads; the others are named `_q` in the body.
    used: &'a HashSet<&'static str>,
    /// Whether its body reads `path` (a lane seed, a constant filled into a value).
    reads_path: bool,
}

impl Signature<'_> {
    fn name(&self) -> proc_macro2::Ident {
        format_ident!("{}", self.spec.name)
    }

    fn parameters(&self, underscore_unused: bool) -> Vec<TokenStream> {
        self.spec
            .arguments
            .iter()
            .map(|argument| {
                let name =
                    names::binding(argument, !underscore_unused || self.used.contains(argument));
                quote!(#name: &SVector<f64, DOF>)
            })
            .collect()
    }

    fn arguments(&self) -> Vec<proc_macro2::Ident> {
        self.spec
            .arguments
            .iter()
            .map(|a| format_ident!("{a}"))
            .collect()
    }
}

/// Literals keep every digit the graph computed.
fn allow_literals() -> TokenStream {
    quote!(#[allow(clippy::approx_constant, clippy::excessive_precision)])
}

/// A body with nothing that depends on the CPU path: one function.
fn plain_function(docs: &TokenStream, signature: &Signature, block: &syn::Block) -> TokenStream {
    let (name, returns) = (signature.name(), &signature.spec.returns);
    let parameters = signature.parameters(true);
    let allow = allow_literals();
    quote! {
        #docs
        #allow
        #[must_use]
        pub fn #name(#(#parameters),*) -> #returns #block
    }
}

/// The unit struct implementing `projdyn::RobotModel`: the constants, and
/// one method per generated function (each spec is a trait method of the
/// same name and signature), calling it.
fn model_impl(chain: &Chain, specs: &[FunctionSpec]) -> TokenStream {
    let methods = trait_methods(specs, Trait::Robot);
    let name = &chain.name;
    let ty = format_ident!("{}", names::type_name(name));
    let doc = format!(" The `{name}` robot as a [`projdyn::RobotModel`]: every method calls the generated function of the same name.");
    quote! {
        #[doc = #doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct #ty;

        impl projdyn::generated::RobotModel<DOF> for #ty {
            fn name(&self) -> &str { #name }
            fn joint_names(&self) -> [&str; DOF] { JOINT_NAMES }
            #(#methods)*
            fn position_limits(&self) -> [(f64, f64); DOF] { POSITION_LIMITS }
            fn velocity_limits(&self) -> [f64; DOF] { VELOCITY_LIMITS }
            fn effort_limits(&self) -> [f64; DOF] { EFFORT_LIMITS }
            fn friction_parameters(&self) -> [projdyn::generated::JointFriction; DOF] { FRICTION }
        }
    }
}

/// One method per spec of trait `which`, calling the function of its name.
fn trait_methods(specs: &[FunctionSpec], which: Trait) -> Vec<TokenStream> {
    specs
        .iter()
        .filter(|spec| spec.method_of() == which)
        .map(|spec| {
            let name = format_ident!("{}", spec.name);
            let returns = &spec.returns;
            let arguments: Vec<_> = spec.arguments.iter().map(|a| format_ident!("{a}")).collect();
            quote! {
                fn #name(&self, #(#arguments: &SVector<f64, DOF>),*) -> #returns { #name(#(#arguments),*) }
            }
        })
        .collect()
}

/// `projdyn::parameters::LinearInParameters` for the unit struct.
fn parameters_impl(chain: &Chain, specs: &[FunctionSpec]) -> TokenStream {
    let ty = format_ident!("{}", names::type_name(&chain.name));
    let methods = trait_methods(specs, Trait::Parameters);
    quote! {
        impl projdyn::generated::LinearInParameters<DOF, STANDARD_PARAMETER_COUNT, BASE_PARAMETER_COUNT> for #ty {
            fn standard_parameter_names(&self) -> [&str; STANDARD_PARAMETER_COUNT] { STANDARD_PARAMETER_NAMES }
            fn standard_parameters(&self) -> [f64; STANDARD_PARAMETER_COUNT] { STANDARD_PARAMETERS }
            fn base_parameter_names(&self) -> [&str; BASE_PARAMETER_COUNT] { BASE_PARAMETER_NAMES }
            fn base_parameter_combinations(&self) -> [&[(usize, f64)]; BASE_PARAMETER_COUNT] { BASE_PARAMETER_COMBINATIONS }
            fn base_parameters(&self) -> [f64; BASE_PARAMETER_COUNT] { BASE_PARAMETERS }
            #(#methods)*
        }
    }
}

/// `projdyn::payload::CarriesPayload` for the unit struct, and `GRAVITY`.
fn payload_impl(chain: &Chain, specs: &[FunctionSpec]) -> TokenStream {
    let ty = format_ident!("{}", names::type_name(&chain.name));
    let methods = trait_methods(specs, Trait::Payload);
    let gravity = chain.gravity.map(|v| -> TokenStream {
        function::float_literal(v)
            .parse()
            .unwrap_or_else(|_| quote!(0.0))
    });
    let doc = format!(
        " The gravitational acceleration of `{}` in its base frame (m/s^2).",
        chain.name
    );
    let allow = allow_literals();
    quote! {
        #[doc = #doc]
        #allow
        pub const GRAVITY: [f64; 3] = [#(#gravity),*];

        impl projdyn::generated::CarriesPayload<DOF> for #ty {
            #(#methods)*
            fn gravity_acceleration(&self) -> projdyn::generated::Vector3<f64> { projdyn::generated::Vector3::from(GRAVITY) }
        }
    }
}

/// A coefficient as people read it: 12 significant digits.
fn readable(value: f64) -> String {
    let rounded: f64 = format!("{value:.11e}").parse().unwrap_or(value);
    format!("{rounded}")
}

/// One base parameter's combination, `ZZ1R = ZZ1 + Ia1 + 0.0081 M3`.
fn combination_text(name: &str, terms: &[(usize, f64)], standard: &[String]) -> String {
    if terms.len() == 1 {
        return name.to_string();
    }
    let mut text = format!("{name} = {}", standard[terms[0].0]);
    for &(k, c) in &terms[1..] {
        let (sign, magnitude) = if c < 0.0 { ("-", -c) } else { ("+", c) };
        let factor = match readable(magnitude).as_str() {
            "1" => String::new(),
            shown => format!("{shown} "),
        };
        text.push_str(&format!(" {sign} {factor}{}", standard[k]));
    }
    text
}

/// The standard and base parameters as constants: names, values, and each
/// base parameter's combination, as data and in the docs.
fn parameter_constants(chain: &Chain, parameters: &ParameterOutputs) -> TokenStream {
    let standard = crate::derive::regressor::standard_parameter_names(chain.dof());
    let base = &parameters.base;
    let base_names = base.names(&standard);
    let literal = |v: f64| -> TokenStream {
        function::float_literal(v)
            .parse()
            .unwrap_or_else(|_| quote!(0.0))
    };
    let (p, b) = (
        proc_macro2::Literal::usize_unsuffixed(standard.len()),
        proc_macro2::Literal::usize_unsuffixed(base_names.len()),
    );
    let standard_values = parameters.standard.iter().map(|&v| literal(v));
    let base_values = base.values.iter().map(|&v| literal(v));
    let combinations = base.combinations.iter().map(|terms| {
        let terms = terms.iter().map(|&(k, c)| {
            let (k, c) = (proc_macro2::Literal::usize_unsuffixed(k), literal(c));
            quote!((#k, #c))
        });
        quote!(&[#(#terms),*])
    });
    let name = &chain.name;
    let count_doc =
        format!(" Standard parameters of `{name}`: 14 per joint (`projdyn::parameters`).");
    let names_doc = format!(" Names of `{name}`'s standard parameters, joint by joint.");
    let values_doc = format!(
        " `{name}`'s standard parameters from its robot file, in `STANDARD_PARAMETER_NAMES` order."
    );
    let base_count_doc = format!(" Base parameters of `{name}`: the combinations of standard parameters its joint torques determine.");
    let mut base_names_doc = vec![
        format!(" Names of `{name}`'s base parameters; those marked `R` have others regrouped into them:"),
        String::new(),
        " ```text".to_string(),
    ];
    base_names_doc.extend(
        base.combinations
            .iter()
            .zip(&base_names)
            .map(|(terms, own)| format!(" {}", combination_text(own, terms, &standard))),
    );
    base_names_doc.push(" ```".to_string());
    let base_names_doc = base_names_doc.iter().map(|line| quote!(#[doc = #line]));
    let allow = allow_literals();
    quote! {
        #[doc = #count_doc]
        pub const STANDARD_PARAMETER_COUNT: usize = #p;

        #[doc = #names_doc]
        pub const STANDARD_PARAMETER_NAMES: [&str; STANDARD_PARAMETER_COUNT] = [#(#standard),*];

        #[doc = #values_doc]
        #allow
        pub const STANDARD_PARAMETERS: [f64; STANDARD_PARAMETER_COUNT] = [#(#standard_values),*];

        #[doc = #base_count_doc]
        pub const BASE_PARAMETER_COUNT: usize = #b;

        #(#base_names_doc)*
        pub const BASE_PARAMETER_NAMES: [&str; BASE_PARAMETER_COUNT] = [#(#base_names),*];

        /// Each base parameter as `(standard parameter index, coefficient)`
        /// terms, its own standard parameter first: the combinations
        /// listed at `BASE_PARAMETER_NAMES`, as data.
        #allow
        pub const BASE_PARAMETER_COMBINATIONS: [&[(usize, f64)]; BASE_PARAMETER_COUNT] = [#(#combinations),*];

        /// The base parameters of `STANDARD_PARAMETERS`.
        #allow
        pub const BASE_PARAMETERS: [f64; BASE_PARAMETER_COUNT] = [#(#base_values),*];
    }
}

/// A limit as a literal; an absent one is infinite.
fn limit_literal(value: Option<f64>, absent: TokenStream) -> TokenStream {
    match value {
        Some(v) => {
            let literal: TokenStream = function::float_literal(v).parse().unwrap_or(absent);
            literal
        }
        None => absent,
    }
}

/// `POSITION_LIMITS`, `VELOCITY_LIMITS` and `EFFORT_LIMITS`, from the robot file.
fn limit_constants(chain: &Chain) -> TokenStream {
    let infinite = quote!(f64::INFINITY);
    let position = chain.bodies.iter().map(|b| {
        let lower = limit_literal(b.limits.lower, quote!(f64::NEG_INFINITY));
        let upper = limit_literal(b.limits.upper, infinite.clone());
        quote!((#lower, #upper))
    });
    let velocity = chain
        .bodies
        .iter()
        .map(|b| limit_literal(b.limits.velocity, infinite.clone()));
    let effort = chain
        .bodies
        .iter()
        .map(|b| limit_literal(b.limits.effort, infinite.clone()));
    let name = &chain.name;
    let position_doc = format!(" Position limits (lower, upper) of `{name}` per joint, rad or m; infinite where the robot file gives none.");
    let velocity_doc =
        format!(" Speed limits of `{name}` per joint, rad/s or m/s; infinite where none is given.");
    let effort_doc = format!(
        " Torque or force limits of `{name}` per joint, N m or N; infinite where none is given."
    );
    let allow = allow_literals();
    quote! {
        #[doc = #position_doc]
        #allow
        pub const POSITION_LIMITS: [(f64, f64); DOF] = [#(#position),*];

        #[doc = #velocity_doc]
        #allow
        pub const VELOCITY_LIMITS: [f64; DOF] = [#(#velocity),*];

        #[doc = #effort_doc]
        #allow
        pub const EFFORT_LIMITS: [f64; DOF] = [#(#effort),*];
    }
}

/// `FRICTION`, each joint's friction parameters, as `friction` uses them.
fn friction_constant(chain: &Chain) -> TokenStream {
    let literal = |v: f64| -> TokenStream {
        function::float_literal(v)
            .parse()
            .unwrap_or_else(|_| quote!(0.0))
    };
    let joints = chain.bodies.iter().map(|b| {
        let f = &b.actuator.friction;
        let (viscous, coulomb, offset) =
            (literal(f.viscous), literal(f.coulomb), literal(f.offset));
        quote!(projdyn::generated::JointFriction::new(#viscous, #coulomb, #offset))
    });
    let doc = format!(
        " Friction parameters of `{}` per joint, `JointFriction::new(viscous, coulomb, offset)`: `friction(qd)` in numbers, for a simulator's stiction model.",
        chain.name
    );
    let allow = allow_literals();
    quote! {
        #[doc = #doc]
        #allow
        pub const FRICTION: [projdyn::generated::JointFriction; DOF] = [#(#joints),*];
    }
}

/// The generated module body of `chain` and each function's operation count.
///
/// # Errors
/// Only if the emitter produced text that is not Rust, which is a bug.
pub fn module_source(
    chain: &Chain,
    derivation: &Derivation,
) -> Result<(String, FunctionCounts), syn::Error> {
    let dof_literal = proc_macro2::Literal::usize_unsuffixed(chain.dof());
    let joint_names = chain.bodies.iter().map(|b| b.name.as_str());
    let dof_doc = format!(" Degrees of freedom of `{}`.", chain.name);
    let names_doc = format!(" Joint names of `{}`, base to tip.", chain.name);
    let check = contract::check();
    let mut items = vec![quote! {
        #check

        #[doc = #dof_doc]
        pub const DOF: usize = #dof_literal;

        #[doc = #names_doc]
        pub const JOINT_NAMES: [&str; DOF] = [#(#joint_names),*];
    }];
    items.push(limit_constants(chain));
    items.push(friction_constant(chain));
    let parameters = derivation.outputs.parameters.as_ref();
    if let Some(parameters) = parameters {
        items.push(parameter_constants(chain, parameters));
    }
    let mut counts = Vec::new();
    let specs = function_specs(derivation);
    for spec in &specs {
        let (tokens, count) = function_tokens(spec, derivation, chain)?;
        items.push(tokens);
        counts.push((spec.name, count));
        // The body over values comes with the batch form; the f32 form
        // runs the same body.
        if let Some(tokens) = batch::batch_tokens(spec.function, derivation, chain)? {
            items.push(tokens);
            items.extend(single::single_tokens(spec.function, chain));
        }
    }
    // A trait is implemented only where every one of its functions was
    // derived (a partial derivation emits its functions alone); the lanes
    // change only how the derivatives are computed.
    let lanes_aside = Stages {
        lanes: Stages::ALL.lanes,
        regressor_lanes: Stages::ALL.regressor_lanes,
        ..derivation.stages
    };
    if lanes_aside == Stages::ALL {
        items.push(model_impl(chain, &specs));
        items.push(batch::batched_impl(chain));
        items.push(single::single_precision_impl(chain));
    }
    if parameters.is_some() {
        items.push(parameters_impl(chain, &specs));
        items.push(payload_impl(chain, &specs));
    }
    let file: syn::File = syn::parse2(quote!(#(#items)*))?;
    let header = format!(
        "// Closed-form dynamics of `{}`, generated by projdyn-codegen from `{}`.\n// Do not edit: change the YAML file and rebuild.\n\n",
        chain.name, chain.source
    );
    // prettyplease puts items back to back; a blank line between them reads better.
    let body = prettyplease::unparse(&file).replace("\n}\n///", "\n}\n\n///");
    let body = body.replace(";\n///", ";\n\n///");
    Ok((header + &body, counts))
}
