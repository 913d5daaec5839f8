//! The lifting phase: stacks over sample points, with truth values propagated as soon as they
//! are known (partial CAD, Collins–Hong 1991).
//!
//! A cell of level `k` has `k` exact coordinates (rational on sectors, algebraic on sections)
//! and the signs of the factors of every level up to `k` on it. Its stack comes from the roots
//! of the level-`k+1` factors over its sample ([`super::sample::roots_over`]), merged exactly;
//! sectors get the simplest rational between neighbouring sections. The signs on a child are
//! known without evaluation where a factor vanishes (its own sections, nullified factors) and
//! otherwise evaluated at the sample, where the factor is known not to vanish (so interval
//! refinement decides).
//!
//! Truth: the matrix is evaluated in three-valued logic as soon as a cell is built; a cell
//! whose value is already decided by the atoms of its levels is not lifted further. An `ex`
//! level stops at its first true child, an `all` level at its first false one; sectors are
//! tried before sections (their samples are rational, so cheaper).
//!
//! Well-orientedness: McCallum's projection needs that no factor vanishes identically over a
//! cell of positive dimension; lifting checks it and reports the failure.

use crate::algebraic::Real;
use crate::arith::{Rat, Rel, Sign};
use crate::budget::Budget;
use crate::error::{Error, Result};
use crate::logic::Formula;
use crate::poly::Var;
use crate::qe::Quantifier;

use super::projection::Projection;
use super::sample::{isolate_at, isolate_enclosed, merge_roots, roots_over, sector_samples, sign_at, sign_by_intervals, sign_nonzero, signed_subresultants, Point, RootsOver};

const STAGE: &str = "CAD lifting";

/// A cell of the decomposition.
#[derive(Clone, Debug)]
pub struct Cell {
    /// 1-based index per level.
    pub index: Vec<usize>,
    pub coords: Vec<Real>,
    /// Per level: is the cell a section there.
    pub section: Vec<bool>,
    /// Per level, per factor of that level: the sign on the cell (`None`: not needed, in the
    /// sectors of an equational constraint).
    pub signs: Vec<Vec<Option<Sign>>>,
    /// A truth value fixed by an equational constraint (the constraint fails on the sector).
    pub fixed: Option<bool>,
    /// A top-level section isolated by Sturm counts ([`super::sample::isolate_at`]): its
    /// root lies in this open interval and is a root of this factor; the last coordinate is
    /// then only the interval's left end, made exact on demand ([`Lifter::exact_top`]).
    pub top_interval: Option<(Rat, Rat, usize)>,
}

impl Cell {
    pub fn root() -> Cell {
        Cell { index: Vec::new(), coords: Vec::new(), section: Vec::new(), signs: Vec::new(), fixed: None, top_interval: None }
    }
    pub fn level(&self) -> usize {
        self.coords.len()
    }
    fn dimension(&self) -> usize {
        self.section.iter().filter(|s| !**s).count()
    }
}

/// An atom of the matrix as a product of factors.
#[derive(Clone, Debug)]
pub struct FactoredAtom {
    pub constant: Sign,
    pub factors: Vec<(usize, usize, u32)>,
    pub rel: Rel,
}

/// The matrix with factored atoms.
#[derive(Clone, Debug)]
pub enum Matrix {
    Const(bool),
    Atom(usize),
    And(Vec<Matrix>),
    Or(Vec<Matrix>),
    Not(Box<Matrix>),
}

impl Matrix {
    /// Build from a quantifier-free formula, factoring each atom over the projection.
    pub fn build(f: &Formula, proj: &Projection, atoms: &mut Vec<FactoredAtom>, budget: &Budget) -> Result<Matrix> {
        Ok(match f {
            Formula::True => Matrix::Const(true),
            Formula::False => Matrix::Const(false),
            Formula::Atom(a) => {
                let (c, factors) = proj.factorize(&a.poly, budget)?;
                atoms.push(FactoredAtom { constant: c.sign(), factors, rel: a.rel });
                Matrix::Atom(atoms.len() - 1)
            }
            Formula::And(v) => Matrix::And(v.iter().map(|g| Matrix::build(g, proj, atoms, budget)).collect::<Result<_>>()?),
            Formula::Or(v) => Matrix::Or(v.iter().map(|g| Matrix::build(g, proj, atoms, budget)).collect::<Result<_>>()?),
            Formula::Not(g) => Matrix::Not(Box::new(Matrix::build(g, proj, atoms, budget)?)),
            Formula::Implies(a, b) => Matrix::Or(vec![
                Matrix::Not(Box::new(Matrix::build(a, proj, atoms, budget)?)),
                Matrix::build(b, proj, atoms, budget)?,
            ]),
            Formula::Equiv(a, b) => {
                let (x, y) = (Matrix::build(a, proj, atoms, budget)?, Matrix::build(b, proj, atoms, budget)?);
                Matrix::Or(vec![
                    Matrix::And(vec![x.clone(), y.clone()]),
                    Matrix::And(vec![Matrix::Not(Box::new(x)), Matrix::Not(Box::new(y))]),
                ])
            }
            Formula::Exists(..) | Formula::Forall(..) => {
                return Err(Error::invalid("cad", "internal: the CAD matrix must be quantifier-free"));
            }
        })
    }

    /// Three-valued evaluation on a cell: `None` when an atom needed is not yet determined.
    pub fn eval(&self, atoms: &[FactoredAtom], cell: &Cell) -> Option<bool> {
        match self {
            Matrix::Const(b) => Some(*b),
            Matrix::Atom(i) => atom_value(&atoms[*i], cell),
            Matrix::Not(m) => m.eval(atoms, cell).map(|b| !b),
            Matrix::And(v) => Matrix::junction(v, false, atoms, cell),
            Matrix::Or(v) => Matrix::junction(v, true, atoms, cell),
        }
    }
}

impl Matrix {
    /// A conjunction (`absorbing = false`) or disjunction (`true`): the absorbing value as soon
    /// as one part has it, else the other value once every part is known.
    fn junction(v: &[Matrix], absorbing: bool, atoms: &[FactoredAtom], cell: &Cell) -> Option<bool> {
        let mut known = true;
        for m in v {
            match m.eval(atoms, cell) {
                Some(b) if b == absorbing => return Some(absorbing),
                Some(_) => {}
                None => known = false,
            }
        }
        known.then_some(!absorbing)
    }
}

fn atom_value(a: &FactoredAtom, cell: &Cell) -> Option<bool> {
    let mut s = a.constant;
    let mut unknown = false;
    for &(l, i, e) in &a.factors {
        match cell.signs.get(l).and_then(|v| v[i]) {
            Some(Sign::Zero) => return Some(a.rel.holds(Sign::Zero)),
            Some(t) => {
                if e % 2 == 1 {
                    s = s * t;
                }
            }
            None => unknown = true,
        }
    }
    if unknown {
        None
    } else {
        Some(a.rel.holds(s))
    }
}

/// The lifting engine for one problem.
pub struct Lifter<'a> {
    pub proj: &'a Projection,
    /// Number of free variables (levels `0..free`).
    pub free: usize,
    /// Quantifier of each level `free..n`.
    pub quants: Vec<Quantifier>,
    pub matrix: Matrix,
    pub atoms: Vec<FactoredAtom>,
    /// Cells built per level.
    pub cells: Vec<u64>,
    pub budget: &'a Budget,
    /// Set when a factor vanished identically over a cell of positive dimension (McCallum's
    /// projection does not apply; the caller switches to Hong's).
    pub not_well_oriented: bool,
    /// Levels from this one (0-based) up are decided on sectors only ([`sectors_suffice`]):
    /// `n` when every cell is needed.
    pub sectors_from: usize,
    /// Whether a deciding cell's exact coordinates are wanted (a sentence's witness): a
    /// top-level section isolated by an interval is then made exact ([`Lifter::exact_top`]),
    /// which needs a norm; with free variables no path is used, so none is computed.
    pub want_path: bool,
    /// Per polynomial of the lower levels, the basis factors whose zeros are its zeros
    /// ([`Lifter::nonzero_by_factors`]; `None`: not found so). Start empty.
    pub support: crate::hash::FastMap<crate::poly::MPoly, Option<Vec<(usize, usize)>>>,
}

/// Whether the innermost block's levels may be decided on their full-dimensional cells only
/// (sectors at every one of its levels), as QEPCAD B's full-dimensional option does, but only
/// where it is exact: for `ex` with an open matrix (every atom strict: `<`, `>`, `<>`), the set
/// of the block's variables where the matrix holds (the other variables fixed at any point)
/// is open, and a nonempty open set meets a cell of full dimension of every decomposition
/// (the others have empty interior), on which the matrix is then true throughout; for `all`
/// with a closed matrix (every atom `<=`, `>=`, `=`), the same holds for its negation. Lower
/// levels are untouched, so solution formulas and outer blocks see every cell.
pub fn sectors_suffice(matrix: &Formula, q: Quantifier) -> bool {
    match q {
        Quantifier::Exists => is_open(matrix, true),
        Quantifier::Forall => is_open(matrix, false),
    }
}

/// `open = true`: whether the formula defines an open set by the form of its atoms (strict
/// ones open); `open = false`: a closed set (non-strict ones closed). Constants are both.
fn is_open(f: &Formula, open: bool) -> bool {
    match f {
        Formula::True | Formula::False => true,
        Formula::Atom(a) => matches!(a.rel, Rel::Lt | Rel::Gt | Rel::Ne) == open,
        Formula::Not(g) => is_open(g, !open),
        Formula::And(v) | Formula::Or(v) => v.iter().all(|g| is_open(g, open)),
        Formula::Implies(a, b) => is_open(a, !open) && is_open(b, open),
        Formula::Equiv(..) | Formula::Exists(..) | Formula::Forall(..) => false,
    }
}

impl Lifter<'_> {
    /// Words for a budget error: the level being lifted and the cells built.
    pub fn reached(&self) -> String {
        let per: Vec<String> = self.cells.iter().map(u64::to_string).collect();
        let total: u64 = self.cells.iter().sum();
        let deepest = self.cells.iter().rposition(|&c| c > 0).map_or(1, |l| l + 1);
        format!("CAD lifting at level {deepest} of {}: {total} cells built (per level {})", self.proj.order.len(), per.join(", "))
    }
}

/// The outcome of deciding a cell of a quantified level.
pub struct Decided {
    pub truth: bool,
    /// The coordinates of the cell that decided (for a witness or counterexample).
    pub path: Vec<Real>,
}

impl Lifter<'_> {
    fn n(&self) -> usize {
        self.proj.order.len()
    }

    /// The stack over `cell` (its children at the next level).
    pub fn stack(&mut self, cell: &Cell) -> Result<Vec<Cell>> {
        let k = cell.level();
        let n = self.n();
        let budget = self.budget;
        budget.spend(STAGE, 1)?;
        let y = self.proj.order[k];
        let fs = &self.proj.levels[k];
        let vars: Vec<Var> = self.proj.order[..k].to_vec();
        let pt = Point::new(&vars, &cell.coords);
        let mut eq: Option<&Vec<usize>> = if k == n - 1 { self.proj.eq.as_ref() } else { None };
        // A constraint factor that vanishes identically over this cell (a point: over a cell of
        // positive dimension it is a well-orientedness failure, found below) makes the
        // constraint hold on the whole fiber: the stack is then built from every factor.
        if let Some(e) = eq {
            for &i in e {
                if let RootsOver::Nullified = super::sample::nullified_at(&fs[i], y, pt, budget)? {
                    eq = None;
                    break;
                }
            }
        }
        let algebraic = cell.coords.iter().filter(|r| r.as_rat().is_none()).count();
        if k == n - 1 && eq.is_none() && algebraic >= 2 {
            if !EXACT_ONLY.with(std::cell::Cell::get) {
                if let Some(out) = self.enclosed_top_stack(cell)? {
                    return Ok(out);
                }
            }
            count(|c| c.sturm += 1);
            return self.top_stack(cell);
        }
        let mut nullified = vec![false; fs.len()];
        let mut items: Vec<(Real, usize)> = Vec::new();
        for (i, f) in fs.iter().enumerate() {
            if eq.is_some_and(|e| !e.contains(&i)) {
                continue;
            }
            match roots_over(f, y, pt, budget)? {
                RootsOver::Nullified => {
                    if cell.dimension() > 0 && !self.proj.hong {
                        self.not_well_oriented = true;
                        return Err(Error::unsupported(
                            format!(
                                "CAD: the projection factor `{f}` vanishes identically over a cell of dimension {} (McCallum's projection is not well-oriented here; Hong's projection is not implemented yet)",
                                cell.dimension()
                            ),
                            Some("try another variable order with --order".to_string()),
                        ));
                    }
                    nullified[i] = true;
                }
                RootsOver::Roots(rs) => items.extend(rs.into_iter().map(|r| (r, i))),
            }
        }
        let sections = merge_roots(items, budget)?;
        let roots: Vec<Real> = sections.iter().map(|(r, _)| r.clone()).collect();
        let sectors = sector_samples(&roots, budget)?;
        // The factors with the cell's rational coordinates substituted once for the whole
        // stack (each child then substitutes only its own last coordinate).
        let rats: Vec<(Var, &Rat)> = vars.iter().zip(&cell.coords).filter_map(|(v, r)| r.as_rat().map(|q| (*v, q))).collect();
        let based: Vec<crate::poly::MPoly> = if rats.is_empty() { Vec::new() } else { fs.iter().map(|f| f.subst_rats_budgeted(&rats, STAGE, budget)).collect::<std::result::Result<_, _>>()? };
        let base = |i: usize| if based.is_empty() { &fs[i] } else { &based[i] };
        let mut out: Vec<Cell> = Vec::with_capacity(2 * roots.len() + 1);
        let mut vars_y = vars.clone();
        vars_y.push(y);
        for j in 0..(2 * roots.len() + 1) {
            let is_section = j % 2 == 1;
            let value = if is_section { roots[j / 2].clone() } else { Real::from_rat(sectors[j / 2].clone()) };
            let mut coords = cell.coords.clone();
            coords.push(value);
            let child_pt = Point::new(&vars_y, &coords);
            let mut signs = Vec::with_capacity(fs.len());
            let mut fixed = None;
            if !is_section && eq.is_some() {
                // Off the constraint's sections the constraint fails.
                let q = self.quants.last().copied().unwrap_or(Quantifier::Exists);
                fixed = Some(q == Quantifier::Forall);
                signs = vec![None; fs.len()];
            } else {
                for i in 0..fs.len() {
                    // (A section's sign could be read off the sector below, but evaluating it
                    // refines the section's coordinate, which the stacks above it need.)
                    let s = if nullified[i] || (is_section && sections[j / 2].1.contains(&i)) {
                        Sign::Zero
                    } else if eq.is_some_and(|e| !e.contains(&i)) {
                        // Not a boundary of this stack: it may vanish at the section.
                        sign_at(base(i), child_pt, budget)?
                    } else {
                        sign_nonzero(base(i), child_pt, budget)?
                    };
                    signs.push(Some(s));
                }
            }
            let mut index = cell.index.clone();
            index.push(j + 1);
            let mut section = cell.section.clone();
            section.push(is_section);
            let mut all_signs = cell.signs.clone();
            all_signs.push(signs);
            out.push(Cell { index, coords, section, signs: all_signs, fixed, top_interval: None });
        }
        self.count_cells(k, out.len());
        Ok(out)
    }

    /// Count a stack of `n` cells built at level `k + 1` and tell the progress hook.
    fn count_cells(&mut self, k: usize, n: usize) {
        if self.cells.len() <= k {
            self.cells.resize(k + 1, 0);
        }
        let before: u64 = self.cells.iter().sum();
        self.cells[k] += n as u64;
        super::report_progress(before, before + n as u64, k + 1);
    }

    /// The sign on `cell` of a polynomial in the levels below the cell's own (`None` when it is
    /// not a product of projection factors, or a factor's sign is not recorded): the product
    /// of its factors' recorded signs, exactly.
    fn sign_by_factors(&self, p: &crate::poly::MPoly, cell: &Cell) -> Result<Option<Sign>> {
        let (c, factors) = match self.proj.factorize(p, self.budget) {
            Ok(x) => x,
            Err(Error::Budget(b)) => return Err(Error::Budget(b)),
            Err(_) => return Ok(None),
        };
        let mut s = c.sign();
        for (l, i, e) in factors {
            let Some(t) = cell.signs.get(l).and_then(|v| v[i]) else { return Ok(None) };
            if t == Sign::Zero {
                return Ok(Some(Sign::Zero));
            }
            if e % 2 == 1 {
                s = s * t;
            }
        }
        Ok(Some(s))
    }

    /// Whether a polynomial in the levels below the cell's own is nonzero on `cell`, from the
    /// recorded signs (`None`: not known that way). Beyond [`Lifter::sign_by_factors`]: the
    /// basis keeps square-free parts, so a resultant or discriminant may be `prod b^e * rest`
    /// with basis factors `b` dividing it and a `rest` whose irreducible factors all divide the
    /// product of those `b` (checked by gcds, once per polynomial). Then it vanishes exactly
    /// where one of those `b` does: nonzero when all their recorded signs are.
    fn nonzero_by_factors(&mut self, p: &crate::poly::MPoly, cell: &Cell) -> Result<Option<bool>> {
        if let Some(s) = self.sign_by_factors(p, cell)? {
            return Ok(Some(s != Sign::Zero));
        }
        let budget = self.budget;
        if !self.support.contains_key(p) {
            let (found, mut rest) = self.proj.divide_out(p, budget)?;
            let mut product = crate::poly::MPoly::one();
            for &(l, i, _) in &found {
                let b = &self.proj.levels[l][i];
                budget.charge_words(STAGE, product.mul_cost_words(b))?;
                product = &product * b;
            }
            let mut ok = !p.is_zero();
            while ok && rest.as_constant().is_none() {
                let h = rest.gcd_budgeted(&product, budget)?;
                if h.as_constant().is_some() {
                    ok = false;
                    break;
                }
                budget.charge_words(STAGE, rest.mul_cost_words(&h))?;
                rest = rest.exact_div(&h).ok_or_else(|| Error::invalid("cad", "internal: a gcd does not divide"))?;
            }
            let support = ok.then(|| found.iter().map(|&(l, i, _)| (l, i)).collect());
            self.support.insert(p.clone(), support);
        }
        let Some(support) = &self.support[p] else { return Ok(None) };
        for &(l, i) in support {
            match cell.signs.get(l).and_then(|v| v[i]) {
                None => return Ok(None),
                Some(Sign::Zero) => return Ok(Some(false)),
                Some(_) => {}
            }
        }
        Ok(Some(true))
    }

    /// The top level's stack over a point with several algebraic coordinates by certified
    /// enclosures ([`isolate_enclosed`]), when the cell's recorded signs say exactly what the
    /// enclosures need: every factor's leading coefficient is nonzero there, no two factors
    /// share a root (their resultant is not 0), and each factor's roots are simple (its
    /// discriminant is not 0) or it has exactly one multiple root, double (the discriminant
    /// is 0, the first principal subresultant coefficient certified nonzero by intervals).
    /// Leading coefficients, discriminants and resultants are products of projection factors
    /// (McCallum's and Hong's sets contain them), so their signs cost no arithmetic at the
    /// point. `None` when a condition fails or the enclosures do not decide: the exact path
    /// ([`Lifter::top_stack`]) follows.
    fn enclosed_top_stack(&mut self, cell: &Cell) -> Result<Option<Vec<Cell>>> {
        let k = cell.level();
        let budget = self.budget;
        let y = self.proj.order[k];
        let fs = &self.proj.levels[k];
        let vars: Vec<Var> = self.proj.order[..k].to_vec();
        let pt = Point::new(&vars, &cell.coords);
        let mut double = Vec::with_capacity(fs.len());
        for f in fs {
            let sr = signed_subresultants(f, y, budget)?;
            let n = sr.len() - 1;
            if self.nonzero_by_factors(&sr[0], cell)? != Some(true) {
                return Ok(None);
            }
            // sr_0 = +-res(f, f'), which is lc(f) times the discriminant.
            match self.nonzero_by_factors(&sr[n], cell)? {
                None => return Ok(None),
                Some(false) => {
                    if n < 2 || !matches!(sign_by_intervals(&sr[n - 1], pt, 6, budget)?, Some(Sign::Positive | Sign::Negative)) {
                        return Ok(None);
                    }
                    double.push(true);
                }
                Some(true) => double.push(false),
            }
        }
        for i in 0..fs.len() {
            for j in i + 1..fs.len() {
                let r = pair_resultant(&fs[i], &fs[j], y, budget)?;
                if self.nonzero_by_factors(&r, cell)? != Some(true) {
                    return Ok(None);
                }
            }
        }
        let Some(found) = isolate_enclosed(fs, y, pt, &double, budget)? else { return Ok(None) };
        let intervals: Vec<(Rat, Rat)> = found.iter().map(|(a, b, _)| (a.clone(), b.clone())).collect();
        let zeros: Vec<Vec<usize>> = found.iter().map(|(_, _, i)| vec![*i]).collect();
        let nullified = vec![false; fs.len()];
        let with_double = double.contains(&true);
        count(|c| {
            c.enclosed += 1;
            c.with_double += u64::from(with_double);
        });
        Ok(Some(self.top_cells(cell, &intervals, &zeros, &nullified)?))
    }

    /// The top level's stack over a point with several algebraic coordinates, without norms:
    /// the distinct roots of the product of the factors are isolated by Sturm counts at the
    /// point ([`isolate_at`]); a factor vanishes in an interval when its signs at the ends
    /// differ or its own Sturm count there is positive. Sections keep their interval.
    fn top_stack(&mut self, cell: &Cell) -> Result<Vec<Cell>> {
        let k = cell.level();
        let budget = self.budget;
        let y = self.proj.order[k];
        let fs = &self.proj.levels[k];
        let vars: Vec<Var> = self.proj.order[..k].to_vec();
        let pt = Point::new(&vars, &cell.coords);
        let mut nullified = vec![false; fs.len()];
        let mut product = crate::poly::MPoly::one();
        for (i, f) in fs.iter().enumerate() {
            if let RootsOver::Nullified = super::sample::nullified_at(f, y, pt, budget)? {
                if cell.dimension() > 0 && !self.proj.hong {
                    self.not_well_oriented = true;
                    return Err(Error::unsupported(
                        format!("CAD: the projection factor `{f}` vanishes identically over a cell of dimension {} (McCallum's projection is not well-oriented here; Hong's projection is not implemented yet)", cell.dimension()),
                        Some("try another variable order with --order".to_string()),
                    ));
                }
                nullified[i] = true;
                continue;
            }
            budget.charge_words(STAGE, product.mul_cost_words(f))?;
            product = &product * f;
        }
        let intervals = isolate_at(&product, y, pt, budget)?.unwrap_or_default();
        let mut vars_y = vars.clone();
        vars_y.push(y);
        let sign_of = |f: &crate::poly::MPoly, a: &Rat| -> Result<Sign> {
            let q = f.subst_rat_budgeted(y, a, STAGE, budget)?;
            sign_nonzero(&q, pt, budget)
        };
        // Which factors vanish in each interval.
        let mut zeros: Vec<Vec<usize>> = Vec::with_capacity(intervals.len());
        for (lo, hi) in &intervals {
            let mut z = Vec::new();
            for (i, f) in fs.iter().enumerate() {
                if nullified[i] {
                    continue;
                }
                let (sl, sh) = (sign_of(f, lo)?, sign_of(f, hi)?);
                let vanishes = if sl != sh {
                    true
                } else {
                    // Same signs at the ends: an even-multiplicity root inside, or none; f's own
                    // Sturm count on (lo, hi) says which.
                    super::sample::count_in(f, y, lo, hi, pt, budget)? > 0
                };
                if vanishes {
                    z.push(i);
                }
            }
            zeros.push(z);
        }
        self.top_cells(cell, &intervals, &zeros, &nullified)
    }

    /// The cells of a top-level stack over `cell` from its sections' isolating intervals (open,
    /// rational ends, increasing, disjoint; `zeros[j]` the factors vanishing in interval `j`,
    /// no factor vanishing at an end or between intervals): sectors get the simplest rational
    /// between neighbouring intervals, every other sign is taken at a rational point where the
    /// factor is not 0 (a section's at its interval's left end).
    fn top_cells(&mut self, cell: &Cell, intervals: &[(Rat, Rat)], zeros: &[Vec<usize>], nullified: &[bool]) -> Result<Vec<Cell>> {
        let k = cell.level();
        let budget = self.budget;
        let y = self.proj.order[k];
        let fs = &self.proj.levels[k];
        let vars: Vec<Var> = self.proj.order[..k].to_vec();
        let pt = Point::new(&vars, &cell.coords);
        let sign_of = |f: &crate::poly::MPoly, a: &Rat| -> Result<Sign> {
            let q = f.subst_rat_budgeted(y, a, STAGE, budget)?;
            sign_nonzero(&q, pt, budget)
        };
        // Sector samples: the simplest rational between neighbouring intervals.
        let m = intervals.len();
        let mut sectors = Vec::with_capacity(m + 1);
        if m == 0 {
            sectors.push(Rat::zero());
        } else {
            sectors.push(Rat::from_int(intervals[0].0.floor()) - Rat::one());
            for w in intervals.windows(2) {
                sectors.push(Rat::simplest_in_closed(&w[0].1, &w[1].0));
            }
            sectors.push(Rat::from_int(intervals[m - 1].1.ceil()) + Rat::one());
        }
        let mut out = Vec::with_capacity(2 * m + 1);
        for j in 0..(2 * m + 1) {
            let is_section = j % 2 == 1;
            let mut signs = Vec::with_capacity(fs.len());
            let at = if is_section { intervals[j / 2].0.clone() } else { sectors[j / 2].clone() };
            for (i, f) in fs.iter().enumerate() {
                let s = if nullified[i] || (is_section && zeros[j / 2].contains(&i)) { Sign::Zero } else { sign_of(f, &at)? };
                signs.push(Some(s));
            }
            let mut coords = cell.coords.clone();
            coords.push(Real::from_rat(at.clone()));
            let mut index = cell.index.clone();
            index.push(j + 1);
            let mut section = cell.section.clone();
            section.push(is_section);
            let mut all_signs = cell.signs.clone();
            all_signs.push(signs);
            let top_interval = is_section.then(|| (intervals[j / 2].0.clone(), intervals[j / 2].1.clone(), zeros[j / 2][0]));
            out.push(Cell { index, coords, section, signs: all_signs, fixed: None, top_interval });
        }
        self.count_cells(k, out.len());
        Ok(out)
    }

    /// The exact last coordinate of a top-level section isolated by Sturm counts.
    fn exact_top(&self, cell: &Cell) -> Result<Vec<Real>> {
        let Some((lo, hi, i)) = &cell.top_interval else { return Ok(cell.coords.clone()) };
        count(|c| c.exact_tops += 1);
        let k = cell.level() - 1;
        let vars: Vec<Var> = self.proj.order[..k].to_vec();
        let pt = Point::new(&vars, &cell.coords[..k]);
        let RootsOver::Roots(rs) = roots_over(&self.proj.levels[k][*i], self.proj.order[k], pt, self.budget)? else {
            return Err(Error::invalid("cad", "internal: a section's factor is nullified"));
        };
        for r in rs {
            let (a, b) = r.enclosure();
            if a >= *lo && b <= *hi || (r.cmp_rat_budgeted(lo, self.budget)?.is_gt() && r.cmp_rat_budgeted(hi, self.budget)?.is_lt()) {
                let mut c = cell.coords[..k].to_vec();
                c.push(r);
                return Ok(c);
            }
        }
        Err(Error::invalid("cad", "internal: the section's root was not found"))
    }

    /// Decide a cell of level `>= free` (partial CAD).
    pub fn decide(&mut self, cell: &Cell) -> Result<Decided> {
        if let Some(t) = cell.fixed {
            return Ok(Decided { truth: t, path: cell.coords.clone() });
        }
        if let Some(t) = self.matrix.eval(&self.atoms, cell) {
            return Ok(Decided { truth: t, path: cell.coords.clone() });
        }
        let k = cell.level();
        if k >= self.n() {
            return Err(Error::invalid("cad", "internal: a full-dimensional sample left an atom undetermined"));
        }
        let q = self.quants[k - self.free];
        let mut children = self.stack(cell)?;
        if k >= self.sectors_from {
            children.retain(|c| !c.section[k]);
        }
        // Sectors (rational samples) first.
        children.sort_by_key(|c| c.section[k]);
        let want = q == Quantifier::Exists;
        for ch in &children {
            let d = self.decide(ch)?;
            if d.truth == want {
                if self.want_path && ch.top_interval.is_some() && d.path.len() == ch.level() {
                    return Ok(Decided { truth: d.truth, path: self.exact_top(ch)? });
                }
                return Ok(d);
            }
        }
        Ok(Decided { truth: !want, path: cell.coords.clone() })
    }

    /// The cells of the free levels (level `free`), with their truth values.
    pub fn free_cells(&mut self, cell: &Cell, out: &mut Vec<(Cell, bool)>) -> Result<()> {
        if cell.level() == self.free {
            let d = self.decide(cell)?;
            out.push((cell.clone(), d.truth));
            return Ok(());
        }
        for ch in self.stack(cell)? {
            self.free_cells(&ch, out)?;
        }
        Ok(())
    }
}

/// How the top-level stacks over points with several algebraic coordinates were built on this
/// thread ([`take_path_counts`]): what the differential tests check that they exercise.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PathCounts {
    /// Stacks isolated by certified enclosures ([`Lifter::enclosed_top_stack`]).
    pub enclosed: u64,
    /// Of those, stacks where a factor has a double root.
    pub with_double: u64,
    /// Stacks isolated by Sturm counts at the point ([`Lifter::top_stack`]).
    pub sturm: u64,
    /// Top-level sections whose coordinate was made exact ([`Lifter::exact_top`], a norm).
    pub exact_tops: u64,
}

thread_local! {
    /// Set by [`set_exact_only`]: no enclosed stacks on this thread.
    static EXACT_ONLY: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    static COUNTS: std::cell::Cell<PathCounts> = const { std::cell::Cell::new(PathCounts { enclosed: 0, with_double: 0, sturm: 0, exact_tops: 0 }) };
}

fn count(f: impl FnOnce(&mut PathCounts)) {
    COUNTS.with(|c| {
        let mut v = c.get();
        f(&mut v);
        c.set(v);
    });
}

/// For differential tests: with `true`, CAD runs on this thread build every top-level stack by
/// the exact path (Sturm counts at the point), never by enclosures. Harmless either way (both
/// paths are exact; the enclosures only skip work), so not behind a feature.
#[doc(hidden)]
pub fn set_exact_only(on: bool) {
    EXACT_ONLY.with(|c| c.set(on));
}

/// The counts since the last call on this thread, reset to zero.
#[doc(hidden)]
pub fn take_path_counts() -> PathCounts {
    COUNTS.with(|c| c.replace(PathCounts::default()))
}

/// Resultants of pairs of top-level factors per `(f, g, y)`.
type PairMemo = crate::hash::FastMap<(crate::poly::MPoly, crate::poly::MPoly, Var), crate::poly::MPoly>;

thread_local! {
    /// Resultants of pairs of top-level factors for [`Lifter::enclosed_top_stack`], computed
    /// once per pair (the projection has them too, but as basis factors only). Cleared past
    /// [`PAIR_MEMO_LEN`] entries.
    static PAIR_MEMO: std::cell::RefCell<PairMemo> = std::cell::RefCell::new(PairMemo::default());
}

const PAIR_MEMO_LEN: usize = 256;

fn pair_resultant(f: &crate::poly::MPoly, g: &crate::poly::MPoly, y: Var, budget: &Budget) -> Result<crate::poly::MPoly> {
    let key = (f.clone(), g.clone(), y);
    if let Some(r) = PAIR_MEMO.with(|m| m.borrow().get(&key).cloned()) {
        budget.spend(STAGE, 1)?;
        return Ok(r);
    }
    let r = f.resultant_budgeted(g, y, budget)?;
    PAIR_MEMO.with(|m| {
        let mut m = m.borrow_mut();
        if m.len() >= PAIR_MEMO_LEN {
            m.clear();
        }
        m.insert(key, r.clone());
    });
    Ok(r)
}
