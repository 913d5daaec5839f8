//! The quantifier-elimination driver: normal forms, linear equations, the classics with
//! parameters, answers, witness points, generic QE, errors and budgets.
//!
//! Oracles are independent of the driver: the exact one-variable decision (`decide_closed`) on
//! the input with the free variables replaced by random rationals (when one quantified variable
//! remains), hand-derived equivalents, and direct evaluation of answers and points.

mod common;

use common::{cases, Gen};
use qeplan::algebraic::Real;
use qeplan::api::{self, QeRequest};
use qeplan::arith::{Interval, Rat, Rel};
use qeplan::logic::{parse_formula, Atom, Formula};
use qeplan::poly::{MPoly, UPoly, Var};
use qeplan::poly::{bareiss_det, div_exact};
use qeplan::qe::lineq::{linear_coeffs, subst_atom};
use qeplan::qe::normal::{nnf, prenex, rename_apart};
use qeplan::qe::onevar::decompose;
use qeplan::qe::{decide_closed, eliminate, DecidedBy, Method, QeOptions, QeOutput, Quantifier, TestValue};
use qeplan::{Budget, Error};
use std::collections::HashMap;

fn f(s: &str) -> Formula {
    parse_formula(s, &Budget::unlimited()).unwrap_or_else(|e| panic!("{s}: {e}"))
}

fn qe_with(s: &str, opts: &QeOptions) -> QeOutput {
    eliminate(&f(s), opts, &Budget::new(50_000_000)).unwrap_or_else(|e| panic!("{s}: {e}"))
}

fn qe(s: &str) -> QeOutput {
    qe_with(s, &QeOptions::default())
}

fn answers_opts() -> QeOptions {
    QeOptions { answers: true, ..QeOptions::default() }
}

/// Replace the free variables by rationals (everything bound stays).
fn instantiate(g: &Formula, point: &HashMap<Var, Rat>) -> Formula {
    g.map_atoms(&mut |a: &Atom| {
        let mut p = a.poly.clone();
        for (v, q) in point {
            p = p.subst_rat(*v, q);
        }
        Formula::atom(p, a.rel)
    })
}

fn random_point(g: &mut Gen, vars: &[Var]) -> HashMap<Var, Rat> {
    vars.iter().map(|&v| (v, if g.chance(1, 3) { Rat::zero() } else { g.rat() })).collect()
}

/// The QE output against the one-variable decision at random parameter points.
fn check_semantics(input: &str, opts: &QeOptions, seed: u64, n: usize) {
    let phi = f(input);
    let out = eliminate(&phi, opts, &Budget::new(50_000_000)).unwrap_or_else(|e| panic!("{input}: {e}"));
    assert!(out.result.is_quantifier_free(), "{input}: {}", out.result);
    let free = phi.free_vars();
    for v in out.result.free_vars() {
        assert!(free.contains(&v), "{input}: result mentions `{v}`, which is not free in the input");
    }
    let mut g = Gen::new(input, seed);
    for _ in 0..cases(n) {
        let pt = random_point(&mut g, &free);
        // Generic mode: only points satisfying the assumptions count.
        if out.assumptions.iter().any(|a| a.eval(&|v| pt.get(&v).cloned()) != Some(true)) {
            continue;
        }
        let closed = instantiate(&phi, &pt);
        let want = decide_closed(&closed, &Budget::unlimited()).unwrap_or_else(|e| panic!("{input} at {pt:?}: {e}")).truth;
        let got = out.result.eval(&|v| pt.get(&v).cloned()).expect("result in the free variables");
        assert_eq!(got, want, "{input} at {pt:?}: result {} gives {got}", out.result);
    }
}

// ---------------------------------------------------------------------------------------------
// Normal forms

fn has_connective(g: &Formula) -> bool {
    match g {
        Formula::Not(_) | Formula::Implies(..) | Formula::Equiv(..) => true,
        Formula::And(v) | Formula::Or(v) => v.iter().any(has_connective),
        Formula::Exists(_, b) | Formula::Forall(_, b) => has_connective(b),
        _ => false,
    }
}

#[test]
fn nnf_removes_connectives_and_keeps_truth() {
    let inputs = [
        "not (x > 0 ==> y <= 1) or (x = y <==> not y < 2)",
        "not (not (x <> 0 and y >= x) or (x + y < 1 <==> x - y > 0))",
        "(x^2 > y ==> x > 0) <==> not (y = 0 or x < y)",
    ];
    let mut g = Gen::new("nnf", 11);
    for s in inputs {
        let a = f(s);
        let b = nnf(&a);
        assert!(!has_connective(&b), "{s}: {b}");
        for _ in 0..cases(100) {
            let pt = random_point(&mut g, &a.free_vars());
            let val = |v: Var| pt.get(&v).cloned();
            assert_eq!(a.eval(&val), b.eval(&val), "{s} at {pt:?}: nnf {b}");
        }
    }
    // Quantifiers are dualised.
    assert_eq!(nnf(&f("not ex x: x > y")).to_string(), "all x: x - y <= 0");
    assert_eq!(nnf(&f("not all x: x > y ==> x > 0")).to_string(), "ex x: x - y > 0 and x <= 0");
}

#[test]
fn rename_apart_separates_bound_from_free_and_each_other() {
    let g = rename_apart(&f("x = 2 and (ex x: x > y) and (all x: x < 1) and ex y: y = x"));
    let free = g.free_vars();
    let names: Vec<&str> = free.iter().map(|v| v.name()).collect();
    assert_eq!(names, ["x", "y"]);
    let mut bound = Vec::new();
    fn walk(g: &Formula, out: &mut Vec<Var>) {
        match g {
            Formula::Exists(vs, b) | Formula::Forall(vs, b) => {
                out.extend(vs.iter().copied());
                walk(b, out);
            }
            Formula::And(v) | Formula::Or(v) => v.iter().for_each(|c| walk(c, out)),
            _ => {}
        }
    }
    walk(&g, &mut bound);
    assert_eq!(bound.len(), 3);
    for (i, v) in bound.iter().enumerate() {
        assert!(!free.contains(v), "bound {v} is also free in {g}");
        assert!(!bound[i + 1..].contains(v), "{v} bound twice in {g}");
    }
    // The last quantifier's body still refers to the free x.
    assert!(g.to_string().contains("ex y_1:"), "{g}");
    let Formula::And(cs) = &g else { panic!("{g}") };
    let Formula::Exists(_, body) = cs.last().unwrap() else { panic!("{g}") };
    assert!(body.free_vars().contains(&Var::new("x")), "{g}");
}

#[test]
fn prenex_merges_blocks_and_minimises_alternations() {
    // ex-all and all: two blocks (all merged), not three.
    let p = prenex(&f("(ex x: all y: x*y > 0) and (all z: z^2 >= 0)"));
    let qs: Vec<Quantifier> = p.blocks.iter().map(|b| b.0).collect();
    assert_eq!(qs, [Quantifier::Exists, Quantifier::Forall], "{:?}", p.blocks);
    assert_eq!(p.blocks[1].1.len(), 2);
    // ex and all-ex-all: the lone ex joins the inner ex block: three blocks, not four.
    let p = prenex(&f("(ex u: u > 0) or (all x: ex y: all z: x + y + z > 0)"));
    let qs: Vec<Quantifier> = p.blocks.iter().map(|b| b.0).collect();
    assert_eq!(qs, [Quantifier::Forall, Quantifier::Exists, Quantifier::Forall], "{:?}", p.blocks);
    // Equal lengths, different heads: ex first.
    let p = prenex(&f("(ex u: u > 0) and (all x: x^2 >= 0)"));
    assert_eq!(p.blocks[0].0, Quantifier::Exists);
    // Negation dualises, and the matrix is quantifier-free NNF.
    let p = prenex(&f("not (ex x: all y: x < y ==> x = 0)"));
    let qs: Vec<Quantifier> = p.blocks.iter().map(|b| b.0).collect();
    assert_eq!(qs, [Quantifier::Forall, Quantifier::Exists]);
    assert!(p.matrix.is_quantifier_free() && !has_connective(&p.matrix));
    // Adjacent same quantifiers merge, clashing names are renamed.
    let p = prenex(&f("ex x: ex y: x < y and ex x: x > y"));
    assert_eq!(p.blocks.len(), 1);
    assert_eq!(p.blocks[0].1.len(), 3);
    assert_eq!(p.to_formula().free_vars(), Vec::<Var>::new());
}

// ---------------------------------------------------------------------------------------------
// Linear equations

#[test]
fn rational_substitution_keeps_sign_where_the_denominator_is_non_zero() {
    let mut g = Gen::new("subst_atom", 5);
    let x = Var::new("x");
    let (a, b) = (Var::new("a"), Var::new("b"));
    let polys = ["x^3 - a*x + b", "a*x^2 - 2*x + b^2", "x - a", "(x - b)^2*(x + a)", "x^4*a - b"];
    let num = MPoly::var(b) - MPoly::one();
    let den = &MPoly::var(a) * &MPoly::var(a) - MPoly::var(b);
    for s in polys {
        let p = qeplan::poly::parse::parse_poly(s, &Budget::unlimited()).unwrap();
        for rel in Rel::ALL {
            let atom = Atom::new(p.clone(), rel);
            let sub = subst_atom(&atom, x, &num, &den, &Budget::unlimited()).unwrap();
            assert!(!sub.poly.contains_var(x));
            for _ in 0..cases(40) {
                let (va, vb) = (g.rat(), g.rat());
                let val = |v: Var| if v == a { Some(va.clone()) } else if v == b { Some(vb.clone()) } else { None };
                let d = den.eval(&val).unwrap();
                if d.is_zero() {
                    continue;
                }
                let xv = num.eval(&val).unwrap() / d;
                let want = rel.holds(p.eval(&|v| if v == x { Some(xv.clone()) } else { val(v) }).unwrap().sign());
                assert_eq!(sub.eval(&val), Some(want), "{s} {rel} 0 at a={va}, b={vb}: {sub}");
            }
        }
    }
    let (pa, pb) = linear_coeffs(&qeplan::poly::parse::parse_poly("a*x + b - x", &Budget::unlimited()).unwrap(), x).unwrap();
    assert_eq!((pa.to_string(), pb.to_string()), ("a - 1".to_string(), "b".to_string()));
}

#[test]
fn linear_systems_with_constant_pivots() {
    // x + y = a, x - y = b, x > 0, y > 0  <=>  a + b > 0 and a - b > 0.
    let out = qe("ex x, y: x + y = a and x - y = b and x > 0 and y > 0");
    assert!(out.method.contains("linear equations (2 variables)"), "{}", out.method);
    let want = f("a + b > 0 and a - b > 0");
    let mut g = Gen::new("linear_systems", 3);
    for _ in 0..cases(200) {
        let pt = random_point(&mut g, &[Var::new("a"), Var::new("b")]);
        let val = |v: Var| pt.get(&v).cloned();
        assert_eq!(out.result.eval(&val), want.eval(&val), "{} at {pt:?}", out.result);
    }
    // Three equations, three unknowns, one inequality.
    let out = qe("ex x, y, z: x + y + z = 1 and x - y = a and y - 2*z = b and z >= 0");
    // By hand: z = (1 - a - 2b)/... solve: x = y + a, y = 2z + b, so 3y - 2... check numerically.
    for _ in 0..cases(200) {
        let pt = random_point(&mut g, &[Var::new("a"), Var::new("b")]);
        let (va, vb) = (pt[&Var::new("a")].clone(), pt[&Var::new("b")].clone());
        // x = 2z + b + a, y = 2z + b: 5z + 2b + a = 1.
        let z = (Rat::one() - vb.clone() * Rat::from_i64(2) - va.clone()) / Rat::from_i64(5);
        let want = !z.is_negative();
        assert_eq!(out.result.eval(&|v| pt.get(&v).cloned()), Some(want), "{} at {pt:?}", out.result);
    }
}

#[test]
fn parametric_pivots_split_cases() {
    check_semantics("ex x: a*x + b = 0", &QeOptions::default(), 21, 300);
    check_semantics("ex x: a*x + b = 0 and c*x + d > 0", &QeOptions::default(), 22, 400);
    check_semantics("ex x: a*x = 1 and x^2 <= b", &QeOptions::default(), 23, 300);
    // Two unknowns, parametric pivot: by hand y = x - b, then ex x: (a + 1) x = 1 + b, x >= 0.
    let out = qe("ex x, y: a*x + y = 1 and x - y = b and x >= 0");
    let mut g = Gen::new("parametric_two", 24);
    for _ in 0..cases(300) {
        let pt = random_point(&mut g, &[Var::new("a"), Var::new("b")]);
        let one = instantiate(&f("ex x: a*x + x - b = 1 and x >= 0"), &pt);
        let want = decide_closed(&one, &Budget::unlimited()).unwrap().truth;
        assert_eq!(out.result.eval(&|v| pt.get(&v).cloned()), Some(want), "{} at {pt:?}", out.result);
    }
}

fn random_poly(g: &mut Gen, vars: &[Var]) -> MPoly {
    let mut p = MPoly::zero();
    for _ in 0..g.range(0, 3) {
        let mut t = MPoly::constant(Rat::from_i64(g.range(-3, 3)));
        for &v in vars {
            if g.chance(1, 3) {
                t = &t * &MPoly::var(v).pow(g.range(1, 2) as u32);
            }
        }
        p = &p + &t;
    }
    p
}

#[test]
fn bareiss_determinants_match_cofactor_expansion() {
    fn cofactor(m: &[Vec<MPoly>]) -> MPoly {
        if m.len() == 1 {
            return m[0][0].clone();
        }
        let mut d = MPoly::zero();
        for j in 0..m.len() {
            let minor: Vec<Vec<MPoly>> = m[1..].iter().map(|r| r.iter().enumerate().filter(|&(k, _)| k != j).map(|(_, x)| x.clone()).collect()).collect();
            let t = &m[0][j] * &cofactor(&minor);
            d = if j % 2 == 0 { &d + &t } else { &d - &t };
        }
        d
    }
    let mut g = Gen::new("bareiss", 17);
    let vars = [Var::new("a"), Var::new("b"), Var::new("c")];
    for _ in 0..cases(60) {
        let n = g.range(1, 4) as usize;
        let m: Vec<Vec<MPoly>> = (0..n).map(|_| (0..n).map(|_| random_poly(&mut g, &vars)).collect()).collect();
        let want = cofactor(&m);
        let got = bareiss_det(m.clone(), &Budget::unlimited()).unwrap();
        assert_eq!(got, want, "{m:?}");
    }
    // Exact division: products divide back, non-multiples do not.
    for _ in 0..cases(60) {
        let (p, q) = (random_poly(&mut g, &vars), random_poly(&mut g, &vars));
        if q.is_zero() {
            continue;
        }
        assert_eq!(div_exact(&(&p * &q), &q, &Budget::unlimited()).unwrap(), Some(p.clone()));
    }
    let a = MPoly::var(vars[0]);
    assert_eq!(div_exact(&(&a + &MPoly::one()), &a, &Budget::unlimited()).unwrap(), None);
}

#[test]
fn square_parametric_system_by_cramer() {
    let s = "ex x, y: a*x + b*y = c and d*x + e*y = f and x > 0";
    let out = qe_with(s, &answers_opts());
    let names = ["a", "b", "c", "d", "e", "f"].map(Var::new);
    let mut g = Gen::new("cramer", 18);
    for _ in 0..cases(300) {
        let pt = random_point(&mut g, &names);
        let r = |n: &str| pt[&Var::new(n)].clone();
        let det = r("a") * r("e") - r("b") * r("d");
        let want = if !det.is_zero() {
            ((r("c") * r("e") - r("b") * r("f")) / det).is_positive()
        } else {
            // Singular: the instantiated system has constant coefficients (another path).
            let inst = instantiate(&f(s), &pt);
            eliminate(&inst, &QeOptions::default(), &Budget::unlimited()).unwrap().result == Formula::True
        };
        assert_eq!(out.result.eval(&|v| pt.get(&v).cloned()), Some(want), "{} at {pt:?}", out.result);
    }
    // The non-singular answer is Cramer's rule.
    let cramer = out.answers.iter().find(|a| a.guard.to_string().contains("a*e - b*d <> 0")).expect("the generic case");
    let shown: Vec<String> = cramer.values.iter().map(|(v, t)| format!("{v} = {t}")).collect();
    assert!(shown.contains(&"x = (-b*f + c*e)/(a*e - b*d)".to_string()), "{shown:?}");
    check_answers("a*x + b*y = c and d*x + e*y = f and x > 0", &out, &names, 19);
    // Generic: one assumption, the determinant.
    let gen = qe_with(s, &QeOptions { generic: true, ..QeOptions::default() });
    assert_eq!(gen.assumptions.iter().map(|a| a.to_string()).collect::<Vec<_>>(), ["a*e - b*d <> 0"]);
    // Three unknowns against the one-variable decision after solving two by hand is too
    // indirect; check the 3x3 result at random points where the determinant is non-zero.
    let s3 = "ex x, y, z: a*x + y + z = 1 and x + b*y + z = 2 and x + y + c*z = 3 and z > 0";
    let out3 = qe(s3);
    for _ in 0..cases(200) {
        let pt = random_point(&mut g, &names[..3]);
        let (a, b, c) = (pt[&names[0]].clone(), pt[&names[1]].clone(), pt[&names[2]].clone());
        let one = Rat::one();
        let det3 = |m: [[Rat; 3]; 3]| {
            m[0][0].clone() * (m[1][1].clone() * m[2][2].clone() - m[1][2].clone() * m[2][1].clone())
                - m[0][1].clone() * (m[1][0].clone() * m[2][2].clone() - m[1][2].clone() * m[2][0].clone())
                + m[0][2].clone() * (m[1][0].clone() * m[2][1].clone() - m[1][1].clone() * m[2][0].clone())
        };
        let d = det3([[a.clone(), one.clone(), one.clone()], [one.clone(), b.clone(), one.clone()], [one.clone(), one.clone(), c.clone()]]);
        if d.is_zero() {
            continue;
        }
        let dz = det3([[a, one.clone(), Rat::from_i64(1)], [one.clone(), b, Rat::from_i64(2)], [one.clone(), one, Rat::from_i64(3)]]);
        let want = (dz / d).is_positive();
        assert_eq!(out3.result.eval(&|v| pt.get(&v).cloned()), Some(want), "{} at {pt:?}", out3.result);
    }
}

// ---------------------------------------------------------------------------------------------
// The classics

#[test]
fn quadratic_has_a_root() {
    let s = "ex x: a*x^2 + b*x + c = 0";
    check_semantics(s, &QeOptions::default(), 31, 400);
    let out = qe(s);
    assert!(out.method.contains("virtual substitution (1 variable)"), "{}", out.method);
    // The hand-derived equivalent.
    let want = f("a <> 0 and b^2 - 4*a*c >= 0 or a = 0 and b <> 0 or a = 0 and b = 0 and c = 0");
    let mut g = Gen::new("quadratic_hand", 32);
    for _ in 0..cases(300) {
        let pt = random_point(&mut g, &[Var::new("a"), Var::new("b"), Var::new("c")]);
        let val = |v: Var| pt.get(&v).cloned();
        assert_eq!(out.result.eval(&val), want.eval(&val), "{} at {pt:?}", out.result);
    }
}

#[test]
fn more_one_quantifier_classics() {
    for (i, s) in [
        "ex x: x^2 + a*x + b < 0",
        "all x: x^2 + a*x + b >= 0",
        "ex x: a*x^2 <= b and x > c",
        "all x: x > a ==> x^2 > b",
        "ex x: (x - a)*(x - b) < 0 and x > 0",
        "ex x: x^4 + a*x^2 + b = 0",
        "all x: x^6 - a*x^3 + b > 0",
    ]
    .iter()
    .enumerate()
    {
        check_semantics(s, &QeOptions::default(), 40 + i as u64, 200);
        check_semantics(s, &QeOptions { method: Method::Vs, ..QeOptions::default() }, 50 + i as u64, 100);
    }
}

#[test]
fn degree_reduction_answers_say_what_they_omit() {
    let out = qe_with("ex x: x^4 + a*x^2 + b = 0", &answers_opts());
    assert!(out.method.contains("some answers omit `x`"), "{}", out.method);
    assert!(out.answers.iter().any(|a| a.values.is_empty()));
    // The values that are given (x = 0 where b = 0) are witnesses.
    let given = out.answers.iter().filter(|a| !a.values.is_empty()).count();
    assert!(given > 0);
    check_answers("x^4 + a*x^2 + b = 0", &out, &[Var::new("a"), Var::new("b")], 91);
}

#[test]
fn alternation_all_ex() {
    // all x ex y: x < y < x + a  <=>  a > 0.
    let out = qe("all x: ex y: y > x and y < x + a");
    let mut g = Gen::new("alternation", 61);
    for _ in 0..cases(200) {
        let a = g.rat();
        assert_eq!(out.result.eval(&|_| Some(a.clone())), Some(a.is_positive()), "{}", out.result);
    }
    // ex x all y: y^2 + x >= a (x large enough): always true.
    assert_eq!(qe("ex x: all y: y^2 + x >= a").result, Formula::True);
    // all x: ex y: y^2 = x is false (x = -1); a counterexample is reported and checked.
    let out = qe("all x: ex y: y^2 = x");
    assert_eq!(out.result, Formula::False);
    let pt = out.point.expect("a counterexample");
    let r = pt[0].1.as_rat().expect("rational").clone();
    assert!(r.is_negative(), "counterexample {r}");
}

/// Formula (9) of the paper for the worked example with the final time `t` free: every other
/// variable is eliminated by linear equations (the coefficients' pivots are powers of `t`).
#[test]
fn formula_9_with_t_free() {
    let scene = include_str!("../examples/scenes/worked-example.json");
    let text = api::formula(&api::FormulaRequest {
        problem: serde_json::from_str(scene).unwrap(),
        form: "9".into(),
        syntax: None,
        segment: None,
        pattern: None,
        budget: None,
    })
    .unwrap()
    .text;
    let free_t = text.trim().replacen("ex t, ", "ex ", 1);
    let out = qe(&free_t);
    assert_eq!(out.result.free_vars(), vec![Var::new("t")], "{}", out.result);
    // By hand: the start and goal are at rest, so the system is solvable exactly when t > 0.
    for (n, d) in [(-2, 1), (-1, 3), (0, 1), (1, 1000), (1, 2), (1, 1), (7, 3)] {
        let t = Rat::frac(n, d);
        assert_eq!(out.result.eval(&|_| Some(t.clone())), Some(t.is_positive()), "{} at t = {t}", out.result);
    }
    assert!(out.method.starts_with("linear equations"), "{}", out.method);
    // Generic mode assumes the pivots non-zero instead.
    let g = qe_with(&free_t, &QeOptions { generic: true, ..QeOptions::default() });
    // Normalised and deduplicated: the pivots t^3 and t^6 both give t <> 0.
    assert_eq!(g.assumptions.iter().map(|a| a.to_string()).collect::<Vec<_>>(), ["t <> 0"]);
    for a in &g.assumptions {
        assert_eq!(a.free_vars(), vec![Var::new("t")], "{a}");
        assert_eq!(a.eval(&|_| Some(Rat::zero())), Some(false), "assumption {a} should exclude t = 0");
    }
}

fn paper_formula(form: &str) -> String {
    let scene = include_str!("../examples/scenes/worked-example.json");
    api::formula(&api::FormulaRequest {
        problem: serde_json::from_str(scene).unwrap(),
        form: form.into(),
        syntax: None,
        segment: None,
        pattern: None,
        budget: None,
    })
    .unwrap()
    .text
}

/// Formula (10) of the worked example (ex t and the coefficients: all s in [0, t]: bounds) is
/// closed and true; the witness point, substituted into the input, leaves a formula in `s`
/// alone that the one-variable decision confirms.
#[test]
fn formula_10_is_decided_with_a_checked_witness() {
    let text = paper_formula("10");
    let input = f(text.trim());
    let t0 = std::time::Instant::now();
    let out = eliminate(&input, &QeOptions::default(), &Budget::new(2_000_000_000)).unwrap();
    eprintln!("formula (10): {:?}, method: {}", t0.elapsed(), out.method);
    assert_eq!(out.result, Formula::True);
    let pt = out.point.expect("a witness point");
    let vals: HashMap<Var, Rat> = pt.iter().map(|(v, r)| (*v, r.as_rat().expect("rational witness").clone())).collect();
    let Formula::Exists(vs, body) = &input else { panic!("{input}") };
    assert_eq!(vs.len(), vals.len());
    let rest = instantiate(body, &vals);
    assert_eq!(rest.all_vars(), vec![Var::new("s")]);
    assert!(decide_closed(&rest, &Budget::unlimited()).unwrap().truth, "the point does not satisfy {rest}");
    // The duration is positive.
    assert!(vals[&Var::new("t")].is_positive());
}

/// The Problem 3 segment formula: the linear coefficient variables go first (across the inner
/// `all s`), `s` by virtual substitution, and what is left (the duration `t`) needs CAD.
#[test]
fn segment_formula_eliminates_linear_variables_then_needs_cad() {
    let scene = include_str!("../examples/scenes/worked-example.json");
    let text = api::formula(&api::FormulaRequest {
        problem: serde_json::from_str(scene).unwrap(),
        form: "segment".into(),
        syntax: None,
        segment: None,
        pattern: None,
        budget: None,
    })
    .unwrap()
    .text;
    let t0 = std::time::Instant::now();
    let vs = QeOptions { method: Method::Vs, ..QeOptions::default() };
    let e = eliminate(&f(text.trim()), &vs, &Budget::new(50_000_000)).unwrap_err();
    eprintln!("segment formula: {:?} until the CAD refusal", t0.elapsed());
    match &e {
        Error::Unsupported { what, alternative } => {
            // s goes by virtual substitution (simplification factors s^2 out of the velocity
            // bounds); the final time t is left, of degree 4.
            assert!(what.contains("needs CAD") && what.contains("`t`"), "{what}");
            for v in ["x0", "vx0", "y0", "vy0", "vx", "vy"] {
                assert!(!what.contains(&format!("`{v}`")) && !what.contains(&format!(" {v},")), "{what}");
            }
            assert!(alternative.as_deref().unwrap_or("").contains("`t`"));
        }
        other => panic!("expected needs CAD, got {other}"),
    }
    // Method auto hands the disjunct left (in t and the input coefficients) to CAD, not the
    // whole formula: under this budget it runs out there, and says so.
    match eliminate(&f(text.trim()), &QeOptions::default(), &Budget::new(20_000_000)) {
        Err(Error::Budget(b)) => {
            let r = b.reached.clone().unwrap_or_default();
            assert!(r.contains("disjunct left by virtual substitution"), "{b}");
            assert!(b.stage.starts_with("CAD"), "{b}");
            for v in ["x0", "vx0", "y0", "vy0", "vx", "vy", " s"] {
                assert!(!r.contains(&format!("{v},")), "{v}: {r}");
            }
        }
        Ok(out) => assert!(out.method.contains("cylindrical algebraic decomposition"), "{}", out.method),
        Err(other) => panic!("{other}"),
    }
}

// ---------------------------------------------------------------------------------------------
// Answers and points

/// The first open cell to the right (`dir = 1`) or left of `r`, or the unbounded cell, for the
/// univariate `phi`: is `phi` true there?
fn true_next_to(phi: &Formula, y: Var, r: Option<&Real>, right: bool) -> bool {
    let polys: Vec<UPoly> = phi
        .atoms()
        .iter()
        .map(|a| a.poly.to_upoly(y).unwrap())
        .filter(|u| u.degree().unwrap_or(0) > 0)
        .collect();
    let iv = match (r, right) {
        (Some(r), true) => Interval::new(qeplan::arith::Bound::Open(r.clone()), qeplan::arith::Bound::Unbounded),
        (Some(r), false) => Interval::new(qeplan::arith::Bound::Unbounded, qeplan::arith::Bound::Open(r.clone())),
        (None, _) => Interval::whole(),
    };
    let cells = decompose(&polys, &iv, &Budget::unlimited()).unwrap();
    let cell = if right { cells.first() } else { cells.last() }.expect("a cell");
    let s = cell.sample();
    holds(phi, y, &s)
}

fn holds(phi: &Formula, y: Var, s: &Real) -> bool {
    fn go(phi: &Formula, y: Var, s: &Real) -> bool {
        match phi {
            Formula::True => true,
            Formula::False => false,
            Formula::Atom(a) => a.rel.holds(s.sign_of(&a.poly.to_upoly(y).unwrap())),
            Formula::And(v) => v.iter().all(|c| go(c, y, s)),
            Formula::Or(v) => v.iter().any(|c| go(c, y, s)),
            Formula::Not(c) => !go(c, y, s),
            _ => panic!("unexpected {phi}"),
        }
    }
    go(phi, y, s)
}

/// Check every answer at random parameter points where its guard holds: the values, taken in
/// order, make the matrix true (infinitesimal and infinite values only for the last variable,
/// checked on the adjacent cell). Returns how many (answer, point) pairs were checked.
fn check_answers(matrix: &str, out: &QeOutput, params: &[Var], seed: u64) -> usize {
    let m = f(matrix);
    let mut g = Gen::new(matrix, seed);
    let mut checked = 0;
    for _ in 0..cases(200) {
        let pt = random_point(&mut g, params);
        for a in &out.answers {
            if a.guard.eval(&|v| pt.get(&v).cloned()) != Some(true) {
                continue;
            }
            let mut vals = pt.clone();
            let n = a.values.len();
            let mut ok = true;
            for (i, (v, tv)) in a.values.iter().enumerate() {
                let look = |w: Var| vals.get(&w).cloned();
                let last = i + 1 == n;
                let rest = instantiate(&m, &vals);
                match tv {
                    TestValue::Term(t) => {
                        let r = t.eval(&look, &Budget::unlimited()).unwrap().expect("defined under the guard");
                        match r.as_rat() {
                            Some(q) => {
                                vals.insert(*v, q.clone());
                            }
                            None => {
                                assert!(last, "irrational value for a non-last variable");
                                ok = holds(&rest, *v, &r);
                            }
                        }
                    }
                    TestValue::PlusEpsilon(t) | TestValue::MinusEpsilon(t) => {
                        let r = t.eval(&look, &Budget::unlimited()).unwrap().expect("defined");
                        let plus = matches!(tv, TestValue::PlusEpsilon(_));
                        if last {
                            ok = true_next_to(&rest, *v, Some(&r), plus);
                        } else {
                            // An earlier variable: a concrete tiny shift (the answer holds on a
                            // whole interval next to the term, so any small enough one works).
                            let q = r.as_rat().expect("rational term for a non-last variable").clone();
                            let delta = Rat::new(qeplan::arith::Int::one(), qeplan::arith::Int::from(10u32).pow(30));
                            vals.insert(*v, if plus { q + delta } else { q - delta });
                        }
                    }
                    TestValue::MinusInfinity | TestValue::PlusInfinity => {
                        if last {
                            ok = true_next_to(&rest, *v, None, matches!(tv, TestValue::MinusInfinity));
                        } else {
                            let big = Rat::from_int(qeplan::arith::Int::from(10u32).pow(30));
                            vals.insert(*v, if matches!(tv, TestValue::PlusInfinity) { big } else { -big });
                        }
                    }
                }
            }
            if vals.len() == pt.len() + n {
                let full = instantiate(&m, &vals);
                if let Some(b) = full.eval(&|_| None) {
                    ok = b;
                }
            }
            assert!(ok, "{matrix}: answer {:?} fails at {pt:?}", a.values);
            checked += 1;
        }
    }
    checked
}

#[test]
fn answers_instantiate_to_witnesses() {
    let cases_ = [
        ("ex x: a*x + b = 0 and c*x + d > 0", "a*x + b = 0 and c*x + d > 0", vec!["a", "b", "c", "d"]),
        ("ex x: a*x^2 + b*x + c = 0", "a*x^2 + b*x + c = 0", vec!["a", "b", "c"]),
        ("ex x, y: x + y = a and x - y = b and x > 0", "x + y = a and x - y = b and x > 0", vec!["a", "b"]),
        ("ex x: x^2 < a and x > b", "x^2 < a and x > b", vec!["a", "b"]),
    ];
    for (i, (s, m, ps)) in cases_.iter().enumerate() {
        let out = qe_with(s, &answers_opts());
        assert!(!out.answers.is_empty(), "{s}");
        // Every answer names every variable of the block.
        let block = f(s).all_vars().len() - f(s).free_vars().len();
        for a in &out.answers {
            assert_eq!(a.values.len(), block, "{s}: {:?}", a.values);
        }
        // The guards' disjunction is the result.
        let params: Vec<Var> = ps.iter().map(|n| Var::new(n)).collect();
        let n = check_answers(m, &out, &params, 70 + i as u64);
        assert!(n > 0, "{s}: no answer was checked");
    }
}

#[test]
fn witness_points_are_exact_and_verified() {
    let out = qe_with("ex x, y: x + y = 1 and x - 2*y = 3 and x^2 + y^2 <= 10", &answers_opts());
    assert_eq!(out.result, Formula::True);
    let pt = out.point.expect("point");
    assert_eq!(pt.iter().map(|(v, _)| v.name()).collect::<Vec<_>>(), ["x", "y"]);
    assert_eq!(pt[0].1.as_rat(), Some(&Rat::frac(5, 3)));
    assert_eq!(pt[1].1.as_rat(), Some(&Rat::frac(-2, 3)));
    // Strict inequalities: the point is inside the open set.
    let m = f("x^2 + y^2 < 1 and x + y > 1");
    let out = qe("ex x, y: x^2 + y^2 < 1 and x + y > 1");
    let pt = out.point.expect("point");
    let vals: HashMap<Var, Rat> = pt.iter().map(|(v, r)| (*v, r.as_rat().expect("rational").clone())).collect();
    assert_eq!(m.eval(&|v| vals.get(&v).cloned()), Some(true));
    // A forced irrational last coordinate: x = 1, y^2 = 2.
    let out = qe("ex x, y: x = 1 and y^2 = 2*x and y > 0");
    let pt = out.point.expect("point");
    let y = &pt[1].1;
    assert!(!y.is_rational());
    assert_eq!(y.sign_of(&UPoly::new(vec![Rat::from_i64(-2), Rat::zero(), Rat::one()])), qeplan::arith::Sign::Zero);
    // x is forced irrational: it is chosen last, y rational first.
    let out = qe("ex x, y: x^2 = 2 and x + y > 5");
    let pt = out.point.expect("point");
    assert_eq!(pt.iter().map(|(v, _)| v.name()).collect::<Vec<_>>(), ["x", "y"]);
    let (x, y) = (&pt[0].1, pt[1].1.as_rat().expect("y rational").clone());
    assert_eq!(x.sign_of(&UPoly::new(vec![Rat::from_i64(-2), Rat::zero(), Rat::one()])), qeplan::arith::Sign::Zero);
    let shifted = UPoly::new(vec![y - Rat::from_i64(5), Rat::one()]);
    assert_eq!(x.sign_of(&shifted), qeplan::arith::Sign::Positive);
    // Two independent irrational coordinates: one point per group of variables.
    let out = qe("ex x, y: x^2 = 2 and y^2 = 3");
    assert_eq!(out.result, Formula::True);
    let pt = out.point.expect("a point from the two independent groups");
    assert!(pt.iter().all(|(_, r)| !r.is_rational()));
    // Two coupled irrational coordinates: no point, and the method says why.
    let out = qe("ex x, y: x^2 = 2 and y^3 = x*y + 1");
    assert_eq!(out.result, Formula::True);
    assert!(out.point.is_none());
    assert!(out.method.contains("no witness point") && out.method.contains("irrational"), "{}", out.method);
    // A false all: a counterexample that falsifies the matrix.
    let out = qe("all x, y: x + y = 1 ==> x*y < 1/4");
    assert_eq!(out.result, Formula::False);
    let pt = out.point.expect("counterexample");
    let vals: HashMap<Var, Rat> = pt.iter().map(|(v, r)| (*v, r.as_rat().expect("rational").clone())).collect();
    assert_eq!(f("x + y = 1 ==> x*y < 1/4").eval(&|v| vals.get(&v).cloned()), Some(false));
    // True all / false ex: no point.
    assert!(qe("ex x, y: x^2 + y^2 < 0").point.is_none());
    assert!(qe("all x, y: x^2 + y^2 >= 0").point.is_none());
}

#[test]
fn generic_mode_reports_assumptions() {
    let out = qe_with("ex x: a*x + b = 0", &QeOptions { generic: true, answers: true, ..QeOptions::default() });
    assert_eq!(out.result, Formula::True);
    assert_eq!(out.assumptions.len(), 1);
    assert_eq!(out.assumptions[0].to_string(), "a <> 0");
    assert_eq!(out.answers.len(), 1);
    assert_eq!(out.answers[0].values[0].1.to_string(), "-b/a");
    check_semantics("ex x: a*x + b = 0 and x > c", &QeOptions { generic: true, ..QeOptions::default() }, 81, 200);
    // A pivot mentioning a variable of the block is never assumed.
    let out = qe_with("ex x, y: x*y = 1", &QeOptions { generic: true, ..QeOptions::default() });
    assert!(out.assumptions.is_empty(), "{:?}", out.assumptions);
    assert_eq!(out.result, Formula::True);
}

// ---------------------------------------------------------------------------------------------
// Errors and budgets

#[test]
fn invalid_method_names_the_field() {
    let e = api::qe(&QeRequest { formula: "ex x: x > 0".into(), budget: None, method: Some("qepcad".into()), answer: false, generic: false, at: None, order: None })
        .unwrap_err();
    assert_eq!(e.code, "invalid_input");
    assert_eq!(e.field.as_deref(), Some("method"));
    assert!(e.message.contains("qepcad"), "{}", e.message);
    let hint = e.hint.as_deref().unwrap();
    assert!(hint.contains("auto") && hint.contains("vs") && hint.contains("cad"), "{hint}");
    let ok = api::qe(&QeRequest { formula: "ex x: a*x + b = 0".into(), budget: None, method: Some("vs".into()), answer: true, generic: true, at: None, order: None })
        .unwrap();
    assert_eq!(ok.result, "true");
    assert_eq!(ok.assumptions, ["a <> 0"]);
    assert_eq!(ok.answers[0].values[0].value, "-b/a");
}

#[test]
fn degree_three_needs_cad_with_a_hint() {
    let g = "ex x: x^3 + a*x + 1 = 0 and x > b";
    let vs = QeOptions { method: Method::Vs, ..QeOptions::default() };
    let e = eliminate(&f(g), &vs, &Budget::unlimited()).unwrap_err();
    match e {
        Error::Unsupported { what, alternative } => {
            assert!(what.contains("needs CAD") && what.contains("`x`") && what.contains("degree 3"), "{what}");
            assert!(alternative.is_some());
        }
        other => panic!("{other}"),
    }
    // Method auto: CAD answers; the answer agrees with the instances' exact decisions.
    let out = qe(g);
    assert!(out.method.contains("cylindrical algebraic decomposition"), "{}", out.method);
    for (a, b) in [(0, 0), (-3, 0), (-3, 1), (-3, -2), (1, -1), (1, 0), (-2, -1), (5, -5), (-10, 3), (-10, 4)] {
        let vals: HashMap<Var, Rat> = [(Var::new("a"), Rat::from_i64(a)), (Var::new("b"), Rat::from_i64(b))].into_iter().collect();
        let inst = decide_closed(&f(g).subst_free(&vals), &Budget::unlimited()).unwrap().truth;
        assert_eq!(out.result.eval(&|v| vals.get(&v).cloned()), Some(inst), "a = {a}, b = {b}: {}", out.result);
    }
    // Closed in one variable: the exact decision finishes it whatever the degree.
    assert_eq!(qe("ex x, y: x^5 - 3*x + 1 = 0 and y = x + 1 and y > 1").result, Formula::True);
}

#[test]
fn budget_errors_name_the_stage() {
    let s = "ex x, y: x + y = a and x^2 + b*x + c <= 0 and y > d";
    assert!(eliminate(&f(s), &QeOptions::default(), &Budget::new(10_000_000)).is_ok());
    assert!(matches!(eliminate(&f(s), &QeOptions::default(), &Budget::new(1)), Err(Error::Budget(_))));
    for steps in [1u64, 10, 100, 1000] {
        match eliminate(&f(s), &QeOptions::default(), &Budget::new(steps)) {
            Err(Error::Budget(b)) => assert!(!b.stage.is_empty()),
            Err(e) => panic!("budget {steps}: {e}"),
            Ok(_) => {}
        }
    }
    let e = api::qe(&QeRequest { formula: "ex x: a*x^2 + b*x + c = 0".into(), budget: Some(5), method: None, answer: false, generic: false, at: None, order: None })
        .unwrap_err();
    assert_eq!(e.code, "budget_exceeded");
    assert!(e.stage.is_some());
}

#[test]
fn quantifier_free_input_is_simplified() {
    let out = qe("x > 0 and x > 0 or false");
    assert_eq!(out.result.to_string(), "x > 0");
    assert!(out.point.is_none() && out.answers.is_empty());
}

/// Regression: generic QE assumed `a <> 0` but kept the branch `a = 0 and b = 0 and c = 0`, and
/// its answer, which contradict the assumption (REDLOG's rlgqe drops them).
#[test]
fn generic_results_drop_branches_that_contradict_the_assumptions() {
    let s = "ex x: a*x^2 + b*x + c = 0";
    let opts = QeOptions { generic: true, answers: true, ..QeOptions::default() };
    check_semantics(s, &opts, 77, 300);
    let out = qe_with(s, &opts);
    assert_eq!(out.assumptions, vec![f("a <> 0")]);
    assert_eq!(out.result, f("4*a*c - b^2 <= 0"), "{}", out.result);
    assert!(!out.answers.is_empty());
    for a in &out.answers {
        let g = a.guard.to_string();
        assert!(!g.contains("a = 0"), "answer guard {g} contradicts a <> 0");
        assert!(a.values.iter().all(|(_, v)| !matches!(v, TestValue::MinusInfinity)), "{g}");
    }
    // The same with a linear coefficient: only the a <> 0 branch survives.
    let out = qe_with("ex x: a*x + b = 0 and c*x + d > 0", &opts);
    assert!(!out.result.to_string().contains("a = 0"), "{}", out.result);
    check_semantics("ex x: a*x + b = 0 and c*x + d > 0", &opts, 78, 300);
}

/// `at`: the formula decided at given values of its free variables, with an exact witness
/// (true `ex`) or counterexample (false `all`) that is checked here on the matrix itself.
#[test]
fn at_values_decide_and_give_exact_points() {
    use std::collections::BTreeMap;
    let unlimited = Budget::unlimited();
    for s in [
        "ex x: a*x^2 + b*x + c < 0",
        "ex x: a*x + b = 0 and c*x + d > 0",
        "all x: a*x^2 + b*x + c >= 0",
        "ex x, y: x^2 + y^2 < a and x + y > b",
    ] {
        let phi = f(s);
        let (is_ex, vars, matrix) = match &phi {
            Formula::Exists(vs, m) => (true, vs.clone(), (**m).clone()),
            Formula::Forall(vs, m) => (false, vs.clone(), (**m).clone()),
            _ => unreachable!(),
        };
        let free = phi.free_vars();
        let mut g = Gen::new(s, 91);
        let mut points = 0;
        for _ in 0..cases(40) {
            let pt = random_point(&mut g, &free);
            let at: BTreeMap<String, String> = pt.iter().map(|(v, r)| (v.name().to_string(), r.to_string())).collect();
            let reply = api::qe(&QeRequest { formula: s.into(), at: Some(at), ..QeRequest::default() })
                .unwrap_or_else(|e| panic!("{s} at {pt:?}: {e:?}"));
            let at = reply.at.expect("an at reply");
            let closed = instantiate(&phi, &pt);
            let want = if vars.len() == 1 {
                decide_closed(&closed, &unlimited).unwrap().truth
            } else {
                eliminate(&closed, &QeOptions::default(), &unlimited).unwrap().result == Formula::True
            };
            assert_eq!(at.truth, want, "{s} at {pt:?}");
            if let Some(p) = at.point {
                // Rational coordinates: the matrix at the point is decided by evaluation.
                let mut full = pt.clone();
                let mut all_rational = true;
                for c in &p {
                    match qeplan::poly::parse::parse_poly(&c.exact, &unlimited).ok().and_then(|q| q.as_constant()) {
                        Some(r) => {
                            full.insert(Var::new(&c.variable), r);
                        }
                        None => all_rational = false,
                    }
                }
                if all_rational {
                    let holds = matrix.eval(&|v| full.get(&v).cloned()).expect("every variable valued");
                    assert_eq!(holds, is_ex, "{s} at {pt:?}: point {p:?}");
                    points += 1;
                }
            } else {
                assert!(is_ex != at.truth, "{s} at {pt:?}: no point for a true ex / false all ({})", at.method);
            }
        }
        assert!(points > 0, "{s}: no rational point was checked");
    }
    // Bad values name the field.
    let bad = |at: &[(&str, &str)]| {
        let at = at.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        api::qe(&QeRequest { formula: "ex x: a*x + b = 0".into(), at: Some(at), ..QeRequest::default() }).unwrap_err()
    };
    assert_eq!(bad(&[("a", "1")]).field.as_deref(), Some("at"));
    assert_eq!(bad(&[("a", "1"), ("b", "2"), ("z", "3")]).field.as_deref(), Some("at.z"));
    assert_eq!(bad(&[("a", "1"), ("b", "x+1")]).field.as_deref(), Some("at.b"));
}

/// Regression: solving `x*y = 1` for `y` leaves the zero test `x <> 0` next to atoms even in
/// `x`; degree reduction used to count its exponent 1 and refuse the formula as needing CAD.
#[test]
fn zero_tests_do_not_block_degree_reduction() {
    for input in [
        "ex x: x^4 - a*x^2 + 1 = 0 and x <> 0",
        "ex x: x^4 = a and b*x <> 0",
        "ex x: x^6 = a and b*x^2 = 0",
        "ex x: x^4 - a*x^2 + 1 < 0 and a*x = 0",
    ] {
        check_semantics(input, &QeOptions::default(), 0x2E50, 60);
    }
    let out = qe("ex x, y: x^2 + y^2 = a and x*y = 1");
    let want = f("a - 2 >= 0");
    let mut g = Gen::new("zero_tests_do_not_block_degree_reduction", 0x2E51);
    for _ in 0..cases(60) {
        let pt = random_point(&mut g, &[Var::new("a")]);
        let at = |v: Var| pt.get(&v).cloned();
        assert_eq!(out.result.eval(&at), want.eval(&at), "at {pt:?}: {}", out.result);
    }
}

/// Regression (issue 9): `ex x, y: y < 0 and y^3 - 1/3*x^2*y = 3/2 - y + 3*x` was true with no
/// point. Cause: the point chose `x` first, which needed `ex y` eliminated with `y` of degree 3
/// (needs CAD). Fix: the point also tries the reverse of the elimination order (`y` first, then
/// `x` by the one-variable decision), and a sample search.
#[test]
fn witness_point_when_the_written_order_needs_cad() {
    let s = "ex x, y: y < 0 and y^3 - 1/3*x^2*y = 3/2 - y + 3*x";
    let out = qe_with(s, &answers_opts());
    assert_eq!(out.result, Formula::True);
    let pt = out.point.unwrap_or_else(|| panic!("no point: {}", out.method));
    let m = f("y < 0 and y^3 - 1/3*x^2*y = 3/2 - y + 3*x");
    assert_eq!(point_holds(&m, &pt), Some(true), "{pt:?}");
}

/// Exact truth of the quantifier-free `m` at a point: rational coordinates substituted, each
/// atom then in at most one variable decided by the sign at its algebraic value; `None` when an
/// atom keeps two irrational coordinates.
fn point_holds(m: &Formula, pt: &[(Var, Real)]) -> Option<bool> {
    fn go(phi: &Formula, pt: &[(Var, Real)]) -> Option<bool> {
        match phi {
            Formula::True => Some(true),
            Formula::False => Some(false),
            Formula::Atom(a) => {
                let mut p = a.poly.clone();
                for (v, r) in pt {
                    if let Some(q) = r.as_rat() {
                        if p.contains_var(*v) {
                            p = p.subst_rat(*v, q);
                        }
                    }
                }
                let left = p.vars();
                match left.as_slice() {
                    [] => Some(a.rel.holds(p.as_constant().expect("constant").sign())),
                    [y] => {
                        let r = &pt.iter().find(|(v, _)| v == y)?.1;
                        Some(a.rel.holds(r.sign_of(&p.to_upoly(*y).expect("univariate"))))
                    }
                    _ => None,
                }
            }
            Formula::And(v) => v.iter().try_fold(true, |acc, c| Some(acc & go(c, pt)?)),
            Formula::Or(v) => v.iter().try_fold(false, |acc, c| Some(acc | go(c, pt)?)),
            Formula::Not(c) => go(c, pt).map(|b| !b),
            _ => panic!("unexpected {phi}"),
        }
    }
    go(&nnf(m), pt)
}

/// A random polynomial in `vars` with small integer coefficients and total degree at most 3.
fn small_poly(g: &mut Gen, vars: &[&str]) -> String {
    let mut terms = Vec::new();
    for _ in 0..g.range(1, 4) {
        let c = *g.pick(&[1i64, -1, 2, -2, 3, -3, 1, 5]);
        let mut mono = vec![c.to_string()];
        let mut deg = 0;
        for v in vars {
            let e = g.range(0, 3 - deg);
            deg += e;
            match e {
                0 => {}
                1 => mono.push(v.to_string()),
                e => mono.push(format!("{v}^{e}")),
            }
        }
        terms.push(mono.join("*"));
    }
    let k = g.range(-3, 3);
    format!("{} + {k}", terms.join(" + "))
}

/// Property (issue 9, the witness promise): a true closed `ex` sentence with answers has an
/// exact point that satisfies the matrix, or the method says why there is none, which happens
/// only when two coupled coordinates must both be irrational.
#[test]
fn random_true_closed_ex_sentences_have_verified_points() {
    let mut g = Gen::new("random_true_closed_ex_sentences_have_verified_points", 9188);
    let (mut with_point, mut without, mut verified) = (0, 0, 0);
    for _ in 0..cases(120) {
        let vars: &[&str] = if g.chance(1, 4) { &["x", "y", "z"] } else { &["x", "y"] };
        let n = g.range(1, 3);
        let atoms: Vec<String> = (0..n)
            .map(|_| {
                let rel = *g.pick(&["=", "<", "<=", ">", ">=", "<>", "="]);
                format!("{} {rel} {}", small_poly(&mut g, vars), small_poly(&mut g, vars))
            })
            .collect();
        let join = if g.chance(1, 5) { " or " } else { " and " };
        let matrix = atoms.join(join);
        let s = format!("ex {}: {matrix}", vars.join(", "));
        let out = match eliminate(&f(&s), &answers_opts(), &Budget::new(3_000_000)) {
            Ok(o) => o,
            // Needs CAD or too costly for the result itself: no promise.
            Err(Error::Unsupported { .. } | Error::Budget(_)) => continue,
            Err(e) => panic!("{s}: {e}"),
        };
        if out.result != Formula::True {
            continue;
        }
        match &out.point {
            Some(pt) => {
                with_point += 1;
                if let Some(h) = point_holds(&f(&matrix), pt) {
                    assert!(h, "{s}: the point {pt:?} does not satisfy the matrix");
                    verified += 1;
                }
            }
            None => {
                without += 1;
                eprintln!("no point: {s}");
                assert!(
                    out.method.contains("no witness point") && (out.method.contains("irrational") || out.method.contains("budget")),
                    "{s}: true without a point, and the reason is not the documented one: {}",
                    out.method
                );
            }
        }
    }
    eprintln!("true sentences: {with_point} with a point ({verified} verified here), {without} without");
    assert!(with_point > 0 && verified > 0);
}

/// Issue 14 item 5: `at` substitutes first and decides the instance even when the formula with
/// parameters needs CAD; that part is reported in `parametric_error`, not as the reply's error.
#[test]
fn at_decides_the_instance_when_the_parametric_formula_needs_cad() {
    use std::collections::BTreeMap;
    let at: BTreeMap<String, String> = [("p", "0"), ("q", "0"), ("r", "-1")].iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    let reply = api::qe(&QeRequest { formula: "all x: x^4 + p*x^2 + q*x + r >= 0".into(), at: Some(at), ..QeRequest::default() })
        .expect("the instance is decided");
    let a = reply.at.expect("at reply");
    assert!(!a.truth);
    let pt = a.point.expect("counterexample");
    assert_eq!((pt[0].variable.as_str(), pt[0].exact.as_str()), ("x", "0"));
    // The formula with parameters is answered by CAD now; under a tiny budget it is not, and
    // that is reported beside the instance's answer.
    // (answered by CAD, or out of qe's default budget in CAD lifting: either way the instance
    // is the headline)
    if let Some(pe) = &reply.parametric_error {
        assert_eq!(pe.code, "budget_exceeded", "{}", pe.message);
        assert!(pe.message.contains("CAD"), "{}", pe.message);
    }
    let small = api::qe(&QeRequest { formula: "all x: x^4 + p*x^2 + q*x + r >= 0".into(), at: reply_at(), budget: Some(200_000), ..QeRequest::default() })
        .expect("the instance is decided");
    assert!(!small.at.expect("at reply").truth);
    let pe = small.parametric_error.expect("the parametric part is reported");
    assert_eq!(pe.code, "budget_exceeded");
    assert_eq!(small.result, "budget_exceeded");
}

fn reply_at() -> Option<std::collections::BTreeMap<String, String>> {
    Some([("p", "0"), ("q", "0"), ("r", "-1")].iter().map(|(k, v)| (k.to_string(), v.to_string())).collect())
}

/// Issue 9: `at` values use the formula number grammar (one sign); a variable written in the
/// formula whose terms cancel may get a value; a bound variable may not.
#[test]
fn at_values_are_strict_numbers_and_may_name_cancelled_variables() {
    use std::collections::BTreeMap;
    let run = |formula: &str, at: &[(&str, &str)]| {
        let at: BTreeMap<String, String> = at.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        api::qe(&QeRequest { formula: formula.into(), at: Some(at), ..QeRequest::default() })
    };
    let r = run("x - x + y > 0", &[("x", "1"), ("y", "2")]).expect("x cancels but is written");
    assert!(r.at.expect("at").truth);
    for bad in ["--1", "+-1", "1/0", ".5", "5.", "1e3", "x+1", "", "1//2", "- 1"] {
        let e = run("ex x: a*x > 1", &[("a", bad)]).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("at.a"), "{bad:?}: {e:?}");
    }
    for good in ["-1", "+2", "3/4", "-0.25", "-3/4"] {
        run("ex x: a*x > 1", &[("a", good)]).unwrap_or_else(|e| panic!("{good}: {e:?}"));
    }
    let e = run("ex x: x - x + y > 0", &[("x", "1"), ("y", "1")]).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("at.x"));
    assert!(e.message.contains("bound"), "{}", e.message);
    // The request's `at` may not repeat a name.
    let e = serde_json::from_str::<QeRequest>(r#"{"formula": "a > 0", "at": {"a": "1", "a": "2"}}"#).unwrap_err();
    assert!(e.to_string().contains("twice"), "{e}");
}

/// Regression: `ex x, y: x + y = 0 and y^2 = 2` was true with no point ("rational-function
/// values at algebraic numbers are not implemented"). Cause: `x` is presolved from its linear
/// equation and its value depends on the irrational `y`. Fix: with a constant pivot that value
/// is a polynomial in `y`, evaluated exactly (`value_at`), and the check substitutes it.
#[test]
fn presolved_variables_follow_an_irrational_coordinate() {
    use qeplan::arith::Sign;
    use std::cmp::Ordering;
    let b = Budget::unlimited();
    let point = |s: &str| -> HashMap<String, Real> {
        let out = qe_with(s, &answers_opts());
        assert_eq!(out.result, Formula::True, "{s}");
        let pt = out.point.unwrap_or_else(|| panic!("{s}: no point: {}", out.method));
        pt.into_iter().map(|(v, r)| (v.name().to_string(), r)).collect()
    };
    let zero_of = |r: &Real, c: &[i64]| r.sign_of(&UPoly::from_i64s(c)) == Sign::Zero;
    // x = -y, y^2 = 2.
    let p = point("ex x, y: x + y = 0 and y^2 = 2");
    assert!(zero_of(&p["y"], &[-2, 0, 1]));
    assert_eq!(p["x"].cmp_budgeted(&p["y"].neg(), &b).unwrap(), Ordering::Equal);
    // x = 2y + 1, y^2 = 2: (x - 1)^2 = 8 and x - 1 has the sign of y.
    let p = point("ex x, y: x = 2*y + 1 and y^2 = 2");
    assert!(zero_of(&p["y"], &[-2, 0, 1]) && zero_of(&p["x"], &[-7, -2, 1]));
    assert_eq!(p["x"].cmp_rat(&Rat::one()), if p["y"].sign() == Sign::Positive { Ordering::Greater } else { Ordering::Less });
    // x = y, z = 2x > 0, x^2 = 3.
    let p = point("ex x, y, z: x - y = 0 and z = 2*x and x^2 = 3 and z > 0");
    assert!(zero_of(&p["x"], &[-3, 0, 1]) && zero_of(&p["z"], &[-12, 0, 1]));
    assert_eq!(p["x"].cmp_budgeted(&p["y"], &b).unwrap(), Ordering::Equal);
    assert_eq!((p["x"].sign(), p["z"].sign()), (Sign::Positive, Sign::Positive));
}

/// The output says which procedure decided, so the API can tell the one-variable decision's
/// witness from a point of the elimination pipeline without re-deriving the dispatch.
#[test]
fn output_names_the_procedure_that_decided() {
    let one = qe("ex x: x^2 = 2 and x > 0");
    assert_eq!(one.decided_by, DecidedBy::OneVariableDecision);
    assert!(one.one_variable_witness().is_some_and(|(v, r)| v.name() == "x" && !r.is_rational()));
    let quantifier_free = qe("x > 0 and x > 1");
    assert_eq!(quantifier_free.decided_by, DecidedBy::Simplification);
    assert!(quantifier_free.one_variable_witness().is_none());
    let two = qe("ex x, y: x + y = 1 and x - 2*y = 3");
    assert_eq!(two.decided_by, DecidedBy::Elimination);
    assert!(two.point.is_some() && two.one_variable_witness().is_none());
    let vs_only = qe_with("ex x: x^2 = 2", &QeOptions { method: Method::Vs, ..QeOptions::default() });
    assert_eq!(vs_only.decided_by, DecidedBy::Elimination);
    assert!(vs_only.one_variable_witness().is_none());
}

/// Method auto sends a sentence whose innermost block CAD decides on full-dimensional cells
/// (ex over strict atoms, all over non-strict ones) to CAD first: the answer and the witness
/// point come from the deciding cell. With answers asked for, it stays with virtual
/// substitution, which gives witness terms (CAD gives none). A true ex without answers stops
/// at its first true disjunct; the answer and the point must not change.
#[test]
fn open_sentences_go_to_cad_first_unless_answers_are_asked_for() {
    let s = "ex x, y, z: x^2 + y^2 + z^2 < 1 and (x - 1)^2 + (y - 1)^2 + (z - 1)^2 < 1";
    let out = qe(s);
    assert_eq!(out.result, Formula::True);
    assert!(out.method.starts_with("cylindrical algebraic decomposition"), "{}", out.method);
    let pt = out.point.clone().unwrap_or_else(|| panic!("no point: {}", out.method));
    let m = f("x^2 + y^2 + z^2 < 1 and (x - 1)^2 + (y - 1)^2 + (z - 1)^2 < 1");
    assert_eq!(point_holds(&m, &pt), Some(true), "{pt:?}");
    let out = qe_with(s, &answers_opts());
    assert_eq!(out.result, Formula::True);
    assert!(out.method.contains("virtual substitution"), "{}", out.method);
    assert!(!out.answers.is_empty(), "answers asked for, none given: {}", out.method);
    // False: every cell is tried, by CAD too.
    let out = qe("ex x, y, z: x^2 + y^2 + z^2 < 1 and (x - 1)^2 + (y - 1)^2 + (z - 1)^2 < 1 and (x - 3/2)^2 + (y - 2)^2 + z^2 < 1");
    assert_eq!(out.result, Formula::False);
    assert!(out.point.is_none());
    // A closed matrix (non-strict atoms) under ex is not decided on sectors: the pipeline.
    let out = qe("ex x, y: x^2 + y^2 <= 1 and x + y >= 1");
    assert_eq!(out.result, Formula::True);
    assert!(!out.method.starts_with("cylindrical algebraic decomposition"), "{}", out.method);
}
