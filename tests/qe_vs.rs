//! Virtual substitution (`qeplan::qe::vs`): classic eliminations checked against their textbook
//! answers, then random degenerate-biased formulas checked against the exact one-variable
//! decision at random parameter points, with every reported witness checked exactly.

mod common;

use common::{cases, Gen};
use qeplan::algebraic::Real;
use qeplan::arith::{Bound, Interval, Rat, Rel};
use qeplan::logic::{parse_formula, Atom, Formula};
use qeplan::poly::{parse::parse_poly, MPoly, Var};
use qeplan::qe::vs::{eliminate_exists, eliminate_exists_reduced, root_of_value, substitute, VsContext};
use qeplan::qe::{decide_closed, decide_interval, Quantifier, RootTerm, TestValue};
use qeplan::{Budget, Error};
use std::collections::HashMap;

fn f(s: &str) -> Formula {
    parse_formula(s, &Budget::unlimited()).unwrap_or_else(|e| panic!("{s}: {e}"))
}

fn p(s: &str) -> MPoly {
    parse_poly(s, &Budget::unlimited()).unwrap_or_else(|e| panic!("{s}: {e}"))
}

fn v(s: &str) -> Var {
    Var::new(s)
}

fn plain() -> VsContext {
    VsContext { generic: false, params: Vec::new(), assumptions: Vec::new() }
}

fn elim(x: &str, phi: &Formula) -> Vec<(Formula, TestValue)> {
    eliminate_exists(v(x), phi, &mut plain(), &Budget::unlimited()).unwrap_or_else(|e| panic!("ex {x}: {phi}: {e}"))
}

fn disjunction(ds: &[(Formula, TestValue)]) -> Formula {
    Formula::or(ds.iter().map(|(g, _)| g.clone()).collect())
}

/// The point as an assignment.
fn at(point: &HashMap<Var, Rat>) -> impl Fn(Var) -> Option<Rat> + '_ {
    move |v| point.get(&v).cloned()
}

/// `phi` with the parameters replaced by the point's values.
fn instantiate(phi: &Formula, point: &HashMap<Var, Rat>) -> Formula {
    phi.map_atoms(&mut |a| {
        let mut q = a.poly.clone();
        for (v, r) in point {
            q = q.subst_rat(*v, r);
        }
        Formula::atom(q, a.rel)
    })
}

/// The independent oracle: `ex x: phi` at the point, by the one-variable decision.
fn oracle(x: Var, phi: &Formula, point: &HashMap<Var, Rat>) -> bool {
    let inst = instantiate(phi, point);
    decide_closed(&Formula::exists(vec![x], inst.clone()), &Budget::unlimited())
        .unwrap_or_else(|e| panic!("oracle on ex {x}: {inst}: {e}"))
        .truth
}

/// Exact truth of a quantifier-free formula in `x` alone at a real point.
fn holds_at(phi: &Formula, x: Var, r: &Real) -> bool {
    match phi {
        Formula::True => true,
        Formula::False => false,
        Formula::Atom(Atom { poly, rel }) => rel.holds(r.sign_of(&poly.to_upoly(x).expect("univariate"))),
        Formula::Not(g) => !holds_at(g, x, r),
        Formula::And(gs) => gs.iter().all(|g| holds_at(g, x, r)),
        Formula::Or(gs) => gs.iter().any(|g| holds_at(g, x, r)),
        Formula::Implies(a, b) => !holds_at(a, x, r) || holds_at(b, x, r),
        Formula::Equiv(a, b) => holds_at(a, x, r) == holds_at(b, x, r),
        _ => panic!("quantifier"),
    }
}

/// Whether `phi(x)` (no other variable) holds throughout `(lo, hi)` (`None`: infinite end).
fn holds_on(phi: &Formula, x: Var, lo: Option<Real>, hi: Option<Real>) -> bool {
    let b = |e: Option<Real>| e.map_or(Bound::Unbounded, Bound::Open);
    let iv = Interval::new(b(lo), b(hi));
    decide_interval(Quantifier::Forall, x, phi, &iv, &Budget::unlimited()).expect("decide").holds
}

/// Exact comparison (Real has no `Ord`: comparisons take a budget).
fn real_cmp(a: &Real, b: &Real) -> std::cmp::Ordering {
    a.cmp_budgeted(b, &Budget::unlimited()).expect("unlimited")
}

/// The real roots of the atoms of the one-variable formula `phi(x)`, sorted.
fn atom_roots(phi: &Formula, x: Var) -> Vec<Real> {
    let mut out = Vec::new();
    for a in phi.atoms() {
        let u = a.poly.to_upoly(x).expect("univariate");
        if u.degree().unwrap_or(0) > 0 {
            out.extend(Real::roots_of(&u, &Budget::unlimited()).unwrap().into_iter().map(|(r, _)| r));
        }
    }
    out.sort_by(real_cmp);
    out
}

/// Check that the test value `t` is a witness for `ex x: phi` at the point: the term itself
/// satisfies `phi`, or `phi` holds on the interval next to it (infinitesimals), checked exactly.
fn check_witness(x: Var, phi: &Formula, t: &TestValue, point: &HashMap<Var, Rat>, what: &str) {
    let inst = instantiate(phi, point);
    let value = |r: &RootTerm| {
        r.eval(&at(point), &Budget::unlimited())
            .unwrap()
            .unwrap_or_else(|| panic!("{what}: test value {t} undefined where its disjunct holds"))
    };
    let roots = atom_roots(&inst, x);
    let ok = match t {
        TestValue::Term(r) => holds_at(&inst, x, &value(r)),
        TestValue::PlusEpsilon(r) => {
            let e = value(r);
            let next = roots.iter().find(|s| real_cmp(s, &e).is_gt()).cloned();
            holds_on(&inst, x, Some(e), next)
        }
        TestValue::MinusEpsilon(r) => {
            let e = value(r);
            let prev = roots.iter().rev().find(|s| real_cmp(s, &e).is_lt()).cloned();
            holds_on(&inst, x, prev, Some(e))
        }
        TestValue::MinusInfinity => holds_on(&inst, x, None, roots.first().cloned()),
        TestValue::PlusInfinity => holds_on(&inst, x, roots.last().cloned(), None),
    };
    assert!(ok, "{what}: test value {t} is no witness at {point:?}");
}

/// Compare the elimination with the oracle at the point and check the witnesses there.
fn check_point(x: Var, phi: &Formula, ds: &[(Formula, TestValue)], point: &HashMap<Var, Rat>, witnesses: bool) {
    let what = format!("ex {x}: {phi}");
    let expected = oracle(x, phi, point);
    let mut got = false;
    for (g, t) in ds {
        assert!(!g.all_vars().contains(&x), "{what}: {x} left in {g}");
        if g.eval(&at(point)).unwrap_or_else(|| panic!("{what}: {g} not evaluable at {point:?}")) {
            got = true;
            if witnesses {
                check_witness(x, phi, t, point, &what);
            }
        }
    }
    assert_eq!(got, expected, "{what} at {point:?}: elimination {} gives {got}", disjunction(ds));
}

fn point(vals: &[(&str, Rat)]) -> HashMap<Var, Rat> {
    vals.iter().map(|(n, r)| (v(n), r.clone())).collect()
}

/// All points of the grid `vals^names`.
fn grid(names: &[&str], vals: &[Rat]) -> Vec<HashMap<Var, Rat>> {
    let mut out = vec![HashMap::new()];
    for n in names {
        out = out
            .into_iter()
            .flat_map(|pt| {
                vals.iter().map(move |r| {
                    let mut q = pt.clone();
                    q.insert(v(n), r.clone());
                    q
                })
            })
            .collect();
    }
    out
}

fn small_vals() -> Vec<Rat> {
    [(-2, 1), (-1, 1), (-1, 2), (0, 1), (1, 3), (1, 1), (2, 1), (3, 1)].iter().map(|&(n, d)| Rat::frac(n, d)).collect()
}

// ---------------------------------------------------------------------------------------------
// Classic cases

#[test]
fn the_general_quadratic_equation() {
    let phi = f("a*x^2 + b*x + c = 0");
    let ds = elim("x", &phi);
    let textbook = f("(a <> 0 and b^2 - 4*a*c >= 0) or (a = 0 and b <> 0) or (a = 0 and b = 0 and c = 0)");
    for pt in grid(&["a", "b", "c"], &small_vals()) {
        let want = textbook.eval(&at(&pt)).unwrap();
        assert_eq!(disjunction(&ds).eval(&at(&pt)).unwrap(), want, "at {pt:?}: {}", disjunction(&ds));
        check_point(v("x"), &phi, &ds, &pt, true);
    }
    // The two quadratic roots and the linear one are the test values, printed as in textbooks.
    let shown: Vec<String> = ds.iter().map(|(_, t)| t.to_string()).collect();
    assert!(shown.contains(&"(-b + sqrt(-4*a*c + b^2))/(2*a)".to_string()), "{shown:?}");
    assert!(shown.contains(&"(-b - sqrt(-4*a*c + b^2))/(2*a)".to_string()), "{shown:?}");
    assert!(shown.contains(&"-c/b".to_string()), "{shown:?}");
}

#[test]
fn a_linear_equation_and_a_strict_inequality() {
    let phi = f("a*x + b = 0 and c*x + d > 0");
    let ds = elim("x", &phi);
    let textbook = f("(a <> 0 and a*(a*d - b*c) > 0) or (a = 0 and b = 0 and (c <> 0 or d > 0))");
    let vals: Vec<Rat> = [-2, -1, 0, 1, 2].iter().map(|&n| Rat::from_i64(n)).collect();
    for pt in grid(&["a", "b", "c", "d"], &vals) {
        assert_eq!(disjunction(&ds).eval(&at(&pt)).unwrap(), textbook.eval(&at(&pt)).unwrap(), "at {pt:?}");
        check_point(v("x"), &phi, &ds, &pt, true);
    }
}

#[test]
fn only_strict_and_only_weak_inequalities() {
    for (phi, textbook) in [
        ("x^2 + a*x + b < 0", "a^2 - 4*b > 0"),
        ("x^2 + a*x + b <= 0", "a^2 - 4*b >= 0"),
        ("a*x^2 + x + b > 0 and x < 0", "a > 0 or b > 0"),
        ("x > a and x < b", "a < b"),
        ("x >= a and x <= b", "a <= b"),
        ("x <> a and x <> b", "true"),
        ("a*x <> 1", "true"),
        ("a*x > 0", "a <> 0"),
        ("a*x^2 + a*x + 1 = 0", "a < 0 or a >= 4"),
    ] {
        let (phi, textbook) = (f(phi), f(textbook));
        let ds = elim("x", &phi);
        for pt in grid(&["a", "b"], &small_vals()) {
            assert_eq!(disjunction(&ds).eval(&at(&pt)).unwrap(), textbook.eval(&at(&pt)).unwrap(), "{phi} at {pt:?}");
            check_point(v("x"), &phi, &ds, &pt, true);
        }
    }
}

#[test]
fn closed_formulas_fold_to_constants() {
    assert_eq!(disjunction(&elim("x", &f("x^2 >= 0"))), Formula::True);
    assert!(elim("x", &f("x^2 < 0")).is_empty(), "ex x: x^2 < 0 is false");
    assert!(elim("x", &f("x^2 + 1 = 0")).is_empty());
    assert!(elim("x", &f("x > 1 and x < 1")).is_empty());
    assert_eq!(disjunction(&elim("x", &f("x > 1 and x < 2"))), Formula::True);
    assert_eq!(disjunction(&elim("x", &f("x^2 - 2 = 0 and x > 0"))), Formula::True);
    assert!(elim("x", &f("false")).is_empty());
    // A constant-coefficient root is rational when the discriminant is a square.
    let ds = elim("x", &f("x^2 - 3*x + 2 = 0"));
    let shown: Vec<String> = ds.iter().map(|(_, t)| t.to_string()).collect();
    assert!(shown.contains(&"2".to_string()) || shown.contains(&"1".to_string()), "{shown:?}");
    for (_, t) in &ds {
        check_witness(v("x"), &f("x^2 - 3*x + 2 = 0"), t, &HashMap::new(), "x^2 - 3x + 2 = 0");
    }
}

#[test]
fn a_formula_without_the_variable_is_kept() {
    let phi = f("a > 0 or b = 1");
    let ds = elim("x", &phi);
    assert_eq!(disjunction(&ds), phi);
}

#[test]
fn every_boolean_connective_is_accepted() {
    let phi = f("not (x < a) and (x > 0 ==> x^2 < b) and (x = 1 <==> a = 1)");
    let ds = elim("x", &phi);
    for pt in grid(&["a", "b"], &small_vals()) {
        check_point(v("x"), &phi, &ds, &pt, true);
    }
}

#[test]
fn degree_reduction() {
    // ex x: x^4 - a = 0  <=>  a >= 0; its witness a^(1/4) is not a quadratic root term.
    let phi = f("x^4 - a = 0");
    let red = eliminate_exists_reduced(v("x"), &phi, &mut plain(), &Budget::unlimited()).unwrap();
    assert_eq!(red.power, 4);
    for pt in grid(&["a"], &small_vals()) {
        let want = pt[&v("a")] >= Rat::zero();
        assert_eq!(disjunction(&red.disjuncts).eval(&at(&pt)).unwrap(), want, "at {pt:?}");
        check_point(v("x"), &phi, &red.disjuncts, &pt, false);
    }
    match eliminate_exists(v("x"), &phi, &mut plain(), &Budget::unlimited()) {
        Err(Error::Unsupported { what, .. }) => assert!(what.contains("4th root of `a`"), "{what}"),
        other => panic!("expected the witness refusal, got {other:?}"),
    }
    // Which values of x^g give root terms for x.
    let b = Budget::unlimited();
    let term = |n: &str, d: &str| TestValue::Term(RootTerm::rational(p(n), p(d)));
    assert_eq!(root_of_value(&term("a", "1"), 1, &b).unwrap(), Some(term("a", "1")));
    assert_eq!(root_of_value(&term("0", "1"), 4, &b).unwrap(), Some(term("0", "1")));
    assert_eq!(root_of_value(&term("a", "1"), 3, &b).unwrap(), None);
    assert_eq!(root_of_value(&TestValue::MinusInfinity, 3, &b).unwrap(), Some(TestValue::MinusInfinity));
    assert_eq!(root_of_value(&TestValue::MinusInfinity, 2, &b).unwrap(), None);
    let eps = TestValue::PlusEpsilon(RootTerm::rational(p("a"), p("b")));
    assert_eq!(root_of_value(&eps, 2, &b).unwrap().unwrap().to_string(), "sqrt(a*b^3)/(b^2) + epsilon");
    // Rational values of x^2 give square-root witnesses for x; odd g keeps infinities.
    for (s, textbook) in [
        ("x^2 - a = 0", "a >= 0"),
        ("x^2 < a", "a > 0"),
        ("x^2 > a", "true"),
        ("x^4 - a*x^2 = 0", "true"),
        ("x^4 + a*x^2 + b < 0 and x^2 > 1", "(1 + a + b < 0) or (a < -2 and a^2 - 4*b > 0)"),
        ("x^3 < a", "true"),
        // x^2 > -1/(a - 2): the witness sqrt(-(a - 2)^3)/(a - 2)^2 + epsilon is positive for a < 2.
        ("(a - 2)*x^2 + 1 < 0", "a < 2"),
    ] {
        let phi = f(s);
        let red = eliminate_exists_reduced(v("x"), &phi, &mut plain(), &Budget::unlimited()).unwrap();
        assert!(red.power > 1, "{s}");
        let conv = eliminate_exists(v("x"), &phi, &mut plain(), &Budget::unlimited());
        for pt in grid(&["a", "b"], &small_vals()) {
            let want = f(textbook).eval(&at(&pt)).unwrap();
            assert_eq!(disjunction(&red.disjuncts).eval(&at(&pt)).unwrap(), want, "{s} at {pt:?}");
            check_point(v("x"), &phi, &red.disjuncts, &pt, false);
            if let Ok(ds) = &conv {
                check_point(v("x"), &phi, ds, &pt, true);
            }
        }
        if ["x^2 - a = 0", "x^2 < a", "x^2 > a", "x^3 < a", "(a - 2)*x^2 + 1 < 0"].contains(&s) {
            assert!(conv.is_ok(), "{s}: {conv:?}");
        }
    }
}

#[test]
fn generic_mode_assumes_instead_of_splitting() {
    let (a, b, c) = (v("a"), v("b"), v("c"));
    let phi = f("a*x^2 + b*x + c = 0");
    let mut ctx = VsContext { generic: true, params: vec![a, b, c], assumptions: Vec::new() };
    let ds = eliminate_exists(v("x"), &phi, &mut ctx, &Budget::unlimited()).unwrap();
    assert_eq!(ctx.assumptions, vec![Formula::atom(p("a"), Rel::Ne)]);
    // No linear root -c/b: the branch a = 0 is assumed away.
    assert!(ds.iter().all(|(_, t)| !matches!(t, TestValue::Term(r) if r.b.is_zero())), "{ds:?}");
    for pt in grid(&["a", "b", "c"], &small_vals()) {
        if pt[&a].is_zero() {
            continue;
        }
        let want = f("b^2 - 4*a*c >= 0").eval(&at(&pt)).unwrap();
        assert_eq!(disjunction(&ds).eval(&at(&pt)).unwrap(), want, "at {pt:?}");
        check_point(v("x"), &phi, &ds, &pt, true);
    }
    // A coefficient that mentions a non-parameter is split on as usual; assumptions are not repeated.
    let phi = f("a*x + y = 0 and y*x^2 - 1 < 0");
    let ds = eliminate_exists(v("x"), &phi, &mut ctx, &Budget::unlimited()).unwrap();
    assert_eq!(ctx.assumptions, vec![Formula::atom(p("a"), Rel::Ne)]);
    for pt in grid(&["a", "y"], &small_vals()) {
        if !pt[&a].is_zero() {
            check_point(v("x"), &phi, &ds, &pt, true);
        }
    }
}

#[test]
fn degree_three_needs_cad() {
    match eliminate_exists(v("x"), &f("x^3 + a*x + 1 = 0 and x > 0"), &mut plain(), &Budget::unlimited()) {
        Err(Error::Unsupported { what, .. }) => {
            assert!(what.contains("needs CAD") && what.contains("degree 3"), "{what}")
        }
        other => panic!("expected Unsupported, got {other:?}"),
    }
    // The user's atom is named, also when degree reduction applies.
    match eliminate_exists(v("x"), &f("x^6 + a*x^2 + 1 = 0"), &mut plain(), &Budget::unlimited()) {
        Err(Error::Unsupported { what, .. }) => {
            assert!(what.contains("x^6") && what.contains("degree 6") && what.contains("3 after"), "{what}")
        }
        other => panic!("expected Unsupported, got {other:?}"),
    }
    // Quantifiers inside are refused too.
    assert!(matches!(
        eliminate_exists(v("x"), &f("x > 0 and ex y: y > x"), &mut plain(), &Budget::unlimited()),
        Err(Error::Unsupported { .. })
    ));
}

#[test]
fn a_tiny_budget_runs_out_cleanly() {
    let phi = f("a*x^2 + b*x + c = 0 and d*x^2 + e*x + g < 0 and x > h");
    let enough = Budget::default();
    assert!(eliminate_exists(v("x"), &phi, &mut plain(), &enough).is_ok());
    let spent = enough.spent();
    assert!(spent > 100, "the elimination spends its work ({spent} steps)");
    // The run is deterministic, so one step less runs out (at the last spend).
    for steps in [0, 1, 10, 100, spent / 2, spent - 1] {
        match eliminate_exists(v("x"), &phi, &mut plain(), &Budget::new(steps)) {
            Err(Error::Budget(_)) => {}
            other => panic!("budget {steps}: expected Err(Budget), got {other:?}"),
        }
    }
}

#[test]
fn wide_formulas_with_repeats_stay_cheap() {
    // 20000 copies of two atoms: repeats are merged in linear time, before any substitution.
    let atoms: Vec<Formula> = (0..20000).map(|i| if i % 2 == 0 { f("x > a") } else { f("x < b") }).collect();
    let phi = Formula::And(atoms);
    let ds = eliminate_exists(v("x"), &phi, &mut plain(), &Budget::new(1_000_000)).unwrap();
    for pt in grid(&["a", "b"], &small_vals()) {
        assert_eq!(disjunction(&ds).eval(&at(&pt)), f("a < b").eval(&at(&pt)), "at {pt:?}");
    }
}

#[test]
fn substitute_test_values_directly() {
    let b = Budget::unlimited();
    let x = v("x");
    // (x^2 - 2 = 0)[x // sqrt(8)/2] is true; (x < 1)[x // sqrt(8)/2] is false.
    let s2 = TestValue::Term(RootTerm { a: MPoly::zero(), b: MPoly::one(), c: p("8"), d: p("2") });
    assert_eq!(substitute(&f("x^2 - 2 = 0"), x, &s2, &b).unwrap(), Formula::True);
    assert_eq!(substitute(&f("x < 1"), x, &s2, &b).unwrap(), Formula::False);
    // Infinitesimals: x > 0 at 0 + epsilon, not at 0 - epsilon; x^2 <= 0 at neither.
    let zero = RootTerm::rational(MPoly::zero(), MPoly::one());
    assert_eq!(substitute(&f("x > 0"), x, &TestValue::PlusEpsilon(zero.clone()), &b).unwrap(), Formula::True);
    assert_eq!(substitute(&f("x > 0"), x, &TestValue::MinusEpsilon(zero.clone()), &b).unwrap(), Formula::False);
    assert_eq!(substitute(&f("x^2 <= 0"), x, &TestValue::MinusEpsilon(zero.clone()), &b).unwrap(), Formula::False);
    assert_eq!(substitute(&f("x^3 < 0"), x, &TestValue::MinusEpsilon(zero), &b).unwrap(), Formula::True);
    // Infinities: the leading coefficient decides, with parity at -infinity.
    assert_eq!(substitute(&f("x^3 - 5*x^2 < 0"), x, &TestValue::MinusInfinity, &b).unwrap(), Formula::True);
    assert_eq!(substitute(&f("x^3 - 5*x^2 < 0"), x, &TestValue::PlusInfinity, &b).unwrap(), Formula::False);
    let at_inf = substitute(&f("a*x^2 + b*x + c > 0"), x, &TestValue::PlusInfinity, &b).unwrap();
    let textbook = f("a > 0 or (a = 0 and (b > 0 or (b = 0 and c > 0)))");
    for pt in grid(&["a", "b", "c"], &small_vals()) {
        assert_eq!(at_inf.eval(&at(&pt)), textbook.eval(&at(&pt)), "at {pt:?}");
    }
}

#[test]
fn root_terms_print_and_evaluate() {
    let b = Budget::unlimited();
    assert_eq!(RootTerm::rational(p("-c"), p("b")).to_string(), "-c/b");
    assert_eq!(RootTerm::rational(p("3"), p("2")).to_string(), "3/2");
    assert_eq!(RootTerm::rational(p("x + 1"), p("2*y")).to_string(), "(x + 1)/(2*y)");
    let t = RootTerm { a: p("-b"), b: p("-1"), c: p("b^2 - 4*a*c"), d: p("2*a") };
    assert_eq!(t.to_string(), "(-b - sqrt(-4*a*c + b^2))/(2*a)");
    // The printed pieces parse back.
    assert_eq!(p("-4*a*c + b^2"), t.c);
    // x^2 - 3x + 1 = 0 at a=1, b=-3, c=1: (3 - sqrt 5)/2, a root below 1.
    let pt = point(&[("a", Rat::one()), ("b", Rat::from_i64(-3)), ("c", Rat::one())]);
    let r = t.eval(&at(&pt), &b).unwrap().unwrap();
    assert_eq!(r.sign_of(&qeplan::poly::UPoly::from_i64s(&[1, -3, 1])), qeplan::arith::Sign::Zero);
    assert!(real_cmp(&r, &Real::from_i64(1)).is_lt() && real_cmp(&r, &Real::zero()).is_gt());
    // d = 0, c < 0 and unassigned variables give None.
    assert!(t.eval(&at(&point(&[("a", Rat::zero()), ("b", Rat::one()), ("c", Rat::one())])), &b).unwrap().is_none());
    assert!(t.eval(&at(&point(&[("a", Rat::one()), ("b", Rat::zero()), ("c", Rat::one())])), &b).unwrap().is_none());
    assert!(t.eval(&at(&point(&[("a", Rat::one())])), &b).unwrap().is_none());
    assert_eq!(TestValue::PlusEpsilon(RootTerm::rational(p("-c"), p("b"))).to_string(), "-c/b + epsilon");
    assert_eq!(TestValue::MinusEpsilon(RootTerm::rational(p("1"), p("1"))).to_string(), "1 - epsilon");
    assert_eq!(TestValue::MinusInfinity.to_string(), "-infinity");
    assert_eq!(TestValue::PlusInfinity.to_string(), "infinity");
}

// ---------------------------------------------------------------------------------------------
// Random formulas against the one-variable decision

/// A coefficient polynomial in `a`, `b`: often zero or constant, sometimes a (product of)
/// parameter(s).
fn coef(g: &mut Gen) -> MPoly {
    let k = |g: &mut Gen| MPoly::constant(Rat::from_i64(g.range(-3, 3)));
    match g.below(10) {
        0..=2 => MPoly::zero(),
        3 | 4 => k(g),
        5 => MPoly::constant(g.rat()),
        6 => &MPoly::var(v(if g.chance(1, 2) { "a" } else { "b" })) + &k(g),
        7 => &MPoly::var(v("a")).scale(&Rat::from_i64(g.range(-2, 2))) + &MPoly::var(v("b")),
        8 => &(&MPoly::var(v("a")) * &MPoly::var(v("b"))) + &k(g),
        _ => &MPoly::var(v("a")).pow(2) - &MPoly::var(v("b")),
    }
}

fn random_poly(g: &mut Gen) -> MPoly {
    let x = MPoly::var(v("x"));
    match g.below(6) {
        // A square or a product of linear factors: repeated and shared roots.
        0 => {
            let l = &(&x * &coef(g)) + &coef(g);
            let l = if l.degree_in(v("x")) == 0 { &x - &coef(g) } else { l };
            let s = l.pow(2);
            if g.chance(1, 2) { s } else { -&s }
        }
        1 => &(&x - &coef(g)) * &(&x - &coef(g)),
        _ => &(&(&x.pow(2) * &coef(g)) + &(&x * &coef(g))) + &coef(g),
    }
}

fn random_formula(g: &mut Gen, atoms: &mut Vec<Formula>, budget: &mut usize) -> Formula {
    if *budget <= 1 || g.chance(1, 3) {
        *budget = budget.saturating_sub(1);
        if !atoms.is_empty() && g.chance(1, 5) {
            return g.pick(atoms).clone();
        }
        let a = Formula::atom(random_poly(g), *g.pick(&Rel::ALL));
        atoms.push(a.clone());
        return a;
    }
    match g.below(6) {
        0 => random_formula(g, atoms, budget).not(),
        1 | 2 => Formula::And(vec![random_formula(g, atoms, budget), random_formula(g, atoms, budget)]),
        3 | 4 => Formula::Or(vec![random_formula(g, atoms, budget), random_formula(g, atoms, budget)]),
        _ => {
            let l = random_formula(g, atoms, budget);
            let r = random_formula(g, atoms, budget);
            if g.chance(1, 2) { Formula::Implies(Box::new(l), Box::new(r)) } else { Formula::Equiv(Box::new(l), Box::new(r)) }
        }
    }
}

/// A parameter point biased to 0, ±1 and roots of the formula's coefficients.
fn random_point(g: &mut Gen, phi: &Formula) -> HashMap<Var, Rat> {
    let simple = |g: &mut Gen| match g.below(4) {
        0 => Rat::zero(),
        1 => Rat::from_i64(*g.pick(&[1, -1])),
        _ => g.rat(),
    };
    let bv = simple(g);
    let mut av = simple(g);
    if g.chance(1, 2) {
        // A root in a of some coefficient with b fixed, when that coefficient is linear in a.
        let coeffs: Vec<MPoly> = phi.atoms().iter().flat_map(|a| a.poly.coeffs_in(v("x"))).collect();
        if !coeffs.is_empty() {
            let c = g.pick(&coeffs).subst_rat(v("b"), &bv);
            let cs = c.coeffs_in(v("a"));
            if cs.len() == 2 {
                if let (Some(c0), Some(c1)) = (cs[0].as_constant(), cs[1].as_constant()) {
                    av = -(&c0 / &c1);
                }
            }
        }
    }
    point(&[("a", av), ("b", bv)])
}

#[test]
fn random_formulas_agree_with_the_one_variable_decision() {
    let mut g = Gen::new("random_formulas_agree_with_the_one_variable_decision", 0x5EED_0001);
    let x = v("x");
    for case in 0..cases(150) {
        let mut atoms = Vec::new();
        let mut size = 1 + g.below(4) as usize;
        let mut phi = random_formula(&mut g, &mut atoms, &mut size);
        // Sometimes x^2 or x^3 for x, which degree reduction undoes.
        let power = if g.chance(1, 6) { *g.pick(&[2u32, 3]) } else { 1 };
        if power > 1 {
            let xp = MPoly::var(x).pow(power);
            phi = phi.map_atoms(&mut |a| Formula::atom(a.poly.subst(x, &xp), a.rel));
        }
        let generic = g.chance(1, 5);
        let mut ctx = VsContext { generic, params: vec![v("a"), v("b")], assumptions: Vec::new() };
        let red = eliminate_exists_reduced(x, &phi, &mut ctx, &Budget::unlimited())
            .unwrap_or_else(|e| panic!("case {case}: ex x: {phi}: {e}"));
        let mut ctx2 = VsContext { generic, params: vec![v("a"), v("b")], assumptions: Vec::new() };
        let conv = eliminate_exists(x, &phi, &mut ctx2, &Budget::unlimited());
        if red.power == 1 {
            assert!(conv.is_ok(), "case {case}: {conv:?}");
        }
        for _ in 0..30 {
            let pt = random_point(&mut g, &phi);
            if !ctx.assumptions.iter().all(|a| a.eval(&at(&pt)).unwrap()) {
                continue;
            }
            check_point(x, &phi, &red.disjuncts, &pt, red.power == 1);
            if let Ok(ds) = &conv {
                check_point(x, &phi, ds, &pt, true);
            }
        }
    }
}

/// `substitute` of random root terms (and their infinitesimal shifts) into random atoms of
/// degree up to 4, against the exact sign of the atom at the exact value of the term.
#[test]
fn substitution_agrees_with_exact_evaluation() {
    let mut g = Gen::new("substitution_agrees_with_exact_evaluation", 0x5EED_0002);
    let x = v("x");
    let b = Budget::unlimited();
    let (mut checked, mut irrational) = (0usize, 0usize);
    for case in 0..cases(300) {
        let mut poly = MPoly::zero();
        for k in 0..=g.below(5) as u32 {
            poly = &poly + &(&MPoly::var(x).pow(k) * &coef(&mut g));
        }
        if g.chance(1, 4) {
            poly = &poly * &poly;
        }
        let rel = *g.pick(&Rel::ALL);
        let phi = Formula::atom(poly.clone(), rel);
        let term = RootTerm {
            a: coef(&mut g),
            b: if g.chance(1, 4) { MPoly::zero() } else { coef(&mut g) },
            c: &coef(&mut g).pow(if g.chance(1, 3) { 2 } else { 1 }) + &coef(&mut g),
            d: if g.chance(1, 3) { MPoly::one() } else { coef(&mut g) },
        };
        let values = [
            TestValue::Term(term.clone()),
            TestValue::PlusEpsilon(term.clone()),
            TestValue::MinusEpsilon(term.clone()),
            TestValue::MinusInfinity,
            TestValue::PlusInfinity,
        ];
        let subs: Vec<Formula> = values.iter().map(|t| substitute(&phi, x, t, &b).unwrap()).collect();
        for s in &subs {
            assert!(!s.all_vars().contains(&x), "case {case}: {x} left in {s}");
        }
        for _ in 0..10 {
            let pt = random_point(&mut g, &phi);
            let Some(e) = term.eval(&at(&pt), &b).unwrap() else { continue };
            checked += 1;
            irrational += usize::from(!e.is_rational());
            let inst = instantiate(&phi, &pt);
            let roots = atom_roots(&inst, x);
            let next = roots.iter().find(|s| real_cmp(s, &e).is_gt()).cloned();
            let prev = roots.iter().rev().find(|s| real_cmp(s, &e).is_lt()).cloned();
            let expected = [
                holds_at(&inst, x, &e),
                holds_on(&inst, x, Some(e.clone()), next),
                holds_on(&inst, x, prev, Some(e.clone())),
                holds_on(&inst, x, None, roots.first().cloned()),
                holds_on(&inst, x, roots.last().cloned(), None),
            ];
            for ((t, s), want) in values.iter().zip(&subs).zip(expected) {
                assert_eq!(s.eval(&at(&pt)).unwrap(), want, "case {case}: ({phi})[x // {t}] = {s} at {pt:?}");
            }
        }
    }
    eprintln!("{checked} points checked, {irrational} at irrational values");
    assert!(checked >= cases(300) * 3 && irrational >= cases(300) / 2, "too few defined points: {checked}, {irrational}");
}
