//! Real algebraic numbers against independent checks: refined enclosures, Sturm counts of the
//! query polynomial on the enclosure, exact rational comparisons, brute-force simplest
//! rationals.

mod common;

use common::{cases, Gen};
use qeplan::algebraic::Real;
use qeplan::arith::{Int, Interval, Rat, Sign};
use qeplan::budget::Budget;
use qeplan::poly::{UPoly, ZPoly};
use qeplan::roots::isolate;
use qeplan::roots::sturm::Sturm;
use std::cmp::Ordering;

fn up(c: &[i64]) -> UPoly {
    UPoly::from_i64s(c)
}
fn zp(c: &[i64]) -> ZPoly {
    ZPoly::from_i64s(c)
}
fn r(n: i64) -> Rat {
    Rat::from_i64(n)
}
fn q(n: i64, d: i64) -> Rat {
    Rat::frac(n, d)
}
fn sqrt(n: i64) -> Real {
    Real::sqrt_of_rat(&r(n)).expect("non-negative")
}
fn roots(p: &UPoly) -> Vec<(Real, u32)> {
    Real::roots_of(p, &Budget::unlimited()).expect("unlimited")
}
/// Exact comparison (Real has no `Ord`: comparisons take a budget).
fn cmp(a: &Real, b: &Real) -> Ordering {
    a.cmp_budgeted(b, &Budget::unlimited()).expect("unlimited")
}
fn same(a: &Real, b: &Real) -> bool {
    cmp(a, b) == Ordering::Equal
}
fn lt(a: &Real, b: &Real) -> bool {
    cmp(a, b) == Ordering::Less
}
fn tiny(k: i64) -> Rat {
    Rat::one().mul_pow2(-k)
}

// ---------------------------------------------------------------------------------------------
// Exact tables

#[test]
fn constructors_table() {
    assert_eq!(Real::from_rat(q(3, 4)).as_rat(), Some(&q(3, 4)));
    assert_eq!(Real::zero().as_rat(), Some(&r(0)));
    // Linear factor: rational.
    assert_eq!(Real::from_root(&zp(&[-1, 3]), r(0), r(1)).as_rat(), Some(&q(1, 3)));
    // lo == hi at a root.
    assert_eq!(Real::from_root(&zp(&[-4, 0, 1]), r(2), r(2)).as_rat(), Some(&r(2)));
    // Not square-free, not primitive: (2x^2 - 4)^2.
    let p = ZPoly::from_i64s(&[-4, 0, 2]).mul(&ZPoly::from_i64s(&[-4, 0, 2]));
    let a = Real::from_root(&p, r(1), r(2));
    assert!(a.is_valid() && a.as_rat().is_none());
    assert_eq!(a.defining_poly(), Some(&zp(&[-2, 0, 1])));
    assert!(same(&a, &sqrt(2)));
    // Ends that are roots: (x - 1)(x - 2)(x^2 - 3) on (1, 2).
    let p = zp(&[-1, 1]).mul(&zp(&[-2, 1])).mul(&zp(&[-3, 0, 1]));
    let b = Real::from_root(&p, r(1), r(2));
    assert!(b.is_valid());
    assert!(same(&b, &sqrt(3)));
    let (lo, hi) = b.enclosure();
    assert!(lo > r(1) && hi < r(2));
    // A rational root hidden in a cubic: (3x - 1)(x^2 - 2) on (0, 1).
    assert_eq!(Real::from_root(&zp(&[2, -6, -1, 3]), r(0), r(1)).as_rat(), Some(&q(1, 3)));
    // Checked construction.
    let p = zp(&[-2, 0, 1]);
    assert!(Real::try_from_root(&p, r(-2), r(2)).is_none(), "two roots");
    assert!(Real::try_from_root(&p, r(2), r(3)).is_none(), "no root");
    assert!(Real::try_from_root(&ZPoly::zero(), r(0), r(1)).is_none());
    assert!(Real::try_from_root(&p, r(1), r(0)).is_none());
    assert!(same(&Real::try_from_root(&p, r(0), r(2)).expect("one root"), &sqrt(2)));
    assert!(same(&Real::try_from_root(&zp(&[-4, 0, 1]), r(2), r(2)).expect("a root"), &Real::from_i64(2)));
    // sqrt
    assert_eq!(Real::sqrt_of_rat(&q(9, 4)).expect("ok").as_rat(), Some(&q(3, 2)));
    assert!(Real::sqrt_of_rat(&r(-1)).is_none());
    assert_eq!(Real::sqrt_of_rat(&r(0)).expect("ok").as_rat(), Some(&r(0)));
    assert!(sqrt(2).is_valid() && sqrt(2).defining_poly().is_some());
}

#[test]
fn roots_of_table() {
    assert!(roots(&up(&[3])).is_empty());
    let w: UPoly = (1..=20).fold(UPoly::one(), |a, k| &a * &up(&[-k, 1]));
    let rs = roots(&w);
    assert_eq!(rs.len(), 20);
    assert!(rs.iter().enumerate().all(|(i, (x, m))| x.as_rat() == Some(&r(i as i64 + 1)) && *m == 1));
    // x^2 (x^2 - 2)^3 (x + 1/2)
    let p = &(&up(&[0, 0, 1]) * &up(&[-2, 0, 1]).pow(3)) * &UPoly::new(vec![q(1, 2), r(1)]);
    let rs = roots(&p);
    let shown: Vec<(String, u32)> = rs.iter().map(|(x, m)| (x.to_decimal(4), *m)).collect();
    let want = [("-1.4142", 3), ("-0.5", 1), ("0", 2), ("1.4142", 3)];
    assert_eq!(shown, want.iter().map(|(s, m)| (s.to_string(), *m)).collect::<Vec<_>>());
    for (x, _) in &rs {
        assert!(x.is_valid());
        assert_eq!(x.sign_of(&p), Sign::Zero);
    }
    // Each irrational root is defined by its square-free factor.
    assert_eq!(rs[0].0.defining_poly(), Some(&zp(&[-2, 0, 1])));
}

#[test]
fn order_table() {
    let s2 = sqrt(2);
    let s3 = sqrt(3);
    assert!(lt(&s2, &s3) && same(&s2, &s2.clone()));
    assert_eq!(cmp(&s3, &s2), Ordering::Greater);
    assert_eq!(cmp(&s2, &s2), Ordering::Equal);
    assert!(lt(&s2.neg(), &Real::zero()) && lt(&s2.neg(), &s2));
    assert!(same(&s2.neg().neg(), &s2));
    assert!(lt(&Real::from_rat(q(141421, 100000)), &s2) && lt(&s2, &Real::from_rat(q(141422, 100000))));
    // The same number from different polynomials and intervals.
    let p = zp(&[-2, 0, 1]).mul(&zp(&[-3, 0, 1])).mul(&zp(&[1, 1])); // (x^2-2)(x^2-3)(x+1)
    let a = Real::from_root(&p, q(13, 10), q(3, 2));
    let b = Real::from_root(&zp(&[-2, 0, 1]), r(0), r(8));
    assert!(same(&a, &b));
    assert!(same(&b, &a));
    // sqrt2 as a root of x^4 - 4 on a wide interval vs sqrt2 on a narrow one.
    let c = Real::from_root(&zp(&[-4, 0, 0, 0, 1]), r(0), r(100));
    s2.refine_to(&tiny(50));
    assert!(same(&c, &s2));
    // Two roots of the same polynomial.
    let rs = roots(&up(&[-2, 0, 1]));
    assert!(lt(&rs[0].0, &rs[1].0));
    assert!(same(&rs[1].0, &s2));
    // A rational hiding in a root representation compares as that rational.
    assert!(same(&Real::from_root(&zp(&[-1, 0, 4]), r(0), r(1)), &Real::from_rat(q(1, 2))));
    // cmp_rat refines, and landing on the root makes it rational... only if it is rational;
    // sqrt 2 never does.
    assert_eq!(s3.cmp_rat(&r(2)), Ordering::Less);
    assert_eq!(s3.cmp_rat(&q(17, 10)), Ordering::Greater);
    assert!(s3.is_valid());
    // Very close distinct numbers: sqrt(2) and sqrt(2 + 10^-30).
    let eps = Rat::new(Int::one(), Int::from(10).pow(30));
    let close = Real::sqrt_of_rat(&(r(2) + eps)).expect("positive");
    assert!(lt(&sqrt(2), &close));
}

#[test]
fn sign_table() {
    let s2 = sqrt(2);
    let cases: Vec<(UPoly, Sign)> = vec![
        (UPoly::zero(), Sign::Zero),
        (up(&[-5]), Sign::Negative),
        (up(&[-2, 0, 1]), Sign::Zero),
        (up(&[2, 0, -1]), Sign::Zero),
        (up(&[0, -4, 0, 2]), Sign::Zero),
        (&up(&[-2, 0, 1]).pow(2) * &up(&[7, 1]), Sign::Zero),
        (up(&[-3, 2]), Sign::Negative),
        (up(&[0, 1]), Sign::Positive),
        (up(&[-1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1]), Sign::Positive),
        // 10^9 x - 1414213562 (just below sqrt 2) and the next integer (just above)
        (UPoly::from_i64s(&[-1_414_213_562, 1_000_000_000]), Sign::Positive),
        (UPoly::from_i64s(&[-1_414_213_563, 1_000_000_000]), Sign::Negative),
        (UPoly::new(vec![q(-2, 9), r(0), q(1, 9)]), Sign::Zero),
    ];
    for (p, want) in &cases {
        assert_eq!(s2.sign_of(p), *want, "sign of {p} at sqrt 2");
        assert_eq!(s2.neg().sign_of(&p.compose(&up(&[0, -1]))), *want, "sign at -sqrt 2");
    }
    assert_eq!(Real::from_rat(q(1, 2)).sign_of(&up(&[-1, 2])), Sign::Zero);
    assert_eq!(s2.sign(), Sign::Positive);
    assert_eq!(s2.neg().sign(), Sign::Negative);
    assert_eq!(Real::zero().sign(), Sign::Zero);
    // Mignotte-close roots: the two roots of x^20 - 2(50x - 1)^2 near 1/50.
    let m = &UPoly::monomial(r(1), 20) - &up(&[-1, 50]).pow(2).scale(&r(2));
    let rs = roots(&m);
    let near: Vec<&Real> = rs.iter().map(|(x, _)| x).filter(|x| x.cmp_rat(&q(1, 40)) == Ordering::Less && x.sign() == Sign::Positive).collect();
    assert_eq!(near.len(), 2);
    assert_eq!(near[0].sign_of(&up(&[-1, 50])), Sign::Negative);
    assert_eq!(near[1].sign_of(&up(&[-1, 50])), Sign::Positive);
    assert!(lt(near[0], near[1]));
    assert!(Real::simplest_between(near[0], near[1]) == q(1, 50));
}

#[test]
fn simplest_between_table() {
    let s2 = sqrt(2);
    let s3 = sqrt(3);
    let cases: Vec<(Real, Real, Rat)> = vec![
        (s2.clone(), s3.clone(), q(3, 2)),
        (s2.neg(), s2.clone(), r(0)),
        (s3.neg(), s2.neg(), q(-3, 2)),
        (s2.clone(), Real::from_rat(q(3, 2)), q(10, 7)),
        (Real::from_i64(1), s2.clone(), q(4, 3)),
        (Real::from_i64(1), Real::from_i64(2), q(3, 2)),
        (Real::from_i64(0), Real::from_i64(5), r(1)),
        (Real::from_i64(-5), Real::from_i64(5), r(0)),
        (s2.clone(), Real::from_i64(5), r(2)),
        (Real::from_rat(q(7, 5)), s2.clone(), q(24, 17)),
    ];
    for (a, b, want) in &cases {
        assert_eq!(&Real::simplest_between(a, b), want, "simplest in ({a}, {b})");
    }
}

#[test]
#[should_panic(expected = "needs a root")]
fn from_root_refuses_an_interval_without_a_sign_change() {
    // (x^2 - 1)(x^2 - 4) has no root in (13/10, 3/2).
    let _ = Real::from_root(&zp(&[4, 0, -5, 0, 1]), q(13, 10), q(3, 2));
}

#[test]
#[should_panic(expected = "a < b")]
fn simplest_between_needs_order() {
    let _ = Real::simplest_between(&sqrt(3), &sqrt(2));
}

#[test]
fn decimal_and_display_table() {
    let s2 = sqrt(2);
    assert_eq!(s2.to_decimal(0), "1");
    assert_eq!(s2.to_decimal(10), "1.4142135624");
    assert_eq!(s2.to_decimal(30), "1.41421356237309504880168872421");
    assert_eq!(s2.neg().to_decimal(3), "-1.414");
    assert_eq!(Real::from_rat(q(3, 4)).to_decimal(5), "0.75");
    assert_eq!(Real::from_rat(q(1, 3)).to_decimal(5), "0.33333");
    assert_eq!(Real::from_rat(q(2, 3)).to_decimal(2), "0.67");
    // sqrt(0.0004 + tiny) = 0.02000...: rounds to 0.02 at 4 digits.
    let x = Real::sqrt_of_rat(&(q(4, 10000) + tiny(200))).expect("positive");
    assert_eq!(x.to_decimal(4), "0.02");
    assert_eq!(Real::from_rat(q(3, 4)).to_string(), "3/4");
    assert_eq!(Real::from_i64(-2).to_string(), "-2");
    let shown = sqrt(2).to_string();
    assert!(shown.starts_with("root(x^2 - 2, (") && shown.ends_with("))"), "{shown}");
    assert!((s2.to_f64_approx() - std::f64::consts::SQRT_2).abs() < 1e-15);
    assert_eq!(Real::from_rat(q(1, 4)).to_f64_approx(), 0.25);
    let big = Real::sqrt_of_rat(&Rat::from_int(Int::from(10).pow(40) * Int::from(2))).expect("positive");
    assert!((big.to_f64_approx() / 1.4142135623730951e20 - 1.0).abs() < 1e-14);
}

#[test]
fn budgets_are_respected() {
    let a = Real::from_root(&zp(&[-2, 0, 1]), r(0), r(1024));
    let e = a.sign_of_budgeted(&UPoly::from_i64s(&[-1_414_213_562, 1_000_000_000]), &Budget::new(10)).expect_err("tiny budget");
    assert!(e.stage == "algebraic number" || e.stage == "polynomial gcd", "{e}");
    let b = Real::from_root(&zp(&[-2, 0, 1]), r(0), r(1024));
    assert!(a.cmp_budgeted(&b, &Budget::new(1)).is_err() || a.cmp_budgeted(&b, &Budget::unlimited()) == Ok(Ordering::Equal));
    assert!(a.refine_budgeted(&tiny(100), &Budget::new(5)).is_err());
}

// ---------------------------------------------------------------------------------------------
// Property tests

/// Random real algebraic numbers: roots of random polynomials (often rational), with the
/// polynomial they came from.
fn gen_reals(g: &mut Gen, count: usize) -> Vec<(Real, UPoly)> {
    let mut out = Vec::new();
    while out.len() < count {
        let p = &g.upoly(5) * &if g.chance(1, 2) { up(&[-(g.range(1, 7)), 0, 1]) } else { g.upoly(3) };
        if p.is_zero() {
            continue;
        }
        for (x, _) in roots(&p) {
            out.push((x, p.clone()));
        }
    }
    out
}

/// Refine a copy and return its enclosure.
fn refined(x: &Real, k: i64) -> (Rat, Rat) {
    let y = x.clone();
    y.refine_to(&tiny(k));
    y.enclosure()
}

#[test]
fn prop_roots_of_agree_with_isolation() {
    let mut g = Gen::new("prop_roots_of_agree_with_isolation", 31);
    for case in 0..cases(200) {
        let p = &g.upoly(7) * &g.upoly(3);
        if p.is_zero() {
            continue;
        }
        let rs = roots(&p);
        let ivs = isolate(&p, &Budget::unlimited()).expect("unlimited");
        assert_eq!(rs.len(), ivs.len(), "case {case}");
        for ((x, m), iv) in rs.iter().zip(&ivs) {
            assert!(x.is_valid(), "case {case}: {x}");
            assert_eq!(*m, iv.multiplicity);
            if let Some(v) = iv.exact() {
                assert_eq!(x.as_rat(), Some(v));
            } else {
                assert_eq!(x.enclosure(), (iv.lo.clone(), iv.hi.clone()));
                assert!(x.as_rat().is_none(), "case {case}: an interval root is irrational");
            }
            assert_eq!(x.sign_of(&p), Sign::Zero, "case {case}: {x} is a root of {p}");
            if *m == 1 {
                assert_ne!(x.sign_of(&p.derivative()), Sign::Zero, "case {case}: simple root");
            }
        }
        for w in rs.windows(2) {
            assert!(lt(&w[0].0, &w[1].0), "case {case}: increasing");
        }
    }
}

#[test]
fn prop_sign_vs_refinement() {
    let mut g = Gen::new("prop_sign_vs_refinement", 32);
    let xs = gen_reals(&mut g, cases(150));
    for (case, (x, p)) in xs.iter().enumerate() {
        // Queries: random, or sharing a factor with the number's polynomial.
        let query = if g.chance(1, 3) {
            let d = p.square_free_decomposition();
            let f = &g.pick(&d).0;
            &g.upoly(3) * f
        } else {
            g.upoly(6)
        };
        let s = x.sign_of(&query);
        if let Some(v) = x.as_rat() {
            assert_eq!(s, query.sign_at(v), "case {case}");
            continue;
        }
        let y = x.clone();
        if s == Sign::Zero {
            // query vanishes on every enclosure, however small.
            y.refine_to(&tiny(120));
            let (lo, hi) = y.enclosure();
            assert!(!query.is_zero());
            assert!(Sturm::new(&query).count_distinct_in(&Interval::open(lo, hi)) >= 1, "case {case}: {query} at {x}");
        } else {
            // query keeps one sign on a small enough enclosure, and it is s.
            let mut k = 8;
            loop {
                y.refine_to(&tiny(k));
                let (lo, hi) = y.enclosure();
                if Sturm::new(&query).count_distinct_in(&Interval::closed(lo.clone(), hi.clone())) == 0 {
                    assert_eq!(query.sign_at(&Rat::midpoint(&lo, &hi)), s, "case {case}: {query} at {x}");
                    assert_eq!(query.sign_at(&lo), s);
                    assert_eq!(query.sign_at(&hi), s);
                    break;
                }
                k += 8;
                assert!(k < 2000, "case {case}: {query} keeps a root near {x}");
            }
        }
    }
}

#[test]
fn prop_order_vs_enclosures() {
    let mut g = Gen::new("prop_order_vs_enclosures", 33);
    let xs = gen_reals(&mut g, cases(120));
    for case in 0..xs.len() {
        let (a, pa) = &xs[case];
        let (b, pb) = &xs[g.below(xs.len() as u64) as usize];
        let o = cmp(a, b);
        assert_eq!(cmp(b, a), o.reverse(), "case {case}: antisymmetry");
        let (la, ha) = refined(a, 200);
        let (lb, hb) = refined(b, 200);
        match o {
            Ordering::Less => assert!(la <= hb && (ha <= lb || la < lb), "case {case}: {a} < {b}"),
            Ordering::Greater => assert!(lb <= ha && (hb <= la || lb < la), "case {case}: {a} > {b}"),
            Ordering::Equal => {
                assert!(la <= hb && lb <= ha, "case {case}: equal numbers overlap");
                // a is a root of b's polynomial and vice versa.
                assert_eq!(a.sign_of(pb), Sign::Zero, "case {case}");
                assert_eq!(b.sign_of(pa), Sign::Zero, "case {case}");
            }
        }
        if ha < lb {
            assert_eq!(o, Ordering::Less);
        }
        if hb < la {
            assert_eq!(o, Ordering::Greater);
        }
        // Against rationals in and around the enclosure.
        for t in [la.clone(), ha.clone(), Rat::midpoint(&la, &ha), g.rat()] {
            let c = a.cmp_rat(&t);
            let (l2, h2) = refined(a, 300);
            match c {
                Ordering::Less => assert!(l2 < t),
                Ordering::Greater => assert!(h2 > t),
                Ordering::Equal => assert!(a.as_rat() == Some(&t)),
            }
        }
    }
    // Sorting agrees with pairwise comparisons (transitivity on the sample).
    let mut sorted: Vec<Real> = xs.iter().map(|(x, _)| x.clone()).collect();
    sorted.sort_by(cmp);
    for w in sorted.windows(2) {
        assert!(cmp(&w[0], &w[1]) != Ordering::Greater);
    }
}

#[test]
fn prop_equal_numbers_from_other_polynomials() {
    let mut g = Gen::new("prop_equal_numbers_from_other_polynomials", 34);
    let xs = gen_reals(&mut g, cases(80));
    for (case, (x, p)) in xs.iter().enumerate() {
        if x.as_rat().is_some() {
            continue;
        }
        // Same number: a root of p * extra on an enclosure shrunk to isolate it.
        let extra = &g.upoly(4) * &up(&[-(g.range(1, 9)), 0, 1]);
        if extra.is_zero() {
            continue;
        }
        let big = &(&p.square_free_part() * &extra);
        let (_, bz) = big.to_primitive_z();
        let s = Sturm::new(big);
        let y = x.clone();
        let mut k = 4;
        loop {
            y.refine_to(&tiny(k));
            let (lo, hi) = y.enclosure();
            if s.count_distinct_in(&Interval::open(lo.clone(), hi.clone())) == 1 {
                let other = Real::from_root(&bz, lo, hi);
                assert!(other.is_valid());
                assert!(same(&other, x), "case {case}");
                assert_eq!(cmp(x, &other), Ordering::Equal);
                break;
            }
            k += 4;
        }
    }
}

#[test]
fn prop_simplest_between() {
    let mut g = Gen::new("prop_simplest_between", 35);
    let xs = gen_reals(&mut g, cases(120));
    for case in 0..xs.len() {
        let a = &xs[case].0;
        let b = &xs[g.below(xs.len() as u64) as usize].0;
        let (a, b) = match cmp(a, b) {
            Ordering::Less => (a, b),
            Ordering::Greater => (b, a),
            Ordering::Equal => continue,
        };
        let s = Real::simplest_between(a, b);
        assert_eq!(a.cmp_rat(&s), Ordering::Less, "case {case}: {a} < {s}");
        assert_eq!(b.cmp_rat(&s), Ordering::Greater, "case {case}: {s} < {b}");
        if s.is_zero() {
            continue;
        }
        // Brute force on the side of 0 the interval lies: for each denominator d up to s's,
        // the lattice point k/d nearest 0 inside (a, b) is the first one past the near end.
        let (a, b, s) = if s.is_positive() { (a.clone(), b.clone(), s) } else { (b.neg(), a.neg(), -s) };
        let den = s.denom().to_i64().unwrap_or(i64::MAX);
        if den > 500 {
            continue;
        }
        let (la, _) = refined(&a, 30);
        for d in 1..=den {
            let mut k = (&la * &Rat::from_i64(d)).floor();
            let t = loop {
                let t = Rat::new(k.clone(), Int::from(d));
                if a.cmp_rat(&t) == Ordering::Less {
                    break t;
                }
                k += Int::one();
            };
            if b.cmp_rat(&t) == Ordering::Greater {
                let simpler = d < den || t.numer() < s.numer();
                assert!(!simpler, "case {case}: {t} is simpler than {s} in ({a}, {b})");
            }
        }
    }
}

#[test]
fn prop_decimal_is_correctly_rounded() {
    let mut g = Gen::new("prop_decimal_is_correctly_rounded", 36);
    let xs = gen_reals(&mut g, cases(100));
    for (case, (x, _)) in xs.iter().enumerate() {
        let digits = g.below(25) as usize;
        let text = x.to_decimal(digits);
        let v = Rat::parse(&text).expect("a decimal");
        let half = Rat::new(Int::one(), Int::from(10).pow(digits as u32)).mul_pow2(-1);
        assert_ne!(x.cmp_rat(&(&v - &half)), Ordering::Less, "case {case}: {text} vs {x}");
        assert_ne!(x.cmp_rat(&(&v + &half)), Ordering::Greater, "case {case}: {text} vs {x}");
        let f = x.to_f64_approx();
        let (lo, hi) = refined(x, 80);
        assert!((f - lo.to_f64_approx()).abs() <= 1e-12 * (1.0 + f.abs()) && (f - hi.to_f64_approx()).abs() <= 1e-12 * (1.0 + f.abs()));
    }
}

// ---------------------------------------------------------------------------------------------
// Regressions

/// Symptom: `Rat::simplest_between(-1/3, 0)` returned 0, which is outside the open interval.
/// Cause: dashu 0.6's `simplest_in` treats an upper end of 0 as a sign change.
/// Fix: `Rat::simplest_between` reflects `(lo, 0)` onto `(0, -lo)`.
#[test]
fn regression_rat_simplest_between_negative_to_zero() {
    assert_eq!(Rat::simplest_between(&q(-1, 3), &r(0)), q(-1, 4));
    assert_eq!(Rat::simplest_between(&q(-7, 2), &r(0)), r(-1));
    assert_eq!(Real::simplest_between(&sqrt(2).neg(), &Real::zero()), r(-1));
}

/// Symptom: `Real::simplest_between(0, b)` with an irrational `b` near 1e-37 never returned.
/// Cause: candidates from the outer enclosure were excluded one denominator at a time.
/// Fix: a Stern–Brocot descent with exponential search over runs (O(log denominator) steps).
#[test]
fn regression_simplest_between_tiny_number_terminates() {
    let tiny_root = Real::sqrt_of_rat(&Rat::new(Int::from(2), Int::from(10).pow(74))).expect("positive");
    let s = Real::simplest_between(&Real::zero(), &tiny_root);
    assert_eq!(s.numer(), Int::one());
    assert_eq!(tiny_root.cmp_rat(&s), Ordering::Greater);
    let huge = Real::sqrt_of_rat(&Rat::from_int(Int::from(10).pow(80) * Int::from(3))).expect("positive");
    assert_eq!(Real::simplest_between(&Real::from_i64(5), &huge), r(6));
}

/// Symptom: `to_f64_approx` of sqrt(2 * 10^40) gave 8.7e21.
/// Cause: the target width was computed once from the first, very wide enclosure.
/// Fix: refine until the width is 2^-60 relative to the current enclosure.
#[test]
fn regression_to_f64_approx_of_large_number() {
    let big = Real::sqrt_of_rat(&Rat::from_int(Int::from(10).pow(40) * Int::from(2))).expect("positive");
    assert!((big.to_f64_approx() / 1.4142135623730951e20 - 1.0).abs() < 1e-14);
}
