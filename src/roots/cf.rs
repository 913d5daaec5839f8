//! Continued-fraction isolation (Vincent–Akritas–Strzeboński) for clustered roots.
//!
//! A node is a polynomial `h(y)` with a Möbius map `x = (a y + b) / (c y + d)` (`a, b, c, d >= 0`,
//! `ad != bc`) taking `(0, inf)` onto an interval of the caller's coordinate `x`, such that the
//! roots of `h` in `(0, inf)` are the images of the caller's roots in that interval. Descartes'
//! rule on `h` itself bounds the positive roots (exact for 0 and 1). Otherwise:
//! 1. a lower bound `2^t <= ` every positive root of `h` ([`lmq_log2`] of the reversed
//!    polynomial); while `t >= 0`, `h(y) -> h(2^t (y + 1))` (a scaling, then a Taylor shift by
//!    one; all roots stay positive);
//! 2. split at 1: `h(y + 1)` holds the roots in `(1, inf)`, `(y + 1)^n h(1 / (y + 1))` those in
//!    `(0, 1)`; a root at 1 is recorded exactly and divided out of both.
//!
//! Step 1 is what bisection lacks: a pair of roots `eps` apart costs bisection about
//! `log2(1 / eps)` levels, each a Taylor shift of growing coefficients, while the lower bound
//! jumps to the pair's neighbourhood in a few shifts (Akritas & Strzeboński, "A comparative
//! study of two real root isolation methods", 2005; the LMQ bound: Akritas, Strzeboński &
//! Vigklas, "Improving the performance of the continued fractions method using new bounds of
//! positive roots", 2008).
//!
//! The bisection of [`super::descartes`] hands a node over to [`isolate_cf`] when it is still
//! unresolved deep in the tree (see [`super::descartes::cf_depth`]); the interval ends of the
//! continued fractions are rationals, made dyadic by the caller.

use crate::arith::{Int, Rat, Sign};
use crate::budget::{cost, Budget, BudgetExceeded};

use super::bounds::ceil_div;
use super::descartes::{shift_words, Piece, STAGE};
use super::fixed::Fx;
#[cfg(test)]
use super::descartes::CF_DEPTH;

/// The local-max-quadratic bound (LMQ) on the positive roots, as a power of two, from bit
/// lengths alone.
///
/// Given coefficients (lowest first) with a non-zero last one. Returns `Some(u)` such that every
/// positive root is `< 2^u`, or `None` when there is no coefficient of sign opposite to the
/// leading one (no positive root, by Descartes' rule).
///
/// Each coefficient `a_i` of the wrong sign is paired with a coefficient `a_j`, `j > i`, of the
/// leading sign, of which it uses the share `a_j / 2^(t_j)` (`t_j = 1, 2, ...` each time `a_j`
/// is picked, so the shares sum to less than `a_j`): for `x >= 2^u` each share dominates its
/// `|a_i| x^i`, so the polynomial is positive. With `2^(b - 1) <= |a| < 2^b` the exponent
/// `ceil((t_j + b_i - b_j + 1) / (j - i))` overestimates `log2 (2^(t_j) |a_i| / a_j)^(1/(j-i))`,
/// and the pick is the least such exponent.
pub(crate) fn lmq_log2(c: &[Int]) -> Option<i64> {
    let sg: Vec<i8> = c.iter().map(|x| match x.sign() {
        Sign::Negative => -1,
        Sign::Zero => 0,
        Sign::Positive => 1,
    }).collect();
    let bl: Vec<i64> = c.iter().map(|x| x.bit_len() as i64).collect();
    lmq_log2_of(&sg, &bl)
}

/// [`lmq_log2`] of a fixed-width vector's coefficients, read backwards when `reversed` (the
/// bound for `y^n h(1 / y)`, whose positive roots are the inverses of `h`'s).
fn lmq_log2_fx(h: &Fx, reversed: bool) -> Option<i64> {
    let n = h.len();
    let at = |i: usize| if reversed { n - 1 - i } else { i };
    let sg: Vec<i8> = (0..n).map(|i| h.sign(at(i))).collect();
    let bl: Vec<i64> = (0..n).map(|i| h.coef_bit_len(at(i)) as i64).collect();
    lmq_log2_of(&sg, &bl)
}

/// The LMQ bound from the coefficients' signs (-1, 0, 1) and exact bit lengths.
fn lmq_log2_of(sg: &[i8], bl: &[i64]) -> Option<i64> {
    let n = sg.len().checked_sub(1)?;
    let s = sg[n];
    if s == 0 {
        return None;
    }
    let pos: Vec<usize> = (0..=n).filter(|&j| sg[j] == s).collect();
    let mut t = vec![1i64; pos.len()];
    let mut best: Option<i64> = None;
    for i in (0..n).rev() {
        if sg[i] == 0 || sg[i] == s {
            continue;
        }
        let start = pos.partition_point(|&j| j <= i);
        let mut pick: Option<(i64, usize)> = None;
        for (k, &j) in pos.iter().enumerate().skip(start) {
            let e = ceil_div(t[k] + bl[i] - bl[j] + 1, (j - i) as i64);
            if pick.map_or(true, |(m, _)| e < m) {
                pick = Some((e, k));
            }
        }
        // a_n has the leading sign and n > i, so there is a pick.
        let (e, k) = pick.expect("invariant: the leading coefficient is a candidate");
        t[k] += 1;
        best = Some(best.map_or(e, |b| b.max(e)));
    }
    best
}

/// Charge a Taylor shift by one of `h` (at most `grown` bits wide before it) and its copy.
fn charge_shift(n: u64, grown: u64, budget: &Budget) -> Result<(), BudgetExceeded> {
    budget.alloc(STAGE, 2 * u128::from(n) * u128::from(cost::limbs(grown.saturating_add(n))))?;
    budget.charge_words(STAGE, shift_words(n, grown, 1) + 4 * u128::from(n) * u128::from(cost::limbs(grown.saturating_add(n))))
}

/// `h(y + 1)` into `out` (buffers reused), charged first, with powers of two divided out.
fn shifted_one_into(h: &Fx, out: &mut Fx, budget: &Budget) -> Result<(), BudgetExceeded> {
    let n = h.len() as u64;
    charge_shift(n, h.bits(), budget)?;
    h.copy_with_room(n, out);
    out.taylor_shift_one();
    out.remove_two_content();
    Ok(())
}

/// `(y + 1)^n h(1 / (y + 1))` into `out`, charged first, with powers of two divided out.
fn invert_shift_into(h: &Fx, out: &mut Fx, budget: &Budget) -> Result<(), BudgetExceeded> {
    let n = h.len() as u64;
    charge_shift(n, h.bits(), budget)?;
    h.reversed_with_room(n, out);
    out.taylor_shift_one();
    out.remove_two_content();
    Ok(())
}

/// `(y + 1)^n h(1 / (y + 1))`, charged first: the node a bisection hands over.
pub(crate) fn invert_shift(h: &Fx, budget: &Budget) -> Result<Fx, BudgetExceeded> {
    let mut out = Fx::empty();
    invert_shift_into(h, &mut out, budget)?;
    Ok(out)
}

/// A Möbius map `y -> (a y + b) / (c y + d)`.
#[derive(Clone, Debug)]
struct Mobius {
    a: Int,
    b: Int,
    c: Int,
    d: Int,
}

impl Mobius {
    /// The image of 0.
    fn at_zero(&self) -> Rat {
        Rat::new(self.b.clone(), self.d.clone())
    }
    /// The image of infinity (`c > 0` throughout: every map starts bounded).
    fn at_inf(&self) -> Rat {
        Rat::new(self.a.clone(), self.c.clone())
    }
}

/// The roots of `h` in `(0, inf)`, where `x = 1 / (1 + y)` (so these are the roots in `(0, 1)`
/// of the caller's `g` when `h = (y + 1)^n g(1 / (y + 1))`), isolated by continued fractions and
/// appended to `out` through `to_caller` (`x` in `(0, 1)` to the caller's coordinate, increasing).
///
/// Given `h` square-free with `h(0) != 0` and a non-zero leading coefficient. Intervals are open
/// with rational ends that are not roots; a root met at a split point is exact.
///
/// # Errors
/// [`BudgetExceeded`] in stage `"root isolation"`: every shift is charged by its size first.
pub(crate) fn isolate_cf(h: Fx, to_caller: &dyn Fn(Rat) -> Rat, budget: &Budget, out: &mut Vec<Piece>) -> Result<(), BudgetExceeded> {
    let m0 = Mobius { a: Int::zero(), b: Int::one(), c: Int::one(), d: Int::one() };
    let mut stack = vec![(h, m0)];
    // Coefficient buffers of finished nodes, reused (a node's shifts allocate nothing then).
    let mut pool: Vec<Fx> = Vec::new();
    while let Some((h, mut m)) = stack.pop() {
        if h.len() <= 1 {
            pool.push(h);
            continue;
        }
        // Descartes on (0, inf) directly (a count of 0 or 1 is exact).
        // Each sign reads up to the coefficient's limbs.
        budget.charge_words(STAGE, h.limbs() as u128)?;
        match h.variations_capped(2) {
            0 => {
                pool.push(h);
                continue;
            }
            1 => {
                let (p, q) = (to_caller(m.at_zero()), to_caller(m.at_inf()));
                out.push(if p < q { Piece::Open(p, q) } else { Piece::Open(q, p) });
                pool.push(h);
                continue;
            }
            _ => {}
        }
        // Step 1: shift by the lower bound on the positive roots, when it is at least 1.
        // The bound compares n^2 / 4 pairs; signs and bit lengths read every limb.
        budget.charge_words(STAGE, (h.len() as u128).pow(2) / 4 + 2 * h.limbs() as u128)?;
        if let Some(u) = lmq_log2_fx(&h, true) {
            if u <= 0 {
                // Every positive root is >= 2^t >= 1: scale by 2^t (so the roots are >= 1),
                // then shift by one. Scaling rather than shifting by 2^t: a bound that is off by
                // a factor would otherwise take one huge shift per factor it is off by, while the
                // scaled roots are small numbers that unit steps resolve.
                let t = (-u) as usize;
                let mut g = pool.pop().unwrap_or_else(Fx::empty);
                let h = if t > 0 {
                    let n = h.len() as u64;
                    let grown = h.bits().saturating_add(n.saturating_mul(t as u64));
                    budget.alloc(STAGE, u128::from(n) * u128::from(cost::limbs(grown)))?;
                    budget.charge_words(STAGE, 2 * u128::from(n) * u128::from(cost::limbs(grown)))?;
                    h.scaled_by_pow2_into(t, 0, &mut g);
                    g.remove_two_content();
                    pool.push(h);
                    m.a = m.a.shl(t);
                    m.c = m.c.shl(t);
                    std::mem::replace(&mut g, pool.pop().unwrap_or_else(Fx::empty))
                } else {
                    h
                };
                shifted_one_into(&h, &mut g, budget)?;
                pool.push(h);
                m.b += &m.a;
                m.d += &m.c;
                if g.is_zero_at(0) {
                    out.push(Piece::Exact(to_caller(m.at_zero())));
                    g.drop_first();
                }
                // The bound again on the shifted polynomial (its variations may have dropped).
                stack.push((g, m));
                continue;
            }
        }
        // Step 2: split at 1.
        let mut right = pool.pop().unwrap_or_else(Fx::empty);
        shifted_one_into(&h, &mut right, budget)?;
        let mut left = pool.pop().unwrap_or_else(Fx::empty);
        invert_shift_into(&h, &mut left, budget)?;
        pool.push(h);
        let mr = Mobius { a: m.a.clone(), b: &m.a + &m.b, c: m.c.clone(), d: &m.c + &m.d };
        let ml = Mobius { a: m.b.clone(), b: &m.a + &m.b, c: m.d.clone(), d: &m.c + &m.d };
        if right.is_zero_at(0) {
            // h(1) = 0: the root is the image of 1; y divides both children.
            out.push(Piece::Exact(to_caller(mr.at_zero())));
            right.drop_first();
            debug_assert!(left.is_zero_at(0));
            left.drop_first();
        }
        stack.push((left, ml));
        stack.push((right, mr));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ints(c: &[i64]) -> Vec<Int> {
        c.iter().map(|&x| Int::from(x)).collect()
    }

    /// The LMQ bound is a bound: no positive root at or beyond 2^u (checked on polynomials with
    /// known roots), and it is tight within a small factor on a sparse polynomial.
    #[test]
    fn lmq_bounds_positive_roots() {
        // (x - 3)(x - 5)(x + 7) = x^3 - x^2 - 41x + 105
        let u = lmq_log2(&ints(&[105, -41, -1, 1])).unwrap();
        assert!(u >= 3, "{u}");
        // x^2 - 2: root 1.41
        assert!(lmq_log2(&ints(&[-2, 0, 1])).unwrap() >= 1);
        assert_eq!(lmq_log2(&ints(&[2, 0, 1])), None);
        // (x - 1000)(x - 1)
        assert!(lmq_log2(&ints(&[1000, -1001, 1])).unwrap() >= 10);
        // x^1000 - 3 x^617 + 5 x^123 - 7 x + 2: largest positive root ~1.003
        let mut c = vec![Int::zero(); 1001];
        c[1000] = Int::one();
        c[617] = Int::from(-3);
        c[123] = Int::from(5);
        c[1] = Int::from(-7);
        c[0] = Int::from(2);
        assert_eq!(lmq_log2(&c), Some(1));
    }

    fn up(c: &[i64]) -> crate::poly::UPoly {
        crate::poly::UPoly::from_i64s(c)
    }

    /// The isolation invariant, with every count from a Sturm sequence: as many intervals as
    /// distinct real roots, sorted and disjoint, one root in each, no end a root, exact roots
    /// roots, open ends dyadic.
    fn check_against_sturm(p: &crate::poly::UPoly, ctx: &str) {
        use crate::arith::Interval;
        let r = crate::roots::isolate(p, &Budget::unlimited()).unwrap();
        let s = crate::roots::sturm::Sturm::new(p);
        assert_eq!(r.len(), s.count_real(), "{ctx}: number of roots");
        for (i, iv) in r.iter().enumerate() {
            if i > 0 {
                let touch_ok = !r[i - 1].is_exact() && !iv.is_exact();
                assert!(r[i - 1].hi < iv.lo || (touch_ok && r[i - 1].hi == iv.lo), "{ctx}: order {} {}", r[i - 1], iv);
            }
            if let Some(x) = iv.exact() {
                assert!(p.eval(x).is_zero(), "{ctx}: exact {x}");
                continue;
            }
            assert!(iv.lo.is_dyadic() && iv.hi.is_dyadic(), "{ctx}: dyadic ends {iv}");
            assert!(!p.eval(&iv.lo).is_zero() && !p.eval(&iv.hi).is_zero(), "{ctx}: ends {iv}");
            assert_eq!(s.count_distinct_in(&Interval::open(iv.lo.clone(), iv.hi.clone())), 1, "{ctx}: one root in {iv}");
        }
    }

    /// Continued fractions from the root node on (the depth override 0), and at the default
    /// depth, on the families of the bench: clusters (Mignotte, twins, close quadratics), many
    /// roots (Chebyshev, Wilkinson), sparse high degree, huge and tiny coefficients, roots at
    /// dyadic and non-dyadic rationals; every count checked by Sturm.
    #[test]
    fn continued_fractions_match_sturm() {
        use crate::arith::Rat;
        use crate::poly::UPoly;
        let mignotte = |n: usize, a: i64, k: i64| {
            let lin = up(&[-1, a]);
            &UPoly::monomial(Rat::one(), n) - &lin.pow(2).scale(&Rat::from_i64(k))
        };
        let cheb = |n: usize| {
            let (mut a, mut b) = (UPoly::one(), up(&[0, 1]));
            for _ in 1..n {
                let c = &(&up(&[0, 2]) * &b) - &a;
                a = b;
                b = c;
            }
            b
        };
        let mut ps: Vec<(String, UPoly)> = vec![
            ("mignotte 30 1000".into(), mignotte(30, 1000, 2)),
            ("mignotte 20 100".into(), mignotte(20, 100, 2)),
            ("mignotte twin".into(), &mignotte(16, 100, 2) * &mignotte(16, 100, 3)),
            ("mignotte prod".into(), &mignotte(12, 100, 2) * &mignotte(14, 1000, 2)),
            ("T25".into(), cheb(25)),
            ("T40".into(), cheb(40)),
            ("W20".into(), (1..=20).fold(UPoly::one(), |acc, k| &acc * &up(&[-k, 1]))),
            ("non-dyadic".into(), &(&up(&[-1, 3]) * &up(&[-2, 5])) * &(&up(&[-7, 0, 1]) * &up(&[1, -1000, 0, 3]))),
            ("dyadic".into(), &(&up(&[-1, 4]) * &up(&[3, 8])) * &up(&[-3, 0, 0, 1])),
            ("huge".into(), &up(&[-1, 0, 1]) * &UPoly::new(vec![Rat::from_int(-Int::one().shl(300)), Rat::zero(), Rat::one()])),
            ("tiny".into(), &up(&[-2, 0, 1]) * &UPoly::new(vec![-Rat::one().mul_pow2(-400), Rat::zero(), Rat::one()])),
        ];
        let mut c = vec![0i64; 201];
        c[200] = 1;
        c[117] = -3;
        c[31] = 5;
        c[1] = -7;
        c[0] = 2;
        ps.push(("sparse 200".into(), up(&c)));
        for k in [10i64, 60, 150] {
            let eps = Rat::one().mul_pow2(-k);
            let q = |d: Rat, b: i64| UPoly::new(vec![-(Rat::from_i64(7) + d), Rat::from_i64(b), Rat::one()]);
            ps.push((format!("close quadratics {k}"), &(&q(Rat::zero(), 0) * &q(eps.clone(), 0)) * &q(-eps, 1)));
        }
        // Clusters at non-dyadic points, where the bisection's streak of splits keeping every
        // root in one child (not at an end) hands the node to continued fractions early.
        for k in [20usize, 70, 130] {
            let cl = |a: i64, b: i64| &(&up(&[-a, b]) * &up(&[-a, b])).scale(&Rat::one().mul_pow2(2 * k as i64)) - &UPoly::one();
            ps.push((format!("cluster at 1/3 and 5/7, 2^-{k}"), &(&cl(1, 3) * &cl(5, 7)) * &mignotte(9, 37, 5)));
        }
        for (name, p) in &ps {
            for depth in [Some(0), Some(3), None] {
                CF_DEPTH.with(|d| d.set(depth));
                check_against_sturm(p, &format!("{name} (cf depth {depth:?})"));
            }
        }
        CF_DEPTH.with(|d| d.set(None));
    }

    /// Every continued-fraction step is charged first: budgets from tiny to ample end in an
    /// answer or in `BudgetExceeded` for isolation, never past the limit.
    #[test]
    fn continued_fractions_respect_budgets() {
        use crate::arith::Rat;
        use crate::poly::UPoly;
        let m = |n: usize, k: i64| &UPoly::monomial(Rat::one(), n) - &up(&[-1, 100]).pow(2).scale(&Rat::from_i64(k));
        let p = &m(16, 2) * &m(16, 3);
        CF_DEPTH.with(|d| d.set(Some(0)));
        for steps in [1u64, 100, 10_000, 100_000, 1_000_000, 10_000_000, 100_000_000] {
            let b = Budget::new(steps);
            match crate::roots::isolate(&p, &b) {
                Ok(r) => assert_eq!(r.len(), 8),
                Err(e) => assert!(e.stage == STAGE || e.stage == "polynomial gcd", "{e}"),
            }
            assert!(b.spent() <= steps);
        }
        CF_DEPTH.with(|d| d.set(None));
    }

    /// Fixed width back to integers, across limb boundaries and signs.
    #[test]
    fn fixed_round_trip() {
        let mut v = Vec::new();
        for k in [0usize, 1, 62, 63, 64, 65, 127, 128, 200] {
            for d in [-1i64, 0, 1] {
                let x = Int::one().shl(k) + Int::from(d);
                v.push(x.clone());
                v.push(-x);
            }
        }
        assert_eq!(Fx::from_ints(&v, 5).to_ints(), v);
    }

    /// The fixed-width shifts of the continued fractions against the general-integer
    /// reference: `h(y + 1)`, `(y + 1)^n h(1 / (y + 1))` and `h(2^t y)`, each with powers of two
    /// divided out, and the exact bit lengths the LMQ bound reads.
    #[test]
    fn fixed_shifts_match_naive() {
        let strip = |mut v: Vec<Int>| {
            let tz = v.iter().filter_map(Int::trailing_zeros).min().unwrap_or(0);
            for x in v.iter_mut() {
                *x = x.shr_floor(tz);
            }
            v
        };
        let cases = [ints(&[3, -5, 0, 7, -1]), ints(&[-8, 0, 0, 4]), ints(&[1 << 40, -(1 << 62), 3, i64::MIN + 1, 5]), ints(&[-1, -2, -4, -8, -1 << 20])];
        for h in &cases {
            let fx = Fx::from_ints(h, 0);
            let mut out = Fx::empty();
            shifted_one_into(&fx, &mut out, &Budget::unlimited()).unwrap();
            let mut want = h.clone();
            super::super::descartes::taylor_shift(&mut want, &Int::one());
            assert_eq!(out.to_ints(), strip(want), "shift of {h:?}");
            invert_shift_into(&fx, &mut out, &Budget::unlimited()).unwrap();
            let mut want: Vec<Int> = h.iter().rev().cloned().collect();
            super::super::descartes::taylor_shift(&mut want, &Int::one());
            assert_eq!(out.to_ints(), strip(want), "inverted shift of {h:?}");
            for t in [1usize, 3, 64, 70] {
                fx.scaled_by_pow2_into(t, 5, &mut out);
                let want: Vec<Int> = h.iter().enumerate().map(|(i, x)| x.shl(t * i)).collect();
                assert_eq!(out.to_ints(), want, "scaling of {h:?} by 2^{t}");
            }
            for i in 0..h.len() {
                assert_eq!(fx.coef_bit_len(i), h[i].bit_len() as u64, "bit length of {}", h[i]);
            }
            assert_eq!(lmq_log2_fx(&fx, false), lmq_log2(h));
            let rev: Vec<Int> = h.iter().rev().cloned().collect();
            assert_eq!(lmq_log2_fx(&fx, true), lmq_log2(&rev));
        }
        // Bit lengths across limb boundaries and at powers of two, both signs.
        let mut v = Vec::new();
        for k in [0usize, 1, 2, 62, 63, 64, 65, 127, 128, 129, 200] {
            for d in [-1i64, 0, 1] {
                let x = Int::one().shl(k) + Int::from(d);
                v.push(x.clone());
                v.push(-x);
            }
        }
        let fx = Fx::from_ints(&v, 3);
        for (i, x) in v.iter().enumerate() {
            assert_eq!(fx.coef_bit_len(i), x.bit_len() as u64, "bit length of {x}");
        }
    }
}
