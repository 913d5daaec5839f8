//! Curved families (issue 12, `src/motion/curved.rs`): Figure 1 with free coefficients, the
//! corridor whose family is proved infeasible over a finite time set, tangency, a narrow passage
//! between two disks, and a goal reachable only with a non-zero boundary velocity.
//!
//! Oracles independent of the planner's search: every feasible plan is fed back to `verify` (as
//! a problem with a `"trajectory"`), its boundary conditions and input are checked by exact
//! rational evaluation written here, and the obstacle is checked by z3 for every time
//! (`exists t in [0, T]: inside` must be `unsat`). The infeasibility certificate (a time set S) is
//! re-checked by z3 on its finite relaxation written independently of the planner's null-space
//! parametrisation (all input coefficients with the boundary equations as constraints). z3 parts
//! skip, loudly, only when it is not installed. Verdicts and exact certificates only; no timing.

mod common;
mod qe_common;
mod plan_common;

use plan_common::*;
use qe_common::{parse, z3_available, z3_check};
use qeplan::api::{self, PlanRequest, VerifyRequest};
use qeplan::arith::Rat;
use serde_json::{json, Value};

/// The polynomial with these coefficients in `t`, as formula text.
fn poly_text(c: &[Rat]) -> String {
    let parts: Vec<String> = c.iter().enumerate().map(|(i, x)| format!("({x})*t^{i}")).collect();
    if parts.is_empty() { "0".into() } else { parts.join(" + ") }
}

/// The checks every feasible single-segment curved plan must pass, independently of the planner.
fn check_feasible(problem: &Value, out: &Value, disks: &[(&str, &str, &str)]) {
    assert_eq!(out["feasible"], true, "{}", out["reason"]);
    assert_eq!(out["certificate"]["ok"], true);
    let seg = &out["segments"][0];
    assert_eq!(seg["decision"], "feasible");
    let t = rat(&seg["duration"]);
    let pos: Vec<Vec<Rat>> = seg["position"].as_array().unwrap().iter().map(coeffs).collect();
    let input: Vec<Vec<Rat>> = seg["input"].as_array().unwrap().iter().map(coeffs).collect();
    let k = problem["integrators"].as_u64().unwrap_or(2) as usize;
    let r = problem["input_degree"].as_u64().unwrap() as usize;
    for axis in 0..pos.len() {
        // Boundary conditions, exactly.
        let start = coeffs(&problem["start"]["position"]);
        let goal = coeffs(&problem["goal"]["position"]);
        assert_eq!(eval(&pos[axis], &Rat::zero()), start[axis]);
        assert_eq!(eval(&pos[axis], &t), goal[axis]);
        let v = deriv(&pos[axis]);
        let zero = Rat::zero();
        let v0 = problem["start"].get("velocity").map(|x| rat(&x[axis])).unwrap_or(zero.clone());
        let v1 = problem["goal"].get("velocity").map(|x| rat(&x[axis])).unwrap_or(zero.clone());
        assert_eq!(eval(&v, &Rat::zero()), v0);
        assert_eq!(eval(&v, &t), v1);
        // The input is the k-th derivative, of degree at most r; a(0) = 0 where asked.
        let mut d = pos[axis].clone();
        for _ in 0..k {
            d = deriv(&d);
        }
        while d.last().is_some_and(|x| x.is_zero()) {
            d.pop();
        }
        let mut u = input[axis].clone();
        while u.last().is_some_and(|x| x.is_zero()) {
            u.pop();
        }
        assert_eq!(d, u, "axis {axis}: the input is the position's derivative {k}");
        assert!(u.len() <= r + 1, "axis {axis}: input degree at most {r}");
        if problem["initial_acceleration"] == "zero" && k == 2 {
            assert!(u.first().is_none_or(|x| x.is_zero()), "a(0) = 0");
        }
    }
    // The curved report carries the exact witness (when the curved search decided).
    if !seg["curved"].is_null() {
        assert!(seg["curved"]["candidates_tried"].as_u64().unwrap() >= 1);
        let w = &seg["curved"]["witness_input"];
        assert_eq!(w.as_array().unwrap().len(), pos.len());
        for (axis, c) in w.as_array().unwrap().iter().enumerate() {
            let mut a = coeffs(c);
            while a.last().is_some_and(|x| x.is_zero()) {
                a.pop();
            }
            let mut u = input[axis].clone();
            while u.last().is_some_and(|x| x.is_zero()) {
                u.pop();
            }
            if seg["duration"] == "1" || out["segments"][0]["min_duration"].is_null() {
                assert_eq!(a, u, "the witness is the planned input (duration 1 or fixed)");
            }
        }
    }
    // Fed back to verify, the trajectory passes.
    let report = verify_back(problem, out);
    assert_eq!(report["ok"], true, "{report}");
    // z3: no time in [0, T] is inside a disk.
    if !z3_available() {
        eprintln!("SKIP z3 part: z3 is not installed (scripts/setup.sh installs it)");
        return;
    }
    for (cx, cy, rr) in disks {
        let x = poly_text(&pos[0]);
        let y = poly_text(&pos[1]);
        let f = parse(&format!("ex t: 0 <= t and t <= {t} and (({x}) - ({cx}))^2 + (({y}) - ({cy}))^2 <= ({rr})^2"));
        let qeplan::logic::Formula::Exists(_, body) = f else { panic!("ex") };
        assert_eq!(z3_check(&body), "unsat", "disk at ({cx}, {cy}) met");
    }
}

#[test]
fn figure1_degree2_free_initial_acceleration_is_feasible_and_certified() {
    let p = scene("curved-figure1-degree2-free");
    let out = plan(p.clone());
    check_feasible(&p, &out, &[("2", "2", "1")]);
    let c = &out["segments"][0]["curved"];
    assert!(c.is_object(), "decided by the curved search: {}", out["segments"][0]["reason"]);
    assert!(out["segments"][0]["reason"].as_str().unwrap().contains("certified"));
}

#[test]
fn figure1_degree3_and_4_zero_and_free_initial_acceleration_are_feasible() {
    for name in ["curved-figure1-degree3-zero", "curved-figure1-degree3-free", "curved-figure1-degree4-zero", "curved-figure1-degree4-free"] {
        let p = scene(name);
        let out = plan(p.clone());
        check_feasible(&p, &out, &[("2", "2", "1")]);
    }
}

#[test]
fn three_integrators_degree3_goes_around_the_disk() {
    let p = scene("curved-figure1-three-integrators-degree3");
    let out = plan(p.clone());
    check_feasible(&p, &out, &[("2", "2", "1")]);
}

#[test]
fn a_fixed_duration_with_acceleration_bounds_keeps_the_duration_and_the_bounds() {
    let mut p = scene("curved-figure1-degree2-free");
    p["durations"] = json!(["4"]);
    p["acceleration_bounds"] = json!([["-4", "4"], ["-4", "4"]]);
    let out = plan(p.clone());
    check_feasible(&p, &out, &[("2", "2", "1")]);
    assert_eq!(out["segments"][0]["duration"], "4");
    // |x''| <= 4 exactly at the samples an independent reader would pick (verify checks all t).
    for axis in 0..2 {
        let a = deriv(&deriv(&coeffs(&out["segments"][0]["position"][axis])));
        for j in 0..=16 {
            let v = eval(&a, &Rat::frac(j, 4));
            assert!(v.abs() <= Rat::from_i64(4), "axis {axis}, t = {j}/4: {v}");
        }
    }
}

#[test]
fn rest_to_rest_degree2_zero_initial_acceleration_collapses_to_the_line_and_stays_infeasible() {
    let out = plan(scene("figure1-direct"));
    assert_eq!(out["feasible"], false);
    assert_eq!(out["segments"][0]["duration_independent"], true);
    assert!(out["segments"][0]["curved"].is_null(), "a determined family needs no search");
}

/// The corridor's relaxation at the reported times, written independently: all six input
/// coefficients, the boundary equations as constraints, the positions at each time.
fn corridor_relaxation(times: &[Rat], t: &str) -> String {
    // x(s) = 1 + a0 s^2/2 + a1 s^3/6 + a2 s^4/12 (start at rest, duration t), same for y with b.
    let mut parts = vec![
        format!("1 + a0*({t})^2/2 + a1*({t})^3/6 + a2*({t})^4/12 = 4"),
        format!("a0*({t}) + a1*({t})^2/2 + a2*({t})^3/3 = 0"),
        format!("1 + b0*({t})^2/2 + b1*({t})^3/6 + b2*({t})^4/12 = 4"),
        format!("b0*({t}) + b1*({t})^2/2 + b2*({t})^3/3 = 0"),
    ];
    for s in times {
        let x = format!("(1 + a0*({s})^2/2 + a1*({s})^3/6 + a2*({s})^4/12)");
        let y = format!("(1 + b0*({s})^2/2 + b1*({s})^3/6 + b2*({s})^4/12)");
        parts.push(format!("({x} - 5/2)^2 + ({y} - 5/2)^2 > 1"));
        parts.push(format!("{y} - {x} <= 1/2 and {x} - {y} <= 1/2 and {x} >= 0 and {y} >= 0 and {x} <= 5 and {y} <= 5"));
    }
    parts.join(" and ")
}

#[test]
fn a_corridor_blocked_by_a_disk_is_infeasible_with_a_finite_time_set() {
    check_corridor(scene("curved-corridor-infeasible"), "1", "fractions s = t/T of the segment");
}

#[test]
fn the_corridor_with_a_fixed_duration_is_infeasible_at_local_times() {
    let mut p = scene("curved-corridor-infeasible");
    p["durations"] = json!(["4"]);
    p["acceleration_bounds"] = json!([["-4", "4"], ["-4", "4"]]);
    check_corridor(p, "4", "local time t in [0, T]");
}

fn check_corridor(p: Value, duration: &str, times_are: &str) {
    let out = plan(p);
    assert_eq!(out["feasible"], false, "{}", out["reason"]);
    let seg = &out["segments"][0];
    assert_eq!(seg["decision"], "infeasible");
    let c = &seg["curved"];
    let times: Vec<Rat> = c["times"].as_array().unwrap().iter().map(rat).collect();
    assert!(!times.is_empty() && times.len() <= 8);
    let t_end = Rat::parse(duration).unwrap();
    assert!(times.iter().all(|s| s.is_positive() && s < &t_end));
    assert_eq!(c["times_are"], times_are);
    assert!(seg["reason"].as_str().unwrap().contains("at some time in {"), "{}", seg["reason"]);
    assert_eq!(seg["parameter_set"]["formula"], "false");
    // The relaxation is false: decided again by qeplan on the independent encoding ...
    let text = corridor_relaxation(&times, duration);
    let sentence = format!("ex a0, a1, a2, b0, b1, b2: {text}");
    let qe = api::qe(&api::QeRequest { formula: sentence.clone(), ..Default::default() });
    match qe {
        Ok(q) => assert_eq!(q.result, "false", "{sentence}"),
        Err(e) => eprintln!("qeplan qe on the six-coefficient encoding: {} (z3 decides below)", e.message),
    }
    // ... and by z3.
    if !z3_available() {
        eprintln!("SKIP z3 part: z3 is not installed (scripts/setup.sh installs it)");
        return;
    }
    assert_eq!(z3_check(&parse(&text)), "unsat", "{text}");
    // A time set that is too small is not a certificate: at mid-time alone the family is free.
    let mid = &t_end * &Rat::frac(1, 2);
    assert_eq!(z3_check(&parse(&corridor_relaxation(&[mid], duration))), "sat");
}

/// The curved witness family member `x = 6 t^2 - 4 t^3`, `y = -16 (t^2 - 2 t^3 + t^4)` (degree-2
/// input with free a(0), rest to rest from (0, 0) to (2, 0), T = 1) touches `y = -1` exactly at
/// t = 1/2.
fn touching(region: &str) -> Value {
    json!({
        "version": 1, "dimension": 2, "integrators": 2, "input_degree": 2,
        "start": {"position": ["0", "0"]}, "goal": {"position": ["2", "0"]},
        "initial_acceleration": "free",
        "obstacles": [{"name": "half-plane", "region": region}],
        "trajectory": {"segments": [{"duration": "1",
            "position": [["0", "0", "6", "-4"], ["0", "0", "-16", "32", "-16"]]}]}
    })
}

#[test]
fn tangency_a_touched_closed_obstacle_is_a_collision_an_open_one_is_not() {
    let closed = api::verify(&VerifyRequest { problem: touching("y <= -1"), budget: None }).unwrap();
    let closed = serde_json::to_value(closed).unwrap();
    assert_eq!(closed["ok"], false);
    let v = &closed["violations"][0];
    assert_eq!(v["time"]["exact"], "1/2", "{v}");
    let open = api::verify(&VerifyRequest { problem: touching("y < -1"), budget: None }).unwrap();
    assert_eq!(serde_json::to_value(open).unwrap()["ok"], true);
    // The planner on the closed case: its witness does not touch (verify re-checks it).
    let mut p = touching("y <= -1 and x >= 1/2 and x <= 3/2");
    p.as_object_mut().unwrap().remove("trajectory");
    p["workspace"] = json!("y >= -1");
    let out = plan(p.clone());
    check_feasible(&p, &out, &[]);
}

#[test]
fn tangent_closed_scene_with_a_curved_family_goes_around() {
    let p = scene("curved-tangent-closed-degree3");
    let out = plan(p.clone());
    check_feasible(&p, &out, &[("1", "1", "1")]);
}

#[test]
fn a_narrow_passage_between_two_disks() {
    let p = scene("curved-narrow-passage");
    let out = plan(p.clone());
    check_feasible(&p, &out, &[("2", "2", "1"), ("2", "-1/2", "1")]);
}

#[test]
fn a_goal_reachable_only_with_a_non_zero_boundary_velocity() {
    let p = scene("curved-goal-velocity");
    let out = plan(p.clone());
    check_feasible(&p, &out, &[("2", "2", "1")]);
    // The same family at rest at the goal is the straight line through the disk.
    let mut rest = p.clone();
    rest["goal"]["velocity"] = json!(["0", "0"]);
    assert_eq!(plan(rest)["feasible"], false);
}

#[test]
fn a_small_budget_names_the_stage_it_ran_out_in() {
    let p = scene("curved-figure1-degree4-free");
    for steps in [50_000u64, 200_000, 1_000_000] {
        match api::plan(&PlanRequest { problem: p.clone(), budget: Some(steps) }) {
            Ok(out) => {
                let out = serde_json::to_value(out).unwrap();
                assert!(out["feasible"] == true || out["feasible"].is_null(), "{out}")
            }
            Err(e) => {
                assert_eq!(e.code, "budget_exceeded", "{e:?}");
                assert!(!e.message.is_empty());
                eprintln!("budget {steps}: {}", e.message);
            }
        }
    }
}

#[test]
fn the_cli_verify_re_checks_a_curved_plan_written_by_the_cli_plan() {
    let exe = env!("CARGO_BIN_EXE_qeplan");
    let path = format!("{}/examples/scenes/curved-figure1-degree2-free.json", env!("CARGO_MANIFEST_DIR"));
    let out = std::process::Command::new(exe).args(["plan", &path]).output().expect("qeplan runs");
    assert!(out.status.success());
    let planned: Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(planned["feasible"], true);
    let mut problem = scene("curved-figure1-degree2-free");
    problem["trajectory"] = json!({"segments": planned["segments"].as_array().unwrap().iter()
        .map(|s| json!({"duration": s["duration"], "position": s["position"], "input": s["input"]})).collect::<Vec<_>>()});
    let file = std::env::temp_dir().join(format!("qeplan-curved-verify-{}.json", std::process::id()));
    std::fs::write(&file, problem.to_string()).unwrap();
    let v = std::process::Command::new(exe).args(["verify", file.to_str().unwrap()]).output().expect("qeplan runs");
    let _ = std::fs::remove_file(&file);
    let report: Value = serde_json::from_slice(&v.stdout).expect("json");
    assert_eq!(report["ok"], true, "{report}");
    // A perturbed witness (the disk is met) is refused by the same command.
    let mut bad = problem.clone();
    bad["trajectory"]["segments"][0]["position"] = json!([["1", "0", "0", "12", "-9"], ["1", "0", "0", "12", "-9"]]);
    bad["trajectory"]["segments"][0]["input"] = json!([["0", "72", "-108"], ["0", "72", "-108"]]);
    let file = std::env::temp_dir().join(format!("qeplan-curved-verify-bad-{}.json", std::process::id()));
    std::fs::write(&file, bad.to_string()).unwrap();
    let v = std::process::Command::new(exe).args(["verify", file.to_str().unwrap()]).output().expect("qeplan runs");
    let _ = std::fs::remove_file(&file);
    let report: Value = serde_json::from_slice(&v.stdout).expect("json");
    assert_eq!(report["ok"], false, "the straight line through the disk: {report}");
    assert!(report["violations"].to_string().contains("disk"), "{report}");
}

/// Regression (e2e): an `unknown` from the duration search said why, but not that it is no proof
/// of infeasibility, as every other `unknown` does (the page relies on it). The scene is in fact
/// infeasible: at rest at both ends of the y axis (a(0) = 0, degree 2) the boundary equations
/// force `y = 0` for every duration, and the line `y = 0` touches the closed disk at `(1, 0)`;
/// no finite time set shows it (the contact moves with the duration), the whole-segment
/// sentence does. With a budget too small for that sentence the answer is the `unknown`.
#[test]
fn an_unknown_from_the_duration_search_says_it_is_not_a_proof() {
    let scene = serde_json::json!({ "version": 1, "dimension": 2, "integrators": 2, "input_degree": 2,
        "start": { "position": ["0", "0"], "velocity": ["1", "0"] }, "goal": { "position": ["2", "0"] },
        "acceleration_bounds": [["-1/10", "1/10"], ["-1/10", "1/10"]],
        "obstacles": [{ "name": "d", "region": "(x-1)^2+(y-1/2)^2<=1/4" }] });
    let out = plan(scene.clone());
    assert_eq!(out["feasible"], false, "{}", out["reason"]);
    assert!(out["segments"][0]["curved"]["whole_segment"]["sentence"].is_string(), "{}", out["segments"][0]["curved"]);
    let r = verify_certificate(&scene, json!({"segment": 0, "kind": "whole_segment"})).unwrap();
    assert_eq!(r["ok"], true, "{r}");
    let small = serde_json::to_value(api::plan(&PlanRequest { problem: scene, budget: Some(1_000_000) }).unwrap()).unwrap();
    assert!(small["feasible"].is_null(), "{}", small["reason"]);
    let reason = small["reason"].as_str().unwrap();
    assert!(reason.contains("not a proof of infeasibility") && reason.contains("ran out of its share"), "{reason}");
}

/// The corridor with a goal velocity `(1, 1)` and `a(0) = 0`: the family depends on its free
/// duration (item C of issue 12). The relaxation over the reported fractions, written
/// independently in the unscaled coordinates: `T` and the four input coefficients unknown, the
/// boundary equations as constraints, the positions at `t = s T`.
fn corridor_velocity_relaxation(times: &[Rat]) -> String {
    let mut parts = vec![
        "T > 0".to_string(),
        "1 + a1*T^3/6 + a2*T^4/12 = 4".into(),
        "a1*T^2/2 + a2*T^3/3 = 1".into(),
        "1 + b1*T^3/6 + b2*T^4/12 = 4".into(),
        "b1*T^2/2 + b2*T^3/3 = 1".into(),
    ];
    for s in times {
        let x = format!("(1 + a1*(({s})*T)^3/6 + a2*(({s})*T)^4/12)");
        let y = format!("(1 + b1*(({s})*T)^3/6 + b2*(({s})*T)^4/12)");
        parts.push(format!("({x} - 5/2)^2 + ({y} - 5/2)^2 > 1"));
        parts.push(format!("{y} - {x} <= 1/2 and {x} - {y} <= 1/2 and {x} >= 0 and {y} >= 0 and {x} <= 5 and {y} <= 5"));
    }
    parts.join(" and ")
}

#[test]
fn a_free_duration_family_is_proved_infeasible_for_every_duration() {
    let out = plan(scene("curved-corridor-goal-velocity-infeasible"));
    assert_eq!(out["feasible"], false, "{}", out["reason"]);
    let seg = &out["segments"][0];
    assert_eq!(seg["decision"], "infeasible");
    let reason = seg["reason"].as_str().unwrap();
    assert!(reason.contains("whatever its duration") && reason.contains("at some time in {"), "{reason}");
    let c = &seg["curved"];
    assert_eq!(c["times_are"], "fractions s = t/T of the segment");
    let times: Vec<Rat> = c["times"].as_array().unwrap().iter().map(rat).collect();
    assert!(!times.is_empty() && times.iter().all(|s| s.is_positive() && s < &Rat::one()));
    // Independent re-check 1: qeplan on the unscaled five-unknown encoding.
    let text = corridor_velocity_relaxation(&times);
    let q = api::qe(&api::QeRequest { formula: format!("ex T, a1, a2, b1, b2: {text}"), ..Default::default() }).unwrap();
    assert_eq!(q.result, "false");
    // Independent re-check 2, by CAD: solved by hand, A = a1 T^3 = 72 - 6T and B = a2 T^4 =
    // 12T - 108 (the same for b), so x(sT) = y(sT) = 1 + (12 - T) s^3 + (T - 9) s^4.
    let mut parts = vec!["T > 0".to_string()];
    for s in &times {
        let x = format!("(1 + (12 - T)*({s})^3 + (T - 9)*({s})^4)");
        parts.push(format!("2*({x} - 5/2)^2 > 1 and {x} >= 0 and {x} <= 5"));
    }
    let cad = api::qe(&api::QeRequest { formula: format!("ex T: {}", parts.join(" and ")), method: Some("cad".into()), ..Default::default() }).unwrap();
    assert_eq!(cad.result, "false", "{}", cad.method);
    // A smaller set is no certificate: at the first fraction alone a duration works.
    let one = api::qe(&api::QeRequest { formula: format!("ex T, a1, a2, b1, b2: {}", corridor_velocity_relaxation(&times[..1])), ..Default::default() }).unwrap();
    assert_eq!(one.result, "true");
    if z3_available() {
        assert_eq!(z3_check(&parse(&text)), "unsat", "{text}");
    } else {
        eprintln!("SKIP z3 part: z3 is not installed (scripts/setup.sh installs it)");
    }
}

/// Figure 1 with `a(0) = 0` arriving with velocity `(0, -4)`, any duration: every duration
/// meets the disk, at a fraction that tends to 0 as `T` grows, so no finite set of fractions is a
/// certificate. Solved here by hand in the unscaled coordinates (`a0 = b0 = 0`): `a1 = 72/T^3`,
/// `a2 = -108/T^4`, `b1 = (24 T + 72)/T^3`, `b2 = -(48 T + 108)/T^4`, so at `t = s T`
/// `x = 1 + 12 s^3 - 9 s^4` and `y = x + 4 T s^3 (1 - s)`.
fn figure1_goal_velocity_by_hand(t: &Rat) -> [Rat; 4] {
    let q = |n: i64| Rat::from_i64(n);
    let (t3, t4) = (t.pow_u(3), t.pow_u(4));
    let div = |a: Rat, b: &Rat| &a * &b.recip().unwrap();
    [div(q(72), &t3), div(q(-108), &t4), div(&(&q(24) * t) + &q(72), &t3), div(-(&(&q(48) * t) + &q(108)), &t4)]
}

#[test]
fn a_free_duration_escaping_every_finite_time_set_is_decided_on_the_whole_segment() {
    let p = scene("curved-figure1-goal-velocity-infeasible");
    let out = plan(p.clone());
    assert_eq!(out["feasible"], false, "{}", out["reason"]);
    let seg = &out["segments"][0];
    assert_eq!(seg["decision"], "infeasible");
    let reason = seg["reason"].as_str().unwrap();
    assert!(reason.contains("whatever its duration") && reason.contains("whole-segment sentence") && reason.contains("before it: ") && reason.contains("without a proof either way"), "{reason}");
    let whole = &seg["curved"]["whole_segment"];
    let sentence = whole["sentence"].as_str().expect("the whole-segment certificate");
    assert!(whole["method"].as_str().unwrap().contains("cylindrical algebraic decomposition"), "{whole}");
    assert!(sentence.starts_with("ex T: T > 0 and all s: "), "{sentence}");
    // The hand solution meets the unscaled boundary equations and gives the positions above
    // (exact rational evaluation at a few durations and fractions).
    for t in ["1/3", "1", "7/2", "40"].map(|x| Rat::parse(x).unwrap()) {
        let [a1, a2, b1, b2] = figure1_goal_velocity_by_hand(&t);
        let pos = |c1: &Rat, c2: &Rat, tt: &Rat| eval(&[Rat::one(), Rat::zero(), Rat::zero(), c1 * &Rat::frac(1, 6), c2 * &Rat::frac(1, 12)], tt);
        let vel = |c1: &Rat, c2: &Rat, tt: &Rat| eval(&[Rat::zero(), Rat::zero(), c1 * &Rat::frac(1, 2), c2 * &Rat::frac(1, 3)], tt);
        assert_eq!((pos(&a1, &a2, &t), vel(&a1, &a2, &t)), (Rat::from_i64(4), Rat::zero()));
        assert_eq!((pos(&b1, &b2, &t), vel(&b1, &b2, &t)), (Rat::from_i64(4), Rat::from_i64(-4)));
        for s in ["1/5", "1/2", "9/10"].map(|x| Rat::parse(x).unwrap()) {
            let x = eval(&[Rat::one(), Rat::zero(), Rat::zero(), Rat::from_i64(12), Rat::from_i64(-9)], &s);
            let y = &x + &(&(&Rat::from_i64(4) * &t) * &(&s.pow_u(3) * &(&Rat::one() - &s)));
            let ts = &s * &t;
            assert_eq!((pos(&a1, &a2, &ts), pos(&b1, &b2, &ts)), (x, y));
        }
    }
    let x = "(1 + 12*s^3 - 9*s^4)";
    let y = format!("({x} + 4*T*s^3*(1 - s))");
    let hand = format!("({x} - 2)^2 + ({y} - 2)^2 > 1 and {x} >= 0 and {y} >= 0");
    // The planner's body agrees with the hand-written one at every duration and fraction (z3) ...
    let body = sentence.split_once("all s: ").unwrap().1;
    let agree = format!("T > 0 and s >= 0 and s <= 1 and not (({body}) <==> ({hand}))");
    if z3_available() {
        assert_eq!(z3_check(&parse(&agree)), "unsat", "{agree}");
    } else {
        eprintln!("SKIP z3 part: z3 is not installed (scripts/setup.sh installs it)");
    }
    // ... and qeplan's CAD decides the hand-written sentence false.
    let cad = api::qe(&api::QeRequest { formula: format!("ex T: T > 0 and all s: (s < 0 or s > 1 or ({hand}))"), method: Some("cad".into()), ..Default::default() }).unwrap();
    assert_eq!(cad.result, "false", "{}", cad.method);
    // verify rebuilds the sentence from the problem and decides it again.
    let cert = json!({"segment": 0, "kind": "whole_segment", "sentence": sentence, "method": whole["method"]});
    let r = verify_certificate(&p, cert).unwrap_or_else(|e| panic!("{e:?}"));
    assert_eq!(r["ok"], true, "{r}");
    assert!(r["method"].as_str().unwrap().contains("rebuilt from the problem independently of the planner's search"), "{r}");
    // Without the sentence it is rebuilt all the same.
    let r = verify_certificate(&p, json!({"segment": 0, "kind": "whole_segment"})).unwrap();
    assert_eq!(r["ok"], true, "{r}");
}

/// Three integrators, input degree 2, arriving with velocity `(0, -4)` (issue 12: free durations
/// with three integrators answered unknown). The refinement over fractions is built for two
/// integrators; the whole-segment sentence is linear in the scaled coordinates here (the boundary
/// accelerations are 0) and CAD decides it. By hand, at the fraction `s`: `x = 1 + 30 s^3 - 45
/// s^4 + 18 s^5` (at rest at both ends, `x''(0) = x''(1) = 0`) and `y = x + T d(s)` with `d = 16
/// s^3 - 28 s^4 + 12 s^5`, `d(1) = d''(1) = 0`, `d'(1) = -4` (the scaled velocity `T v`).
#[test]
fn a_free_duration_with_three_integrators_is_decided_on_the_whole_segment() {
    let p = scene("curved-figure1-three-integrators-goal-velocity-infeasible");
    let x = [1, 0, 0, 30, -45, 18].map(Rat::from_i64);
    let d = [0, 0, 0, 16, -28, 12].map(Rat::from_i64);
    let (zero, one) = (Rat::zero(), Rat::one());
    for (c, end) in [(&x[..], [Rat::from_i64(4), zero.clone(), zero.clone()]), (&d[..], [zero.clone(), Rat::from_i64(-4), zero.clone()])] {
        let (c1, c2) = (deriv(c), deriv(&deriv(c)));
        assert_eq!([eval(c, &one), eval(&c1, &one), eval(&c2, &one)], end);
        assert_eq!([eval(&c1, &zero), eval(&c2, &zero)], [zero.clone(), zero.clone()]);
    }
    let out = plan(p.clone());
    assert_eq!(out["feasible"], false, "{}", out["reason"]);
    let seg = &out["segments"][0];
    let reason = seg["reason"].as_str().unwrap();
    assert!(reason.contains("whatever its duration") && reason.contains("c_j T^(j+3)") && reason.contains("built for chains of two integrators only"), "{reason}");
    let sentence = seg["curved"]["whole_segment"]["sentence"].as_str().expect("the whole-segment certificate");
    let body = sentence.split_once("all s: ").unwrap().1;
    let (xs, ys) = ("(1 + 30*s^3 - 45*s^4 + 18*s^5)", "(1 + 30*s^3 - 45*s^4 + 18*s^5 + T*(16*s^3 - 28*s^4 + 12*s^5))");
    let hand = format!("({xs} - 2)^2 + ({ys} - 2)^2 > 1 and {xs} >= 0 and {ys} >= 0");
    let agree = format!("T > 0 and s >= 0 and s <= 1 and not (({body}) <==> ({hand}))");
    if z3_available() {
        assert_eq!(z3_check(&parse(&agree)), "unsat", "{agree}");
    } else {
        eprintln!("SKIP z3 part: z3 is not installed (scripts/setup.sh installs it)");
    }
    let r = verify_certificate(&p, json!({"segment": 0, "kind": "whole_segment", "sentence": sentence})).unwrap_or_else(|e| panic!("{e:?}"));
    assert_eq!(r["ok"], true, "{r}");
    // Four integrators with input degree 2: no input joins the two states for any duration (the
    // boundary equations are inconsistent), which verify re-checks.
    let mut four = p.clone();
    four["integrators"] = json!(4);
    let out = plan(four.clone());
    assert_eq!(out["feasible"], false, "{}", out["reason"]);
    assert!(out["segments"][0]["reason"].as_str().unwrap().contains("have no solution: no input of this degree joins the two states for any duration"), "{}", out["reason"]);
    let r = verify_certificate(&four, json!({"segment": 0, "kind": "whole_segment"})).unwrap();
    assert_eq!(r["ok"], true, "{r}");
    // With input degree 3 the family has room: a certified path (found by the duration search).
    let mut wider = p.clone();
    wider["input_degree"] = json!(3);
    let out = plan(wider.clone());
    assert_eq!(out["feasible"], true, "{}", out["reason"]);
    assert_eq!(verify_back(&wider, &out)["ok"], true);
}

#[test]
fn a_tampered_whole_segment_certificate_is_rejected() {
    let p = scene("curved-figure1-goal-velocity-infeasible");
    let out = plan(p.clone());
    let whole = &out["segments"][0]["curved"]["whole_segment"];
    let sentence = whole["sentence"].as_str().unwrap();
    // A sentence that is not the problem's (the disk shrunk in the text): reported, not decided.
    let tampered = sentence.replacen(" + 1 <= 0", " + 3/4 <= 0", 1);
    assert_ne!(tampered, sentence, "{sentence}");
    let r = verify_certificate(&p, json!({"segment": 0, "kind": "whole_segment", "sentence": tampered, "method": whole["method"]})).unwrap();
    assert_eq!(r["ok"], false, "{r}");
    assert!(r["violations"][0]["message"].as_str().unwrap().contains("not the whole-segment sentence of this problem"), "{r}");
    // The certificate against a problem it does not hold for (a smaller disk the family clears):
    // the rebuilt sentence is true, so it is no certificate.
    let mut small = p.clone();
    small["obstacles"][0]["region"] = json!("(x-2)^2 + (y-2)^2 <= 1/100");
    let r = verify_certificate(&small, json!({"segment": 0, "kind": "whole_segment"})).unwrap();
    assert_eq!(r["ok"], false, "{r}");
    assert!(r["violations"][0]["message"].as_str().unwrap().contains("not a certificate"), "{r}");
    // Malformed: the field is named.
    for (cert, field) in [
        (json!({"segment": 0, "kind": "whole"}), "infeasibility_certificate.kind"),
        (json!({"segment": 0, "kind": "whole_segment", "sentence": 3}), "infeasibility_certificate.sentence"),
        (json!({"segment": 0, "kind": "whole_segment", "times": ["1/2"]}), "infeasibility_certificate.times"),
    ] {
        let e = verify_certificate(&p, cert.clone()).err().unwrap_or_else(|| panic!("{cert} should be refused"));
        assert_eq!(e.field.as_deref(), Some(field), "{cert}: {e:?}");
    }
}

fn verify_certificate(problem: &Value, cert: Value) -> Result<Value, api::ApiError> {
    let mut p = problem.clone();
    p["infeasibility_certificate"] = cert;
    api::verify(&VerifyRequest { problem: p, budget: None }).map(|r| serde_json::to_value(r).unwrap())
}

/// Item 6 of issue 12: `verify` re-checks a time-set certificate from plan's reply on its own
/// relaxation (all input coefficients unknown, the boundary equations as constraints).
#[test]
fn verify_re_checks_each_kind_of_time_set_certificate_and_refuses_a_too_small_one() {
    let mut fixed = scene("curved-corridor-infeasible");
    fixed["durations"] = json!(["4"]);
    for p in [scene("curved-corridor-infeasible"), fixed, scene("curved-corridor-goal-velocity-infeasible")] {
        let out = plan(p.clone());
        assert_eq!(out["feasible"], false, "{}", out["reason"]);
        let c = &out["segments"][0]["curved"];
        let cert = json!({"segment": 0, "times": c["times"], "times_are": c["times_are"]});
        let r = verify_certificate(&p, cert).unwrap_or_else(|e| panic!("{e:?}"));
        assert_eq!(r["ok"], true, "{r}");
        assert!(r["method"].as_str().unwrap().contains("independently of the planner's search"), "{r}");
        let small = json!({"segment": 0, "times": [c["times"][0]], "times_are": c["times_are"]});
        let r = verify_certificate(&p, small).unwrap();
        assert_eq!(r["ok"], false, "one time is no certificate: {r}");
        assert!(r["violations"][0]["message"].as_str().unwrap().contains("not a certificate"), "{r}");
    }
}

#[test]
fn bad_certificates_are_clear_errors() {
    let p = scene("curved-corridor-infeasible");
    let cases = [
        (json!({"segment": 1, "times": ["1/2"]}), "infeasibility_certificate.segment"),
        (json!({"segment": 0, "times": []}), "infeasibility_certificate.times"),
        (json!({"segment": 0, "times": ["3/2"]}), "infeasibility_certificate.times[0]"),
        (json!({"segment": 0, "times": ["x"]}), "infeasibility_certificate.times[0]"),
        (json!({"segment": 0, "times": ["1/2"], "times_are": "local time t in [0, T]"}), "infeasibility_certificate.times_are"),
        (json!({"segment": 0, "times": ["1/2"], "times_are": "seconds"}), "infeasibility_certificate.times_are"),
        (json!({"segment": 0, "times": ["1/2"], "extra": 1}), "infeasibility_certificate.extra"),
    ];
    for (cert, field) in cases {
        let e = verify_certificate(&p, cert.clone()).err().unwrap_or_else(|| panic!("{cert} should be refused"));
        assert_eq!(e.code, "invalid_input", "{cert}: {e:?}");
        assert_eq!(e.field.as_deref(), Some(field), "{cert}: {e:?}");
    }
    let mut both = p.clone();
    both["trajectory"] = json!({"segments": []});
    let e = verify_certificate(&both, json!({"segment": 0, "times": ["1/2"]})).err().unwrap();
    assert!(e.message.contains("trajectory"), "{e:?}");
}

/// Issue 12's whole-segment fallback where a refinement over finite time sets cannot close: a
/// wall that every path crosses (a rest-to-rest family, a fixed duration, segments coupled by
/// velocity continuity) and a closed point every path passes. At any finite set of times some
/// member of the family is off the wall (its free coefficient pushes it far away there), so no
/// time set is a certificate; the sentence over every time of the segment is false. Checked
/// here: the verdict, the segment, `verify` re-deciding the certificate from the problem, a
/// tampered sentence rejected, and the certificate refused against a problem it does not hold
/// for (the obstacle moved off the path).
fn check_whole_segment_verdict(p: &Value, segment: usize) -> Value {
    let out = plan(p.clone());
    assert_eq!(out["feasible"], false, "{}", out["reason"]);
    assert_eq!(out["infeasibility"]["segment"], segment, "{}", out["reason"]);
    let whole = &out["segments"][segment]["curved"]["whole_segment"];
    let sentence = whole["sentence"].as_str().unwrap_or_else(|| panic!("a whole-segment certificate: {}", out["segments"][segment]));
    assert!(whole["method"].as_str().unwrap().contains("cylindrical algebraic decomposition"), "{whole}");
    let cert = json!({"segment": segment, "kind": "whole_segment", "sentence": sentence, "method": whole["method"]});
    let r = verify_certificate(p, cert).unwrap_or_else(|e| panic!("{e:?}"));
    assert_eq!(r["ok"], true, "{r}");
    assert!(r["method"].as_str().unwrap().contains("independently of the planner's search"), "{r}");
    // A closed inequality made strict in the text: not the problem's sentence, not decided.
    let tampered = sentence.replacen("<= 0", "< 0", 1);
    assert_ne!(tampered, sentence);
    let r = verify_certificate(p, json!({"segment": segment, "kind": "whole_segment", "sentence": tampered})).unwrap();
    assert_eq!(r["ok"], false, "{r}");
    assert!(r["violations"][0]["message"].as_str().unwrap().contains("not the whole-segment sentence of this problem"), "{r}");
    // The obstacle moved off the path: the rebuilt sentence is true, so no certificate.
    let mut moved = p.clone();
    moved["obstacles"][0]["region"] = json!("x >= 10");
    let r = verify_certificate(&moved, json!({"segment": segment, "kind": "whole_segment"})).unwrap();
    assert_eq!(r["ok"], false, "{r}");
    assert!(r["violations"][0]["message"].as_str().unwrap().contains("not a certificate"), "{r}");
    // The refinement's last time set is no certificate (verify's own relaxation, every input
    // coefficient unknown): the whole segment was needed.
    let c = &out["segments"][segment]["curved"];
    let r = verify_certificate(p, json!({"segment": segment, "times": c["times"], "times_are": c["times_are"]})).unwrap();
    assert_eq!(r["ok"], false, "{r}");
    assert!(r["violations"][0]["message"].as_str().unwrap().contains("not a certificate"), "{r}");
    out
}

/// The refinement's last time set is no certificate either (z3, independently): the 1-D wall
/// family `x(s) = 12 s^2 - 8 s^3 + a (s^2 - 2 s^3 + s^4) / 12` (rest to rest from 0 to 4, free
/// `a(0)`, `T = 1`) is off the wall at every time of `S` for some `a`.
fn wall_relaxation_is_sat(times: &[Rat]) {
    if !z3_available() {
        eprintln!("SKIPPED (z3 not installed): the 1-D wall relaxation");
        return;
    }
    let parts: Vec<String> = times
        .iter()
        .map(|s| format!("not (12*({s})^2 - 8*({s})^3 + a*(({s})^2 - 2*({s})^3 + ({s})^4)/12 >= 1 and 12*({s})^2 - 8*({s})^3 + a*(({s})^2 - 2*({s})^3 + ({s})^4)/12 <= 2)"))
        .collect();
    assert_eq!(z3_check(&parse(&format!("ex a: {}", parts.join(" and ")))), "sat");
}

#[test]
fn a_rest_to_rest_family_whose_time_sets_do_not_close_is_decided_on_the_whole_segment() {
    let p = scene("curved-wall-rest-to-rest-infeasible");
    let out = check_whole_segment_verdict(&p, 0);
    let c = &out["segments"][0]["curved"];
    assert_eq!(c["times_are"], "fractions s = t/T of the segment", "{c}");
    let reason = out["reason"].as_str().unwrap();
    assert!(reason.contains("whatever its duration") && reason.contains("time change"), "{reason}");
    // The body is the hand-written family's: the sentence names the one parameter A2 = a.
    let sentence = c["whole_segment"]["sentence"].as_str().unwrap();
    assert!(sentence.starts_with("ex A2: all s:"), "{sentence}");
    wall_relaxation_is_sat(&coeffs(&c["times"]));
}

#[test]
fn a_fixed_duration_whose_time_sets_do_not_close_is_decided_on_the_whole_segment() {
    let p = scene("curved-corridor-wall-fixed-duration-infeasible");
    let out = check_whole_segment_verdict(&p, 0);
    let c = &out["segments"][0]["curved"];
    assert_eq!(c["times_are"], "local time t in [0, T]", "{c}");
    let reason = out["reason"].as_str().unwrap();
    assert!(reason.contains("at its fixed duration") && reason.contains("within the bounds"), "{reason}");
    // The wall (in x) and the corridor (in y) share no parameter: two CADs of two variables.
    assert!(c["whole_segment"]["method"].as_str().unwrap().contains("2 independent parts"), "{c}");
    // The bounds are in it (multiplied out by T = 2 and T^2 = 4).
    assert!(c["whole_segment"]["sentence"].as_str().unwrap().contains("- 8 <= 0"), "{c}");
}

/// Tangency: every path from 0 to 4 passes x = 2, where `(x-2)^2 (x+1)` touches 0 without
/// changing sign. The closed region `<= 0` (the point 2 and x <= -1) is touched: infeasible, on
/// the whole segment. The open region `< 0` (only x < -1) is not: the same sentence with it is
/// true, and CAD's witness, certified exactly, is a plan `verify` accepts.
#[test]
fn tangency_a_touched_closed_point_is_a_collision_an_open_region_is_not_on_the_whole_segment() {
    use qeplan::budget::Budget;
    use qeplan::motion::model::Problem;
    use qeplan::motion::wholesegment::{decide, Decided, Shared};
    let closed = scene("curved-point-touched-closed-infeasible");
    check_whole_segment_verdict(&closed, 0);
    let mut open = closed.clone();
    open["obstacles"][0]["region"] = json!("(x-2)^2*(x+1) < 0");
    let out = plan(open.clone());
    assert_eq!(out["feasible"], true, "{}", out["reason"]);
    assert_eq!(verify_back(&open, &out)["ok"], true);
    // The whole-segment decision itself on the open region: true, with a certified witness.
    let budget = Budget::default();
    let p = Problem::from_json(&open, &budget).unwrap();
    let states = p.states();
    let d = decide(&p, states[0], states[1], p.durations[0].as_ref(), &Shared::default(), &budget).unwrap();
    let Decided::Feasible { duration, positions, method, .. } = d else { panic!("{d:?}") };
    assert_eq!(duration, Rat::from_i64(2));
    assert!(method.contains("cylindrical algebraic decomposition"), "{method}");
    let mut t = open.clone();
    let pos: Vec<Value> = positions.iter().map(|q| json!(q.coeffs().iter().map(|c| c.to_string()).collect::<Vec<_>>())).collect();
    t["trajectory"] = json!({"segments": [{"duration": "2", "position": pos}]});
    let r = serde_json::to_value(api::verify(&VerifyRequest { problem: t, budget: None }).unwrap()).unwrap();
    assert_eq!(r["ok"], true, "{r}");
}

/// Velocity continuity: the waypoint's velocity is shared by both segments. Segment 1 crosses
/// the wall whatever that velocity and its duration; the refinement over fractions of its
/// relaxation (the segment alone, the shared velocity free) does not close, the whole-segment
/// sentence with the shared velocity as an unknown `w_start1_0` is false. A false relaxation
/// proves the coupled problem infeasible; `verify` rebuilds it with the velocity unknown, and
/// refuses it for segment 0 (its relaxation is true: it proves nothing).
#[test]
fn segments_coupled_by_continuity_are_refuted_by_the_whole_segment_relaxation() {
    let p = scene("curved-continuity-wall-infeasible");
    let out = check_whole_segment_verdict(&p, 1);
    let seg = &out["segments"][1];
    let sentence = seg["curved"]["whole_segment"]["sentence"].as_str().unwrap();
    assert!(sentence.contains("w_start1_0") && sentence.contains("T > 0"), "{sentence}");
    let reason = out["reason"].as_str().unwrap();
    assert!(reason.contains("relaxation of the coupled problem") && reason.contains("whatever its shared waypoint states"), "{reason}");
    let r = verify_certificate(&p, json!({"segment": 1, "kind": "whole_segment"})).unwrap();
    assert!(r["method"].as_str().unwrap().contains("a relaxation of the coupled problem"), "{r}");
    let r = verify_certificate(&p, json!({"segment": 0, "kind": "whole_segment"})).unwrap();
    assert_eq!(r["ok"], false, "{r}");
    assert!(r["violations"][0]["message"].as_str().unwrap().contains("not a certificate"), "{r}");
    // The planner's side of the same: segment 0's relaxation is true, which is no verdict.
    use qeplan::budget::Budget;
    use qeplan::motion::wholesegment::{decide, Decided, Shared};
    let budget = Budget::default();
    let q = qeplan::motion::model::Problem::from_json(&p, &budget).unwrap();
    let states = q.states();
    match decide(&q, states[0], states[1], None, &Shared::of(&q, 0), &budget).unwrap() {
        Decided::Open(why) => assert!(why.contains("proves nothing about the coupled problem"), "{why}"),
        other => panic!("a true relaxation must not be a verdict: {other:?}"),
    }
}
