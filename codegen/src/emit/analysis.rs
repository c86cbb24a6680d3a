//! What a model tells the analyses: `fn analysis` (the `analysis { ... }` block as a
//! `&'static AnalysisInfo`) and `fn hint_sides` (both sides of every `hint` condition).

use super::expr::{dual_path, lit, Emitter};
use crate::ir::{TExpr, Ty};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

impl Emitter<'_> {
    /// The `&'static AnalysisInfo` of the model's `analysis { ... }` block.
    fn analysis_info(&self) -> TokenStream {
        let a = &self.m.analysis;
        let rt = quote!(::squeal_runtime);
        let opt = |t: Option<TokenStream>| match t {
            Some(t) => quote!(::core::option::Option::Some(#t)),
            None => quote!(::core::option::Option::None),
        };
        let axis = |x: &crate::ir::Axis| {
            let (n, a, b, c) = (&x.name, lit(x.start), lit(x.stop), x.count as usize);
            quote!(#rt::AxisDefault { name: #n, start: #a, stop: #b, count: #c })
        };
        let map = opt(a.map.as_ref().map(|[x, y]| {
            let (x, y) = (axis(x), axis(y));
            quote!([#x, #y])
        }));
        let sweep = opt(a.sweep.as_ref().map(axis));
        let signal = opt(a.signal.as_ref().map(|s| quote!(#s)));
        let columns = &a.columns;
        let pair = opt(a.pair.as_ref().map(|p| {
            let [i0, i1] = &p.instances;
            let ph = &p.phase;
            let load = match &p.load {
                Some(l) => quote!(::core::option::Option::Some(#l)),
                None => quote!(::core::option::Option::None),
            };
            quote!(#rt::PairRoles { instances: [#i0, #i1], phase: #ph, load: #load })
        }));
        let hints = a.hints.iter().map(|h| {
            let (l, r, msg) = (&h.lhs_text, &h.rhs_text, &h.msg);
            let op = h.op.as_str();
            quote!(#rt::Hint { lhs: #l, op: #op, rhs: #r, message: #msg },)
        });
        quote!({
            const INFO: #rt::AnalysisInfo = #rt::AnalysisInfo {
                map: #map,
                sweep: #sweep,
                signal: #signal,
                columns: &[#(#columns),*],
                pair: #pair,
                hints: &[#(#hints)*],
            };
            &INFO
        })
    }

    /// `fn analysis` and `fn hint_sides`.
    pub(crate) fn analysis_fns(&self) -> TokenStream {
        let m = self.m;
        let rt = quote!(::squeal_runtime);
        let dual = dual_path();
        let ns = 2 * m.n2() + m.n1();
        let params_ident = format_ident!("{}Params", m.ident);
        let analysis = self.analysis_info();
        let dpre = self.dyn_prelude(true);
        let n_hint_sides = 2 * m.analysis.hints.len();
        let hint_sides = m.analysis.hints.iter().enumerate().map(|(k, h)| {
            let side = |e: &TExpr| {
                let t = self.expr(e);
                match e.ty {
                    Ty::Const => quote!(D::from(#t)),
                    Ty::Dyn => quote!(#t),
                }
            };
            let (l, r) = (side(&h.lhs), side(&h.rhs));
            let (il, ir) = (2 * k, 2 * k + 1);
            quote!(out[#il] = #l; out[#ir] = #r;)
        });
        let lints = super::lints();
        quote! {
            fn analysis() -> &'static #rt::AnalysisInfo {
                #analysis
            }
            fn hint_sides(p: &Self::Params, regime: #rt::Regime, state: &[f64], out: &mut [f64]) {
                #lints
                fn __sides<D: #dual<Primitive = f64> + Copy>(
                    p: &#params_ident,
                    regime: #rt::Regime,
                    state: &[D],
                    out: &mut [D],
                ) {
                    #dpre
                    #(#hint_sides)*
                }
                assert_eq!(state.len(), #ns, "state must have N_STATE entries");
                assert_eq!(out.len(), #n_hint_sides, "hint buffer must have two entries per hint");
                __sides::<f64>(p, regime, state, out)
            }
        }
    }
}
