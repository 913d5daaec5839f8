//! The one-variable decision: exact tables first (tangency, open/closed ends, algebraic ends),
//! then properties against independent checks (exact evaluation at the returned points, duality,
//! random rational probes).

mod common;

use common::{cases, Gen};
use qeplan::algebraic::Real;
use qeplan::arith::{Bound, Interval, Rat, Rel};
use qeplan::logic::{parse_formula, Atom, Formula};
use qeplan::poly::{MPoly, UPoly, Var};
use qeplan::qe::{decide_closed, decide_interval, Quantifier};
use qeplan::{Budget, Error};

fn f(s: &str) -> Formula {
    parse_formula(s, &Budget::unlimited()).unwrap_or_else(|e| panic!("{s}: {e}"))
}

fn closed(s: &str) -> bool {
    decide_closed(&f(s), &Budget::unlimited()).unwrap_or_else(|e| panic!("{s}: {e}")).truth
}

/// Exact comparison and membership (Real has no `Ord`: comparisons take a budget).
fn real_cmp(a: &Real, b: &Real) -> std::cmp::Ordering {
    a.cmp_budgeted(b, &Budget::unlimited()).expect("unlimited")
}
fn contains(iv: &Interval<Real>, x: &Real) -> bool {
    Real::interval_contains(iv, x, &Budget::unlimited()).expect("unlimited")
}

fn r(n: i64, d: i64) -> Real {
    Real::from_rat(Rat::frac(n, d))
}

/// Exact truth of a quantifier-free formula in `t` at a real point.
fn holds_at(phi: &Formula, t: Var, x: &Real) -> bool {
    fn go(phi: &Formula, t: Var, x: &Real) -> bool {
        match phi {
            Formula::True => true,
            Formula::False => false,
            Formula::Atom(Atom { poly, rel }) => {
                let u = poly.to_upoly(t).expect("univariate");
                rel.holds(x.sign_of(&u))
            }
            Formula::Not(g) => !go(g, t, x),
            Formula::And(gs) => gs.iter().all(|g| go(g, t, x)),
            Formula::Or(gs) => gs.iter().any(|g| go(g, t, x)),
            Formula::Implies(a, b) => !go(a, t, x) || go(b, t, x),
            Formula::Equiv(a, b) => go(a, t, x) == go(b, t, x),
            _ => panic!("quantifier"),
        }
    }
    go(phi, t, x)
}

#[test]
fn the_issue_examples() {
    assert!(closed("all t: 0 <= t <= 1 ==> t^2 - t + 1/4 >= 0"));
    let d = decide_closed(&f("all t: 0 <= t <= 1 ==> t^2 - t + 1/4 > 0"), &Budget::unlimited()).unwrap();
    assert!(!d.truth);
    let (v, q, p) = d.witness.expect("counterexample");
    assert_eq!(v.name(), "t");
    assert_eq!(q, Quantifier::Forall);
    assert_eq!(p.as_rat(), Some(&Rat::frac(1, 2)), "the double root t = 1/2 is the only failure");
}

#[test]
fn tangency_closed_versus_open() {
    // The segment y = 0, x = t in [0, 2] touches the unit disk centred at (1, 1) at t = 1.
    // Closed disk: touching is a collision. Open disk: touching is not.
    assert!(!closed("all t: 0 <= t <= 2 ==> not ((t-1)^2 + (0-1)^2 <= 1)"));
    assert!(closed("all t: 0 <= t <= 2 ==> not ((t-1)^2 + (0-1)^2 < 1)"));
}

#[test]
fn algebraic_witnesses_are_exact() {
    let d = decide_closed(&f("ex x: x^2 = 2 and x > 0"), &Budget::unlimited()).unwrap();
    assert!(d.truth);
    let (_, q, p) = d.witness.unwrap();
    assert_eq!(q, Quantifier::Exists);
    assert!(p.as_rat().is_none());
    assert_eq!(p.sign_of(&UPoly::from_i64s(&[-2, 0, 1])), qeplan::arith::Sign::Zero);
    assert!(p.to_decimal(10).starts_with("1.414213562"));
    assert!(!closed("ex x: x^2 = 2 and x^3 = 3"));
    assert!(closed("ex x: x^3 - 2 = 0"));
    assert!(!closed("ex x: x^2 + 1 = 0"));
    assert!(!closed("ex x: x^2 + 1 <= 0"));
}

#[test]
fn vacuous_and_constant_formulas() {
    assert!(closed("true"));
    assert!(!closed("false"));
    assert!(closed("1 < 2"));
    assert!(!closed("1/3 > 0.5"));
    assert!(closed("all t: true"));
    assert!(!closed("ex t: false"));
    assert!(closed("all t: t^2 >= 0"));
    assert!(!closed("all t: t^2 > 0"));
    assert!(closed("ex t: t > 0 and all t: t^2 >= 0"));
    assert!(closed("all t: (t > 1 ==> t^2 > 1) and (t^2 < 1 <==> -1 < t < 1)"));
    assert!(closed("ex t: t = 0.75 and 4*t = 3"));
}

#[test]
fn intervals_with_every_kind_of_end() {
    let t = Var::new("t");
    let b = Budget::unlimited();
    // phi: t^2 < 2
    let phi = f("t^2 < 2");
    let sqrt2 = Real::roots_of(&UPoly::from_i64s(&[-2, 0, 1]), &b).unwrap()[1].0.clone();
    let open = Interval::new(Bound::Open(sqrt2.neg()), Bound::Open(sqrt2.clone()));
    assert!(decide_interval(Quantifier::Forall, t, &phi, &open, &b).unwrap().holds);
    let closed_iv = Interval::closed(sqrt2.neg(), sqrt2.clone());
    let d = decide_interval(Quantifier::Forall, t, &phi, &closed_iv, &b).unwrap();
    assert!(!d.holds);
    assert!(real_cmp(&d.point.unwrap(), &sqrt2.neg()).is_eq(), "the earliest failure is the left end");
    let half = Interval::new(Bound::Open(sqrt2.neg()), Bound::Closed(sqrt2.clone()));
    let d = decide_interval(Quantifier::Forall, t, &phi, &half, &b).unwrap();
    assert!(real_cmp(&d.point.unwrap(), &sqrt2).is_eq());
    let whole = Interval::whole();
    assert!(decide_interval(Quantifier::Exists, t, &phi, &whole, &b).unwrap().holds);
    assert!(!decide_interval(Quantifier::Forall, t, &phi, &whole, &b).unwrap().holds);
    let left = Interval::new(Bound::Unbounded, Bound::Closed(r(-3, 2)));
    assert!(!decide_interval(Quantifier::Exists, t, &phi, &left, &b).unwrap().holds);
    // Empty and degenerate intervals.
    let empty = Interval::new(Bound::Open(r(1, 1)), Bound::Open(r(1, 1)));
    assert!(decide_interval(Quantifier::Forall, t, &f("t > 5"), &empty, &b).unwrap().holds);
    assert!(!decide_interval(Quantifier::Exists, t, &f("t < 5"), &empty, &b).unwrap().holds);
    let point = Interval::closed(r(1, 1), r(1, 1));
    assert!(decide_interval(Quantifier::Forall, t, &f("t = 1"), &point, &b).unwrap().holds);
}

#[test]
fn earliest_counterexample_comes_first() {
    let t = Var::new("t");
    let b = Budget::unlimited();
    // fails on (1, 2) and at 3
    let phi = f("(t - 1)*(t - 2) >= 0 and t <> 3");
    let d = decide_interval(Quantifier::Forall, t, &phi, &Interval::closed(r(0, 1), r(4, 1)), &b).unwrap();
    let p = d.point.unwrap();
    assert!(real_cmp(&p, &r(1, 1)).is_gt() && real_cmp(&p, &r(2, 1)).is_lt(), "got {p}");
    assert!(real_cmp(&d.cell.unwrap().infimum().unwrap(), &r(1, 1)).is_eq());
}

#[test]
fn errors_name_the_reason() {
    let b = Budget::unlimited();
    match decide_closed(&f("ex x: x > y"), &b) {
        Err(Error::Unsupported { what, .. }) => assert!(what.contains("free variable y"), "{what}"),
        other => panic!("{other:?}"),
    }
    match decide_closed(&f("ex x, y: x > y"), &b) {
        Err(Error::Unsupported { what, .. }) => assert!(what.contains("2 variables"), "{what}"),
        other => panic!("{other:?}"),
    }
    match decide_closed(&f("ex x: x^7 - 3*x + 1 = 0"), &Budget::new(5)) {
        Err(Error::Budget(e)) => assert!(!e.stage.is_empty()),
        other => panic!("{other:?}"),
    }
}

fn random_formula(g: &mut Gen, t: Var, depth: u32) -> Formula {
    if depth == 0 || g.chance(2, 5) {
        let u = g.upoly(4);
        let poly = MPoly::from_upoly(&u, t);
        return Formula::Atom(Atom { poly, rel: *g.pick(&Rel::ALL) });
    }
    match g.below(4) {
        0 => Formula::Not(Box::new(random_formula(g, t, depth - 1))),
        1 => Formula::And(vec![random_formula(g, t, depth - 1), random_formula(g, t, depth - 1)]),
        2 => Formula::Or(vec![random_formula(g, t, depth - 1), random_formula(g, t, depth - 1)]),
        _ => Formula::Implies(Box::new(random_formula(g, t, depth - 1)), Box::new(random_formula(g, t, depth - 1))),
    }
}

fn random_bound(g: &mut Gen) -> Bound<Real> {
    match g.below(3) {
        0 => Bound::Unbounded,
        1 => Bound::Closed(Real::from_rat(g.rat())),
        _ => Bound::Open(Real::from_rat(g.rat())),
    }
}

#[test]
fn property_decisions_agree_with_exact_checks() {
    let mut g = Gen::new("property_decisions_agree_with_exact_checks", 0x5EED_0001);
    let t = Var::new("t");
    let b = Budget::unlimited();
    for case in 0..cases(300) {
        let phi = random_formula(&mut g, t, 2);
        let (lo, hi) = (random_bound(&mut g), random_bound(&mut g));
        let iv = Interval::new(lo, hi);
        let ex = decide_interval(Quantifier::Exists, t, &phi, &iv, &b).unwrap();
        let all_not = decide_interval(Quantifier::Forall, t, &Formula::Not(Box::new(phi.clone())), &iv, &b).unwrap();
        assert_eq!(ex.holds, !all_not.holds, "case {case}: duality for {phi} on {iv}");
        if let Some(p) = &ex.point {
            assert!(contains(&iv, p), "case {case}: witness {p} outside {iv}");
            assert!(holds_at(&phi, t, p), "case {case}: witness {p} does not satisfy {phi}");
        }
        if let Some(p) = &all_not.point {
            assert!(contains(&iv, p));
            assert!(holds_at(&phi, t, p), "case {case}: counterexample to not phi must satisfy phi");
        }
        // Random rational probes: if no witness exists, no probe may satisfy phi.
        if !ex.holds {
            for _ in 0..10 {
                let x = Real::from_rat(g.rat());
                if contains(&iv, &x) {
                    assert!(!holds_at(&phi, t, &x), "case {case}: {phi} holds at {x} in {iv} but exists said false");
                }
            }
        }
    }
}

/// Regression: a root near 2e-38 next to 0 made the simplest rational between them slow
/// (symptom: the property test hung at case 31; cause: refinement toward the simplest rational
/// crept by tiny steps; fixed in the algebraic layer's Stern-Brocot search).
#[test]
fn regression_tiny_root_next_to_zero() {
    assert!(closed(
        "ex t: t >= 0 and 2*t^3 + 47748528713648398417262993135171750978*t^2 + 47748528713648398417262993135171750975*t - 1 = 0"
    ));
    assert!(!closed(
        "all t: t >= 0 ==> 2*t^3 + 47748528713648398417262993135171750978*t^2 + 47748528713648398417262993135171750975*t - 1 < 0"
    ));
}
