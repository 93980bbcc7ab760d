//! The `*_batch` form of a function, four states at a time
//! (`projdyn::batch` holds the loop, the layout and the length checks),
//! and the one body it shares with the scalar function: generic over its
//! values (`projdyn::generated::Value`), `f64` for one state and `Lanes`
//! for four, so the two round alike by construction.
//!
//! ```text
//! fn inverse_dynamics_values<const F: bool, V: Value<F>>(
//!     q, qd, qdd: [V; DOF], path) -> [V; DOF]          the body (function::values_body)
//! InverseDynamicsBody::run                           the scalar's: V = f64, entries into SVector
//! pub fn inverse_dynamics_batch(q, qd, qdd: &[[f64; DOF]], tau: &mut [[f64; DOF]])
//!     -> Result<(), projdyn::generated::Error>     one call of projdyn::generated::batch
//! struct InverseDynamicsChunk                      its Chunk: V = Lanes, four states a lane each
//! ```
//!
//! Batched: the functions a sampling or learning loop calls per state,
//! inverse and forward dynamics and `dynamics` (M, b, g and friction, each
//! state's a `projdyn::Dynamics`). The derivatives on lanes of states would
//! be their columns four times over (the long functions' code, 4x); their
//! own tangents already fill the lanes.
//!
//! The batch forms and their trait methods are `#[inline]`: compiled in the
//! crates that call them, not in the robot's own. A crate that never calls
//! them (the CLI, a controller) does not compile them: with the f32 forms
//! (single.rs, likewise), on the Panda, 118 KB of the module's 296 KB of
//! machine code; the robots crate builds in about half the time without
//! them (BENCHMARKS.md).

use super::{allow_literals, doc_lines, function, names};
use crate::chain::Chain;
use crate::derive::Derivation;
use crate::functions::Function;
use quote::{format_ident, quote};

/// A batched function's result slice: its name, one state's type, how
/// the chunk's entries of one state make one, and, if the scalar function
/// runs the body over values too, how its `entries` make its result.
struct ResultSlice {
    name: &'static str,
    state: proc_macro2::TokenStream,
    from_entries: proc_macro2::TokenStream,
    scalar: Option<proc_macro2::TokenStream>,
}

/// The result slice of each batched function.
fn result_of(function: Function) -> Option<ResultSlice> {
    let vector = |name| ResultSlice {
        name,
        state: quote!([f64; DOF]),
        from_entries: quote!(*entries),
        scalar: Some(quote!(SVector::from(entries))),
    };
    match function {
        Function::InverseDynamics => Some(vector("tau")),
        Function::ForwardDynamics => Some(vector("qdd")),
        // The scalar `dynamics` keeps a body of its own: its entries (70 on
        // the Panda) handed on as an array and then laid out as M, b, g and
        // friction made it 9 % slower than built in place (the array stays
        // in memory); inverse and forward dynamics (DOF entries) ran as
        // fast as before.
        Function::Dynamics => Some(ResultSlice {
            name: "dynamics",
            state: quote!(projdyn::generated::Dynamics<DOF>),
            from_entries: quote!(projdyn::generated::Dynamics::from_entries(entries)),
            scalar: None,
        }),
        _ => None,
    }
}

/// Whether `function`'s scalar form runs its body over values (and so may
/// run it on other value types: single.rs).
pub fn shares_body(function: Function) -> bool {
    result_of(function).is_some_and(|result| result.scalar.is_some())
}

/// The name of `function`'s body generic over values.
pub fn values_name(function: Function) -> proc_macro2::Ident {
    format_ident!("{}_values", function.name())
}

/// The block of the scalar function's `Body::run`, if it shares its
/// batch's body: that body on `f64`, each argument an array.
pub fn scalar_block(function: Function) -> Option<proc_macro2::TokenStream> {
    let scalar = result_of(function)?.scalar?;
    let values = values_name(function);
    let arguments = function.arguments().iter().map(|a| format_ident!("{a}"));
    Some(quote! {{
        let entries = #values::<F, f64>(#((*#arguments).into(),)* path);
        #scalar
    }})
}

/// `function`'s body generic over values: each argument `[V; DOF]`, the
/// result its entries.
fn values_function(
    function: Function,
    shared: bool,
    graph: &crate::graph::Graph,
    outputs: &[crate::graph::Id],
) -> Result<proc_macro2::TokenStream, syn::Error> {
    let body = function::values_body(graph, outputs, &[]);
    let block: syn::Block = syn::parse_str(&format!("{{\n{}\n}}", body.source))?;
    let parameters = function.arguments().iter().map(|a| {
        let name = names::binding(a, body.used_arguments.contains(a));
        quote!(#name: [V; DOF])
    });
    let path = names::binding("path", body.reads_path);
    let entries = proc_macro2::Literal::usize_unsuffixed(outputs.len());
    let name = values_name(function);
    let scalar = function.name();
    let doc = if shared {
        format!(" The body of [`{scalar}`] (one state, `V = f64`) and of [`{scalar}_batch`] (four, `V = Lanes<F>`), its multiply-adds fused when `F`: the result's entries.")
    } else {
        format!(" The body of [`{scalar}_batch`] (four states, `V = Lanes<F>`; [`{scalar}`]'s own, the same graph, builds its result in place), its multiply-adds fused when `F`: the result's entries.")
    };
    let allow = allow_literals();
    Ok(quote! {
        #[doc = #doc]
        #allow
        #[inline(always)]
        fn #name<const F: bool, V: projdyn::generated::Value<F>>(
            #(#parameters,)*
            #path: projdyn::generated::Path<F>,
        ) -> [V; #entries] #block
    })
}

/// The batch form of `function`, if it has one and the derivation built it.
pub fn batch_tokens(
    function: Function,
    derivation: &Derivation,
    chain: &Chain,
) -> Result<Option<proc_macro2::TokenStream>, syn::Error> {
    let (Some(result), Some(outputs)) = (result_of(function), function.outputs(derivation)) else {
        return Ok(None);
    };
    let ResultSlice {
        name: result,
        state,
        from_entries,
        scalar: shared,
    } = result;
    let entries = proc_macro2::Literal::usize_unsuffixed(outputs.len());
    let graph = &derivation.graph;
    let values_fn = values_function(function, shared.is_some(), graph, &outputs)?;
    let values = values_name(function);
    let scalar = function.name();
    let name = format_ident!("{scalar}_batch");
    let chunk = format_ident!("{}Chunk", names::type_name(scalar));
    let arguments = function.arguments();
    let count = proc_macro2::Literal::usize_unsuffixed(arguments.len());
    let argument_names: Vec<_> = arguments.iter().map(|a| format_ident!("{a}")).collect();
    let result_ident = format_ident!("{result}");
    let listed = arguments
        .iter()
        .map(|a| format!("`{a}[i]`"))
        .collect::<Vec<_>>()
        .join(", ");
    // Each argument's four states made lanes, one `Lanes` per joint.
    let columns = arguments.iter().map(|a| {
        let a = format_ident!("{a}");
        quote!(projdyn::generated::Lanes::columns(#a, path))
    });
    let docs = doc_lines(&[
        format!(
            "[`{scalar}`] of many states: `{result}[i]` from {listed}, four states at a time on SIMD lanes."
        ),
        String::new(),
        format!("Robot `{}` from `{}`.", chain.name, chain.source),
        format!(
            "Operations per four states: {}. Each state's result has the bits of [`{scalar}`]'s on the same CPU path.",
            graph.count(&outputs)
        ),
        String::new(),
        "# Errors".to_string(),
        format!(
            "`projdyn::Error::BatchLength` if a slice holds another count of states than `{}`; nothing is written then.",
            arguments.first().copied().unwrap_or(result)
        ),
        String::new(),
        "Generated by projdyn-codegen; do not edit.".to_string(),
    ]);
    let chunk_doc = format!(
        " The chunk of [`{scalar}_batch`]: [`{scalar}`]'s body on four states, each input's on lanes."
    );
    Ok(Some(quote! {
        #values_fn

        #docs
        #[inline]
        pub fn #name(
            #(#argument_names: &[[f64; DOF]],)*
            #result_ident: &mut [#state],
        ) -> Result<(), projdyn::generated::Error> {
            projdyn::generated::batch::<#chunk, DOF, #count, #entries>(
                ([#(#arguments),*], #result),
                [#(#argument_names),*],
                #result_ident,
            )
        }

        #[doc = #chunk_doc]
        struct #chunk;

        impl projdyn::generated::Chunk<DOF, #count, #entries> for #chunk {
            type Output = #state;

            #[inline(always)]
            fn output(entries: &[f64; #entries]) -> #state {
                #from_entries
            }

            #[inline(always)]
            fn chunk<const F: bool>(
                rows: [&[[f64; DOF]; projdyn::generated::WIDTH]; #count],
                path: projdyn::generated::Path<F>,
            ) -> [projdyn::generated::Lanes<F>; #entries] {
                let [#(#argument_names),*] = rows;
                #values(#(#columns,)* path)
            }
        }
    }))
}

/// The robot's unit struct as a `projdyn::generated::Batched`: each method
/// calls the batch function of the same name.
pub fn batched_impl(chain: &Chain) -> proc_macro2::TokenStream {
    let ty = format_ident!("{}", names::type_name(&chain.name));
    let doc = format!(
        " The `{}` robot's batch functions, for code generic over robots.",
        chain.name
    );
    quote! {
        #[doc = #doc]
        impl projdyn::generated::Batched<DOF> for #ty {
            #[inline]
            fn inverse_dynamics_batch(
                &self,
                q: &[[f64; DOF]],
                qd: &[[f64; DOF]],
                qdd: &[[f64; DOF]],
                tau: &mut [[f64; DOF]],
            ) -> Result<(), projdyn::generated::Error> {
                inverse_dynamics_batch(q, qd, qdd, tau)
            }

            #[inline]
            fn forward_dynamics_batch(
                &self,
                q: &[[f64; DOF]],
                qd: &[[f64; DOF]],
                tau: &[[f64; DOF]],
                qdd: &mut [[f64; DOF]],
            ) -> Result<(), projdyn::generated::Error> {
                forward_dynamics_batch(q, qd, tau, qdd)
            }

            #[inline]
            fn dynamics_batch(
                &self,
                q: &[[f64; DOF]],
                qd: &[[f64; DOF]],
                dynamics: &mut [projdyn::generated::Dynamics<DOF>],
            ) -> Result<(), projdyn::generated::Error> {
                dynamics_batch(q, qd, dynamics)
            }
        }
    }
}
