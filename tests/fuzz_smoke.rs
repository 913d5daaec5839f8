//! The fuzz targets' bodies (`fuzz/bodies.rs`: `qe`, `plan`, `verify`) on their seed corpus and
//! a few thousand deterministic mutations of it, without libFuzzer or ASAN: the CI smoke for
//! the `cargo fuzz` targets (README, "Fuzzing").
//!
//! Seeds: every golden QE input (`tests/golden/qe`), the README's formulas, the example scenes,
//! every scene's own plan fed back as a trajectory, and the curated files in `fuzz/seeds/<target>`
//! (hostile inputs and regressions; one input per file). Mutations (a seeded splitmix64): byte
//! flips, token splices from other seeds, number blow-ups, duplicated JSON keys, deep nesting, and
//! up to three of them stacked.
//!
//! Each input runs under `catch_unwind` in a thread with a 2 MiB stack; a panic or a malformed
//! outcome is a failure, reported with the input (escaped) and written to
//! `target/fuzz-smoke/<target>/` for replay. Nothing asserts time; the slowest inputs and the
//! rate are printed.
//!
//! `QEPLAN_FUZZ_SEED` (default fixed) and `QEPLAN_FUZZ_CASES` (mutations per target, default
//! 2500) replay or scale the run; `QEPLAN_FUZZ_EXTRA=dir` adds `dir/<target>/*` as seeds; `QEPLAN_FUZZ_CORPUS=fuzz/corpus` also writes the seeds there,
//! one file each, as the starting corpus of `cargo fuzz run` (see `scripts/fuzz.sh`).

#[path = "../fuzz/bodies.rs"]
mod bodies;

use std::path::{Path, PathBuf};
use std::sync::Once;
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

// ---------------------------------------------------------------------------------------------
// Seeds.

fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir).map(|d| d.filter_map(|e| e.ok()).map(|e| e.path()).filter(|p| p.is_file()).collect()).unwrap_or_default();
    v.sort();
    v
}

/// `fuzz/seeds/<target>/*`, and `$QEPLAN_FUZZ_EXTRA/<target>/*` when set (e.g. to replay the
/// crash files of a `cargo fuzz` run without libFuzzer).
fn curated(target: &str) -> Vec<Vec<u8>> {
    let mut dirs = vec![root().join("fuzz/seeds").join(target)];
    if let Ok(extra) = std::env::var("QEPLAN_FUZZ_EXTRA") {
        dirs.push(root().join(extra).join(target));
    }
    dirs.iter().flat_map(|d| files_in(d)).map(|p| std::fs::read(p).expect("readable seed")).collect()
}

fn qe_seeds() -> Vec<Vec<u8>> {
    let mut out: Vec<Vec<u8>> = Vec::new();
    for f in files_in(&root().join("tests/golden/qe")) {
        let text = std::fs::read_to_string(&f).expect("readable golden file");
        for line in text.lines() {
            if let Some(rest) = line.strip_prefix("input:").or_else(|| line.strip_prefix("expected:")) {
                let rest = rest.trim();
                if rest != "?" && !rest.is_empty() {
                    out.push(rest.as_bytes().to_vec());
                }
            }
        }
    }
    for s in [
        "all t: 0 <= t <= 1 ==> t^2 - t + 1/4 >= 0",
        "ex x: x^2 = 2 and x > 0",
        "ex x, y: x + y = 1 and x - 2*y = 3 and x^2 + y^2 <= 10",
        "ex x: a*x + b = 0",
        "ex x: a*x^2 + b*x + c < 0",
        "not (ex x: x > 0) <==> false",
    ] {
        out.push(s.as_bytes().to_vec());
    }
    // The option byte (fuzz/bodies.rs): answers, generic and `vs` on a few seeds.
    for (i, flags) in [2u8, 4, 1, 6, 7].into_iter().enumerate() {
        if let Some(s) = out.get(i * 3).cloned() {
            out.push([vec![flags], s].concat());
        }
    }
    out.extend(curated("qe"));
    out
}

fn scenes() -> Vec<Vec<u8>> {
    files_in(&root().join("examples/scenes")).iter().filter(|p| p.extension().is_some_and(|e| e == "json")).map(|p| std::fs::read(p).expect("readable scene")).collect()
}

fn plan_seeds() -> Vec<Vec<u8>> {
    let mut out = scenes();
    out.extend(curated("plan"));
    out
}

/// Every scene with a trajectory of its own, and every plannable scene with its plan as the
/// trajectory.
fn verify_seeds() -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    for s in scenes() {
        let Ok(mut v) = serde_json::from_slice::<serde_json::Value>(&s) else { continue };
        if v.get("trajectory").is_some() {
            out.push(s.clone());
            continue;
        }
        let req = qeplan::api::PlanRequest { problem: v.clone(), budget: None };
        let Ok(plan) = qeplan::api::plan(&req) else { continue };
        let Ok(plan) = serde_json::to_value(&plan) else { continue };
        v["trajectory"] = plan;
        out.push(serde_json::to_vec_pretty(&v).expect("serialisable"));
    }
    out.extend(curated("verify"));
    out
}

// ---------------------------------------------------------------------------------------------
// Mutations.

/// splitmix64.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }
}

/// Bytes that matter to the grammars and to JSON.
const INTERESTING: &[&[u8]] = &[
    b"(", b")", b"^", b"-", b"/", b"*", b"+", b"0", b"9", b"=", b"<", b"<=", b" ", b"\n", b":", b",", b"\"", b"{", b"}", b"[", b"]",
    b"\\", b"ex ", b"all ", b"not ", b" and ", b" or ", b" ==> ", b"x", b"t", b"null", b"true", "\u{e9}".as_bytes(), b"\xff",
];

/// Numbers that stress exact arithmetic, exponents and sizes.
const BIG: &[&str] = &[
    "0", "-0", "1/0", "0/0", "-1", "1/3", "0.000000000001", "99999999999999999999999999999999999999", "18446744073709551617",
    "4294967297", "1e308", "10000", "3000", "1024", "2147483648", "123456789/987654321987654321",
];

/// Token boundaries: positions where the character class changes.
fn boundaries(s: &[u8]) -> Vec<usize> {
    let class = |b: u8| if b.is_ascii_alphanumeric() || b == b'_' || b == b'.' { 0 } else if b.is_ascii_whitespace() { 1 } else { 2 + b as u32 };
    let mut v = vec![0];
    for i in 1..s.len() {
        if class(s[i]) != class(s[i - 1]) || class(s[i]) >= 2 {
            v.push(i);
        }
    }
    v.push(s.len());
    v
}

fn random_token(rng: &mut Rng, s: &[u8]) -> Vec<u8> {
    let b = boundaries(s);
    if b.len() < 2 {
        return s.to_vec();
    }
    let i = rng.below(b.len() - 1);
    let j = (i + 1 + rng.below(3)).min(b.len() - 1);
    s[b[i]..b[j]].to_vec()
}

/// Positions of numbers (runs of digits, with `.` and `/` inside).
fn numbers(s: &[u8]) -> Vec<(usize, usize)> {
    let mut v = Vec::new();
    let mut i = 0;
    while i < s.len() {
        if s[i].is_ascii_digit() && (i == 0 || !(s[i - 1].is_ascii_alphabetic() || s[i - 1] == b'_')) {
            let start = i;
            while i < s.len() && (s[i].is_ascii_digit() || s[i] == b'.' || s[i] == b'/') {
                i += 1;
            }
            v.push((start, i));
        } else {
            i += 1;
        }
    }
    v
}

fn mutate_once(rng: &mut Rng, s: &[u8], others: &[Vec<u8>], json: bool) -> Vec<u8> {
    let mut s = s.to_vec();
    match rng.below(7) {
        // Byte flips: a bit, or an interesting token in place of a byte.
        0 => {
            if s.is_empty() {
                return INTERESTING[rng.below(INTERESTING.len())].to_vec();
            }
            for _ in 0..1 + rng.below(4) {
                let i = rng.below(s.len());
                if rng.below(2) == 0 {
                    s[i] ^= 1 << rng.below(8);
                } else {
                    let t = rng.pick(INTERESTING).to_vec();
                    s.splice(i..(i + 1).min(s.len()), t);
                }
            }
            s
        }
        // Token splice: a few tokens of another seed inserted or replacing tokens here.
        1 | 2 => {
            let donor = rng.pick(others).clone();
            let t = random_token(rng, &donor);
            let b = boundaries(&s);
            let i = *rng.pick(&b);
            let j = if rng.below(2) == 0 { i } else { b.iter().copied().find(|&x| x > i).unwrap_or(i) };
            s.splice(i..j, t);
            s
        }
        // Number blow-up.
        3 => {
            let ns = numbers(&s);
            if ns.is_empty() {
                let i = rng.below(s.len() + 1);
                s.splice(i..i, format!("^{}", rng.pick(BIG)).into_bytes());
                return s;
            }
            let (a, b) = *rng.pick(&ns);
            let big = rng.pick(BIG).to_string();
            let new = match rng.below(3) {
                0 => big,
                1 => format!("{}{}", String::from_utf8_lossy(&s[a..b]), "0".repeat(1 + rng.below(400))),
                _ => format!("{}^{}", String::from_utf8_lossy(&s[a..b]), rng.pick(BIG)),
            };
            s.splice(a..b, new.into_bytes());
            s
        }
        // Duplicated key (JSON): `"key": value` of the same object, or of another seed, put in
        // front of an existing `"key":`.
        4 if json => {
            let keys: Vec<usize> = (0..s.len()).filter(|&i| s[i] == b'"' && s[i + 1..].iter().position(|&c| c == b'"').is_some_and(|e| s[i + 1 + e + 1..].starts_with(b":"))).collect();
            if keys.is_empty() {
                return s;
            }
            let i = *rng.pick(&keys);
            let end = i + 1 + s[i + 1..].iter().position(|&c| c == b'"').expect("closing quote");
            let key = s[i..=end].to_vec();
            let value: &[u8] = *rng.pick(&[b"null" as &[u8], b"[]", b"{}", b"0", b"\"\"", b"[[\"1\",\"2\"]]", b"\"x^2 <= 1\""]);
            let dup = [key.as_slice(), b": ", value, b", "].concat();
            s.splice(i..i, dup);
            s
        }
        // Deep nesting.
        5 | 4 => {
            let n = *rng.pick(&[8usize, 64, 199, 200, 201, 1000, 20_000]);
            let (open, close): (&[u8], &[u8]) = if json {
                *rng.pick(&[(b"[" as &[u8], b"]" as &[u8]), (b"{\"a\":", b"}")])
            } else {
                *rng.pick(&[(b"(" as &[u8], b")" as &[u8]), (b"not ", b""), (b"ex x: ", b""), (b"true ==> ", b""), (b"-(", b")")])
            };
            let b = boundaries(&s);
            let i = *rng.pick(&b);
            let j = b.iter().copied().filter(|&x| x >= i).nth(rng.below(6)).unwrap_or(s.len());
            let mut out = s[..i].to_vec();
            out.extend(open.repeat(n));
            out.extend_from_slice(&s[i..j]);
            out.extend(close.repeat(n));
            out.extend_from_slice(&s[j..]);
            out
        }
        // Truncation or duplication of a stretch.
        _ => {
            let b = boundaries(&s);
            let i = *rng.pick(&b);
            let j = *rng.pick(&b);
            let (i, j) = (i.min(j), i.max(j));
            if rng.below(2) == 0 {
                s.drain(i..j);
            } else {
                let part = s[i..j].to_vec();
                s.splice(j..j, part);
            }
            s
        }
    }
}

/// Regions for the JSON-aware mutation: degenerate, high-degree, huge, unions, empty, everything.
const REGIONS: &[&str] = &[
    "x^2 + y^2 <= 0", "(x-2)^10 + (y-2)^10 <= 1", "x*y >= 1000000000000", "x = 2", "x^2 + y^2 < 1 or x > 3", "false", "true",
    "x + y <> 5", "not (x >= 0)", "(x - 5/2)^2 + (y - 1)^2 <= 1/1000000000000000000000", "x^3 - y^2 = 0", "ex y: x = y^2",
];

/// A JSON-aware mutation, which keeps the file well formed so that it reaches the validation and
/// the planner: one leaf or list changed.
fn mutate_json(rng: &mut Rng, s: &[u8]) -> Vec<u8> {
    use serde_json::Value;
    let Ok(mut v) = serde_json::from_slice::<Value>(s) else { return s.to_vec() };
    // Pick a random node by walking down from the root; its JSON pointer.
    let mut pointer = String::new();
    let mut at = &v;
    for _ in 0..rng.below(6) {
        let (step, next) = match at {
            Value::Object(m) if !m.is_empty() => {
                let (k, n) = m.iter().nth(rng.below(m.len())).expect("non-empty");
                (k.replace('~', "~0").replace('/', "~1"), n)
            }
            Value::Array(a) if !a.is_empty() => {
                let i = rng.below(a.len());
                (i.to_string(), &a[i])
            }
            _ => break,
        };
        pointer.push('/');
        pointer.push_str(&step);
        at = next;
    }
    let node = v.pointer_mut(&pointer).expect("a pointer just walked");
    match node {
        Value::String(text) => {
            *text = if text.contains(['x', 'y', 'z']) && rng.below(2) == 0 {
                rng.pick(REGIONS).to_string()
            } else {
                rng.pick(BIG).to_string()
            }
        }
        Value::Array(a) if !a.is_empty() => match rng.below(3) {
            0 => {
                let i = rng.below(a.len());
                a.remove(i);
            }
            1 => {
                let i = rng.below(a.len());
                let x = a[i].clone();
                a.insert(i, x);
            }
            _ => a.reverse(),
        },
        Value::Object(m) if !m.is_empty() => {
            let k = m.keys().nth(rng.below(m.len())).cloned().expect("non-empty");
            if rng.below(2) == 0 {
                m.remove(&k);
            } else {
                m.insert(k, Value::Null);
            }
        }
        other => *other = serde_json::json!(*rng.pick(&[0i64, -1, 1, 3, 4, 9, 1 << 40])),
    }
    serde_json::to_vec(&v).expect("serialisable")
}

/// A formula-aware mutation for `qe`: seeds combined with connectives and quantifiers.
fn mutate_formula(rng: &mut Rng, seeds: &[Vec<u8>]) -> Vec<u8> {
    let text = |rng: &mut Rng| {
        let s = rng.pick(seeds);
        let s = s.strip_prefix(&[s.first().copied().filter(|&b| b < 8).unwrap_or(b' ')][..]).unwrap_or(s);
        String::from_utf8_lossy(s).into_owned()
    };
    let (a, b) = (text(rng), text(rng));
    let v = *rng.pick(&["x", "y", "a", "t", "s", "b"]);
    match rng.below(6) {
        0 => format!("({a}) and ({b})"),
        1 => format!("({a}) or not ({b})"),
        2 => format!("ex {v}: ({a})"),
        3 => format!("all {v}: ({a}) ==> ({b})"),
        4 => format!("({a}) <==> ({b})"),
        _ => { let w: &str = *rng.pick(&["x", "(x+1)", "(x^2)", "y", "(a*b)", "0"]); a.replace(v, w) }
    }
    .into_bytes()
}

fn mutate(rng: &mut Rng, seeds: &[Vec<u8>], json: bool) -> Vec<u8> {
    let mut s = rng.pick(seeds).clone();
    // Most inputs stay well formed (a structural mutation only: JSON leaves, formula
    // combinations); a third (JSON) or half (formulas) get one to three textual mutations on top.
    if json {
        for _ in 0..1 + rng.below(2) {
            s = mutate_json(rng, &s);
        }
    } else if rng.below(3) > 0 {
        s = mutate_formula(rng, seeds);
    }
    if rng.below(if json { 3 } else { 2 }) == 0 {
        for _ in 0..1 + rng.below(3) {
            s = mutate_once(rng, &s, seeds, json);
        }
    }
    s
}

// ---------------------------------------------------------------------------------------------
// The runner.

thread_local! {
    static LAST_PANIC: std::cell::RefCell<Option<String>> = const { std::cell::RefCell::new(None) };
}

/// Panics in the fuzz workers are recorded (message and location) instead of printed.
fn quiet_panics() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !std::thread::current().name().is_some_and(|n| n.starts_with("fuzz-")) {
                return default(info);
            }
            let msg = info.payload().downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| info.payload().downcast_ref::<String>().cloned()).unwrap_or_default();
            let loc = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
            LAST_PANIC.with(|p| *p.borrow_mut() = Some(format!("panicked: {msg}{loc}")));
        }));
    });
}

fn show(input: &[u8]) -> String {
    let s = String::from_utf8_lossy(input);
    let s: String = s.chars().flat_map(char::escape_default).collect();
    if s.len() > 600 {
        format!("{}... ({} bytes)", &s[..s.char_indices().nth(600).map_or(s.len(), |(i, _)| i)], input.len())
    } else {
        s
    }
}

fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

fn run(target: &str, body: fn(&[u8]) -> bodies::Check, seeds: Vec<Vec<u8>>, json: bool, default_seed: u64) {
    quiet_panics();
    let seed = env_u64("QEPLAN_FUZZ_SEED", default_seed);
    let cases = env_u64("QEPLAN_FUZZ_CASES", 2500) as usize;
    eprintln!("fuzz_smoke {target}: {} seeds, {cases} mutations, seed {seed} (replay with QEPLAN_FUZZ_SEED={seed})", seeds.len());
    assert!(!seeds.is_empty(), "{target}: no seeds");
    if let Ok(dir) = std::env::var("QEPLAN_FUZZ_CORPUS") {
        let dir = root().join(dir).join(target);
        std::fs::create_dir_all(&dir).expect("corpus directory");
        for (i, s) in seeds.iter().enumerate() {
            std::fs::write(dir.join(format!("seed-{i:03}")), s).expect("writable corpus");
        }
        eprintln!("fuzz_smoke {target}: wrote {} seeds to {}", seeds.len(), dir.display());
    }
    let mut rng = Rng(seed);
    let mut inputs: Vec<Vec<u8>> = seeds.clone();
    inputs.extend((0..cases).map(|_| mutate(&mut rng, &seeds, json)));
    let total = inputs.len();
    let start = Instant::now();
    // One worker thread with an explicit stack (the default test thread's size, so RUST_MIN_STACK
    // does not change what is tested); inputs go in one by one.
    let (tx, rx) = std::sync::mpsc::channel::<Vec<u8>>();
    let (rtx, rrx) = std::sync::mpsc::channel::<(Vec<u8>, Result<&'static str, String>, Duration)>();
    let worker = std::thread::Builder::new()
        .name(format!("fuzz-{target}"))
        .stack_size(2 << 20)
        .spawn(move || {
            for input in rx {
                let t = Instant::now();
                let r = std::panic::catch_unwind(|| body(&input));
                let outcome = match r {
                    Ok(Ok(kind)) => Ok(kind),
                    Ok(Err(e)) => Err(format!("malformed outcome: {e}")),
                    Err(_) => Err(LAST_PANIC.with(|p| p.borrow_mut().take()).unwrap_or_else(|| "panicked".into())),
                };
                if rtx.send((input, outcome, t.elapsed())).is_err() {
                    break;
                }
            }
        })
        .expect("worker thread");
    for input in inputs {
        tx.send(input).expect("worker alive");
    }
    drop(tx);
    let mut failures = Vec::new();
    let mut slowest: Vec<(Duration, Vec<u8>)> = Vec::new();
    let mut kinds: std::collections::BTreeMap<&'static str, usize> = Default::default();
    for (input, outcome, took) in rrx {
        match outcome {
            Ok(kind) => *kinds.entry(kind).or_default() += 1,
            Err(f) => failures.push((input.clone(), f)),
        }
        slowest.push((took, input));
        slowest.sort_by(|a, b| b.0.cmp(&a.0));
        slowest.truncate(3);
    }
    worker.join().expect("the worker catches every panic");
    let secs = start.elapsed().as_secs_f64();
    eprintln!("fuzz_smoke {target}: {total} inputs in {secs:.1} s ({:.0}/s), {} failures; outcomes {kinds:?}", total as f64 / secs, failures.len());
    for (t, input) in &slowest {
        eprintln!("  slow: {t:?}: {}", show(input));
    }
    if !failures.is_empty() {
        let dir = root().join("target/fuzz-smoke").join(target);
        let _ = std::fs::create_dir_all(&dir);
        let mut report = String::new();
        for (i, (input, f)) in failures.iter().enumerate() {
            let path = dir.join(format!("failure-{i:03}"));
            let _ = std::fs::write(&path, input);
            report.push_str(&format!("\n{}\n  input: {}\n  replay: cargo fuzz run {target} {}\n", f, show(input), path.display()));
        }
        panic!("{target}: {} of {total} inputs failed:{report}", failures.len());
    }
}

#[test]
fn qe_seeds_and_mutations() {
    run("qe", bodies::qe, qe_seeds(), false, 0x5EED_0001);
}

#[test]
fn plan_seeds_and_mutations() {
    run("plan", bodies::plan, plan_seeds(), true, 0x5EED_0002);
}

#[test]
fn verify_seeds_and_mutations() {
    run("verify", bodies::verify, verify_seeds(), true, 0x5EED_0003);
}
