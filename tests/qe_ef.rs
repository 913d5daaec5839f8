//! The exists-forall decision (issue 12, `src/qe/ef/`) through `qe::eliminate` and the API.
//!
//! Oracles, independent of the search that found the certificate:
//! * a true verdict's witness: the sentence's body with the witness substituted, decided again
//!   by the one-variable decision ([`decide_closed`]), its equations evaluated exactly, and (when
//!   the repository's Python has z3) z3 on the closed univariate instance;
//! * a false verdict's time set: the finite relaxation re-decided by CAD alone (`Method::Cad`)
//!   and by z3 when present (the test prints when z3 is absent, and then proves nothing with it);
//! * small random sentences: the verdict compared with CAD's where CAD answers in a small budget.

mod common;
mod qe_common;

use std::collections::HashMap;
use std::time::Duration;

use qeplan::api;
use qeplan::arith::Rat;
use qeplan::budget::Budget;
use qeplan::error::Error;
use qeplan::logic::Formula;
use qeplan::poly::Var;
use qeplan::qe::{decide_closed, eliminate, DecidedBy, Method, QeOptions, QeOutput};

use qe_common::{parse, z3_available, z3_decide_sentence};

/// The paper's formula (10) for Figure 1 with free initial acceleration (anchors.md d.2 E3):
/// `x(s) = 1 + a0 s^2/2 + a1 s^3/6 + a2 s^4/12` (input `a0 + a1 s + a2 s^2`, from rest at
/// (1, 1)), scaled by 12; goal (4, 4) at rest at time `t`; `x, y >= 0` and the closed unit disk
/// at (2, 2) avoided on `[0, t]`.
const FORM10_FREE: &str = "ex t, a0, a1, a2, b0, b1, b2: all s: t > 0 and a2*t^4 + 2*a1*t^3 + 6*a0*t^2 - 36 = 0 and b2*t^4 + 2*b1*t^3 + 6*b0*t^2 - 36 = 0 and 2*a2*t^3 + 3*a1*t^2 + 6*a0*t = 0 and 2*b2*t^3 + 3*b1*t^2 + 6*b0*t = 0 and (0 <= s <= t ==> a2*s^4 + 2*a1*s^3 + 6*a0*s^2 + 12 >= 0 and b2*s^4 + 2*b1*s^3 + 6*b0*s^2 + 12 >= 0 and (a2*s^4 + 2*a1*s^3 + 6*a0*s^2 - 12)^2 + (b2*s^4 + 2*b1*s^3 + 6*b0*s^2 - 12)^2 > 144)";

/// The same with zero initial acceleration (`a(0) = 0`): the path is the straight diagonal
/// through the disk's centre (MATH.md section 3), so the sentence is false.
const FORM10_ZERO: &str = "ex t, a0, a1, a2, b0, b1, b2: all s: t > 0 and a0 = 0 and b0 = 0 and a2*t^4 + 2*a1*t^3 + 6*a0*t^2 - 36 = 0 and b2*t^4 + 2*b1*t^3 + 6*b0*t^2 - 36 = 0 and 2*a2*t^3 + 3*a1*t^2 + 6*a0*t = 0 and 2*b2*t^3 + 3*b1*t^2 + 6*b0*t = 0 and (0 <= s <= t ==> a2*s^4 + 2*a1*s^3 + 6*a0*s^2 + 12 >= 0 and b2*s^4 + 2*b1*s^3 + 6*b0*s^2 + 12 >= 0 and (a2*s^4 + 2*a1*s^3 + 6*a0*s^2 - 12)^2 + (b2*s^4 + 2*b1*s^3 + 6*b0*s^2 - 12)^2 > 144)";

/// The hand reduction of the same family to two parameters (MATH.md section 3): with the time
/// change `u = s/t`, each axis is `x0 + d*sigma_c(u)`, `sigma_c(u) = 3u^2 - 2u^3 + c u^2 (1-u)^2`
/// (the quartics from rest to rest), here `d = 3` and `c = alpha` for x, `beta` for y.
const FORM10_ALPHA_BETA: &str = "ex alpha, beta: all u: 0 <= u <= 1 ==> 1 + 3*(3*u^2 - 2*u^3 + alpha*u^2*(1 - u)^2) >= 0 and 1 + 3*(3*u^2 - 2*u^3 + beta*u^2*(1 - u)^2) >= 0 and (3*(3*u^2 - 2*u^3 + alpha*u^2*(1 - u)^2) - 1)^2 + (3*(3*u^2 - 2*u^3 + beta*u^2*(1 - u)^2) - 1)^2 > 1";

/// The default budget of `qeplan qe` (the speed target is met within it).
const QE_BUDGET: u64 = api::QE_DEFAULT_STEPS;

fn auto(src: &str, steps: u64) -> QeOutput {
    eliminate(&parse(src), &QeOptions::default(), &Budget::new(steps)).unwrap_or_else(|e| panic!("{src}: {e}"))
}

fn rat(s: &str) -> Rat {
    Rat::parse(s).unwrap()
}

/// Peel the sentence's leading `ex` blocks, substitute the witness, decide the rest exactly
/// (a different route from the decision's own certification on the prenex matrix).
fn witness_holds(src: &str, witness: &[(Var, Rat)]) -> bool {
    let mut f = parse(src);
    while let Formula::Exists(_, body) = f {
        f = *body;
    }
    let map: HashMap<Var, Rat> = witness.iter().cloned().collect();
    let inst = f.subst_free(&map);
    assert!(inst.free_vars().is_empty(), "{src}: the witness leaves {:?} free", inst.free_vars());
    let exact = decide_closed(&inst, &Budget::new(50_000_000)).unwrap().truth;
    if z3_available() {
        let z = z3_decide_sentence(&inst, Duration::from_secs(20));
        assert!(z.is_none() || z == Some(exact), "{src}: z3 says {z:?} on the instance, qeplan {exact}");
    }
    exact
}

/// A true verdict: decided by the exists-forall decision with a witness that holds.
fn check_true(src: &str, out: &QeOutput) -> Vec<(Var, Rat)> {
    assert_eq!(out.result, Formula::True, "{src}: {}", out.method);
    assert_eq!(out.decided_by, DecidedBy::ExistsForall, "{src}: {}", out.method);
    let ef = out.exists_forall.as_ref().expect("a certificate");
    assert!(ef.relaxation.is_none() && ef.times.is_empty());
    assert!(witness_holds(src, &ef.witness), "{src}: witness {:?} fails", ef.witness);
    let pt = out.point.as_ref().expect("the witness as the point");
    assert_eq!(pt.len(), ef.witness.len());
    ef.witness.clone()
}

/// A false verdict: the relaxation is false for CAD alone and for z3 (when present).
fn check_false(src: &str, out: &QeOutput) {
    assert_eq!(out.result, Formula::False, "{src}: {}", out.method);
    assert_eq!(out.decided_by, DecidedBy::ExistsForall, "{src}: {}", out.method);
    let ef = out.exists_forall.as_ref().expect("a certificate");
    assert!(!ef.times.is_empty() && ef.witness.is_empty());
    let relax = ef.relaxation.as_ref().expect("the relaxation");
    assert!(relax.is_closed() && !relax.to_string().contains("all "), "{relax}");
    let cad = eliminate(relax, &QeOptions { method: Method::Cad, ..QeOptions::default() }, &Budget::new(200_000_000));
    match cad {
        Ok(o) => assert_eq!(o.result, Formula::False, "{src}: CAD says the relaxation {relax} is {}", o.result),
        Err(Error::Budget(b)) => eprintln!("{src}: CAD did not re-decide the relaxation within its budget ({b})"),
        Err(e) => panic!("{src}: CAD on the relaxation: {e}"),
    }
    if z3_available() {
        let z = z3_decide_sentence(relax, Duration::from_secs(20));
        assert!(z != Some(true), "{src}: z3 finds the relaxation {relax} satisfiable");
    } else {
        eprintln!("z3 absent (no .venv python with z3): the relaxation of {src} was re-checked by CAD only");
    }
}

#[test]
fn formula_10_with_free_initial_acceleration_is_true_with_a_checked_witness() {
    let out = auto(FORM10_FREE, QE_BUDGET);
    let w = check_true(FORM10_FREE, &out);
    // The witness reaches (4, 4) at rest: the four equations, evaluated exactly.
    let get = |n: &str| w.iter().find(|(v, _)| v.name() == n).map(|(_, r)| r.clone()).unwrap();
    let (t, a0, a1, a2, b0, b1, b2) = (get("t"), get("a0"), get("a1"), get("a2"), get("b0"), get("b1"), get("b2"));
    assert!(t.is_positive());
    let p = |c2: &Rat, c3: &Rat, c4: &Rat| c4.clone() * t.pow_u(4) + rat("2") * c3.clone() * t.pow_u(3) + rat("6") * c2.clone() * t.pow_u(2);
    let v = |c2: &Rat, c3: &Rat, c4: &Rat| rat("2") * c4.clone() * t.pow_u(3) + rat("3") * c3.clone() * t.pow_u(2) + rat("6") * c2.clone() * t.clone();
    assert_eq!(p(&a0, &a1, &a2), rat("36"));
    assert_eq!(p(&b0, &b1, &b2), rat("36"));
    assert!(v(&a0, &a1, &a2).is_zero() && v(&b0, &b1, &b2).is_zero());
}

#[test]
fn the_issue_witness_satisfies_formula_10_as_encoded() {
    // Issue 12's witness (T = 1, a = (40, -168, 132), b = (-40, 312, -348), a0 the constant
    // term of the input, as in src/motion): a check of the encoding itself.
    let vals = [("t", "1"), ("a0", "40"), ("a1", "-168"), ("a2", "132"), ("b0", "-40"), ("b1", "312"), ("b2", "-348")];
    let w: Vec<(Var, Rat)> = vals.iter().map(|(n, v)| (Var::new(n), rat(v))).collect();
    assert!(witness_holds(FORM10_FREE, &w));
    // The same path in the alpha/beta form: alpha = 11/3, beta = -29/3 (x = 1 + 20 s^2 - 28 s^3 + 11 s^4).
    let ab = [(Var::new("alpha"), rat("11/3")), (Var::new("beta"), rat("-29/3"))];
    assert!(witness_holds(FORM10_ALPHA_BETA, &ab));
    // And the straight line (alpha = beta = 0) meets the disk.
    let straight = [(Var::new("alpha"), rat("0")), (Var::new("beta"), rat("0"))];
    assert!(!witness_holds(FORM10_ALPHA_BETA, &straight));
}

#[test]
fn formula_10_with_zero_initial_acceleration_is_false_with_a_time_set() {
    let out = auto(FORM10_ZERO, QE_BUDGET);
    check_false(FORM10_ZERO, &out);
    let ef = out.exists_forall.unwrap();
    // Half-way along the straight diagonal the robot is at (5/2, 5/2), inside the disk.
    assert_eq!(ef.times[0].fraction, rat("1/2"));
}

#[test]
fn formula_10_in_the_alpha_beta_form_is_true() {
    let out = auto(FORM10_ALPHA_BETA, QE_BUDGET);
    check_true(FORM10_ALPHA_BETA, &out);
}

#[test]
fn e1_style_bound_sentences_both_ways() {
    // Rest to rest over distance 3 with a(0) = 0 and |a| <= 1: needs T^2 >= 36 (anchors E1).
    let body = "T > 0 and 2*a1*T^3 + a2*T^4 = 36 and 3*a1*T^2 + 2*a2*T^3 = 0 and (0 <= s <= T ==> a1*s + a2*s^2 <= 1 and a1*s + a2*s^2 >= -1)";
    let free = format!("ex T, a1, a2: all s: {body}");
    let out = auto(&free, QE_BUDGET);
    let w = check_true(&free, &out);
    assert!(w[0].1.clone() * w[0].1.clone() >= rat("36"));
    // Tight: T <= 6 leaves T = 6 exactly, where |a| = 1 is reached at s = T.
    let tight = format!("ex T, a1, a2: all s: T <= 6 and {body}");
    let out = auto(&tight, QE_BUDGET);
    let w = check_true(&tight, &out);
    assert_eq!(w[0].1, rat("6"));
    // Too short: T <= 5.
    let short = format!("ex T, a1, a2: all s: T <= 5 and {body}");
    let out = auto(&short, QE_BUDGET);
    check_false(&short, &out);
}

#[test]
fn tangency_closed_obstacle_touched_is_false_open_is_true() {
    // The only path (c forced to 0) is the segment from (0, 0) to (1, 0); the unit disk centred
    // at (1/2, 1) touches it at (1/2, 0).
    let closed = "ex c: all t: c^2 <= 0 and (0 <= t <= 1 ==> (t - 1/2)^2 + (c*t*(1 - t) - 1)^2 > 1)";
    let out = auto(closed, QE_BUDGET);
    check_false(closed, &out);
    let open = "ex c: all t: c^2 <= 0 and (0 <= t <= 1 ==> (t - 1/2)^2 + (c*t*(1 - t) - 1)^2 >= 1)";
    let out = auto(open, QE_BUDGET);
    let w = check_true(open, &out);
    assert!(w[0].1.is_zero());
    // With an equation instead of c^2 <= 0: once `c = 0` is substituted no existential variable
    // is left, so the existing dispatch decides the universal sentence (the same both ways).
    let eq_closed = "ex c: all t: c = 0 and (0 <= t <= 1 ==> (t - 1/2)^2 + (c*t*(1 - t) - 1)^2 > 1)";
    assert_eq!(auto(eq_closed, QE_BUDGET).result, Formula::False);
    let eq_open = "ex c: all t: c = 0 and (0 <= t <= 1 ==> (t - 1/2)^2 + (c*t*(1 - t) - 1)^2 >= 1)";
    assert_eq!(auto(eq_open, QE_BUDGET).result, Formula::True);
    // A dependent variable (c from an equation with a parametric pivot, d searched): d = 1 forces
    // c = 0, the same tangency.
    let dep_closed = "ex c, d: all t: d^2 <= 1 and d >= 1 and d*c = 0 and (0 <= t <= 1 ==> (t - 1/2)^2 + (c*t*(1 - t) - 1)^2 > 1)";
    check_false(dep_closed, &auto(dep_closed, QE_BUDGET));
    let dep_open = "ex c, d: all t: d^2 <= 1 and d >= 1 and d*c = 0 and (0 <= t <= 1 ==> (t - 1/2)^2 + (c*t*(1 - t) - 1)^2 >= 1)";
    check_true(dep_open, &auto(dep_open, QE_BUDGET));
}

#[test]
fn several_guarded_conjuncts_with_their_own_ranges() {
    // ex a: all t: (0 <= t <= 1 ==> a*t <= 1) and (1 <= t <= 2 ==> a*t >= 1): a = 1 only.
    let s = "ex a: all t: (0 <= t <= 1 ==> a*t <= 1) and (1 <= t <= 2 ==> a*t >= 1)";
    let out = auto(s, QE_BUDGET);
    let w = check_true(s, &out);
    assert_eq!(w[0].1, rat("1"));
    let f = "ex a: all t: (0 <= t <= 1 ==> a*t < 1) and (1 <= t <= 2 ==> a*t >= 1)";
    check_false(f, &auto(f, QE_BUDGET));
}

#[test]
fn other_shapes_keep_the_existing_dispatch() {
    // No guard on t: not recognised, decided as before.
    let out = auto("ex x: all y: x^2 + y^2 >= x", QE_BUDGET);
    assert_eq!(out.result, Formula::True);
    assert_ne!(out.decided_by, DecidedBy::ExistsForall);
    assert!(out.exists_forall.is_none());
    // Two universal variables: not recognised either.
    let out = auto("ex x: all y, z: 0 <= y <= 1 ==> x + y*z^2 >= 0 or z > 5", QE_BUDGET);
    assert_ne!(out.decided_by, DecidedBy::ExistsForall);
    // Method ef refuses them with a clear error.
    let ef = QeOptions { method: Method::ExistsForall, ..QeOptions::default() };
    match eliminate(&parse("ex x: all y: x^2 + y^2 >= x"), &ef, &Budget::new(QE_BUDGET)) {
        Err(Error::Unsupported { what, alternative }) => {
            assert!(what.contains("ex c1, ..., cn: all t"), "{what}");
            assert!(alternative.is_some_and(|a| a.contains("auto")));
        }
        other => panic!("expected unsupported, got {other:?}"),
    }
    // Method ef decides the paper's sentence on its own.
    let out = eliminate(&parse(FORM10_ZERO), &ef, &Budget::new(QE_BUDGET)).unwrap();
    assert_eq!(out.result, Formula::False);
}

#[test]
fn budget_exhaustion_names_a_stage() {
    for steps in [1_000u64, 20_000, 200_000] {
        match eliminate(&parse(FORM10_FREE), &QeOptions::default(), &Budget::new(steps)) {
            Ok(out) => check_true(FORM10_FREE, &out),
            Err(Error::Budget(b)) => {
                assert!(!b.stage.is_empty());
                assert_eq!(b.limit, steps);
                continue;
            }
            Err(e) => panic!("{steps}: {e}"),
        };
    }
    let ef = QeOptions { method: Method::ExistsForall, ..QeOptions::default() };
    match eliminate(&parse(FORM10_FREE), &ef, &Budget::new(5_000)) {
        Err(Error::Budget(b)) => assert!(b.stage.starts_with("exists-forall") || b.reached.is_some_and(|r| r.contains("exists-forall")), "{}", b.stage),
        other => panic!("expected a budget error, got {other:?}"),
    }
}

#[test]
fn the_api_reply_carries_the_certificate() {
    let req = api::QeRequest { formula: FORM10_ZERO.to_string(), ..Default::default() };
    let r = api::qe(&req).unwrap();
    assert_eq!(r.truth, Some(false));
    let ef = r.exists_forall.expect("the certificate");
    assert_eq!(ef.kind, "time set");
    assert_eq!(ef.variable, "s");
    assert_eq!(ef.times[0].time, "1/2*t");
    assert!(ef.relaxation.is_some() && ef.witness.is_empty());
    let req = api::QeRequest { formula: FORM10_ALPHA_BETA.to_string(), ..Default::default() };
    let r = api::qe(&req).unwrap();
    let ef = r.exists_forall.expect("the certificate");
    assert_eq!(ef.kind, "witness");
    assert_eq!(ef.witness.len(), 2);
    let pt = r.point.expect("the point");
    assert_eq!(pt[0].exact, ef.witness[0].value);
    let json = serde_json::to_value(api::qe(&api::QeRequest { formula: "ex x: x > 0".into(), ..Default::default() }).unwrap()).unwrap();
    assert!(json.get("exists_forall").is_some_and(|v| v.is_null()));
}

/// Random `ex a, b: all t: 0 <= t <= 1 ==> p(a, b, t) > 0 (or >= 0)` with small integer
/// coefficients, compared with CAD where CAD answers in a small budget.
#[test]
fn random_small_sentences_agree_with_cad() {
    let mut g = common::Gen::new("qe_ef_random", 12);
    let cases = common::cases(24);
    let (mut compared, mut decided, mut falses) = (0, 0, 0);
    for _ in 0..cases {
        let mut terms = Vec::new();
        for (mono, _) in [("1", 0), ("a", 1), ("b", 1), ("t", 1), ("a*t", 2), ("b*t^2", 3), ("t^2", 2), ("a^2", 2), ("a*b*t", 3)] {
            if g.chance(2, 3) {
                terms.push(format!("({})*{mono}", g.range(-3, 3)));
            }
        }
        if terms.is_empty() {
            continue;
        }
        let rel = if g.chance(1, 2) { ">" } else { ">=" };
        let s = format!("ex a, b: all t: 0 <= t <= 1 ==> {} {rel} 0", terms.join(" + "));
        let f = parse(&s);
        let ours = eliminate(&f, &QeOptions::default(), &Budget::new(QE_BUDGET));
        let cad = eliminate(&f, &QeOptions { method: Method::Cad, ..QeOptions::default() }, &Budget::new(20_000_000));
        let ours = match ours {
            Ok(o) => o,
            Err(Error::Budget(_)) => continue,
            Err(e) => panic!("{s}: {e}"),
        };
        if ours.decided_by == DecidedBy::ExistsForall {
            decided += 1;
            if ours.result == Formula::True {
                check_true(&s, &ours);
            } else {
                falses += 1;
                check_false(&s, &ours);
            }
        } else {
            eprintln!("not by the exists-forall decision: {s}: {}", ours.method);
        }
        if let Ok(c) = cad {
            assert_eq!(ours.result, c.result, "{s}: ours ({}) against CAD", ours.method);
            compared += 1;
        }
    }
    eprintln!("{compared} of {cases} compared with CAD, {decided} decided by the exists-forall decision ({falses} false)");
    assert!(compared * 2 >= cases && decided * 2 >= cases, "compared {compared}, decided {decided} of {cases}");
}

/// Formula (10) as `qeplan formula --form 10` writes it for a scene (15 existential variables,
/// the states and boundary equations included): equations with constant pivots are substituted
/// first, and the closed tangency (the straight path touches the disk at an irrational time) is
/// refuted with an algebraic instance.
#[test]
fn generated_formula_10_for_the_scenes() {
    let scenes: [(&str, &str, bool); 4] = [
        ("curved-figure1-degree2-free", include_str!("../examples/scenes/curved-figure1-degree2-free.json"), true),
        ("figure1-direct", include_str!("../examples/scenes/figure1-direct.json"), false),
        ("tangent-closed", include_str!("../examples/scenes/tangent-closed.json"), false),
        ("tangent-open", include_str!("../examples/scenes/tangent-open.json"), true),
    ];
    for (name, scene, truth) in scenes {
        let text = api::formula(&api::FormulaRequest {
            problem: serde_json::from_str(scene).unwrap(),
            form: "10".into(),
            syntax: None,
            segment: None,
            pattern: None,
            budget: None,
        })
        .unwrap()
        .text;
        let src = text.trim();
        let out = auto(src, QE_BUDGET);
        eprintln!("{name}: {} ({})", out.result, out.method);
        if truth {
            check_true(src, &out);
        } else {
            check_false(src, &out);
        }
        if name == "tangent-closed" {
            let ef = out.exists_forall.unwrap();
            assert!(ef.times.iter().any(|i| i.algebraic.is_some()), "{:?}", ef.times);
        }
    }
}

/// Regressions found by the random sentences: (1) the clearance was unbounded (`3*a` grows with
/// `a`), so the search ran to huge coordinates and never certified; (2) a strict inequality
/// first fails at an irrational root, so the refinement found no rational violating time.
#[test]
fn regressions_unbounded_clearance_and_strict_first_root() {
    let unbounded = "ex a, b: all t: 0 <= t <= 1 ==> 3*a - t + 3*t^2 + a*b*t >= 0";
    check_true(unbounded, &auto(unbounded, QE_BUDGET));
    let strict = "ex a, b: all t: 0 <= t <= 1 ==> -a - b - 3*t + 3*b*t^2 - t^2 - 3*a^2 > 0";
    check_false(strict, &auto(strict, QE_BUDGET));
}

/// Method ef under a budget too small for the refinement's relaxation: the error reports the
/// request's limit (not the inner call's) and where the refinement was.
#[test]
fn method_ef_budget_error_reports_the_request_limit() {
    let ef = QeOptions { method: Method::ExistsForall, ..QeOptions::default() };
    // A budget the refinement's first round cannot finish: with a larger one the outcome
    // depends on how far the steps go (an undecided relaxation is `unsupported`; the
    // simplifier's shared atom cache made 300 000 steps reach that).
    match eliminate(&parse(FORM10_FREE), &ef, &Budget::new(30_000)) {
        Err(Error::Budget(b)) => {
            assert_eq!(b.limit, 30_000);
            assert!(b.reached.as_deref().is_some_and(|r| r.contains("exists-forall")), "{b}");
        }
        Ok(out) => {
            check_true(FORM10_FREE, &out);
        }
        Err(e) => panic!("{e}"),
    }
}
