//! Real root isolation against independent oracles: Sturm sequences (a different algorithm),
//! exact evaluation at the reported points and ends, planted roots, and derivative gcds for
//! multiplicities.

mod common;

use common::{cases, Gen};
use qeplan::arith::{Bound, Int, Interval, Rat, Sign};
use qeplan::budget::Budget;
use qeplan::poly::{UPoly, ZPoly};
use qeplan::roots::bounds::{cauchy_bound, fujiwara_bound_log2, positive_root_bound_log2};
use qeplan::roots::sturm::Sturm;
use qeplan::roots::{isolate, isolate_in, isolate_zpoly, refine, RootInterval};

fn up(c: &[i64]) -> UPoly {
    UPoly::from_i64s(c)
}
fn r(n: i64) -> Rat {
    Rat::from_i64(n)
}
fn q(n: i64, d: i64) -> Rat {
    Rat::frac(n, d)
}
fn iso(p: &UPoly) -> Vec<RootInterval> {
    isolate(p, &Budget::unlimited()).expect("unlimited budget")
}
fn lin(root: &Rat) -> UPoly {
    UPoly::new(vec![-root, Rat::one()])
}
fn prod(ps: &[UPoly]) -> UPoly {
    ps.iter().fold(UPoly::one(), |a, p| &a * p)
}
fn wilkinson(n: i64) -> UPoly {
    prod(&(1..=n).map(|k| up(&[-k, 1])).collect::<Vec<_>>())
}
fn mignotte(n: usize, a: i64) -> UPoly {
    &UPoly::monomial(Rat::one(), n) - &up(&[-1, a]).pow(2).scale(&r(2))
}
fn random_big(g: &mut Gen, n: usize) -> UPoly {
    UPoly::new((0..=n).map(|_| Rat::from_int(Int::from(g.u64() as i64))).collect())
}

/// Check every contract of [`isolate`]'s output against Sturm and exact evaluation.
fn check_isolation(p: &UPoly, roots: &[RootInterval], ctx: &str) {
    let sturm = Sturm::new(p);
    assert_eq!(roots.len(), sturm.count_real(), "{ctx}: number of distinct real roots of {p}");
    let sq = p.square_free_part();
    let mut total_mult = 0;
    for (i, iv) in roots.iter().enumerate() {
        assert!(iv.multiplicity >= 1);
        total_mult += iv.multiplicity as usize;
        if let Some(x) = iv.exact() {
            assert!(p.eval(x).is_zero(), "{ctx}: exact root {x} of {p}");
        } else {
            assert!(iv.lo < iv.hi, "{ctx}: interval {iv}");
            assert!(!p.eval(&iv.lo).is_zero() && !p.eval(&iv.hi).is_zero(), "{ctx}: ends of {iv} are not roots");
            assert_eq!(sturm.count_distinct_in(&Interval::open(iv.lo.clone(), iv.hi.clone())), 1, "{ctx}: {iv} isolates");
            assert_ne!(sq.sign_at(&iv.lo), sq.sign_at(&iv.hi), "{ctx}: sign change over {iv}");
            // Ends are dyadic.
            assert!(iv.lo.is_dyadic() && iv.hi.is_dyadic(), "{ctx}: dyadic ends {iv}");
        }
        if i + 1 < roots.len() {
            let next = &roots[i + 1];
            assert!(iv.hi <= next.lo, "{ctx}: sorted and disjoint: {iv} then {next}");
            if iv.is_exact() || next.is_exact() {
                assert!(iv.hi < next.lo || (!iv.is_exact() && !next.is_exact()), "{ctx}: an exact root is not an end");
            }
        }
        check_multiplicity(p, iv, ctx);
    }
    assert!(total_mult <= p.degree().unwrap_or(0));
    // Real roots counted with multiplicity: the roots of gcd(p, p', ..., p^(k)) are those of
    // multiplicity > k, so the distinct counts over k add up to the total.
    let (mut g, mut d, mut with_mult) = (p.clone(), p.clone(), 0);
    loop {
        g = g.gcd(&d);
        if g.degree().unwrap_or(0) == 0 {
            break;
        }
        with_mult += Sturm::new(&g).count_real();
        d = d.derivative();
    }
    assert_eq!(total_mult, with_mult, "{ctx}: multiplicities of {p}");
}

/// The multiplicity `m` of a root: `p^(k)` vanishes there for `k < m`, `p^(m)` does not.
/// Decided by Sturm counts of `gcd(p, p^(k))` on the isolating set.
fn check_multiplicity(p: &UPoly, iv: &RootInterval, ctx: &str) {
    let set = if iv.is_exact() { Interval::closed(iv.lo.clone(), iv.hi.clone()) } else { Interval::open(iv.lo.clone(), iv.hi.clone()) };
    let mut d = p.clone();
    for k in 0..=iv.multiplicity {
        let g = p.gcd(&d);
        let vanishes = g.degree().unwrap_or(0) > 0 && Sturm::new(&g).count_distinct_in(&set) == 1;
        assert_eq!(vanishes, k < iv.multiplicity, "{ctx}: derivative {k} at {iv} of {p}");
        d = d.derivative();
    }
}

// ---------------------------------------------------------------------------------------------
// Exact tables, degenerate cases first

#[test]
#[should_panic(expected = "non-zero polynomial")]
fn zero_polynomial_is_refused() {
    let _ = iso(&UPoly::zero());
}

#[test]
fn constants_have_no_roots() {
    assert!(iso(&up(&[5])).is_empty());
    assert!(iso(&UPoly::constant(q(-1, 3))).is_empty());
}

fn exact(x: Rat, m: u32) -> RootInterval {
    RootInterval { lo: x.clone(), hi: x, multiplicity: m }
}

#[test]
fn exact_root_table() {
    let x = up(&[0, 1]);
    let cases: Vec<(UPoly, Vec<RootInterval>)> = vec![
        (x.clone(), vec![exact(r(0), 1)]),
        (x.pow(7), vec![exact(r(0), 7)]),
        (up(&[3, 2]), vec![exact(q(-3, 2), 1)]),
        (UPoly::new(vec![q(1, 3), r(1)]), vec![exact(q(-1, 3), 1)]),
        (&up(&[-1, 1]).pow(2) * &up(&[1, 1]).pow(3), vec![exact(r(-1), 3), exact(r(1), 2)]),
        (up(&[-1, 0, 1]), vec![exact(r(-1), 1), exact(r(1), 1)]),
        (up(&[-1, 0, 4]), vec![exact(q(-1, 2), 1), exact(q(1, 2), 1)]),
        (up(&[1, 0, 1]), vec![]),
        (&up(&[1, 0, 1]).pow(3) * &x.pow(2), vec![exact(r(0), 2)]),
        // x^3 - x: a cubic square-free factor with rational roots only
        (up(&[0, -1, 0, 1]), vec![exact(r(-1), 1), exact(r(0), 1), exact(r(1), 1)]),
        // (3x - 1)(5x + 2)(7x - 3), one square-free factor of degree 3
        (prod(&[up(&[-1, 3]), up(&[2, 5]), up(&[-3, 7])]), vec![exact(q(-2, 5), 1), exact(q(1, 3), 1), exact(q(3, 7), 1)]),
    ];
    for (p, want) in &cases {
        let got = iso(p);
        assert_eq!(&got, want, "roots of {p}");
        check_isolation(p, &got, "table");
    }
}

#[test]
fn irrational_and_mixed_table() {
    // (x^2 - 2) x^3 (x - 1/2)^2 (x + 1/4) (x^3 - 3)(3x - 1)
    let parts = [up(&[-2, 0, 1]), up(&[0, 1]).pow(3), lin(&q(1, 2)).pow(2), lin(&q(-1, 4)), up(&[-3, 0, 0, 1]), up(&[-1, 3])];
    let p = prod(&parts);
    let got = iso(&p);
    check_isolation(&p, &got, "mixed");
    let exacts: Vec<(Rat, u32)> = got.iter().filter_map(|iv| iv.exact().map(|x| (x.clone(), iv.multiplicity))).collect();
    assert_eq!(exacts, vec![(q(-1, 4), 1), (r(0), 3), (q(1, 3), 1), (q(1, 2), 2)]);
    assert_eq!(got.len(), 7);
    // Roots at the ends of natural bisection intervals: 0, 1, 1/2, 2^k.
    let p = prod(&[up(&[0, 1]), up(&[-1, 1]), up(&[-1, 2]), up(&[-64, 1]), up(&[-5, 0, 1])]);
    let got = iso(&p);
    check_isolation(&p, &got, "ends");
    assert_eq!(got.iter().filter(|iv| iv.is_exact()).count(), 4);
}

#[test]
fn wilkinson_20() {
    let p = wilkinson(20);
    let got = iso(&p);
    let want: Vec<RootInterval> = (1..=20).map(|k| exact(r(k), 1)).collect();
    assert_eq!(got, want);
    // W20 - 2^-23 x^19 (Wilkinson's perturbation): ten real roots, all irrational intervals.
    let pert = &p - &UPoly::monomial(Rat::one().mul_pow2(-23), 19);
    let got = iso(&pert);
    check_isolation(&pert, &got, "perturbed W20");
    assert_eq!(got.len(), 10);
    // Squared: multiplicity 2 everywhere.
    let sq = iso(&wilkinson(12).pow(2));
    assert!(sq.iter().all(|iv| iv.is_exact() && iv.multiplicity == 2) && sq.len() == 12);
}

#[test]
fn mignotte_close_roots() {
    for (n, a) in [(6, 10), (10, 10), (20, 50), (21, 50), (30, 100)] {
        let p = mignotte(n, a);
        let got = iso(&p);
        check_isolation(&p, &got, &format!("mignotte n={n} a={a}"));
        // Two roots within a^-(n+2)/2 of 1/a, on either side.
        let near: Vec<&RootInterval> = got.iter().filter(|iv| iv.lo >= q(1, a) - q(1, a * a) && iv.hi <= q(1, a) + q(1, a * a)).collect();
        assert_eq!(near.len(), 2, "mignotte n={n} a={a}: {got:?}");
    }
}

#[test]
fn huge_coefficients() {
    let big = Rat::from_int(Int::one().shl(100));
    let big3 = Rat::from_int(Int::from(3).pow(50));
    // (x - 2^100)(x + 3^50)(x^2 - 10^40 - 1)(x - 1/2^90)
    let c = Rat::from_int(Int::from(10).pow(40) + Int::one());
    let p = prod(&[lin(&big), lin(&-big3.clone()), UPoly::new(vec![-c, r(0), r(1)]), lin(&Rat::one().mul_pow2(-90))]);
    let got = iso(&p);
    check_isolation(&p, &got, "huge");
    assert_eq!(got.len(), 5);
    assert_eq!(got[0].exact(), Some(&-big3));
    assert_eq!(got[4].exact(), Some(&big));
    assert_eq!(got[2].exact(), Some(&Rat::one().mul_pow2(-90)));
}

#[test]
fn chebyshev_all_roots_real() {
    // T_0 = 1, T_1 = x, T_(n+1) = 2x T_n - T_(n-1)
    let (mut a, mut b) = (UPoly::one(), up(&[0, 1]));
    for _ in 1..40 {
        let c = &(&up(&[0, 2]) * &b) - &a;
        a = b;
        b = c;
    }
    let got = iso(&b);
    assert_eq!(got.len(), 40);
    check_isolation(&b, &got, "T40");
    assert_eq!(Sturm::new(&b).count_distinct_in(&Interval::open(r(-1), r(1))), 40);
}

#[test]
fn bounds_table() {
    let p = ZPoly::from_i64s(&[-6, 1, 2]);
    assert_eq!(cauchy_bound(&p), r(4));
    assert_eq!(cauchy_bound(&ZPoly::from_i64s(&[3])), r(0));
    assert_eq!(fujiwara_bound_log2(&ZPoly::from_i64s(&[0, 0, 1])), None);
    assert_eq!(positive_root_bound_log2(&ZPoly::from_i64s(&[1, 2, 3])), None);
    let mut g = Gen::new("bounds_table", 3);
    for _ in 0..cases(200) {
        let p = g.upoly(8);
        if p.degree().unwrap_or(0) == 0 {
            continue;
        }
        let (_, z) = p.to_primitive_z();
        let s = Sturm::new(&p);
        let n = s.count_real();
        let cb = cauchy_bound(&z);
        assert_eq!(s.count_distinct_in(&Interval::open(-cb.clone(), cb.clone())), n, "cauchy {cb} for {p}");
        if let Some(k) = fujiwara_bound_log2(&z) {
            let b = Rat::one().mul_pow2(k);
            assert_eq!(s.count_distinct_in(&Interval::open(-b.clone(), b)), n, "fujiwara 2^{k} for {p}");
        }
        let positive = s.count_distinct_in(&Interval::new(Bound::Open(r(0)), Bound::Unbounded));
        match positive_root_bound_log2(&z) {
            Some(k) => assert_eq!(s.count_distinct_in(&Interval::open(r(0), Rat::one().mul_pow2(k))), positive, "positive 2^{k} for {p}"),
            None => assert_eq!(positive, 0, "no positive roots of {p}"),
        }
    }
}

#[test]
fn sturm_interval_kinds() {
    // roots -1, 0, 1 and 2 (double)
    let p = prod(&[up(&[0, -1, 0, 1]), up(&[-2, 1]).pow(2)]);
    let s = Sturm::new(&p);
    assert_eq!(s.count_real(), 4);
    let cases: Vec<(Interval<Rat>, usize)> = vec![
        (Interval::whole(), 4),
        (Interval::closed(r(-1), r(1)), 3),
        (Interval::open(r(-1), r(1)), 1),
        (Interval::new(Bound::Closed(r(-1)), Bound::Open(r(1))), 2),
        (Interval::new(Bound::Open(r(-1)), Bound::Closed(r(1))), 2),
        (Interval::new(Bound::Unbounded, Bound::Open(r(0))), 1),
        (Interval::new(Bound::Unbounded, Bound::Closed(r(0))), 2),
        (Interval::new(Bound::Open(r(1)), Bound::Unbounded), 1),
        (Interval::new(Bound::Closed(r(1)), Bound::Unbounded), 2),
        (Interval::closed(r(2), r(2)), 1),
        (Interval::closed(r(3), r(2)), 0),
        (Interval::open(r(2), r(2)), 0),
        (Interval::closed(q(1, 2), q(3, 2)), 1),
    ];
    for (iv, n) in &cases {
        assert_eq!(s.count_distinct_in(iv), *n, "count in {iv}");
    }
    assert_eq!(Sturm::new(&up(&[3])).count_real(), 0);
}

#[test]
fn refine_table() {
    let p = ZPoly::from_i64s(&[-2, 0, 1]);
    let iv = RootInterval { lo: r(1), hi: r(2), multiplicity: 1 };
    let w = Rat::one().mul_pow2(-60);
    let out = refine(&p, &iv, &w, &Budget::unlimited()).expect("unlimited");
    assert!(out.width() <= w && &out.lo * &out.lo < r(2) && &out.hi * &out.hi > r(2));
    // Hitting the root exactly: 2x - 1 on (0, 1).
    let p = ZPoly::from_i64s(&[-1, 2]);
    let iv = RootInterval { lo: r(0), hi: r(1), multiplicity: 3 };
    assert_eq!(refine(&p, &iv, &q(1, 8), &Budget::unlimited()).expect("unlimited"), exact(q(1, 2), 3));
    // Non-dyadic ends.
    let p = ZPoly::from_i64s(&[-2, 0, 1]);
    let iv = RootInterval { lo: q(4, 3), hi: q(3, 2), multiplicity: 1 };
    let out = refine(&p, &iv, &q(1, 1000), &Budget::unlimited()).expect("unlimited");
    assert!(out.lo >= q(4, 3) && out.hi <= q(3, 2) && out.width() <= q(1, 1000));
}

#[test]
fn isolate_in_table() {
    let p = prod(&[up(&[0, -1, 0, 1]), up(&[-2, 0, 1])]); // -sqrt2, -1, 0, 1, sqrt2
    let b = Budget::unlimited();
    assert_eq!(isolate_in(&p, &r(-1), &r(1), &b).expect("ok").len(), 3);
    assert_eq!(isolate_in(&p, &q(1, 2), &r(2), &b).expect("ok").len(), 2);
    assert_eq!(isolate_in(&p, &q(-3, 2), &q(-1, 2), &b).expect("ok").len(), 2);
    assert_eq!(isolate_in(&p, &r(2), &r(1), &b).expect("ok").len(), 0);
    let got = isolate_in(&p, &q(7, 5), &q(3, 2), &b).expect("ok");
    assert_eq!(got.len(), 1);
    assert!(got[0].lo >= q(7, 5) && got[0].hi <= q(3, 2));
    assert_eq!(isolate_zpoly(&ZPoly::from_i64s(&[-4, 0, 1]), &b).expect("ok"), vec![exact(r(-2), 1), exact(r(2), 1)]);
}

#[test]
fn budget_is_respected() {
    let p = wilkinson(20);
    let e = isolate(&p, &Budget::new(50)).expect_err("a tiny budget runs out");
    assert!(e.stage == "root isolation" || e.stage == "polynomial gcd", "{e}");
    let b = Budget::new(10_000_000);
    isolate(&p, &b).expect("enough");
    assert!(b.spent() > 0);
}

// ---------------------------------------------------------------------------------------------
// Property tests

#[test]
fn prop_isolation_vs_sturm() {
    let mut g = Gen::new("prop_isolation_vs_sturm", 21);
    for case in 0..cases(400) {
        let p = &g.upoly(8) * &g.upoly(4);
        if p.is_zero() {
            continue;
        }
        let got = iso(&p);
        check_isolation(&p, &got, &format!("case {case}"));
    }
}

#[test]
fn prop_counts_on_random_intervals() {
    let mut g = Gen::new("prop_counts_on_random_intervals", 22);
    for case in 0..cases(300) {
        let p = g.upoly(9);
        if p.is_zero() {
            continue;
        }
        let s = Sturm::new(&p);
        let (a, b) = (g.rat(), g.rat());
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        let got = isolate_in(&p, &lo, &hi, &Budget::unlimited()).expect("unlimited");
        assert_eq!(got.len(), s.count_distinct_in(&Interval::closed(lo.clone(), hi.clone())), "case {case}: {p} on [{lo}, {hi}]");
        for iv in &got {
            assert!(iv.lo >= lo && iv.hi <= hi, "case {case}: {iv} inside [{lo}, {hi}]");
            if !iv.is_exact() {
                assert_eq!(s.count_distinct_in(&Interval::open(iv.lo.clone(), iv.hi.clone())), 1);
                assert!(!p.eval(&iv.lo).is_zero() && !p.eval(&iv.hi).is_zero());
            }
        }
        // Half-open and unbounded kinds agree with the closed count and the exact ends.
        let at_lo = usize::from(p.eval(&lo).is_zero());
        let at_hi = usize::from(p.eval(&hi).is_zero() && lo != hi);
        let ho = s.count_distinct_in(&Interval::new(Bound::Open(lo.clone()), Bound::Closed(hi.clone())));
        assert_eq!(ho + at_lo, got.len(), "case {case}");
        let below = s.count_distinct_in(&Interval::new(Bound::Unbounded, Bound::Open(lo.clone())));
        let above = s.count_distinct_in(&Interval::new(Bound::Open(hi.clone()), Bound::Unbounded));
        if lo != hi {
            assert_eq!(below + got.len() + above, s.count_real(), "case {case}");
            let _ = at_hi;
        }
    }
}

#[test]
fn prop_planted_rational_roots_are_exact() {
    let mut g = Gen::new("prop_planted_rational_roots_are_exact", 23);
    for case in 0..cases(200) {
        let k = g.below(4) as usize + 1;
        let roots: Vec<(Rat, u32)> = (0..k).map(|_| (g.rat(), g.below(3) as u32 + 1)).collect();
        let mut p = g.upoly(5);
        if p.is_zero() {
            p = UPoly::one();
        }
        for (x, m) in &roots {
            p = &p * &lin(x).pow(*m);
        }
        let got = iso(&p);
        check_isolation(&p, &got, &format!("case {case}"));
        for (x, m) in &roots {
            let hit = got.iter().find(|iv| iv.exact() == Some(x));
            let hit = hit.unwrap_or_else(|| panic!("case {case}: planted root {x} of {p} is exact: {got:?}"));
            assert!(hit.multiplicity >= *m);
        }
    }
}

#[test]
fn prop_dyadic_roots_are_exact() {
    // Planted dyadic roots inside an irreducible-looking cofactor with no rational roots.
    let mut g = Gen::new("prop_dyadic_roots_are_exact", 24);
    for case in 0..cases(150) {
        let k = g.below(3) as usize + 1;
        let roots: Vec<Rat> = (0..k).map(|_| Rat::from_i64(g.range(-40, 40)).mul_pow2(-(g.below(6) as i64))).collect();
        let mut p = &up(&[-2, 0, 0, 1]) * &up(&[-7, 0, 3]); // (x^3 - 2)(3x^2 - 7)
        for x in &roots {
            p = &p * &lin(x);
        }
        let got = iso(&p);
        check_isolation(&p, &got, &format!("case {case}"));
        for x in &roots {
            assert!(got.iter().any(|iv| iv.exact() == Some(x)), "case {case}: {x} exact in {got:?}");
        }
    }
}

#[test]
fn prop_refine_keeps_isolating() {
    let mut g = Gen::new("prop_refine_keeps_isolating", 25);
    for case in 0..cases(150) {
        let p = g.upoly(7);
        if p.is_zero() {
            continue;
        }
        let sq = p.square_free_part();
        let (_, z) = sq.to_primitive_z();
        let s = Sturm::new(&p);
        let w = Rat::one().mul_pow2(-(g.below(40) as i64));
        for iv in iso(&p) {
            let out = refine(&z, &iv, &w, &Budget::unlimited()).expect("unlimited");
            assert_eq!(out.multiplicity, iv.multiplicity);
            assert!(out.lo >= iv.lo && out.hi <= iv.hi, "case {case}");
            if let Some(x) = out.exact() {
                assert!(p.eval(x).is_zero());
            } else {
                assert!(out.width() <= w, "case {case}");
                assert_eq!(s.count_distinct_in(&Interval::open(out.lo.clone(), out.hi.clone())), 1, "case {case}");
                assert_ne!(z.sign_at(&out.lo), Sign::Zero);
            }
        }
    }
}

#[test]
fn random_degree_50_64_bit_vs_sturm() {
    let mut g = Gen::new("random_degree_50_64_bit_vs_sturm", 26);
    for case in 0..cases(6) {
        let p = random_big(&mut g, 50);
        let got = iso(&p);
        check_isolation(&p, &got, &format!("case {case}"));
    }
}

#[test]
#[ignore = "slow in debug builds: Sturm sequences of degree 200 with 64-bit coefficients"]
fn random_degree_200_64_bit_vs_sturm() {
    let mut g = Gen::new("random_degree_200_64_bit_vs_sturm", 27);
    for case in 0..cases(2) {
        let p = random_big(&mut g, 200);
        let got = iso(&p);
        let s = Sturm::new(&p);
        assert_eq!(got.len(), s.count_real(), "case {case}");
        for iv in &got {
            assert_eq!(s.count_distinct_in(&Interval::open(iv.lo.clone(), iv.hi.clone())), 1);
        }
    }
}

/// `api::roots` refines each root against its own square-free factor and takes the decimals
/// from the isolating interval when both ends round alike; the independent path builds the
/// algebraic number from the whole square-free part and rounds that. They must print the same
/// digits (and the same intervals as `isolate`), also for repeated factors, rational roots
/// found by the lattice search, and roots whose digits end on a rounding boundary (x = 1/8 at
/// 2 digits: 0.13; 5x - 1 at 1 digit).
#[test]
fn prop_api_digits_match_algebraic_numbers() {
    use qeplan::algebraic::Real;
    use qeplan::api::{roots, RootsRequest};
    let mut g = Gen::new("prop_api_digits_match_algebraic_numbers", 23);
    let mut polys: Vec<UPoly> = vec![up(&[-1, 8]), up(&[-1, 5]), prod(&[up(&[-1, 8]), up(&[-2, 0, 1]), up(&[-2, 0, 1])]), up(&[-3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 4])];
    for _ in 0..cases(200) {
        let p = &g.upoly(8) * &g.upoly(4);
        if !p.is_zero() {
            polys.push(p);
        }
    }
    for (case, p) in polys.iter().enumerate() {
        let digits = [1u32, 2, 5, 20][case % 4];
        let text = p.to_string();
        let reply = roots(&RootsRequest { poly: text.clone(), digits: Some(digits), budget: None }).expect("a univariate polynomial");
        let want = iso(p);
        assert_eq!(reply.roots.len(), want.len(), "case {case}: {text}");
        let sq = p.to_primitive_z().1.square_free_part();
        for (got, iv) in reply.roots.iter().zip(&want) {
            assert_eq!(got.interval, [iv.lo.to_string(), iv.hi.to_string()], "case {case}: {text}");
            let real = if iv.is_exact() { Real::from_rat(iv.lo.clone()) } else { Real::from_root(&sq, iv.lo.clone(), iv.hi.clone()) };
            assert_eq!(got.approx, real.to_decimal(digits as usize), "case {case}: {text} at {} digits", digits);
        }
    }
}
