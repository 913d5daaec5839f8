//! The projection phase: the projection factor set of a list of polynomials for a variable
//! order.
//!
//! # The factor set
//! Every polynomial entering the set is split into its content and primitive part in its main
//! variable (the highest in the order it contains), the primitive part is made square-free and
//! sign-normalised ([`MPoly::canonical_associate`]), and it is inserted into its level keeping
//! the level gcd-free: a common factor with a member splits both. The set is therefore a
//! square-free basis of the input level by level, as McCallum's theorem needs.
//!
//! # The operator (McCallum 1988)
//! For each level `k >= 2`, top first, the factors `A` of level `k` contribute to the levels
//! below: their coefficients in `x_k` from the leading one down to the first nonzero constant
//! (enough to keep every factor degree-invariant), their discriminants, and the resultants of
//! every pair. McCallum's operator is complete for well-oriented sets: no factor may vanish
//! identically over a cell of positive dimension. Lifting checks it and reports a failure.
//!
//! # Equational constraints
//! When the top level's quantifier block has an equational constraint (`ex x: e = 0 and ...`,
//! or `all x: e <> 0 or ...`) whose factors are all of the top level, the top projection is
//! McCallum's reduced one: the operator on the constraint's factors `E`, and the resultants of
//! `E` with the other top factors only (what QEPCAD's `prop-eqn-const` does). Lifting then
//! builds the top stacks from `E`'s roots only.

use std::cell::RefCell;
use crate::hash::FastMap as HashMap;

use crate::arith::Rat;
use crate::budget::Budget;
use crate::error::{Error, Result};
use crate::poly::{MPoly, Var};

const STAGE: &str = "CAD projection";

/// Results of the projection's polynomial operations, shared between the projections of one
/// problem in different variable orders ([`super::order::choose`] projects several; they share
/// the discriminants, resultants, gcds and square-free parts of the levels they have in
/// common). A result is computed, and charged to the budget, once.
#[derive(Default)]
pub struct Memo {
    sqfree: RefCell<HashMap<MPoly, MPoly>>,
    content: RefCell<HashMap<(MPoly, Var), MPoly>>,
    gcd: RefCell<HashMap<(MPoly, MPoly), MPoly>>,
    disc: RefCell<HashMap<(MPoly, Var), MPoly>>,
    res: RefCell<HashMap<(MPoly, MPoly, Var), MPoly>>,
}

impl Memo {
    /// The square-free part of `p`, primitive in `v`.
    fn sqfree(&self, p: &MPoly, v: Var, budget: &Budget) -> Result<MPoly> {
        if let Some(r) = self.sqfree.borrow().get(p) {
            return Ok(r.clone());
        }
        let r = p.square_free_part_of_primitive_budgeted(v, budget)?;
        self.sqfree.borrow_mut().insert(p.clone(), r.clone());
        Ok(r)
    }
    fn content(&self, p: &MPoly, v: Var, budget: &Budget) -> Result<MPoly> {
        let key = (p.clone(), v);
        if let Some(r) = self.content.borrow().get(&key) {
            return Ok(r.clone());
        }
        let r = p.content_in_budgeted(v, budget)?;
        self.content.borrow_mut().insert(key, r.clone());
        Ok(r)
    }
    fn gcd(&self, p: &MPoly, q: &MPoly, budget: &Budget) -> Result<MPoly> {
        // The gcd is symmetric up to a unit: either order of the pair finds it.
        let key = (p.clone(), q.clone());
        let flip = (q.clone(), p.clone());
        {
            let m = self.gcd.borrow();
            if let Some(r) = m.get(&key).or_else(|| m.get(&flip)) {
                return Ok(r.clone());
            }
        }
        let r = p.gcd_budgeted(q, budget)?;
        self.gcd.borrow_mut().insert(key, r.clone());
        Ok(r)
    }
    fn discriminant(&self, f: &MPoly, v: Var, budget: &Budget) -> Result<MPoly> {
        let key = (f.clone(), v);
        if let Some(r) = self.disc.borrow().get(&key) {
            return Ok(r.clone());
        }
        let r = f.discriminant_budgeted(v, budget)?;
        self.disc.borrow_mut().insert(key, r.clone());
        Ok(r)
    }
    fn resultant(&self, f: &MPoly, g: &MPoly, v: Var, budget: &Budget) -> Result<MPoly> {
        // Up to sign the resultant is symmetric (the factor set keeps only its factors).
        let key = (f.clone(), g.clone(), v);
        let flip = (g.clone(), f.clone(), v);
        {
            let m = self.res.borrow();
            if let Some(r) = m.get(&key).or_else(|| m.get(&flip)) {
                return Ok(r.clone());
            }
        }
        let r = f.resultant_budgeted(g, v, budget)?;
        self.res.borrow_mut().insert(key, r.clone());
        Ok(r)
    }
}

/// The projection factor set.
#[derive(Clone, Debug)]
pub struct Projection {
    /// The variable order, lowest level first.
    pub order: Vec<Var>,
    /// Factors per level (index 0 is level 1), each with its main variable `order[level]`.
    pub levels: Vec<Vec<MPoly>>,
    /// Indices of the top level's factors forming the equational constraint, if one is used.
    pub eq: Option<Vec<usize>>,
    /// Hong's operator (complete whatever nullifies) instead of McCallum's.
    pub hong: bool,
}

impl Projection {
    /// Sum of total degrees of all factors (the "sotd" order heuristic).
    pub fn sotd(&self) -> u64 {
        self.levels.iter().flatten().map(|p| u64::from(p.total_degree())).sum()
    }
    /// Factor counts per level.
    pub fn counts(&self) -> Vec<usize> {
        self.levels.iter().map(Vec::len).collect()
    }
    /// The level (0-based) of a non-constant polynomial in the order's variables.
    pub fn level_of(&self, p: &MPoly) -> Result<Option<usize>> {
        level_of(&self.order, p)
    }

    /// `p = c * prod factors[l][i]^e` over the basis: `(c, [(level, index, e)])`.
    ///
    /// # Errors
    /// An internal error if `p` is not a product of basis factors (it always is for the
    /// polynomials the set was built from).
    pub fn factorize(&self, p: &MPoly, budget: &Budget) -> Result<(Rat, Vec<(usize, usize, u32)>)> {
        if p.is_zero() {
            return Ok((Rat::zero(), Vec::new()));
        }
        let (out, rest) = self.divide_out(p, budget)?;
        match rest.as_constant() {
            Some(c) => Ok((c, out)),
            None => Err(Error::invalid("cad", format!("internal: `{p}` is not a product of projection factors (left `{rest}`)"))),
        }
    }

    /// `p = rest * prod factors[l][i]^e`, dividing out basis factors greedily from the top
    /// level down: `([(level, index, e)], rest)`; `rest` is a constant when `p` is a product
    /// of basis factors.
    pub fn divide_out(&self, p: &MPoly, budget: &Budget) -> Result<(Vec<(usize, usize, u32)>, MPoly)> {
        let mut rest = p.clone();
        let mut out = Vec::new();
        if rest.is_zero() {
            return Ok((out, rest));
        }
        for (l, fs) in self.levels.iter().enumerate().rev() {
            for (i, b) in fs.iter().enumerate() {
                let v = self.order[l];
                if !rest.contains_var(v) {
                    continue;
                }
                let mut e = 0u32;
                while rest.degree_in(v) >= b.degree_in(v) {
                    budget.charge_words(STAGE, rest.mul_cost_words(b))?;
                    match rest.exact_div(b) {
                        Some(q) => {
                            rest = q;
                            e += 1;
                        }
                        None => break,
                    }
                }
                if e > 0 {
                    out.push((l, i, e));
                }
            }
        }
        Ok((out, rest))
    }
}

/// The level (0-based) of `p`: the index of the highest variable of `order` it contains.
fn level_of(order: &[Var], p: &MPoly) -> Result<Option<usize>> {
    let mut level = None;
    for v in p.vars() {
        match order.iter().position(|&u| u == v) {
            Some(i) => level = Some(level.map_or(i, |l: usize| l.max(i))),
            None => return Err(Error::invalid("cad", format!("internal: `{v}` is not in the variable order"))),
        }
    }
    Ok(level)
}

/// Builds the factor set.
struct Builder<'a> {
    order: &'a [Var],
    levels: Vec<Vec<MPoly>>,
    budget: &'a Budget,
    memo: &'a Memo,
}

impl Builder<'_> {
    /// Add `p`'s factors (content and primitive part, recursively) to their levels.
    fn add(&mut self, p: &MPoly) -> Result<()> {
        self.budget.spend(STAGE, 1)?;
        let Some(l) = level_of(self.order, p)? else { return Ok(()) };
        let v = self.order[l];
        let content = self.memo.content(p, v, self.budget)?;
        let prim = if content.as_constant().is_none() {
            self.add(&content)?;
            self.budget.charge_words(STAGE, p.mul_cost_words(&content))?;
            p.exact_div(&content).ok_or_else(|| Error::invalid("cad", "internal: content does not divide"))?
        } else {
            p.clone()
        };
        let sq = self.memo.sqfree(&prim, v, self.budget)?;
        self.insert(l, sq)
    }

    /// Insert a primitive square-free polynomial of level `l`, keeping the level gcd-free.
    fn insert(&mut self, l: usize, p: MPoly) -> Result<()> {
        let mut todo = vec![p];
        while let Some(mut q) = todo.pop() {
            if level_of(self.order, &q)? != Some(l) {
                // A constant left after division (the pieces of a primitive polynomial keep
                // the main variable or are constants).
                continue;
            }
            let mut i = 0;
            let mut fresh = true;
            while i < self.levels[l].len() {
                let s = &self.levels[l][i];
                if *s == q {
                    fresh = false;
                    break;
                }
                let g = self.memo.gcd(&q, s, self.budget)?;
                if g.as_constant().is_some() {
                    i += 1;
                    continue;
                }
                let s = self.levels[l].swap_remove(i);
                self.budget.charge_words(STAGE, s.mul_cost_words(&g) + q.mul_cost_words(&g))?;
                let s_rest = s.exact_div(&g).ok_or_else(|| Error::invalid("cad", "internal: gcd does not divide"))?;
                let q_rest = q.exact_div(&g).ok_or_else(|| Error::invalid("cad", "internal: gcd does not divide"))?;
                if s_rest.as_constant().is_none() {
                    todo.push(s_rest.canonical_associate());
                }
                self.levels[l].push(g.canonical_associate());
                if q_rest.as_constant().is_none() {
                    q = q_rest.canonical_associate();
                    // g was coprime to every other member (it divides s): restart the scan
                    // for q's remaining part, skipping g by the equality check.
                    i = 0;
                    continue;
                }
                fresh = false;
                break;
            }
            if fresh {
                self.levels[l].push(q);
            }
        }
        Ok(())
    }
}

/// The projection factor set of `polys` for `order` (lowest level first). `eq_poly`: an
/// equational constraint of the top level's block (its factors must all be of the top level
/// for the reduced projection to be used; otherwise it is ignored).
///
/// # Errors
/// [`Error::Budget`] in stage `"CAD projection"` (or a polynomial operation's stage).
pub fn project(polys: &[MPoly], order: &[Var], eq_poly: Option<&MPoly>, budget: &Budget) -> Result<Projection> {
    project_with(polys, order, eq_poly, 1, budget, &Memo::default())
}

/// [`project`] with shared results, projecting the levels from the top down to `down_to`
/// (0-based; 1 is the whole projection): the levels below hold the polynomials projected onto
/// them, not projected further (what the order heuristic scores a partial order by).
///
/// # Errors
/// As [`project`].
pub fn project_with(polys: &[MPoly], order: &[Var], eq_poly: Option<&MPoly>, down_to: usize, budget: &Budget, memo: &Memo) -> Result<Projection> {
    Ok(project_bounded(polys, order, eq_poly, down_to, None, budget, memo)?.expect("invariant: without a bound the projection is complete"))
}

/// [`project_with`], abandoned (`Ok(None)`) as soon as the factors found so far have a sum of
/// total degrees above `bound`: a level's sum never decreases as factors are added (a
/// square-free part is taken before insertion, and a gcd split replaces a factor by pieces of
/// the same total degree), so the finished set's [`Projection::sotd`] would exceed it too. The
/// order heuristic's exact branch and bound: a candidate that cannot beat the best scored so
/// far stops before its remaining discriminants and resultants.
///
/// # Errors
/// As [`project`].
pub fn project_bounded(polys: &[MPoly], order: &[Var], eq_poly: Option<&MPoly>, down_to: usize, bound: Option<u64>, budget: &Budget, memo: &Memo) -> Result<Option<Projection>> {
    let n = order.len();
    let mut b = Builder { order, levels: vec![Vec::new(); n], budget, memo };
    for p in polys {
        b.add(p)?;
    }
    project_built(b, order, eq_poly, down_to.max(1), bound, budget)
}

/// The sum of total degrees of the factors found so far.
fn partial_sotd(levels: &[Vec<MPoly>]) -> u64 {
    levels.iter().flatten().map(|p| u64::from(p.total_degree())).sum()
}

/// Hong's projection (1990), complete without any well-orientedness condition: for every
/// factor `f` and each reductum `f*` of `f` (leading terms in the main variable removed one by
/// one), the leading coefficient of `f*` and the principal subresultant coefficients of `f*`
/// and its derivative; for every pair `f, g`, those of each reductum of `f` with `g`. Used when
/// lifting finds McCallum's set not well-oriented.
///
/// # Errors
/// [`Error::Budget`] in stage `"CAD projection"` (or a polynomial operation's stage).
pub fn project_hong(polys: &[MPoly], order: &[Var], budget: &Budget) -> Result<Projection> {
    let n = order.len();
    let memo = Memo::default();
    let mut b = Builder { order, levels: vec![Vec::new(); n], budget, memo: &memo };
    for p in polys {
        b.add(p)?;
    }
    for k in (1..n).rev() {
        let v = order[k];
        let fs = b.levels[k].clone();
        let reducta = |f: &MPoly| -> Result<Vec<MPoly>> {
            let mut out = Vec::new();
            let mut cs = f.coeffs_in_budgeted(v, STAGE, budget)?;
            // Every nonzero reductum, down to the one of degree 0 (its coefficient vanishing
            // too is what nullification needs).
            while !cs.is_empty() {
                budget.charge_words(STAGE, cs.iter().map(|c| c.len() as u128 + 1).sum::<u128>())?;
                let mut g = MPoly::zero();
                for (i, c) in cs.iter().enumerate() {
                    if !c.is_zero() {
                        g = &g + &(c * &MPoly::var(v).pow(i as u32));
                    }
                }
                out.push(g);
                cs.pop();
                while cs.last().is_some_and(MPoly::is_zero) {
                    cs.pop();
                }
            }
            Ok(out)
        };
        for f in &fs {
            for r in reducta(f)? {
                let lc = r.coeffs_in_budgeted(v, STAGE, budget)?.pop().expect("a nonzero reductum");
                b.add(&lc)?;
                if r.degree_in(v) >= 2 {
                    for p in r.subresultant_coeffs_budgeted(&r.derivative(v), v, budget)? {
                        b.add(&p)?;
                    }
                }
                if lc.as_constant().is_some() {
                    break;
                }
            }
        }
        for i in 0..fs.len() {
            for j in i + 1..fs.len() {
                for r in reducta(&fs[i])? {
                    if r.degree_in(v) == 0 {
                        break;
                    }
                    for p in r.subresultant_coeffs_budgeted(&fs[j], v, budget)? {
                        b.add(&p)?;
                    }
                    let lc = r.coeffs_in_budgeted(v, STAGE, budget)?.pop().expect("non-constant");
                    if lc.as_constant().is_some() {
                        break;
                    }
                }
            }
        }
    }
    Ok(Projection { order: order.to_vec(), levels: b.levels, eq: None, hong: true })
}

fn project_built(mut b: Builder<'_>, order: &[Var], eq_poly: Option<&MPoly>, down_to: usize, bound: Option<u64>, budget: &Budget) -> Result<Option<Projection>> {
    let over = |levels: &[Vec<MPoly>]| bound.is_some_and(|c| partial_sotd(levels) > c);
    let n = order.len();
    // The equational constraint's factors, if all are top-level.
    let mut eq: Option<Vec<usize>> = None;
    if let (Some(e), true) = (eq_poly, n > 0) {
        let top = order[n - 1];
        if e.contains_var(top) && e.content_in_budgeted(top, budget)?.as_constant().is_some() {
            let sq = e.square_free_part_budgeted(budget)?;
            let mut idx = Vec::new();
            for (i, f) in b.levels[n - 1].iter().enumerate() {
                budget.charge_words(STAGE, sq.mul_cost_words(f))?;
                if sq.exact_div(f).is_some() {
                    idx.push(i);
                }
            }
            if !idx.is_empty() {
                eq = Some(idx);
            }
        }
    }
    for k in (down_to..n).rev() {
        let v = order[k];
        let fs = b.levels[k].clone();
        if std::env::var_os("QEPLAN_CAD_DEBUG").is_some() {
            eprintln!("level {} ({v}): {} factors", k + 1, fs.len());
            for f in &fs {
                eprintln!("  {f}");
            }
        }
        let in_e = |i: usize| k == n - 1 && eq.as_ref().is_some_and(|e| e.contains(&i));
        let reduced = k == n - 1 && eq.is_some();
        for (i, f) in fs.iter().enumerate() {
            if reduced && !in_e(i) {
                continue;
            }
            let cs = f.coeffs_in_budgeted(v, STAGE, budget)?;
            for c in cs.iter().rev() {
                if c.is_zero() {
                    continue;
                }
                if c.as_constant().is_some() {
                    break;
                }
                b.add(c)?;
            }
            if f.degree_in(v) >= 2 {
                if over(&b.levels) {
                    return Ok(None);
                }
                let d = b.memo.discriminant(f, v, budget)?;
                b.add(&d)?;
            }
        }
        for i in 0..fs.len() {
            for j in i + 1..fs.len() {
                if reduced && !in_e(i) && !in_e(j) {
                    continue;
                }
                if over(&b.levels) {
                    return Ok(None);
                }
                let r = b.memo.resultant(&fs[i], &fs[j], v, budget)?;
                b.add(&r)?;
            }
        }
    }
    if over(&b.levels) {
        return Ok(None);
    }
    Ok(Some(Projection { order: order.to_vec(), levels: b.levels, eq, hong: false }))
}
