//! The CAD engine (src/qe/cad): exact signs and roots at algebraic sample points, known
//! answers, solution formulas checked at random rational points against the one-variable
//! decision of the instance, the plane view, orders and errors.

use qeplan::algebraic::Real;
use qeplan::arith::{Rat, Sign};
use qeplan::logic::{parse_formula, Formula};
use qeplan::poly::parse::parse_poly;
use qeplan::poly::{MPoly, Var};
use qeplan::qe::cad::sample::{roots_over, sign_at, Point, RootsOver};
use qeplan::qe::cad::{view, Window};
use qeplan::qe::{decide_closed, eliminate, Method, QeOptions};
use qeplan::{Budget, Error};
use std::collections::HashMap;

fn f(s: &str) -> Formula {
    parse_formula(s, &Budget::unlimited()).unwrap_or_else(|e| panic!("{s}: {e}"))
}

fn p(s: &str) -> MPoly {
    parse_poly(s, &Budget::unlimited()).unwrap_or_else(|e| panic!("{s}: {e}"))
}

fn cad(s: &str) -> qeplan::qe::QeOutput {
    let opts = QeOptions { method: Method::Cad, ..QeOptions::default() };
    eliminate(&f(s), &opts, &Budget::new(2_000_000_000)).unwrap_or_else(|e| panic!("{s}: {e}"))
}

fn sqrt(n: i64) -> Real {
    Real::sqrt_of_rat(&Rat::from_i64(n)).unwrap()
}

#[test]
fn sign_at_two_algebraic_coordinates_decides_zero_exactly() {
    let b = Budget::unlimited();
    let vars = [Var::new("x"), Var::new("y")];
    let pt = [sqrt(2), sqrt(3)];
    let at = Point::new(&vars, &pt);
    // x*y - sqrt 6: use (x*y)^2 - 6 = 0 exactly, and x^2*y^2 - 6 + 1/10^30 > 0.
    assert_eq!(sign_at(&p("x^2*y^2 - 6"), at, &b).unwrap(), Sign::Zero);
    assert_eq!(sign_at(&p("x*y - 2449489742783178/1000000000000000"), at, &b).unwrap(), Sign::Positive);
    assert_eq!(sign_at(&p("x + y - 3"), at, &b).unwrap(), Sign::Positive);
    // (x + y)^2 = 5 + 2 sqrt 6: x^2 + 2 x y + y^2 - 5 - 2 x y = 0 identically at the point.
    assert_eq!(sign_at(&p("x^2 + y^2 - 5"), at, &b).unwrap(), Sign::Zero);
    assert_eq!(sign_at(&p("x*y*x*y*x - 6*x"), at, &b).unwrap(), Sign::Zero);
}

#[test]
fn roots_over_an_algebraic_point_are_the_true_ones_not_the_conjugates() {
    let b = Budget::unlimited();
    let vars = [Var::new("x"), Var::new("y")];
    let pt = [sqrt(2), sqrt(3)];
    let at = Point::new(&vars, &pt);
    // z^2 - (x + y)^2: roots +-(sqrt 2 + sqrt 3) only, not +-(sqrt 3 - sqrt 2).
    let RootsOver::Roots(rs) = roots_over(&p("z^2 - x^2 - 2*x*y - y^2"), Var::new("z"), at, &b).unwrap() else { panic!("nullified") };
    assert_eq!(rs.len(), 2);
    assert!((rs[0].to_f64_approx() + 3.1462643699).abs() < 1e-9, "{}", rs[0].to_f64_approx());
    assert!((rs[1].to_f64_approx() - 3.1462643699).abs() < 1e-9);
    // (x*y - ...) nullifies: (x^2 - 2) z + y^2 - 3 vanishes identically.
    assert!(matches!(roots_over(&p("(x^2 - 2)*z + y^2 - 3"), Var::new("z"), at, &b).unwrap(), RootsOver::Nullified));
    // Double root: (z - x*y)^2 has one distinct root sqrt 6.
    let RootsOver::Roots(rs) = roots_over(&p("(z - x*y)^2"), Var::new("z"), at, &b).unwrap() else { panic!() };
    assert_eq!(rs.len(), 1);
    assert!((rs[0].to_f64_approx() - 6f64.sqrt()).abs() < 1e-9);
    // Leading coefficient vanishing at the point: (x^2 - 2) z^2 + z - y.
    let RootsOver::Roots(rs) = roots_over(&p("(x^2 - 2)*z^2 + z - y"), Var::new("z"), at, &b).unwrap() else { panic!() };
    assert_eq!(rs.len(), 1);
    assert!((rs[0].to_f64_approx() - 3f64.sqrt()).abs() < 1e-9);
}

#[test]
fn known_sentences() {
    let cases = [
        ("all x, y: x^4*y^2 + x^2*y^4 - 3*x^2*y^2 + 1 >= 0", true), // Motzkin
        ("all x, y: x^4*y^2 + x^2*y^4 - 3*x^2*y^2 + 1 > 0", false),
        ("ex x, y: x^2 + y^2 = 1 and x^3 + y^3 = 1/2", true),
        ("ex x, y: x^2 + y^2 < 1 and x^3 + y^3 > 1", false),
        ("ex x, y: x^2 + y^2 <= 1 and x^3 + y^3 >= 1", true), // touches at (1, 0)
        ("all x: ex y: y^3 = x", true),
        ("all x: ex y: y^4 = x", false),
        ("ex y: all x: x^4 - x*y + 1 > 0", true),
        ("ex x, y, z: x^2 + y^2 + z^2 = 1 and x*y*z > 1/5", false), // max is 1/(3 sqrt 3) = 0.19
        ("ex x, y, z: x^2 + y^2 + z^2 = 1 and x*y*z > 19/100", true),
    ];
    for (s, want) in cases {
        let out = cad(s);
        assert_eq!(out.result, Formula::constant(want), "{s}: got {}", out.result);
        assert!(out.cad.is_some(), "{s}");
    }
}

/// Substitute the free variables and decide the instance with the one-variable decision.
fn instance_truth(s: &str, vals: &HashMap<Var, Rat>) -> bool {
    let g = f(s).subst_free(vals);
    match decide_closed(&g, &Budget::unlimited()) {
        Ok(d) => d.truth,
        // Two bound variables: virtual substitution decides the instance (degree 2).
        Err(_) => {
            let vs = QeOptions { method: Method::Vs, ..QeOptions::default() };
            eliminate(&g, &vs, &Budget::unlimited()).unwrap_or_else(|e| panic!("{s}: {e}")).result == Formula::True
        }
    }
}

fn check_at_random_points(s: &str, free: &[&str], n: usize, seed: u64) {
    let out = cad(s);
    let mut state = seed;
    let mut next = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 33) % 17) as i64 - 8
    };
    for _ in 0..n {
        let mut vals = HashMap::new();
        for v in free {
            let (a, b) = (next(), next().abs() % 3 + 1);
            vals.insert(Var::new(v), Rat::frac(a, b));
        }
        let got = out.result.eval(&|v| vals.get(&v).cloned()).expect("the answer is in the free variables");
        assert_eq!(got, instance_truth(s, &vals), "{s} at {vals:?}: answer {}", out.result);
    }
}

#[test]
fn solution_formulas_agree_with_the_instances() {
    check_at_random_points("ex x: x^3 + a*x + b = 0 and x > 0", &["a", "b"], 150, 1);
    check_at_random_points("ex x: x^4 + p*x^2 + q*x + r < 0", &["p", "q", "r"], 120, 2);
    check_at_random_points("all x: x^4 + p*x^2 + q*x + r >= 0", &["p", "q", "r"], 120, 3);
    check_at_random_points("ex y: y^3 - x*y + 1 = 0 and y^2 < x", &["x"], 60, 4);
    check_at_random_points("ex x: a*x^3 - x + b <= 0 and x^2 < 1", &["a", "b"], 150, 5);
}

#[test]
fn the_view_of_the_unit_disk() {
    let w = Window { x_min: Rat::from_i64(-2), x_max: Rat::from_i64(2), y_min: Rat::from_i64(-2), y_max: Rat::from_i64(2), samples: 8 };
    let v = view(&f("x^2 + y^2 < 1"), Var::new("x"), Var::new("y"), &w, &Budget::unlimited()).unwrap();
    // x < -1, x = -1, -1 < x < 1, x = 1, x > 1.
    assert_eq!(v.columns.len(), 5);
    let mid = &v.columns[2];
    assert!(!mid.section);
    assert_eq!(mid.cells.len(), 5);
    assert_eq!(mid.cells.iter().map(|c| c.truth).collect::<Vec<_>>(), [false, false, true, false, false]);
    assert_eq!(mid.cells[1].curve.len(), 8);
    for &(x, y) in &mid.cells[1].curve {
        assert!((x * x + y * y - 1.0).abs() < 1e-9, "({x}, {y})");
        assert!(y < 0.0);
    }
    assert!(v.columns[1].section && v.columns[1].cells.iter().all(|c| !c.truth));
    assert!(view(&f("x + z > 0"), Var::new("x"), Var::new("y"), &w, &Budget::unlimited()).is_err());
    // With a quantifier: the projection of the ball onto the plane.
    let v = view(&f("ex z: x^2 + y^2 + z^2 <= 1"), Var::new("x"), Var::new("y"), &w, &Budget::unlimited()).unwrap();
    assert!(v.columns[2].cells[2].truth && v.columns[2].cells[1].truth && !v.columns[2].cells[0].truth);
}

#[test]
fn orders_are_checked_and_forced() {
    let g = f("ex x, y: x^2 + y^2 < 1 and y > a");
    let bad = QeOptions { method: Method::Cad, order: Some(vec![Var::new("x"), Var::new("a"), Var::new("y")]), ..QeOptions::default() };
    match eliminate(&g, &bad, &Budget::unlimited()) {
        Err(Error::Invalid { field, .. }) => assert_eq!(field, "order[0]"),
        other => panic!("{other:?}"),
    }
    let good = QeOptions { method: Method::Cad, order: Some(vec![Var::new("a"), Var::new("y"), Var::new("x")]), ..QeOptions::default() };
    let out = eliminate(&g, &good, &Budget::unlimited()).unwrap();
    assert_eq!(out.cad.unwrap().order, vec![Var::new("a"), Var::new("y"), Var::new("x")]);
    check_at_random_points("ex x, y: x^2 + y^2 < 1 and y > a", &["a"], 40, 9);
}

#[test]
fn budget_errors_name_a_cad_stage() {
    let g = f("ex x: x^4 + p*x^2 + q*x + r < 0");
    let opts = QeOptions { method: Method::Cad, ..QeOptions::default() };
    match eliminate(&g, &opts, &Budget::new(20_000)) {
        Err(Error::Budget(b)) => assert!(!b.stage.is_empty(), "{b}"),
        other => panic!("{other:?}"),
    }
}

/// Regressions found by the QEPCAD B differential (tests/qe_cad.rs): an equational constraint
/// whose factor vanishes identically over a point (a = b = 0 in `a*x + b = 0`) holds on the
/// whole fiber; Hong's projection needs the coefficient of the degree-0 reductum (`b`).
#[test]
fn nullified_constraints_and_hong_reducta() {
    let cad_only = |s: &str| {
        let opts = QeOptions { method: Method::Cad, ..QeOptions::default() };
        eliminate(&f(s), &opts, &Budget::new(2_000_000_000)).unwrap_or_else(|e| panic!("{s}: {e}"))
    };
    for (s, free) in [("ex x: a*x + b = 0", vec!["a", "b"]), ("ex x: a*x + b = 0 and c*x + d > 0", vec!["a", "b", "c", "d"])] {
        let out = cad_only(s);
        let mut state = 7u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 33) % 5) as i64 - 2
        };
        for _ in 0..200 {
            let vals: HashMap<Var, Rat> = free.iter().map(|v| (Var::new(v), Rat::from_i64(next()))).collect();
            let got = out.result.eval(&|v| vals.get(&v).cloned()).unwrap();
            assert_eq!(got, instance_truth(s, &vals), "{s} at {vals:?}: {}", out.result);
        }
    }
}

/// The innermost block decided on sectors only (an `ex` over an open matrix, an `all` over a
/// closed one): tangencies, where only a section would be special, and answers with free
/// variables, against the instances; and the blocks the rule must not touch (an `ex` over a
/// closed matrix, whose only witness is a tangency point).
#[test]
fn sectors_only_blocks_keep_tangencies_right() {
    // Open, ex: two open disks touching at (1, 0) do not meet; closed ones do (not the rule).
    assert_eq!(cad("ex x, y: x^2 + y^2 < 1 and (x - 2)^2 + y^2 < 1").result, Formula::False);
    assert_eq!(cad("ex x, y: x^2 + y^2 <= 1 and (x - 2)^2 + y^2 <= 1").result, Formula::True);
    assert_eq!(cad("ex x, y: x^2 + y^2 < 1 and (x - 1)^2 + y^2 < 1").result, Formula::True);
    // Closed, all: a double root is still >= 0; a single point below 0 is found on a sector.
    assert_eq!(cad("all x: x^2 - 2*x + 1 >= 0").result, Formula::True);
    assert_eq!(cad("all x, y: (x - y)^2 >= 0").result, Formula::True);
    assert_eq!(cad("all x: x^3 - x >= 0 or x^2 - 1 = 0 or x <= 0").result, Formula::False);
    // Open, all (not the rule): the double root makes it false.
    assert_eq!(cad("all x: x^2 - 2*x + 1 > 0").result, Formula::False);
    // With free variables, against the instances.
    check_at_random_points("ex x: x^2 < a and x > b", &["a", "b"], 80, 11);
    check_at_random_points("all x: x^2 + a*x + b >= 0", &["a", "b"], 80, 12);
    check_at_random_points("ex x, y: x^2 + y^2 < a and (x - b)^2 + y^2 < 1", &["a", "b"], 60, 13);
}

/// Projection factors that are not square-free (a discriminant of a discriminant) and ones the
/// image test proves square-free give the same basis as the gcd would: the factor set of a
/// product with a repeated factor has the factor once.
#[test]
fn repeated_factors_are_split_off_and_square_free_ones_kept() {
    let b = Budget::unlimited();
    let q = p("x^2 + y*x - z");
    let sq = &(&q * &q) * &p("x - y + 1");
    let v = Var::new("x");
    let got = sq.square_free_part_of_primitive_budgeted(v, &b).unwrap();
    assert_eq!(got, (&q * &p("x - y + 1")).canonical_associate());
    // Square-free already (the image decides): unchanged up to the canonical associate.
    let r = p("x^3 - y*x + z^2 - 7");
    assert_eq!(r.square_free_part_of_primitive_budgeted(v, &b).unwrap(), r.canonical_associate());
    // An image that loses the degree (the leading coefficient y - 3 vanishes at y = 3) is
    // skipped, never trusted.
    let t = &p("(y - 3)*x^2 + x + z") * &p("(y - 3)*x^2 + x + z");
    assert_eq!(t.square_free_part_of_primitive_budgeted(v, &b).unwrap(), p("(y - 3)*x^2 + x + z").canonical_associate());
}

/// The parametric collision problem (cad.qe): in the order CAD's greedy choice finds
/// (vy, vx, y, t, x) McCallum's set is not well-oriented (a factor's coefficients in t all
/// vanish on the line vx = 1, y = 0), and Hong's projection took 42M steps there; another order
/// whose factors cannot be nullified answers with McCallum's projection in a fraction of that.
/// The answer agrees with virtual substitution's at random points.
#[test]
fn a_likely_not_well_oriented_order_gives_way_to_a_safe_one() {
    let s = "ex t, x, y: t > 0 and -1 <= x - vx*t <= 1 and -9 <= y - vy*t <= -7 and (x - t)^2 + y^2 <= 1";
    let budget = Budget::new(2_000_000_000);
    let opts = QeOptions { method: Method::Cad, ..QeOptions::default() };
    let out = eliminate(&f(s), &opts, &budget).unwrap_or_else(|e| panic!("{s}: {e}"));
    assert!(out.method.contains("McCallum") && !out.method.contains("Hong"), "{}", out.method);
    assert!(budget.spent() < 20_000_000, "{} steps", budget.spent());
    let vs = QeOptions { method: Method::Vs, ..QeOptions::default() };
    let want = eliminate(&f(s), &vs, &Budget::unlimited()).unwrap().result;
    let mut state = 11u64;
    let mut next = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 33) % 41) as i64 - 20
    };
    for _ in 0..300 {
        let vals: HashMap<Var, Rat> = [("vx", next()), ("vy", next())].iter().map(|&(v, n)| (Var::new(v), Rat::frac(n, 4))).collect();
        let got = out.result.eval(&|v| vals.get(&v).cloned()).unwrap();
        assert_eq!(got, want.eval(&|v| vals.get(&v).cloned()).unwrap(), "at {vals:?}: CAD {} vs VS {want}", out.result);
    }
}

/// Certified isolation by enclosures at points with two algebraic coordinates agrees with the
/// exact roots (norms and Sturm counts): every exact root of every factor lies in exactly one
/// interval, of that factor, and there are no other intervals; double roots included (the
/// discriminant vanishing exactly at the point, the first subresultant coefficient not).
#[test]
fn enclosed_isolation_agrees_with_the_exact_roots() {
    use qeplan::qe::cad::sample::{isolate_enclosed, sign_by_intervals, signed_subresultants};
    let b = Budget::unlimited();
    let (x, y, z) = (Var::new("x"), Var::new("y"), Var::new("z"));
    let vars = [x, y];
    let points = [[sqrt(2), sqrt(3)], [sqrt(5), sqrt(7).neg()], [sqrt(3).neg(), sqrt(11)]];
    let sets: [&[&str]; 5] = [
        &["z^2 - x^2 - 2*x*y - y^2", "z - 1", "z"],
        &["(z - x*y)^2*(z + x)", "z^2 - 13"],
        &["z^3 - x*z + y", "z - x - y - 1/3"],
        &["(z - x)^2*(z^2 - y^2 - 1)", "z + 10"],
        &["x*z^4 - y*z^2 + 1/7", "z^2 - x*y*z - 1"],
    ];
    let mut compared = 0;
    for coords in &points {
        let at = Point::new(&vars, coords);
        for set in sets {
            let fs: Vec<MPoly> = set.iter().map(|s| p(s)).collect();
            let mut double = Vec::new();
            let mut usable = true;
            for f in &fs {
                let sr = signed_subresultants(f, z, &b).unwrap();
                let n = sr.len() - 1;
                match sign_at(&sr[n], at, &b).unwrap() {
                    Sign::Zero => {
                        usable &= n >= 2 && matches!(sign_by_intervals(&sr[n - 1], at, 6, &b).unwrap(), Some(Sign::Positive | Sign::Negative));
                        double.push(true);
                    }
                    _ => double.push(false),
                }
            }
            for i in 0..fs.len() {
                for j in i + 1..fs.len() {
                    usable &= sign_at(&fs[i].resultant(&fs[j], z), at, &b).unwrap() != Sign::Zero;
                }
            }
            assert!(usable, "{set:?}: the test's sets meet the conditions");
            let got = isolate_enclosed(&fs, z, at, &double, &b).unwrap().unwrap_or_else(|| panic!("{set:?} at {coords:?}: decided"));
            let mut exact = 0;
            for (i, f) in fs.iter().enumerate() {
                let RootsOver::Roots(rs) = roots_over(f, z, at, &b).unwrap() else { panic!("nullified") };
                exact += rs.len();
                for r in rs {
                    let holding: Vec<&(Rat, Rat, usize)> = got.iter().filter(|(lo, hi, _)| r.cmp_rat(lo).is_gt() && r.cmp_rat(hi).is_lt()).collect();
                    assert_eq!(holding.len(), 1, "{set:?} at {coords:?}: root {} of factor {i} in {holding:?}", r.to_f64_approx());
                    assert_eq!(holding[0].2, i, "{set:?}: the interval names the factor");
                }
            }
            assert_eq!(got.len(), exact, "{set:?} at {coords:?}: {got:?}");
            for w in got.windows(2) {
                assert!(w[0].1 <= w[1].0, "disjoint and increasing: {got:?}");
            }
            compared += 1;
        }
    }
    assert_eq!(compared, 15);
}

/// A quartic's positivity in two parameters: the top level over points with two algebraic
/// coordinates goes through the enclosures (250 stacks; before, the Sturm sequences there ran
/// out of 4*10^8 steps after 192 cells). Every cell whose sample is rational gets the truth
/// value of its instance's exact decision.
#[test]
fn a_decomposition_through_enclosed_stacks_gives_every_rational_cell_its_instances_truth() {
    let s = "all x: x^4 + a*x^2 + b*x + a*b > 0";
    let w = Window { x_min: Rat::from_i64(-4), x_max: Rat::from_i64(4), y_min: Rat::from_i64(-4), y_max: Rat::from_i64(4), samples: 2 };
    let (a, bv) = (Var::new("a"), Var::new("b"));
    let v = view(&f(s), a, bv, &w, &Budget::new(400_000_000)).unwrap_or_else(|e| panic!("{e}"));
    let mut checked = 0;
    for col in &v.columns {
        for c in &col.cells {
            let (Some(x), Some(y)) = (col.sample.as_rat(), c.sample.as_rat()) else { continue };
            let vals: HashMap<Var, Rat> = [(a, x.clone()), (bv, y.clone())].into_iter().collect();
            assert_eq!(c.truth, instance_truth(s, &vals), "cell ({}, {}) at a = {x}, b = {y}", col.index, c.index);
            checked += 1;
        }
    }
    assert!(checked > 30, "only {checked} rational cells");
}

// ---- The enclosed top level against the exact path ----
//
// `lifting::set_exact_only(true)` makes every top-level stack over a point with several
// algebraic coordinates go through Sturm counts at the point (the reference); otherwise such a
// stack goes through certified enclosures when the cell's recorded signs allow it. The whole
// decomposition (every cell of every level, no partial pruning) is built both ways and
// compared cell by cell.

use qeplan::qe::cad::lifting::{self, Cell, Lifter, Matrix, PathCounts};
use qeplan::qe::cad::{prepare, projection};
use qeplan::qe::Quantifier;

/// One cell of a full decomposition: where it is, its recorded signs, the matrix's
/// three-valued value there, its stack's size and its truth value (levels from the free ones
/// up: the quantifiers applied to the children's truth values).
#[derive(Debug)]
struct Node {
    index: Vec<usize>,
    section: Vec<bool>,
    signs: Vec<Vec<Option<Sign>>>,
    coords: Vec<Real>,
    top: Option<(Rat, Rat, usize)>,
    value: Option<bool>,
    children: usize,
    truth: Option<bool>,
}

/// A lifter for `s` in `order` (McCallum's projection, or Hong's, no equational constraint;
/// every cell needed, no exact path for witnesses unless `want_path`).
fn with_lifter<R>(s: &str, order: &[&str], hong: bool, want_path: bool, budget: &Budget, f: impl FnOnce(&mut Lifter<'_>) -> R) -> R {
    let prep = prepare(&f_(s), budget).unwrap();
    let order: Vec<Var> = order.iter().map(|v| Var::new(v)).collect();
    let mut polys: Vec<MPoly> = Vec::new();
    for a in prep.matrix.atoms() {
        if !polys.contains(&a.poly) {
            polys.push(a.poly.clone());
        }
    }
    let proj = if hong { projection::project_hong(&polys, &order, budget) } else { projection::project(&polys, &order, None, budget) };
    let proj = proj.unwrap_or_else(|e| panic!("{s}: {e}"));
    let mut atoms = Vec::new();
    let matrix = Matrix::build(&prep.matrix, &proj, &mut atoms, budget).unwrap();
    let quants: Vec<Quantifier> = prep.blocks.iter().flat_map(|(q, vs)| vs.iter().map(move |_| *q)).collect();
    let n = order.len();
    let free = prep.free.len();
    let mut lifter = Lifter { proj: &proj, free, quants, matrix, atoms, cells: vec![0; n], budget, not_well_oriented: false, sectors_from: n, want_path, support: Default::default() };
    f(&mut lifter)
}

fn f_(s: &str) -> Formula {
    f(s)
}

/// The full decomposition of `s` in `order` (as [`with_lifter`]), every stack built, with
/// the enclosures allowed or not.
fn full_tree(s: &str, order: &[&str], hong: bool, exact_only: bool, budget: &Budget) -> (Vec<Node>, PathCounts) {
    fn walk(l: &mut Lifter<'_>, cell: &Cell, out: &mut Vec<Node>) -> Option<bool> {
        let (k, n) = (cell.level(), l.proj.order.len());
        let value = cell.fixed.or_else(|| l.matrix.eval(&l.atoms, cell));
        let at = out.len();
        out.push(Node { index: cell.index.clone(), section: cell.section.clone(), signs: cell.signs.clone(), coords: cell.coords.clone(), top: cell.top_interval.clone(), value, children: 0, truth: None });
        if k == n {
            assert!(value.is_some(), "a top-level cell {:?} leaves the matrix undetermined", cell.index);
            out[at].truth = value;
            return value;
        }
        let children = l.stack(cell).unwrap_or_else(|e| panic!("stack over {:?}: {e}", cell.index));
        out[at].children = children.len();
        let truths: Vec<Option<bool>> = children.iter().map(|c| walk(l, c, out)).collect();
        if k < l.free {
            return None;
        }
        let t: Vec<bool> = truths.into_iter().map(|t| t.expect("quantified levels have truth values")).collect();
        let truth = match l.quants[k - l.free] {
            Quantifier::Exists => t.iter().any(|&b| b),
            Quantifier::Forall => t.iter().all(|&b| b),
        };
        if let Some(v) = value {
            assert_eq!(v, truth, "cell {:?}: the matrix's value and its stack's disagree", cell.index);
        }
        out[at].truth = Some(truth);
        Some(truth)
    }
    lifting::set_exact_only(exact_only);
    lifting::take_path_counts();
    let mut out = Vec::new();
    with_lifter(s, order, hong, false, budget, |l| walk(l, &Cell::root(), &mut out));
    lifting::set_exact_only(false);
    (out, lifting::take_path_counts())
}

/// Both decompositions of `s`: the same cells in the same order, with the same signs, values,
/// stack sizes and truth values; coordinates equal below the top level, and a top-level
/// section's two isolating intervals (enclosures, Sturm counts) overlap and name the same
/// factor. Returns the exact tree and the enclosed stacks' count.
fn compare_trees(s: &str, order: &[&str], hong: bool) -> (Vec<Node>, PathCounts) {
    let budget = Budget::new(4_000_000_000);
    let t0 = std::time::Instant::now();
    let (fast, fc) = full_tree(s, order, hong, false, &budget);
    let t1 = std::time::Instant::now();
    let (exact, ec) = full_tree(s, order, hong, true, &budget);
    eprintln!("{s} (hong {hong}): {} cells, {fc:?} in {:?}; exact {ec:?} in {:?}", exact.len(), t1 - t0, t1.elapsed());
    assert_eq!(ec.enclosed, 0, "{s}: the exact run used no enclosures");
    assert_eq!(fc.enclosed + fc.sturm, ec.sturm, "{s}: the same stacks over points with two algebraic coordinates");
    assert_eq!(fast.len(), exact.len(), "{s}: cell counts");
    let n = order.len();
    for (a, b) in fast.iter().zip(&exact) {
        let at = &b.index;
        assert_eq!(a.index, b.index, "{s}");
        assert_eq!(a.section, b.section, "{s} at {at:?}");
        assert_eq!(a.signs, b.signs, "{s} at {at:?}: signs");
        assert_eq!(a.value, b.value, "{s} at {at:?}: the matrix's value");
        assert_eq!(a.children, b.children, "{s} at {at:?}: stack sizes");
        assert_eq!(a.truth, b.truth, "{s} at {at:?}: truth values");
        let k = a.coords.len();
        let below = if k == n { k - 1 } else { k };
        for i in 0..below {
            assert!(a.coords[i].cmp_budgeted(&b.coords[i], &Budget::unlimited()).unwrap().is_eq(), "{s} at {at:?}: coordinate {i}");
        }
        match (&a.top, &b.top) {
            (Some((l1, h1, f1)), Some((l2, h2, f2))) => {
                assert!(l1.max(l2) < h1.min(h2), "{s} at {at:?}: ({l1}, {h1}) and ({l2}, {h2}) isolate the same root");
                assert_eq!(f1, f2, "{s} at {at:?}: the section's factor");
            }
            (None, None) => {}
            (x, y) => panic!("{s} at {at:?}: {x:?} vs {y:?}"),
        }
    }
    (exact, fc)
}

/// Every cell of the full decomposition (the 0-D cells with two algebraic coordinates and
/// the sections over them included) is the same whether the top-level stacks go through the
/// enclosures or the exact path; among the cases: double roots at tangencies, factors
/// sharing roots, a factor nullified at a point, Hong's operator, top degrees 2 to 6, four
/// levels (the top one over three coordinates, two or three of them algebraic). The
/// enclosures must actually have been used, also with a double root.
#[test]
fn enclosed_stacks_give_the_exact_decomposition() {
    // (formula, Hong's operator, enclosed stacks expected; in three of them only because a
    // resultant's or discriminant's zeros are read off the basis factors it is not a product
    // of: Lifter::nonzero_by_factors)
    let cases: &[(&str, bool, bool)] = &[
        ("all x: x^4 + a*x^2 + b*x + a*b > 0 or a^2 + b^2 < 2", false, true),
        ("all x: x^4 + a*x^2 + b*x + a*b > 0 or a^2 + b^2 < 2", true, true),
        ("ex x: (x^2 + a)^2 + b*x - 1 <= 0 and a^2 + b < 3", false, true),
        ("ex x: (a^2 - 2)*x^2 + (b^2 - 2)*x + a*b - 2 < 0", false, true),
        ("ex x: (a^2 - 2)*x^2 + (b^2 - 2)*x + a*b - 2 < 0", true, true),
        ("ex x: (x^2 + a*x - 1)^2 + b*(x - a) = 0", false, true),
        ("ex x: x^3 + a*x + b = 0 and x^2 + b*x + a < 0 and a^2 + b^2 < 2", false, true),
        ("all x: x^6 + a*x^2 + b > 0 or a^2 + b^2 < 2", false, false),
        ("all x: x^6 - a*x^3 + b >= 0 or b^2 > a + 2", false, true),
    ];
    // Four levels: the top level over (a, b, y) with two or three algebraic coordinates.
    let four: &[(&str, bool, bool)] = &[
        ("ex y: all x: x^2 + a*x + y > 0 or y^2 + a^2 + b^2 > 2", false, true),
        ("all y: ex x: x^2 + y*x + a*b = 0 and y^2 + a^2 < 2 + b", false, true),
        ("ex y: ex x: x^2 + y^2 < 1 and x*y > a and y^2 - b*y + a < 0", true, true),
    ];
    let (mut enclosed, mut with_double) = (0, 0);
    let orders = cases.iter().map(|c| (c, &["a", "b", "x"][..])).chain(four.iter().map(|c| (c, &["a", "b", "y", "x"][..])));
    for (&(s, hong, expect), order) in orders {
        let (_, c) = compare_trees(s, order, hong);
        assert!(!expect || c.enclosed > 0, "{s}: no enclosed stack");
        enclosed += c.enclosed;
        with_double += c.with_double;
    }
    eprintln!("{enclosed} enclosed stacks, {with_double} with a double root");
    assert!(enclosed >= 130 && with_double >= 70, "{enclosed} enclosed stacks, {with_double} with a double root");
}

/// The answers of whole CAD runs (order choice, partial lifting, solution formulas, Brown's
/// derivatives) with and without the enclosures are equivalent: at random rational points
/// (and equal to the instance's exact decision there) and, exactly, at the algebraic sample
/// points of the full decomposition's free cells (equal to the cell's truth value there).
#[test]
fn enclosed_and_exact_runs_give_equivalent_answers() {
    let opts = QeOptions { method: Method::Cad, ..QeOptions::default() };
    let (a, bv) = (Var::new("a"), Var::new("b"));
    let mut enclosed = 0;
    for s in [
        "all x: x^4 + a*x^2 + b*x + a*b > 0 or a^2 + b^2 < 2",
        "ex x: (x^2 + a)^2 + b*x - 1 <= 0 and a^2 + b < 3",
        "ex x: (a^2 - 2)*x^2 + (b^2 - 2)*x + a*b - 2 < 0",
    ] {
        let budget = Budget::new(4_000_000_000);
        lifting::take_path_counts();
        let t0 = std::time::Instant::now();
        let fast = eliminate(&f(s), &opts, &budget).unwrap_or_else(|e| panic!("{s}: {e}"));
        let fc = lifting::take_path_counts();
        let t1 = std::time::Instant::now();
        lifting::set_exact_only(true);
        let exact = eliminate(&f(s), &opts, &budget);
        lifting::set_exact_only(false);
        let exact = exact.unwrap_or_else(|e| panic!("{s} (exact): {e}"));
        let ec = lifting::take_path_counts();
        eprintln!("{s}: {fc:?} in {:?}, exact {ec:?} in {:?}", t1 - t0, t1.elapsed());
        assert_eq!(ec.enclosed, 0);
        assert_eq!(fc.exact_tops + ec.exact_tops, 0, "{s}: free variables need no exact top-level coordinate");
        enclosed += fc.enclosed;
        let mut state = 5u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 33) % 33) as i64 - 16
        };
        for _ in 0..60 {
            let vals: HashMap<Var, Rat> = [(a, Rat::frac(next(), 8)), (bv, Rat::frac(next(), 8))].into_iter().collect();
            let want = instance_truth(s, &vals);
            assert_eq!(fast.result.eval(&|v| vals.get(&v).cloned()).unwrap(), want, "{s} at {vals:?}: {}", fast.result);
            assert_eq!(exact.result.eval(&|v| vals.get(&v).cloned()).unwrap(), want, "{s} at {vals:?}: {}", exact.result);
        }
        let (tree, _) = full_tree(s, &["a", "b", "x"], false, true, &budget);
        let mut points = 0;
        let free = [a, bv];
        for nd in tree.iter().filter(|nd| nd.coords.len() == 2) {
            let at = Point::new(&free, &nd.coords);
            for out in [&fast, &exact] {
                let got = out.result.eval_with(&mut |t| Ok::<bool, ()>(t.rel.holds(sign_at(&t.poly, at, &Budget::unlimited()).unwrap()))).unwrap();
                assert_eq!(Some(got), nd.truth, "{s} at cell {:?}: {}", nd.index, out.result);
            }
            points += usize::from(nd.coords.iter().all(|r| r.as_rat().is_none()));
        }
        assert!(points > 0, "{s}: no free cell with two algebraic coordinates");
    }
    assert!(enclosed > 0, "the runs used no enclosed stack");
}

/// With free variables no top-level section's coordinate is made exact (a norm over two
/// algebraic coordinates) for a path nobody reads. Regression: deciding the free cells of this
/// formula with `want_path` (as every run did before) spends more than 4*10^9 steps (16 s) in
/// the norms of three false top-level sections over 0-D cells; without it, 1.8*10^5.
#[test]
fn free_variable_runs_make_no_top_level_section_exact() {
    let s = "all x: x^4 + a*x^2 + b*x + a*b > 0 or a^2 + b^2 < 2";
    let run = |want_path: bool| {
        let budget = Budget::new(10_000_000);
        lifting::take_path_counts();
        let mut cells = Vec::new();
        let r = with_lifter(s, &["a", "b", "x"], false, want_path, &budget, |l| l.free_cells(&Cell::root(), &mut cells));
        (r, lifting::take_path_counts())
    };
    let (r, c) = run(false);
    r.unwrap_or_else(|e| panic!("{e}"));
    assert!(c.enclosed > 0 && c.exact_tops == 0, "{c:?}");
    let (r, c) = run(true);
    assert!(matches!(r, Err(Error::Budget(_))) && c.exact_tops > 0, "with want_path: {c:?}, {r:?}");
    // Whole runs with free variables (mod.rs sets want_path = false for them) are checked in
    // enclosed_and_exact_runs_give_equivalent_answers.
}

