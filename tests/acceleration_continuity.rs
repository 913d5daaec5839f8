//! Acceleration continuity with two integrators (issue 12, item 2): the acceleration is the
//! input, not a state, so under `"continuity": "acceleration"` every waypoint's acceleration is
//! a shared unknown of its two segments (`u_i(T_i) = u_{i+1}(0)`), besides the velocities left
//! out. The planner proposes the shared values (zero; central differences for the velocities;
//! then central second differences for the accelerations), plans each segment with its
//! boundary input values fixed, and `verify` checks the continuity exactly.
//!
//! Oracles independent of the planner: the joint accelerations and velocities are evaluated here
//! from the reply's exact input and position coefficients; tampered trajectories must be refused
//! with the waypoint named; the infeasible scene's certificate is re-checked by `verify`.

mod plan_common;

use plan_common::{coeffs, deriv, eval, plan, plan_err, rat, scene, verify_trajectory};
use qeplan::api::{self, VerifyRequest};
use qeplan::arith::Rat;
use serde_json::{json, Value};

fn violated(report: &Value) -> Vec<String> {
    report["violations"].as_array().unwrap().iter().map(|v| v["constraint"].as_str().unwrap().to_string()).collect()
}

const FEASIBLE: &str = "curved-acceleration-continuity-two-integrators";

/// Per axis, the position, velocity and acceleration of segment `i` at local time `t`, from the
/// reply's position coefficients (the input is checked to be their second derivative).
fn state_at(seg: &Value, t: &Rat) -> Vec<[Rat; 3]> {
    let pos = seg["position"].as_array().unwrap();
    let input = seg["input"].as_array().unwrap();
    pos.iter()
        .zip(input)
        .map(|(x, u)| {
            let x = coeffs(x);
            let v = deriv(&x);
            let a = deriv(&v);
            assert_eq!(a, coeffs(u), "the reply's input is the position's second derivative");
            [eval(&x, t), eval(&v, t), eval(&a, t)]
        })
        .collect()
}

/// The scene needs the last proposal: the straight rest-to-rest chords meet posts 0 and 1, the
/// central-difference velocities with zero accelerations meet post 2 on segment 1, and the
/// central second differences `x_{i+1} - 2 x_i + x_{i-1}` (unit durations, as fixed) pass.
#[test]
fn two_integrators_with_acceleration_continuity_plan_a_certified_trajectory() {
    let p = scene(FEASIBLE);
    let out = plan(p.clone());
    assert_eq!(out["feasible"], true, "{}", out["reason"]);
    assert_eq!(out["certificate"]["ok"], true, "{}", out["certificate"]);
    let checks: Vec<String> = out["certificate"]["checks"].as_array().unwrap().iter().map(|c| c["constraint"].as_str().unwrap().to_string()).collect();
    for w in 0..3 {
        let name = format!("continuity of the acceleration at waypoints[{w}]");
        assert!(checks.contains(&name), "verify checks {name}: {checks:?}");
    }
    let segs = out["segments"].as_array().unwrap();
    assert_eq!(segs.len(), 4);
    let zero = Rat::zero();
    // The joints, evaluated exactly here: position, velocity and acceleration continuous.
    let mut joint_accelerations = Vec::new();
    for i in 0..3 {
        let t = rat(&segs[i]["duration"]);
        let end = state_at(&segs[i], &t);
        let start = state_at(&segs[i + 1], &zero);
        assert_eq!(end, start, "segments {i} and {} differ at waypoints[{i}]", i + 1);
        joint_accelerations.push(end.iter().map(|s| s[2].clone()).collect::<Vec<_>>());
    }
    // The accelerations are the second differences of the positions (non-zero: the last proposal).
    let r = |n: i64| Rat::from_i64(n);
    assert_eq!(joint_accelerations, vec![vec![r(0), r(2)], vec![r(-2), r(2)], vec![r(-3), r(-3)]]);
    // Start and goal at rest; each segment's duration is the fixed one.
    let t_last = rat(&segs[3]["duration"]);
    assert!(state_at(&segs[0], &zero).iter().all(|s| s[1].is_zero()) && state_at(&segs[3], &t_last).iter().all(|s| s[1].is_zero()));
    assert!(segs.iter().all(|s| s["duration"] == "1"));
    // verify accepts the plan's trajectory fed back to it.
    let report = verify_trajectory(&p, segs.to_vec());
    assert_eq!(report["ok"], true, "{report}");
}

/// One coefficient changed: the acceleration of segment 1 at its start (twice its t^2
/// coefficient) no longer equals segment 0's at its end; `verify` refuses, naming the waypoint.
/// And a smooth bump `t^2 (t - 1)^2 / 64` on segment 1 keeps every position and velocity at the
/// joints but changes both joint accelerations: exactly those two continuity checks fail.
#[test]
fn verify_refuses_a_trajectory_whose_joint_accelerations_differ() {
    let p = scene(FEASIBLE);
    let out = plan(p.clone());
    assert_eq!(out["feasible"], true, "{}", out["reason"]);
    let segs: Vec<Value> = out["segments"].as_array().unwrap().to_vec();

    let mut one = segs.clone();
    let c = rat(&one[1]["position"][1][2]);
    one[1]["position"][1][2] = json!((&c + &Rat::frac(1, 2)).to_string());
    let s1 = one[1].as_object_mut().unwrap();
    s1.remove("velocity");
    s1.remove("input");
    let report = verify_trajectory(&p, one);
    assert_eq!(report["ok"], false, "{report}");
    let names = violated(&report);
    assert!(names.contains(&"continuity of the acceleration at waypoints[0]".to_string()), "{names:?}");
    let v = report["violations"].as_array().unwrap().iter().find(|v| v["constraint"] == "continuity of the acceleration at waypoints[0]").unwrap();
    let msg = v["message"].as_str().unwrap();
    assert!(msg.contains("segment 0") && msg.contains("(0, 2)") && msg.contains("(0, 3)"), "{msg}");

    let mut bump = segs.clone();
    let t = rat(&bump[1]["duration"]);
    assert_eq!(t, Rat::one());
    // x += (t^4 - 2 t^3 + t^2) / 64 on axis x.
    let add = [(2usize, Rat::frac(1, 64)), (3, Rat::frac(-2, 64)), (4, Rat::frac(1, 64))];
    let mut x = coeffs(&bump[1]["position"][0]);
    for (j, a) in add {
        x[j] = &x[j] + &a;
    }
    bump[1]["position"][0] = json!(x.iter().map(|q| q.to_string()).collect::<Vec<_>>());
    let s1 = bump[1].as_object_mut().unwrap();
    s1.remove("velocity");
    s1.remove("input");
    let report = verify_trajectory(&p, bump);
    assert_eq!(report["ok"], false, "{report}");
    let mut names = violated(&report);
    names.sort();
    assert_eq!(names, vec!["continuity of the acceleration at waypoints[0]".to_string(), "continuity of the acceleration at waypoints[1]".to_string()], "{report}");
}

/// Too low an input degree for the extra boundary conditions is a clear input error naming
/// `input_degree` and the degree needed; the lowest degree that meets them is accepted.
#[test]
fn an_input_degree_too_low_for_the_shared_accelerations_is_refused_with_the_fix() {
    let mut p = scene(FEASIBLE);
    p["input_degree"] = json!(2);
    let e = plan_err(p);
    assert_eq!(e.code, "invalid_input", "{e:?}");
    assert!(e.message.contains("input_degree") && e.message.contains("input_degree >= 3") && e.message.contains("both ends"), "{e:?}");
    assert!(e.hint.as_deref().unwrap_or("").contains("\"input_degree\": 3 or more"), "{e:?}");
    // One waypoint with a(0) = 0: the first segment meets four conditions, so 3 too.
    let one = json!({"version": 1, "dimension": 1, "integrators": 2, "input_degree": 2, "continuity": "acceleration",
        "start": {"position": ["0"]}, "waypoints": [{"position": ["1"]}], "goal": {"position": ["3"]}});
    let e = plan_err(one.clone());
    assert!(e.message.contains("input_degree >= 3") && e.message.contains("initial_acceleration"), "{e:?}");
    // With a free a(0) three conditions per segment: degree 2 is enough, and plans.
    let mut free = one;
    free["initial_acceleration"] = json!("free");
    let out = plan(free);
    assert_eq!(out["feasible"], true, "{}", out["reason"]);
    // Degree 1 is refused there.
    let mut low = scene("curved-acceleration-continuity-wall-infeasible");
    low["input_degree"] = json!(1);
    let e = plan_err(low);
    assert!(e.message.contains("input_degree >= 2"), "{e:?}");
}

/// Segment 1 (rest at the waypoint, its acceleration shared) crosses the wall whatever its
/// acceleration at the waypoint: its relaxation (the segment alone, the shared acceleration
/// free) is false on the whole segment, decided by CAD. `verify` re-checks the certificate.
#[test]
fn a_segment_blocked_whatever_the_shared_acceleration_is_infeasible_with_a_certificate() {
    let p = scene("curved-acceleration-continuity-wall-infeasible");
    let out = plan(p.clone());
    assert_eq!(out["feasible"], false, "{}", out["reason"]);
    assert_eq!(out["infeasibility"]["segment"], 1, "{}", out["infeasibility"]);
    let reason = out["reason"].as_str().unwrap();
    assert!(reason.contains("relaxation of the coupled problem"), "{reason}");
    assert!(out["segments"][1]["curved"]["whole_segment"]["sentence"].is_string(), "{}", out["segments"][1]);
    let mut q = p.clone();
    q["infeasibility_certificate"] = json!({"segment": 1, "kind": "whole_segment"});
    let r = serde_json::to_value(api::verify(&VerifyRequest { problem: q, budget: None }).unwrap()).unwrap();
    assert_eq!(r["ok"], true, "{r}");
    // Segment 0 is not blocked: its relaxation is true, so it is no certificate.
    let mut q = p;
    q["infeasibility_certificate"] = json!({"segment": 0, "kind": "whole_segment"});
    let r = serde_json::to_value(api::verify(&VerifyRequest { problem: q, budget: None }).unwrap()).unwrap();
    assert_eq!(r["ok"], false, "{r}");
}
