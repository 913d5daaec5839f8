//! Strict input (issue 9): repeated JSON keys are errors at every depth, messages say each
//! thing once, and the wire carries `message` and `hint` apart.

use qeplan::api::{self, PlanRequest, QeRequest, RootsRequest, VerifyRequest};
use serde_json::Value;

fn scene_text(name: &str) -> String {
    std::fs::read_to_string(format!("{}/examples/scenes/{name}.json", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn plan_text(text: &str) -> Result<Value, api::ApiError> {
    api::plan(&PlanRequest { problem: Value::String(text.to_string()), budget: None }).map(|r| serde_json::to_value(r).expect("replies serialise"))
}

/// Regression (issue 9): Figure 1 with `"obstacles": [...]` then `"obstacles": []` was planned
/// as feasible. Cause: serde_json's `Value` keeps the last of two equal keys. Fix: problems are
/// read with a visitor that refuses a repeated key, naming its path, line and column.
#[test]
fn repeated_obstacles_key_is_an_error_not_a_dropped_obstacle() {
    let text = scene_text("figure1-direct");
    let body = text.trim_end().strip_suffix('}').expect("an object");
    let dup = format!("{body},\n  \"obstacles\": []\n}}");
    let e = plan_text(&dup).expect_err("a repeated key is refused");
    assert_eq!(e.code, "invalid_input");
    assert_eq!(e.field.as_deref(), Some("obstacles"));
    let line = dup.lines().position(|l| l.contains("\"obstacles\": []")).unwrap() + 1;
    assert!(e.message.contains(&format!("line {line}")), "{}", e.message);
    assert!(e.message.contains("twice"), "{}", e.message);
    // The scene itself still plans (and is infeasible).
    assert_eq!(plan_text(&text).unwrap()["feasible"], false);
}

#[test]
fn repeated_keys_are_refused_at_every_depth_with_their_path() {
    let cases = [
        (r#"{"dimension": 1, "dimension": 2}"#, "dimension"),
        (
            r#"{"dimension": 2, "start": {"position": ["0","0"]}, "goal": {"position": ["1","1"]},
                "waypoints": [{"position": ["1","0"]}, {"position": ["2","0"]}, {"position": ["2","1"], "position": ["3","1"]}]}"#,
            "waypoints[2].position",
        ),
        (r#"{"dimension": 2, "obstacles": [{"name": "a", "region": "x > 9", "name": "b"}]}"#, "obstacles[0].name"),
        (r#"{"dimension": 2, "trajectory": {"segments": [], "segments": []}}"#, "trajectory.segments"),
        (r#"{"start": {"velocity": ["0","0"], "position": ["0","0"], "velocity": ["1","0"]}}"#, "start.velocity"),
    ];
    for (text, path) in cases {
        let e = plan_text(text).expect_err(text);
        assert_eq!(e.field.as_deref(), Some(path), "{text}: {e:?}");
        assert!(e.message.starts_with(&format!("{path}: appears twice")), "{}", e.message);
        assert!(e.message.contains("line ") && e.message.contains("column "), "{}", e.message);
        let e = api::verify(&VerifyRequest { problem: Value::String(text.to_string()), budget: None }).expect_err(text);
        assert_eq!(e.field.as_deref(), Some(path));
    }
    // Equal keys in different objects are fine.
    let ok = r#"{"version": 1, "dimension": 1, "start": {"position": ["0"]}, "goal": {"position": ["1"]}}"#;
    plan_text(ok).expect("distinct objects may reuse a key");
}

#[test]
fn requests_parsed_from_json_text_refuse_repeated_keys_inside_the_problem() {
    let req = r#"{"problem": {"dimension": 1, "start": {"position": ["0"]}, "goal": {"position": ["1"], "position": ["2"]}}}"#;
    let e = serde_json::from_str::<PlanRequest>(req).unwrap_err().to_string();
    assert!(e.contains("goal.position") && e.contains("twice"), "{e}");
    let e = serde_json::from_str::<QeRequest>(r#"{"formula": "x > 0", "formula": "x < 0"}"#).unwrap_err().to_string();
    assert!(e.contains("duplicate field"), "{e}");
}

/// Issue 9: "expected an object, found null null" said `null` twice; "1 numbers".
#[test]
fn messages_say_what_was_found_once() {
    let e = plan_text(r#"{"dimension": 2, "start": {"position": ["0","0"]}, "goal": {"position": ["1","1"]}, "waypoints": [null]}"#).unwrap_err();
    assert!(e.message.ends_with("expected an object, found null"), "{}", e.message);
    let e = plan_text(r#"{"dimension": 2, "start": {"position": ["0"]}, "goal": {"position": ["1","1"]}}"#).unwrap_err();
    assert!(e.message.contains("has 1 number,"), "{}", e.message);
    let e = plan_text(r#"{"dimension": 2, "start": {"position": [true, "1"]}, "goal": {"position": ["1","1"]}}"#).unwrap_err();
    assert!(e.message.ends_with("expected a number, found true"), "{}", e.message);
}

/// Issue 9: the wire's `message` used to end with "(hint: ...)" and `hint` said it again; the
/// page stripped it by string matching. Now each is said once.
#[test]
fn wire_message_does_not_repeat_the_hint() {
    let errors = [
        api::qe(&QeRequest { formula: "x ** 2 > 0".into(), ..QeRequest::default() }).unwrap_err(),
        api::qe(&QeRequest { formula: "ex x: x^5 + a*x + 1 = 0".into(), ..QeRequest::default() }).unwrap_err(),
        api::qe(&QeRequest { formula: "x > 0".into(), method: Some("cad".into()), ..QeRequest::default() }).unwrap_err(),
        plan_text(r#"{"dimension": 9}"#).unwrap_err(),
        api::roots(&RootsRequest { poly: "0".into(), digits: None, budget: None }).unwrap_err(),
    ];
    for e in errors {
        let h = e.hint.clone().unwrap_or_else(|| panic!("a hint: {e:?}"));
        assert!(!e.message.contains(&h), "the message repeats its hint: {e:?}");
        assert!(!e.message.contains("(hint:"), "{e:?}");
    }
    let e = api::roots(&RootsRequest { poly: "x".into(), digits: Some(100_000), budget: None }).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("digits"));
    assert_eq!(e.message, "digits: 100000 is more than the limit of 1000");
}

/// Issue 14 item 5: a misspelt keyword gets "did you mean", not "write `*` for products".
#[test]
fn misspelt_keywords_get_did_you_mean() {
    for (src, k) in [("x <= 1/4 andd y > 0", "and"), ("x > 0 orr y > 0", "or"), ("exx x: x > 0", "ex"), ("alll x: x > 0", "all"), ("x > 0 adn y > 0", "and")] {
        let e = api::qe(&QeRequest { formula: src.into(), ..QeRequest::default() }).unwrap_err();
        let h = e.hint.unwrap_or_default();
        assert!(h.starts_with(&format!("did you mean `{k}`?")), "{src}: {h}");
    }
    // Two names side by side that are no keyword's misspelling keep the product hint.
    let e = api::qe(&QeRequest { formula: "x y > 0".into(), ..QeRequest::default() }).unwrap_err();
    assert!(e.hint.unwrap_or_default().contains("x*y"));
}

// ---------------------------------------------------------------------------------------------
// Exact reports in `verify` (issue 9 item 6).

/// Regression (issue 9): `verify` compared worst values and nearest approaches as 12- or
/// 40-digit decimals parsed back from display strings (a failed parse became `0`). Here two
/// interior maxima differ by about 10^-100, far below the error that a 40-digit time makes.
/// Fix: candidates are exact reals (`p(c)` as a root of a resultant), compared exactly.
#[test]
fn verify_extremes_are_compared_as_exact_reals() {
    use qeplan::arith::Rat;
    use qeplan::motion::verify::extreme;
    use qeplan::poly::UPoly;
    use qeplan::Budget;
    // p = -(t^2 - 2)^2 (t^2 - 3)^2 + 10^-100 t: maxima next to sqrt(2) and sqrt(3), values
    // about 10^-100 sqrt(2) and 10^-100 sqrt(3).
    let a = UPoly::from_i64s(&[-2, 0, 1]);
    let b = UPoly::from_i64s(&[-3, 0, 1]);
    let sq = &(&a * &a) * &(&b * &b);
    let eps = Rat::new(qeplan::arith::Int::one(), qeplan::arith::Int::from(10u32).pow(100));
    let p = &UPoly::new(vec![Rat::zero(), eps]) - &sq;
    let budget = Budget::new(50_000_000);
    let (at, value) = extreme(&p, &Rat::from_i64(2), true, &budget).unwrap();
    assert!(at.to_decimal(3).starts_with("1.732"), "max at {}", at.to_decimal(10));
    assert!(!value.is_rational());
    assert!(value.to_string().starts_with("root("), "{value}");
}

#[test]
fn verify_reports_exact_worst_values_and_nearest_approaches() {
    let text = scene_text("figure3-waypoint");
    let plan = plan_text(&text).unwrap();
    let mut problem: Value = serde_json::from_str(&text).unwrap();
    problem["trajectory"] = plan["certificate"].clone();
    problem["trajectory"] = serde_json::json!({"segments": plan["segments"].clone()});
    let report = serde_json::to_value(api::verify(&VerifyRequest { problem: problem.clone(), budget: None }).unwrap()).unwrap();
    assert_eq!(report["ok"], true, "{report}");
    for a in report["nearest_approach"].as_array().unwrap() {
        let exact = a["value"]["exact"].as_str().unwrap();
        assert!(!exact.starts_with("the value at"), "{exact}");
    }
    // Tighten the acceleration bound so it is violated: the worst value is exact.
    problem["acceleration_bounds"] = serde_json::json!([["-1/2", "1/2"], ["-1/2", "1/2"]]);
    let report = serde_json::to_value(api::verify(&VerifyRequest { problem, budget: None }).unwrap()).unwrap();
    let v = &report["violations"].as_array().unwrap()[0];
    let worst = v["worst"]["exact"].as_str().unwrap();
    assert!(qeplan::arith::Rat::parse(worst).is_ok() || worst.starts_with("root("), "{worst}");
}
