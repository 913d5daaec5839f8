//! Shared by the planner tests (`tests/curved.rs`, `tests/parameter_regions.rs`,
//! `tests/acceleration_continuity.rs`): the example scenes, `plan` and `verify` through the public
//! api with JSON in and out, and exact reading of the reply's polynomial coefficients.
#![allow(dead_code)]

use qeplan::api::{self, PlanRequest, VerifyRequest};
use qeplan::arith::Rat;
use serde_json::{json, Value};

/// `examples/scenes/<name>.json`.
pub fn scene(name: &str) -> Value {
    let path = format!("{}/examples/scenes/{name}.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

/// The plan's reply as JSON (an api error panics).
pub fn plan(v: Value) -> Value {
    serde_json::to_value(api::plan(&PlanRequest { problem: v, budget: None }).unwrap_or_else(|e| panic!("{e:?}"))).unwrap()
}

/// The plan's error (a reply panics).
pub fn plan_err(v: Value) -> api::ApiError {
    match api::plan(&PlanRequest { problem: v, budget: None }) {
        Ok(o) => panic!("expected an error, got {}", serde_json::to_value(o).unwrap()),
        Err(e) => e,
    }
}

/// `verify`'s report on `problem` with the trajectory `segments` (plan's output shape).
pub fn verify_trajectory(problem: &Value, segments: Vec<Value>) -> Value {
    let mut p = problem.clone();
    p["trajectory"] = json!({ "segments": segments });
    serde_json::to_value(api::verify(&VerifyRequest { problem: p, budget: None }).unwrap_or_else(|e| panic!("{e:?}"))).unwrap()
}

/// Feed the plan's trajectory back to `verify` with the problem; its report.
pub fn verify_back(problem: &Value, out: &Value) -> Value {
    verify_trajectory(problem, out["segments"].as_array().expect("segments").clone())
}

/// An exact rational written as a JSON string.
pub fn rat(v: &Value) -> Rat {
    Rat::parse(v.as_str().expect("exact string")).expect("rational")
}

/// Coefficients, lowest first.
pub fn coeffs(v: &Value) -> Vec<Rat> {
    v.as_array().expect("coefficients").iter().map(rat).collect()
}

/// The polynomial with coefficients `c` (lowest first) at `t`, by Horner's rule.
pub fn eval(c: &[Rat], t: &Rat) -> Rat {
    c.iter().rev().fold(Rat::zero(), |acc, x| &(&acc * t) + x)
}

/// The derivative's coefficients.
pub fn deriv(c: &[Rat]) -> Vec<Rat> {
    c.iter().enumerate().skip(1).map(|(i, x)| x * &Rat::from_i64(i as i64)).collect()
}
