//! The `qeplan` command-line tool: a thin layer over [`qeplan::api`] (the same requests and
//! replies as the wasm build), printing text or JSON.
//!
//! ```text
//! qeplan roots   [--json] [--digits N] [--budget STEPS] POLY|-
//! qeplan qe      [--method auto|vs|cad|ef] [--order x,y,z] [--answer] [--generic] [--at a=1,b=-2/3] [--json] [--budget STEPS] [FORMULA|-]
//! qeplan cad-view [--x NAME] [--y NAME] [--window X0,X1,Y0,Y1] [--samples N] [--json] [--budget STEPS] [FORMULA|-]
//! qeplan plan    [--budget STEPS] [FILE|-]
//! qeplan verify  [--budget STEPS] [FILE|-]
//! qeplan formula --form 8|9|10|11|12|segment [--syntax qeplan|qepcad|smtlib] [--segment N] [--pattern P] [FILE|-]
//! qeplan --version | --help
//! ```
//! `plan` and `verify` always print JSON (`plan` exits 0 whatever the verdict); `formula` prints
//! the formula's text (`--json` for the reply object). Exit status: 0 success, 2 bad input (one
//! line `error: ...` on standard error, the hint once in parentheses), 3 when the work budget
//! runs out (naming the stage; "raise it with --budget STEPS" unless a size limit, which no
//! budget lifts, was hit), 70 for an internal error (a bug: please report it).

use qeplan::api::{self, ApiError, QeRequest, RootsRequest};
use std::io::{Read, Write};
use std::process::ExitCode;

const USAGE: &str = "\
qeplan — exact motion-planning feasibility checker built on real quantifier elimination

usage:
  qeplan roots [--json] [--digits N] [--budget STEPS] POLY|-
      all real roots of a univariate polynomial, exactly isolated
  qeplan qe [--method auto|vs|cad|ef] [--order x,y,z] [--answer] [--generic] [--at a=1,b=-2/3] [--json] [--budget STEPS] [FORMULA|-]
      eliminate quantifiers (decide a closed formula); --answer adds witness terms and an exact
      witness point, --generic assumes non-degeneracy conditions (printed) instead of case splits,
      --order forces CAD's variable order (lowest level first); read from standard input when - or absent
  qeplan cad-view [--x NAME] [--y NAME] [--window X0,X1,Y0,Y1] [--samples N] [--json] [--budget STEPS] [FORMULA|-]
      the cylindrical algebraic decomposition of the plane for a formula in two free variables:
      columns, their stacks, truth values and exact samples (--json adds the curves for drawing)
  qeplan plan [--budget STEPS] [FILE|-]
      plan a motion from a problem file (JSON); prints the plan as JSON (exit 0 whatever the verdict)
  qeplan verify [--budget STEPS] [FILE|-]
      check a problem file's \"trajectory\" exactly for all times; prints the report as JSON
  qeplan formula --form 8|9|10|11|12|segment [--syntax qeplan|qepcad|smtlib] [--segment N] [--pattern P] [FILE|-]
      the paper's formula for a problem file, ready for qeplan, QEPCAD B or Z3
  qeplan --version | --help

exit status: 0 success, 2 bad input, 3 work budget exhausted";

struct Opts {
    json: bool,
    digits: Option<u32>,
    budget: Option<u64>,
    /// `qe` only: `--method`, `--answer`, `--generic`.
    method: Option<String>,
    answer: bool,
    generic: bool,
    /// `qe --at a=1,b=-2/3`: values for the free variables.
    at: Option<std::collections::BTreeMap<String, String>>,
    /// `qe --order x,y,z`: CAD's variable order.
    order: Option<Vec<String>>,
    positional: Vec<String>,
}

fn usage_error(msg: &str) -> ExitCode {
    eprintln!("error: {msg} (run `qeplan --help` for usage)");
    ExitCode::from(2)
}

fn parse_opts(args: &[String], allow_digits: bool) -> Result<Opts, String> {
    parse_opts_for(args, allow_digits, false)
}

fn parse_opts_for(args: &[String], allow_digits: bool, allow_qe: bool) -> Result<Opts, String> {
    let mut o = Opts { json: false, digits: None, budget: None, method: None, answer: false, generic: false, at: None, order: None, positional: Vec::new() };
    let mut i = 0;
    while i < args.len() {
        let a = &args[i];
        let mut value = |name: &str| -> Result<String, String> {
            i += 1;
            args.get(i).cloned().ok_or_else(|| format!("option {name} needs a value"))
        };
        match a.as_str() {
            "--json" => o.json = true,
            "--digits" if allow_digits => {
                let v = value("--digits")?;
                let d: u32 = v.parse().map_err(|_| format!("--digits takes a natural number, not `{v}`"))?;
                if d > api::MAX_DIGITS {
                    return Err(format!("--digits {d} is more than the limit of {}", api::MAX_DIGITS));
                }
                o.digits = Some(d);
            }
            "--method" if allow_qe => o.method = Some(value("--method")?),
            "--answer" if allow_qe => o.answer = true,
            "--generic" if allow_qe => o.generic = true,
            "--at" if allow_qe => {
                if o.at.is_some() {
                    return Err("--at is given twice: give all values in one --at (e.g. --at a=1,b=-2/3)".to_string());
                }
                o.at = Some(parse_at(&value("--at")?)?);
            }
            "--order" if allow_qe => {
                if o.order.is_some() {
                    return Err("--order is given twice: give the whole order in one --order (e.g. --order x,y,z)".to_string());
                }
                o.order = Some(parse_order(&value("--order")?)?);
            }
            "--budget" => {
                let v = value("--budget")?;
                o.budget = Some(v.parse().map_err(|_| format!("--budget takes a natural number of steps, not `{v}`"))?);
            }
            "--" => {
                o.positional.extend(args[i + 1..].iter().cloned());
                break;
            }
            s if s.starts_with("--") => return Err(format!("unknown option `{s}`")),
            _ => o.positional.push(a.clone()),
        }
        i += 1;
    }
    Ok(o)
}

/// `--at a=1,b=-2/3`: name=value items separated by commas. Each value is a number of the
/// formula grammar (one optional sign); an empty item, a name given twice or a malformed value
/// is an error naming its column in the option's text.
fn parse_at(text: &str) -> Result<std::collections::BTreeMap<String, String>, String> {
    let mut m = std::collections::BTreeMap::new();
    let mut col = 1;
    for part in text.split(',') {
        let here = col;
        col += part.chars().count() + 1;
        let item = part.trim();
        if item.is_empty() {
            return Err(format!("--at has an empty item at column {here} of `{text}` (write name=value items separated by single commas)"));
        }
        let Some((name, val)) = item.split_once('=') else {
            return Err(format!("--at takes name=value items separated by commas (e.g. a=1,b=-2/3), not `{item}` at column {here}"));
        };
        let (name, val) = (name.trim(), val.trim());
        let named = name.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !named {
            return Err(format!("--at: `{name}` at column {here} is not a variable name"));
        }
        let at_val = here + part.find('=').map_or(0, |i| part[..i + 1].chars().count());
        if let Err(why) = api::parse_at_value(val) {
            return Err(format!("--at: the value of `{name}` at column {at_val}: {why}"));
        }
        if m.insert(name.to_string(), val.to_string()).is_some() {
            return Err(format!("--at gives `{name}` twice (again at column {here})"));
        }
    }
    Ok(m)
}

/// `--order x,y,z`: variable names separated by commas, lowest level first. An empty item, a
/// text that is not a name or a name given twice is an error naming its column in the option's
/// text; whether the names are the formula's variables is the API's check (field `order[i]`).
fn parse_order(text: &str) -> Result<Vec<String>, String> {
    let mut out: Vec<String> = Vec::new();
    let mut col = 1;
    for part in text.split(',') {
        let here = col;
        col += part.chars().count() + 1;
        let name = part.trim();
        if name.is_empty() {
            return Err(format!("--order has an empty item at column {here} of `{text}` (write variable names separated by single commas, e.g. --order x,y,z)"));
        }
        let named = name.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !named {
            return Err(format!("--order: `{name}` at column {here} is not a variable name"));
        }
        if out.iter().any(|n| n == name) {
            return Err(format!("--order gives `{name}` twice (again at column {here})"));
        }
        out.push(name.to_string());
    }
    Ok(out)
}

/// `--window X0,X1,Y0,Y1`: four exact numbers (the number grammar of `--at`), each error naming
/// its column.
fn parse_window(text: &str) -> Result<api::WindowRequest, String> {
    let mut vals = Vec::new();
    let mut col = 1;
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != 4 {
        return Err(format!("--window takes four numbers x_min,x_max,y_min,y_max (e.g. --window -5,5,-5,5), not `{text}`"));
    }
    for (part, name) in parts.iter().zip(["x_min", "x_max", "y_min", "y_max"]) {
        let here = col;
        col += part.chars().count() + 1;
        if let Err(why) = api::parse_at_value(part) {
            return Err(format!("--window: {name} at column {here}: {why}"));
        }
        vals.push(api::ExactNumber::Text(part.trim().to_string()));
    }
    let mut it = vals.into_iter();
    let mut next = || it.next().expect("invariant: four values");
    Ok(api::WindowRequest { x_min: next(), x_max: next(), y_min: next(), y_max: next() })
}

/// The input text: the positional argument, or standard input for `-` / none.
fn input(o: &Opts, what: &str) -> Result<String, String> {
    match o.positional.as_slice() {
        [s] if s != "-" => Ok(s.clone()),
        [] | [_] => {
            let mut bytes = Vec::new();
            std::io::stdin().read_to_end(&mut bytes).map_err(|e| format!("cannot read standard input: {e}"))?;
            String::from_utf8(bytes).map_err(|e| {
                format!("standard input is not valid UTF-8 (invalid byte at offset {})", e.utf8_error().valid_up_to())
            })
        }
        more => Err(format!("expected one {what}, got {} arguments (quote the {what})", more.len())),
    }
}

/// One line on standard error: the message (with its position), then the hint once.
fn fail(e: &ApiError) -> ExitCode {
    let mut line = match (e.line, e.column, e.message.contains(" at line ")) {
        (Some(l), Some(c), false) => format!("error: {} at line {l}, column {c}", e.message),
        _ => format!("error: {}", e.message),
    };
    match &e.hint {
        Some(h) => line.push_str(&format!(" (hint: {h})")),
        // A size limit (degree, one object's memory) holds whatever the budget: no hint then.
        None if e.code == "budget_exceeded" && !e.size_limit => line.push_str(" (raise it with --budget STEPS)"),
        None => {}
    }
    eprintln!("{line}");
    ExitCode::from(if e.code == "budget_exceeded" { 3 } else { 2 })
}

fn emit_json<T: serde::Serialize>(v: &T) {
    let s = serde_json::to_string_pretty(v).expect("invariant: replies serialise");
    let mut out = std::io::stdout().lock();
    let _ = writeln!(out, "{s}");
}

fn cmd_roots(args: &[String]) -> ExitCode {
    let o = match parse_opts(args, true) {
        Ok(o) => o,
        Err(m) => return usage_error(&m),
    };
    let poly = match input(&o, "polynomial") {
        Ok(p) => p,
        Err(m) => return usage_error(&m),
    };
    match api::roots(&RootsRequest { poly, digits: o.digits, budget: o.budget }) {
        Ok(r) if o.json => {
            emit_json(&r.roots);
            ExitCode::SUCCESS
        }
        Ok(r) => {
            let v = r.variable.as_deref().unwrap_or("x");
            if r.roots.is_empty() {
                println!("no real roots");
            }
            for root in &r.roots {
                let [lo, hi] = &root.interval;
                let m = if root.multiplicity > 1 { format!(" (multiplicity {})", root.multiplicity) } else { String::new() };
                if lo == hi {
                    println!("{v} = {lo}{m}");
                } else {
                    println!("{v} in ({lo}, {hi}){m}, approx {}", root.approx);
                }
            }
            ExitCode::SUCCESS
        }
        Err(e) => fail(&e),
    }
}

fn cmd_qe(args: &[String]) -> ExitCode {
    let o = match parse_opts_for(args, false, true) {
        Ok(o) => o,
        Err(m) => return usage_error(&m),
    };
    let formula = match input(&o, "formula") {
        Ok(p) => p,
        Err(m) => return usage_error(&m),
    };
    let req = QeRequest {
        formula,
        budget: o.budget,
        method: o.method.clone(),
        order: o.order.clone(),
        answer: o.answer,
        generic: o.generic,
        at: o.at.clone(),
    };
    match api::qe(&req) {
        Ok(r) if o.json => {
            emit_json(&r);
            ExitCode::SUCCESS
        }
        Ok(r) => {
            match &r.parametric_error {
                // Only the instance at the given values was decided.
                Some(pe) => {
                    let hint = pe.hint.as_ref().map(|h| format!(" (hint: {h})")).unwrap_or_default();
                    println!("not eliminated with parameters: {}{hint}", pe.message);
                }
                None => println!("{}", r.result),
            }
            if o.answer {
                for a in &r.answers {
                    let vals: Vec<String> = a.values.iter().map(|v| format!("{} = {}", v.variable, v.value)).collect();
                    if vals.is_empty() {
                        println!("answer: if {} (no witness terms: see --json's method)", a.guard);
                    } else {
                        println!("answer: if {}: {}", a.guard, vals.join(", "));
                    }
                }
                if let Some(pt) = &r.point {
                    let vals: Vec<String> = pt
                        .iter()
                        .map(|p| if p.exact == p.approx { format!("{} = {}", p.variable, p.exact) } else { format!("{} = {} (approx {})", p.variable, p.exact, p.approx) })
                        .collect();
                    println!("point: {}", vals.join(", "));
                } else if let Some((_, why)) = r.method.split_once("no witness point: ") {
                    // The reply says why there is none (README: when that can happen).
                    println!("point: none ({})", why.split("; ").next().unwrap_or(why));
                }
            }
            for a in &r.assumptions {
                println!("assuming: {a}");
            }
            if let Some(c) = &r.cad {
                println!("{}", cad_line(c));
            }
            if let Some(ef) = &r.exists_forall {
                println!("{}", ef_line(ef));
            }
            if let (Some(at), Some(vals)) = (&r.at, &o.at) {
                let given: Vec<String> = vals.iter().map(|(k, v)| format!("{k} = {v}")).collect();
                println!("at {}: {}", given.join(", "), at.truth);
                if let Some(pt) = &at.point {
                    let vals: Vec<String> = pt
                        .iter()
                        .map(|p| if p.exact == p.approx { format!("{} = {}", p.variable, p.exact) } else { format!("{} = {} (approx {})", p.variable, p.exact, p.approx) })
                        .collect();
                    println!("{}: {}", if at.truth { "witness" } else { "counterexample" }, vals.join(", "));
                }
            }
            ExitCode::SUCCESS
        }
        Err(e) => fail(&e),
    }
}

/// The exists-forall certificate in one line: "exists-forall: witness a = 1, b = -2 (certified
/// exactly for all t)" or "exists-forall: false at the time set {t = 1/2*T} (relaxation decided by
/// ...)".
fn ef_line(ef: &api::ExistsForallReply) -> String {
    if ef.kind == "witness" {
        let vals: Vec<String> = ef.witness.iter().map(|v| format!("{} = {}", v.variable, v.value)).collect();
        format!("exists-forall: witness {} (certified exactly for all {}, re-checked)", vals.join(", "), ef.variable)
    } else {
        let times: Vec<String> = ef.times.iter().map(|i| format!("{} = {}", ef.variable, i.time)).collect();
        format!(
            "exists-forall: false already at the time set {{{}}} (the relaxation decided by {})",
            times.join(", "),
            ef.relaxation_method.as_deref().unwrap_or("quantifier elimination")
        )
    }
}

/// "cad: order x, y; factors 2, 1; cells 5, 13; projection: ..." (the reply's `cad`).
fn cad_line(c: &api::CadReply) -> String {
    let list = |v: Vec<String>| v.join(", ");
    format!(
        "cad: order {}; projection factors per level {}; cells per level {}; projection: {}",
        c.order.join(", "),
        list(c.factors.iter().map(|n| n.to_string()).collect()),
        list(c.cells.iter().map(|n| n.to_string()).collect()),
        c.projection
    )
}

fn cmd_cad_view(args: &[String]) -> ExitCode {
    let mut rest = Vec::new();
    let (mut x, mut y, mut window, mut samples) = (None, None, None, None);
    let mut i = 0;
    while i < args.len() {
        let a = args[i].as_str();
        if matches!(a, "--x" | "--y" | "--window" | "--samples") {
            i += 1;
            let Some(v) = args.get(i).cloned() else { return usage_error(&format!("option {a} needs a value")) };
            match a {
                "--x" => x = Some(v),
                "--y" => y = Some(v),
                "--window" => match parse_window(&v) {
                    Ok(w) => window = Some(w),
                    Err(m) => return usage_error(&m),
                },
                _ => match v.parse::<usize>() {
                    Ok(n) => samples = Some(n),
                    Err(_) => return usage_error(&format!("--samples takes a natural number of points, not `{v}`")),
                },
            }
        } else {
            rest.push(args[i].clone());
        }
        i += 1;
    }
    let o = match parse_opts(&rest, false) {
        Ok(o) => o,
        Err(m) => return usage_error(&m),
    };
    let formula = match input(&o, "formula") {
        Ok(p) => p,
        Err(m) => return usage_error(&m),
    };
    let req = api::CadViewRequest { formula, x, y, window, samples, budget: o.budget };
    match api::cad_view(&req) {
        Ok(r) if o.json => {
            emit_json(&r);
            ExitCode::SUCCESS
        }
        Ok(r) => {
            let w = &r.window;
            println!("{} in [{}, {}], {} in [{}, {}]", r.x, w.x_min, w.x_max, r.y, w.y_min, w.y_max);
            println!("{}", cad_line(&r.cad));
            let exact = |s: &api::SampleReply| if s.exact == s.approx { s.exact.clone() } else { format!("{} (approx {})", s.exact, s.approx) };
            for c in &r.columns {
                let kind = if c.section { "section" } else { "sector" };
                println!("column {} ({kind}): {} = {}", c.index, r.x, exact(&c.sample));
                for k in &c.cells {
                    let kind = if k.section { "section" } else { "sector" };
                    println!("  cell ({}, {}) {kind} {}: {} = {}", c.index, k.index, k.truth, r.y, exact(&k.sample));
                }
            }
            ExitCode::SUCCESS
        }
        Err(e) => fail(&e),
    }
}

/// A whole file (or standard input for `-` / none) as UTF-8 text.
fn file_input(o: &Opts) -> Result<String, String> {
    match o.positional.as_slice() {
        [f] if f != "-" => {
            let bytes = std::fs::read(f).map_err(|e| format!("cannot read {f}: {e}"))?;
            String::from_utf8(bytes)
                .map_err(|e| format!("{f} is not valid UTF-8 (invalid byte at offset {})", e.utf8_error().valid_up_to()))
        }
        _ => input(o, "file"),
    }
}

fn cmd_problem(args: &[String], verify: bool) -> ExitCode {
    let o = match parse_opts(args, false) {
        Ok(o) => o,
        Err(m) => return usage_error(&m),
    };
    let text = match file_input(&o) {
        Ok(t) => t,
        Err(m) => return usage_error(&m),
    };
    let problem = serde_json::Value::String(text);
    let out = if verify {
        api::verify(&api::VerifyRequest { problem, budget: o.budget }).map(|r| emit_json(&r))
    } else {
        api::plan(&api::PlanRequest { problem, budget: o.budget }).map(|r| emit_json(&r))
    };
    match out {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(&e),
    }
}

fn cmd_formula(args: &[String]) -> ExitCode {
    let mut rest = Vec::new();
    let (mut form, mut syntax, mut segment, mut pattern) = (None, None, None, None);
    let mut i = 0;
    while i < args.len() {
        let take = |i: &mut usize| -> Option<String> {
            *i += 1;
            args.get(*i).cloned()
        };
        match args[i].as_str() {
            "--form" => form = take(&mut i),
            "--syntax" => syntax = take(&mut i),
            "--segment" => match take(&mut i).map(|s| s.parse::<usize>()) {
                Some(Ok(n)) => segment = Some(n),
                _ => return usage_error("--segment takes a segment number (0 is the first)"),
            },
            "--pattern" => pattern = take(&mut i),
            _ => rest.push(args[i].clone()),
        }
        i += 1;
    }
    let Some(form) = form else { return usage_error("formula needs --form (one of 8, 9, 10, 11, 12, segment)") };
    let o = match parse_opts(&rest, false) {
        Ok(o) => o,
        Err(m) => return usage_error(&m),
    };
    let text = match file_input(&o) {
        Ok(t) => t,
        Err(m) => return usage_error(&m),
    };
    let req = api::FormulaRequest { problem: serde_json::Value::String(text), form, syntax, segment, pattern, budget: o.budget };
    match api::formula(&req) {
        Ok(r) if o.json => {
            emit_json(&r);
            ExitCode::SUCCESS
        }
        Ok(r) => {
            print!("{}", r.text);
            ExitCode::SUCCESS
        }
        Err(e) => fail(&e),
    }
}

fn run(args: Vec<String>) -> ExitCode {
    match args.first().map(String::as_str) {
        Some("roots") => cmd_roots(&args[1..]),
        Some("qe") => cmd_qe(&args[1..]),
        Some("cad-view") => cmd_cad_view(&args[1..]),
        Some("plan") => cmd_problem(&args[1..], false),
        Some("verify") => cmd_problem(&args[1..], true),
        Some("formula") => cmd_formula(&args[1..]),
        Some("--version" | "-V" | "version") => {
            println!("qeplan {}", api::VERSION);
            ExitCode::SUCCESS
        }
        Some("--help" | "-h" | "help") => {
            println!("{USAGE}");
            ExitCode::SUCCESS
        }
        Some(other) => usage_error(&format!("unknown command `{other}`")),
        None => {
            eprintln!("{USAGE}");
            ExitCode::from(2)
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args_os()
        .skip(1)
        .map(|a| a.into_string().unwrap_or_else(|a| a.to_string_lossy().into_owned()))
        .collect();
    // A panic is a bug; report it as an internal error instead of a backtrace dump.
    std::panic::set_hook(Box::new(|info| {
        eprintln!("error: internal error (a bug in qeplan, please report it): {info}");
    }));
    match std::panic::catch_unwind(|| run(args)) {
        Ok(code) => code,
        Err(_) => ExitCode::from(70),
    }
}
