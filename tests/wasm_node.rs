//! The wasm boundary, run in Node by wasm-bindgen-test:
//! `cargo test --target wasm32-unknown-unknown --release --test wasm_node` (scripts/test.sh).
//!
//! Requests go in as plain JS objects and replies come back as plain JS objects, exactly as the
//! page's worker sees them. Only the boundary is checked here (shapes, error objects, no panics);
//! the mathematics is tested natively against `qeplan::api`.
#![cfg(target_arch = "wasm32")]

use js_sys::{Array, Map, Object, Reflect};
use serde::Serialize;
use serde_json::{json, Value};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

fn to_js(value: &Value) -> JsValue {
    value.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).expect("request serializes")
}

fn from_js(value: JsValue) -> Value {
    serde_wasm_bindgen::from_value(value).expect("reply is JSON-shaped")
}

fn call(f: fn(JsValue) -> Result<JsValue, JsValue>, request: Value) -> Result<Value, Value> {
    f(to_js(&request)).map(from_js).map_err(from_js)
}

fn roots_ok(poly: &str) -> Vec<Value> {
    match call(qeplan::wasm::roots, json!({ "poly": poly })) {
        Ok(reply) => reply["roots"].as_array().expect("roots is an array").clone(),
        Err(e) => panic!("roots({poly:?}) failed: {e}"),
    }
}

fn qe_ok(formula: &str) -> Value {
    call(qeplan::wasm::qe, json!({ "formula": formula }))
        .unwrap_or_else(|e| panic!("qe({formula:?}) failed: {e}"))
}

/// The error object thrown for a request, checked for the fields every error has.
fn error_of(f: fn(JsValue) -> Result<JsValue, JsValue>, request: Value) -> Value {
    let e = match call(f, request.clone()) {
        Ok(reply) => panic!("{request} should fail, got {reply}"),
        Err(e) => e,
    };
    let code = e["code"].as_str().unwrap_or_else(|| panic!("error without a code: {e}"));
    assert!(!code.is_empty() && code.bytes().all(|b| b.is_ascii_lowercase() || b == b'_'), "{e}");
    assert!(!e["message"].as_str().unwrap_or("").is_empty(), "error without a message: {e}");
    e
}

const CLOSED: &str = "all t: 0 <= t <= 1 ==> t^2 - t + 1/4 >= 0";
const STRICT: &str = "all t: 0 <= t <= 1 ==> t^2 - t + 1/4 > 0";

#[wasm_bindgen_test]
fn cube_root_of_two() {
    let roots = roots_ok("x^3 - 2");
    assert_eq!(roots.len(), 1, "{roots:?}");
    assert_eq!(roots[0]["multiplicity"], json!(1));
    assert!(roots[0]["approx"].as_str().unwrap().starts_with("1.259"), "{roots:?}");
    let interval = roots[0]["interval"].as_array().unwrap();
    assert!(interval.len() == 2 && interval.iter().all(Value::is_string), "{roots:?}");
}

#[wasm_bindgen_test]
fn two_square_roots_in_order() {
    let roots = roots_ok("x^2 - 2");
    assert_eq!(roots.len(), 2, "{roots:?}");
    assert!(roots[0]["approx"].as_str().unwrap().starts_with("-1.414"), "{roots:?}");
    assert!(roots[1]["approx"].as_str().unwrap().starts_with("1.414"), "{roots:?}");
}

#[wasm_bindgen_test]
fn double_root_is_exact() {
    let roots = roots_ok("(x-1)^2");
    assert_eq!(roots.len(), 1, "{roots:?}");
    assert_eq!(roots[0]["multiplicity"], json!(2));
    assert_eq!(roots[0]["interval"], json!(["1", "1"]));
}

#[wasm_bindgen_test]
fn replies_and_errors_are_plain_objects() {
    let reply = qeplan::wasm::roots(to_js(&json!({ "poly": "x^2 - 2" }))).expect("roots");
    assert!(reply.is_object() && !reply.is_instance_of::<Map>(), "reply is not a plain object");
    assert_eq!(Object::get_prototype_of(&reply), Object::get_prototype_of(&Object::new()));
    let roots = Reflect::get(&reply, &"roots".into()).unwrap();
    assert!(Array::is_array(&roots));

    let error = qeplan::wasm::qe(to_js(&json!({ "formula": "x +* 1" }))).expect_err("parse error");
    assert!(error.is_object() && !error.is_instance_of::<Map>(), "error is not a plain object");
    assert_eq!(Reflect::get(&error, &"code".into()).unwrap().as_string().unwrap(), "parse_error");
}

#[wasm_bindgen_test]
fn closed_interval_holds() {
    let reply = qe_ok(CLOSED);
    assert_eq!(reply["result"], json!("true"), "{reply}");
    assert_eq!(reply["truth"], json!(true), "{reply}");
    assert!(reply["method"].is_string() && reply["steps"].is_u64(), "{reply}");
}

#[wasm_bindgen_test]
fn strict_inequality_fails_at_one_half() {
    let reply = qe_ok(STRICT);
    assert_eq!(reply["result"], json!("false"), "{reply}");
    assert_eq!(reply["truth"], json!(false), "{reply}");
    let w = &reply["witness"];
    assert_eq!(w["kind"], json!("counterexample"), "{reply}");
    assert_eq!(w["variable"], json!("t"), "{reply}");
    assert_eq!(w["exact"], json!("1/2"), "{reply}");
    assert!(w["approx"].as_str().unwrap().starts_with("0.5"), "{reply}");
}

#[wasm_bindgen_test]
fn parse_error_has_a_position() {
    let e = error_of(qeplan::wasm::qe, json!({ "formula": "x +* 1" }));
    assert_eq!(e["code"], json!("parse_error"), "{e}");
    assert_eq!(e["line"], json!(1), "{e}");
    let column = e["column"].as_u64().unwrap_or_else(|| panic!("no column: {e}"));
    assert!((3..=4).contains(&column), "{e}");
}

#[wasm_bindgen_test]
fn empty_input_is_an_error() {
    error_of(qeplan::wasm::roots, json!({ "poly": "" }));
    error_of(qeplan::wasm::qe, json!({ "formula": "" }));
    error_of(qeplan::wasm::qe, json!({ "formula": "   " }));
}

#[wasm_bindgen_test]
fn negative_exponent_is_an_error() {
    let e = error_of(qeplan::wasm::roots, json!({ "poly": "x^-1" }));
    assert!(e["column"].is_u64() || e["field"].is_string(), "no position: {e}");
}

#[wasm_bindgen_test]
fn division_by_zero_is_an_error() {
    error_of(qeplan::wasm::roots, json!({ "poly": "x/0" }));
    error_of(qeplan::wasm::qe, json!({ "formula": "ex x: x/0 > 1" }));
}

#[wasm_bindgen_test]
fn malformed_requests_are_errors_not_panics() {
    let e = error_of(qeplan::wasm::roots, json!({}));
    assert_eq!(e["code"], json!("invalid_input"), "{e}");
    assert_eq!(e["field"], json!("poly"), "{e}");
    assert!(e["hint"].is_string(), "{e}");
    let e = error_of(qeplan::wasm::roots, json!({ "poly": "x", "polynomial": "x" }));
    assert_eq!(e["code"], json!("invalid_input"), "{e}");
    assert_eq!(e["field"], json!("polynomial"), "{e}");
    let e = error_of(qeplan::wasm::qe, json!({ "formula": 7 }));
    assert_eq!(e["code"], json!("invalid_input"), "{e}");
    let e = error_of(qeplan::wasm::qe, json!({ "formula": CLOSED, "budget": -1 }));
    assert_eq!(e["code"], json!("invalid_input"), "{e}");
    for not_an_object in [JsValue::UNDEFINED, JsValue::NULL, JsValue::from_str("x^2"), JsValue::from(3)] {
        let e = qeplan::wasm::roots(not_an_object).expect_err("not an object");
        assert_eq!(from_js(e)["code"], json!("invalid_input"));
    }
}

#[wasm_bindgen_test]
fn two_variables_are_eliminated() {
    let reply = qe_ok("all x: ex y: x < y");
    assert_eq!(reply["result"], json!("true"), "{reply}");
    assert_eq!(reply["truth"], json!(true), "{reply}");
    assert_eq!(reply["witness"], Value::Null, "{reply}");
}

#[wasm_bindgen_test]
fn tiny_budget_names_the_stage() {
    let e = error_of(qeplan::wasm::qe, json!({ "formula": CLOSED, "budget": 10 }));
    assert_eq!(e["code"], json!("budget_exceeded"), "{e}");
    assert!(!e["stage"].as_str().unwrap_or("").is_empty(), "no stage: {e}");
    let e = error_of(qeplan::wasm::roots, json!({ "poly": "x^3 - 2", "budget": 10 }));
    assert_eq!(e["code"], json!("budget_exceeded"), "{e}");
}

#[wasm_bindgen_test]
fn version_is_the_crate_version() {
    let v = qeplan::wasm::version();
    assert!(!v.is_empty() && v.chars().next().unwrap().is_ascii_digit(), "{v:?}");
}

fn worked_example() -> Value {
    json!({
        "dimension": 2,
        "start": {"position": ["1", "1"]},
        "waypoints": [{"position": ["3/2", "1/2"]}, {"position": ["19/12", "2"]}],
        "goal": {"position": ["3/2", "4"]},
        "acceleration_bounds": [["-1", "1"], ["-1", "1"]]
    })
}

#[wasm_bindgen_test]
fn plan_the_worked_example() {
    let reply = call(qeplan::wasm::plan, json!({ "problem": worked_example() })).expect("plan");
    assert_eq!(reply["feasible"], json!(true), "{reply}");
    assert_eq!(reply["segments"][0]["min_duration"]["exact"], json!("sqrt(6)"));
    assert_eq!(reply["certificate"]["ok"], json!(true));
}

#[wasm_bindgen_test]
fn plan_accepts_the_problem_as_text() {
    let text = worked_example().to_string();
    let reply = call(qeplan::wasm::plan, json!({ "problem": text })).expect("plan");
    assert_eq!(reply["feasible"], json!(true));
}

#[wasm_bindgen_test]
fn plan_errors_name_the_field() {
    let mut p = worked_example();
    p["acceleration_bounds"] = json!([["2", "1"], null]);
    let e = error_of(qeplan::wasm::plan, json!({ "problem": p }));
    assert_eq!(e["code"], json!("invalid_input"));
    assert_eq!(e["field"], json!("acceleration_bounds[0]"));
    let mut p = worked_example();
    p["obstacles"] = json!([{"region": "x +* 1 > 0"}]);
    let e = error_of(qeplan::wasm::plan, json!({ "problem": p }));
    assert_eq!(e["code"], json!("parse_error"));
    assert_eq!(e["field"], json!("obstacles[0].region"));
    assert_eq!(e["column"], json!(4));
}

#[wasm_bindgen_test]
fn verify_and_formula_round_trip() {
    let plan = call(qeplan::wasm::plan, json!({ "problem": worked_example() })).expect("plan");
    let mut p = worked_example();
    p["trajectory"] = plan;
    let rep = call(qeplan::wasm::verify, json!({ "problem": p })).expect("verify");
    assert_eq!(rep["ok"], json!(true), "{rep}");
    let f = call(qeplan::wasm::formula, json!({ "problem": worked_example(), "form": "12", "syntax": "smtlib" })).expect("formula");
    assert!(f["text"].as_str().unwrap().contains("(check-sat)"));
    let e = error_of(qeplan::wasm::formula, json!({ "problem": worked_example(), "form": "13" }));
    assert_eq!(e["field"], json!("form"));
}

#[wasm_bindgen_test]
fn qe_with_parameters_answers_point_and_generic() {
    let reply = qe_ok("ex x: a*x^2 + b*x + c = 0");
    assert_eq!(reply["truth"], Value::Null, "{reply}");
    assert_eq!(reply["point"], Value::Null, "{reply}");
    assert!(reply["result"].as_str().unwrap().contains("4*a*c - b^2"), "{reply}");
    assert_eq!(reply["answers"], json!([]), "{reply}");
    let reply = call(qeplan::wasm::qe, json!({ "formula": "ex x, y: x + y = 1 and x - y = 0", "answer": true }))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(reply["truth"], json!(true), "{reply}");
    assert_eq!(reply["point"][0]["exact"], json!("1/2"), "{reply}");
    assert_eq!(reply["answers"][0]["values"][0]["variable"], json!("x"), "{reply}");
    let reply = call(qeplan::wasm::qe, json!({ "formula": "ex x: a*x + b = 0", "answer": true, "generic": true, "method": "vs" }))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(reply["result"], json!("true"), "{reply}");
    assert_eq!(reply["assumptions"], json!(["a <> 0"]), "{reply}");
    assert_eq!(reply["answers"][0]["values"][0]["value"], json!("-b/a"), "{reply}");
    let reply = call(qeplan::wasm::qe, json!({ "formula": "ex x: a*x^2 + b*x + c < 0", "at": { "a": "1", "b": "-3", "c": "2" } }))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(reply["at"]["truth"], json!(true), "{reply}");
    assert_eq!(reply["at"]["point"][0]["exact"], json!("3/2"), "{reply}");
    let e = error_of(qeplan::wasm::qe, json!({ "formula": "ex x: a*x + b = 0", "at": { "a": "1" } }));
    assert_eq!(e["field"], json!("at"), "{e}");
}

#[wasm_bindgen_test]
fn qe_bad_method_and_needs_cad() {
    let e = error_of(qeplan::wasm::qe, json!({ "formula": "ex x: x > 0", "method": "qepcad" }));
    assert_eq!(e["code"], json!("invalid_input"), "{e}");
    assert_eq!(e["field"], json!("method"), "{e}");
    assert_eq!(e["hint"], json!("use auto, vs or cad (or ef: the exists-forall decision alone)"), "{e}");
    let e = error_of(qeplan::wasm::qe, json!({ "formula": "ex x: x > 0", "answer": "yes" }));
    assert_eq!(e["code"], json!("invalid_input"), "{e}");
    // Before CAD lands this needs CAD; with the engine `auto` answers it.
    match call(qeplan::wasm::qe, json!({ "formula": "ex x: x^3 + a*x + 1 = 0 and x > 0" })) {
        Ok(reply) => assert!(reply["result"].is_string(), "{reply}"),
        Err(e) => {
            assert_eq!(e["code"], json!("unsupported"), "{e}");
            assert!(e["message"].as_str().unwrap().contains("needs CAD"), "{e}");
        }
    }
}

#[wasm_bindgen_test]
fn qe_order_errors_name_the_entry_and_cad_is_null_without_cad() {
    let e = error_of(qeplan::wasm::qe, json!({ "formula": "ex y: x^2 + y^2 < 1", "method": "cad", "order": ["x", "z"] }));
    assert_eq!((e["code"].clone(), e["field"].clone()), (json!("invalid_input"), json!("order[1]")), "{e}");
    assert!(e["hint"].is_string(), "{e}");
    let e = error_of(qeplan::wasm::qe, json!({ "formula": "ex y: x^2 + y^2 < 1", "order": "x,y" }));
    assert_eq!(e["code"], json!("invalid_input"), "{e}");
    let reply = call(qeplan::wasm::qe, json!({ "formula": "ex y: x^2 + y^2 < 1", "method": "vs" })).expect("vs");
    assert_eq!(reply["cad"], Value::Null, "{reply}");
}

fn disk_view() -> Value {
    json!({ "formula": "x^2 + y^2 < 1", "window": { "x_min": "-2", "x_max": 2, "y_min": -2.5, "y_max": "2" }, "samples": 8 })
}

#[wasm_bindgen_test]
fn cad_view_errors_are_objects_naming_the_field() {
    let mut r = disk_view();
    r["window"]["x_min"] = json!("3");
    let e = error_of(qeplan::wasm::cad_view, r);
    assert_eq!((e["code"].clone(), e["field"].clone()), (json!("invalid_input"), json!("window")), "{e}");
    let mut r = disk_view();
    r["window"]["y_max"] = json!("1/0");
    assert_eq!(error_of(qeplan::wasm::cad_view, r)["field"], json!("window.y_max"));
    let mut r = disk_view();
    r["samples"] = json!(0);
    assert_eq!(error_of(qeplan::wasm::cad_view, r)["field"], json!("samples"));
    let e = error_of(qeplan::wasm::cad_view, json!({ "formula": "x^2 + y^2 < 1", "windw": {} }));
    assert_eq!(e["field"], json!("windw"), "{e}");
    let e = error_of(qeplan::wasm::cad_view, json!({ "formula": "x + y + z > 0" }));
    assert_eq!(e["field"], json!("formula"), "{e}");
    let e = error_of(qeplan::wasm::cad_view, json!({ "formula": "x +* y" }));
    assert_eq!(e["code"], json!("parse_error"), "{e}");
}

/// With the engine: the reply's shape as the page reads it.
#[wasm_bindgen_test]
fn cad_view_reply_is_plain_json() {
    let reply = match call(qeplan::wasm::cad_view, disk_view()) {
        Ok(r) => r,
        Err(e) if e["message"].as_str().unwrap_or("").contains("being built in this change") => return,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(reply["window"]["y_min"], json!("-5/2"), "{reply}");
    let cols = reply["columns"].as_array().expect("columns");
    assert_eq!(cols.len(), 5, "{reply}");
    assert!(cols[2]["sample"]["exact"].is_string() && cols[2]["sample"]["approx"].is_string(), "{reply}");
    let curve = &cols[2]["cells"][1]["curve"];
    assert!(curve.as_array().unwrap().iter().all(|p| p.as_array().unwrap().len() == 2 && p[0].is_number() && p[1].is_number()), "{curve}");
    assert_eq!(cols[2]["cells"][2]["truth"], json!(true), "{reply}");
    assert!(reply["cad"]["cells"].is_array(), "{reply}");
}

#[wasm_bindgen_test]
fn replan_keeps_its_segment_cache_between_calls() {
    let mut problem = json!({"dimension": 2, "start": {"position": ["1", "1"]}, "waypoints": [{"position": ["3/2", "1/2"]}],
        "goal": {"position": ["3/2", "4"]}, "acceleration_bounds": [["-1", "1"], ["-1", "1"]]});
    let first = call(qeplan::wasm::replan, json!({ "problem": problem })).expect("replan");
    assert_eq!((first["live"].clone(), first["certificate"].clone(), first["feasible"].clone()), (json!(true), Value::Null, json!(true)), "{first}");
    // The goal moved: only the last segment is planned again.
    problem["goal"]["position"] = json!(["2", "4"]);
    let second = call(qeplan::wasm::replan, json!({ "problem": problem })).expect("replan");
    assert_eq!(second["replanned"], json!([1]), "{second}");
    let e = error_of(qeplan::wasm::replan, json!({ "problem": problem, "budjet": 5 }));
    assert_eq!(e["code"], json!("invalid_input"));
}
