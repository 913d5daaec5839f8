//! `cargo bench --bench roots`: native timings of root isolation and the one-variable decision on
//! the inputs of `bench/inputs.json` (written by `bench/gen_inputs.py`).
//!
//! For every case it times, best of N (adaptive: at least `QEPLAN_BENCH_MIN_TIME` seconds, default
//! 0.5, and at least 5 runs; no new run is started after 10 s):
//!
//! * `api`: the whole request as the CLI and the page see it, text in, reply out:
//!   `api::roots(&RootsRequest { poly, digits: Some(20), budget: Some(u64::MAX) })` for a "roots"
//!   case (parse, isolate, refine every irrational root to 10^-22, decimal approximations), or
//!   `api::qe(&QeRequest { formula, budget: Some(u64::MAX), .. })` for a "decide" case;
//! * `isolate` ("roots" cases only): `roots::isolate(&UPoly, &Budget)` on the parsed polynomial
//!   (isolating intervals only, the same work as SymPy's `Poly.intervals()`);
//! * `refine` ("roots" cases only): `roots::isolate_with_factors`, then `roots::refine` of every
//!   irrational root against its own square-free factor to width 10^-22 (the work of PARI/GP's
//!   `polrootsreal`, the anchor of issue 13).
//!
//! It prints one JSON line per measurement on stdout, a readable line on stderr, and checks every
//! answer against `expect` in the inputs (W20: exactly the roots [k, k], k = 1..20; decisions:
//! the recorded truth value; all: the number of distinct real roots). A mismatch is printed loudly
//! and the process exits with status 1.
//!
//! Arguments (after `--`): case names to run (default: all). `QEPLAN_BENCH_WHAT=api` or
//! `=isolate` or `=refine` times only that measurement (handy under a profiler).

use qeplan::api::{self, QeRequest, RootsRequest};
use qeplan::Budget;
use serde_json::{json, Value};
use std::hint::black_box;
use std::time::{Duration, Instant};

struct Timing {
    best: Duration,
    reps: u32,
}

fn min_time() -> Duration {
    let s = std::env::var("QEPLAN_BENCH_MIN_TIME").ok().and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.5);
    Duration::from_secs_f64(s)
}

/// Best of N runs of `f`: at least `min_time` in total and at least 5 runs; no run starts after
/// 10 s, or when it would most likely end after 10 s.
fn time_it<T>(mut f: impl FnMut() -> T) -> Timing {
    let min_time = min_time();
    let max_time = Duration::from_secs(10);
    let start = Instant::now();
    let mut best = Duration::MAX;
    let mut reps = 0u32;
    loop {
        let t0 = Instant::now();
        black_box(f());
        let dt = t0.elapsed();
        best = best.min(dt);
        reps += 1;
        let elapsed = start.elapsed();
        if (elapsed >= min_time && reps >= 5) || elapsed + dt > max_time || reps >= 1_000_000 {
            break;
        }
    }
    Timing { best, reps }
}

/// Whether `QEPLAN_BENCH_WHAT` asks for a measurement other than `what`.
fn skip(what: &str) -> bool {
    std::env::var("QEPLAN_BENCH_WHAT").is_ok_and(|w| !w.is_empty() && w != what)
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// `"7"` or `"7/1"` as an integer.
fn as_integer(s: &str) -> Option<i64> {
    match s.split_once('/') {
        None => s.trim().parse().ok(),
        Some((n, d)) if d.trim() == "1" => n.trim().parse().ok(),
        _ => None,
    }
}

fn main() {
    let root = env!("CARGO_MANIFEST_DIR");
    let path = format!("{root}/bench/inputs.json");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {path}: {e} (run python3 bench/gen_inputs.py)"));
    let doc: Value = serde_json::from_str(&text).expect("bench/inputs.json is not JSON");
    let cases = doc["cases"].as_array().expect("inputs.json: no cases");
    let only: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with('-')).collect();

    println!("{}", json!({"meta": "native", "target": std::env::consts::ARCH, "min_time_s": min_time().as_secs_f64()}));
    let mut failures: Vec<String> = Vec::new();
    for case in cases {
        let name = case["name"].as_str().unwrap_or("?");
        if !only.is_empty() && !only.iter().any(|o| o == name) {
            continue;
        }
        let kind = case["kind"].as_str().unwrap_or("?");
        let text = case["text"].as_str().expect("case without text").to_string();
        let expect = &case["expect"];
        match kind {
            "roots" => {
                let req = RootsRequest { poly: text.clone(), digits: Some(20), budget: Some(u64::MAX) };
                // correctness first, once, outside the clock
                let mut problems = Vec::new();
                let n_roots = match api::roots(&req) {
                    Ok(reply) => {
                        if let Some(n) = expect["roots"].as_u64() {
                            if reply.roots.len() as u64 != n {
                                problems.push(format!("expected {n} real roots, qeplan found {}", reply.roots.len()));
                            }
                        }
                        if let Some(ks) = expect["integer_roots"].as_array() {
                            let want: Vec<i64> = ks.iter().filter_map(Value::as_i64).collect();
                            let got: Vec<Option<i64>> = reply
                                .roots
                                .iter()
                                .map(|r| match (as_integer(&r.interval[0]), as_integer(&r.interval[1])) {
                                    (Some(a), Some(b)) if a == b => Some(a),
                                    _ => None,
                                })
                                .collect();
                            if got.len() != want.len() || got.iter().zip(&want).any(|(g, w)| *g != Some(*w)) {
                                let shown: Vec<String> =
                                    reply.roots.iter().map(|r| format!("[{}, {}]", r.interval[0], r.interval[1])).collect();
                                problems.push(format!("expected the exact intervals [k, k] for k in {want:?}, got {}", shown.join(" ")));
                            }
                        }
                        if reply.roots.iter().any(|r| r.multiplicity != 1) {
                            problems.push("expected only simple roots".to_string());
                        }
                        Some(reply.roots.len())
                    }
                    Err(e) => {
                        problems.push(format!("api::roots failed: {} ({})", e.message, e.code));
                        None
                    }
                };
                for p in &problems {
                    failures.push(format!("{name}: {p}"));
                    eprintln!("!!! MISMATCH {name}: {p}");
                }
                if n_roots.is_none() {
                    continue;
                }
                if !skip("api") {
                    // .ok(): the reply is built either way; the closure returns no large error type.
                    let t = time_it(|| api::roots(&req).ok());
                    println!(
                        "{}",
                        json!({"name": name, "kind": kind, "what": "api", "ms": ms(t.best), "reps": t.reps, "roots": n_roots, "ok": problems.is_empty()})
                    );
                    eprintln!("  native {name:<18} api      {:>12.4} ms  ({} reps)", ms(t.best), t.reps);
                }
                if let Some(t) = if skip("isolate") { None } else { time_isolate(&text) } {
                    println!("{}", json!({"name": name, "kind": kind, "what": "isolate", "ms": ms(t.0.best), "reps": t.0.reps, "roots": t.1}));
                    eprintln!("  native {name:<18} isolate  {:>12.4} ms  ({} reps)", ms(t.0.best), t.0.reps);
                    if t.1 != n_roots.unwrap_or(0) {
                        let p = format!("roots::isolate found {} roots, api::roots {}", t.1, n_roots.unwrap_or(0));
                        eprintln!("!!! MISMATCH {name}: {p}");
                        failures.push(format!("{name}: {p}"));
                    }
                }
                if skip("refine") {
                    continue;
                }
                if let Some(t) = time_refine(&text) {
                    println!("{}", json!({"name": name, "kind": kind, "what": "refine", "ms": ms(t.0.best), "reps": t.0.reps, "roots": t.1}));
                    eprintln!("  native {name:<18} refine   {:>12.4} ms  ({} reps)", ms(t.0.best), t.0.reps);
                }
            }
            "decide" => {
                let req = QeRequest { formula: text.clone(), budget: Some(u64::MAX), ..QeRequest::default() };
                let want = expect["truth"].as_bool();
                let mut ok = true;
                match api::qe(&req) {
                    Ok(reply) => {
                        let got = match reply.result.as_str() {
                            "true" => Some(true),
                            "false" => Some(false),
                            _ => None,
                        };
                        if let Some(w) = want.filter(|_| got != want) {
                            ok = false;
                            let p = format!("expected {w:?}, qeplan decided {:?}", reply.result);
                            eprintln!("!!! MISMATCH {name}: {p}");
                            failures.push(format!("{name}: {p}"));
                        }
                    }
                    Err(e) => {
                        let p = format!("api::qe failed: {} ({})", e.message, e.code);
                        eprintln!("!!! MISMATCH {name}: {p}");
                        failures.push(format!("{name}: {p}"));
                        continue;
                    }
                }
                let t = time_it(|| api::qe(&req).ok());
                println!(
                    "{}",
                    json!({"name": name, "kind": kind, "what": "api", "ms": ms(t.best), "reps": t.reps, "result": want, "ok": ok})
                );
                eprintln!("  native {name:<18} api      {:>12.4} ms  ({} reps)", ms(t.best), t.reps);
            }
            other => eprintln!("skipping {name}: unknown kind {other:?}"),
        }
    }
    if !failures.is_empty() {
        eprintln!("\n!!! {} MISMATCH(ES) — the timings above are not to be trusted:", failures.len());
        for f in &failures {
            eprintln!("!!!   {f}");
        }
        std::process::exit(1);
    }
}

/// `roots::isolate_with_factors` then `roots::refine` of every irrational root (against its own
/// square-free factor) to width 10^-22 on the parsed
/// polynomial (the work of PARI/GP's `polrootsreal`: certified isolation and refinement, no text
/// or decimal output): the time and the number of roots.
fn time_refine(text: &str) -> Option<(Timing, usize)> {
    use qeplan::arith::{Int, Rat};
    let budget = Budget::unlimited();
    let p = qeplan::poly::parse::parse_poly(text, &budget).ok()?;
    let v = *p.vars().first()?;
    let u = p.to_upoly(v)?;
    let width = Rat::new(Int::one(), Int::from(10u32).pow(22));
    let run = || -> Option<usize> {
        let b = Budget::unlimited();
        // Each root refined against its own square-free factor, as the api does (one
        // square-free decomposition for both steps).
        let (factors, iso) = qeplan::roots::isolate_with_factors(&u, &b).ok()?;
        for (r, k) in &iso {
            black_box(qeplan::roots::refine(&factors[*k], r, &width, &b).ok()?);
        }
        Some(iso.len())
    };
    let n = run()?;
    Some((time_it(run), n))
}

/// `roots::isolate` alone on the already parsed polynomial: the time and the number of roots.
fn time_isolate(text: &str) -> Option<(Timing, usize)> {
    let budget = Budget::unlimited();
    let p = qeplan::poly::parse::parse_poly(text, &budget).ok()?;
    let v = *p.vars().first()?;
    let u = p.to_upoly(v)?;
    let n = qeplan::roots::isolate(&u, &budget).ok()?.len();
    let t = time_it(|| {
        let b = Budget::unlimited();
        qeplan::roots::isolate(&u, &b)
    });
    Some((t, n))
}
