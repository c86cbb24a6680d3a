//! The symbol table: every declared name (parameter, DOF, state, `let`, contact output) with
//! duplicate and reserved-name errors, and name resolution with "did you mean" hints.

use super::pn;
use super::{Lower, Sym};
use crate::ir::FUNCS;
use proc_macro2::Ident;

fn join_names<'b>(names: impl Iterator<Item = &'b Ident>) -> String {
    names.map(pn).collect::<Vec<_>>().join(", ")
}

impl Lower<'_> {
    pub(super) fn declare(&mut self, id: &Ident, sym: Sym) {
        let name = id.to_string();
        if ["der", "sgnpow", "sum", "regime"].contains(&name.as_str())
            || FUNCS.iter().any(|(f, _)| *f == name)
        {
            self.cx.error_spanned_by(
                id,
                format!(
                    "`{name_p}` is a built-in function and cannot be used as a name",
                    name_p = pn(&name)
                ),
            );
            return;
        }
        if let Some(prev) = self.syms.get(&name) {
            self.cx.error_spanned_by(
                id,
                format!(
                    "duplicate name `{name_p}`: already declared as {}; every parameter, DOF, state, let and contact output needs its own name",
                    prev.describe()
                , name_p = pn(&name)),
            );
            self.dups.push(name);
            return;
        }
        self.syms.insert(name, sym);
    }

    pub(super) fn declare_names(&mut self) {
        let d = self.decl;
        for (i, p) in d.params.iter().enumerate() {
            self.declare(&p.name, Sym::Param(i));
        }
        for (i, p) in d.dofs.iter().enumerate() {
            self.declare(&p.name, Sym::Dof(i));
        }
        for (i, p) in d.states.iter().enumerate() {
            self.declare(&p.name, Sym::State(i));
        }
        for (i, p) in d.lets.iter().enumerate() {
            self.declare(&p.name, Sym::Let(i));
        }
        for (ci, c) in d.contacts.iter().enumerate() {
            for (k, o) in c.outputs().into_iter().enumerate() {
                if let Some(o) = o {
                    self.declare(o, Sym::Out(ci, k));
                }
            }
        }
    }

    pub(super) fn dof_list(&self) -> String {
        join_names(self.decl.dofs.iter().map(|d| &d.name))
    }

    pub(super) fn all_dof_state_list(&self) -> String {
        join_names(
            self.decl
                .dofs
                .iter()
                .map(|d| &d.name)
                .chain(self.decl.states.iter().map(|s| &s.name)),
        )
    }

    /// Resolve a name to a second-order DOF index, with an error naming what was expected.
    pub(super) fn second_order_dof(&self, id: &Ident, what: &str) -> Option<usize> {
        match self.syms.get(&id.to_string()) {
            Some(Sym::Dof(i)) => Some(*i),
            Some(Sym::State(_)) => {
                self.cx.error_spanned_by(
                    id,
                    format!("`{id_p}` is a first-order state, but {what} needs a second-order DOF; expected one of {}", self.dof_list(), id_p = pn(&id)),
                );
                None
            }
            _ => {
                self.cx.error_spanned_by(
                    id,
                    format!(
                        "unknown DOF `{id_p}` for {what}; expected one of {}",
                        self.dof_list(),
                        id_p = pn(&id)
                    ),
                );
                None
            }
        }
    }

    /// The parameter `id` (for a contact's `mode`), with an error naming `what` otherwise.
    pub(super) fn parameter(&self, id: &Ident, what: &str) -> Option<usize> {
        match self.syms.get(&id.to_string()) {
            Some(Sym::Param(i)) => Some(*i),
            Some(other) => {
                self.cx.error_spanned_by(
                    id,
                    format!(
                        "`{}` is {}, but {what} must be a parameter (0 = full contact, 1 = compression-only)",
                        crate::ast::public_name(&id.to_string()),
                        other.describe()
                    ),
                );
                None
            }
            None => {
                self.unknown_name(id);
                None
            }
        }
    }

    pub(super) fn unknown_name(&self, id: &Ident) {
        let raw = id.to_string();
        let name = crate::ast::public_name(&raw);
        let hint = crate::suggest::closest(&raw, self.syms.keys())
            .map(|c| format!(" (did you mean `{}`?)", crate::ast::public_name(c)))
            .unwrap_or_default();
        self.cx.error_spanned_by(
            id,
            format!("unknown name `{name_p}`{hint}; expected a parameter, DOF, state, `let` or contact output of this model", name_p = pn(&name)),
        );
    }
}
