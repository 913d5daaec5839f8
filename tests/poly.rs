//! Polynomial algorithms: gcd, pseudo/exact division, square-free decomposition and bases,
//! resultants, discriminants, principal subresultant coefficients (univariate and multivariate).
//!
//! Oracles are independent of the code under test: Euclid over Q for gcds, a naive
//! Sylvester-matrix determinant (Gaussian elimination over Q) for resultants and subresultant
//! coefficients, specialisation at rational points for multivariate resultants.

mod common;

use common::{cases, Gen};
use qeplan::arith::{Int, Rat};
use qeplan::poly::sqfree::square_free_basis;
use qeplan::poly::{MPoly, Monomial, UPoly, Var, ZPoly};

fn up(c: &[i64]) -> UPoly {
    UPoly::from_i64s(c)
}
fn zp(c: &[i64]) -> ZPoly {
    ZPoly::from_i64s(c)
}
fn r(n: i64) -> Rat {
    Rat::from_i64(n)
}

// ---------------------------------------------------------------------------------------------
// Naive oracles

/// Monic gcd by Euclid over Q.
fn naive_gcd(a: &UPoly, b: &UPoly) -> UPoly {
    let (mut a, mut b) = (a.clone(), b.clone());
    while !b.is_zero() {
        let r = a.rem(&b);
        a = b;
        b = r;
    }
    a.monic()
}

/// Determinant by Gaussian elimination over Q.
fn det(mut m: Vec<Vec<Rat>>) -> Rat {
    let n = m.len();
    let mut d = Rat::one();
    for col in 0..n {
        let Some(piv) = (col..n).find(|&i| !m[i][col].is_zero()) else { return Rat::zero() };
        if piv != col {
            m.swap(piv, col);
            d = -d;
        }
        let p = m[col][col].clone();
        d *= &p;
        for i in col + 1..n {
            let f = &m[i][col] / &p;
            if f.is_zero() {
                continue;
            }
            let pivot_row = m[col].clone();
            for (x, y) in m[i].iter_mut().zip(pivot_row.iter()).skip(col) {
                *x -= &f * y;
            }
        }
    }
    d
}

/// psc_j(f, g) from its definition: the leading (n+m-2j) square block of the j-th Sylvester
/// matrix (m-j rows of f, n-j rows of g, columns x^(n+m-j-1) .. x^0).
fn naive_psc(f: &UPoly, g: &UPoly, j: usize) -> Rat {
    let n = f.degree().expect("non-zero");
    let m = g.degree().expect("non-zero");
    let size = n + m - 2 * j;
    let cols = n + m - j;
    let mut rows = Vec::new();
    for (p, count) in [(f, m - j), (g, n - j)] {
        for s in (0..count).rev() {
            // x^s p, as coefficients of x^(cols-1) .. x^0
            let mut row = vec![Rat::zero(); cols];
            for (k, c) in p.coeffs().iter().enumerate() {
                row[cols - 1 - (k + s)] = c.clone();
            }
            row.truncate(size);
            rows.push(row);
        }
    }
    if size == 0 {
        return Rat::one();
    }
    det(rows)
}

fn naive_resultant(f: &UPoly, g: &UPoly) -> Rat {
    if f.is_zero() || g.is_zero() {
        return Rat::zero();
    }
    naive_psc(f, g, 0)
}

fn product(fs: &[(UPoly, u32)]) -> UPoly {
    fs.iter().fold(UPoly::one(), |acc, (f, m)| &acc * &f.pow(*m))
}

// ---------------------------------------------------------------------------------------------
// Exact tables: gcd and division

#[test]
fn gcd_table() {
    let x2m1 = up(&[-1, 0, 1]);
    let table: Vec<(UPoly, UPoly, UPoly)> = vec![
        (UPoly::zero(), UPoly::zero(), UPoly::zero()),
        (UPoly::zero(), up(&[5]), UPoly::one()),
        (up(&[3]), UPoly::zero(), UPoly::one()),
        (up(&[3]), up(&[7]), UPoly::one()),
        (UPoly::zero(), up(&[2, 4]), up(&[1, 2]).monic()),
        (x2m1.clone(), up(&[1, 1]), up(&[1, 1])),
        (x2m1.clone(), up(&[2, 1]), UPoly::one()),
        (x2m1.clone(), x2m1.clone(), x2m1.clone()),
        (up(&[0, 0, 0, 1]), up(&[0, 0, 1, 1]), up(&[0, 0, 1])),
        (up(&[1, 0, 1]), up(&[0, 1]), UPoly::one()),
        // (x-1)^3 and (x-1)^2 (x+2)
        (up(&[-1, 3, -3, 1]), up(&[2, -3, 0, 1]), up(&[1, -2, 1])),
    ];
    for (a, b, g) in &table {
        assert_eq!(&a.gcd(b), g, "gcd({a}, {b})");
        assert_eq!(&b.gcd(a), g, "gcd({b}, {a})");
    }
    // Rational coefficients: gcd(x^2 - 1/4, 2x - 1) = x - 1/2.
    let a = UPoly::new(vec![Rat::frac(-1, 4), r(0), r(1)]);
    assert_eq!(a.gcd(&up(&[-1, 2])), UPoly::new(vec![Rat::frac(-1, 2), r(1)]));
}

#[test]
fn zpoly_gcd_is_primitive_with_positive_lc() {
    assert_eq!(zp(&[0, 6]).gcd(&zp(&[0, 4])), zp(&[0, 1]));
    assert_eq!(zp(&[2, -2]).gcd(&zp(&[-4, 4])), zp(&[-1, 1]));
    assert_eq!(zp(&[6, 4]).gcd(&ZPoly::zero()), zp(&[3, 2]));
    assert_eq!(zp(&[-6, -4]).gcd(&ZPoly::zero()), zp(&[3, 2]));
    assert_eq!(ZPoly::zero().gcd(&ZPoly::zero()), ZPoly::zero());
}

#[test]
fn gcd_huge_coefficients() {
    // (x - 2^200)(x + 3) and (x - 2^200)(x - 5) share x - 2^200.
    let big = Int::one().shl(200);
    let lin = ZPoly::new(vec![-big.clone(), Int::one()]);
    let a = lin.mul(&zp(&[3, 1]));
    let b = lin.mul(&zp(&[-5, 1]));
    assert_eq!(a.gcd(&b), lin);
    // Large coprime cofactors with a large common factor.
    let c = ZPoly::new(vec![Int::from(1u64 << 62) * Int::from(12345), Int::from(-7), Int::from(1u64 << 40)]);
    let a = c.mul(&ZPoly::new(vec![big.clone(), Int::from(3)]));
    let b = c.mul(&c).mul(&zp(&[1, 0, 1]));
    assert_eq!(a.gcd(&b), c.primitive());
}

#[test]
fn pseudo_and_exact_division_table() {
    let a = zp(&[1, 2, 3, 4]); // 4x^3 + 3x^2 + 2x + 1
    let d = zp(&[1, 2]); // 2x + 1
    let (q, rem) = a.pseudo_div(&d);
    // lc(d)^(3-1+1) a = q d + r
    let lhs = a.mul(&zp(&[8]));
    let rhs = q.mul(&d);
    let sum: Vec<Int> = (0..4).map(|k| rhs.coeffs().get(k).cloned().unwrap_or_default() + rem.coeffs().get(k).cloned().unwrap_or_default()).collect();
    assert_eq!(ZPoly::new(sum), lhs);
    assert!(rem.degree().unwrap_or(0) < 1);
    assert_eq!(a.pseudo_rem(&d), rem);
    // deg a < deg d: (0, a)
    assert_eq!(d.pseudo_div(&a), (ZPoly::zero(), d.clone()));
    // exact division
    assert_eq!(zp(&[-1, 0, 1]).div_exact(&zp(&[1, 1])), Some(zp(&[-1, 1])));
    assert_eq!(zp(&[-1, 0, 1]).div_exact(&zp(&[2, 2])), None, "not over Z");
    assert_eq!(zp(&[-1, 0, 1]).div_exact(&ZPoly::zero()), None);
    assert_eq!(ZPoly::zero().div_exact(&zp(&[1, 1])), Some(ZPoly::zero()));
    assert_eq!(zp(&[1, 1]).div_exact(&zp(&[-1, 0, 1])), None);
}

#[test]
fn gcd_ext_bezout() {
    let a = up(&[-1, 0, 1]);
    let b = up(&[-2, 1, 1]); // (x+2)(x-1)
    let (g, s, t) = a.gcd_ext(&b);
    assert_eq!(g, up(&[-1, 1]));
    assert_eq!(&(&s * &a) + &(&t * &b), g);
    assert_eq!(UPoly::zero().gcd_ext(&UPoly::zero()).0, UPoly::zero());
}

// ---------------------------------------------------------------------------------------------
// Exact tables: square-free decomposition and bases

#[test]
fn square_free_table() {
    let x = up(&[0, 1]);
    let cases: Vec<(UPoly, Vec<(UPoly, u32)>)> = vec![
        (UPoly::zero(), vec![]),
        (up(&[7]), vec![]),
        (up(&[0, 3]), vec![(x.clone(), 1)]),
        (x.pow(5), vec![(x.clone(), 5)]),
        (up(&[-1, 0, 1]), vec![(up(&[-1, 0, 1]), 1)]),
        // 3 (x-1)^2 (x+1)^3 x^5
        (
            &(&up(&[3]) * &up(&[-1, 1]).pow(2)) * &(&up(&[1, 1]).pow(3) * &x.pow(5)),
            vec![(up(&[-1, 1]), 2), (up(&[1, 1]), 3), (x.clone(), 5)],
        ),
        // (x^2+1)^2 (x - 1/2)
        (&up(&[1, 0, 1]).pow(2) * &UPoly::new(vec![Rat::frac(-1, 2), r(1)]), vec![(UPoly::new(vec![Rat::frac(-1, 2), r(1)]), 1), (up(&[1, 0, 1]), 2)]),
    ];
    for (p, want) in &cases {
        let got = p.square_free_decomposition();
        assert_eq!(&got, want, "decomposition of {p}");
        if !p.is_zero() && p.degree() != Some(0) {
            assert_eq!(product(&got).scale(&p.lc()), *p);
        }
    }
    assert_eq!(x.pow(4).square_free_part(), x);
    assert_eq!(up(&[5]).square_free_part(), UPoly::one());
    assert_eq!(UPoly::zero().square_free_part(), UPoly::zero());
    assert_eq!(zp(&[0, 0, -4]).square_free_part(), zp(&[0, 1]));
    assert_eq!(zp(&[0, 0, -4]).square_free_decomposition(), vec![(zp(&[0, 1]), 2)]);
}

#[test]
fn square_free_basis_table() {
    assert!(square_free_basis(&[]).is_empty());
    assert!(square_free_basis(&[UPoly::zero(), up(&[3])]).is_empty());
    let b = square_free_basis(&[up(&[0, 0, 1]), up(&[0, 1]), up(&[-1, 0, 1])]);
    assert_eq!(b, vec![up(&[0, 1]), up(&[-1, 0, 1])]);
    let b = square_free_basis(&[up(&[-1, 0, 1]), up(&[1, 1]).pow(3), up(&[-1, 1])]);
    assert_eq!(b, vec![up(&[1, 1]), up(&[-1, 1])]);
}

// ---------------------------------------------------------------------------------------------
// Exact tables: resultants, discriminants, subresultant coefficients

#[test]
fn resultant_table() {
    let cases: Vec<(UPoly, UPoly, Rat)> = vec![
        (UPoly::zero(), up(&[1, 1]), r(0)),
        (up(&[1, 1]), UPoly::zero(), r(0)),
        (up(&[3]), up(&[5]), r(1)),
        (up(&[3]), up(&[1, 1, 1]), r(9)),
        (up(&[1, 1, 1]), up(&[3]), r(9)),
        (up(&[-2, 0, 1]), up(&[-1, 1]), r(-1)),
        (up(&[-1, 1]), up(&[-2, 0, 1]), r(-1)),
        (up(&[1, 0, 1]), up(&[0, 1]), r(1)),
        (up(&[0, 1]), up(&[1, 0, 1]), r(1)),
        (up(&[-1, 0, 1]), up(&[1, 1]), r(0)),
        // res(x^3, x^2 + 1) = prod over roots of x^3 of (x^2+1) = 1
        (up(&[0, 0, 0, 1]), up(&[1, 0, 1]), r(1)),
        // res(2x - 1, 3x + 1) = 2*1 - (-1)*3 = 5
        (up(&[-1, 2]), up(&[1, 3]), r(5)),
    ];
    for (f, g, want) in &cases {
        assert_eq!(&f.resultant(g), want, "res({f}, {g})");
        assert_eq!(&naive_resultant(f, g), want, "oracle res({f}, {g})");
    }
}

#[test]
fn discriminant_table() {
    assert_eq!(UPoly::zero().discriminant(), r(0));
    assert_eq!(up(&[4]).discriminant(), r(1));
    assert_eq!(up(&[4, 2]).discriminant(), r(1));
    // b^2 - 4ac
    assert_eq!(up(&[1, 5, 6]).discriminant(), r(25 - 24));
    assert_eq!(up(&[1, 2, 1]).discriminant(), r(0));
    // x^3 + p x + q: -4p^3 - 27q^2
    assert_eq!(up(&[1, -3, 0, 1]).discriminant(), r(-4 * -27 - 27));
    // rational: disc(x^2 - 1/4) = 1
    assert_eq!(UPoly::new(vec![Rat::frac(-1, 4), r(0), r(1)]).discriminant(), r(1));
    assert_eq!(zp(&[1, -3, 0, 1]).discriminant(), Int::from(81));
}

#[test]
fn subresultant_table() {
    // f = x^2 + 1, g = x: psc_0 = res = 1, psc_1 = lc(g)^(2-1) = 1
    assert_eq!(up(&[1, 0, 1]).subresultant_coeffs(&up(&[0, 1])), vec![r(1), r(1)]);
    // Equal degrees: psc_n = 1 (empty determinant).
    assert_eq!(up(&[1, 1]).subresultant_coeffs(&up(&[2, 1])), vec![r(1), r(1)]);
    // A common quadratic factor: psc_0 = psc_1 = 0, psc_2 != 0.
    let c = up(&[1, 0, 1]);
    let f = &c * &up(&[1, 1]);
    let g = &c * &up(&[3, 2]);
    let ps = f.subresultant_coeffs(&g);
    assert_eq!(ps.len(), 4);
    assert!(ps[0].is_zero() && ps[1].is_zero() && !ps[2].is_zero());
    for (j, p) in ps.iter().enumerate() {
        assert_eq!(p, &naive_psc(&f, &g, j), "psc_{j}");
    }
    assert!(UPoly::zero().subresultant_coeffs(&c).is_empty());
}

// ---------------------------------------------------------------------------------------------
// Property tests (seeded)

#[test]
fn prop_gcd_divides_and_cofactors_coprime() {
    let mut g = Gen::new("prop_gcd_divides_and_cofactors_coprime", 11);
    for case in 0..cases(300) {
        let common = g.upoly(3);
        let a = &g.upoly(5) * &common;
        let b = &g.upoly(5) * &common;
        let d = a.gcd(&b);
        assert_eq!(d, naive_gcd(&a, &b), "case {case}: gcd({a}, {b})");
        if d.is_zero() {
            assert!(a.is_zero() && b.is_zero());
            continue;
        }
        assert!(d.is_valid() && d.lc().is_one());
        let ca = a.div_exact(&d).expect("gcd divides a");
        let cb = b.div_exact(&d).expect("gcd divides b");
        if !(ca.is_zero() && cb.is_zero()) {
            assert_eq!(ca.gcd(&cb).degree(), Some(0), "case {case}: cofactors of {a}, {b}");
        }
        if !common.is_zero() && !a.is_zero() {
            assert!(d.div_exact(&common.monic()).is_some() || common.degree() == Some(0), "case {case}");
        }
    }
}

#[test]
fn prop_square_free_decomposition() {
    let mut g = Gen::new("prop_square_free_decomposition", 12);
    for case in 0..cases(300) {
        let p = &g.upoly(6) * &g.upoly(4).pow(g.below(3) as u32 + 1);
        let d = p.square_free_decomposition();
        if p.degree().unwrap_or(0) == 0 {
            assert!(d.is_empty());
            continue;
        }
        assert_eq!(product(&d).scale(&p.lc()), p, "case {case}: reconstruct {p}");
        for w in d.windows(2) {
            assert!(w[0].1 < w[1].1, "case {case}: multiplicities increase");
        }
        for (i, (f, _)) in d.iter().enumerate() {
            assert!(f.degree().unwrap_or(0) > 0 && f.lc().is_one());
            assert_eq!(naive_gcd(f, &f.derivative()).degree(), Some(0), "case {case}: {f} square-free");
            for (h, _) in &d[i + 1..] {
                assert_eq!(naive_gcd(f, h).degree(), Some(0), "case {case}: coprime");
            }
        }
        assert_eq!(p.square_free_part(), product(&d.iter().map(|(f, _)| (f.clone(), 1)).collect::<Vec<_>>()));
    }
}

#[test]
fn prop_square_free_basis() {
    let mut g = Gen::new("prop_square_free_basis", 13);
    for case in 0..cases(150) {
        let k = g.below(4) as usize + 1;
        let ps: Vec<UPoly> = (0..k).map(|_| g.upoly(5)).collect();
        let b = square_free_basis(&ps);
        let prod_in: UPoly = ps.iter().filter(|p| !p.is_zero()).fold(UPoly::one(), |a, p| &a * p);
        let prod_b = b.iter().fold(UPoly::one(), |a, p| &a * p);
        assert_eq!(prod_b, prod_in.square_free_part(), "case {case}: same roots");
        for (i, f) in b.iter().enumerate() {
            assert!(f.degree().unwrap_or(0) > 0 && f.lc().is_one());
            for h in &b[i + 1..] {
                assert_eq!(naive_gcd(f, h).degree(), Some(0), "case {case}: pairwise coprime");
            }
        }
    }
}

#[test]
fn prop_resultant_vs_sylvester_and_gcd() {
    let mut g = Gen::new("prop_resultant_vs_sylvester_and_gcd", 14);
    for case in 0..cases(300) {
        let f = g.upoly(6);
        let h = g.upoly(5);
        let res = f.resultant(&h);
        assert_eq!(res, naive_resultant(&f, &h), "case {case}: res({f}, {h})");
        if !f.is_zero() && !h.is_zero() && (f.degree() > Some(0) || h.degree() > Some(0)) {
            let common = f.gcd(&h).degree().unwrap_or(0) > 0;
            assert_eq!(res.is_zero(), common, "case {case}: res = 0 iff common root");
        }
        let ps = f.subresultant_coeffs(&h);
        if f.is_zero() || h.is_zero() {
            assert!(ps.is_empty());
            continue;
        }
        let k = f.degree().unwrap_or(0).min(h.degree().unwrap_or(0));
        assert_eq!(ps.len(), k + 1);
        for (j, p) in ps.iter().enumerate() {
            assert_eq!(p, &naive_psc(&f, &h, j), "case {case}: psc_{j}({f}, {h})");
        }
        // The gcd degree is the first non-zero psc.
        let gd = f.gcd(&h).degree().unwrap_or(0);
        assert_eq!(ps.iter().position(|p| !p.is_zero()), Some(gd), "case {case}");
    }
}

#[test]
fn prop_discriminant_vs_resultant() {
    let mut g = Gen::new("prop_discriminant_vs_resultant", 15);
    for case in 0..cases(300) {
        let f = g.upoly(7);
        let Some(n) = f.degree() else { continue };
        if n == 0 {
            continue;
        }
        let d = f.discriminant();
        let sign = if (n * (n - 1) / 2) % 2 == 1 { r(-1) } else { r(1) };
        assert_eq!(d, sign * naive_resultant(&f, &f.derivative()) / f.lc(), "case {case}: disc({f})");
        assert_eq!(d.is_zero(), f.square_free_part() != f.monic(), "case {case}: disc = 0 iff repeated root");
    }
}

// ---------------------------------------------------------------------------------------------
// Multivariate

fn gen_mpoly(g: &mut Gen, vars: &[Var], terms: usize, max_exp: u32) -> MPoly {
    let mut p = MPoly::zero();
    for _ in 0..terms {
        let pairs: Vec<(Var, u32)> = vars.iter().map(|&v| (v, g.below(max_exp as u64 + 1) as u32)).collect();
        let c = Rat::from_i64(g.range(-5, 5));
        p = &p + &MPoly::term(c, Monomial::from_pairs(&pairs));
    }
    p
}

fn vars3() -> [Var; 3] {
    [Var::new("x"), Var::new("y"), Var::new("z")]
}

#[test]
fn mpoly_tables() {
    let [x, y, _] = vars3();
    let (px, py) = (MPoly::var(x), MPoly::var(y));
    let one = MPoly::one();
    // gcd tables
    assert_eq!(MPoly::zero().gcd(&MPoly::zero()), MPoly::zero());
    assert_eq!(MPoly::constant(r(5)).gcd(&px), one);
    assert_eq!(px.scale(&r(-3)).gcd(&MPoly::zero()), px);
    let a = &(&px * &px) - &(&py * &py);
    let b = &(&px * &py) + &(&py * &py);
    assert_eq!(a.gcd(&b), &px + &py);
    assert_eq!(a.gcd(&a.scale(&Rat::frac(-2, 7))), &(&px * &px) - &(&py * &py));
    // content and primitive part in x of 2xy + 2y^2 = 2y (x + y)
    let p = &(&px * &py).scale(&r(2)) + &(&py * &py).scale(&r(2));
    assert_eq!(p.content_in(x), py);
    assert_eq!(p.primitive_in(x), (&px + &py).scale(&r(2)));
    assert_eq!(&p.content_in(x) * &p.primitive_in(x), p);
    // pseudo-division in x by y x + 1: y^2 x^2 = (y x - 1)(y x + 1) + 1
    let d = &(&py * &px) + &one;
    let (q, rem, e) = (&px * &px).pseudo_div(&d, x);
    assert_eq!(e, 2);
    assert_eq!(&(&q * &d) + &rem, &(&py * &py) * &(&px * &px));
    assert_eq!(rem.degree_in(x), 0);
    // resultant and discriminant
    let circle = &(&(&px * &px) + &(&py * &py)) - &one;
    assert_eq!(circle.resultant(&(&py - &px), y).to_string(), "2*x^2 - 1");
    assert_eq!(circle.discriminant(y).to_string(), "-4*x^2 + 4");
    assert_eq!(circle.discriminant(Var::new("w")), one);
    assert_eq!(MPoly::zero().discriminant(x), MPoly::zero());
    let ps = circle.subresultant_coeffs(&circle.derivative(y), y);
    assert_eq!(ps.len(), 2);
    // square-free part
    let sq = &(&px - &py).pow(3) * &(&px + &one).pow(2);
    assert_eq!(sq.square_free_part(), (&(&px - &py) * &(&px + &one)).canonical_associate());
}

#[test]
fn prop_mpoly_gcd() {
    let mut g = Gen::new("prop_mpoly_gcd", 16);
    let vs = vars3();
    for case in 0..cases(60) {
        let nv = g.below(3) as usize + 1;
        let vars = &vs[..nv];
        let c = gen_mpoly(&mut g, vars, 2, 1);
        let a = &gen_mpoly(&mut g, vars, 3, 2) * &c;
        let b = &gen_mpoly(&mut g, vars, 3, 2) * &c;
        let d = a.gcd(&b);
        assert!(d.is_valid());
        assert_eq!(d, d.canonical_associate());
        if d.is_zero() {
            assert!(a.is_zero() && b.is_zero());
            continue;
        }
        let ca = a.exact_div(&d).unwrap_or_else(|| panic!("case {case}: gcd {d} divides {a}"));
        let cb = b.exact_div(&d).unwrap_or_else(|| panic!("case {case}: gcd {d} divides {b}"));
        assert_eq!(&ca * &d, a);
        if !(ca.is_zero() && cb.is_zero()) {
            assert_eq!(ca.gcd(&cb).as_constant().map(|k| k.is_one()), Some(true), "case {case}: cofactors {ca}, {cb}");
        }
        if !a.is_zero() && !c.is_zero() {
            assert!(d.exact_div(&c).is_some(), "case {case}: the planted factor {c} divides the gcd {d}");
        }
        // Symmetric and scale-invariant.
        assert_eq!(b.gcd(&a), d);
        assert_eq!(a.scale(&Rat::frac(-3, 2)).gcd(&b), d);
    }
}

#[test]
fn prop_mpoly_resultant_specialises() {
    // res_y(p, q)(x = t) = res(p(t, y), q(t, y)) when the leading coefficients in y do not
    // vanish at t.
    let mut g = Gen::new("prop_mpoly_resultant_specialises", 17);
    let [x, y, _] = vars3();
    for case in 0..cases(80) {
        let p = gen_mpoly(&mut g, &[x, y], 4, 2);
        let q = gen_mpoly(&mut g, &[x, y], 4, 2);
        let res = p.resultant(&q, y);
        let disc = p.discriminant(y);
        let ps = p.subresultant_coeffs(&q, y);
        for t in [-2i64, -1, 0, 1, 3] {
            let t = r(t);
            let ps_t = p.subst_rat(x, &t);
            let qs_t = q.subst_rat(x, &t);
            let lp = p.coeffs_in(y).last().map(|c| c.subst_rat(x, &t));
            let lq = q.coeffs_in(y).last().map(|c| c.subst_rat(x, &t));
            if lp.map_or(true, |c| c.is_zero()) || lq.map_or(true, |c| c.is_zero()) {
                continue;
            }
            let (up_, uq) = (ps_t.to_upoly(y).expect("univariate"), qs_t.to_upoly(y).expect("univariate"));
            assert_eq!(res.subst_rat(x, &t).as_constant(), Some(up_.resultant(&uq)), "case {case}: res at {t}");
            assert_eq!(res.subst_rat(x, &t).as_constant(), Some(naive_resultant(&up_, &uq)), "case {case}");
            if up_.degree().unwrap_or(0) > 0 {
                assert_eq!(disc.subst_rat(x, &t).as_constant(), Some(up_.discriminant()), "case {case}: disc at {t}");
            }
            let pu = up_.subresultant_coeffs(&uq);
            let pt: Vec<Rat> = ps.iter().map(|c| c.subst_rat(x, &t).as_constant().expect("constant")).collect();
            assert_eq!(pt, pu, "case {case}: psc at {t}");
        }
    }
}

#[test]
fn prop_zpoly_long_products_agree_with_schoolbook() {
    // Products of 16 coefficients or more go through Kronecker's substitution; the
    // coefficient-by-coefficient sum is the oracle (signs, zeros and big coefficients mixed).
    let mut g = Gen::new("prop_zpoly_long_products_agree_with_schoolbook", 20);
    for case in 0..cases(60) {
        let gen = |g: &mut Gen| -> ZPoly {
            let n = 16 + g.below(40) as usize;
            let big = g.chance(1, 2);
            ZPoly::new(
                (0..n)
                    .map(|_| match g.below(4) {
                        0 => Int::zero(),
                        _ if big => g.int() * Int::from(10).pow(g.below(60) as u32) + g.int(),
                        _ => g.int(),
                    })
                    .collect::<Vec<Int>>()
                    .into_iter()
                    .chain(std::iter::once(Int::from(g.range(1, 9) * if g.chance(1, 2) { -1 } else { 1 })))
                    .collect(),
            )
        };
        let (a, b) = (gen(&mut g), gen(&mut g));
        let mut want = vec![Int::zero(); a.coeffs().len() + b.coeffs().len() - 1];
        for (i, x) in a.coeffs().iter().enumerate() {
            for (j, y) in b.coeffs().iter().enumerate() {
                want[i + j] += x * y;
            }
        }
        assert_eq!(a.mul(&b), ZPoly::new(want), "case {case}: ({a}) ({b})");
    }
}

#[test]
fn prop_bivariate_dense_path_agrees_with_sparse() {
    // Bivariate resultants, discriminants and subresultant coefficients run on dense integer
    // polynomials; with a third variable in the constant term (z = 0 afterwards, leading
    // coefficients untouched) the same values come from the sparse engine.
    let mut g = Gen::new("prop_bivariate_dense_path_agrees_with_sparse", 19);
    let [x, y, z] = vars3();
    let pz = MPoly::var(z);
    for case in 0..cases(60) {
        let p = gen_mpoly(&mut g, &[x, y], 4, 2).scale(&Rat::frac(3, 7));
        let q = gen_mpoly(&mut g, &[x, y], 3, 2);
        let (p3, q3) = (&p + &pz, &q + &(&pz * &pz));
        let at0 = |m: MPoly| m.subst_rat(z, &r(0));
        if p.degree_in(y) > 0 && q.degree_in(y) > 0 {
            assert_eq!(p.resultant(&q, y), at0(p3.resultant(&q3, y)), "case {case}: res_y({p}, {q})");
            let ps: Vec<MPoly> = p3.subresultant_coeffs(&q3, y).into_iter().map(at0).collect();
            assert_eq!(p.subresultant_coeffs(&q, y), ps, "case {case}: psc");
        }
        if p.degree_in(y) > 0 {
            assert_eq!(p.discriminant(y), at0(p3.discriminant(y)), "case {case}: disc_y({p})");
        }
    }
}

#[test]
fn prop_mpoly_division() {
    let mut g = Gen::new("prop_mpoly_division", 18);
    let vs = vars3();
    for case in 0..cases(100) {
        let a = gen_mpoly(&mut g, &vs, 3, 2);
        let d = gen_mpoly(&mut g, &vs, 2, 2);
        if d.is_zero() {
            continue;
        }
        let p = &a * &d;
        assert_eq!(p.exact_div(&d), Some(a.clone()), "case {case}: ({a}) ({d}) / ({d})");
        let v = *g.pick(&vs);
        let (q, rem, e) = a.pseudo_div(&d, v);
        let lc = d.coeffs_in(v).last().cloned().expect("non-zero");
        assert_eq!(&lc.pow(e) * &a, &(&q * &d) + &rem, "case {case}: pseudo-division in {v}");
        assert!(rem.is_zero() || rem.degree_in(v) < d.degree_in(v).max(1) || d.degree_in(v) == 0);
        if d.as_constant().is_none() && !a.is_zero() && a.total_degree() < d.total_degree() {
            assert_eq!(a.exact_div(&d), None);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Regressions

/// Symptom: the content of a polynomial with a zero constant term panicked.
/// Cause: dashu panics on gcd(0, 0), and `Int::gcd` called it directly.
/// Fix: `Int::gcd` returns `|b|` when `a = 0` (and vice versa), as documented.
#[test]
fn regression_int_gcd_of_zeros() {
    assert_eq!(Int::zero().gcd(&Int::zero()), Int::zero());
    assert_eq!(Int::zero().gcd(&Int::from(-6)), Int::from(6));
    assert_eq!(zp(&[0, 0, 6, 4]).content(), Int::from(2));
    assert_eq!(zp(&[0, 0, 1]).gcd(&zp(&[0, 1])), zp(&[0, 1]));
}

#[test]
fn prop_mpoly_square_free_part() {
    let mut g = Gen::new("prop_mpoly_square_free_part", 19);
    let vs = vars3();
    for case in 0..cases(60) {
        let vars = &vs[..g.below(2) as usize + 2];
        let (a, b, c) = (gen_mpoly(&mut g, vars, 2, 1), gen_mpoly(&mut g, vars, 2, 1), gen_mpoly(&mut g, vars, 3, 1));
        let p = &(&a * &b.pow(2)) * &c.pow(3);
        let s = p.square_free_part();
        if p.is_zero() {
            assert!(s.is_zero());
            continue;
        }
        assert_eq!(s, s.canonical_associate());
        assert!(p.exact_div(&s).is_some(), "case {case}: {s} divides {p}");
        assert_eq!(s.square_free_part(), s, "case {case}: idempotent");
        // Every irreducible factor of p is in s: p divides s^k for k = 6 (multiplicities here are
        // at most 3 times those of the random factors, which are at most 2).
        assert!(s.pow(6).exact_div(&p).is_some(), "case {case}: {p} divides ({s})^6");
        // And the planted factors appear once: s / (rad of b c) is still a polynomial.
        let bc = (&b * &c).square_free_part();
        if !bc.is_zero() {
            assert!(s.exact_div(&bc).is_some(), "case {case}: rad(bc) = {bc} divides {s}");
        }
    }
}

/// Substituting several rationals at once (integers, common denominators) equals substituting
/// them one after another, on random polynomials with rational coefficients, including values
/// that make terms cancel and variables left over.
#[test]
fn subst_rats_equals_one_at_a_time() {
    let vars = [Var::new("x"), Var::new("y"), Var::new("z"), Var::new("w")];
    let mut state = 2026u64;
    let mut next = move |m: u64| {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 33) % m
    };
    let mut compared = 0;
    for round in 0..300 {
        let terms: Vec<(Rat, Monomial)> = (0..1 + next(8))
            .map(|_| {
                let pairs: Vec<(Var, u32)> = vars.iter().map(|&v| (v, next(4) as u32)).collect();
                let c = Rat::frac(next(21) as i64 - 10, 1 + next(4) as i64);
                (c, Monomial::from_pairs(&pairs))
            })
            .collect();
        let p = MPoly::from_terms(terms);
        let k = 1 + (round % 4) as usize;
        let vals: Vec<(Var, Rat)> = vars[..k].iter().map(|&v| (v, Rat::frac(next(11) as i64 - 5, 1 + next(5) as i64))).collect();
        let mut one = p.clone();
        for (v, r) in &vals {
            one = one.subst_rat(*v, r);
        }
        let at: Vec<(Var, &Rat)> = vals.iter().map(|(v, r)| (*v, r)).collect();
        assert_eq!(p.subst_rats(&at), one, "{p} at {vals:?}");
        compared += 1;
    }
    assert_eq!(compared, 300);
}

/// The canonical associate is the unique multiple with integer coprime coefficients and a
/// positive leading coefficient: checked against those defining properties on random
/// polynomials (integer and rational coefficients, either sign, with and without content),
/// including the shortcut for polynomials that are already primitive over Z.
#[test]
fn canonical_associates_are_primitive_positive_multiples() {
    let mut g = Gen::new("canonical_associates", 0x5eed_00ca);
    let names = ["x", "y", "z"];
    for _ in 0..cases(400) {
        let n = 1 + g.below(5) as usize;
        let content = Rat::from_i64(g.range(1, 4)) / Rat::from_i64(g.range(1, 3));
        let content = if g.chance(1, 2) { -content } else { content };
        let p = MPoly::from_terms((0..n).map(|_| {
            let pairs: Vec<(Var, u32)> = (0..g.below(3)).map(|_| (Var::new(g.pick::<&str>(&names)), g.below(4) as u32)).collect();
            let c = if g.chance(1, 2) { Rat::from_i64(g.range(-9, 9)) } else { g.rat() };
            (c, Monomial::from_pairs(&pairs))
        }))
        .scale(&content);
        let q = p.canonical_associate();
        if p.is_zero() {
            assert!(q.is_zero());
            continue;
        }
        // Integer coefficients with gcd 1 and a positive leading coefficient...
        let mut gcd = Int::zero();
        for (_, c) in q.terms() {
            assert!(c.is_integer(), "{p} -> {q}");
            gcd = gcd.gcd(&c.numer());
        }
        assert!(gcd.is_one(), "{p} -> {q}");
        assert!(q.leading_term().is_some_and(|(_, c)| c.is_positive()), "{p} -> {q}");
        // ... and a rational multiple of p.
        let (m, c) = p.leading_term().unwrap();
        let k = q.terms().find(|(mm, _)| *mm == m).map(|(_, cq)| cq / c).unwrap();
        assert_eq!(p.scale(&k), q, "{p} -> {q}");
    }
}

/// Monomials are stored in place up to `INLINE` pairs and on the heap beyond: across that
/// boundary, equality, order, hashing and products behave exactly as the plain sorted vectors
/// they stand for (lexicographic order over the pairs), including products that cross it
/// either way and removals that bring a monomial back in place.
#[test]
fn monomials_across_the_inline_boundary_behave_as_vectors() {
    const INLINE: usize = Monomial::INLINE;
    use std::hash::{BuildHasher, Hash};
    let vars: Vec<Var> = (0..9).map(|i| Var::new(&format!("m{i}"))).collect();
    let mut sorted = vars.clone();
    sorted.sort();
    let mut s = 0x5eed_u64;
    let mut next = move |m: u64| {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 33) % m
    };
    let mut random = |next: &mut dyn FnMut(u64) -> u64| -> Vec<(Var, u32)> {
        // 0 to 2 INLINE + 1 pairs, biased to the boundary
        let k = match next(4) {
            0 => INLINE,
            1 => INLINE + 1,
            _ => next(2 * INLINE as u64 + 2) as usize,
        }
        .min(sorted.len());
        let mut vs: Vec<Var> = sorted.clone();
        while vs.len() > k {
            vs.remove(next(vs.len() as u64) as usize);
        }
        vs.into_iter().map(|v| (v, 1 + next(3) as u32)).collect()
    };
    let hasher = std::collections::hash_map::RandomState::new();
    let h = |m: &Monomial| {
        let mut st = hasher.build_hasher();
        m.hash(&mut st);
        std::hash::Hasher::finish(&st)
    };
    for _ in 0..2000 {
        let (a, b) = (random(&mut next), random(&mut next));
        let (ma, mb) = (Monomial::from_pairs(&a), Monomial::from_pairs(&b));
        assert_eq!(ma.pairs(), &a[..]);
        assert_eq!(ma.cmp(&mb), a.cmp(&b), "{a:?} vs {b:?}");
        assert_eq!(ma == mb, a == b);
        let ma2: Monomial = a.iter().copied().collect();
        assert_eq!(ma2, ma);
        assert_eq!(h(&ma2), h(&ma));
        // the product, as a merge of the sorted lists
        let mut want: Vec<(Var, u32)> = a.clone();
        for &(v, e) in &b {
            match want.iter_mut().find(|(w, _)| *w == v) {
                Some(p) => p.1 += e,
                None => want.push((v, e)),
            }
        }
        want.sort();
        let p = ma.mul(&mb);
        assert_eq!(p.pairs(), &want[..]);
        assert_eq!(p, Monomial::from_pairs(&want));
        assert_eq!(h(&p), h(&Monomial::from_pairs(&want)));
        // removing a variable may bring a heap monomial back in place: still equal
        if let Some(&(v, _)) = want.first() {
            let rest: Vec<(Var, u32)> = want.iter().copied().filter(|&(w, _)| w != v).collect();
            assert_eq!(p.without(v), Monomial::from_pairs(&rest));
            assert_eq!(h(&p.without(v)), h(&Monomial::from_pairs(&rest)));
            assert_eq!(p.without(v).degree(), rest.iter().map(|&(_, e)| e).sum::<u32>());
        }
    }
    assert!(Monomial::one().is_one() && Monomial::default() == Monomial::one());
}

/// Polynomials print their terms by total degree descending, then by their (name, exponent)
/// pairs in name order (a larger exponent first, a prefix first), whatever order the variables
/// were created in, with five or more variables in a term, and with exponents of several
/// digits: checked against a reference printer built from the public pieces.
#[test]
fn polynomials_print_in_name_order_whatever_the_interning_order() {
    use std::cmp::Reverse;
    // created in an order unlike their names' order
    let names = ["pz", "pb", "py", "pa", "px", "pc"];
    let vars: Vec<Var> = names.iter().map(|n| Var::new(n)).collect();
    let mut s = 0xfeed_u64;
    let mut next = move |m: u64| {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 33) % m
    };
    for _ in 0..300 {
        let mut terms = Vec::new();
        for _ in 0..1 + next(8) {
            let k = next(vars.len() as u64 + 1) as usize;
            let pairs: Vec<(Var, u32)> = (0..k).map(|_| (vars[next(vars.len() as u64) as usize], [1, 2, 3, 10, 123][next(5) as usize])).collect();
            let c = Rat::new(Int::from(next(7) as i64 - 3), Int::from(1 + next(3) as i64));
            terms.push((c, Monomial::from_pairs(&pairs)));
        }
        let p = MPoly::from_terms(terms);
        let key = |m: &Monomial| {
            let mut ps: Vec<(&str, Reverse<u32>)> = m.pairs().iter().map(|&(v, e)| (v.name(), Reverse(e))).collect();
            ps.sort();
            (Reverse(m.degree()), ps)
        };
        let mut want: Vec<(&Monomial, &Rat)> = p.terms().collect();
        want.sort_by_key(|(m, _)| key(m));
        assert_eq!(p.sorted_terms(), want);
        assert_eq!(p.leading_term(), want.first().copied());
        let mut text = String::new();
        for (m, c) in &want {
            let neg = c.is_negative();
            text.push_str(match (text.is_empty(), neg) {
                (true, true) => "-",
                (true, false) => "",
                (false, true) => " - ",
                (false, false) => " + ",
            });
            let a = c.abs();
            if m.is_one() {
                text.push_str(&a.to_string());
            } else if a == Rat::one() {
                text.push_str(&m.format());
            } else {
                text.push_str(&format!("{a}*{}", m.format()));
            }
        }
        if text.is_empty() {
            text.push('0');
        }
        assert_eq!(p.to_string(), text);
    }
}
