//! Real root isolation: bounds, Descartes / Vincent–Collins–Akritas bisection, Sturm sequences,
//! refinement, multiplicities and exact rational roots.
//!
//! Pipeline of [`isolate`] (libpoly and SymPy's `Poly.intervals` follow the same outline):
//! 1. clear denominators and take Yun's square-free decomposition over Z
//!    ([`ZPoly::square_free_decomposition`]); each factor carries one multiplicity;
//! 2. for each factor: linear factors and quadratics with a square discriminant give exact
//!    roots; `x` is divided out (root 0); positive and negative roots are isolated separately
//!    (an even polynomial's negative roots are its positive ones mirrored) by VCA bisection
//!    (module `descartes`) after scaling a power-of-two root bound (the smaller of
//!    [`bounds::positive_root_bound_log2`] and the LMQ bound) to 1; the node polynomials are
//!    kept in fixed-width two's complement (module `fixed`), so a Taylor shift is carry loops
//!    over a few machine words, with no allocation per addition; a node still unresolved
//!    `2 log2(n) + 12` levels down (most likely a cluster) goes to continued fractions (module
//!    `cf`: Vincent–Akritas–Strzeboński with the LMQ lower bound), whose rational interval
//!    ends are then cut to dyadic ones (`Bracket::make_dyadic` in module `refine`), so every endpoint
//!    is dyadic;
//! 3. rational roots are made exact: a root at a bisection midpoint is caught by the
//!    bisection itself; otherwise, unless a small prime proves the factor has no rational root,
//!    each interval is searched on the lattice `Z / lc` (rational root theorem);
//! 4. the roots of all factors are merged in increasing order, refining intervals that overlap
//!    or touch an exact root until the list is strictly separated.
//!
//! Refinement ([`refine`], and [`crate::algebraic::Real`]'s) is quadratic interval refinement:
//! the secant through approximate values picks one of `N` equal parts, `N` squares on success,
//! and every sign that decides is exact (an outward-rounded fixed-point enclosure excluding 0,
//! else the exact value), so 20 digits cost a handful of evaluations instead of ~70 bisections.
//!
//! Output invariant ([`RootInterval`]): sorted, pairwise disjoint; an interval contains exactly
//! one root of the input and neither end is a root; every dyadic rational root, every root of
//! a linear or rational quadratic factor, and every rational root found by step 3 has
//! `lo == hi`.

pub mod bernstein;
pub mod bounds;
mod cf;
pub(crate) mod descartes;
mod fixed;
pub(crate) mod refine;
pub mod sturm;

use crate::arith::{Int, Rat, Sign};
use crate::budget::{Budget, BudgetExceeded};
use crate::poly::{UPoly, ZPoly};
use std::fmt;

pub use refine::refine;

use descartes::{isolate_positive, Piece, STAGE};
use refine::{may_have_rational_root, rational_root_in, Bracket};

/// An isolated real root with its multiplicity.
///
/// `lo == hi` means the root is exactly that rational. Otherwise `lo < hi`, the open interval
/// `(lo, hi)` contains exactly one distinct real root of the polynomial it was computed for,
/// and neither `lo` nor `hi` is a root of it.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct RootInterval {
    pub lo: Rat,
    pub hi: Rat,
    pub multiplicity: u32,
}

impl RootInterval {
    /// The root, if it is known exactly.
    pub fn exact(&self) -> Option<&Rat> {
        if self.lo == self.hi {
            Some(&self.lo)
        } else {
            None
        }
    }
    pub fn is_exact(&self) -> bool {
        self.lo == self.hi
    }
    /// `hi - lo`.
    pub fn width(&self) -> Rat {
        &self.hi - &self.lo
    }
}

impl fmt::Display for RootInterval {
    /// `1/2` for an exact root, `(1, 3/2)` for an interval; ` (multiplicity 2)` appended when
    /// the multiplicity exceeds one.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_exact() {
            write!(f, "{}", self.lo)?;
        } else {
            write!(f, "({}, {})", self.lo, self.hi)?;
        }
        if self.multiplicity > 1 {
            write!(f, " (multiplicity {})", self.multiplicity)?;
        }
        Ok(())
    }
}

/// One root found by [`isolate_z`], tied to the square-free factor that has it.
#[derive(Debug, Clone)]
pub(crate) enum RootKind {
    Exact(Rat),
    Open(Bracket),
    /// Exactly one root in the open interval between two dyadic ends that are not roots; the
    /// sign just right of `lo` (an exact evaluation) is taken only when a caller needs a
    /// [`Bracket`] ([`RootKind::bracket`]): isolation alone, refinement by QIR and printing do not.
    Between(Rat, Rat),
}

impl RootKind {
    /// The bracket of an open root (computing its sign for [`RootKind::Between`]); `None` for
    /// an exact one.
    pub(crate) fn bracket(&mut self, f: &ZPoly, budget: &Budget) -> Result<Option<&mut Bracket>, BudgetExceeded> {
        if let RootKind::Between(a, b) = self {
            let br = Bracket::new(f, std::mem::take(a), std::mem::take(b), STAGE, budget)?;
            *self = RootKind::Open(br);
        }
        Ok(match self {
            RootKind::Open(br) => Some(br),
            _ => None,
        })
    }
}

#[derive(Debug, Clone)]
pub(crate) struct FoundRoot {
    pub kind: RootKind,
    /// Index into [`Isolation::factors`].
    pub factor: usize,
}

/// All real roots of a polynomial, with the square-free decomposition they refer to.
#[derive(Debug, Clone)]
pub(crate) struct Isolation {
    /// Primitive square-free factors with positive leading coefficients, and multiplicities.
    pub factors: Vec<(ZPoly, u32)>,
    /// Sorted, strictly separated (see the module header).
    pub roots: Vec<FoundRoot>,
}

/// The real roots of one primitive square-free factor of degree >= 1, unordered.
fn roots_of_square_free(f: &ZPoly, budget: &Budget) -> Result<Vec<RootKind>, BudgetExceeded> {
    let c = f.coeffs();
    let n = c.len() - 1;
    // Step 1: linear factors and quadratics with rational roots are exact.
    if n == 1 {
        return Ok(vec![RootKind::Exact(Rat::new(-&c[0], c[1].clone()))]);
    }
    if n == 2 {
        let disc = &c[1] * &c[1] - (&c[2] * &c[0]).shl(2);
        if disc.is_negative() {
            return Ok(Vec::new());
        }
        if let Some(s) = disc.exact_sqrt() {
            let den = c[2].shl(1);
            return Ok(vec![
                RootKind::Exact(Rat::new(-&c[1] - &s, den.clone())),
                RootKind::Exact(Rat::new(-&c[1] + &s, den)),
            ]);
        }
    }
    // Step 2: root 0, then positive and negative roots by bisection.
    let mut pieces = Vec::new();
    let g = if c[0].is_zero() {
        pieces.push(Piece::Exact(Rat::zero()));
        ZPoly::new(c[1..].to_vec())
    } else {
        f.clone()
    };
    let mut pos = Vec::new();
    isolate_positive(&g, budget, &mut pos)?;
    // An even g (all T_2k, and x T_(2k+1) after x is divided out) has g(-x) = g(x): its negative
    // roots are its positive ones mirrored, and the second isolation is skipped.
    let neg = if g.coeffs().iter().skip(1).step_by(2).all(Int::is_zero) {
        pos.clone()
    } else {
        let mut neg = Vec::new();
        isolate_positive(&g.negate_var(), budget, &mut neg)?;
        neg
    };
    pieces.extend(pos);
    pieces.extend(neg.into_iter().map(|p| match p {
        Piece::Exact(r) => Piece::Exact(-r),
        Piece::Open(a, b) => Piece::Open(-b, -a),
    }));
    // Step 3: exact rational roots that were not bisection midpoints.
    // A rational root of the primitive f is k / d with d dividing lc(f), so an open piece holding
    // no point k / lc(f) has none. When every piece holds at most two (an integer polynomial's
    // brackets of width below 1, say), the search below costs at most two evaluations a piece,
    // less than the modular filter.
    let lc = f.lc().abs();
    let n_open = pieces.iter().filter(|p| matches!(p, Piece::Open(..))).count();
    // Per open piece: its two ends times lc(f), by their sizes.
    let lc_bits = f.lc().bit_len() as u64;
    let ends: u128 = pieces.iter().filter_map(|p| if let Piece::Open(a, b) = p { Some(crate::budget::cost::mul((a.bit_len() as u64).saturating_add(b.bit_len() as u64), lc_bits)) } else { None }).sum();
    budget.charge_words(STAGE, 4 * n_open as u128 * u128::from(crate::budget::cost::limbs(lc_bits + 64)) + 2 * ends)?;
    // The points k / lc strictly inside (a, b): k from floor(a lc) + 1 to ceil(b lc) - 1.
    let span = |a: &Rat, b: &Rat| (floor_times(a, &lc) + Int::one(), -floor_times(&-b, &lc) - Int::one());
    let spans: Vec<Option<(Int, Int)>> = pieces.iter().map(|p| if let Piece::Open(a, b) = p { Some(span(a, b)) } else { None }).collect();
    let count = |s: &Option<(Int, Int)>| s.as_ref().map_or(Int::zero(), |(k0, k1)| k1 - k0 + Int::one());
    let any_lattice = spans.iter().any(|s| count(s).is_positive());
    let few = spans.iter().all(|s| count(s) <= Int::from(2u32));
    let search = any_lattice && (few || may_have_rational_root(f, budget)?);
    let mut out = Vec::with_capacity(pieces.len());
    for (p, sp) in pieces.into_iter().zip(&spans) {
        let n_lattice = count(sp);
        match p {
            Piece::Exact(r) => out.push(RootKind::Exact(r)),
            Piece::Open(a, b) if a.is_dyadic() && b.is_dyadic() && (!search || !n_lattice.is_positive()) => out.push(RootKind::Between(a, b)),
            Piece::Open(a, b) if a.is_dyadic() && b.is_dyadic() && n_lattice <= Int::from(2u32) => {
                // One or two candidates k / lc: test them directly. A bracket (and its sign at
                // `a`, which may itself be a root found as a bisection midpoint) is only needed
                // to narrow, and a root that is none of them is irrational, as `Between` says.
                let (first, last) = sp.clone().expect("an open piece has a span");
                let mut k = first;
                let mut exact = None;
                while k <= last {
                    let x = Rat::new(k.clone(), lc.clone());
                    refine::charge_eval(f, &x, STAGE, budget)?;
                    if refine::sign_at(f, &x) == Sign::Zero {
                        exact = Some(x);
                        break;
                    }
                    k += Int::one();
                }
                out.push(match exact {
                    Some(x) => RootKind::Exact(x),
                    None => RootKind::Between(a, b),
                });
            }
            Piece::Open(a, b) => {
                let mut br = Bracket::new(f, a, b, STAGE, budget)?;
                // Continued fractions give rational ends: dyadic ones keep refinement on its
                // fast path (and the promise of `isolate`).
                if let Some(r) = br.make_dyadic(f, STAGE, budget)? {
                    out.push(RootKind::Exact(r));
                    continue;
                }
                // Search on a copy: its cuts are not dyadic, and the dyadic bracket is kept.
                if search {
                    if let Some(r) = rational_root_in(f, &mut br.clone(), budget)? {
                        out.push(RootKind::Exact(r));
                        continue;
                    }
                }
                out.push(RootKind::Open(br));
            }
        }
    }
    Ok(out)
}

/// `floor(x m)` for an integer `m > 0`: a shift when `x` is dyadic (no gcd of a rational
/// product).
fn floor_times(x: &Rat, m: &Int) -> Int {
    if x.is_dyadic() {
        let e = x.denom().trailing_zeros().unwrap_or(0);
        return (x.numer() * m).shr_floor(e);
    }
    (x * &Rat::from_int(m.clone())).floor()
}

fn lower(k: &RootKind) -> &Rat {
    match k {
        RootKind::Exact(r) => r,
        RootKind::Open(b) => &b.lo,
        RootKind::Between(lo, _) => lo,
    }
}

/// Whether adjacent `a <= b` (by lower end) violate strict separation.
fn clash(a: &RootKind, b: &RootKind) -> bool {
    match (a, b) {
        (RootKind::Exact(x), RootKind::Exact(y)) => {
            debug_assert!(x != y, "invariant: distinct factors have distinct roots");
            false
        }
        (RootKind::Exact(x), o) => x >= lower(o),
        (o, RootKind::Exact(y)) => upper(o) >= y,
        (p, q) => upper(p) > lower(q),
    }
}

fn upper(k: &RootKind) -> &Rat {
    match k {
        RootKind::Exact(r) => r,
        RootKind::Open(b) => &b.hi,
        RootKind::Between(_, hi) => hi,
    }
}

fn bisect_root(r: &mut FoundRoot, factors: &[(ZPoly, u32)], budget: &Budget) -> Result<(), BudgetExceeded> {
    if let Some(br) = r.kind.bracket(&factors[r.factor].0, budget)? {
        if let Some(x) = br.bisect(&factors[r.factor].0, STAGE, budget)? {
            r.kind = RootKind::Exact(x);
        }
    }
    Ok(())
}

/// Sort and separate roots of different factors (or touching an exact root of the same one).
fn merge(mut roots: Vec<FoundRoot>, factors: &[(ZPoly, u32)], budget: &Budget) -> Result<Vec<FoundRoot>, BudgetExceeded> {
    let key = |r: &FoundRoot| (lower(&r.kind).clone(), !matches!(r.kind, RootKind::Exact(_)));
    loop {
        // The sort: n log n comparisons (and n copies) of the lower ends, by their limbs.
        let n = roots.len() as u128;
        let bits = roots.iter().map(|r| lower(&r.kind).bit_len() as u64).max().unwrap_or(0);
        budget.charge_words(STAGE, n * (u128::from(usize::BITS - roots.len().leading_zeros()) + 1) * 2 * u128::from(crate::budget::cost::limbs(bits)))?;
        roots.sort_by_cached_key(key);
        let mut clean = true;
        let mut i = 0;
        while i + 1 < roots.len() {
            if clash(&roots[i].kind, &roots[i + 1].kind) {
                clean = false;
                // Each bisection charges its evaluation (by bits) itself.
                budget.spend(STAGE, 1)?;
                let (a, b) = roots.split_at_mut(i + 1);
                bisect_root(&mut a[i], factors, budget)?;
                bisect_root(&mut b[0], factors, budget)?;
                i += 2;
            } else {
                i += 1;
            }
        }
        if clean {
            return Ok(roots);
        }
    }
}

/// Isolate all real roots of a non-zero integer polynomial (see the module header).
pub(crate) fn isolate_z(p: &ZPoly, budget: &Budget) -> Result<Isolation, BudgetExceeded> {
    debug_assert!(!p.is_zero());
    // The decomposition charges the contents of p and p' itself (poly, by bits).
    let factors = p.square_free_decomposition_budgeted(budget)?;
    let mut roots = Vec::new();
    for (i, (f, _)) in factors.iter().enumerate() {
        for kind in roots_of_square_free(f, budget)? {
            roots.push(FoundRoot { kind, factor: i });
        }
    }
    let roots = merge(roots, &factors, budget)?;
    Ok(Isolation { factors, roots })
}

fn to_interval(r: &FoundRoot, factors: &[(ZPoly, u32)]) -> RootInterval {
    let multiplicity = factors[r.factor].1;
    match &r.kind {
        RootKind::Exact(x) => RootInterval { lo: x.clone(), hi: x.clone(), multiplicity },
        RootKind::Open(b) => RootInterval { lo: b.lo.clone(), hi: b.hi.clone(), multiplicity },
        RootKind::Between(lo, hi) => RootInterval { lo: lo.clone(), hi: hi.clone(), multiplicity },
    }
}

/// All distinct real roots of `p`, in increasing order, with multiplicities.
///
/// Given a non-zero `p`. Returns one [`RootInterval`] per distinct real root, sorted and
/// pairwise disjoint, such that each interval isolates its root (see [`RootInterval`]) and
/// each multiplicity is the root's multiplicity in `p`. Dyadic rational roots, roots of linear
/// (and rational quadratic) square-free factors, and rational roots of factors that may have
/// them are reported exactly (`lo == hi`); interval ends are dyadic. Non-zero constants give
/// an empty list.
///
/// # Errors
/// [`BudgetExceeded`] in stage `"root isolation"` or `"polynomial gcd"`.
///
/// # Panics
/// If `p` is zero (every real number is a root).
///
/// ```
/// use qeplan::arith::Rat;
/// use qeplan::budget::Budget;
/// use qeplan::poly::UPoly;
/// use qeplan::roots::isolate;
/// // (x - 1)^2 (x^2 - 2)
/// let p = &UPoly::from_i64s(&[1, -2, 1]) * &UPoly::from_i64s(&[-2, 0, 1]);
/// let r = isolate(&p, &Budget::unlimited()).unwrap();
/// assert_eq!(r.len(), 3);
/// assert_eq!((r[1].exact(), r[1].multiplicity), (Some(&Rat::one()), 2));
/// assert!(r[0].hi <= r[1].lo && r[1].hi < r[2].lo); // sorted, and 1 is not an end
/// ```
///
/// # Complexity
/// Polynomial in the degree and coefficient size; about `n^2` bisection nodes in the worst
/// case, each one or two Taylor shifts of `n^2 / 2` additions.
pub fn isolate(p: &UPoly, budget: &Budget) -> Result<Vec<RootInterval>, BudgetExceeded> {
    assert!(!p.is_zero(), "invariant: isolate needs a non-zero polynomial");
    let (_, z) = p.to_primitive_z_budgeted("polynomial gcd", budget)?;
    let iso = isolate_z(&z, budget)?;
    Ok(iso.roots.iter().map(|r| to_interval(r, &iso.factors)).collect())
}

/// [`isolate`], each root with the index of the square-free factor of `p` it is a root of: the
/// factors (primitive, positive leading coefficient, pairwise coprime) come first. A root is
/// refined against its own factor, of lower degree than `p`'s square-free part and with no
/// second gcd to compute it.
///
/// # Errors
/// [`BudgetExceeded`] as [`isolate`].
pub fn isolate_with_factors(p: &UPoly, budget: &Budget) -> Result<(Vec<ZPoly>, Vec<(RootInterval, usize)>), BudgetExceeded> {
    assert!(!p.is_zero(), "invariant: isolate needs a non-zero polynomial");
    let (_, z) = p.to_primitive_z_budgeted("polynomial gcd", budget)?;
    let iso = isolate_z(&z, budget)?;
    let roots = iso.roots.iter().map(|r| (to_interval(r, &iso.factors), r.factor)).collect();
    Ok((iso.factors.into_iter().map(|(f, _)| f).collect(), roots))
}

/// The real roots of `p` in the closed interval `[lo, hi]`, in increasing order.
///
/// Given a non-zero `p` and `lo <= hi`. Returns the roots in `[lo, hi]` as [`isolate`] does,
/// every interval clipped to lie within `[lo, hi]` (its ends still not roots); a root at `lo`
/// or `hi` is reported exactly. Empty when `lo > hi`.
///
/// # Errors
/// [`BudgetExceeded`] as for [`isolate`].
///
/// # Panics
/// If `p` is zero.
pub fn isolate_in(p: &UPoly, lo: &Rat, hi: &Rat, budget: &Budget) -> Result<Vec<RootInterval>, BudgetExceeded> {
    assert!(!p.is_zero(), "invariant: isolate_in needs a non-zero polynomial");
    if lo > hi {
        return Ok(Vec::new());
    }
    let (_, z) = p.to_primitive_z_budgeted("polynomial gcd", budget)?;
    let iso = isolate_z(&z, budget)?;
    let mut out = Vec::new();
    for mut r in iso.roots {
        let f = &iso.factors[r.factor].0;
        // Decide where the root lies relative to lo and hi (one exact sign each at most).
        let keep = match &mut r.kind {
            RootKind::Exact(x) => lo <= &*x && &*x <= hi,
            kind => {
                let b = kind.bracket(f, budget)?.expect("invariant: not exact");
                let vs_lo = b.locate(f, lo, STAGE, budget)?;
                if vs_lo == std::cmp::Ordering::Equal {
                    r.kind = RootKind::Exact(lo.clone());
                    true
                } else if vs_lo == std::cmp::Ordering::Less {
                    false
                } else {
                    match b.locate(f, hi, STAGE, budget)? {
                        std::cmp::Ordering::Equal => {
                            r.kind = RootKind::Exact(hi.clone());
                            true
                        }
                        std::cmp::Ordering::Less => true,
                        std::cmp::Ordering::Greater => false,
                    }
                }
            }
        };
        if keep {
            out.push(to_interval(&r, &iso.factors));
        }
    }
    Ok(out)
}

/// Whether Descartes' rule of signs proves that the non-zero `p` has no real root in the open
/// interval `(lo, hi)`, `lo < hi`: `true` is a proof, `false` means "perhaps" (one root, or
/// several, or a complex pair near the interval). Roots at `lo` or `hi` themselves do not count.
///
/// One Taylor shift of the primitive integer polynomial onto `(0, 1)` and one sign-variation
/// count, charged by size first (stage "root isolation"); no square-free decomposition, so a
/// caller that only needs the roots inside an interval can skip the whole isolation when this
/// is `true` (the one-variable decision does, for every atom far from the interval).
///
/// # Errors
/// [`BudgetExceeded`].
///
/// # Panics
/// If `p` is zero or `lo >= hi`.
///
/// ```
/// use qeplan::poly::UPoly;
/// use qeplan::arith::Rat;
/// use qeplan::Budget;
/// let p = UPoly::from_i64s(&[-2, 0, 1]); // x^2 - 2
/// let b = Budget::unlimited();
/// assert!(qeplan::roots::no_root_between(&p, &Rat::from_i64(-1), &Rat::from_i64(1), &b).unwrap());
/// assert!(!qeplan::roots::no_root_between(&p, &Rat::from_i64(1), &Rat::from_i64(2), &b).unwrap());
/// // A root at an end is not inside.
/// let q = UPoly::from_i64s(&[-1, 1]); // x - 1
/// assert!(qeplan::roots::no_root_between(&q, &Rat::from_i64(0), &Rat::from_i64(1), &b).unwrap());
/// ```
pub fn no_root_between(p: &UPoly, lo: &Rat, hi: &Rat, budget: &Budget) -> Result<bool, BudgetExceeded> {
    assert!(!p.is_zero() && lo < hi, "invariant: no_root_between needs a non-zero polynomial and lo < hi");
    let (_, z) = p.to_primitive_z_budgeted("polynomial gcd", budget)?;
    no_root_between_z(&z, lo, hi, budget)
}

/// [`no_root_between`] for an integer polynomial.
///
/// # Errors
/// [`BudgetExceeded`].
///
/// # Panics
/// If `p` is zero or `lo >= hi`.
pub fn no_root_between_z(p: &ZPoly, lo: &Rat, hi: &Rat, budget: &Budget) -> Result<bool, BudgetExceeded> {
    assert!(!p.is_zero() && lo < hi, "invariant: no_root_between_z needs a non-zero polynomial and lo < hi");
    Ok(descartes::descartes_in(p, lo, hi, STAGE, budget)? == 0)
}

/// The real roots of an integer polynomial with multiplicities; see [`isolate`].
///
/// # Errors
/// [`BudgetExceeded`] as for [`isolate`].
///
/// # Panics
/// If `p` is zero.
pub fn isolate_zpoly(p: &ZPoly, budget: &Budget) -> Result<Vec<RootInterval>, BudgetExceeded> {
    assert!(!p.is_zero(), "invariant: isolate needs a non-zero polynomial");
    let iso = isolate_z(p, budget)?;
    Ok(iso.roots.iter().map(|r| to_interval(r, &iso.factors)).collect())
}

/// The number of distinct real roots of a non-zero `p` (by isolation).
///
/// # Errors
/// [`BudgetExceeded`] as for [`isolate`].
pub fn count_real_roots(p: &UPoly, budget: &Budget) -> Result<usize, BudgetExceeded> {
    Ok(isolate(p, budget)?.len())
}
