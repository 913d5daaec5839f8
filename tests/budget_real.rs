//! The budget of real algebraic numbers, root refinement and the planner's big numbers
//! (issue 9): each input that once ran seconds or minutes past its budget stops with
//! `budget_exceeded` naming the stage, having charged no more than the budget; and budgeted
//! comparisons agree with an exact oracle. Tests assert outcomes and steps, never wall time.

mod common;

use common::{cases, Gen};
use qeplan::algebraic::Real;
use qeplan::arith::{Int, Rat};
use qeplan::budget::{Budget, BudgetExceeded};
use qeplan::logic::parse_formula;
use qeplan::motion::model::Problem;
use qeplan::poly::{UPoly, ZPoly};
use qeplan::qe::decide_closed;
use qeplan::roots::{isolate, refine};
use qeplan::Error;
use std::cmp::Ordering;

fn budget_stage(e: &Error) -> &'static str {
    match e {
        Error::Budget(b) => b.stage,
        other => panic!("expected budget_exceeded, got {other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// Regressions

/// Symptom: `qe --budget 200000` on sqrt(2) against sqrt(2 + 10^-3000) ran 5.6 s, charging
/// 1,734 steps. Cause: `Ord for Real` refined with an unlimited budget. Fix: no `Ord`; every
/// comparison takes the budget and each bisection is charged by the bits it evaluates at.
#[test]
fn close_square_roots_compare_under_the_budget() {
    let f = parse_formula("ex x: x^2 - 2 > 0 and 10^3000*x^2 - (2*10^3000+1) < 0 and x > 0", &Budget::unlimited()).expect("parses");
    for limit in [200_000u64, 2_000_000] {
        let b = Budget::new(limit);
        let e = decide_closed(&f, &b).expect_err("the numbers are 10^-3000 apart: far beyond this budget");
        assert_eq!(budget_stage(&e), "algebraic number");
        assert!(b.spent() <= limit, "spent {} of {limit}", b.spent());
    }
    // The same comparison directly: Less, or the budget error, never more steps than given.
    let s2 = Real::sqrt_of_rat(&Rat::from_i64(2)).expect("positive");
    let eps = Rat::new(Int::one(), Int::from(10).pow(3000));
    let close = Real::sqrt_of_rat(&(Rat::from_i64(2) + eps)).expect("positive");
    let b = Budget::new(100_000);
    assert!(s2.cmp_budgeted(&close, &b).is_err());
    assert!(b.spent() <= 100_000);
    // Far enough apart, the same pair of representations compares within a small budget.
    let eps = Rat::new(Int::one(), Int::from(10).pow(30));
    let close = Real::sqrt_of_rat(&(Rat::from_i64(2) + eps)).expect("positive");
    let b = Budget::new(100_000);
    assert_eq!(s2.cmp_budgeted(&close, &b), Ok(Ordering::Less));
}

fn first_primes(n: usize) -> Vec<i64> {
    let mut ps: Vec<i64> = Vec::new();
    let mut k = 2;
    while ps.len() < n {
        if ps.iter().all(|p| k % p != 0) {
            ps.push(k);
        }
        k += 1;
    }
    ps
}

/// Symptom: `roots --digits 1000` on the product of `x^2 - p` over the first 60 primes ran
/// 74 s before its budget error. Cause: a bisection was charged one step per coefficient,
/// whatever the precision. Fix: each evaluation is charged degree × bits × precision.
#[test]
fn refinement_to_1000_digits_is_charged_by_bits() {
    let mut p = UPoly::from_i64s(&[1]);
    for q in first_primes(60) {
        p = &p * &UPoly::from_i64s(&[-q, 0, 1]);
    }
    let (_, z) = p.to_primitive_z();
    let width = Rat::new(Int::one(), Int::from(10).pow(1002));
    for limit in [100_000u64, 1_000_000, 10_000_000] {
        let b = Budget::new(limit);
        let out: Result<(), BudgetExceeded> = (|| {
            for iv in isolate(&p, &b)? {
                refine(&z, &iv, &width, &b)?;
            }
            Ok(())
        })();
        let e = out.expect_err("120 roots to 1000 digits need far more");
        assert_eq!(e.stage, "root isolation");
        assert!(b.spent() <= limit, "spent {} of {limit}", b.spent());
    }
    // The same through the API: the error names the stage.
    let req = qeplan::api::RootsRequest { poly: format!("{p}"), digits: Some(1000), budget: Some(1_000_000) };
    let e = qeplan::api::roots(&req).expect_err("over budget");
    assert!(format!("{e:?}").contains("budget"), "{e:?}");
}

/// A few digits of the same polynomial's roots fit a modest budget, and are right.
#[test]
fn refinement_of_a_few_digits_fits() {
    let mut p = UPoly::from_i64s(&[1]);
    for q in first_primes(10) {
        p = &p * &UPoly::from_i64s(&[-q, 0, 1]);
    }
    let b = Budget::new(2_000_000);
    let rs = Real::roots_of(&p, &b).expect("fits");
    assert_eq!(rs.len(), 20);
    let top = rs[19].0.to_decimal_budgeted(10, &b).expect("fits");
    assert_eq!(top, "5.3851648071"); // sqrt(29)
    assert!(b.spent() <= 2_000_000);
}

fn scene_with_durations(exp: usize) -> serde_json::Value {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/scenes/figure3-waypoint.json")).expect("scene");
    let mut v: serde_json::Value = serde_json::from_str(&text).expect("json");
    let t = format!("1{}", "0".repeat(exp));
    v["durations"] = serde_json::json!([t.clone(), t]);
    v
}

/// Symptom: a plan with fixed durations of 10^3200 took 6.4 s at any budget, 10^5000 more
/// than 30 s. Cause: the certificate isolates roots of polynomials whose coefficients have
/// tens of thousands of bits (the path scaled by 1/T), and isolation and refinement charged by
/// coefficient count. Fix: Descartes' transforms and bisections charged by bits.
#[test]
fn huge_durations_stop_within_the_budget() {
    for exp in [3200usize, 5000] {
        for limit in [100_000u64, 1_000_000] {
            let b = Budget::new(limit);
            let p = Problem::from_json(&scene_with_durations(exp), &b).expect("a valid problem");
            let e = qeplan::motion::plan::plan(&p, &b).expect_err("over budget");
            let stage = budget_stage(&e);
            assert!(["planning", "root isolation", "algebraic number", "polynomial gcd", "sign evaluation", "verification", "substitution"].contains(&stage), "stage {stage}");
            assert!(b.spent() <= limit, "10^{exp} at {limit}: spent {}", b.spent());
        }
    }
}

/// Small fixed durations still plan (the charges are not so coarse that ordinary work fails).
#[test]
fn ordinary_fixed_durations_plan() {
    let b = Budget::new(Budget::DEFAULT_STEPS);
    let mut v = scene_with_durations(0);
    v["durations"] = serde_json::json!(["10", "10"]);
    let p = Problem::from_json(&v, &b).expect("valid");
    let out = qeplan::motion::plan::plan(&p, &b).expect("fits the default budget");
    assert_eq!(out.feasible, Some(true), "{}", out.reason);
}

// ---------------------------------------------------------------------------------------------
// Properties: budgeted comparisons against an exact oracle

/// A number `s * sqrt(r)` (`s` in {-1, 0, 1}, `r >= 0` rational) and several representations
/// of it as a root of different polynomials (not all square-free or primitive).
struct Sample {
    sign: i32,
    square: Rat,
    reps: Vec<Real>,
}

/// Exact oracle: compare `s1 sqrt(r1)` with `s2 sqrt(r2)` by signs and squares.
fn oracle(a: &Sample, b: &Sample) -> Ordering {
    let key = |x: &Sample| x.sign;
    match key(a).cmp(&key(b)) {
        Ordering::Equal => {}
        o => return o,
    }
    let o = a.square.cmp(&b.square);
    if a.sign < 0 {
        o.reverse()
    } else {
        o
    }
}

fn zpoly_of(u: &UPoly) -> ZPoly {
    u.to_primitive_z().1
}

/// Degenerate-biased: small squares, perfect squares (rational roots), zero, equal values
/// from different squares' forms (8/4 = 2), extra factors that share or do not share roots,
/// and numbers very close to each other.
fn sample(g: &mut Gen) -> Sample {
    let sign = *g.pick(&[-1, 1, 1, 1, 0]);
    if sign == 0 {
        return Sample { sign: 0, square: Rat::zero(), reps: vec![Real::zero(), Real::from_root(&ZPoly::from_i64s(&[0, 1, 1]), Rat::frac(-1, 2), Rat::frac(1, 2))] };
    }
    let square = match g.below(4) {
        0 => Rat::from_i64(*g.pick(&[1, 2, 3, 4, 8, 9])),
        1 => Rat::frac(g.range(1, 30), g.range(1, 5)),
        2 => Rat::from_i64(2) + Rat::new(Int::one(), Int::from(10).pow(g.range(3, 40) as u32)),
        _ => Rat::frac(g.range(1, 200), g.range(1, 50)),
    };
    let (n, d) = (square.numer(), square.denom());
    // d x^2 - n, times some multiplier k (not primitive), squared, or times another factor.
    let base = UPoly::new(vec![Rat::from_int(-n.clone()), Rat::zero(), Rat::from_int(d.clone())]);
    let root = Real::sqrt_of_rat(&square).expect("non-negative");
    let x = if sign < 0 { root.neg() } else { root };
    let (lo0, hi0) = x.enclosure();
    let (lo, hi) = if lo0 == hi0 { (lo0.clone() - Rat::frac(1, 1000), hi0.clone() + Rat::frac(1, 1000)) } else { (lo0, hi0) };
    let mut reps = vec![x.clone()];
    let other_forms = [
        base.scale(&Rat::from_i64(g.range(2, 7))),
        base.pow(2),
        &base * &UPoly::from_i64s(&[-(g.range(50, 90)), 1]),
        &base * &UPoly::from_i64s(&[-1000, 0, 1]),
    ];
    for u in &other_forms {
        // Shrink the interval until it isolates the root among the factor's roots.
        let y = x.clone();
        let mut w = Rat::frac(1, 4);
        let rep = loop {
            let (a, b) = if y.as_rat().is_some() { (lo.clone(), hi.clone()) } else { y.enclosure() };
            if let Some(r) = Real::try_from_root(&zpoly_of(u), a, b) {
                break r;
            }
            y.refine_to(&w);
            w = w.mul_pow2(-2);
        };
        reps.push(rep);
    }
    Sample { sign, square, reps }
}

#[test]
fn prop_budgeted_comparisons_agree_with_the_oracle() {
    let mut g = Gen::new("prop_budgeted_comparisons_agree_with_the_oracle", 91);
    let xs: Vec<Sample> = (0..cases(40)).map(|_| sample(&mut g)).collect();
    for case in 0..cases(300) {
        let a = &xs[g.below(xs.len() as u64) as usize];
        let b = &xs[g.below(xs.len() as u64) as usize];
        let ra = g.pick(&a.reps).clone();
        let rb = g.pick(&b.reps).clone();
        let want = oracle(a, b);
        let limit = *g.pick(&[50u64, 500, 5_000, 50_000, 5_000_000]);
        let bud = Budget::new(limit);
        match ra.cmp_budgeted(&rb, &bud) {
            Ok(o) => assert_eq!(o, want, "case {case}: {ra} vs {rb}"),
            Err(e) => assert!(limit < 5_000_000, "case {case}: {ra} vs {rb} ran out at {limit} ({e})"),
        }
        assert!(bud.spent() <= limit, "case {case}: spent {} of {limit}", bud.spent());
        // Antisymmetry with an ample budget.
        let big = Budget::new(50_000_000);
        assert_eq!(rb.cmp_budgeted(&ra, &big), Ok(want.reverse()), "case {case}");
    }
}

#[test]
fn prop_equal_numbers_from_different_polynomials() {
    let mut g = Gen::new("prop_equal_numbers_from_different_polynomials", 92);
    for case in 0..cases(60) {
        let s = sample(&mut g);
        for i in 0..s.reps.len() {
            for j in 0..s.reps.len() {
                let b = Budget::new(5_000_000);
                assert_eq!(s.reps[i].cmp_budgeted(&s.reps[j], &b), Ok(Ordering::Equal), "case {case}: {} vs {}", s.reps[i], s.reps[j]);
            }
        }
    }
}

#[test]
fn prop_sort_dedup_matches_the_oracle() {
    let mut g = Gen::new("prop_sort_dedup_matches_the_oracle", 93);
    for case in 0..cases(30) {
        let xs: Vec<Sample> = (0..g.range(1, 12)).map(|_| sample(&mut g)).collect();
        let mut pool: Vec<(usize, Real)> = Vec::new();
        for (i, s) in xs.iter().enumerate() {
            for _ in 0..g.range(1, 3) {
                pool.push((i, g.pick(&s.reps).clone()));
            }
        }
        let b = Budget::new(50_000_000);
        let sorted = Real::sort_dedup_budgeted(pool.iter().map(|(_, r)| r.clone()).collect(), &b).expect("fits");
        // Distinct values by the oracle.
        let mut distinct: Vec<usize> = Vec::new();
        for (i, _) in &pool {
            if !distinct.iter().any(|&j| oracle(&xs[j], &xs[*i]) == Ordering::Equal) {
                distinct.push(*i);
            }
        }
        distinct.sort_by(|&i, &j| oracle(&xs[i], &xs[j]));
        assert_eq!(sorted.len(), distinct.len(), "case {case}");
        for (k, r) in sorted.iter().enumerate() {
            let s = &xs[distinct[k]];
            let r2 = g.pick(&s.reps).clone();
            assert_eq!(r.cmp_budgeted(&r2, &b), Ok(Ordering::Equal), "case {case}: position {k}");
        }
        // simplest_between on neighbours lies strictly between them.
        for w in sorted.windows(2) {
            let q = Real::simplest_between_budgeted(&w[0], &w[1], &b).expect("fits");
            assert_eq!(w[0].cmp_rat_budgeted(&q, &b), Ok(Ordering::Less));
            assert_eq!(w[1].cmp_rat_budgeted(&q, &b), Ok(Ordering::Greater));
        }
    }
}
