//! The planner's fast paths against the plain exact computations they replace:
//! * the dense integer composition ([`MPoly::compose_univariate_budgeted`], [`Composer`])
//!   against the general substitution [`MPoly::subst_all_budgeted`];
//! * the nearest approach's pruned candidates ([`extreme`], [`pick_extreme`]) against every
//!   candidate's exact value compared exactly;
//! * the one-variable decision's Descartes skip ([`roots::no_root_between`]) against the full
//!   isolation, with roots placed exactly at the interval's ends, just outside and just inside
//!   (closed and open ends: touching a closed obstacle at an end time is a collision).

mod common;

use common::{cases, Gen};
use qeplan::algebraic::Real;
use qeplan::arith::{Bound, Interval, Rat, Rel};
use qeplan::logic::{Atom, Formula};
use qeplan::motion::verify::{extreme, extreme_points};
use qeplan::poly::{Composer, MPoly, UPoly, Var};
use qeplan::qe::{decide_interval, Quantifier};
use qeplan::{roots, Budget};
use std::cmp::Ordering;

fn unlimited() -> Budget {
    Budget::unlimited()
}

/// A random polynomial in `x`, `y` of total degree at most `deg` (degenerate-biased
/// coefficients from the shared generator).
fn mpoly(g: &mut Gen, deg: u32) -> MPoly {
    let (x, y) = (MPoly::var(Var::new("x")), MPoly::var(Var::new("y")));
    let mut p = MPoly::zero();
    for i in 0..=deg {
        for j in 0..=(deg - i) {
            if g.chance(1, 2) {
                continue;
            }
            let c = MPoly::constant(g.rat());
            p = &p + &(&(&c * &x.pow(i)) * &y.pow(j));
        }
    }
    p
}

#[test]
fn composition_matches_general_substitution() {
    let mut g = Gen::new("composition_matches_general_substitution", 0x5eed_c0de);
    let (vx, vy, t) = (Var::new("x"), Var::new("y"), Var::new("t"));
    for _ in 0..cases(300) {
        let (xt, yt) = (g.upoly(4), g.upoly(4));
        let subs = [(vx, &xt), (vy, &yt)];
        let mut composer = Composer::new(&subs, "test", &unlimited()).unwrap();
        // Several polynomials through one composer (shared powers), each also alone.
        for _ in 0..3 {
            let p = mpoly(&mut g, 3);
            let general = p
                .subst_all_budgeted([(vx, &MPoly::from_upoly(&xt, t)), (vy, &MPoly::from_upoly(&yt, t))], "test", &unlimited())
                .unwrap()
                .to_upoly(t)
                .expect("univariate in t");
            let shared = composer.compose(&p, "test", &unlimited()).unwrap().expect("only x and y occur");
            let alone = p.compose_univariate_budgeted(&subs, "test", &unlimited()).unwrap().expect("only x and y occur");
            assert_eq!(shared, general, "p = {p}, x(t) = {xt}, y(t) = {yt}");
            assert_eq!(alone, general, "p = {p}, x(t) = {xt}, y(t) = {yt}");
        }
    }
    // A variable without a replacement: no composition.
    let z = MPoly::var(Var::new("z"));
    let one = UPoly::one();
    assert_eq!(z.compose_univariate_budgeted(&[(vx, &one)], "test", &unlimited()).unwrap(), None);
    // A zero replacement and a constant polynomial.
    let zero = UPoly::zero();
    let p = &(&MPoly::var(vx) * &MPoly::var(vx)) + &MPoly::constant(Rat::frac(3, 7));
    assert_eq!(p.compose_univariate_budgeted(&[(vx, &zero)], "test", &unlimited()).unwrap(), Some(UPoly::constant(Rat::frac(3, 7))));
}

#[test]
fn composition_is_budgeted() {
    // x^60 with x(t) of degree 30 and large coefficients: the powers are charged before they
    // are built, so a small budget stops it.
    let vx = Var::new("x");
    let xt = UPoly::new((0..=30).map(|i| Rat::parse(&format!("{}{}/7", i + 1, "9".repeat(40))).unwrap()).collect());
    let p = MPoly::var(vx).pow(60);
    let budget = Budget::new(10_000);
    let err = p.compose_univariate_budgeted(&[(vx, &xt)], "substitution", &budget).unwrap_err();
    assert_eq!(err.stage, "substitution");
}

/// The extreme by brute force: every candidate's exact value, compared exactly, the first best.
fn extreme_brute(p: &UPoly, t: &Rat, max: bool) -> (Real, Real) {
    let b = unlimited();
    let mut best: Option<(Real, Real)> = None;
    for at in extreme_points(p, t, &b).unwrap() {
        let v = qeplan::qe::driver::value_at(p, &at, &b).unwrap();
        let better = match &best {
            None => true,
            Some((_, bv)) => v.cmp_budgeted(bv, &b).unwrap() == if max { Ordering::Greater } else { Ordering::Less },
        };
        if better {
            best = Some((at, v));
        }
    }
    best.unwrap()
}

#[test]
fn pruned_extremes_match_brute_force() {
    let mut g = Gen::new("pruned_extremes_match_brute_force", 0xe8_7e_3e);
    for _ in 0..cases(200) {
        let p = g.upoly(6);
        let t = Rat::frac(g.range(1, 9), g.range(1, 4));
        for max in [false, true] {
            let (at, v) = extreme(&p, &t, max, &unlimited()).unwrap();
            let (bat, bv) = extreme_brute(&p, &t, max);
            assert_eq!(v.cmp_budgeted(&bv, &unlimited()).unwrap(), Ordering::Equal, "p = {p} on [0, {t}], max = {max}");
            assert_eq!(at.cmp_budgeted(&bat, &unlimited()).unwrap(), Ordering::Equal, "p = {p} on [0, {t}], max = {max}: the first extreme point");
        }
    }
    // Ties: (t - 1)^2 (t - 3)^2 on [0, 4] has minimum 0 at t = 1 and t = 3 and maximum 9 at
    // t = 0 and t = 4; the first is reported.
    let p = &UPoly::from_i64s(&[3, -4, 1]) * &UPoly::from_i64s(&[3, -4, 1]);
    let (at, v) = extreme(&p, &Rat::from_i64(4), false, &unlimited()).unwrap();
    assert_eq!((at.as_rat().cloned(), v.as_rat().cloned()), (Some(Rat::from_i64(1)), Some(Rat::zero())));
    let (at, v) = extreme(&p, &Rat::from_i64(4), true, &unlimited()).unwrap();
    assert_eq!((at.as_rat().cloned(), v.as_rat().cloned()), (Some(Rat::zero()), Some(Rat::from_i64(9))));
    // Irrational critical points whose values differ by less than the enclosures' first width:
    // p = (t^2 - 2)^2 (t^2 - 3)^2 + eps t on [0, 2]; two near-minima at sqrt 2 and sqrt 3.
    let q = &(&UPoly::from_i64s(&[-2, 0, 1]) * &UPoly::from_i64s(&[-3, 0, 1])).pow(2) + &UPoly::new(vec![Rat::zero(), Rat::frac(1, 1 << 40)]);
    let (at, v) = extreme(&q, &Rat::from_i64(2), false, &unlimited()).unwrap();
    let (bat, bv) = extreme_brute(&q, &Rat::from_i64(2), false);
    assert_eq!((at.cmp_budgeted(&bat, &unlimited()).unwrap(), v.cmp_budgeted(&bv, &unlimited()).unwrap()), (Ordering::Equal, Ordering::Equal));
}

fn interval(lo: Bound<Rat>, hi: Bound<Rat>) -> Interval<Real> {
    let f = |b: Bound<Rat>| match b {
        Bound::Closed(x) => Bound::Closed(Real::from_rat(x)),
        Bound::Open(x) => Bound::Open(Real::from_rat(x)),
        Bound::Unbounded => Bound::Unbounded,
    };
    Interval::new(f(lo), f(hi))
}

/// `forall t in iv: not (p(t) <= 0)` decided, and the same by evaluating at every root of `p`
/// in the interval and one point in each gap (roots by plain isolation, no skip).
fn avoid_closed_brute(p: &UPoly, lo: &Rat, hi: &Rat, lo_closed: bool, hi_closed: bool) -> bool {
    let b = unlimited();
    let mut pts: Vec<Real> = Vec::new();
    if lo_closed {
        pts.push(Real::from_rat(lo.clone()));
    }
    if hi_closed {
        pts.push(Real::from_rat(hi.clone()));
    }
    let mut inside: Vec<Real> = Real::roots_of(p, &b).unwrap().into_iter().map(|(r, _)| r).filter(|r| r.cmp_rat(lo).is_gt() && r.cmp_rat(hi).is_lt()).collect();
    inside.sort_by(|x, y| x.cmp_budgeted(y, &b).unwrap());
    let mut left = Real::from_rat(lo.clone());
    for r in inside.iter().chain(std::iter::once(&Real::from_rat(hi.clone()))) {
        pts.push(Real::from_rat(Real::simplest_between_budgeted(&left, r, &b).unwrap()));
        left = r.clone();
    }
    pts.extend(inside);
    pts.iter().all(|x| x.sign_of(p) == qeplan::arith::Sign::Positive)
}

#[test]
fn descartes_skip_keeps_end_contacts() {
    let mut g = Gen::new("descartes_skip_keeps_end_contacts", 0xde5c_a47e);
    let t = Var::new("t");
    for _ in 0..cases(300) {
        let (a, b) = (Rat::frac(g.range(-6, 6), g.range(1, 5)), Rat::frac(g.range(-6, 6), g.range(1, 5)));
        let (lo, hi) = if a < b { (a, b) } else if b < a { (b, a) } else { continue };
        // Roots exactly at the ends, just outside or just inside, or none nearby.
        let mut p = g.upoly(3);
        if p.is_zero() {
            p = UPoly::one();
        }
        let eps = Rat::frac(1, 1 << g.range(1, 40));
        for r in [&lo, &hi] {
            match g.below(4) {
                0 => p = &p * &UPoly::new(vec![-r.clone(), Rat::one()]),
                1 => p = &p * &UPoly::new(vec![-(r - &eps), Rat::one()]),
                2 => p = &p * &UPoly::new(vec![-(r + &eps), Rat::one()]),
                _ => {}
            }
        }
        if g.chance(1, 3) {
            p = &p * &p;
        }
        let (lc, hc) = (g.chance(1, 2), g.chance(1, 2));
        let iv = interval(
            if lc { Bound::Closed(lo.clone()) } else { Bound::Open(lo.clone()) },
            if hc { Bound::Closed(hi.clone()) } else { Bound::Open(hi.clone()) },
        );
        let phi = Formula::Not(Box::new(Formula::Atom(Atom { poly: MPoly::from_upoly(&p, t), rel: Rel::Le })));
        let d = decide_interval(Quantifier::Forall, t, &phi, &iv, &unlimited()).unwrap();
        assert_eq!(d.holds, avoid_closed_brute(&p, &lo, &hi, lc, hc), "p = {p} on {}{lo}, {hi}{}", if lc { "[" } else { "(" }, if hc { "]" } else { ")" });
        // The skip itself never claims "no root" where isolation finds one strictly inside.
        if roots::no_root_between(&p, &lo, &hi, &unlimited()).unwrap() {
            let inside = Real::roots_of(&p, &unlimited()).unwrap().into_iter().filter(|(r, _)| r.cmp_rat(&lo).is_gt() && r.cmp_rat(&hi).is_lt()).count();
            assert_eq!(inside, 0, "p = {p} on ({lo}, {hi})");
        }
    }
}

#[test]
fn bernstein_enclosures_contain_the_exact_range() {
    use qeplan::roots::bernstein::{range_enclosure, sign_on};
    let mut g = Gen::new("bernstein_enclosures_contain_the_exact_range", 0xbe25_7e1);
    let b = unlimited();
    for _ in 0..cases(400) {
        let p = g.upoly(9);
        let (x, y) = (g.rat(), g.rat());
        let (lo, hi) = if x <= y { (x, y) } else { (y, x) };
        let Some(r) = range_enclosure(&p, &lo, &hi) else { continue };
        let (rlo, rhi) = (qeplan::arith::rat_of(r.lo), qeplan::arith::rat_of(r.hi));
        // Every exact value at the ends, at 16 points between and at the critical points.
        let mut pts: Vec<Rat> = (0..=16).map(|k| &lo + &((&hi - &lo) * Rat::frac(k, 16))).collect();
        if lo < hi && !p.derivative().is_zero() {
            for (c, _) in Real::roots_of(&p.derivative(), &b).unwrap() {
                if c.cmp_rat(&lo).is_gt() && c.cmp_rat(&hi).is_lt() {
                    let (a, _) = c.enclosure();
                    if a > lo && a < hi {
                        pts.push(a);
                    }
                }
            }
        }
        for t in &pts {
            let v = p.eval(t);
            assert!(rlo <= v && v <= rhi, "p = {p} on [{lo}, {hi}]: p({t}) = {v} outside [{}, {}]", r.lo, r.hi);
        }
        // A certified sign means no root on the closed interval.
        if let Some(s) = sign_on(&p, &lo, &hi) {
            assert!(!p.is_zero());
            let touching = Real::roots_of(&p, &b).unwrap().into_iter().any(|(z, _)| !z.cmp_rat(&lo).is_lt() && !z.cmp_rat(&hi).is_gt());
            assert!(!touching, "p = {p} has a root on [{lo}, {hi}] but sign_on says {s:?}");
        }
    }
}
