//! Decision procedures and quantifier elimination.
//!
//! * [`onevar`]: the exact one-variable decision (a 1-D CAD with exact samples). It decides every
//!   *closed* formula in one variable ([`decide_closed`]) and "for all / exists t in I".
//! * [`atom`]: atoms in normal form and as sets of reals; [`simplify`]: smart simplification.
//! * Quantifier elimination ([`eliminate`], issue 5): normal forms, simplification, linear
//!   equations solved first, and Weispfenning's virtual substitution for variables of degree at
//!   most 2, with answers (witness terms) and generic QE.
//!
//! # Shared types (the contract between the QE modules)
//! A virtual-substitution test value is a [`RootTerm`] `(a + b*sqrt(c)) / d` with polynomial
//! `a, b, c, d` in the remaining variables, possibly shifted by an infinitesimal, or `-infinity`
//! ([`TestValue`]). An [`Answer`] says: under `guard`, the eliminated variables take these values
//! (innermost-eliminated last, so each value may mention the variables listed before it).

pub mod atom;
pub mod cad;
pub mod driver;
pub mod ef;
pub mod lineq;
pub mod normal;
pub mod numeric;
pub mod onevar;
pub mod simplify;
pub mod vs;
mod witness;

pub use driver::eliminate;
pub use onevar::{decide_closed, decide_interval, ClosedDecision, Decision, Quantifier};

use crate::algebraic::Real;
use crate::logic::Formula;
use crate::poly::{MPoly, Var};

/// Which elimination method [`eliminate`] may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Choose: the one-variable decision, linear equations, virtual substitution; the rest is
    /// reported as needing CAD until CAD lands.
    #[default]
    Auto,
    /// Virtual substitution only (after equation solving and simplification).
    Vs,
    /// Cylindrical algebraic decomposition on the whole formula ([`cad`]).
    Cad,
    /// The exists-forall decision only ([`ef`]): sentences `ex c: all t: ...` with one
    /// universal variable and guarded conjuncts; anything else, or no verdict, is an error.
    ExistsForall,
}

/// Options for [`eliminate`].
#[derive(Debug, Clone, Default)]
pub struct QeOptions {
    pub method: Method,
    /// Produce [`Answer`]s for the outermost existential block.
    pub answers: bool,
    /// Generic QE (REDLOG's `rlgqe`): assume non-degeneracy conditions `p <> 0` on the free
    /// variables instead of splitting cases, and report them in [`QeOutput::assumptions`].
    pub generic: bool,
    /// CAD only: the variable order, lowest level first (free variables, then the quantified
    /// ones outermost block first). `None`: chosen by the projection-size heuristic.
    pub order: Option<Vec<Var>>,
}

/// The term `(a + b*sqrt(c)) / d`. `b = 0` (and then `c = 0`) for a rational-function term.
/// `d` is non-zero and `c >= 0` wherever the term is used (its answer's guard implies it).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct RootTerm {
    pub a: MPoly,
    pub b: MPoly,
    pub c: MPoly,
    pub d: MPoly,
}

/// A virtual-substitution test value.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum TestValue {
    /// Exactly the term.
    Term(RootTerm),
    /// The term plus a positive infinitesimal.
    PlusEpsilon(RootTerm),
    /// The term minus a positive infinitesimal.
    MinusEpsilon(RootTerm),
    /// Smaller than every real.
    MinusInfinity,
    /// Larger than every real.
    PlusInfinity,
}

/// One disjunct of an existential elimination with its witness values.
#[derive(Debug, Clone)]
pub struct Answer {
    /// A quantifier-free condition on the free variables under which `values` are witnesses.
    pub guard: Formula,
    /// Eliminated variables and their values, outermost first; a value may mention the free
    /// variables and the variables listed before it.
    pub values: Vec<(Var, TestValue)>,
}

/// The result of [`eliminate`].
#[derive(Debug, Clone)]
pub struct QeOutput {
    /// A simplified quantifier-free formula in the free variables equivalent to the input
    /// (under [`QeOutput::assumptions`] in generic mode).
    pub result: Formula,
    /// Answers for the outermost existential block (empty unless requested).
    pub answers: Vec<Answer>,
    /// Generic mode: the conditions assumed (each an atom `p <> 0` in the free variables).
    pub assumptions: Vec<Formula>,
    /// For a closed formula that is true and starts with `ex`: an exact witness point for the
    /// outermost block, outermost variable first. For a closed false `all`: a counterexample.
    pub point: Option<Vec<(Var, Real)>>,
    /// The methods used, in words (for the user).
    pub method: String,
    /// Which procedure decided: the reply's `witness` is the one-variable decision's
    /// ([`QeOutput::one_variable_witness`]).
    pub decided_by: DecidedBy,
    /// When CAD decided: its order, projection and cell counts.
    pub cad: Option<cad::CadStats>,
    /// When the exists-forall decision decided: its certificate (the exact witness values for
    /// true, the finite time set of the relaxation shown false for false).
    pub exists_forall: Option<ef::EfReport>,
}

/// Which procedure of [`eliminate`] produced a [`QeOutput`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DecidedBy {
    /// The formula had no quantifiers: it was only simplified.
    Simplification,
    /// A closed formula in at most one variable, decided by [`decide_closed`] (method `auto`).
    OneVariableDecision,
    /// The elimination pipeline (linear equations, virtual substitution, ...).
    Elimination,
    /// The exists-forall decision ([`ef`]): [`QeOutput::exists_forall`] holds the certificate.
    ExistsForall,
}

impl QeOutput {
    /// The one-variable decision's witness (true `ex`) or counterexample (false `all`) for the
    /// outermost quantifier: `Some` exactly when that decision decided and gave a point.
    pub fn one_variable_witness(&self) -> Option<&(Var, Real)> {
        match (&self.point, self.decided_by) {
            (Some(pt), DecidedBy::OneVariableDecision) if pt.len() == 1 => pt.first(),
            _ => None,
        }
    }
}
