//! Exact witness points for a closed, true `ex` block (or counterexamples for a false `all`
//! block): step 6 of the driver (see [`super::driver`]'s header for the orders tried and why).
//!
//! Every point is verified exactly against the block's matrix: rational evaluation, and exact
//! sign evaluation of univariate polynomials at an algebraic value ([`value_at`] gives the value
//! of a polynomial at an algebraic number as an algebraic number).

use std::collections::BTreeMap;

use crate::algebraic::Real;
use crate::arith::{Interval, Rat};
use crate::budget::Budget;
use crate::error::{Error, Result};
use crate::logic::{Atom, Formula};
use crate::poly::{MPoly, UPoly, Var};

use super::driver::{simplify, Driver};
use super::onevar::decompose;
use super::RootTerm;

/// What a witness point is sought for: `ex vars: m` after the presolved variables were
/// eliminated by their equations `eqs`, reported in the block's written `order`.
#[derive(Clone, Copy)]
pub(super) struct Block<'a> {
    /// The matrix left after the linear equations.
    pub m: &'a Formula,
    /// Variables solved by linear equations, in the order they were solved, with their values.
    pub presolved: &'a [(Var, RootTerm)],
    /// Those equations, checked exactly with the point.
    pub eqs: &'a [Formula],
    /// The block's variables as written: the order of the returned point.
    pub order: &'a [Var],
}

/// A witness point, or why none: the variable forced to an irrational value, if that is why.
type PointTry = std::result::Result<Vec<(Var, Real)>, (Option<Var>, String)>;

impl Driver<'_> {
    /// An exact point for `ex vars: m` (closed, true), as described in the module header; the
    /// presolved variables get their values from their equations. `Ok(Err(why))` when no point
    /// can be given.
    ///
    /// Tried in turn: the written order, then the reverse of each true disjunct's elimination
    /// order (`hints`), then the written order reversed, each moving a variable forced to an
    /// irrational value last; a sub-elimination that needs CAD only ends that order. Last, a
    /// search ([`Self::point_search`]): rational sample values for all variables but one, the
    /// last decided by the one-variable decision. Every point is verified exactly.
    pub(super) fn point(
        &mut self,
        vars: &[Var],
        b: Block<'_>,
        hints: &[Vec<Var>],
        depth: u8,
    ) -> Result<std::result::Result<Vec<(Var, Real)>, String>> {
        let Block { m, presolved, order, .. } = b;
        let mut orders: Vec<Vec<Var>> = vec![vars.to_vec()];
        let reversed: Vec<Var> = vars.iter().rev().copied().collect();
        for h in hints.iter().chain(std::iter::once(&reversed)) {
            // A hint lists the variables it eliminated; the others (absent) go first.
            let mut o: Vec<Var> = vars.iter().copied().filter(|v| !h.contains(v)).collect();
            o.extend(h.iter().copied().filter(|v| vars.contains(v)));
            if !orders.contains(&o) {
                orders.push(o);
            }
        }
        // Why no point: an irrational value that would have to be substituted is the real
        // obstacle, so it is preferred to a sub-elimination that needed CAD.
        let mut why: Option<String> = None;
        let mut why_cad: Option<String> = None;
        for o in &orders {
            match self.point_moving_irrational(o, b) {
                Ok(Ok(pt)) => return Ok(Ok(pt)),
                Ok(Err(w)) => {
                    why.get_or_insert(w);
                }
                Err(Error::Unsupported { what, .. }) => {
                    why_cad.get_or_insert(what);
                }
                Err(e) => return Err(e),
            }
        }
        let why = why.or(why_cad);
        if let Some(pt) = self.point_search(vars, b)? {
            return Ok(Ok(pt));
        }
        if depth < 2 && presolved.is_empty() {
            if let Some(pt) = self.point_by_parts(vars, m, order, depth + 1)? {
                return Ok(Ok(pt));
            }
        }
        Ok(Err(why.unwrap_or_else(|| "no value was found".to_string())))
    }

    /// A point from the parts of `m`: a true disjunct on its own, or a conjunction whose atoms
    /// share no variable across groups, one point per group (each group may then have its own
    /// irrational coordinate: `x^2 = 2 and y^2 = 3`). Each part's point is verified exactly, and
    /// the groups' formulas have disjoint variables, so together they verify `m`.
    fn point_by_parts(&mut self, vars: &[Var], m: &Formula, order: &[Var], depth: u8) -> Result<Option<Vec<(Var, Real)>>> {
        if let Formula::Or(ds) = m {
            for d in ds {
                let sub: Vec<Var> = d.all_vars().into_iter().filter(|v| vars.contains(v)).collect();
                if let Ok(pt) = self.point(&sub, Block { m: d, presolved: &[], eqs: &[], order: &sub }, &[], depth)? {
                    return Ok(Some(assemble(order, &pt)));
                }
            }
            return Ok(None);
        }
        let parts: Vec<Formula> = match m {
            Formula::And(v) => v.clone(),
            _ => return Ok(None),
        };
        // Group the conjuncts by shared variables.
        let mut groups: Vec<(Vec<Var>, Vec<Formula>)> = Vec::new();
        for p in parts {
            let pv = p.all_vars();
            let (mut joined, rest): (Vec<_>, Vec<_>) = groups.into_iter().partition(|(gv, _)| gv.iter().any(|v| pv.contains(v)));
            groups = rest;
            let mut g = (pv, vec![p]);
            for (gv, gf) in joined.drain(..) {
                g.0.extend(gv);
                g.1.extend(gf);
            }
            g.0.sort_by_key(|v| v.name());
            g.0.dedup();
            groups.push(g);
        }
        if groups.len() < 2 {
            return Ok(None);
        }
        let mut pt: Vec<(Var, Real)> = Vec::new();
        for (gv, gf) in groups {
            let sub: Vec<Var> = gv.into_iter().filter(|v| vars.contains(v)).collect();
            match self.point(&sub, Block { m: &Formula::and(gf), presolved: &[], eqs: &[], order: &sub }, &[], depth)? {
                Ok(p) => pt.extend(p),
                Err(_) => return Ok(None),
            }
        }
        Ok(Some(assemble(order, &pt)))
    }

    /// [`Self::point_in_order`] in the order `vars`, moving a variable forced to an irrational
    /// value last and trying again (the last variable may be algebraic): at most one try per
    /// variable.
    fn point_moving_irrational(
        &mut self,
        vars: &[Var],
        b: Block<'_>,
    ) -> Result<std::result::Result<Vec<(Var, Real)>, String>> {
        let mut vs = vars.to_vec();
        let mut why = String::new();
        for _ in 0..vars.len().max(1) {
            let tried = match self.point_in_order(&vs, b) {
                // After a move, a sub-elimination that needs CAD leaves the irrational value as
                // the reason.
                Err(Error::Unsupported { .. }) if !why.is_empty() => return Ok(Err(why)),
                other => other?,
            };
            match tried {
                Ok(pt) => return Ok(Ok(pt)),
                Err((Some(y), w)) if vs.last() != Some(&y) => {
                    vs.retain(|&v| v != y);
                    vs.push(y);
                    why = w;
                }
                Err((_, w)) => return Ok(Err(w)),
            }
        }
        Ok(Err(why))
    }

    /// The fallback search: for each variable `y` as the last, the others take rational values
    /// from [`SEARCH_VALUES`] (at most [`SEARCH_TRIES`] combinations in all), and the
    /// one-variable decision picks `y` in what is left. `None` when no combination works: a
    /// witness then needs two irrational coordinates at once, or values outside the samples.
    fn point_search(
        &mut self,
        vars: &[Var],
        b: Block<'_>,
    ) -> Result<Option<Vec<(Var, Real)>>> {
        let Block { m, .. } = b;
        let budget = self.budget;
        let values: Vec<Rat> = SEARCH_VALUES.iter().map(|&(n, d)| Rat::frac(n, d)).collect();
        // Split the tries over the choices of the last variable, so many variables cost no more.
        let per_last = (SEARCH_TRIES / vars.len().max(1)).max(values.len());
        for &y in vars.iter().rev() {
            let others: Vec<Var> = vars.iter().copied().filter(|&v| v != y).collect();
            // Combination c gives the j-th other variable the j-th digit of c in base |values|.
            let total = values.len().checked_pow(others.len() as u32).unwrap_or(usize::MAX).min(per_last);
            for c in 0..total {
                budget.spend("witness search", 1 + others.len() as u64)?;
                let mut rest = c;
                let mut rats: BTreeMap<Var, Rat> = BTreeMap::new();
                for &v in &others {
                    rats.insert(v, values[rest % values.len()].clone());
                    rest /= values.len();
                }
                let phi = subst_rats(m, &rats, budget)?;
                if !phi.all_vars().iter().all(|&v| v == y) {
                    continue;
                }
                let Some(r) = pick_cell(y, &phi, budget)? else { continue };
                let last = match r.as_rat() {
                    Some(q) => {
                        rats.insert(y, q.clone());
                        None
                    }
                    None => Some((y, r)),
                };
                if let Ok(pt) = self.finish_point(rats, last, b)? {
                    return Ok(Some(pt));
                }
            }
        }
        Ok(None)
    }

    /// [`Self::point`] with the variables chosen in the order `vars`; a failure names the
    /// variable forced to an irrational value, if that was the reason.
    fn point_in_order(
        &mut self,
        vars: &[Var],
        b: Block<'_>,
    ) -> Result<PointTry> {
        let Block { m, .. } = b;
        let budget = self.budget;
        let mut rats: BTreeMap<Var, Rat> = BTreeMap::new();
        let mut last: Option<(Var, Real)> = None;
        // The sub-eliminations are not part of the reported method.
        let mut sub = Driver { opts: self.opts, params: Vec::new(), assumptions: Vec::new(), used: BTreeMap::new(), notes: Vec::new(), budget };
        for (i, &y) in vars.iter().enumerate() {
            let phi = subst_rats(m, &rats, budget)?;
            let inner = &vars[i + 1..];
            let psi = if inner.is_empty() {
                phi
            } else {
                let ds = sub.exists(inner, &phi, false)?;
                simplify(&Formula::or(ds.into_iter().map(|(g, _)| g).collect()), budget)?
            };
            let Some(r) = pick_cell(y, &psi, budget)? else {
                return Ok(Err((None, format!("no value of `{y}` was found (internal inconsistency)"))));
            };
            match r.as_rat() {
                Some(q) => {
                    rats.insert(y, q.clone());
                }
                None if inner.is_empty() => last = Some((y, r)),
                None => {
                    return Ok(Err((
                        Some(y),
                        format!(
                            "`{y}` must take an irrational algebraic value ({}) and substituting algebraic values into the remaining variables is not implemented",
                            r.to_decimal(20)
                        ),
                    )))
                }
            }
        }
        self.finish_point(rats, last, b)
    }

    /// The presolved variables from their equations, exact verification of the equations and
    /// the matrix, and the point in the block's written order.
    fn finish_point(
        &mut self,
        mut rats: BTreeMap<Var, Rat>,
        last: Option<(Var, Real)>,
        b: Block<'_>,
    ) -> Result<PointTry> {
        let Block { m, presolved, eqs, order } = b;
        let budget = self.budget;
        // Presolved variables whose value depends on the irrational last coordinate `y`: their
        // value as a polynomial in `y` (constant pivots give rational-coefficient polynomials).
        let mut exprs: Vec<(Var, UPoly)> = Vec::new();
        for (x, t) in presolved.iter().rev() {
            let lookup = |v: Var| rats.get(&v).cloned();
            match (t.a.eval(&lookup), t.d.eval(&lookup)) {
                (Some(n), Some(dn)) if !dn.is_zero() && t.b.is_zero() => {
                    rats.insert(*x, n / dn);
                    continue;
                }
                _ => {}
            }
            let in_last = (|| -> Result<Option<UPoly>> {
                let Some((y, _)) = last.as_ref() else { return Ok(None) };
                if !t.b.is_zero() {
                    return Ok(None);
                }
                let Some(d) = subst_rats_poly(&t.d, &rats, budget)?.as_constant().filter(|d| !d.is_zero()) else { return Ok(None) };
                let mut a = subst_rats_poly(&t.a, &rats, budget)?;
                for (v, e) in &exprs {
                    if a.contains_var(*v) {
                        a = a.subst_budgeted(*v, &MPoly::from_upoly(e, *y), "witness search", budget)?;
                    }
                }
                if !a.vars().iter().all(|v| v == y) {
                    return Ok(None);
                }
                let Some(u) = a.to_upoly_budgeted(*y, "witness search", budget)? else { return Ok(None) };
                Ok(Some(u.mul_budgeted(&UPoly::constant(Rat::one() / d), "witness search", budget)?))
            })()?;
            match in_last {
                Some(u) => exprs.push((*x, u)),
                None => {
                    return Ok(Err((
                        None,
                        format!(
                            "`{x}` is given by an equation in the irrational value of `{}`, and rational-function values at algebraic numbers are not implemented",
                            last.as_ref().map_or("?", |(v, _)| v.name())
                        ),
                    )))
                }
            }
        }
        // Verify exactly: the solved equations and the matrix (the presolved variables that
        // depend on `y` replaced by their polynomials in `y`).
        let mut check = eqs.to_vec();
        check.push(m.clone());
        let mut full = subst_rats(&Formula::and(check), &rats, budget)?;
        if let Some((y, _)) = &last {
            let subs: Vec<(Var, MPoly)> = exprs.iter().map(|(v, e)| (*v, MPoly::from_upoly(e, *y))).collect();
            let mut failed = None;
            full = Formula::fold_constants(&full.map_atoms(&mut |a: &Atom| {
                if failed.is_some() {
                    return Formula::Atom(a.clone());
                }
                match a.poly.subst_all_budgeted(subs.iter().map(|(v, q)| (*v, q)), "witness search", budget) {
                    Ok(p) => Formula::atom(p, a.rel),
                    Err(e) => {
                        failed = Some(e);
                        Formula::Atom(a.clone())
                    }
                }
            }));
            if let Some(e) = failed {
                return Err(e.into());
            }
        }
        let ok = match &last {
            None => full.eval(&|v| rats.get(&v).cloned()) == Some(true),
            Some((y, r)) => holds_at(&full, *y, r, budget)?,
        };
        if !ok {
            return Ok(Err((None, "the computed point failed exact verification (a bug; please report it)".to_string())));
        }
        let mut pt = Vec::with_capacity(order.len());
        for &v in order {
            match (&last, rats.get(&v), exprs.iter().find(|(w, _)| *w == v)) {
                (Some((y, r)), _, _) if *y == v => pt.push((v, r.clone())),
                (_, Some(q), _) => pt.push((v, Real::from_rat(q.clone()))),
                (Some((_, r)), None, Some((_, e))) => pt.push((v, value_at(e, r, budget)?)),
                // Does not occur: any value.
                _ => pt.push((v, Real::zero())),
            }
        }
        Ok(Ok(pt))
    }
}

/// The point in the variable order `order`, from values by variable (a variable without one
/// does not occur: any value, 0).
fn assemble(order: &[Var], pt: &[(Var, Real)]) -> Vec<(Var, Real)> {
    order.iter().map(|&v| (v, pt.iter().find(|(w, _)| *w == v).map_or_else(Real::zero, |(_, r)| r.clone()))).collect()
}

/// The rational values the fallback witness search tries, simplest first.
const SEARCH_VALUES: [(i64, i64); 13] = [(0, 1), (1, 1), (-1, 1), (2, 1), (-2, 1), (1, 2), (-1, 2), (3, 1), (-3, 1), (1, 3), (-1, 3), (10, 1), (-10, 1)];

/// Combinations of [`SEARCH_VALUES`] the witness search tries in all (split over the choices
/// of the last variable, at least one pass over the values each).
const SEARCH_TRIES: usize = 600;

/// An enclosure `[a, b]` of `p` over `[lo, hi]`: the Taylor expansion at the midpoint `m` with
/// radius `r`, `|p(m + s) - p(m)| <= sum_{k >= 1} |p_k| r^k`.
pub fn enclose(p: &UPoly, lo: &Rat, hi: &Rat) -> (Rat, Rat) {
    let two = Rat::from_i64(2);
    let m = (lo + hi) / two.clone();
    let r = (hi - lo) / two;
    let taylor = p.shift(&m);
    let c = taylor.coeffs();
    let Some(c0) = c.first().cloned() else { return (Rat::zero(), Rat::zero()) };
    let mut e = Rat::zero();
    let mut rk = Rat::one();
    for ck in &c[1..] {
        rk = &rk * &r;
        e += &ck.abs() * &rk;
    }
    (&c0 - &e, &c0 + &e)
}

/// `p(c)` as an exact real: a root of `Res_t(q(t), y - p(t))` for the defining polynomial `q`
/// of `c`, picked by refining `c` until the enclosure of `p` over its interval meets one root.
///
/// # Errors
/// [`Error::Budget`] from the resultant, root isolation or refinement.
///
/// # Complexity
/// One resultant of degree `deg q` in `y`, its root isolation, and refinement of `c` until the
/// roots of the resultant near `p(c)` are told apart.
pub fn value_at(p: &UPoly, c: &Real, budget: &Budget) -> Result<Real> {
    if let Some(q) = c.as_rat() {
        // Horner at a rational: n products on values growing to bits(p) + n bits(q).
        let (n, b) = (p.coeffs().len() as u64, q.bit_len() as u64 + 1);
        let grown = p.max_bits().saturating_add(n.saturating_mul(b));
        budget.charge_words("verification", 4 * u128::from(n) * (crate::budget::cost::mul(grown, b) + crate::budget::cost::mul(grown, grown)))?;
        return Ok(Real::from_rat(p.eval(q)));
    }
    let q = UPoly::from(c.defining_poly().expect("invariant: irrational reals have a defining polynomial"));
    // p(c) = (p mod q)(c) since q(c) = 0: a smaller resultant, and a constant remainder is the
    // value itself.
    let reduced;
    let p = if p.degree() >= q.degree() {
        reduced = p.div_rem_budgeted(&q, "verification", budget)?.1;
        if let Some(v) = reduced.as_constant() {
            return Ok(Real::from_rat(v));
        }
        &reduced
    } else {
        p
    };
    let (t, y) = (Var::new("t_of_value"), Var::new("value_of_p"));
    let diff = &MPoly::var(y) - &MPoly::from_upoly(p, t);
    let res = MPoly::from_upoly(&q, t).resultant_budgeted(&diff, t, budget)?;
    let ru = res.to_upoly_budgeted(y, "verification", budget)?.expect("invariant: the resultant is a polynomial in y alone");
    let roots: Vec<Real> = Real::roots_of(&ru, budget)?.into_iter().map(|(r, _)| r).collect();
    if roots.len() == 1 {
        return Ok(roots[0].clone());
    }
    let mut width = c.width();
    loop {
        budget.spend("verification", 1)?;
        let (lo, hi) = c.enclosure();
        // The interval Taylor shift in `enclose`, charged by bits (its centre has the ends' size).
        budget.charge_words("verification", 2 * p.shift_words(if lo.bit_len() > hi.bit_len() { &lo } else { &hi }))?;
        let (a, b) = enclose(p, &lo, &hi);
        let mut hits: Vec<&Real> = Vec::new();
        for r in &roots {
            if r.cmp_rat_budgeted(&a, budget)? != std::cmp::Ordering::Less && r.cmp_rat_budgeted(&b, budget)? != std::cmp::Ordering::Greater {
                hits.push(r);
            }
        }
        if let [one] = hits.as_slice() {
            return Ok((*one).clone());
        }
        width = width / Rat::from_i64(16);
        c.refine_budgeted(&width, budget)?;
    }
}

/// `m` with the given rational values substituted (constant atoms folded).
fn subst_rats(m: &Formula, rats: &BTreeMap<Var, Rat>, budget: &Budget) -> Result<Formula> {
    let mut failed = None;
    let f = Formula::fold_constants(&m.map_atoms(&mut |a: &Atom| {
        if failed.is_some() {
            return Formula::Atom(a.clone());
        }
        match subst_rats_poly(&a.poly, rats, budget) {
            Ok(p) => Formula::atom(p, a.rel),
            Err(e) => {
                failed = Some(e);
                Formula::Atom(a.clone())
            }
        }
    }));
    match failed {
        Some(e) => Err(e),
        None => Ok(f),
    }
}

/// `p` with the given rational values substituted (charged by bits first).
fn subst_rats_poly(p: &MPoly, rats: &BTreeMap<Var, Rat>, budget: &Budget) -> Result<MPoly> {
    let mut p = p.clone();
    for (v, q) in rats {
        if p.contains_var(*v) {
            p = p.subst_rat_budgeted(*v, q, "witness search", budget)?;
        }
    }
    Ok(p)
}

/// Whether the quantifier-free `phi` (no variable but `y`) holds at `y = r`, exactly.
fn holds_at(phi: &Formula, y: Var, r: &Real, budget: &Budget) -> Result<bool> {
    phi.eval_with(&mut |a: &Atom| {
        let Some(u) = a.poly.to_upoly_budgeted(y, "one-variable decision", budget)? else {
            return Err(Error::unsupported(format!("atom `{a}` has variables other than `{y}`"), None));
        };
        Ok(a.rel.holds(r.sign_of_budgeted(&u, budget)?))
    })
}

/// A point where the quantifier-free `phi` (no variable but `y`) holds, preferring a rational
/// one (an open cell's sample or a rational root) over an irrational root; `None` if `phi` holds
/// nowhere.
pub(super) fn pick_cell(y: Var, phi: &Formula, budget: &Budget) -> Result<Option<Real>> {
    let mut polys: Vec<UPoly> = Vec::new();
    for a in phi.atoms() {
        let u = a.poly.to_upoly_budgeted(y, "one-variable decision", budget)?.ok_or_else(|| {
            Error::unsupported(format!("atom `{a}` has variables other than `{y}`"), None)
        })?;
        if u.degree().unwrap_or(0) > 0 && !polys.contains(&u) {
            polys.push(u);
        }
    }
    let cells = decompose(&polys, &Interval::whole(), budget)?;
    let mut irrational = None;
    for c in cells {
        budget.spend("sign evaluation", 1)?;
        let s = c.sample();
        if (s.is_rational() || irrational.is_none()) && holds_at(phi, y, &s, budget)? {
            if s.is_rational() {
                return Ok(Some(s));
            }
            irrational = Some(s);
        }
    }
    Ok(irrational)
}
