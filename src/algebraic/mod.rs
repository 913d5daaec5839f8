//! Real algebraic numbers.
//!
//! # Representation (libpoly's, Jovanović & de Moura 2017)
//! A [`Real`] is either an exact rational, or a root given by
//! * a defining polynomial `p`: square-free, primitive, positive leading coefficient, degree at
//!   least 2, and
//! * an open isolating interval `(lo, hi)`, `lo < hi` rational (dyadic when it came from root
//!   isolation), containing exactly one root of `p`, with `p(lo) != 0 != p(hi)`; the sign of `p`
//!   at `lo` is cached, so the sign at `hi` is its opposite.
//!
//! A root variant is irrational when constructed (the constructors search for rational roots
//! exactly, see [`crate::roots`]); should refinement ever land exactly on the root, the number
//! records the rational value and behaves as a rational from then on.
//!
//! Refinement (bisection of the interval) happens behind `&self`, through interior mutability,
//! so comparisons and signs work on shared references and make later questions cheaper. As a
//! consequence `Real` is `Send` but not `Sync`, and [`Real::enclosure`] and the `Display` form
//! of an irrational number show its *current* interval, which may narrow over time.
//!
//! # Exactness
//! Every answer (order, equality, sign of a polynomial) is exact: equality of two roots is
//! decided by the gcd of their defining polynomials, a zero sign by the gcd with the
//! polynomial, a non-zero sign by Descartes' rule certifying that the polynomial has no root on
//! the interval. Floats appear only in [`Real::to_f64_approx`].

mod ord;
mod sign;

use crate::arith::{Interval, Rat, Sign};
use crate::budget::{Budget, BudgetExceeded};
use crate::poly::{UPoly, ZPoly};
use crate::roots::refine::{charge_eval, may_have_rational_root, rational_root_in, sign_at, Bracket};
use crate::roots::sturm::Sturm;
use crate::roots::{isolate_z, RootKind};
use std::cell::{OnceCell, RefCell};
use std::fmt;

/// A real algebraic number (see the module header for the representation).
#[derive(Clone)]
pub struct Real {
    kind: Kind,
}

#[derive(Clone)]
enum Kind {
    Rat(Rat),
    Root(Box<Root>),
}

#[derive(Clone)]
struct Root {
    poly: ZPoly,
    /// Set once if refinement hits the root exactly.
    exact: OnceCell<Rat>,
    bracket: RefCell<Bracket>,
}

const STAGE: &str = "algebraic number";

impl Real {
    /// The rational number `r`.
    pub fn from_rat(r: Rat) -> Real {
        Real { kind: Kind::Rat(r) }
    }

    /// The integer `n`.
    pub fn from_i64(n: i64) -> Real {
        Real::from_rat(Rat::from_i64(n))
    }

    pub fn zero() -> Real {
        Real::from_rat(Rat::zero())
    }

    /// The root of `p` in `(lo, hi)`.
    ///
    /// Given a non-zero `p` and `lo < hi` such that the open interval `(lo, hi)` contains
    /// exactly one distinct real root of `p` (`p` need not be square-free or primitive, and
    /// `lo`, `hi` may themselves be roots of `p`; `lo == hi` is accepted when `p(lo) = 0`).
    /// Returns that root, as a rational when it is one.
    ///
    /// # Panics
    /// If `p` is zero or `lo > hi`, or if `p` does not change sign over the interval (a
    /// cheap necessary condition); the full root count is a debug assertion (a Sturm count).
    /// [`Real::try_from_root`] checks instead of panicking.
    ///
    /// ```
    /// use qeplan::algebraic::Real;
    /// use qeplan::arith::Rat;
    /// use qeplan::poly::ZPoly;
    /// let sqrt2 = Real::from_root(&ZPoly::from_i64s(&[-2, 0, 1]), Rat::one(), Rat::from_i64(2));
    /// assert!(sqrt2.as_rat().is_none());
    /// assert_eq!(sqrt2.to_decimal(10), "1.4142135624");
    /// // (x - 1/3)(x^2 - 2): the root in (0, 1) is rational.
    /// let p = ZPoly::from_i64s(&[2, -6, -1, 3]);
    /// assert_eq!(Real::from_root(&p, Rat::zero(), Rat::one()).as_rat(), Some(&Rat::frac(1, 3)));
    /// ```
    pub fn from_root(p: &ZPoly, lo: Rat, hi: Rat) -> Real {
        // Unlimited: a caller with no budget (tests, examples, display helpers) pays for its
        // input's size; every library stage with a budget calls `from_root_budgeted`.
        Real::from_root_budgeted(p, lo, hi, &Budget::unlimited()).expect("unlimited budget")
    }

    /// [`Real::from_root`] under a budget: the moves off roots at the ends and the search for
    /// a rational root are charged by their evaluations' bit sizes.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"algebraic number"`, `"root isolation"` or `"polynomial gcd"`.
    ///
    /// # Panics
    /// As [`Real::from_root`].
    pub fn from_root_budgeted(p: &ZPoly, lo: Rat, hi: Rat, budget: &Budget) -> Result<Real, BudgetExceeded> {
        assert!(!p.is_zero(), "invariant: Real::from_root needs a non-zero polynomial");
        assert!(lo <= hi, "invariant: Real::from_root needs lo <= hi, got ({lo}, {hi})");
        if lo == hi {
            debug_assert!(p.sign_at(&lo) == Sign::Zero, "invariant: from_root with lo == hi needs a root");
            return Ok(Real::from_rat(lo));
        }
        let q = p.square_free_part_budgeted(budget)?;
        debug_assert_eq!(
            Sturm::new(&UPoly::from(&q)).count_distinct_in(&Interval::open(lo.clone(), hi.clone())),
            1,
            "invariant: Real::from_root needs a root of {p} in ({lo}, {hi}), exactly one"
        );
        let mut br = Bracket::new(&q, lo, hi, STAGE, budget)?;
        // Step 1: move ends that are roots of q off the roots.
        loop {
            charge_eval(&q, &br.lo, STAGE, budget)?;
            charge_eval(&q, &br.hi, STAGE, budget)?;
            if sign_at(&q, &br.lo) != Sign::Zero && sign_at(&q, &br.hi) != Sign::Zero {
                break;
            }
            if let Some(r) = br.bisect(&q, STAGE, budget)? {
                return Ok(Real::from_rat(r));
            }
        }
        assert!(
            sign_at(&q, &br.lo) != sign_at(&q, &br.hi),
            "invariant: Real::from_root needs a root of {p} in ({}, {})",
            br.lo,
            br.hi
        );
        Real::from_bracket(q, br, budget)
    }

    /// [`Real::from_root`] with its precondition checked exactly.
    ///
    /// Given `p`, `lo`, `hi`. Returns `None` unless `p` is non-zero, `lo <= hi`, and `(lo, hi)`
    /// contains exactly one distinct real root of `p` (or `lo == hi` is a root); otherwise
    /// the root, as [`Real::from_root`] builds it.
    ///
    /// ```
    /// use qeplan::algebraic::Real;
    /// use qeplan::arith::Rat;
    /// use qeplan::poly::ZPoly;
    /// let p = ZPoly::from_i64s(&[-2, 0, 1]);
    /// assert!(Real::try_from_root(&p, Rat::zero(), Rat::from_i64(2)).is_some());
    /// assert!(Real::try_from_root(&p, Rat::from_i64(-2), Rat::from_i64(2)).is_none()); // two roots
    /// assert!(Real::try_from_root(&p, Rat::from_i64(2), Rat::from_i64(3)).is_none()); // none
    /// ```
    pub fn try_from_root(p: &ZPoly, lo: Rat, hi: Rat) -> Option<Real> {
        if p.is_zero() || lo > hi {
            return None;
        }
        if lo == hi {
            return (p.sign_at(&lo) == Sign::Zero).then(|| Real::from_rat(lo));
        }
        let n = Sturm::new(&UPoly::from(p)).count_distinct_in(&Interval::open(lo.clone(), hi.clone()));
        (n == 1).then(|| Real::from_root(p, lo, hi))
    }

    /// Step 2 of the constructors: rational roots become rationals.
    fn from_bracket(q: ZPoly, br: Bracket, budget: &Budget) -> Result<Real, BudgetExceeded> {
        let c = q.coeffs();
        if c.len() == 2 {
            return Ok(Real::from_rat(Rat::new(-&c[0], c[1].clone())));
        }
        if may_have_rational_root(&q, budget)? {
            if let Some(r) = rational_root_in(&q, &mut br.clone(), budget)? {
                return Ok(Real::from_rat(r));
            }
        }
        let root = Root { poly: q, exact: OnceCell::new(), bracket: RefCell::new(br) };
        let x = Real { kind: Kind::Root(Box::new(root)) };
        debug_assert!(x.is_valid());
        Ok(x)
    }

    /// All real roots of `p` in increasing order, with multiplicities.
    ///
    /// Given a non-zero `p`. Returns `(root, multiplicity)` pairs; each irrational root is
    /// defined by the square-free factor of `p` it belongs to (Yun's decomposition), and
    /// rational roots are exact.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"root isolation"` or `"polynomial gcd"`.
    ///
    /// # Panics
    /// If `p` is zero.
    ///
    /// ```
    /// use qeplan::algebraic::Real;
    /// use qeplan::budget::Budget;
    /// use qeplan::poly::UPoly;
    /// let p = &UPoly::from_i64s(&[-2, 0, 1]) * &UPoly::from_i64s(&[0, 1]).pow(2); // x^2 (x^2 - 2)
    /// let r = Real::roots_of(&p, &Budget::unlimited()).unwrap();
    /// let shown: Vec<String> = r.iter().map(|(x, m)| format!("{} x{m}", x.to_decimal(3))).collect();
    /// assert_eq!(shown, ["-1.414 x1", "0 x2", "1.414 x1"]);
    /// ```
    pub fn roots_of(p: &UPoly, budget: &Budget) -> Result<Vec<(Real, u32)>, BudgetExceeded> {
        assert!(!p.is_zero(), "invariant: Real::roots_of needs a non-zero polynomial");
        let (_, z) = p.to_primitive_z_budgeted("polynomial gcd", budget)?;
        Real::roots_of_z(&z, budget)
    }

    /// [`Real::roots_of`] for a non-zero integer polynomial (a caller holding the primitive
    /// form already skips the conversion).
    ///
    /// # Errors
    /// [`BudgetExceeded`] from the isolation.
    pub fn roots_of_z(z: &ZPoly, budget: &Budget) -> Result<Vec<(Real, u32)>, BudgetExceeded> {
        assert!(!z.is_zero(), "invariant: Real::roots_of_z needs a non-zero polynomial");
        let iso = isolate_z(z, budget)?;
        let mut out = Vec::with_capacity(iso.roots.len());
        for mut r in iso.roots {
            let (f, m) = &iso.factors[r.factor];
            r.kind.bracket(f, budget)?;
            let x = match r.kind {
                RootKind::Exact(x) => Real::from_rat(x),
                RootKind::Between(..) => unreachable!("invariant: a bracket was just made"),
                // Isolation already searched for rational roots: build directly.
                RootKind::Open(br) => {
                    let root = Root { poly: f.clone(), exact: OnceCell::new(), bracket: RefCell::new(br) };
                    Real { kind: Kind::Root(Box::new(root)) }
                }
            };
            debug_assert!(x.is_valid());
            out.push((x, *m));
        }
        Ok(out)
    }

    /// `sqrt(r)` for `r >= 0` (`None` for negative `r`); rational when `r` is a square.
    ///
    /// ```
    /// use qeplan::algebraic::Real;
    /// use qeplan::arith::Rat;
    /// assert_eq!(Real::sqrt_of_rat(&Rat::frac(9, 4)).unwrap().as_rat(), Some(&Rat::frac(3, 2)));
    /// assert_eq!(Real::sqrt_of_rat(&Rat::from_i64(2)).unwrap().to_decimal(5), "1.41421");
    /// ```
    pub fn sqrt_of_rat(r: &Rat) -> Option<Real> {
        if r.is_negative() {
            return None;
        }
        let (n, d) = (r.numer(), r.denom());
        if let (Some(a), Some(b)) = (n.exact_sqrt(), d.exact_sqrt()) {
            return Some(Real::from_rat(Rat::new(a, b)));
        }
        let p = ZPoly::new(vec![-n, crate::arith::Int::zero(), d]);
        let hi = Rat::from_int(r.ceil() + crate::arith::Int::one());
        Some(Real::from_root(&p, Rat::zero(), hi))
    }

    /// Whether the representation invariants hold (including, for roots, square-freeness and
    /// a Sturm count of one root in the interval: `O(n^2)` work, meant for tests and debug
    /// assertions).
    pub fn is_valid(&self) -> bool {
        let Kind::Root(root) = &self.kind else { return true };
        let p = &root.poly;
        let deg_ok = p.degree().unwrap_or(0) >= 2;
        let prim_ok = p.primitive() == *p && p.lc().is_positive();
        let sqfree_ok = p.gcd(&p.derivative()).degree() == Some(0);
        if !(deg_ok && prim_ok && sqfree_ok) {
            return false;
        }
        if let Some(r) = root.exact.get() {
            return p.sign_at(r) == Sign::Zero;
        }
        let b = root.bracket.borrow();
        b.lo < b.hi
            && b.s_lo != Sign::Zero
            && p.sign_at(&b.lo) == b.s_lo
            && p.sign_at(&b.hi) == -b.s_lo
            && Sturm::new(&UPoly::from(p)).count_distinct_in(&Interval::open(b.lo.clone(), b.hi.clone())) == 1
    }

    /// The value, if the number is rational (known to be).
    pub fn as_rat(&self) -> Option<&Rat> {
        match &self.kind {
            Kind::Rat(r) => Some(r),
            Kind::Root(root) => root.exact.get(),
        }
    }

    pub fn is_rational(&self) -> bool {
        self.as_rat().is_some()
    }

    /// The defining polynomial of an irrational number (`None` for rationals).
    pub fn defining_poly(&self) -> Option<&ZPoly> {
        match &self.kind {
            Kind::Root(root) if root.exact.get().is_none() => Some(&root.poly),
            _ => None,
        }
    }

    /// The current enclosure: `(r, r)` for a rational `r`, else the open isolating interval
    /// `(lo, hi)`, which narrows as the number is refined.
    pub fn enclosure(&self) -> (Rat, Rat) {
        match &self.kind {
            Kind::Rat(r) => (r.clone(), r.clone()),
            Kind::Root(root) => match root.exact.get() {
                Some(r) => (r.clone(), r.clone()),
                None => {
                    let b = root.bracket.borrow();
                    (b.lo.clone(), b.hi.clone())
                }
            },
        }
    }

    /// Width of the current enclosure (0 for rationals).
    pub fn width(&self) -> Rat {
        let (lo, hi) = self.enclosure();
        hi - lo
    }

    /// One bisection of the interval, its evaluation charged by bits (degree × coefficient
    /// bits × precision bits, see [`crate::roots::refine`]); `false` when there is nothing to
    /// refine (rational).
    pub(crate) fn bisect_once(&self, budget: &Budget) -> Result<bool, BudgetExceeded> {
        let Kind::Root(root) = &self.kind else { return Ok(false) };
        if root.exact.get().is_some() {
            return Ok(false);
        }
        let hit = root.bracket.borrow_mut().bisect(&root.poly, STAGE, budget)?;
        if let Some(r) = hit {
            let _ = root.exact.set(r);
        }
        Ok(true)
    }

    /// Refine until the enclosure has width at most `width` (> 0).
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"algebraic number"`.
    pub fn refine_budgeted(&self, width: &Rat, budget: &Budget) -> Result<(), BudgetExceeded> {
        assert!(width.is_positive(), "invariant: refinement width must be positive");
        let Kind::Root(root) = &self.kind else { return Ok(()) };
        if root.exact.get().is_some() {
            return Ok(());
        }
        // Quadratic interval refinement (crate::roots::refine::qir), bisection as a fallback.
        let hit = root.bracket.borrow_mut().refine_to(&root.poly, width, STAGE, budget)?;
        if let Some(r) = hit {
            let _ = root.exact.set(r);
        }
        Ok(())
    }

    /// Refine until the enclosure has width at most `width` (> 0), with no budget (for
    /// callers that hold none; library stages use [`Real::refine_budgeted`]).
    pub fn refine_to(&self, width: &Rat) {
        self.refine_budgeted(width, &Budget::unlimited()).expect("unlimited budget");
    }

    /// The decimal expansion with `digits` digits after the point, correctly rounded (half
    /// away from zero), trailing zeros dropped; exact for rationals with a terminating
    /// expansion (see [`Rat::to_decimal`]).
    ///
    /// With no budget: for display of a few dozen digits, whose refinement is bounded by the
    /// number's size; a stage with a budget, or `digits` from the user, uses
    /// [`Real::to_decimal_budgeted`].
    pub fn to_decimal(&self, digits: usize) -> String {
        self.to_decimal_budgeted(digits, &Budget::unlimited()).expect("unlimited budget")
    }

    /// [`Real::to_decimal`] under a budget (refinement charged by bits).
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"algebraic number"`.
    pub fn to_decimal_budgeted(&self, digits: usize, budget: &Budget) -> Result<String, BudgetExceeded> {
        if let Some(r) = self.as_rat() {
            return Ok(r.to_decimal(digits));
        }
        // Refine to 10^-(digits+2), then until both ends round alike: an irrational number is
        // never on a rounding boundary, so this terminates.
        let mut w = Rat::new(crate::arith::Int::one(), crate::arith::Int::from(10).pow(digits as u32 + 2));
        loop {
            self.refine_budgeted(&w, budget)?;
            if let Some(r) = self.as_rat() {
                return Ok(r.to_decimal(digits));
            }
            let (lo, hi) = self.enclosure();
            budget.charge_words(STAGE, 4 * crate::budget::cost::mul(lo.bit_len() as u64 + hi.bit_len() as u64, 4 * digits as u64))?;
            let (a, b) = (lo.to_decimal(digits), hi.to_decimal(digits));
            if a == b {
                return Ok(a);
            }
            w = w.mul_pow2(-8);
        }
    }

    /// A floating-point approximation, for display only (refines to 2^-60 relative width).
    pub fn to_f64_approx(&self) -> f64 {
        if let Some(r) = self.as_rat() {
            return r.to_f64_approx();
        }
        // Relative width 2^-60: an irrational number is non-zero, so its interval eventually
        // excludes 0 and the relative width shrinks geometrically.
        loop {
            if let Some(r) = self.as_rat() {
                return r.to_f64_approx();
            }
            let (lo, hi) = self.enclosure();
            if lo.sign() == hi.sign() {
                let m = if lo.is_negative() { hi.abs() } else { lo.clone() };
                if &hi - &lo <= m.mul_pow2(-60) {
                    return Rat::midpoint(&lo, &hi).to_f64_approx();
                }
            }
            // No budget: about 60 bisections past the magnitude, for drawing only.
            let _ = self.bisect_once(&Budget::unlimited());
        }
    }

    /// `self + c` for a rational `c`, under a budget.
    ///
    /// Given a real and a rational. Returns their sum, exactly: for an irrational number the
    /// root of the defining polynomial shifted by `c` on the shifted interval. Such that the
    /// rational Taylor shift is charged by the bit sizes of its coefficients first.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"algebraic number"`.
    ///
    /// ```
    /// use qeplan::algebraic::Real;
    /// use qeplan::arith::Rat;
    /// use qeplan::budget::Budget;
    /// let s2 = Real::sqrt_of_rat(&Rat::from_i64(2)).unwrap();
    /// let x = s2.add_rat_budgeted(&Rat::frac(1, 2), &Budget::new(10_000)).unwrap();
    /// assert_eq!(x.to_decimal(4), "1.9142");
    /// ```
    pub fn add_rat_budgeted(&self, c: &Rat, budget: &Budget) -> Result<Real, BudgetExceeded> {
        if let Some(q) = self.as_rat() {
            return Ok(Real::from_rat(q + c));
        }
        let p = self.defining_poly().expect("invariant: irrational reals have a defining polynomial");
        // The rational Taylor shift and the content of the result, charged by bits first.
        let shifted = UPoly::from(p).shift_budgeted(&-c.clone(), STAGE, budget)?.to_primitive_z_budgeted(STAGE, budget)?.1;
        let (lo, hi) = self.enclosure();
        let br = Bracket::new(&shifted, lo + c, hi + c, STAGE, budget)?;
        let root = Root { poly: shifted, exact: OnceCell::new(), bracket: RefCell::new(br) };
        let x = Real { kind: Kind::Root(Box::new(root)) };
        debug_assert!(x.is_valid());
        Ok(x)
    }

    /// `-self`.
    pub fn neg(&self) -> Real {
        match &self.kind {
            Kind::Rat(r) => Real::from_rat(-r),
            Kind::Root(root) => {
                if let Some(r) = root.exact.get() {
                    return Real::from_rat(-r);
                }
                let p = root.poly.negate_var().primitive();
                let (lo, hi) = self.enclosure();
                // No evaluation needed: p(-x) has the sign of poly at -x up to the sign flip
                // of making the leading coefficient positive, and just right of -hi is just
                // left of hi, where poly has the sign -s_lo.
                let s_hi = -root.bracket.borrow().s_lo;
                let flip = if root.poly.degree().unwrap_or(0) % 2 == 1 { Sign::Negative } else { Sign::Positive };
                let br = Bracket { lo: -hi, hi: -lo, s_lo: s_hi * flip };
                debug_assert_eq!(br, Bracket::new(&p, br.lo.clone(), br.hi.clone(), STAGE, &Budget::unlimited()).expect("unlimited budget"));
                let root = Root { poly: p, exact: OnceCell::new(), bracket: RefCell::new(br) };
                Real { kind: Kind::Root(Box::new(root)) }
            }
        }
    }
}

impl From<Rat> for Real {
    fn from(r: Rat) -> Real {
        Real::from_rat(r)
    }
}

impl std::ops::Neg for &Real {
    type Output = Real;
    fn neg(self) -> Real {
        Real::neg(self)
    }
}

impl fmt::Display for Real {
    /// A rational prints as itself (`3/4`, `-2`). An irrational prints as
    /// `root(P, (lo, hi))`: the unique root of the polynomial `P` (in `x`, highest degree first)
    /// in the open interval `(lo, hi)`, e.g. `root(x^2 - 2, (1, 3/2))`. The interval is the
    /// current one and narrows after refinement; use [`Real::to_decimal`] for stable output.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(r) = self.as_rat() {
            return write!(f, "{r}");
        }
        let (lo, hi) = self.enclosure();
        let p = self.defining_poly().expect("irrational numbers have a defining polynomial");
        write!(f, "root({p}, ({lo}, {hi}))")
    }
}

impl fmt::Debug for Real {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Real({self})")
    }
}
