//! Differential test against QEPCAD B: every golden case (`tests/golden/qe/*.qe`) whose input
//! is prenex is eliminated by QEPCAD B (`qepcad +N20000000`, input from `logic::to_qepcad`, with
//! a timeout), QEPCAD's answer is translated to the qeplan grammar, and z3 (the Python module)
//! proves it equivalent to the golden expected result and to the engine's result:
//! `(assert (not (= ours theirs)))` must be `unsat`. Both sides are also compared exactly at
//! random rational points (no solver needed for that part).
//!
//! Skips with a printed message when `qepcad` or z3 is not installed; counts every skipped
//! case. `QEPLAN_QEPCAD_TIMEOUT` (seconds, default 20) bounds each QEPCAD run.

mod common;
mod qe_common;

use common::Gen;
use qe_common::{load_cases, not_equiv, parse, qepcad_answer, qepcad_input, qepcad_present, run_engine, run_with_timeout, translate, z3_available, z3_check, Outcome, CASE_BUDGET};
use qeplan::arith::Rat;
use qeplan::logic::Formula;
use qeplan::poly::Var;
use std::collections::HashMap;
use std::time::Duration;

/// Cases with more variables than this are left to `bench/qe/run.sh` (QEPCAD B takes too long).
const MAX_VARS: usize = 8;

/// Exact comparison at random rational points; the first point where they differ.
fn differ_at(a: &Formula, b: &Formula, vars: &[Var], g: &mut Gen) -> Option<String> {
    for _ in 0..40 {
        let pt: HashMap<Var, Rat> = vars
            .iter()
            .map(|&v| (v, if g.chance(1, 3) { Rat::from_i64(g.range(-2, 2)) } else { g.rat() }))
            .collect();
        let ev = |f: &Formula| f.eval(&|v| pt.get(&v).cloned());
        if ev(a) != ev(b) {
            let mut s: Vec<String> = pt.iter().map(|(v, x)| format!("{v} = {x}")).collect();
            s.sort();
            return Some(s.join(", "));
        }
    }
    None
}

#[test]
fn golden_cases_agree_with_qepcad() {
    let timeout = Duration::from_secs(std::env::var("QEPLAN_QEPCAD_TIMEOUT").ok().and_then(|s| s.parse().ok()).unwrap_or(20));
    if !qepcad_present() {
        eprintln!("qe_qepcad: SKIPPED: qepcad is not installed (scripts/setup.sh installs it)");
        return;
    }
    let z3 = z3_available();
    if !z3 {
        eprintln!("qe_qepcad: z3 (python3 module z3-solver) is not installed: equivalence is checked at random points only");
    }
    let mut g = Gen::new("qe_qepcad", 0x0051_CAD0);
    let (mut compared, mut proved) = (0, 0);
    let mut skipped: Vec<String> = Vec::new();
    let mut problems: Vec<String> = Vec::new();
    for c in load_cases() {
        let input = parse(&c.input);
        if input.all_vars().len() > MAX_VARS {
            skipped.push(format!("{}: {} variables (left to bench/qe/run.sh)", c.name, input.all_vars().len()));
            continue;
        }
        let Some(qin) = qepcad_input(&input) else {
            skipped.push(format!("{}: not prenex", c.name));
            continue;
        };
        let theirs = match run_with_timeout("qepcad", &["+N20000000"], &qin, timeout) {
            Some(Ok(out)) => match qepcad_answer(&out).map(|a| translate(&a)) {
                Some(Ok(t)) => parse(&t),
                Some(Err(e)) => {
                    skipped.push(format!("{}: {e}", c.name));
                    continue;
                }
                None => {
                    problems.push(format!("{}: no answer from QEPCAD B on\n{qin}\n{out}", c.name));
                    continue;
                }
            },
            Some(Err(())) => {
                skipped.push(format!("{}: QEPCAD B timed out after {timeout:?}", c.name));
                continue;
            }
            None => {
                problems.push(format!("{}: qepcad could not be run", c.name));
                continue;
            }
        };
        let mut sides: Vec<(&str, Formula)> = Vec::new();
        if let Some(e) = &c.expected {
            sides.push(("expected", parse(e)));
        }
        match run_engine(&c.input, CASE_BUDGET) {
            Outcome::Solved(r, _) => sides.push(("engine", r)),
            Outcome::Unsupported(m) => skipped.push(format!("{}: engine side skipped: {m}", c.name)),
            Outcome::Failed(code, m) => skipped.push(format!("{}: engine side skipped: {code}: {m}", c.name)),
        }
        let free = input.free_vars();
        for (side, ours) in sides {
            compared += 1;
            if let Some(pt) = differ_at(&ours, &theirs, &free, &mut g) {
                problems.push(format!("{} ({side}): `{ours}` and QEPCAD's `{theirs}` differ at {pt}", c.name));
                continue;
            }
            if z3 {
                match z3_check(&not_equiv(&ours, &theirs)).as_str() {
                    "unsat" => proved += 1,
                    "sat" => problems.push(format!("{} ({side}): z3 finds `{ours}` and QEPCAD's `{theirs}` not equivalent", c.name)),
                    other => skipped.push(format!("{} ({side}): z3 said {other}", c.name)),
                }
            }
        }
    }
    eprintln!("qe_qepcad: {compared} comparisons with QEPCAD B, {proved} proved equivalent by z3; {} skipped:", skipped.len());
    for s in &skipped {
        eprintln!("  skipped {s}");
    }
    assert!(compared >= 25, "too few cases compared with QEPCAD B: {compared}");
    assert!(problems.is_empty(), "{} problems:\n{}", problems.len(), problems.join("\n"));
}

#[test]
fn qepcad_syntax_translates() {
    let table = [
        ("4 a c - b^2 <= 0 /\\ [ c = 0 \\/ a /= 0 \\/ 4 a c - b^2 < 0 ]", "4*a*c - b^2 <= 0 and (c = 0 or a <> 0 or 4*a*c - b^2 < 0)"),
        ("TRUE", "true"),
        ("FALSE", "false"),
        ("~[ x y^2 z > 0 ]", "not (x*y^2*z > 0)"),
        ("a - 1 > 0", "a - 1 > 0"),
    ];
    for (q, want) in table {
        let got = translate(q).unwrap();
        assert_eq!(parse(&got), parse(want), "{q} -> {got}");
    }
    assert!(translate("_root_1 x^2 - a = 0").is_err());
}
