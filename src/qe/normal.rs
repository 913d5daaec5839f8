//! Normal forms for quantifier elimination: negation normal form and prenex form.
//!
//! * [`nnf`]: no `not`, `==>` or `<==>`; negations are pushed into the atoms (`not (p < 0)` is
//!   `p >= 0`, exact over the reals) and through quantifiers (`not ex x: a` is `all x: not a`).
//! * [`rename_apart`]: every quantifier binds a variable of its own, distinct from the free
//!   variables and from every other bound variable (fresh names `x_1`, `x_2`, ... via
//!   [`Var::new`]), so quantifiers may be moved across connectives.
//! * [`prenex`]: the quantifier prefix as blocks of equal quantifiers (outermost first) and a
//!   quantifier-free matrix.
//!
//! # Choosing the prefix
//! After renaming apart, the quantifiers of the two sides of `and` / `or` are independent, so
//! their prefixes may be interleaved in any order that keeps each side's own order. Each side's
//! prefix is an alternating sequence of blocks; the merge takes, at each step, both heads
//! together when they are the same quantifier, and otherwise the head of the longer remaining
//! sequence (ties: `ex` first). The result has `max(len1, len2)` blocks when that is possible and
//! one more only when both sides are equally long and start differently, which is the least
//! number of alternations any interleaving can have; preferring `ex` first keeps existential
//! variables outermost, where answers and witness points are reported.

use crate::logic::Formula;
use crate::poly::Var;
use std::collections::{HashMap, HashSet};

use super::Quantifier;

/// The negation normal form of `f`: only `and`, `or`, quantifiers, atoms, `true` and `false`;
/// negation is pushed into the atoms and through the quantifiers (`not all x: a` is
/// `ex x: not a`). Equivalent to `f` over the reals.
///
/// `a <==> b` becomes `(not a or b) and (a or not b)`, so subformulas under an equivalence are
/// copied twice.
pub fn nnf(f: &Formula) -> Formula {
    go(f, true)
}

/// `f` if `pos`, else `not f`, in negation normal form.
fn go(f: &Formula, pos: bool) -> Formula {
    match f {
        Formula::True => if pos { Formula::True } else { Formula::False },
        Formula::False => if pos { Formula::False } else { Formula::True },
        Formula::Atom(a) => Formula::Atom(if pos { a.clone() } else { a.negate() }),
        Formula::Not(a) => go(a, !pos),
        Formula::And(v) => {
            let cs = v.iter().map(|c| go(c, pos)).collect();
            if pos { Formula::and(cs) } else { Formula::or(cs) }
        }
        Formula::Or(v) => {
            let cs = v.iter().map(|c| go(c, pos)).collect();
            if pos { Formula::or(cs) } else { Formula::and(cs) }
        }
        Formula::Implies(a, b) => {
            if pos {
                Formula::or(vec![go(a, false), go(b, true)])
            } else {
                Formula::and(vec![go(a, true), go(b, false)])
            }
        }
        Formula::Equiv(a, b) => {
            if pos {
                Formula::and(vec![
                    Formula::or(vec![go(a, false), go(b, true)]),
                    Formula::or(vec![go(a, true), go(b, false)]),
                ])
            } else {
                Formula::or(vec![
                    Formula::and(vec![go(a, true), go(b, false)]),
                    Formula::and(vec![go(a, false), go(b, true)]),
                ])
            }
        }
        Formula::Exists(vs, b) => {
            let body = go(b, pos);
            if pos { Formula::exists(vs.clone(), body) } else { Formula::forall(vs.clone(), body) }
        }
        Formula::Forall(vs, b) => {
            let body = go(b, pos);
            if pos { Formula::forall(vs.clone(), body) } else { Formula::exists(vs.clone(), body) }
        }
    }
}

/// `f` with every bound variable renamed so that no two quantifiers bind the same variable and
/// no bound variable is also free. A variable keeps its name where that is already so; clashes
/// get the first free name of the form `x_1`, `x_2`, ... A quantifier listing a variable twice
/// (`ex x, x: a`) keeps one copy. Equivalent to `f`.
pub fn rename_apart(f: &Formula) -> Formula {
    let mut used: HashSet<Var> = f.all_vars().into_iter().collect();
    let mut taken: HashSet<Var> = f.free_vars().into_iter().collect();
    rename(f, &mut HashMap::new(), &mut taken, &mut used)
}

/// `taken`: variables already free or bound somewhere; `used`: every name in the input or
/// created so far (fresh names avoid them all).
fn rename(
    f: &Formula,
    map: &mut HashMap<Var, Var>,
    taken: &mut HashSet<Var>,
    used: &mut HashSet<Var>,
) -> Formula {
    match f {
        Formula::True | Formula::False => f.clone(),
        Formula::Atom(a) => {
            if a.poly.vars().iter().any(|v| map.get(v).is_some_and(|w| w != v)) {
                let poly = a.poly.rename(&|v| map.get(&v).copied().unwrap_or(v));
                Formula::Atom(crate::logic::Atom::new(poly, a.rel))
            } else {
                f.clone()
            }
        }
        Formula::Not(a) => Formula::Not(Box::new(rename(a, map, taken, used))),
        Formula::And(v) => Formula::And(v.iter().map(|c| rename(c, map, taken, used)).collect()),
        Formula::Or(v) => Formula::Or(v.iter().map(|c| rename(c, map, taken, used)).collect()),
        Formula::Implies(a, b) => {
            Formula::Implies(Box::new(rename(a, map, taken, used)), Box::new(rename(b, map, taken, used)))
        }
        Formula::Equiv(a, b) => {
            Formula::Equiv(Box::new(rename(a, map, taken, used)), Box::new(rename(b, map, taken, used)))
        }
        Formula::Exists(vs, body) | Formula::Forall(vs, body) => {
            let saved: Vec<(Var, Option<Var>)> = vs.iter().map(|v| (*v, map.get(v).copied())).collect();
            let mut new_vs = Vec::with_capacity(vs.len());
            for &v in vs {
                if new_vs.iter().any(|&(old, _)| old == v) {
                    continue;
                }
                let w = if taken.contains(&v) { fresh(v, used) } else { v };
                taken.insert(w);
                used.insert(w);
                map.insert(v, w);
                new_vs.push((v, w));
            }
            let body = rename(body, map, taken, used);
            for (v, old) in saved {
                match old {
                    Some(o) => map.insert(v, o),
                    None => map.remove(&v),
                };
            }
            let ws = new_vs.into_iter().map(|(_, w)| w).collect();
            if matches!(f, Formula::Exists(..)) {
                Formula::Exists(ws, Box::new(body))
            } else {
                Formula::Forall(ws, Box::new(body))
            }
        }
    }
}

/// The first variable `v_k` (k = 1, 2, ...) not in `used`.
pub(crate) fn fresh(v: Var, used: &HashSet<Var>) -> Var {
    let base = v.name();
    let mut k = 1u64;
    loop {
        let name = format!("{base}_{k}");
        // Names are limited in length; cut the base if needed (still fresh: checked below).
        let name = if name.len() > Var::MAX_NAME_LEN {
            let suffix = format!("_{k}");
            format!("{}{suffix}", &base[..Var::MAX_NAME_LEN - suffix.len()])
        } else {
            name
        };
        let w = Var::new(&name);
        if !used.contains(&w) {
            return w;
        }
        k += 1;
    }
}

/// A formula in prenex form: `blocks[0] blocks[1] ... : matrix`.
#[derive(Debug, Clone, PartialEq)]
pub struct Prenex {
    /// Quantifier blocks, outermost first; adjacent blocks have different quantifiers and no
    /// block is empty. Variables within a block are in their order of appearance.
    pub blocks: Vec<(Quantifier, Vec<Var>)>,
    /// The quantifier-free matrix, in negation normal form.
    pub matrix: Formula,
}

impl Prenex {
    /// The formula `blocks: matrix`.
    pub fn to_formula(&self) -> Formula {
        let mut f = self.matrix.clone();
        for (q, vs) in self.blocks.iter().rev() {
            f = match q {
                Quantifier::Exists => Formula::Exists(vs.clone(), Box::new(f)),
                Quantifier::Forall => Formula::Forall(vs.clone(), Box::new(f)),
            };
        }
        f
    }
}

/// The prenex form of `f`: the negation normal form with bound variables renamed apart
/// ([`rename_apart`]), quantifiers pulled to the front with as few alternations as possible
/// (see the module header), same-quantifier neighbours merged. Equivalent to `f`.
pub fn prenex(f: &Formula) -> Prenex {
    let g = rename_apart(&nnf(f));
    let (blocks, matrix) = pull(&g);
    Prenex { blocks, matrix }
}

type Blocks = Vec<(Quantifier, Vec<Var>)>;

/// Prefix and matrix of an NNF formula whose bound variables are renamed apart.
fn pull(f: &Formula) -> (Blocks, Formula) {
    match f {
        Formula::Exists(vs, b) | Formula::Forall(vs, b) => {
            let q = if matches!(f, Formula::Exists(..)) { Quantifier::Exists } else { Quantifier::Forall };
            let (inner, m) = pull(b);
            let mut blocks = vec![(q, vs.clone())];
            push_blocks(&mut blocks, inner);
            (blocks, m)
        }
        Formula::And(cs) | Formula::Or(cs) => {
            let mut blocks: Blocks = Vec::new();
            let mut ms = Vec::with_capacity(cs.len());
            for c in cs {
                let (b, m) = pull(c);
                blocks = merge(blocks, b);
                ms.push(m);
            }
            let m = if matches!(f, Formula::And(_)) { Formula::and(ms) } else { Formula::or(ms) };
            (blocks, m)
        }
        // Not NNF below here only if the caller passed a non-NNF formula; keep it as matrix
        // content (quantifier-free parts) unchanged.
        other => (Vec::new(), other.clone()),
    }
}

/// Append blocks, merging a first block with an equal last one; empty blocks are dropped.
fn push_blocks(out: &mut Blocks, more: Blocks) {
    for (q, vs) in more {
        if vs.is_empty() {
            continue;
        }
        match out.last_mut() {
            Some((lq, lvs)) if *lq == q => lvs.extend(vs),
            _ => out.push((q, vs)),
        }
    }
}

/// Interleave two alternating prefixes with the fewest blocks, `ex` first on ties.
fn merge(a: Blocks, b: Blocks) -> Blocks {
    let (mut a, mut b) = (std::collections::VecDeque::from(a), std::collections::VecDeque::from(b));
    let mut out: Blocks = Vec::new();
    loop {
        let take = match (a.front(), b.front()) {
            (None, None) => break,
            (Some(_), None) => a.pop_front(),
            (None, Some(_)) => b.pop_front(),
            (Some((qa, _)), Some((qb, _))) if qa == qb => {
                let (q, mut vs) = a.pop_front().expect("non-empty");
                vs.extend(b.pop_front().expect("non-empty").1);
                Some((q, vs))
            }
            (Some((qa, _)), Some(_)) => {
                let pick_a = match a.len().cmp(&b.len()) {
                    std::cmp::Ordering::Greater => true,
                    std::cmp::Ordering::Less => false,
                    std::cmp::Ordering::Equal => *qa == Quantifier::Exists,
                };
                if pick_a { a.pop_front() } else { b.pop_front() }
            }
        };
        push_blocks(&mut out, take.into_iter().collect());
    }
    out
}
