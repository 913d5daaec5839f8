//! Formula simplification: hand cases with known answers, then properties against independent
//! oracles (exact evaluation of input and output at random rational points, the one-variable
//! decision for closed quantified formulas), idempotence and re-parsing of the printed output.

mod common;

use common::{cases, Gen};
use qeplan::arith::{Rat, Rel};
use qeplan::logic::{parse_formula, Atom, Formula};
use qeplan::poly::{MPoly, Monomial, Var};
use qeplan::qe::decide_closed;
use qeplan::qe::atom::normalize_atom;
use qeplan::qe::simplify::simplify;
use qeplan::{Budget, Error};

fn f(s: &str) -> Formula {
    parse_formula(s, &Budget::unlimited()).unwrap_or_else(|e| panic!("{s}: {e}"))
}

fn simp(s: &str) -> String {
    simplify(&f(s), &Budget::unlimited()).unwrap_or_else(|e| panic!("{s}: {e}")).to_string()
}

#[test]
fn hand_cases() {
    let table: &[(&str, &str)] = &[
        ("true and x > 0", "x > 0"),
        ("false or x > 0", "x > 0"),
        ("x > 0 and false", "false"),
        ("not not x > 0", "x > 0"),
        ("not (x > 0 and y < 0)", "x <= 0 or y >= 0"),
        ("x > 0 ==> y > 0", "x <= 0 or y > 0"),
        ("1/2*x - 3/4 >= 0", "2*x - 3 >= 0"),
        ("-x + y = 0", "x - y = 0"),
        ("6*x*y + 4*y > 0", "3*x*y + 2*y > 0"),
        ("x^2 >= 0", "true"),
        ("x^2 < 0", "false"),
        ("x^2 > 0", "x <> 0"),
        ("x^2 <= 0", "x = 0"),
        ("x^3 > 0", "x > 0"),
        ("x^2*y > 0", "x <> 0 and y > 0"),
        ("x^2*y >= 0", "x = 0 or y >= 0"),
        ("x^2*y = 0", "x = 0 or y = 0"),
        ("(x - y)^2 = 0", "x - y = 0"),
        ("(x + 1)^2*(y - 2) < 0", "x + 1 <> 0 and y - 2 < 0"),
        ("-(x + 1)^2 >= 0", "x + 1 = 0"),
        ("p < 0 and p <= 0", "p < 0"),
        ("p <= 0 and p >= 0", "p = 0"),
        ("p < 0 and p > 0", "false"),
        ("p < 0 or p > 0", "p <> 0"),
        ("p <= 0 or p > 0", "true"),
        ("p = 0 or p < 0", "p <= 0"),
        ("p <> 0 and p >= 0", "p > 0"),
        ("x - y < 0 and y - x < 0", "false"),
        ("x + y >= 0 and -2*x - 2*y >= 0", "x + y = 0"),
        ("x > 1 and x > 3", "x - 3 > 0"),
        ("x > 1 or x > 3", "x - 1 > 0"),
        ("x > 1 and x < 3", "x - 1 > 0 and x - 3 < 0"),
        ("x >= 1 and x <= 1", "x - 1 = 0"),
        ("x > 3 and x < 1", "false"),
        ("x + y > 1 and 2*x + 2*y < 1", "false"),
        ("x < 1 or x > 0", "true"),
        ("x <> 1 and x <> 2 and x = 1", "false"),
        ("x > 0 and (x < 0 or y > 0)", "x > 0 and y > 0"),
        ("x > 0 or (x <= 0 and y > 0)", "x > 0 or y > 0"),
        ("x > 0 and (x > 0 or y > 0)", "x > 0"),
        ("(a > 0 or b > 0) and (a > 0 or b > 0 or c > 0)", "a > 0 or b > 0"),
        ("x^2 + y^2 <= 0", "x = 0 and y = 0"),
        ("x^2 + y^4 > 0", "x <> 0 or y <> 0"),
        ("a^2 + 1 <= 0", "false"),
        ("(x^2 + 1)*y > 0", "y > 0"),
        ("a > 0 and a^2 - a > 0", "a - 1 > 0"),
        ("a <= 0 or a^2 - a <= 0", "a - 1 <= 0"),
        ("a = 0 and a*b + c > 0", "a = 0 and c > 0"),
        ("a <> 0 or 2*a*b*c - b^3 <= 0", "a <> 0 or b >= 0"),
        ("2*a = 1 and (a*b > 1 or b < 0)", "2*a - 1 = 0 and (b - 2 > 0 or b < 0)"),
        ("x > 0 <==> x > 0", "true"),
        ("x > 0 <==> true", "x > 0"),
        ("x > 0 <==> false", "x <= 0"),
        ("ex x: x > 0 and y > 0", "ex x: x > 0 and y > 0"),
        ("ex x: y > 0", "y > 0"),
        ("not ex x: x^2 + y < 0", "all x: x^2 + y >= 0"),
        ("ex x: x^2 >= 0", "true"),
        ("y > 0 and ex x: x*y > 0 and y > 0", "y > 0 and ex x: x > 0"),
    ];
    let mut bad = Vec::new();
    for (input, want) in table {
        let got = simp(input);
        if &got != want {
            bad.push(format!("{input}: got `{got}`, want `{want}`"));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn normalize_atom_forms() {
    let b = Budget::unlimited();
    let x = Var::new("x");
    let px = MPoly::var(x);
    // Constants fold.
    assert_eq!(normalize_atom(&Atom::new(MPoly::constant(Rat::from_i64(-2)), Rel::Lt), &b).unwrap(), Formula::True);
    assert_eq!(normalize_atom(&Atom::new(MPoly::zero(), Rel::Ne), &b).unwrap(), Formula::False);
    // Scaling by a negative rational flips the relation.
    let a = Atom::new(px.scale(&Rat::frac(-3, 7)), Rel::Le);
    assert_eq!(normalize_atom(&a, &b).unwrap(), Formula::atom(px.clone(), Rel::Ge));
    // A normal form is its own normal form.
    for s in ["x^4*y^3 - x^2*y^5 > 0", "(x^2 - y)^3*(x + y)^2 <= 0", "x*y*z <> 0", "(x - 1)^4 = 0"] {
        let g = simplify(&f(s), &b).unwrap();
        for atom in g.atoms() {
            assert_eq!(normalize_atom(atom, &b).unwrap(), Formula::Atom(atom.clone()), "{s}");
        }
    }
}

#[test]
fn budget_is_spent_and_checked() {
    let g = f("(x^2 - y)^3*(x + y)^2*(z - 1) <= 0 and (x > 0 or y < 1 or z = 2)");
    let b = Budget::unlimited();
    simplify(&g, &b).unwrap();
    assert!(b.spent() > 0);
    let small = Budget::new(5);
    match simplify(&g, &small) {
        Err(Error::Budget(e)) => assert!(!e.stage.is_empty()),
        other => panic!("a 5-step budget must run out, got {other:?}"),
    }
}

// ------------------------------------------------------------------------------------------
// Random formulas, degenerate-biased.

struct FGen {
    g: Gen,
    vars: Vec<Var>,
    pool: Vec<MPoly>,
}

impl FGen {
    fn small_poly(&mut self) -> MPoly {
        let n = self.g.range(1, 3);
        let mut terms = Vec::new();
        for _ in 0..n {
            let c = Rat::from_i64(*self.g.pick(&[1i64, -1, 2, -3, 1, 1]));
            let mut pairs = Vec::new();
            for &v in &self.vars {
                if self.g.chance(1, 3) {
                    pairs.push((v, self.g.range(1, 2) as u32));
                }
            }
            terms.push((c, Monomial::from_pairs(&pairs)));
        }
        if self.g.chance(1, 2) {
            terms.push((Rat::from_i64(self.g.range(-2, 2)), Monomial::one()));
        }
        MPoly::from_terms(terms)
    }
    fn new(seed_name: &str, seed: u64) -> FGen {
        let g = Gen::new(seed_name, seed);
        let vars = vec![Var::new("x"), Var::new("y"), Var::new("z")];
        FGen { g, vars, pool: Vec::new() }
    }
    fn refill(&mut self) {
        self.pool.clear();
        for _ in 0..3 {
            let p = self.small_poly();
            self.pool.push(p);
        }
        // Often a variable minus a constant, so that atoms fix variables to values.
        if self.g.chance(1, 2) {
            let v = *self.g.pick(&self.vars);
            let c = MPoly::constant(Rat::from_i64(self.g.range(-1, 1)));
            self.pool[0] = &MPoly::var(v) - &c;
        }
    }
    fn poly(&mut self) -> MPoly {
        let base = self.g.pick(&self.pool).clone();
        match self.g.below(10) {
            0 | 1 | 9 => base,
            2 => base.scale(&Rat::frac(self.g.range(-5, 5).max(1) * *self.g.pick(&[1, -1]), self.g.range(1, 4))),
            3 => -&base,
            4 => &base + &MPoly::constant(Rat::frac(self.g.range(-4, 4), self.g.range(1, 3))),
            5 => {
                let o = self.g.pick(&self.pool).clone();
                &base * &(&o * &o)
            }
            6 => {
                let v = *self.g.pick(&self.vars);
                &base * &MPoly::var(v).pow(self.g.range(1, 3) as u32)
            }
            7 if self.g.chance(1, 2) => MPoly::constant(Rat::from_i64(self.g.range(-1, 1))),
            _ => {
                let o = self.g.pick(&self.pool).clone();
                &base * &o
            }
        }
    }
    fn atom(&mut self) -> Formula {
        let rel = *self.g.pick(&Rel::ALL);
        Formula::atom(self.poly(), rel)
    }
    fn formula(&mut self, depth: u32) -> Formula {
        if depth == 0 || self.g.chance(1, 4) {
            return match self.g.below(24) {
                0 => Formula::True,
                1 => Formula::False,
                _ => self.atom(),
            };
        }
        match self.g.below(7) {
            0 | 1 => {
                let n = self.g.range(1, 4);
                Formula::And((0..n).map(|_| self.formula(depth - 1)).collect())
            }
            2 | 3 => {
                let n = self.g.range(1, 4);
                Formula::Or((0..n).map(|_| self.formula(depth - 1)).collect())
            }
            4 => Formula::Not(Box::new(self.formula(depth - 1))),
            5 => Formula::Implies(Box::new(self.formula(depth - 1)), Box::new(self.formula(depth - 1))),
            _ => Formula::Equiv(Box::new(self.formula(depth - 1)), Box::new(self.formula(depth - 1))),
        }
    }
    fn point(&mut self) -> Vec<(Var, Rat)> {
        let vars = self.vars.clone();
        vars.into_iter()
            .map(|v| {
                let r = match self.g.below(4) {
                    0 => Rat::from_i64(*self.g.pick(&[0i64, 1, -1, 2, -2])),
                    _ => self.g.rat(),
                };
                (v, r)
            })
            .collect()
    }
}

fn eval(f: &Formula, pt: &[(Var, Rat)]) -> bool {
    f.eval(&|v| pt.iter().find(|(w, _)| *w == v).map(|(_, r)| r.clone())).expect("quantifier-free, all assigned")
}

#[test]
fn random_formulas_are_equivalent_idempotent_and_reparse() {
    let mut fg = FGen::new("random_formulas", 0x5171_2026);
    let n = cases(600);
    let (mut before, mut after, mut points, mut constants) = (0usize, 0usize, 0usize, 0usize);
    for case in 0..n {
        fg.refill();
        let input = fg.formula(4);
        let b = Budget::unlimited();
        let out = simplify(&input, &b).unwrap_or_else(|e| panic!("case {case}: {input}: {e}"));
        before += input.atoms().len();
        after += out.atoms().len();
        assert!(out.is_quantifier_free());
        constants += usize::from(matches!(out, Formula::True | Formula::False));
        // Every output atom is in normal form.
        for a in out.atoms() {
            assert_eq!(normalize_atom(a, &b).unwrap(), Formula::Atom(a.clone()), "case {case}: atom {} of {out}", Formula::Atom(a.clone()));
        }
        for _ in 0..40 {
            let pt = fg.point();
            points += 1;
            assert_eq!(eval(&input, &pt), eval(&out, &pt), "case {case}: {input}\n  simplified to {out}\n  differ at {pt:?}");
        }
        let again = simplify(&out, &b).unwrap();
        assert_eq!(again, out, "case {case}: not idempotent: {input}\n  once: {out}\n  twice: {again}");
        let printed = out.to_string();
        let reparsed = parse_formula(&printed, &b).unwrap_or_else(|e| panic!("case {case}: `{printed}` does not parse: {e}"));
        assert_eq!(reparsed, out, "case {case}: `{printed}` re-parses to a different tree");
    }
    eprintln!("{n} formulas, {points} points; atoms {before} -> {after}; {constants} simplified to true/false");
    assert!(after < before, "simplification should shrink degenerate formulas on the whole");
    assert!(constants * 2 < n, "the generator should mostly make formulas that stay non-trivial");
}

/// Closed formulas in one variable with quantifiers: the exact one-variable decision of the
/// input and of the simplified formula agree.
#[test]
fn random_closed_quantified_formulas_keep_their_truth() {
    let mut fg = FGen::new("random_closed", 0x00C1_05ED);
    fg.vars = vec![Var::new("x")];
    let n = cases(150);
    let b = Budget::unlimited();
    let mut decided = 0;
    for case in 0..n {
        fg.refill();
        let body = fg.formula(3);
        let x = Var::new("x");
        let input = if fg.g.chance(1, 2) { Formula::Exists(vec![x], Box::new(body)) } else { Formula::Forall(vec![x], Box::new(body)) };
        let out = simplify(&input, &b).unwrap();
        let t_in = decide_closed(&input, &b).unwrap_or_else(|e| panic!("case {case}: {input}: {e}")).truth;
        let t_out = decide_closed(&out, &b).unwrap_or_else(|e| panic!("case {case}: {out}: {e}")).truth;
        assert_eq!(t_in, t_out, "case {case}: {input}\n  simplified to {out}");
        assert_eq!(simplify(&out, &b).unwrap(), out, "case {case}: not idempotent: {input}");
        decided += 1;
    }
    eprintln!("{decided} closed formulas decided before and after");
}

/// Quantified formulas with free variables: the quantifier stays, and the formula is unchanged
/// at every point where the body's truth can be decided by the one-variable decision.
#[test]
fn random_quantified_formulas_with_parameters() {
    let mut fg = FGen::new("random_quantified", 0x00A1_10E1);
    let n = cases(150);
    let b = Budget::unlimited();
    let x = Var::new("x");
    for case in 0..n {
        fg.refill();
        let body = fg.formula(3);
        let input = if fg.g.chance(1, 2) { Formula::Exists(vec![x], Box::new(body)) } else { Formula::Forall(vec![x], Box::new(body)) };
        let out = simplify(&input, &b).unwrap();
        assert_eq!(simplify(&out, &b).unwrap(), out, "case {case}: not idempotent: {input}");
        for _ in 0..5 {
            let pt = fg.point();
            let fix = |g: &Formula| -> Formula {
                g.map_atoms(&mut |a: &Atom| {
                    let mut p = a.poly.clone();
                    for (v, r) in &pt {
                        if *v != x {
                            p = p.subst_rat(*v, r);
                        }
                    }
                    Formula::atom(p, a.rel)
                })
            };
            let (fi, fo) = (fix(&input), fix(&out));
            let t_in = decide_closed(&fi, &b).unwrap_or_else(|e| panic!("case {case}: {fi}: {e}")).truth;
            let t_out = decide_closed(&fo, &b).unwrap_or_else(|e| panic!("case {case}: {fo}: {e}")).truth;
            assert_eq!(t_in, t_out, "case {case}: {input}\n  simplified to {out}\n  differ at {pt:?}");
        }
    }
}

/// Regression: sorting a junction's members prints each of them in full, at every level of
/// nesting, and that was not charged, so a deep formula over large members spent its time far
/// faster than its budget (a blow-up in `ex x, y, z, w` ran for minutes under the default
/// budget). The printing is now charged by length: the steps spent grow with the printed size
/// times the nesting depth.
#[test]
fn printing_nested_members_is_charged() {
    let big: Vec<String> = (0..40)
        .map(|i| {
            // Long coefficients: long to print, few terms to normalise.
            let atoms: Vec<String> =
                (0..6).map(|j| format!("{}{}*a^3*b^2 + {}*b*c^2 - {}*c > {}", 1000 + 7 * i + j, "7".repeat(300), 991 + i, 13 * j + 1, i * j)).collect();
            format!("({})", atoms.join(" and "))
        })
        .collect();
    let mut src = big.join(" or ");
    let depth = 6;
    for k in 0..depth {
        let op = if k % 2 == 0 { "and" } else { "or" };
        src = format!("(d{k} > 0 {op} ({src}))");
    }
    let phi = f(&src);
    let b = Budget::unlimited();
    let out = simplify(&phi, &b).unwrap();
    let printed = out.to_string().len() as u64;
    assert!(b.spent() >= depth as u64 * printed / 12, "{} steps for {printed} characters at depth {depth}", b.spent());
}

/// Square-free decompositions are kept between calls (virtual substitution simplifies the same
/// atoms again and again), charged as when they were computed: a second call on the same
/// formula, in this thread, gives the same result for the same steps, and a budget one step
/// short still runs out, so where a budget runs out does not depend on earlier calls.
#[test]
fn kept_decompositions_cost_what_they_cost_the_first_time() {
    let g = f("(x - y)^2*(x + y + 1) > 0 and (x^2 - y)^3*(x - 2*y) <= 0 or (a*x - y)^2*(a + y) = 0");
    let first = Budget::unlimited();
    let r1 = simplify(&g, &first).unwrap();
    let second = Budget::unlimited();
    let r2 = simplify(&g, &second).unwrap();
    assert_eq!(r1, r2);
    assert_eq!(first.spent(), second.spent());
    assert!(matches!(simplify(&g, &Budget::new(second.spent() - 1)), Err(Error::Budget(_))));
    // The decomposition was used: the squared factors are split off.
    assert!(r1.to_string().contains("x - y <> 0"), "{r1}");
}
