//! Exact arithmetic at sample points whose coordinates are real algebraic numbers.
//!
//! A sample point is a list of coordinates, each a [`Real`] with its own defining polynomial
//! over `Q` (no tower). Two questions are answered exactly:
//! * [`sign_at`]: the sign of a polynomial at the point. Rational coordinates are substituted
//!   exactly; one algebraic coordinate left goes to the univariate exact sign
//!   ([`Real::sign_of_budgeted`]); several go to interval evaluation on refined enclosures
//!   (Strzebonski's validated numerics), and when an interval still contains 0 after a few
//!   refinements, to an exact zero test ([`zero_test`]): Euclid's algorithm over the reals on
//!   the last coordinate's defining polynomial and `p` at the other coordinates, with every
//!   leading coefficient tested for 0 recursively, so no factorisation or tower is needed.
//!   A nonzero value is then signed by refinement, which terminates.
//! * [`roots_over`]: the distinct real roots of `p(a, y)` in `y`, or that `p(a, y)` vanishes
//!   identically (nullification). The roots are among those of the norm
//!   `R(y) = res_{x_1}(m_1, ... res_{x_k}(m_k, p))`, each candidate tested with [`sign_at`].
//!
//! Everything is charged to the budget before it is done (interval products by bits, the
//! resultants by their own cost model, refinements by bisection).

use std::cmp::Ordering;

use crate::algebraic::Real;
use crate::arith::{FIv, Int, Rat, Sign};
use crate::budget::{cost, Budget};
use crate::error::{Error, Result};
use crate::poly::{MPoly, UPoly, Var};

const STAGE: &str = "CAD sample point";

/// Interval rounds before the exact fallback of [`sign_at`].
const INTERVAL_ROUNDS: u32 = 4;

/// The point: `vars[i]` has the value `coords[i]`.
#[derive(Clone, Copy)]
pub struct Point<'a> {
    pub vars: &'a [Var],
    pub coords: &'a [Real],
}

impl<'a> Point<'a> {
    pub fn new(vars: &'a [Var], coords: &'a [Real]) -> Point<'a> {
        debug_assert_eq!(vars.len(), coords.len());
        Point { vars, coords }
    }
    fn value(&self, v: Var) -> Option<&'a Real> {
        self.vars.iter().position(|&u| u == v).map(|i| &self.coords[i])
    }
}

/// `p` with the point's rational coordinates substituted; the algebraic variables left.
fn substitute_rationals<'a>(p: &MPoly, pt: Point<'a>, budget: &Budget) -> Result<(MPoly, Vec<(Var, &'a Real)>)> {
    let mut alg = Vec::new();
    let mut rats = Vec::new();
    for v in p.vars() {
        let Some(r) = pt.value(v) else { continue };
        match r.as_rat() {
            Some(x) => rats.push((v, x)),
            None => alg.push((v, r)),
        }
    }
    let q = p.subst_rats_budgeted(&rats, STAGE, budget)?;
    alg.retain(|(v, _)| q.contains_var(*v));
    Ok((q, alg))
}

/// A closed rational interval `[lo, hi]`.
#[derive(Clone, Debug)]
struct Iv {
    lo: Rat,
    hi: Rat,
}

impl Iv {
    fn point(x: Rat) -> Iv {
        Iv { lo: x.clone(), hi: x }
    }
    fn add(&self, o: &Iv) -> Iv {
        Iv { lo: &self.lo + &o.lo, hi: &self.hi + &o.hi }
    }
    fn mul(&self, o: &Iv) -> Iv {
        let c = [&self.lo * &o.lo, &self.lo * &o.hi, &self.hi * &o.lo, &self.hi * &o.hi];
        let mut lo = c[0].clone();
        let mut hi = c[0].clone();
        for x in &c[1..] {
            if *x < lo {
                lo = x.clone();
            }
            if *x > hi {
                hi = x.clone();
            }
        }
        Iv { lo, hi }
    }
    fn scale(&self, k: &Rat) -> Iv {
        let (a, b) = (k * &self.lo, k * &self.hi);
        if a <= b {
            Iv { lo: a, hi: b }
        } else {
            Iv { lo: b, hi: a }
        }
    }
    fn pow(&self, e: u32) -> Iv {
        let mut acc = Iv::point(Rat::one());
        for _ in 0..e {
            acc = acc.mul(self);
        }
        if e % 2 == 0 && self.lo.is_negative() && self.hi.is_positive() && acc.lo.is_negative() {
            acc.lo = Rat::zero();
        }
        acc
    }
    fn sign(&self) -> Option<Sign> {
        if self.lo.is_positive() {
            Some(Sign::Positive)
        } else if self.hi.is_negative() {
            Some(Sign::Negative)
        } else if self.lo.is_zero() && self.hi.is_zero() {
            Some(Sign::Zero)
        } else {
            None
        }
    }
}

fn rat_bits(r: &Rat) -> u64 {
    r.bit_len() as u64
}

/// The interval value of `p` over the current enclosures of the point's algebraic coordinates,
/// charged by the bits of the products.
fn eval_box(p: &MPoly, alg: &[(Var, &Real)], budget: &Budget) -> Result<Iv> {
    let boxes: Vec<(Var, Iv)> = alg
        .iter()
        .map(|(v, r)| {
            let (lo, hi) = r.enclosure();
            (*v, Iv { lo, hi })
        })
        .collect();
    let box_bits: u64 = boxes.iter().map(|(_, b)| rat_bits(&b.lo).max(rat_bits(&b.hi))).max().unwrap_or(1);
    let mut acc = Iv::point(Rat::zero());
    for (m, c) in p.terms() {
        let deg = u64::from(m.degree()).max(1);
        budget.charge_words(STAGE, 4 * u128::from(deg) * cost::mul(box_bits * deg, box_bits + rat_bits(c)))?;
        let mut t = Iv::point(Rat::one());
        for &(v, e) in m.pairs() {
            let b = &boxes.iter().find(|(u, _)| *u == v).expect("every variable has a box").1;
            t = t.mul(&b.pow(e));
        }
        acc = acc.add(&t.scale(c));
    }
    Ok(acc)
}

/// [`eval_box`] in outward-rounded `f64` intervals: an enclosure of the same value, much
/// cheaper, used first; `None` when a number is out of `f64`'s range. Only a sign it
/// certifies (an interval excluding 0) is used. Also returns the sum of the terms'
/// magnitudes, which bounds what rounding can have added to the width.
fn eval_box_f64_mag(p: &MPoly, alg: &[(Var, &Real)], budget: &Budget) -> Result<Option<(FIv, f64)>> {
    let mut boxes: Vec<(Var, FIv)> = Vec::with_capacity(alg.len());
    for (v, r) in alg {
        let (lo, hi) = r.enclosure();
        let Some(b) = FIv::of(&lo, &hi) else { return Ok(None) };
        boxes.push((*v, b));
    }
    let terms = p.len() as u128;
    let deg = u128::from(p.total_degree()) + 1;
    let bits: u128 = p.terms().map(|(_, c)| rat_bits(c) as u128).sum();
    // A few float operations per variable power, and the exact checks of the coefficients'
    // conversions (linear in their size).
    budget.charge_words(STAGE, terms * deg * 4 + bits / 16 + 1)?;
    let mut acc = FIv::exact(0.0);
    let mut mag = 0.0f64;
    for (m, c) in p.terms() {
        let Some(mut t) = FIv::of_rat(c) else { return Ok(None) };
        for &(v, e) in m.pairs() {
            let b = boxes.iter().find(|(u, _)| *u == v).expect("every variable has a box").1;
            t = t * b.pow(e);
        }
        mag += t.lo.abs().max(t.hi.abs());
        acc = acc + t;
    }
    Ok(Some((acc, mag)))
}

/// [`eval_box_f64_mag`]'s interval alone.
fn eval_box_f64(p: &MPoly, alg: &[(Var, &Real)], budget: &Budget) -> Result<Option<FIv>> {
    Ok(eval_box_f64_mag(p, alg, budget)?.map(|(f, _)| f))
}

/// Shrink every algebraic coordinate's enclosure to at most `factor` times its width.
fn refine_all(alg: &[(Var, &Real)], factor: &Rat, budget: &Budget) -> Result<()> {
    for (_, r) in alg {
        let w = r.width();
        if w.is_positive() {
            r.refine_budgeted(&(&w * factor), budget)?;
        }
    }
    Ok(())
}

/// The sign of `p` at the point (every variable of `p` must have a coordinate).
///
/// # Errors
/// [`Error::Budget`] naming the stage.
pub fn sign_at(p: &MPoly, pt: Point<'_>, budget: &Budget) -> Result<Sign> {
    sign_impl(p, pt, false, budget)
}

/// [`sign_at`] for a polynomial known not to vanish at the point (a factor that has no root
/// there): interval refinement only, which terminates because the value is not 0.
pub fn sign_nonzero(p: &MPoly, pt: Point<'_>, budget: &Budget) -> Result<Sign> {
    sign_impl(p, pt, true, budget)
}

fn sign_impl(p: &MPoly, pt: Point<'_>, nonzero: bool, budget: &Budget) -> Result<Sign> {
    let (q, alg) = substitute_rationals(p, pt, budget)?;
    if let Some(c) = q.as_constant() {
        return Ok(c.sign());
    }
    if let Some(v) = q.vars().iter().find(|v| pt.value(**v).is_none()) {
        return Err(Error::invalid("cad", format!("internal: no coordinate for `{v}` at the sample point")));
    }
    if alg.len() == 1 {
        let (v, r) = alg[0];
        let u = q.to_upoly_budgeted(v, STAGE, budget)?.expect("one variable left");
        return Ok(r.sign_of_budgeted(&u, budget)?);
    }
    let quarter = Rat::frac(1, 4);
    let rounds = if nonzero { u32::MAX } else { INTERVAL_ROUNDS };
    for _ in 0..rounds {
        // Floats first: a certified sign ends it; an enclosure still wide compared with its
        // rounding means exact rationals over the same boxes would not decide either.
        if let Some((f, mag)) = eval_box_f64_mag(&q, &alg, budget)? {
            if let Some(s) = f.sign() {
                return Ok(s);
            }
            // Wide because of the boxes, not of rounding (which adds at most a few ulps of
            // `mag` per term): exact rationals would not decide either; refine.
            if f.is_wide_against(mag) {
                refine_all(&alg, &quarter, budget)?;
                continue;
            }
        }
        let iv = eval_box(&q, &alg, budget)?;
        if let Some(s) = iv.sign() {
            if s != Sign::Zero || !nonzero {
                return Ok(s);
            }
        }
        refine_all(&alg, &quarter, budget)?;
    }
    // Exact: a gcd over the reals decides whether the value is 0; if not, refinement
    // terminates. (A coordinate that refinement found to be rational is substituted first.)
    if alg.iter().any(|(_, r)| r.as_rat().is_some()) {
        return sign_impl(p, pt, nonzero, budget);
    }
    if zero_test(&q, &alg, budget)? {
        return Ok(Sign::Zero);
    }
    loop {
        if let Some(s) = eval_box_f64(&q, &alg, budget)?.and_then(FIv::sign) {
            return Ok(s);
        }
        let iv = eval_box(&q, &alg, budget)?;
        if let Some(s) = iv.sign() {
            if s != Sign::Zero {
                return Ok(s);
            }
        }
        refine_all(&alg, &quarter, budget)?;
    }
}

/// Whether `q` vanishes at the algebraic coordinates `alg` (every variable of `q` among them).
///
/// With `a_k` the last coordinate and `m_k` its defining polynomial: Euclid's algorithm on
/// `m_k(v)` and `q(a_1, ..., a_(k-1), v)` over the reals, by pseudo-remainders in
/// `Q[x_1, ..., x_(k-1)][v]` whose leading coefficients are tested for 0 at the other
/// coordinates recursively (so the defining polynomials need not be irreducible), gives
/// `G = gcd`. Its roots are roots of `m_k`, and `a_k`'s isolating interval holds only one root
/// of `m_k`, simple: `q(a) = 0` exactly when `G` changes sign on that interval.
fn zero_test(q: &MPoly, alg: &[(Var, &Real)], budget: &Budget) -> Result<bool> {
    budget.spend(STAGE, 1)?;
    if let Some(c) = q.as_constant() {
        return Ok(c.is_zero());
    }
    let Some(((v, a), others)) = alg.split_last() else {
        return Err(Error::invalid("cad", "internal: a variable without a coordinate"));
    };
    if let Some(r) = a.as_rat() {
        let q2 = q.subst_rat_budgeted(*v, r, STAGE, budget)?;
        return zero_test(&q2, others, budget);
    }
    if !q.contains_var(*v) {
        return zero_test(q, others, budget);
    }
    if others.is_empty() {
        let u = q.to_upoly_budgeted(*v, STAGE, budget)?.expect("one variable");
        return Ok(a.sign_of_budgeted(&u, budget)? == Sign::Zero);
    }
    // Truncation at the other coordinates: leading coefficients that vanish there dropped.
    let truncate = |p: &MPoly| -> Result<Vec<MPoly>> {
        let mut cs = p.coeffs_in_budgeted(*v, STAGE, budget)?;
        while let Some(c) = cs.last() {
            if !zero_test(c, others, budget)? {
                break;
            }
            cs.pop();
        }
        Ok(cs)
    };
    let m = MPoly::from_upoly(&UPoly::from(a.defining_poly().expect("irrational coordinate")), *v);
    let cs = truncate(q)?;
    if cs.is_empty() {
        return Ok(true);
    }
    if cs.len() == 1 {
        return Ok(false);
    }
    let mut x = m;
    let mut y = from_coeffs(&cs, *v);
    loop {
        budget.charge_words(STAGE, x.mul_cost_words(&y) * (u128::from(x.degree_in(*v)) + 1))?;
        let (_, r, _) = x.pseudo_div_budgeted(&y, *v, budget)?;
        let rc = truncate(&r)?;
        if rc.is_empty() {
            break;
        }
        if rc.len() == 1 {
            return Ok(false);
        }
        let mut r = from_coeffs(&rc, *v);
        let cont = r.content_in_budgeted(*v, budget)?;
        if cont.as_constant().is_none() {
            budget.charge_words(STAGE, r.mul_cost_words(&cont))?;
            r = r.exact_div(&cont).ok_or_else(|| Error::invalid("cad", "internal: content does not divide"))?;
        }
        x = y;
        y = r;
    }
    // G = y: a sign change on a's interval?
    let (lo, hi) = a.enclosure();
    let others_vars: Vec<Var> = others.iter().map(|(u, _)| *u).collect();
    let others_coords: Vec<Real> = others.iter().map(|(_, r)| (*r).clone()).collect();
    let pt = Point::new(&others_vars, &others_coords);
    let gl = y.subst_rat_budgeted(*v, &lo, STAGE, budget)?;
    let gh = y.subst_rat_budgeted(*v, &hi, STAGE, budget)?;
    let sl = sign_nonzero(&gl, pt, budget)?;
    let sh = sign_nonzero(&gh, pt, budget)?;
    Ok(sl != sh)
}

/// The roots of a polynomial specialised at a point.
pub enum RootsOver {
    /// `p(a, y)` is the zero polynomial.
    Nullified,
    /// Its distinct real roots, increasing.
    Roots(Vec<Real>),
}

/// The distinct real roots in `y` of `p(a, y)`, where every variable of `p` other than `y` has a
/// coordinate at the point.
///
/// # Errors
/// [`Error::Budget`]; [`Error::Unsupported`] in the degenerate case where the norm vanishes
/// identically through a conjugate of the point that is not the point itself (a tower
/// representation is needed then; never seen on the corpus).
pub fn roots_over(p: &MPoly, y: Var, pt: Point<'_>, budget: &Budget) -> Result<RootsOver> {
    let (q, alg) = substitute_rationals(p, pt, budget)?;
    if alg.is_empty() {
        let u = match q.to_upoly_budgeted(y, STAGE, budget)? {
            Some(u) => u,
            None => return Err(Error::invalid("cad", "internal: a projection factor has a variable without a coordinate")),
        };
        if u.is_zero() {
            return Ok(RootsOver::Nullified);
        }
        if u.degree() == Some(0) {
            return Ok(RootsOver::Roots(Vec::new()));
        }
        return Ok(RootsOver::Roots(Real::roots_of(&u, budget)?.into_iter().map(|(r, _)| r).collect()));
    }
    // Nullification: every coefficient in y vanishes at the point.
    let coeffs = q.coeffs_in_budgeted(y, STAGE, budget)?;
    let mut top = None;
    for (i, c) in coeffs.iter().enumerate().rev() {
        if sign_at(c, pt, budget)? != Sign::Zero {
            top = Some(i);
            break;
        }
    }
    let Some(deg) = top else { return Ok(RootsOver::Nullified) };
    if deg == 0 {
        return Ok(RootsOver::Roots(Vec::new()));
    }
    // The norm, eliminating the algebraic coordinates one by one; a defining polynomial that
    // shares a factor with every coefficient is split (only the part the coordinate is a root
    // of is kept).
    if alg.iter().any(|(_, r)| r.as_rat().is_some()) {
        return roots_over(p, y, pt, budget);
    }
    let mut r = q.clone();
    for (v, a) in &alg {
        let mut m = UPoly::from(a.defining_poly().expect("irrational coordinate"));
        loop {
            let mm = MPoly::from_upoly(&m, *v);
            let res = mm.resultant_budgeted(&r, *v, budget)?;
            if !res.is_zero() {
                r = res;
                break;
            }
            let h = common_factor(&m, &r, *v, budget)?;
            if h.degree().unwrap_or(0) == 0 {
                return Err(Error::unsupported("CAD lifting over this algebraic sample point (its norm vanishes identically)", None));
            }
            if a.sign_of_budgeted(&h, budget)? == Sign::Zero {
                return Err(Error::unsupported(
                    "CAD lifting over this algebraic sample point (a conjugate nullifies the polynomial; a tower representation is needed)",
                    None,
                ));
            }
            m = m.div_exact(&h).expect("h divides m");
        }
    }
    let norm = r.to_upoly_budgeted(y, STAGE, budget)?.expect("the norm is univariate in y");
    // How many of the norm's real roots are roots of p(a, y): a Sturm sequence at the point.
    let count = if deg == 1 {
        1
    } else if let Some(c) = count_by_subresultants(&q, y, &alg, deg, pt, budget)? {
        c
    } else {
        count_real_roots_at(&q, y, &coeffs, deg, pt, budget)?
    };
    if count == 0 {
        return Ok(RootsOver::Roots(Vec::new()));
    }
    let mut candidates: Vec<Real> = Real::roots_of(&norm, budget)?.into_iter().map(|(r, _)| r).collect();
    // Exclude candidates where p(a, candidate) is certainly not 0 until `count` are left (the
    // value at a non-root is not 0, so refinement excludes every one in the end).
    let quarter = Rat::frac(1, 4);
    while candidates.len() > count {
        budget.spend(STAGE, 1)?;
        let mut keep = Vec::with_capacity(candidates.len());
        for c in candidates {
            let mut ab: Vec<(Var, &Real)> = alg.clone();
            ab.push((y, &c));
            // Floats first (a sign they certify excludes the candidate), then rationals.
            let excluded = match eval_box_f64(&q, &ab, budget)? {
                Some(f) if f.sign().is_some() => true,
                _ => matches!(eval_box(&q, &ab, budget)?.sign(), Some(Sign::Positive | Sign::Negative)),
            };
            if !excluded {
                let w = c.width();
                if w.is_positive() {
                    c.refine_budgeted(&(&w * &quarter), budget)?;
                }
                keep.push(c);
            }
        }
        candidates = keep;
        refine_all(&alg, &quarter, budget)?;
        if candidates.len() < count {
            return Err(Error::invalid("cad", "internal: fewer root candidates than the Sturm count"));
        }
    }
    Ok(RootsOver::Roots(candidates))
}

/// `sum c_i y^i`.
fn from_coeffs(cs: &[MPoly], y: Var) -> MPoly {
    let mut out = MPoly::zero();
    for (i, c) in cs.iter().enumerate() {
        if c.is_zero() {
            continue;
        }
        out = &out + &(c * &MPoly::var(y).pow(i as u32));
    }
    out
}

/// Signed subresultant coefficients per `(factor, variable)`.
type SresMemo = crate::hash::FastMap<(MPoly, Var), std::rc::Rc<Vec<MPoly>>>;

thread_local! {
    /// Signed subresultant coefficients of `(p, dp/dy)` per `(p, y)`, for
    /// [`count_by_subresultants`]: a factor's are computed once and signed at every point of
    /// its stacks. Cleared past [`SRES_MEMO_LEN`] entries.
    static SRES_MEMO: std::cell::RefCell<SresMemo> = std::cell::RefCell::new(SresMemo::default());
}

const SRES_MEMO_LEN: usize = 64;

/// The signed subresultant coefficients `sr_n, ..., sr_0` of `p` (degree `n` in `y`) and
/// `dp/dy`, highest first: `sr_n = lc(p)`, `sr_j = (-1)^((n-j)(n-j-1)/2) psc_j(p, p')` below
/// (the rows of `p'` in the Sylvester–Habicht order).
pub fn signed_subresultants(p: &MPoly, y: Var, budget: &Budget) -> Result<std::rc::Rc<Vec<MPoly>>> {
    let key = (p.clone(), y);
    if let Some(r) = SRES_MEMO.with(|m| m.borrow().get(&key).cloned()) {
        budget.spend(STAGE, 1)?;
        return Ok(r);
    }
    let n = p.degree_in(y) as usize;
    let ps = p.subresultant_coeffs_budgeted(&p.derivative(y), y, budget)?;
    let mut out = Vec::with_capacity(n + 1);
    out.push(p.coeffs_in_budgeted(y, STAGE, budget)?.pop().unwrap_or_else(MPoly::zero));
    for j in (0..n).rev() {
        let c = ps.get(j).cloned().unwrap_or_else(MPoly::zero);
        let k = n - j;
        out.push(if (k * (k - 1) / 2) % 2 == 1 { -&c } else { c });
    }
    let out = std::rc::Rc::new(out);
    SRES_MEMO.with(|m| {
        let mut m = m.borrow_mut();
        if m.len() >= SRES_MEMO_LEN {
            m.clear();
        }
        m.insert(key, out.clone());
    });
    Ok(out)
}

/// Generalised permanences minus variations of `s_n, ..., s_0` (`s_n` not zero; Basu,
/// Pollack, Roy, *Algorithms in Real Algebraic Geometry*, Notation 4.30): over each gap from a
/// non-zero `s_i` to the next non-zero `s_k`, `(-1)^(d(d-1)/2) sign(s_i s_k)` when `d = i - k`
/// is odd, nothing when it is even.
fn pmv(signs: &[Sign]) -> i64 {
    let nz: Vec<(usize, Sign)> = signs.iter().copied().enumerate().filter(|(_, s)| *s != Sign::Zero).collect();
    let mut total = 0i64;
    for w in nz.windows(2) {
        let d = w[1].0 - w[0].0;
        if d % 2 == 1 {
            let same = w[0].1 == w[1].1;
            let eps = if (d * (d - 1) / 2) % 2 == 0 { 1 } else { -1 };
            total += if same { eps } else { -eps };
        }
    }
    total
}

/// The number of distinct real roots of `q(a, y)` from the signs at the point of the signed
/// subresultant coefficients of `q` and `dq/dy` (the Cauchy index of `q'/q`, BPR Theorem
/// 4.31), which are polynomials in the other variables computed once per factor; `None`
/// (use [`count_real_roots_at`]) unless `q` is bivariate in `y` and one algebraic
/// coordinate whose leading coefficient in `y` does not vanish at the point (degree `deg`).
fn count_by_subresultants(q: &MPoly, y: Var, alg: &[(Var, &Real)], deg: usize, pt: Point<'_>, budget: &Budget) -> Result<Option<usize>> {
    if alg.len() != 1 || q.degree_in(y) as usize != deg || q.vars().len() != 2 {
        return Ok(None);
    }
    let sr = signed_subresultants(q, y, budget)?;
    let mut signs = Vec::with_capacity(sr.len());
    for c in sr.iter() {
        signs.push(sign_at(c, pt, budget)?);
    }
    if signs[0] == Sign::Zero {
        return Ok(None);
    }
    let c = pmv(&signs);
    if c < 0 {
        return Err(Error::invalid("cad", "internal: a negative root count from the signed subresultants"));
    }
    Ok(Some(c as usize))
}

/// `p` with its leading coefficients in `y` that vanish at the point dropped, and the sign of
/// the leading coefficient left; `None` when `p` vanishes identically at the point.
fn truncate_at(p: &MPoly, y: Var, pt: Point<'_>, budget: &Budget) -> Result<Option<(Vec<MPoly>, Sign)>> {
    let mut cs = p.coeffs_in_budgeted(y, STAGE, budget)?;
    while let Some(c) = cs.last() {
        let s = sign_at(c, pt, budget)?;
        if s != Sign::Zero {
            return Ok(Some((cs, s)));
        }
        cs.pop();
    }
    Ok(None)
}

/// The number of distinct real roots of `p(a, y)` (of degree `deg >= 1` at the point, with
/// coefficients `coeffs` in `y`): the Sturm sequence of `p(a, y)` computed in `Q[x][y]` by
/// pseudo-remainders, each reduced by its content and truncated at the point, with signs
/// corrected by the exact signs at the point; then `V(-inf) - V(+inf)`.
fn count_real_roots_at(_q: &MPoly, y: Var, coeffs: &[MPoly], deg: usize, pt: Point<'_>, budget: &Budget) -> Result<usize> {
    let seq = sturm_at(y, coeffs, deg, pt, budget)?;
    let var = |signs: &[Sign]| signs.windows(2).filter(|w| w[0] != w[1]).count();
    let at_plus: Vec<Sign> = seq.iter().map(|(_, _, s)| *s).collect();
    let at_minus: Vec<Sign> = seq.iter().map(|(_, d, s)| if d % 2 == 1 { Sign::Negative * *s } else { *s }).collect();
    let (vm, vp) = (var(&at_minus), var(&at_plus));
    Ok(vm.saturating_sub(vp))
}

/// A Sturm sequence at the point: (polynomial in `Q[x][y]`, its degree in `y` at the point, the
/// sign of its leading coefficient there).
pub type SturmAt = Vec<(MPoly, usize, Sign)>;

/// The Sturm sequence of `p(a, y)` (coefficients `coeffs`, degree `deg >= 1` at the point).
pub fn sturm_at(y: Var, coeffs: &[MPoly], deg: usize, pt: Point<'_>, budget: &Budget) -> Result<SturmAt> {
    let s0: Vec<MPoly> = coeffs[..=deg].to_vec();
    let lc0 = sign_at(&s0[deg], pt, budget)?;
    let p0 = from_coeffs(&s0, y);
    let p1 = p0.derivative(y);
    // (polynomial, degree at the point, sign of its leading coefficient there)
    let mut seq: Vec<(MPoly, usize, Sign)> = vec![(p0, deg, lc0), (p1, deg - 1, lc0)];
    loop {
        let (a, da, _) = &seq[seq.len() - 2];
        let (b, db, lb) = &seq[seq.len() - 1];
        if *db == 0 {
            break;
        }
        budget.charge_words(STAGE, a.mul_cost_words(b) * (*da as u128 + 1))?;
        let (_, r, e) = a.pseudo_div_budgeted(b, y, budget)?;
        // lc(b)^e a = Q b + r: the true remainder at the point is r / lc(b)(a)^e.
        let scale = if e % 2 == 1 { *lb } else { Sign::Positive };
        let Some((cs, _)) = truncate_at(&r, y, pt, budget)? else { break };
        let mut r = from_coeffs(&cs, y);
        // Divide by the content (its sign at the point is not 0: it divides the leading
        // coefficient, which is not 0 there).
        let cont = r.content_in_budgeted(y, budget)?;
        let mut cont_sign = Sign::Positive;
        if cont.as_constant().is_none() {
            cont_sign = sign_nonzero(&cont, pt, budget)?;
            budget.charge_words(STAGE, r.mul_cost_words(&cont))?;
            r = r.exact_div(&cont).ok_or_else(|| Error::invalid("cad", "internal: content does not divide"))?;
        } else if let Some(c) = cont.as_constant() {
            if c.is_negative() {
                cont_sign = Sign::Negative;
            }
            r = r.scale(&c.recip().expect("content is not zero"));
        }
        // Next Sturm polynomial: -(r / lc(b)^e) = -scale * cont_sign * (r / cont).
        let flip = Sign::Negative * scale * cont_sign;
        if flip == Sign::Negative {
            r = -&r;
        }
        let dr = cs.len() - 1;
        let lr = sign_at(&r.coeffs_in_budgeted(y, STAGE, budget)?[dr], pt, budget)?;
        seq.push((r, dr, lr));
    }
    Ok(seq)
}

/// Sign variations of a Sturm sequence at `y = a` (zeros skipped), and whether the first
/// member vanishes there.
pub fn variations_at(seq: &SturmAt, y: Var, a: &Rat, pt: Point<'_>, budget: &Budget) -> Result<(usize, bool)> {
    let mut signs = Vec::with_capacity(seq.len());
    let mut first_zero = false;
    for (k, (p, _, _)) in seq.iter().enumerate() {
        let q = p.subst_rat_budgeted(y, a, STAGE, budget)?;
        let s = sign_at(&q, pt, budget)?;
        if k == 0 && s == Sign::Zero {
            first_zero = true;
        }
        if s != Sign::Zero {
            signs.push(s);
        }
    }
    Ok((signs.windows(2).filter(|w| w[0] != w[1]).count(), first_zero))
}

/// `Nullified` when `p(a, y)` vanishes identically, else an empty root list (the roots are not
/// computed).
pub fn nullified_at(p: &MPoly, y: Var, pt: Point<'_>, budget: &Budget) -> Result<RootsOver> {
    Ok(match truncate_at(p, y, pt, budget)? {
        None => RootsOver::Nullified,
        Some(_) => RootsOver::Roots(Vec::new()),
    })
}

/// The number of distinct roots of `p(a, y)` in `(lo, hi)`, where `p(a, lo)` and `p(a, hi)` are
/// not 0.
pub fn count_in(p: &MPoly, y: Var, lo: &Rat, hi: &Rat, pt: Point<'_>, budget: &Budget) -> Result<usize> {
    let Some((cs, _)) = truncate_at(p, y, pt, budget)? else { return Ok(0) };
    let deg = cs.len() - 1;
    if deg == 0 {
        return Ok(0);
    }
    let seq = sturm_at(y, &cs, deg, pt, budget)?;
    let (va, _) = variations_at(&seq, y, lo, pt, budget)?;
    let (vb, _) = variations_at(&seq, y, hi, pt, budget)?;
    Ok(va.saturating_sub(vb))
}

/// Isolation of the distinct real roots of `p(a, y)` by Sturm counts at rational points, for
/// points where a norm would be of high degree: open intervals `(lo, hi)` with rational ends
/// at which `p(a, .)` does not vanish, each holding exactly one distinct root, increasing.
pub fn isolate_at(p: &MPoly, y: Var, pt: Point<'_>, budget: &Budget) -> Result<Option<Vec<(Rat, Rat)>>> {
    let Some((cs, _)) = truncate_at(p, y, pt, budget)? else { return Ok(None) };
    let deg = cs.len() - 1;
    if deg == 0 {
        return Ok(Some(Vec::new()));
    }
    let seq = sturm_at(y, &cs, deg, pt, budget)?;
    // A bound on the roots: 1 + max |c_i| / |c_deg| from interval enclosures.
    let alg_all: Vec<(Var, &Real)> = pt.vars.iter().copied().zip(pt.coords.iter()).filter(|(_, r)| r.as_rat().is_none()).collect();
    let mut lc_min;
    loop {
        let iv = eval_box(&substitute_rationals(&cs[deg], pt, budget)?.0, &alg_all, budget)?;
        lc_min = if iv.lo.is_positive() { iv.lo.clone() } else if iv.hi.is_negative() { -iv.hi.clone() } else { Rat::zero() };
        if lc_min.is_positive() {
            break;
        }
        refine_all(&alg_all, &Rat::frac(1, 4), budget)?;
    }
    let mut top = Rat::zero();
    for c in &cs[..deg] {
        let iv = eval_box(&substitute_rationals(c, pt, budget)?.0, &alg_all, budget)?;
        let m = if iv.lo.abs() > iv.hi.abs() { iv.lo.abs() } else { iv.hi.abs() };
        if m > top {
            top = m;
        }
    }
    let bound = Rat::from_int((&top / &lc_min).ceil()) + Rat::one();
    let count = |a: &Rat, b: &Rat| -> Result<usize> {
        let (va, _) = variations_at(&seq, y, a, pt, budget)?;
        let (vb, _) = variations_at(&seq, y, b, pt, budget)?;
        Ok(va.saturating_sub(vb))
    };
    let mut out = Vec::new();
    let mut todo = vec![(-bound.clone(), bound)];
    while let Some((lo, hi)) = todo.pop() {
        budget.spend(STAGE, 1)?;
        let c = count(&lo, &hi)?;
        if c == 0 {
            continue;
        }
        if c == 1 {
            out.push((lo, hi));
            continue;
        }
        // Split at a point where p(a, .) does not vanish.
        let mut mid = Rat::midpoint(&lo, &hi);
        for k in 2..8 {
            if !variations_at(&seq, y, &mid, pt, budget)?.1 {
                break;
            }
            mid = &lo + &(&(&hi - &lo) * &Rat::frac(1, k + 1));
        }
        todo.push((mid.clone(), hi));
        todo.push((lo, mid));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    Ok(Some(out))
}

/// The gcd of the univariate `m(v)` with every coefficient of `r` seen as a polynomial in the
/// other variables over `Q[v]`.
fn common_factor(m: &UPoly, r: &MPoly, v: Var, budget: &Budget) -> Result<UPoly> {
    use std::collections::BTreeMap;
    let mut groups: BTreeMap<String, Vec<(u32, Rat)>> = BTreeMap::new();
    for (mono, c) in r.terms() {
        let key = mono.without(v).format();
        groups.entry(key).or_default().push((mono.degree_in(v), c.clone()));
    }
    let mut g = m.clone();
    for (_, ts) in groups {
        let d = ts.iter().map(|t| t.0).max().unwrap_or(0) as usize;
        budget.alloc(STAGE, d as u128 + 1)?;
        let mut cs = vec![Rat::zero(); d + 1];
        for (e, c) in ts {
            cs[e as usize] = c;
        }
        g = g.gcd_budgeted(&UPoly::new(cs), budget)?;
        if g.degree().unwrap_or(0) == 0 {
            break;
        }
    }
    Ok(g)
}

/// Sort and merge `(root, factor index)` pairs: equal roots (exactly) become one entry listing
/// every factor that vanishes there.
pub fn merge_roots(mut items: Vec<(Real, usize)>, budget: &Budget) -> Result<Vec<(Real, Vec<usize>)>> {
    // Insertion by exact comparison (stacks are small).
    let mut out: Vec<(Real, Vec<usize>)> = Vec::with_capacity(items.len());
    for (r, f) in items.drain(..) {
        let mut pos = out.len();
        let mut merged = false;
        for (i, (s, fs)) in out.iter_mut().enumerate() {
            match r.cmp_budgeted(s, budget)? {
                Ordering::Equal => {
                    fs.push(f);
                    merged = true;
                    break;
                }
                Ordering::Less => {
                    pos = i;
                    break;
                }
                Ordering::Greater => {}
            }
        }
        if !merged {
            out.insert(pos, (r, vec![f]));
        }
    }
    Ok(out)
}

/// Sample points of the sectors of a stack with these (sorted, distinct) section values:
/// `len + 1` rationals, the simplest in each open interval.
pub fn sector_samples(roots: &[Real], budget: &Budget) -> Result<Vec<Rat>> {
    let mut out = Vec::with_capacity(roots.len() + 1);
    if roots.is_empty() {
        out.push(Rat::zero());
        return Ok(out);
    }
    // An integer strictly below the first root: the enclosure is open for irrationals.
    let (lo, _) = roots[0].enclosure();
    let below = if roots[0].as_rat().is_some() { lo.floor() - Int::one() } else { lo.floor() };
    out.push(Rat::from_int(below));
    for w in roots.windows(2) {
        out.push(Real::simplest_between_budgeted(&w[0], &w[1], budget)?);
    }
    let last = &roots[roots.len() - 1];
    let (_, hi) = last.enclosure();
    let above = if last.as_rat().is_some() { hi.ceil() + Int::one() } else { hi.ceil() };
    out.push(Rat::from_int(above));
    Ok(out)
}


/// The sign of `p` at the point by interval evaluation alone, refining the enclosures at most
/// `rounds` times (one algebraic coordinate: the exact univariate sign); `None` when 0 stays
/// inside (the value may be 0).
pub fn sign_by_intervals(p: &MPoly, pt: Point<'_>, rounds: u32, budget: &Budget) -> Result<Option<Sign>> {
    let (q, alg) = substitute_rationals(p, pt, budget)?;
    if let Some(c) = q.as_constant() {
        return Ok(Some(c.sign()));
    }
    if alg.len() == 1 && q.vars().len() == 1 {
        let (v, r) = alg[0];
        let u = q.to_upoly_budgeted(v, STAGE, budget)?.expect("one variable left");
        return Ok(Some(r.sign_of_budgeted(&u, budget)?));
    }
    let quarter = Rat::frac(1, 4);
    for _ in 0..=rounds {
        if let Some(s) = eval_box_f64(&q, &alg, budget)?.and_then(FIv::sign) {
            return Ok(Some(s));
        }
        if let Some(s @ (Sign::Positive | Sign::Negative)) = eval_box(&q, &alg, budget)?.sign() {
            return Ok(Some(s));
        }
        refine_all(&alg, &quarter, budget)?;
    }
    Ok(None)
}

/// What interval arithmetic certifies about one factor on a closed interval `[a, b]`.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum On {
    /// No root in `[a, b]`.
    Excluded,
    /// Exactly one root in `(a, b)`, simple, and none at the ends.
    Simple,
    /// Convex or concave on `[a, b]` with equal signs at the ends: no root or one double root.
    Ambiguous,
    /// Nothing certified at this precision.
    Unknown,
}

/// Interval Horner: an enclosure of `sum c_j x^j` over `x`.
fn horner(cs: &[FIv], x: FIv) -> FIv {
    let mut acc = FIv::exact(0.0);
    for c in cs.iter().rev() {
        acc = acc * x + *c;
    }
    acc
}

/// An enclosure of `sum c_j x^j` over `[a, b]` (`m`, `r`: its midpoint and half-width) in
/// the centred form: the Taylor coefficients at `m` (synthetic division on intervals) times
/// `[-r^j, r^j]`, intersected with Horner's enclosure. Both are enclosures, so their
/// intersection is one; the centred form's overestimation shrinks with `r^2`.
fn centred(cs: &[FIv], ab: FIv, m: FIv, r: f64) -> FIv {
    let h = horner(cs, ab);
    let mut t: Vec<FIv> = cs.to_vec();
    let n = t.len();
    for i in 0..n {
        for j in (i + 1..n).rev() {
            t[j - 1] = t[j - 1] + t[j] * m;
        }
    }
    let mut acc = t.first().copied().unwrap_or(FIv::exact(0.0));
    let mut rp = FIv::exact(1.0);
    let sym = FIv { lo: -r, hi: r };
    for c in t.iter().skip(1) {
        rp = rp * sym;
        let w = rp.lo.abs().max(rp.hi.abs());
        acc = acc + *c * FIv { lo: -w, hi: w };
    }
    if !(acc.lo.is_finite() && acc.hi.is_finite()) {
        return h;
    }
    let (lo, hi) = (acc.lo.max(h.lo), acc.hi.min(h.hi));
    if lo <= hi {
        FIv { lo, hi }
    } else {
        h
    }
}

/// Coefficient enclosures of `k`-th derivative from those of the polynomial (exact integer
/// scalings, rounded outward).
fn derivative_boxes(cs: &[FIv], k: usize) -> Vec<FIv> {
    (k..cs.len())
        .map(|j| {
            let m: u64 = ((j + 1 - k)..=j).map(|i| i as u64).product();
            cs[j].scale_exact(m as f64)
        })
        .collect()
}

/// Most intervals one [`isolate_enclosed`] call examines before it gives up.
const ENCLOSED_INTERVALS: usize = 20_000;
/// Rounds of refining the point before [`isolate_enclosed`] gives up.
const ENCLOSED_ROUNDS: u32 = 12;

/// The distinct real roots of the factors `fs` at the point (every variable but `y` with a
/// coordinate), isolated by certified interval arithmetic alone (no norm, no Sturm sequence):
/// disjoint open intervals with rational ends, each holding exactly one root of exactly one
/// factor (whose index is given) and no root of the others, increasing; every root of every
/// factor is in one of them. `None` when the enclosures do not certify it within
/// [`ENCLOSED_ROUNDS`] refinements (the caller falls back to exact methods).
///
/// The caller establishes exactly (from the signs of projection factors on the cell): each
/// leading coefficient is nonzero at the point; no two factors share a root; each factor's roots
/// are simple, or (`double[i]`) it has exactly one multiple root, of multiplicity 2 (its
/// discriminant vanishes and its first principal subresultant coefficient does not).
///
/// Certificates on `[a, b]` (enclosures of the coefficients at the point, Horner's scheme on
/// intervals): `0` outside `f([a, b])` excludes roots; `0` outside `f'([a, b])` with opposite
/// signs at the ends proves one simple root; `0` outside `f''([a, b])` bounds the roots by 2
/// with multiplicity (opposite end signs: one simple root; equal ones: none or the double root).
/// A double root is taken where its factor has exactly one such undecided interval left and
/// every other piece of `[-B, B]` (a root bound) is certified: it must be there.
pub fn isolate_enclosed(fs: &[MPoly], y: Var, pt: Point<'_>, double: &[bool], budget: &Budget) -> Result<Option<Vec<(Rat, Rat, usize)>>> {
    let alg: Vec<(Var, &Real)> = pt.vars.iter().copied().zip(pt.coords.iter()).filter(|(_, r)| r.as_rat().is_none()).collect();
    let mut coeffs: Vec<Vec<MPoly>> = Vec::with_capacity(fs.len());
    for f in fs {
        let (q, _) = substitute_rationals(f, pt, budget)?;
        coeffs.push(q.coeffs_in_budgeted(y, STAGE, budget)?);
    }
    let degree: u128 = coeffs.iter().map(|c| c.len() as u128).sum::<u128>() + 1;
    let pieces = |a: &Rat, b: &Rat| -> Option<(FIv, FIv, FIv, FIv, f64)> {
        let m = Rat::midpoint(a, b);
        let r = crate::arith::FIv::of_rat(&(b - &m))?.hi;
        Some((FIv::of(a, b)?, FIv::of_rat(a)?, FIv::of_rat(b)?, FIv::of_rat(&m)?, r))
    };
    let mut todo: Vec<(Rat, Rat, u32)> = Vec::new();
    let mut roots: Vec<(Rat, Rat, usize)> = Vec::new();
    let mut examined = 0usize;
    let sixteenth = Rat::frac(1, 16);
    let mut started = false;
    for round in 0..=ENCLOSED_ROUNDS {
        if round > 0 {
            refine_all(&alg, &sixteenth, budget)?;
            refine_all(&alg, &sixteenth, budget)?;
            refine_all(&alg, &sixteenth, budget)?;
        }
        // Coefficient enclosures at this precision.
        let mut boxes: Vec<[Vec<FIv>; 3]> = Vec::with_capacity(fs.len());
        let mut ok = true;
        for cs in &coeffs {
            let mut b = Vec::with_capacity(cs.len());
            for c in cs {
                match eval_box_f64(c, &alg, budget)? {
                    Some(f) if f.is_finite() => b.push(f),
                    _ => return Ok(None),
                }
            }
            if b.last().and_then(|l| l.sign()).is_none() {
                ok = false;
            }
            let (d1, d2) = (derivative_boxes(&b, 1), derivative_boxes(&b, 2));
            boxes.push([b, d1, d2]);
        }
        if !ok {
            continue;
        }
        if !started {
            started = true;
            // A root bound for every factor: 1 + max |c_j| / |c_d| (Cauchy), from the enclosures.
            let mut bound = 1.0f64;
            for [b, _, _] in &boxes {
                let lc = b[b.len() - 1];
                let lc_min = lc.lo.abs().min(lc.hi.abs());
                let top = b[..b.len() - 1].iter().map(|c| c.lo.abs().max(c.hi.abs())).fold(0.0, f64::max);
                bound = bound.max(top / lc_min * 1.001 + 2.0);
            }
            if !bound.is_finite() || bound > 1e15 {
                return Ok(None);
            }
            let big = Rat::from_i64(bound.ceil() as i64);
            todo = vec![(-&big, big, 0)];
        }
        let max_depth = 40 + 6 * round;
        let mut unresolved: Vec<(Rat, Rat, u32)> = Vec::new();
        let mut ambiguous: Vec<(Rat, Rat, u32, usize)> = Vec::new();
        while let Some((a, b, depth)) = todo.pop() {
            examined += 1;
            if examined > ENCLOSED_INTERVALS {
                return Ok(None);
            }
            budget.charge_words(STAGE, 8 * degree)?;
            let Some((ab, fa, fb, fm, r)) = pieces(&a, &b) else { return Ok(None) };
            let on = |cs: &[FIv]| centred(cs, ab, fm, r);
            let mut open: Vec<(usize, On)> = Vec::new();
            for (i, [c, d1, d2]) in boxes.iter().enumerate() {
                let st = if on(c).sign().is_some() {
                    On::Excluded
                } else {
                    let ends = || (horner(c, fa).sign(), horner(c, fb).sign());
                    let monotone = on(d1).sign().is_some();
                    let shaped = monotone || (double[i] && on(d2).sign().is_some());
                    match (shaped, ends()) {
                        (true, (Some(sa), Some(sb))) if sa != sb => On::Simple,
                        (true, (Some(_), Some(_))) if monotone => On::Excluded,
                        (true, (Some(_), Some(_))) => On::Ambiguous,
                        _ => On::Unknown,
                    }
                };
                if st != On::Excluded {
                    open.push((i, st));
                }
            }
            match open.as_slice() {
                [] => {}
                [(i, On::Simple)] => roots.push((a, b, *i)),
                [(i, On::Ambiguous)] => ambiguous.push((a, b, depth, *i)),
                _ if depth >= max_depth => unresolved.push((a, b, depth)),
                _ => {
                    // Split where every undecided factor's value is certified nonzero (not at
                    // a root, nor lost in the enclosures' width); none of a few dyadic points
                    // qualifying, the point is refined first.
                    let w = &b - &a;
                    let mut split = None;
                    for (n, d) in [(1, 2), (7, 16), (9, 16), (3, 8), (5, 8)] {
                        let m = &a + &(&w * &Rat::frac(n, d));
                        let Some(fm) = FIv::of_rat(&m) else { return Ok(None) };
                        if open.iter().all(|(i, _)| horner(&boxes[*i][0], fm).sign().is_some()) {
                            split = Some(m);
                            break;
                        }
                    }
                    match split {
                        Some(m) => {
                            todo.push((m.clone(), b, depth + 1));
                            todo.push((a, m, depth + 1));
                        }
                        None => unresolved.push((a, b, depth)),
                    }
                }
            }
        }
        let mut again = unresolved;
        let count = |i: usize| ambiguous.iter().filter(|t| t.3 == i).count();
        let doubles: Vec<usize> = (0..fs.len()).filter(|&i| double[i]).collect();
        if again.is_empty() && doubles.iter().all(|&i| count(i) == 1) {
            roots.extend(ambiguous.into_iter().map(|(a, b, _, i)| (a, b, i)));
            roots.sort_by(|x, y| x.0.cmp(&y.0));
            return Ok(Some(roots));
        }
        if again.is_empty() && doubles.iter().any(|&i| count(i) == 0) {
            return Err(Error::invalid("cad", "internal: a factor's double root was not found by its enclosures"));
        }
        for (a, b, depth, i) in &ambiguous {
            if count(*i) > 1 {
                let m = Rat::midpoint(a, b);
                again.push((a.clone(), m.clone(), depth + 1));
                again.push((m, b.clone(), depth + 1));
            } else {
                again.push((a.clone(), b.clone(), *depth));
            }
        }
        todo = again;
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poly::parse::parse_poly;

    /// The signed-subresultant count agrees with the Sturm sequence at the point, at
    /// algebraic points (some on a discriminant, where roots merge) and for factors with
    /// repeated roots, pseudo-random bivariate polynomials included.
    #[test]
    fn subresultant_count_agrees_with_sturm_at_algebraic_points() {
        let b = Budget::unlimited();
        let (x, y) = (Var::new("x"), Var::new("y"));
        let mut points: Vec<Real> = Vec::new();
        for m in ["x^2 - 2", "x^3 - x - 1", "x^2 - 3", "x^4 - 10*x^2 + 1", "4*x^2 - 27"] {
            let u = parse_poly(m, &b).unwrap().to_upoly(x).unwrap();
            points.extend(Real::roots_of(&u, &b).unwrap().into_iter().map(|r| r.0));
        }
        let mut polys: Vec<MPoly> = ["y^2 - x", "y^3 - 3*y + x", "(y^2 - 2)*(y - x)^2", "y^4 - x*y^2 + 1", "(y^2 - x^2)*(y^3 + x*y + 1)", "x*y^5 - y^3 + 2*y - x^3"]
            .iter()
            .map(|s| parse_poly(s, &b).unwrap())
            .collect();
        let mut seed = 12345u64;
        let mut next = |k: i64| -> i64 {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 33) as i64 % (2 * k + 1)) - k
        };
        for _ in 0..40 {
            let mut p = MPoly::zero();
            let dy = 2 + (next(2).unsigned_abs() as u32);
            for i in 0..=dy {
                for j in 0..3u32 {
                    let c = next(3);
                    if c != 0 {
                        p = &p + &MPoly::term(Rat::from_i64(c), crate::poly::Monomial::var(y, i).mul(&crate::poly::Monomial::var(x, j)));
                    }
                }
            }
            polys.push(p);
        }
        let mut compared = 0;
        for p in &polys {
            if p.degree_in(y) < 2 || p.vars().len() != 2 {
                continue;
            }
            for a in &points {
                let vars = [x];
                let coords = [a.clone()];
                let pt = Point::new(&vars, &coords);
                let coeffs = p.coeffs_in(y);
                let deg = coeffs.len() - 1;
                if sign_at(&coeffs[deg], pt, &b).unwrap() == Sign::Zero {
                    continue;
                }
                let alg = [(x, a)];
                let fast = count_by_subresultants(p, y, &alg, deg, pt, &b).unwrap().expect("applies");
                let sturm = count_real_roots_at(p, y, &coeffs, deg, pt, &b).unwrap();
                assert_eq!(fast, sturm, "{p} at x = {a:?}");
                compared += 1;
            }
        }
        assert!(compared > 200, "only {compared} comparisons");
    }
}
