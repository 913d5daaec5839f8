//! The formula language: first-order formulas over the reals whose atoms compare polynomials
//! with rational coefficients.
//!
//! ```text
//! formula := ('ex' | 'all') vars ':' formula | equiv      a quantifier's scope extends right
//! equiv   := implies ['<==>' implies]                     not associative
//! implies := disj ['==>' implies]                         right associative
//! disj    := conj ('or' conj)*
//! conj    := unary ('and' unary)*
//! unary   := 'not' unary | 'true' | 'false' | '(' formula ')' | quantifier | atom
//! atom    := poly rel poly (rel poly)*                   0 <= t <= 1 is 0 <= t and t <= 1
//! rel     := '=' | '<>' | '!=' | '<' | '<=' | '>' | '>='
//! vars    := name (',' name)*
//! ```
//!
//! Polynomials follow [`crate::poly::parse`]. A quantifier may stand wherever a unary may
//! (`x > 0 and ex y: y^2 = x`), and then takes everything to its right into its scope.
//! A `(` opens a formula when the group holds a relation, connective or quantifier at its own
//! level, and a polynomial otherwise, so `(x + 1)^2 > 0` and `(x > 0) and y > 0` both parse.
//!
//! # Representation
//! [`Formula`] is a plain tree. An [`Atom`] is `poly rel 0`: the parser moves everything to the
//! left (`x < y` becomes `x - y < 0`) and keeps the user's structure otherwise: a chain
//! `a < b < c` becomes `And([a - b < 0, b - c < 0])`, spliced into an enclosing conjunction;
//! parenthesised groups stay nested (`a and (b and c)` is `And([a, And([b, c])])`); `ex x, y:`
//! is one node with two variables and `ex x: ex y:` is two. `Display` prints with the fewest
//! parentheses that parse back to the same tree.
//!
//! # Depth
//! The parser refuses nesting deeper than [`crate::syntax::MAX_DEPTH`], so a parsed
//! formula's [`Formula::depth`] is at most a few levels more than that, and the recursive
//! `Drop`, `Clone`, `Display` and [`Formula::eval`] stay far from the stack's end. Trees built by
//! hand are the builder's responsibility.

mod parse;
mod print;

pub use parse::parse_formula;
pub use print::{to_qepcad, to_smtlib, to_smtlib_script};

use crate::arith::{Rat, Rel};
use crate::poly::{MPoly, Var};
use std::collections::HashSet;

/// The atomic formula `poly rel 0`.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub struct Atom {
    pub poly: MPoly,
    pub rel: Rel,
}

impl Atom {
    pub fn new(poly: MPoly, rel: Rel) -> Atom {
        Atom { poly, rel }
    }
    /// The truth value under an assignment; `None` if a variable of the polynomial is unassigned.
    pub fn eval(&self, value: &dyn Fn(Var) -> Option<Rat>) -> Option<bool> {
        Some(self.rel.holds(self.poly.eval(value)?.sign()))
    }
    /// The truth value of a constant atom (`3 < 2` is false); `None` when the polynomial is not
    /// a constant. The one constant folder: [`Formula::atom_folded`] and
    /// [`Formula::fold_constants`] call it, and so does every QE step that builds atoms.
    ///
    /// ```
    /// use qeplan::{arith::{Rat, Rel}, logic::Atom, poly::{MPoly, Var}};
    /// assert_eq!(Atom::new(MPoly::constant(Rat::from_i64(3)), Rel::Lt).constant_truth(), Some(false));
    /// assert_eq!(Atom::new(MPoly::var(Var::new("x")), Rel::Lt).constant_truth(), None);
    /// ```
    pub fn constant_truth(&self) -> Option<bool> {
        self.poly.as_constant().map(|c| self.rel.holds(c.sign()))
    }
    /// The atom of the negation: `not (p < 0)` is `p >= 0` (exact over the reals).
    pub fn negate(&self) -> Atom {
        Atom { poly: self.poly.clone(), rel: self.rel.negate() }
    }
}

/// A first-order formula over the reals.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Formula {
    True,
    False,
    Atom(Atom),
    Not(Box<Formula>),
    /// Conjunction; `And([])` is true.
    And(Vec<Formula>),
    /// Disjunction; `Or([])` is false.
    Or(Vec<Formula>),
    Implies(Box<Formula>, Box<Formula>),
    Equiv(Box<Formula>, Box<Formula>),
    /// `ex x1, ..., xk: body`, variables outermost first.
    Exists(Vec<Var>, Box<Formula>),
    /// `all x1, ..., xk: body`, variables outermost first.
    Forall(Vec<Var>, Box<Formula>),
}

impl Formula {
    /// The atom `poly rel 0`.
    pub fn atom(poly: MPoly, rel: Rel) -> Formula {
        Formula::Atom(Atom { poly, rel })
    }

    /// The direct subformulas, left to right.
    fn children(&self) -> Vec<&Formula> {
        match self {
            Formula::True | Formula::False | Formula::Atom(_) => Vec::new(),
            Formula::Not(a) | Formula::Exists(_, a) | Formula::Forall(_, a) => vec![a],
            Formula::And(v) | Formula::Or(v) => v.iter().collect(),
            Formula::Implies(a, b) | Formula::Equiv(a, b) => vec![a, b],
        }
    }

    /// The variables that occur free, sorted by name.
    ///
    /// Such that a variable bound by a quantifier counts only where it occurs outside every
    /// quantifier binding it: in `x > 0 and ex x: x < y` the free variables are `x` and `y`.
    pub fn free_vars(&self) -> Vec<Var> {
        fn walk(f: &Formula, bound: &mut Vec<Var>, out: &mut HashSet<Var>) {
            match f {
                Formula::Atom(a) => out.extend(a.poly.vars().into_iter().filter(|v| !bound.contains(v))),
                Formula::Exists(vs, body) | Formula::Forall(vs, body) => {
                    let n = bound.len();
                    bound.extend_from_slice(vs);
                    walk(body, bound, out);
                    bound.truncate(n);
                }
                _ => f.children().into_iter().for_each(|c| walk(c, bound, out)),
            }
        }
        let mut out = HashSet::new();
        walk(self, &mut Vec::new(), &mut out);
        sorted_by_name(out)
    }

    /// The variables named by a quantifier (whether or not they occur), sorted by name.
    pub fn bound_vars(&self) -> Vec<Var> {
        fn walk(f: &Formula, out: &mut HashSet<Var>) {
            if let Formula::Exists(vs, _) | Formula::Forall(vs, _) = f {
                out.extend(vs.iter().copied());
            }
            f.children().into_iter().for_each(|c| walk(c, out));
        }
        let mut out = HashSet::new();
        walk(self, &mut out);
        sorted_by_name(out)
    }

    /// Every variable that occurs in an atom or is named by a quantifier, sorted by name.
    pub fn all_vars(&self) -> Vec<Var> {
        fn walk(f: &Formula, out: &mut HashSet<Var>) {
            match f {
                Formula::Atom(a) => out.extend(a.poly.vars()),
                Formula::Exists(vs, _) | Formula::Forall(vs, _) => out.extend(vs.iter().copied()),
                _ => {}
            }
            f.children().into_iter().for_each(|c| walk(c, out));
        }
        let mut out = HashSet::new();
        walk(self, &mut out);
        sorted_by_name(out)
    }

    pub fn is_quantifier_free(&self) -> bool {
        match self {
            Formula::Exists(..) | Formula::Forall(..) => false,
            _ => self.children().into_iter().all(Formula::is_quantifier_free),
        }
    }

    /// Whether no variable occurs free (a sentence, whose truth value QE decides).
    pub fn is_closed(&self) -> bool {
        self.free_vars().is_empty()
    }

    /// The atoms, left to right, including those under quantifiers.
    pub fn atoms(&self) -> Vec<&Atom> {
        fn walk<'f>(f: &'f Formula, out: &mut Vec<&'f Atom>) {
            if let Formula::Atom(a) = f {
                out.push(a);
            }
            f.children().into_iter().for_each(|c| walk(c, out));
        }
        let mut out = Vec::new();
        walk(self, &mut out);
        out
    }

    /// Nesting depth of the tree: 1 for `true`, `false` and atoms, and one more than the deepest
    /// subformula for every other node (1 for `And([])` and `Or([])`).
    pub fn depth(&self) -> usize {
        1 + self.children().into_iter().map(Formula::depth).max().unwrap_or(0)
    }

    /// The truth value of a quantifier-free formula under an assignment.
    ///
    /// Given `value` mapping variables to rationals; returns `None` if a quantifier occurs or
    /// some variable of some atom is unassigned (even where the value would not matter), such
    /// that `Some(b)` is exactly the formula's truth value at that point.
    ///
    /// ```
    /// use qeplan::{logic::parse_formula, arith::Rat, Budget};
    /// let f = parse_formula("0 <= t <= 1 ==> t^2 - t + 1/4 >= 0", &Budget::default()).unwrap();
    /// assert_eq!(f.eval(&|_| Some(Rat::frac(1, 2))), Some(true));
    /// assert_eq!(f.eval(&|_| None), None);
    /// ```
    pub fn eval(&self, value: &dyn Fn(Var) -> Option<Rat>) -> Option<bool> {
        let assigned = |a: &&Atom| a.poly.vars().into_iter().all(|v| value(v).is_some());
        if !self.is_quantifier_free() || !self.atoms().iter().all(assigned) {
            return None;
        }
        self.eval_with(&mut |a: &Atom| a.eval(value).ok_or(())).ok()
    }

    /// The truth value of a quantifier-free formula given the truth of each atom: the one
    /// evaluator, which [`Formula::eval`] and the exact decisions of `qe` call.
    ///
    /// Given `atom`, the truth of an atom or an error; returns the formula's truth, evaluating
    /// left to right with short circuits (an `and` stops at its first false member, an `or` at
    /// its first true one, `a ==> b` skips `b` when `a` is false), so `atom` is asked only about
    /// atoms that are reached; its first error is returned. A quantifier is a caller bug.
    ///
    /// ```
    /// use qeplan::{logic::parse_formula, Budget};
    /// let f = parse_formula("x > 0 or y > 0", &Budget::default()).unwrap();
    /// let mut asked = 0;
    /// assert_eq!(f.eval_with(&mut |_| { asked += 1; Ok::<_, ()>(true) }), Ok(true));
    /// assert_eq!(asked, 1);
    /// ```
    pub fn eval_with<E>(&self, atom: &mut dyn FnMut(&Atom) -> Result<bool, E>) -> Result<bool, E> {
        Ok(match self {
            Formula::True => true,
            Formula::False => false,
            Formula::Atom(a) => atom(a)?,
            Formula::Not(f) => !f.eval_with(atom)?,
            Formula::And(fs) => {
                for f in fs {
                    if !f.eval_with(atom)? {
                        return Ok(false);
                    }
                }
                true
            }
            Formula::Or(fs) => {
                for f in fs {
                    if f.eval_with(atom)? {
                        return Ok(true);
                    }
                }
                false
            }
            Formula::Implies(a, b) => !a.eval_with(atom)? || b.eval_with(atom)?,
            Formula::Equiv(a, b) => a.eval_with(atom)? == b.eval_with(atom)?,
            Formula::Exists(..) | Formula::Forall(..) => {
                debug_assert!(false, "invariant: eval_with on a quantified formula");
                false
            }
        })
    }

    /// The same tree with every atom replaced by `f(atom)`; quantifiers and connectives are kept
    /// exactly (no simplification).
    pub fn map_atoms(&self, f: &mut dyn FnMut(&Atom) -> Formula) -> Formula {
        let b = |g: &Formula, f: &mut dyn FnMut(&Atom) -> Formula| Box::new(g.map_atoms(f));
        match self {
            Formula::True => Formula::True,
            Formula::False => Formula::False,
            Formula::Atom(a) => f(a),
            Formula::Not(a) => Formula::Not(b(a, f)),
            Formula::And(v) => Formula::And(v.iter().map(|c| c.map_atoms(f)).collect()),
            Formula::Or(v) => Formula::Or(v.iter().map(|c| c.map_atoms(f)).collect()),
            Formula::Implies(x, y) => Formula::Implies(b(x, f), b(y, f)),
            Formula::Equiv(x, y) => Formula::Equiv(b(x, f), b(y, f)),
            Formula::Exists(vs, x) => Formula::Exists(vs.clone(), b(x, f)),
            Formula::Forall(vs, x) => Formula::Forall(vs.clone(), b(x, f)),
        }
    }

    /// The formula with the *free* occurrences of the given variables replaced by rationals
    /// (occurrences bound by a quantifier inside are left alone, so `x > 0 and ex x: x < 0`
    /// at `x = 1` is `1 > 0 and ex x: x < 0`).
    pub fn subst_free(&self, values: &std::collections::HashMap<Var, Rat>) -> Formula {
        self.subst_free_budgeted(values, &crate::budget::Budget::unlimited()).expect("unlimited budget")
    }

    /// [`Formula::subst_free`] with each rational substitution charged by bits first
    /// ([`MPoly::subst_rat_budgeted`], stage "substitution").
    ///
    /// # Errors
    /// [`crate::budget::BudgetExceeded`] in stage "substitution".
    pub fn subst_free_budgeted(&self, values: &std::collections::HashMap<Var, Rat>, budget: &crate::budget::Budget) -> Result<Formula, crate::budget::BudgetExceeded> {
        let b = |g: &Formula| -> Result<Box<Formula>, crate::budget::BudgetExceeded> { Ok(Box::new(g.subst_free_budgeted(values, budget)?)) };
        Ok(match self {
            Formula::True => Formula::True,
            Formula::False => Formula::False,
            Formula::Atom(a) => {
                let mut p = a.poly.clone();
                for v in a.poly.vars() {
                    if let Some(r) = values.get(&v) {
                        p = p.subst_rat_budgeted(v, r, "substitution", budget)?;
                    }
                }
                Formula::Atom(Atom { poly: p, rel: a.rel })
            }
            Formula::Not(a) => Formula::Not(b(a)?),
            Formula::And(v) => Formula::And(v.iter().map(|c| c.subst_free_budgeted(values, budget)).collect::<Result<_, _>>()?),
            Formula::Or(v) => Formula::Or(v.iter().map(|c| c.subst_free_budgeted(values, budget)).collect::<Result<_, _>>()?),
            Formula::Implies(x, y) => Formula::Implies(b(x)?, b(y)?),
            Formula::Equiv(x, y) => Formula::Equiv(b(x)?, b(y)?),
            Formula::Exists(vs, x) | Formula::Forall(vs, x) => {
                let inner: std::collections::HashMap<Var, Rat> =
                    values.iter().filter(|(v, _)| !vs.contains(v)).map(|(v, r)| (*v, r.clone())).collect();
                let body = Box::new(x.subst_free_budgeted(&inner, budget)?);
                if matches!(self, Formula::Exists(..)) {
                    Formula::Exists(vs.clone(), body)
                } else {
                    Formula::Forall(vs.clone(), body)
                }
            }
        })
    }

    /// Negation, lightly simplified: `not true` is `false`, `not false` is `true` and
    /// `not not a` is `a`; anything else is wrapped in `Not`.
    #[allow(clippy::should_implement_trait)]
    pub fn not(self) -> Formula {
        match self {
            Formula::True => Formula::False,
            Formula::False => Formula::True,
            Formula::Not(a) => *a,
            f => Formula::Not(Box::new(f)),
        }
    }

    /// Conjunction, lightly simplified: nested conjunctions are flattened, `true` is dropped,
    /// any `false` gives `false`, no conjunct gives `true` and one conjunct is returned as is.
    pub fn and(v: Vec<Formula>) -> Formula {
        let mut out = Vec::with_capacity(v.len());
        for f in v {
            match f {
                Formula::True => {}
                Formula::False => return Formula::False,
                Formula::And(inner) => out.extend(inner),
                f => out.push(f),
            }
        }
        match out.len() {
            0 => Formula::True,
            1 => out.pop().expect("one conjunct"),
            _ => Formula::And(out),
        }
    }

    /// Disjunction, lightly simplified (the dual of [`Formula::and`]).
    pub fn or(v: Vec<Formula>) -> Formula {
        let mut out = Vec::with_capacity(v.len());
        for f in v {
            match f {
                Formula::False => {}
                Formula::True => return Formula::True,
                Formula::Or(inner) => out.extend(inner),
                f => out.push(f),
            }
        }
        match out.len() {
            0 => Formula::False,
            1 => out.pop().expect("one disjunct"),
            _ => Formula::Or(out),
        }
    }

    /// `a ==> b`, with `true ==> b` = `b`, `false ==> b` = `true`, `a ==> true` = `true`.
    pub fn implies(a: Formula, b: Formula) -> Formula {
        match (a, b) {
            (Formula::True, b) => b,
            (Formula::False, _) | (_, Formula::True) => Formula::True,
            (a, b) => Formula::Implies(Box::new(a), Box::new(b)),
        }
    }

    /// `true` or `false`.
    pub fn constant(b: bool) -> Formula {
        if b {
            Formula::True
        } else {
            Formula::False
        }
    }

    /// The atom `poly rel 0`, or its truth value when `poly` is a constant.
    pub fn atom_folded(poly: MPoly, rel: Rel) -> Formula {
        let a = Atom { poly, rel };
        match a.constant_truth() {
            Some(t) => Formula::constant(t),
            None => Formula::Atom(a),
        }
    }

    /// Constant atoms replaced by their truth, `and` / `or` / `not` / quantifiers rebuilt by their
    /// light simplifying constructors ([`Formula::and`], ...); `==>` and `<==>` are kept as
    /// written, subformulas included.
    ///
    /// ```
    /// use qeplan::{logic::parse_formula, Budget};
    /// let f = parse_formula("x > 0 and (0 < 1 or y > 0) and not 2 = 3", &Budget::default()).unwrap();
    /// assert_eq!(f.fold_constants().to_string(), "x > 0");
    /// ```
    pub fn fold_constants(&self) -> Formula {
        match self {
            Formula::Atom(a) => a.constant_truth().map_or_else(|| self.clone(), Formula::constant),
            Formula::And(v) => Formula::and(v.iter().map(Formula::fold_constants).collect()),
            Formula::Or(v) => Formula::or(v.iter().map(Formula::fold_constants).collect()),
            Formula::Not(a) => a.fold_constants().not(),
            Formula::Exists(vs, b) => Formula::exists(vs.clone(), b.fold_constants()),
            Formula::Forall(vs, b) => Formula::forall(vs.clone(), b.fold_constants()),
            other => other.clone(),
        }
    }

    /// `ex vars: body`; no variables, or a body `true` / `false`, give the body.
    pub fn exists(vars: Vec<Var>, body: Formula) -> Formula {
        match body {
            Formula::True | Formula::False => body,
            body if vars.is_empty() => body,
            body => Formula::Exists(vars, Box::new(body)),
        }
    }

    /// `all vars: body`; no variables, or a body `true` / `false`, give the body.
    pub fn forall(vars: Vec<Var>, body: Formula) -> Formula {
        match body {
            Formula::True | Formula::False => body,
            body if vars.is_empty() => body,
            body => Formula::Forall(vars, Box::new(body)),
        }
    }
}

fn sorted_by_name(vs: HashSet<Var>) -> Vec<Var> {
    let mut v: Vec<Var> = vs.into_iter().collect();
    v.sort_by_key(|x| x.name());
    v
}
