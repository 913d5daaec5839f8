//! `api::Replanner` (live re-planning while a waypoint is dragged): every segment is the one the
//! full `plan` gives, only changed segments are planned again, and errors name the whole
//! problem's fields.

use qeplan::api::{self, PlanRequest, Replanner};
use serde_json::{json, Value};

fn scene(name: &str) -> Value {
    let path = format!("{}/examples/scenes/{name}.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

fn request(problem: &Value) -> PlanRequest {
    PlanRequest { problem: problem.clone(), budget: None }
}

/// A reply as the wire carries it.
fn wire<T: serde::Serialize>(reply: T) -> Value {
    serde_json::to_value(reply).expect("replies serialise")
}

/// The plan without what only the full plan has (the certificate, steps) or only a live one has.
fn comparable(mut v: Value) -> Value {
    let m = v.as_object_mut().unwrap();
    for k in ["certificate", "steps", "live", "replanned", "reason"] {
        m.remove(k);
    }
    v
}

#[test]
fn a_live_plan_has_the_full_plans_segments_verdict_and_explanation() {
    for name in ["worked-example", "figure3-waypoint", "figure1-direct", "tangent-closed", "tangent-open", "space-3d"] {
        let p = scene(name);
        let full = wire(api::plan(&request(&p)).unwrap());
        let mut r = Replanner::new();
        let live = wire(r.replan(&request(&p)).unwrap());
        assert_eq!(live["live"], true, "{name}");
        assert_eq!(live["certificate"], Value::Null, "{name}");
        let n = full["segments"].as_array().unwrap().len();
        assert_eq!(live["replanned"], json!((0..n).collect::<Vec<_>>()), "{name}");
        assert_eq!(comparable(live.clone()), comparable(full.clone()), "{name}");
        // Infeasible and unknown plans give the same reason word for word; a feasible live plan
        // says it has no certificate.
        if full["feasible"] == true {
            assert!(live["reason"].as_str().unwrap().contains("live preview"), "{name}: {}", live["reason"]);
        } else {
            assert_eq!(live["reason"], full["reason"], "{name}");
        }
    }
}

#[test]
fn dragging_a_waypoint_replans_only_its_two_segments() {
    let mut p = scene("worked-example");
    let mut r = Replanner::new();
    r.replan(&request(&p)).unwrap();
    p["waypoints"][0]["position"] = json!(["7/4", "1/2"]);
    let live = wire(r.replan(&request(&p)).unwrap());
    assert_eq!(live["replanned"], json!([0, 1]));
    assert_eq!(comparable(live), comparable(wire(api::plan(&request(&p)).unwrap())));
    // Back where it was: everything from the cache; "0.5" is the same number as "1/2".
    p["waypoints"][0]["position"] = json!(["3/2", "0.5"]);
    let live = wire(r.replan(&request(&p)).unwrap());
    assert_eq!(live["replanned"], json!([]));
    assert_eq!(comparable(live), comparable(wire(api::plan(&request(&p)).unwrap())));
}

#[test]
fn a_cached_segment_takes_its_new_place_when_a_waypoint_is_inserted() {
    let mut p = scene("figure3-waypoint");
    let mut r = Replanner::new();
    r.replan(&request(&p)).unwrap();
    // A waypoint inserted in segment 0: the old segment 1 is now segment 2, from the cache.
    p["waypoints"].as_array_mut().unwrap().insert(0, json!({"position": ["2", "1/2"]}));
    let live = wire(r.replan(&request(&p)).unwrap());
    assert_eq!(live["replanned"], json!([0, 1]));
    assert_eq!(live["segments"][2]["index"], 2);
    assert_eq!(comparable(live), comparable(wire(api::plan(&request(&p)).unwrap())));
}

#[test]
fn settings_and_fixed_durations_are_part_of_a_segments_inputs() {
    let mut p = scene("worked-example");
    let mut r = Replanner::new();
    r.replan(&request(&p)).unwrap();
    p["durations"] = json!([null, "5", null]);
    assert_eq!(wire(r.replan(&request(&p)).unwrap())["replanned"], json!([1]));
    p["acceleration_bounds"] = json!([["-2", "2"], ["-1", "1"]]);
    let live = wire(r.replan(&request(&p)).unwrap());
    assert_eq!(live["replanned"], json!([0, 1, 2]));
    assert_eq!(comparable(live), comparable(wire(api::plan(&request(&p)).unwrap())));
}

#[test]
fn an_infeasible_segment_is_named_by_its_place_in_the_whole_problem() {
    let mut p = scene("figure3-waypoint");
    let mut r = Replanner::new();
    r.replan(&request(&p)).unwrap();
    // The second segment now crosses the disk.
    p["waypoints"][0]["position"] = json!(["1", "3"]);
    p["goal"]["position"] = json!(["3", "1"]);
    let live = wire(r.replan(&request(&p)).unwrap());
    let full = wire(api::plan(&request(&p)).unwrap());
    assert_eq!(live["feasible"], false);
    assert_eq!(live["reason"], full["reason"]);
    assert_eq!(live["infeasibility"], full["infeasibility"]);
}

#[test]
fn errors_name_the_whole_problems_fields() {
    let mut p = scene("worked-example");
    p["waypoints"][1]["position"] = json!(["1e5", "2"]);
    let e = Replanner::new().replan(&request(&p)).unwrap_err();
    let full = api::plan(&request(&p)).unwrap_err();
    assert_eq!(e, full);
    assert!(e.field.as_deref().unwrap().starts_with("waypoints[1].position"), "{e:?}");
}

#[test]
fn the_budget_applies_to_each_request() {
    let p = scene("worked-example");
    let e = Replanner::new().replan(&PlanRequest { problem: p.clone(), budget: Some(10) }).unwrap_err();
    assert_eq!(e.code, "budget_exceeded");
    // A budget too small for planning the segments is enough once they are cached (validation
    // and the velocity patterns remain). Relative to the full request's cost, so a change of the
    // cost model does not break it (a fixed 1000 did: the cached request now costs about 2.8k).
    let mut r = Replanner::new();
    let full = wire(r.replan(&request(&p)).unwrap());
    let small = full["steps"].as_u64().unwrap() - 1;
    let again = wire(r.replan(&PlanRequest { problem: p, budget: Some(small) }).unwrap());
    assert_eq!(again["replanned"], json!([]));
    assert!(again["steps"].as_u64().unwrap() <= small);
}

/// A live plan is plan's shape plus `live` and `replanned`: fed back to `verify` as the
/// trajectory (the page exports whichever plan it shows), it is read and verifies.
#[test]
fn a_live_plan_fed_back_to_verify_verifies() {
    let mut p = scene("figure3-waypoint");
    let live = wire(Replanner::new().replan(&request(&p)).unwrap());
    assert_eq!(live["live"], json!(true));
    p["trajectory"] = live;
    let report = wire(api::verify(&api::VerifyRequest { problem: p, budget: None }).unwrap_or_else(|e| panic!("{e:?}")));
    assert_eq!(report["ok"], json!(true), "{report}");
}

/// Regression: with continuity the segments share waypoint unknowns, so a live plan must be
/// the full plan's (not independent segments at rest, which the posts block and which would
/// claim infeasibility the coupled family does not have).
#[test]
fn a_coupled_problem_is_replanned_as_a_whole() {
    let p = scene("curved-10-waypoints-velocity-continuity");
    let full = wire(api::plan(&request(&p)).unwrap());
    let mut r = Replanner::new();
    let live = wire(r.replan(&request(&p)).unwrap());
    assert_eq!(comparable(live.clone())["segments"], comparable(full.clone())["segments"]);
    assert_eq!(live["feasible"], true);
    assert_eq!(live["replanned"].as_array().unwrap().len(), 11);
}

/// Regression: a chosen family member is part of its segment's cache key.
#[test]
fn a_chosen_family_member_is_not_taken_from_the_cache() {
    let p = scene("curved-figure1-degree2-free");
    let mut r = Replanner::new();
    let first = wire(r.replan(&request(&p)).unwrap());
    assert_eq!(first["feasible"], true);
    let mut chosen = p.clone();
    chosen["family_parameters"] = json!([{"segment": 0, "values": ["0", "0"]}]);
    let live = wire(r.replan(&request(&chosen)).unwrap());
    assert_eq!(live["feasible"], false, "the straight member meets the disk");
    assert_eq!(live["replanned"], json!([0]));
}
