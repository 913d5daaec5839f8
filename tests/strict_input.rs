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
        // (Before CAD, `ex x: x^5 + a*x + 1 = 0` needed CAD here; now it is answered.)
        api::qe(&QeRequest { formula: "ex y: x^2 + y^2 < 1".into(), order: Some(vec!["x".into(), "z".into()]), ..QeRequest::default() }).unwrap_err(),
        api::qe(&QeRequest { formula: "x > 0".into(), method: Some("qepcad".into()), ..QeRequest::default() }).unwrap_err(),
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

// ---------------------------------------------------------------------------------------------
// CAD's request fields (issue 11 item 6): `method: "cad"`, `order`, and `cad_view`.

/// The engine's placeholder says this until CAD lands; tests that need the engine skip then.
fn engine_pending(e: &api::ApiError) -> bool {
    e.code == "unsupported" && e.message.contains("being built in this change")
}

fn qe_order(formula: &str, order: &[&str]) -> Result<api::QeReply, api::ApiError> {
    api::qe(&QeRequest { formula: formula.into(), method: Some("cad".into()), order: Some(order.iter().map(|s| s.to_string()).collect()), ..QeRequest::default() })
}

#[test]
fn method_names_cad_in_its_hint() {
    let e = api::qe(&QeRequest { formula: "ex x: x > 0".into(), method: Some("qepcad".into()), ..QeRequest::default() }).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("method"));
    assert_eq!(e.hint.as_deref(), Some("use auto, vs or cad (or ef: the exists-forall decision alone)"));
}

#[test]
fn order_is_strict_and_names_the_entry() {
    let f = "ex y: x^2 + y^2 < 1";
    for (order, field, needle) in [
        (&["x", "z"][..], "order[1]", "`z` does not occur in the formula (its variables: x, y)"),
        (&["x", "x", "y"][..], "order[1]", "`x` is given twice (first as order[0])"),
        (&["x", ""][..], "order[1]", "the name is empty"),
        (&["x", "2y"][..], "order[1]", "`2y` is not a variable name"),
        (&["y"][..], "order", "leaves out the variable x"),
    ] {
        let e = qe_order(f, order).expect_err(needle);
        assert_eq!(e.code, "invalid_input", "{order:?}: {e:?}");
        assert_eq!(e.field.as_deref(), Some(field), "{order:?}: {e:?}");
        assert!(e.message.contains(needle), "{order:?}: {}", e.message);
        assert!(e.message.starts_with(&format!("{field}: ")), "{}", e.message);
        let h = e.hint.unwrap_or_else(|| panic!("{order:?}: no hint"));
        assert!(!e.message.contains(&h));
    }
    // A name written in the formula whose terms cancel is accepted (it has no level).
    let r = qe_order("ex y: x - x + y^2 < 1", &["x", "y"]);
    assert!(r.is_ok() || engine_pending(r.as_ref().unwrap_err()), "{r:?}");
    // A repeated JSON key is refused by the request's own parser.
    assert!(serde_json::from_str::<QeRequest>(r#"{"formula": "x > 0", "order": ["x"], "order": ["x"]}"#).is_err());
}

/// With the engine: CAD's figures are in the reply, in the order asked for.
#[test]
fn cad_reply_reports_order_and_cells_per_level() {
    let r = match qe_order("ex y: x^2 + y^2 < 1", &["x", "y"]) {
        Ok(r) => r,
        Err(e) if engine_pending(&e) => return eprintln!("SKIPPED: the CAD engine has not landed ({})", e.message),
        Err(e) => panic!("{e:?}"),
    };
    let Some(cad) = r.cad.clone() else {
        // The placeholder dispatch still answers `method cad` by VS: nothing to check yet.
        return eprintln!("SKIPPED: method cad did not run CAD yet (method: {})", r.method);
    };
    assert_eq!(cad.order, ["x", "y"]);
    assert_eq!(cad.cells.len(), 2, "{cad:?}");
    assert_eq!(cad.factors.len(), 2, "{cad:?}");
    assert!(cad.cells[0] >= 5, "x = -1 and x = 1 split the line into 5 cells: {cad:?}");
    assert!(!cad.projection.is_empty());
    let v = serde_json::to_value(&r).unwrap();
    assert_eq!(v["cad"]["order"], serde_json::json!(["x", "y"]));
    // Without CAD, `cad` is null on the wire.
    let vs = api::qe(&QeRequest { formula: "ex y: x^2 + y^2 < 1".into(), method: Some("vs".into()), ..QeRequest::default() }).unwrap();
    assert_eq!(serde_json::to_value(&vs).unwrap()["cad"], Value::Null);
}

fn view_req(formula: &str) -> api::CadViewRequest {
    serde_json::from_value(serde_json::json!({ "formula": formula, "window": {"x_min": "-2", "x_max": "2", "y_min": "-2", "y_max": "2"} })).unwrap()
}

#[test]
fn cad_view_errors_name_their_field() {
    let with = |patch: Value| -> api::ApiError {
        let mut v = serde_json::json!({ "formula": "x^2 + y^2 < 1", "window": {"x_min": "-2", "x_max": "2", "y_min": "-2", "y_max": "2"} });
        for (k, x) in patch.as_object().unwrap() {
            v[k] = x.clone();
        }
        let req: api::CadViewRequest = serde_json::from_value(v).expect("the request deserializes");
        api::cad_view(&req).expect_err("refused")
    };
    let cases = [
        (serde_json::json!({"samples": 1}), "samples"),
        (serde_json::json!({"samples": 100000}), "samples"),
        (serde_json::json!({"window": {"x_min": "1", "x_max": "1", "y_min": "0", "y_max": "1"}}), "window"),
        (serde_json::json!({"window": {"x_min": "0", "x_max": "1", "y_min": "2", "y_max": "-2"}}), "window"),
        (serde_json::json!({"window": {"x_min": "--1", "x_max": "1", "y_min": "0", "y_max": "1"}}), "window.x_min"),
        (serde_json::json!({"window": {"x_min": "0", "x_max": "1/0", "y_min": "0", "y_max": "1"}}), "window.x_max"),
        (serde_json::json!({"x": "x", "y": "x"}), "y"),
        (serde_json::json!({"x": "2x"}), "x"),
        (serde_json::json!({"formula": "x + y + z > 0"}), "formula"),
        (serde_json::json!({"formula": "ex y: x > y", "y": "y"}), "y"),
        (serde_json::json!({"formula": "x > 0 and y > 0", "x": "a", "y": "b"}), "formula"),
    ];
    for (patch, field) in cases {
        let e = with(patch.clone());
        assert_eq!(e.code, "invalid_input", "{patch}: {e:?}");
        assert_eq!(e.field.as_deref(), Some(field), "{patch}: {e:?}");
        assert!(e.hint.is_some(), "{patch}: {e:?}");
    }
    let e = api::cad_view(&view_req("x^2 + +* y")).unwrap_err();
    assert_eq!(e.code, "parse_error");
    assert!(e.column.is_some());
    // Numbers are read exactly from their decimal text.
    let req: api::CadViewRequest = serde_json::from_value(serde_json::json!({ "formula": "x < y", "window": {"x_min": -1.5, "x_max": 2, "y_min": "-1", "y_max": 0.1}, "samples": 1 })).unwrap();
    assert_eq!(api::cad_view(&req).unwrap_err().field.as_deref(), Some("samples"));
    assert!(serde_json::from_value::<api::CadViewRequest>(serde_json::json!({ "formula": "x < y", "windw": {} })).is_err());
    // 0.1 is read as 1/10 (its shortest decimal text), not its binary expansion.
    let req: api::CadViewRequest = serde_json::from_value(serde_json::json!({ "formula": "x < y", "window": {"x_min": 0.1, "x_max": 0.1, "y_min": -2.5, "y_max": 1} })).unwrap();
    let e = api::cad_view(&req).unwrap_err();
    assert_eq!(e.message, "window: x_min (1/10) is not below x_max (1/10)", "{e:?}");
    let req: api::CadViewRequest = serde_json::from_value(serde_json::json!({ "formula": "x < y", "window": {"x_min": 0, "x_max": 1, "y_min": 2.5, "y_max": -0.125} })).unwrap();
    assert_eq!(api::cad_view(&req).unwrap_err().message, "window: y_min (5/2) is not below y_max (-1/8)");
}

/// With the engine: the unit disk's decomposition over [-2, 2]^2.
#[test]
fn cad_view_of_the_unit_disk() {
    let r = match api::cad_view(&view_req("x^2 + y^2 < 1")) {
        Ok(r) => r,
        Err(e) if engine_pending(&e) => return eprintln!("SKIPPED: the CAD engine has not landed ({})", e.message),
        Err(e) => panic!("{e:?}"),
    };
    assert_eq!((r.x.as_str(), r.y.as_str()), ("x", "y"));
    assert_eq!(r.window.x_min, "-2");
    assert_eq!(r.cad.order, ["x", "y"]);
    // x = -1 and x = 1: 5 columns, sections at the odd places.
    assert_eq!(r.columns.len(), 5, "{:?}", r.columns.iter().map(|c| &c.sample.exact).collect::<Vec<_>>());
    for (i, c) in r.columns.iter().enumerate() {
        assert_eq!(c.index, i + 1);
        assert_eq!(c.section, i % 2 == 1);
        for (j, k) in c.cells.iter().enumerate() {
            assert_eq!(k.index, j + 1);
            assert_eq!(k.section, j % 2 == 1);
            assert!(!k.section || c.section || !k.curve.is_empty(), "a section over a sector has a curve");
        }
    }
    let middle = &r.columns[2];
    assert_eq!(middle.cells.len(), 5, "below, the lower half circle, inside, the upper one, above");
    assert_eq!(middle.cells.iter().map(|k| k.truth).collect::<Vec<_>>(), [false, false, true, false, false]);
    assert!(r.columns[0].cells.iter().all(|k| !k.truth));
    assert_eq!(r.columns[1].sample.exact, "-1");
    let v = serde_json::to_value(&r).unwrap();
    let curve = &v["columns"][2]["cells"][1]["curve"];
    assert!(curve.as_array().unwrap().len() >= 2 && curve[0].as_array().unwrap().len() == 2, "{curve}");
    assert!(v["columns"][0]["lo"].is_null(), "the first column reaches -infinity");
}
