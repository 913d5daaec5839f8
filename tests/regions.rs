//! The shared corpus of region formulas (`tests/golden/regions.json`): the solver accepts and
//! refuses each exactly as the page's drawing evaluator (`www/js/region.js`, checked by
//! `tests/js/regions.test.mjs`) does, at the same column. A region is read as the solver reads
//! an obstacle: through `motion::Problem::from_json`, with its length, nesting, number and
//! quantifier checks.

use qeplan::api::ApiError;
use qeplan::motion::Problem;
use qeplan::Budget;
use serde_json::{json, Value};

fn corpus() -> Value {
    let path = format!("{}/tests/golden/regions.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).expect("the corpus")).expect("the corpus is JSON")
}

/// The case's text: `region`, or the `parts` repeated and joined.
fn region(case: &Value) -> String {
    if let Some(r) = case["region"].as_str() {
        return r.to_string();
    }
    case["parts"].as_array().expect("region or parts").iter().map(|p| p[0].as_str().unwrap().repeat(p[1].as_u64().unwrap() as usize)).collect()
}

#[test]
fn the_solver_reads_the_shared_region_corpus_as_the_page_does() {
    let c = corpus();
    assert_eq!(c["variables"], json!(["x", "y"]));
    let cases = c["cases"].as_array().unwrap();
    assert!(cases.len() >= 60);
    let mut wrong = Vec::new();
    for case in cases {
        let text = region(case);
        let problem = json!({"dimension": 2, "start": {"position": ["0", "0"]}, "goal": {"position": ["1", "0"]},
            "obstacles": [{"name": "o", "region": text}]});
        // Only an error about the region counts: the scene's own checks (the start inside the
        // obstacle) come after the region was read.
        let got = match Problem::from_json(&problem, &Budget::new(Budget::DEFAULT_STEPS)) {
            Ok(_) => Ok(()),
            Err(e) if e.field().is_some_and(|f| f.starts_with("start.") || f.starts_with("goal.")) => Ok(()),
            Err(e) => Err(ApiError::from_error(&e, Some(&text))),
        };
        let want = case["ok"].as_bool().unwrap();
        let shown: String = text.chars().take(40).collect();
        match (&got, want) {
            (Ok(_), true) => {}
            (Ok(_), false) => wrong.push(format!("{shown:?}: accepted, the corpus says refused")),
            (Err(e), true) => wrong.push(format!("{shown:?}: refused ({}), the corpus says accepted", e.message.chars().take(120).collect::<String>())),
            (Err(e), false) => {
                if let Some(col) = case["column"].as_u64() {
                    if e.column != Some(col as u32) {
                        wrong.push(format!("{shown:?}: refused at column {:?} ({}), the corpus says {col}", e.column, e.message.chars().take(120).collect::<String>()));
                    }
                }
            }
        }
    }
    assert!(wrong.is_empty(), "{} disagreements:\n{}", wrong.len(), wrong.join("\n"));
}
