//! `cargo bench --bench plan`: native timings of `api::plan` on the paper's examples
//! (`examples/scenes/*.json`) and on the generated zigzag scenes (`bench/scenes/*.json`, written
//! by `bench/gen_scenes.py`: 10, 100, 1000 waypoints among 20 obstacles of degree 2 or 4).
//!
//! Per scene:
//! * `plan`: `api::plan(&PlanRequest { problem, budget: Some(u64::MAX) })`, the problem as a
//!   parsed JSON value (the clone and parse of the problem are inside the clock). Best of N:
//!   at least `QEPLAN_BENCH_MIN_TIME` s (default 0.5) and at least 3 runs; no run starts after
//!   10 s (so the 1000-waypoint scenes get 1-2 runs). `us_per_segment_obstacle` = plan time /
//!   (segments x obstacles): it includes everything (parsing, per-segment minimal durations, the
//!   path check, and the certificate, which re-checks every obstacle along the planned
//!   trajectory in the segment's own time, plus the JSON reply).
//! * `check`: the decision alone, `motion::plan::path_failure(&problem, &positions, &T, &budget)`
//!   on the planned segments' exact position polynomials (up to 10 segments, taken from the plan
//!   output), best of N as above; `check_us_per_segment_obstacle` = time / (segments x obstacles).
//!
//! Every generated scene must come out `feasible: true` (and no path_failure may report a
//! failure); otherwise `!!! MISMATCH` and exit status 1. One JSON line per scene on stdout, a
//! readable line on stderr. Arguments (after `--`): substrings of scene names to run.

use qeplan::api::{self, PlanRequest};
use qeplan::arith::Rat;
use qeplan::motion::plan::path_failure;
use qeplan::motion::Problem;
use qeplan::poly::UPoly;
use qeplan::Budget;
use serde_json::{json, Value};
use std::hint::black_box;
use std::time::{Duration, Instant};

fn min_time() -> Duration {
    let s = std::env::var("QEPLAN_BENCH_MIN_TIME").ok().and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.5);
    Duration::from_secs_f64(s)
}

/// Best of N: at least `min_time` and 3 runs; no run starts after 10 s or when it would most
/// likely end after 10 s.
fn time_it<T>(mut f: impl FnMut() -> T) -> (Duration, u32) {
    let (min_time, max_time) = (min_time(), Duration::from_secs(10));
    let start = Instant::now();
    let (mut best, mut reps) = (Duration::MAX, 0u32);
    loop {
        let t0 = Instant::now();
        black_box(f());
        let dt = t0.elapsed();
        best = best.min(dt);
        reps += 1;
        let el = start.elapsed();
        if (el >= min_time && reps >= 3) || el + dt > max_time || reps >= 1_000_000 {
            return (best, reps);
        }
    }
}

fn rat(v: &Value) -> Rat {
    Rat::parse(v.as_str().expect("exact string")).expect("rational")
}

fn main() {
    let root = env!("CARGO_MANIFEST_DIR");
    let only: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with('-')).collect();
    let mut files: Vec<(String, std::path::PathBuf, bool)> = Vec::new();
    for (dir, generated) in [("examples/scenes", false), ("bench/scenes", true)] {
        let mut v: Vec<_> = std::fs::read_dir(format!("{root}/{dir}")).expect(dir).filter_map(|e| e.ok()).map(|e| e.path()).filter(|p| p.extension().is_some_and(|x| x == "json")).collect();
        v.sort_by_key(|p| {
            let s = p.file_stem().unwrap().to_string_lossy().to_string();
            // numeric order for zigzag-<n>-deg<d>
            let n: usize = s.split('-').nth(1).and_then(|x| x.parse().ok()).unwrap_or(0);
            (n, s)
        });
        for p in v {
            let name = p.file_stem().unwrap().to_string_lossy().to_string();
            if only.is_empty() || only.iter().any(|o| name.contains(o.as_str())) {
                files.push((name, p, generated));
            }
        }
    }
    println!("{}", json!({"meta": "native", "min_time_s": min_time().as_secs_f64()}));
    let mut failures = 0;
    for (name, path, generated) in files {
        let text = std::fs::read_to_string(&path).expect("read scene");
        let problem: Value = serde_json::from_str(&text).expect("scene JSON");
        let req = PlanRequest { problem: problem.clone(), budget: Some(u64::MAX) };
        let out = match api::plan(&req) {
            Ok(o) => serde_json::to_value(o).expect("plan reply serializes"),
            Err(e) => {
                eprintln!("!!! MISMATCH {name}: plan failed: {e:?}");
                failures += 1;
                continue;
            }
        };
        let feasible = out["feasible"].clone();
        let segs = out["segments"].as_array().map_or(0, |s| s.len());
        let obstacles = problem["obstacles"].as_array().map_or(0, |o| o.len());
        if generated && feasible != Value::Bool(true) {
            eprintln!("!!! MISMATCH {name}: expected feasible: true, got {feasible} ({})", out["reason"]);
            failures += 1;
        }
        let (best, reps) = time_it(|| api::plan(&req));
        let ms = best.as_secs_f64() * 1e3;
        let per = if segs * obstacles > 0 { Some(ms * 1e3 / (segs * obstacles) as f64) } else { None };

        // The decision alone, on the planned segments.
        let mut body = problem.clone();
        body.as_object_mut().unwrap().remove("trajectory");
        let budget = Budget::new(u64::MAX);
        let p = Problem::from_json(&body, &budget).expect("problem");
        let planned: Vec<(Vec<UPoly>, Rat)> = out["segments"]
            .as_array()
            .into_iter()
            .flatten()
            .filter(|s| s["position"].is_array() && s["duration"].is_string())
            .take(10)
            .map(|s| {
                let pos = s["position"].as_array().unwrap().iter().map(|ax| UPoly::new(ax.as_array().unwrap().iter().map(rat).collect())).collect();
                (pos, rat(&s["duration"]))
            })
            .collect();
        let mut check = (None, 0u32, 0usize);
        if !planned.is_empty() && obstacles > 0 {
            for (i, (pos, t)) in planned.iter().enumerate() {
                let f = path_failure(&p, pos, t, &budget).expect("path_failure");
                if generated && f.is_some() {
                    eprintln!("!!! MISMATCH {name}: path_failure on segment {i}: {f:?}");
                    failures += 1;
                }
            }
            let (b, r) = time_it(|| {
                for (pos, t) in &planned {
                    black_box(path_failure(&p, pos, t, &budget).unwrap());
                }
            });
            check = (Some(b.as_secs_f64() * 1e6 / (planned.len() * obstacles) as f64), r, planned.len());
        }
        println!(
            "{}",
            json!({"side": "native", "name": name, "segments": segs, "obstacles": obstacles, "feasible": feasible,
                   "ms": ms, "reps": reps, "us_per_segment_obstacle": per,
                   "check_segments": check.2, "check_reps": check.1, "check_us_per_segment_obstacle": check.0})
        );
        eprintln!(
            "  native {name:<36} {segs:>5} seg x {obstacles:>2} obs  plan {ms:>11.3} ms ({reps} reps)  {:>9} us/seg-obs  check {:>9} us/seg-obs  feasible {feasible}",
            per.map_or("-".into(), |x| format!("{x:.2}")),
            check.0.map_or("-".into(), |x| format!("{x:.2}")),
        );
    }
    if failures > 0 {
        eprintln!("!!! {failures} mismatch(es)");
        std::process::exit(1);
    }
}
