//! Exact feasible-parameter sets (`parameter_region`), chosen family members
//! (`family_parameters`) and continuity across waypoints (`continuity`), issue 12.
//!
//! Oracles independent of the QE engine's elimination: the region's formula is evaluated exactly
//! at random rational parameter points and compared with the exact one-variable decision of
//! that member (the planner's certification of a `family_parameters` choice, itself re-checked
//! by `verify` when feasible). Continuity is re-checked by exact rational evaluation written
//! here. Verdicts and exact values only; no timing.

mod common;
mod qe_common;
mod plan_common;

use plan_common::*;
use qe_common::parse;
use qeplan::api::{self, PlanRequest, VerifyRequest};
use qeplan::arith::Rat;
use qeplan::poly::Var;
use serde_json::{json, Value};

/// A small deterministic generator (no dependency): rationals n/d with |n| <= 60 d.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        self.0 >> 33
    }
    fn rat(&mut self, span: i64) -> Rat {
        let d = [1, 2, 3, 4, 7][(self.next() % 5) as usize];
        let n = (self.next() % (2 * span as u64 * d as u64 + 1)) as i64 - span * d;
        Rat::frac(n, d)
    }
}

/// The region's formula at `z`, exactly, against the member's own exact decision.
fn check_region_at_random_points(problem: Value, points: usize, span: i64) {
    let out = plan(problem.clone());
    let r = &out["segments"][0]["parameter_region"];
    assert!(r.is_object(), "a one-parameter family has a region: {out}");
    let formula = r["formula"].as_str().unwrap_or_else(|| panic!("computed: {}", r["reason"]));
    assert_eq!(r["exact"], true);
    let vars: Vec<String> = r["variables"].as_array().unwrap().iter().map(|v| v.as_str().unwrap().to_string()).collect();
    let f = parse(formula);
    // The witness (the planned member) lies in the region.
    if let Some(w) = r["witness"].as_array() {
        let w: Vec<Rat> = w.iter().map(rat).collect();
        let value = |v: Var| vars.iter().position(|n| n == v.name()).map(|i| w[i].clone());
        assert_eq!(f.eval(&value), Some(true), "the planned member is in the region {formula}");
    }
    let mut g = Lcg(12345);
    let (mut inside, mut outside) = (0, 0);
    for _ in 0..points {
        let z: Vec<Rat> = vars.iter().map(|_| g.rat(span)).collect();
        let value = |v: Var| vars.iter().position(|n| n == v.name()).map(|i| z[i].clone());
        let truth = f.eval(&value).expect("the formula is in the region's variables");
        let mut chosen = problem.clone();
        chosen["family_parameters"] = json!([{"segment": 0, "values": z.iter().map(|x| x.to_string()).collect::<Vec<_>>()}]);
        let member = plan(chosen.clone());
        let seg = &member["segments"][0];
        assert_eq!(seg["decision"] == "feasible", truth, "z = {z:?}: formula {formula} says {truth}, the member's decision: {}", seg["reason"]);
        if truth {
            inside += 1;
            assert_eq!(verify_back(&chosen, &member)["ok"], true);
        } else {
            outside += 1;
            assert!(seg["reason"].as_str().unwrap().contains("the chosen parameters"), "{}", seg["reason"]);
            assert_eq!(seg["duration_independent"], false, "one member failing says nothing about the family");
        }
    }
    assert!(inside > 0 && outside > 0, "the sample meets both sides ({inside} in, {outside} out)");
}

#[test]
fn a_one_parameter_region_in_scaled_mode_matches_every_members_exact_decision() {
    check_region_at_random_points(scene("curved-1d-overshoot-region"), 40, 400);
    // The drawing window shows the whole set: p = -311 and 311 are outside it, 310 inside
    // (the boundary is at about +-310.35).
    let out = plan(scene("curved-1d-overshoot-region"));
    let r = &out["segments"][0]["parameter_region"];
    let (lo, hi) = (rat(&r["window"][0][0]), rat(&r["window"][0][1]));
    assert!(lo < Rat::from_i64(-311) && hi > Rat::from_i64(311), "window {lo}..{hi}");
    let f = parse(r["formula"].as_str().unwrap());
    for (v, want) in [(-311, false), (310, true), (311, false)] {
        assert_eq!(f.eval(&|_| Some(Rat::from_i64(v))), Some(want), "p = {v}");
    }
}

#[test]
fn a_fixed_duration_region_includes_the_bounds() {
    let mut p = scene("curved-1d-overshoot-region");
    p["durations"] = json!(["2"]);
    p["velocity_bounds"] = json!([["-3", "3"]]);
    let out = plan(p.clone());
    let r = &out["segments"][0]["parameter_region"];
    assert_eq!(r["times_are"], "local time t in [0, T]");
    assert!(r["reason"].as_str().unwrap().contains("bounds"), "{}", r["reason"]);
    check_region_at_random_points(p, 30, 20);
}

#[test]
fn the_figure1_region_is_reported_with_its_parametrisation_or_an_honest_reason() {
    let out = plan(scene("curved-figure1-degree2-free"));
    let r = &out["segments"][0]["parameter_region"];
    assert_eq!(r["variables"], json!(["p", "q"]));
    assert_eq!(r["direction_inputs"].as_array().unwrap().len(), 2);
    // The witness reproduces the planned input at T = 1 (scaled): particular + p D1 + q D2.
    let w: Vec<Rat> = r["witness"].as_array().unwrap().iter().map(rat).collect();
    let seg = &out["segments"][0];
    let t = rat(&seg["duration"]);
    for axis in 0..2 {
        let part: Vec<Rat> = r["particular"][axis].as_array().unwrap().iter().map(rat).collect();
        for (j, c) in seg["input"][axis].as_array().unwrap().iter().enumerate() {
            let mut u1 = part[j].clone();
            for (i, wi) in w.iter().enumerate() {
                u1 += &(wi * &rat(&r["direction_inputs"][i][axis][j]));
            }
            // u_T(t) = u_1(t / T) / T^2: coefficient j scales by T^-(j + 2).
            assert_eq!(rat(c), &u1 * &t.pow_u(j as u32 + 2).recip().unwrap(), "axis {axis}, coefficient {j}");
        }
    }
    match r["formula"].as_str() {
        Some(f) => assert!(!f.is_empty()),
        None => assert!(r["reason"].as_str().unwrap().starts_with("not computed:"), "{}", r["reason"]),
    }
}

#[test]
fn a_chosen_member_that_meets_the_disk_fails_without_condemning_the_family() {
    let mut p = scene("curved-figure1-degree2-free");
    p["family_parameters"] = json!([{"segment": 0, "values": ["0", "0"]}]);
    let out = plan(p);
    assert_eq!(out["feasible"], false);
    let seg = &out["segments"][0];
    assert_eq!(seg["decision"], "infeasible");
    let reason = seg["reason"].as_str().unwrap();
    assert!(reason.contains("(p, q) = (0, 0)") && reason.contains("disk") && reason.contains("parameter_region"), "{reason}");
    assert_eq!(seg["duration_independent"], false);
    assert!(seg["failure"]["time"].is_object(), "the exact first contact: {}", seg["failure"]);
    assert_ne!(seg["parameter_set"]["formula"], "false");
    assert_eq!(seg["parameter_region"]["witness"], json!(["0", "0"]));
}

#[test]
fn a_chosen_member_that_avoids_the_disk_is_planned_and_verified() {
    let p0 = scene("curved-figure1-degree2-free");
    let w = plan(p0.clone())["segments"][0]["parameter_region"]["witness"].clone();
    let mut p = p0;
    p["family_parameters"] = json!([{"segment": 0, "values": w}]);
    let out = plan(p.clone());
    assert_eq!(out["feasible"], true, "{}", out["reason"]);
    assert_eq!(out["certificate"]["ok"], true);
    assert_eq!(verify_back(&p, &out)["ok"], true);
}

#[test]
fn bad_family_parameters_are_clear_errors_naming_the_field() {
    let base = scene("curved-figure1-degree2-free");
    let cases: Vec<(Value, &str)> = vec![
        (json!([{"segment": 0, "values": ["1"]}]), "family_parameters[0].values"),
        (json!([{"segment": 0, "values": ["1", "x"]}]), "family_parameters[0].values[1]"),
        (json!([{"segment": 3, "values": ["1", "2"]}]), "family_parameters[0].segment"),
        (json!([{"segment": 0, "values": ["1", "2"]}, {"segment": 0, "values": ["1", "2"]}]), "family_parameters[1].segment"),
        (json!([{"segment": 0, "values": ["1", "2"], "extra": 1}]), "family_parameters[0]"),
        (json!({"segment": 0}), "family_parameters"),
    ];
    for (fp, field) in cases {
        let mut p = base.clone();
        p["family_parameters"] = fp.clone();
        let e = plan_err(p);
        assert_eq!(e.code, "invalid_input", "{fp}: {e:?}");
        assert!(format!("{e:?}").contains(field), "{fp}: {e:?} should name {field}");
    }
    // A segment without a family (the paper's determined class).
    let mut p = scene("figure3-waypoint");
    p["family_parameters"] = json!([{"segment": 1, "values": ["1"]}]);
    let e = plan_err(p);
    assert!(format!("{e:?}").contains("family_parameters[0].segment") && format!("{e:?}").contains("no family"), "{e:?}");
}

#[test]
fn ten_waypoints_with_velocity_continuity_are_planned_smoothly_and_verified() {
    let p = scene("curved-10-waypoints-velocity-continuity");
    assert_eq!(p["waypoints"].as_array().unwrap().len(), 10);
    let out = plan(p.clone());
    assert_eq!(out["feasible"], true, "{}", out["reason"]);
    assert_eq!(out["certificate"]["ok"], true);
    let segs = out["segments"].as_array().unwrap();
    // Continuity of position and velocity at every waypoint, by exact evaluation; and a
    // non-zero waypoint velocity somewhere (rest at the waypoints meets the posts).
    let mut moving = false;
    for w in segs.windows(2) {
        let t = rat(&w[0]["duration"]);
        for axis in 0..2 {
            assert_eq!(eval(&coeffs(&w[0]["position"][axis]), &t), eval(&coeffs(&w[1]["position"][axis]), &Rat::zero()));
            let v_end = eval(&coeffs(&w[0]["velocity"][axis]), &t);
            assert_eq!(v_end, eval(&coeffs(&w[1]["velocity"][axis]), &Rat::zero()), "velocity continuity");
            moving |= !v_end.is_zero();
        }
    }
    assert!(moving);
    assert_eq!(verify_back(&p, &out)["ok"], true);
    // A trajectory with a velocity jump at a waypoint is refused by verify, naming continuity.
    let mut bad = out.clone();
    let seg1 = &mut bad["segments"][1];
    let mut x: Vec<Value> = seg1["position"][0].as_array().unwrap().clone();
    // Add t (1 - t)^2 * 0 + a velocity jump: x + t - 2 t^2 + t^3 keeps x(0), x(1) and x'(1), not x'(0).
    let t = rat(&seg1["duration"]);
    assert_eq!(t, Rat::one(), "the scene's segments have duration 1");
    for (j, d) in [(1usize, 1i64), (2, -2), (3, 1)] {
        while x.len() <= j {
            x.push(json!("0"));
        }
        x[j] = json!((&rat(&x[j]) + &Rat::from_i64(d)).to_string());
    }
    seg1["position"][0] = Value::Array(x);
    seg1.as_object_mut().unwrap().remove("velocity");
    seg1.as_object_mut().unwrap().remove("input");
    let report = verify_back(&p, &bad);
    assert_eq!(report["ok"], false);
    assert!(report["violations"].to_string().contains("continuity of the velocity at waypoints[0]"), "{report}");
    // Without continuity the same waypoints are at rest: the posts make it infeasible.
    let mut rest = p.clone();
    rest.as_object_mut().unwrap().remove("continuity");
    assert_eq!(plan(rest)["feasible"], false);
}

#[test]
fn a_coupled_failure_is_infeasible_only_with_a_certificate() {
    // A wall across the whole workspace between two waypoints: no shared velocity helps. Until
    // issue 12's whole-segment relaxation this was `unknown` (no finite time set refutes a wall);
    // now segment 1 alone with its shared velocity free is refuted over every time of the
    // segment, and `verify` rebuilds and re-decides that relaxation.
    let p = json!({"version": 1, "dimension": 2, "integrators": 2, "input_degree": 2, "continuity": "velocity",
        "start": {"position": ["0", "0"]}, "waypoints": [{"position": ["1", "0"]}], "goal": {"position": ["3", "0"]},
        "obstacles": [{"name": "wall", "region": "x >= 2 and x <= 21/10"}]});
    let out = plan(p.clone());
    assert_eq!(out["feasible"], false, "{}", out["reason"]);
    assert!(out["reason"].as_str().unwrap().contains("relaxation of the coupled problem"), "{}", out["reason"]);
    assert!(out["segments"][1]["curved"]["whole_segment"]["sentence"].is_string(), "{}", out["segments"][1]);
    let mut q = p.clone();
    q["infeasibility_certificate"] = json!({"segment": 1, "kind": "whole_segment"});
    let r = serde_json::to_value(api::verify(&VerifyRequest { problem: q, budget: None }).unwrap()).unwrap();
    assert_eq!(r["ok"], true, "{r}");
    // Without the budget for that sentence the planner must not claim infeasibility.
    let small = serde_json::to_value(api::plan(&PlanRequest { problem: p, budget: Some(BUDGET_TOO_SMALL) }).unwrap()).unwrap();
    assert!(small["feasible"].is_null(), "{}", small["reason"]);
    assert!(small["reason"].as_str().unwrap().contains("not a proof of infeasibility"), "{}", small["reason"]);
}

/// A plan budget under which the coupled wall's whole-segment relaxation runs out of its share.
const BUDGET_TOO_SMALL: u64 = 400_000;

#[test]
fn bad_continuity_inputs_are_clear_errors() {
    let base = scene("curved-10-waypoints-velocity-continuity");
    for (c, k, needle) in [(json!("smooth"), 2, "continuity"), (json!(1), 2, "continuity"), (json!("acceleration"), 2, "input_degree"), (json!("velocity"), 1, "velocity state")] {
        let mut p = base.clone();
        p["continuity"] = c.clone();
        p["integrators"] = json!(k);
        let e = plan_err(p);
        assert_eq!(e.code, "invalid_input", "{c}: {e:?}");
        assert!(format!("{e:?}").contains(needle), "{c}, {k} integrators: {e:?}");
    }
}

/// Regression: the paper's waypoint formulas took a shared (continuity) waypoint velocity as 0
/// silently; they now say they do not handle it.
#[test]
fn waypoint_formulas_refuse_shared_waypoint_states() {
    let p = scene("curved-10-waypoints-velocity-continuity");
    for form in ["11", "12", "segment"] {
        let e = api::formula(&api::FormulaRequest { problem: p.clone(), form: form.into(), syntax: None, segment: None, pattern: None, budget: None })
            .err()
            .unwrap_or_else(|| panic!("form {form} should be refused"));
        assert_eq!(e.code, "unsupported", "{form}: {e:?}");
        assert!(e.message.contains("continuity"), "{e:?}");
    }
    // The start-to-goal forms do not involve the waypoints.
    assert!(api::formula(&api::FormulaRequest { problem: p, form: "9".into(), syntax: None, segment: None, pattern: None, budget: None }).is_ok());
}

/// A corridor blocked by a disk after a waypoint whose velocity is shared: the second segment
/// alone, with that velocity and its duration free, is refuted over a finite time set, which
/// proves the coupled problem infeasible; `verify` re-checks the set on its own encoding (all
/// coefficients, the duration and the shared velocity unknown).
#[test]
fn a_coupled_problem_is_infeasible_only_with_a_certificate_that_verify_re_checks() {
    let p = scene("curved-continuity-corridor-infeasible");
    let out = plan(p.clone());
    assert_eq!(out["feasible"], false, "{}", out["reason"]);
    let seg = &out["segments"][1];
    assert_eq!(seg["decision"], "infeasible");
    let reason = seg["reason"].as_str().unwrap();
    assert!(reason.contains("shared waypoint velocities") && reason.contains("relaxation of the coupled problem"), "{reason}");
    let c = &seg["curved"];
    let mut q = p.clone();
    q["infeasibility_certificate"] = json!({"segment": 1, "times": c["times"], "times_are": c["times_are"]});
    let r = serde_json::to_value(api::verify(&VerifyRequest { problem: q.clone(), budget: None }).unwrap()).unwrap();
    assert_eq!(r["ok"], true, "{r}");
    assert!(r["method"].as_str().unwrap().contains("shared under continuity"), "{r}");
    q["infeasibility_certificate"]["times"] = json!([c["times"][0]]);
    let r = serde_json::to_value(api::verify(&VerifyRequest { problem: q, budget: None }).unwrap()).unwrap();
    assert_eq!(r["ok"], false, "one time is not enough: {r}");
    // Independently, by hand in the unscaled coordinates: x(t) = 1/2 + u t + a1 t^3/6 + a2 t^4/12,
    // y(t) = w t + b1 t^3/6 + b2 t^4/12 (a(0) = 0), at rest at (7/2, 0) at T.
    let times: Vec<Rat> = c["times"].as_array().unwrap().iter().map(rat).collect();
    let mut parts = vec![
        "T > 0".to_string(),
        "1/2 + u*T + a1*T^3/6 + a2*T^4/12 = 7/2".into(),
        "u + a1*T^2/2 + a2*T^3/3 = 0".into(),
        "w*T + b1*T^3/6 + b2*T^4/12 = 0".into(),
        "w + b1*T^2/2 + b2*T^3/3 = 0".into(),
    ];
    for s in &times {
        let x = format!("(1/2 + u*({s})*T + a1*(({s})*T)^3/6 + a2*(({s})*T)^4/12)");
        let y = format!("(w*({s})*T + b1*(({s})*T)^3/6 + b2*(({s})*T)^4/12)");
        parts.push(format!("({x} - 2)^2 + {y}^2 > 1 and {y} >= -1/2 and {y} <= 1/2 and {x} >= -2 and {x} <= 4"));
    }
    let text = parts.join(" and ");
    match api::qe(&api::QeRequest { formula: format!("ex T, u, w, a1, a2, b1, b2: {text}"), ..Default::default() }) {
        Ok(q) => assert_eq!(q.result, "false", "{text}"),
        Err(e) => eprintln!("qeplan qe on the seven-unknown encoding: {} (z3 decides below where installed)", e.message),
    }
    if qe_common::z3_available() {
        assert_eq!(qe_common::z3_check(&parse(&text)), "unsat", "{text}");
    } else {
        eprintln!("SKIP z3 part: z3 is not installed (scripts/setup.sh installs it)");
    }
}
