//! Semantic checks and lowering of the syntax tree to the typed IR, one module per thing
//! checked:
//!
//! * [`names`] — the symbol table (duplicates, reserved names, resolution, "did you mean");
//! * [`expr`] — expressions (names, functions, types, parameter-only coefficients);
//! * [`decls`] — parameters, `check` clauses, DOFs and states;
//! * [`quantities`] — `let`s and contacts in dependency order (cycles), outputs;
//! * [`contact`] — contact patches (DOF pairs, annulus, stress polynomial);
//! * [`eqs`] — equations (mass, elements, Coulomb terms, forces, rates);
//! * [`elements`] — stiffness/damping blocks and beam elements;
//! * [`analysis`] — the `analysis { ... }` block;
//! * [`units`] — unit strings and the dimension algebra;
//! * [`dimensions`] — dimensional analysis of the lowered model (sums, functions, `let`s,
//!   equation terms, matrix entries, rates against the declared units).
//!
//! Every problem is pushed to the [`Ctxt`] with a span on the offending token, and checking goes
//! on so that all errors of a model text are reported together.

mod analysis;
mod contact;
mod decls;
pub(crate) mod dimensions;
mod elements;
mod eqs;
mod expr;
mod names;
mod quantities;
pub mod units;

use crate::ast::ModelDecl;
use crate::ctxt::Ctxt;
use crate::ir::{self, Ty};
use std::collections::HashMap;

/// The public spelling of an internal name, for messages (`x__3` → `x[3]`).
fn pn<T: std::fmt::Display + ?Sized>(x: &T) -> String {
    crate::ast::public_name(&x.to_string())
}

/// What a declared name is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Sym {
    Param(usize),
    Dof(usize),
    State(usize),
    Let(usize),
    Out(usize, usize),
}

impl Sym {
    fn describe(self) -> &'static str {
        match self {
            Sym::Param(_) => "a parameter",
            Sym::Dof(_) => "a second-order DOF",
            Sym::State(_) => "a first-order state",
            Sym::Let(_) => "a `let` quantity",
            Sym::Out(..) => "a contact output",
        }
    }
}

/// Where an expression occurs, which decides what it may refer to.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Scope {
    /// Anywhere in the equations.
    General,
    /// Inside a contact stress polynomial: `x` and `xdot` are the local variables.
    Stress,
}

struct Lower<'a> {
    cx: &'a Ctxt,
    decl: &'a ModelDecl,
    syms: HashMap<String, Sym>,
    /// Names declared more than once (reported once; follow-up errors suppressed).
    dups: Vec<String>,
    let_ty: Vec<Option<Ty>>,
    /// Conditions `validate()` checks beside the `check` clauses (a `sgnpow` exponent > 1).
    implicit_checks: std::cell::RefCell<Vec<ir::Check>>,
}

/// Lower the parsed model to the typed IR, recording every error in `cx`.
/// Returns `None` if any error was found.
pub fn lower(decl: &ModelDecl, cx: &Ctxt) -> Option<ir::Model> {
    let mut l = Lower {
        cx,
        decl,
        syms: HashMap::new(),
        dups: Vec::new(),
        let_ty: vec![None; decl.lets.len()],
        implicit_checks: Default::default(),
    };
    l.declare_names();
    l.run()
}

impl Lower<'_> {
    fn run(&mut self) -> Option<ir::Model> {
        let d = self.decl;
        let cx = self.cx;
        self.model_item();
        let params = self.params();
        let (order, lets, contacts) = self.quantities();
        let checks = self.checks();
        let dofs = self.dofs();
        let states = self.states();
        let eqs::Equations {
            mass,
            mut stiffness,
            mut damping,
            coulombs,
            forces,
            rates,
        } = self.equations();
        self.blocks(&mut stiffness, &mut damping);
        let mut beam_mass = ir::Matrix::default();
        self.beams(&mut stiffness, &mut damping, &mut beam_mass);
        let analysis = self.analysis();
        let mut checks = checks;
        checks.extend(self.implicit_checks.take());

        if cx.has_errors() {
            return None;
        }
        let lets: Vec<ir::Let> = lets.into_iter().collect::<Option<_>>()?;
        let contacts: Vec<ir::Contact> = contacts.into_iter().collect::<Option<_>>()?;
        let outputs = self.outputs(&lets, &contacts);
        let model = ir::Model {
            vis: d.vis.clone(),
            ident: d.ident.clone(),
            docs: d.docs.clone(),
            name: d.name.as_ref().map(|n| n.value()).unwrap_or_default(),
            defaults: d.defaults.as_ref().map(|n| n.value()),
            resolved_defaults: None,
            params,
            checks,
            dofs,
            states,
            lets,
            contacts,
            order,
            mass: mass.into_iter().collect::<Option<_>>()?,
            stiffness,
            damping,
            beam_mass,
            coulombs,
            forces,
            rates: rates.into_iter().collect::<Option<_>>()?,
            outputs,
            analysis,
            instances: Vec::new(),
        };
        self.dimensions(&model);
        (!cx.has_errors()).then_some(model)
    }

    /// The model item itself: a command-line name and at least one DOF or state.
    fn model_item(&self) {
        let d = self.decl;
        if d.name.is_none() {
            self.cx.error_spanned_by(
                &d.ident,
                format!(
                    "model `{}` has no command-line name; add `name = \"snake_case_name\";`",
                    d.ident
                ),
            );
        }
        if d.dofs.is_empty() && d.states.is_empty() {
            self.cx.error_spanned_by(
                &d.ident,
                "the model declares no DOFs (`dofs { ... }`) and no states (`states { ... }`)",
            );
        }
    }
}
