//! The plain-Rust, serde-shaped API: what the CLI's `--json` output and the wasm shim expose.
//!
//! Exact numbers cross the boundary as strings (`"51/16"`); approximations are labelled
//! `approx`. Every function validates its input and returns an [`ApiError`] with a stable
//! `code`, a message, and (for text) the line and column of the problem.

use crate::algebraic::Real;
use crate::arith::Rat;
use crate::budget::Budget;
use crate::error::Error;
use crate::logic::parse_formula;
use crate::poly::parse::parse_poly;

use crate::roots;
use serde::{Deserialize, Serialize};

mod cad;
mod motion;
mod replan;
pub use cad::{
    cad_view, CadReply, CadViewReply, CadViewRequest, CellReply, ColumnReply, ExactNumber, SampleReply, WindowReply, WindowRequest,
    CAD_VIEW_DEFAULT_SAMPLES, CAD_VIEW_MAX_SAMPLES, DEFAULT_WINDOW,
};
pub use motion::{
    ContactReply, FailureReply, InfeasibilityReply, ParameterRegionReply, ParameterSetReply, PlanReply, SegmentReply, VerifyReply, MAX_COEFFICIENT_DIGITS,
};
pub use replan::{Replanner, REPLAN_CACHE_SEGMENTS};

/// The crate version.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Default number of digits in `approx` fields.
pub const DEFAULT_DIGITS: u32 = 20;
/// Largest accepted `digits`.
pub const MAX_DIGITS: u32 = 1000;

/// `roots`: all real roots of a univariate polynomial.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RootsRequest {
    /// The polynomial, in the qeplan grammar (one variable, any name).
    pub poly: String,
    /// Digits after the decimal point in `approx` (default 20).
    #[serde(default)]
    pub digits: Option<u32>,
    /// Work budget in steps (default [`Budget::DEFAULT_STEPS`]).
    #[serde(default)]
    pub budget: Option<u64>,
}

#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RootsReply {
    /// The polynomial as parsed (expanded, in the grammar).
    pub polynomial: String,
    /// The variable's name (`null` for a constant).
    pub variable: Option<String>,
    pub roots: Vec<RootInfo>,
}

/// One distinct real root.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RootInfo {
    /// `[lo, hi]` exact rationals: `lo = hi` when the root is that rational, otherwise the open
    /// interval `(lo, hi)` contains this root and no other root of the polynomial.
    pub interval: [String; 2],
    pub multiplicity: u32,
    /// A decimal approximation (display only), correct to the requested digits.
    pub approx: String,
}

/// `qe`: quantifier elimination (a closed formula is decided).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QeRequest {
    pub formula: String,
    /// Work budget in steps; [`QE_DEFAULT_STEPS`] when absent.
    #[serde(default)]
    pub budget: Option<u64>,
    /// `"auto"` (default), `"vs"` (linear equations and virtual substitution only) or `"cad"`
    /// (cylindrical algebraic decomposition on the whole formula).
    #[serde(default)]
    pub method: Option<String>,
    /// CAD's variable order, lowest level first: every variable of the formula once (the free
    /// ones, then the quantified ones outermost block first). Absent: CAD chooses.
    #[serde(default)]
    pub order: Option<Vec<String>>,
    /// Report answers (witness terms) for the outermost existential block.
    #[serde(default)]
    pub answer: bool,
    /// Generic QE: assume non-degeneracy conditions on the free variables (reported in
    /// `assumptions`) instead of splitting cases.
    #[serde(default)]
    pub generic: bool,
    /// Values (exact rationals as text, `"1/2"`) for every free variable: the reply's `at` then
    /// says whether the formula holds there and gives an exact witness point for its outermost
    /// block, with the answers' infinitesimals and infinities resolved to concrete numbers.
    /// A name given twice is refused (as in every JSON object of a request).
    #[serde(default, deserialize_with = "strict_at")]
    pub at: Option<std::collections::BTreeMap<String, String>>,
}

/// `at` as a map whose keys may not repeat (serde's map would keep the last silently).
fn strict_at<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<std::collections::BTreeMap<String, String>>, D::Error> {
    struct AtVisitor;
    impl<'de> serde::de::Visitor<'de> for AtVisitor {
        type Value = Option<std::collections::BTreeMap<String, String>>;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("an object of values such as {\"a\": \"1\", \"b\": \"-2/3\"}")
        }
        fn visit_none<E>(self) -> Result<Self::Value, E> {
            Ok(None)
        }
        fn visit_unit<E>(self) -> Result<Self::Value, E> {
            Ok(None)
        }
        fn visit_some<D: serde::Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
            d.deserialize_map(self)
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
            let mut out = std::collections::BTreeMap::new();
            while let Some(k) = map.next_key::<String>()? {
                let v: String = map.next_value()?;
                if out.insert(k.clone(), v).is_some() {
                    return Err(serde::de::Error::custom(format!("at.{k}: the value of `{k}` is given twice")));
                }
            }
            Ok(Some(out))
        }
    }
    d.deserialize_option(AtVisitor)
}

/// A value for `at` (and the CLI's `--at`): a number of the formula grammar with at most one
/// sign: an integer, a finite decimal or a fraction (`3`, `-0.25`, `-3/4`; not `--1`, `.5`,
/// `1/0`).
///
/// # Errors
/// A message saying what is wrong with the text (for the caller to place).
pub fn parse_at_value(text: &str) -> Result<Rat, String> {
    let t = text.trim();
    let body = t.strip_prefix(['-', '+']).unwrap_or(t);
    let decimal = |s: &str| {
        let (i, f) = s.split_once('.').unwrap_or((s, "0"));
        !i.is_empty() && !f.is_empty() && i.bytes().all(|b| b.is_ascii_digit()) && f.bytes().all(|b| b.is_ascii_digit())
    };
    let well_formed = match body.split_once('/') {
        Some((n, d)) => decimal(n) && decimal(d),
        None => decimal(body),
    };
    if t.is_empty() {
        return Err("the value is empty".to_string());
    }
    if !well_formed {
        return Err(format!("\"{}\" is not a number (one optional sign, then an integer, a decimal such as 0.25 or a fraction such as 3/4)", shorten_text(t)));
    }
    Rat::parse(t).map_err(|e| format!("\"{}\": {e}", shorten_text(t)))
}

fn shorten_text(s: &str) -> String {
    if s.chars().count() > 40 {
        format!("{}...", s.chars().take(37).collect::<String>())
    } else {
        s.to_string()
    }
}

/// The names written in formula text (identifiers that are not keywords), even those whose
/// terms cancel (`x - x`): `at` may give them a value.
fn written_names(src: &str) -> std::collections::BTreeSet<&str> {
    const KEYWORDS: [&str; 7] = ["ex", "all", "not", "and", "or", "true", "false"];
    let b = src.as_bytes();
    let mut out = std::collections::BTreeSet::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() {
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
                i += 1;
            }
        } else if b[i].is_ascii_alphabetic() || b[i] == b'_' {
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            let name = &src[start..i];
            if !KEYWORDS.contains(&name) {
                out.insert(name);
            }
        } else {
            i += 1;
        }
    }
    out
}

#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct QeReply {
    /// The quantifier-free result in the qeplan grammar: `"true"` or `"false"` for closed
    /// formulas.
    pub result: String,
    /// The truth value when the result is closed.
    pub truth: Option<bool>,
    /// Closed formulas in one variable: the outermost quantifier's witness (true `ex`) or
    /// counterexample (false `all`).
    pub witness: Option<Witness>,
    /// With `answer`: per disjunct of the result, its guard and the values of the outermost
    /// existential block's variables (outermost first; a value may mention the free variables
    /// and the variables before it).
    pub answers: Vec<AnswerReply>,
    /// With `generic`: the conditions assumed (atoms `p <> 0` in the free variables).
    pub assumptions: Vec<String>,
    /// Closed formulas: an exact witness point for the outermost block (true `ex`), or a
    /// counterexample (false `all`); `null` when none could be given (`method` says why).
    pub point: Option<Vec<PointValue>>,
    /// Which methods were used, in words.
    pub method: String,
    /// With `at`: the formula at those values of the free variables.
    pub at: Option<AtReply>,
    /// With `at`, when the instance was decided but the formula with parameters could not be
    /// eliminated (`unsupported`, "needs CAD", or `budget_exceeded`): that error, and `result`
    /// is its code instead of a formula.
    pub parametric_error: Option<ApiError>,
    /// When CAD ran: its order, projection factors and cells per level, and the projection
    /// operator; `null` otherwise.
    pub cad: Option<CadReply>,
    /// When the exists-forall decision decided (issue 12): its certificate; `null` otherwise.
    pub exists_forall: Option<ExistsForallReply>,
    /// Budget steps spent.
    pub steps: u64,
}

/// The certificate of an exists-forall decision (`ex c: all t: lo <= t <= hi ==> phi`).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ExistsForallReply {
    /// `"witness"` (the sentence is true) or `"time set"` (false).
    pub kind: String,
    /// The universally quantified variable.
    pub variable: String,
    /// True: exact rational values of the existential variables (outermost first) for which
    /// the `all` part was decided true exactly and re-checked on the sentence as written.
    pub witness: Vec<AnswerValue>,
    /// False: the finite set of instances of the universal variable (each a term in the
    /// existential variables, `lo + fraction*(hi - lo)` of a guarded conjunct) at which no
    /// values of the existential variables satisfy the matrix.
    pub times: Vec<TimeInstanceReply>,
    /// False: that finite relaxation as a sentence (re-checkable by any QE tool or SMT solver).
    pub relaxation: Option<String>,
    /// False: how the relaxation was decided.
    pub relaxation_method: Option<String>,
    /// Rounded candidates certified exactly (each one exact one-variable decision).
    pub candidates: usize,
    /// Refinement rounds run.
    pub rounds: usize,
}

/// One instance of the universal variable in a false exists-forall certificate.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TimeInstanceReply {
    /// Which guarded conjunct of the matrix (1-based, in the prenex matrix's order).
    pub conjunct: usize,
    /// The fraction of the conjunct's guard range, exact: `"1/2"`, or for a tangency at an
    /// irrational time `"sigma1 where sigma1 is the root of P in (lo, hi)"` (then `time` and the
    /// relaxation mention `sigma1`, an existential variable pinned to that root).
    pub fraction: String,
    /// The instance as a term in the existential variables (`"1/2*t"`).
    pub time: String,
}

impl From<&crate::qe::ef::EfReport> for ExistsForallReply {
    fn from(r: &crate::qe::ef::EfReport) -> ExistsForallReply {
        ExistsForallReply {
            kind: if r.relaxation.is_some() { "time set" } else { "witness" }.to_string(),
            variable: r.var.name().to_string(),
            witness: r.witness.iter().map(|(v, q)| AnswerValue { variable: v.name().to_string(), value: q.to_string() }).collect(),
            times: r
                .times
                .iter()
                .map(|i| TimeInstanceReply { conjunct: i.conjunct + 1, fraction: i.fraction_text(), time: i.time.to_string() })
                .collect(),
            relaxation: r.relaxation.as_ref().map(|f| f.to_string()),
            relaxation_method: r.relaxation_method.clone(),
            candidates: r.candidates,
            rounds: r.rounds,
        }
    }
}

/// The formula decided at given values of its free variables.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AtReply {
    /// Whether it holds there.
    pub truth: bool,
    /// An exact witness point for the outermost `ex` block (when true), or a counterexample
    /// for an outermost `all` block (when false); `null` when none could be given.
    pub point: Option<Vec<PointValue>>,
    pub method: String,
}

/// One answer: under `guard`, the variables take these values.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AnswerReply {
    pub guard: String,
    pub values: Vec<AnswerValue>,
}

/// A variable's value in an answer: a term `(a + b*sqrt(c))/d`, possibly shifted by an
/// infinitesimal, or an infinity (printed as the root term's `Display` shows it).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AnswerValue {
    pub variable: String,
    pub value: String,
}

/// One coordinate of a witness point.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PointValue {
    pub variable: String,
    /// A rational `"1/2"` or an algebraic number `root(x^2 - 2, (1, 3/2))`.
    pub exact: String,
    pub approx: String,
}

#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Witness {
    pub variable: String,
    /// `"witness"` or `"counterexample"`.
    pub kind: String,
    /// The exact point: a rational `"1/2"` or an algebraic number `root(x^2 - 2, (1, 3/2))`.
    pub exact: String,
    /// An isolating interval `[lo, hi]` (equal ends for a rational).
    pub interval: [String; 2],
    pub approx: String,
}

/// An error on the wire.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ApiError {
    /// `parse_error`, `invalid_input`, `unsupported`, `budget_exceeded`.
    pub code: String,
    /// One line, lowercase, naming the problem (and its place for text); the hint is not in it
    /// (it is `hint`), so a client shows each once.
    pub message: String,
    pub line: Option<u32>,
    pub column: Option<u32>,
    /// Column just past the offending text (same line), for underlining.
    pub end_column: Option<u32>,
    pub field: Option<String>,
    pub hint: Option<String>,
    /// The stage that ran out of budget.
    pub stage: Option<String>,
    /// For `budget_exceeded`: a size limit was hit (one object over 128 MiB, a degree over
    /// 2^24), which no budget raises ([`crate::BudgetExceeded::is_size_limit`]). Not on the wire:
    /// the message says so in words; the CLI reads it to leave out its "raise the budget" hint.
    #[serde(skip)]
    pub size_limit: bool,
}

impl ApiError {
    /// Convert an [`Error`]; `src` is the text a parse error refers to (for `end_column`).
    pub fn from_error(e: &Error, src: Option<&str>) -> ApiError {
        let mut a = ApiError {
            code: e.code().to_string(),
            message: e.message(),
            line: None,
            column: None,
            end_column: None,
            field: None,
            hint: e.hint().map(str::to_string),
            stage: None,
            size_limit: false,
        };
        a.field = e.field().map(str::to_string);
        match e.innermost() {
            Error::Parse { span, .. } => {
                a.line = Some(span.line);
                a.column = Some(span.column);
                let width = src
                    .and_then(|s| s.get(span.start..span.end.max(span.start)))
                    .map(|t| t.chars().take_while(|&c| c != '\n').count() as u32)
                    .unwrap_or(0);
                a.end_column = Some(span.column + width.max(1));
            }
            Error::Budget(b) => {
                a.stage = Some(b.stage.to_string());
                a.size_limit = b.is_size_limit();
            }
            _ => {}
        }
        a
    }
    /// An `invalid_input` error about a request field.
    pub fn invalid(field: &str, message: impl Into<String>) -> ApiError {
        ApiError::from_error(&Error::invalid(field, message), None)
    }
}

impl std::fmt::Display for ApiError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

fn budget_of(b: Option<u64>) -> Budget {
    Budget::new(b.unwrap_or(Budget::DEFAULT_STEPS))
}

/// The default work budget of [`qe`]: 5M steps, a few seconds at most (the engine runs about
/// 0.6-1.8M steps a second natively). Everything in the golden files needs under 40k; the
/// paper's formula (10) for the worked example about 0.9M. A formula whose virtual
/// substitution blows up then says `budget_exceeded` within seconds instead of working for a
/// minute; pass `budget` to allow more.
pub const QE_DEFAULT_STEPS: u64 = 5_000_000;

/// All real roots of a univariate polynomial, exactly isolated.
///
/// # Errors
/// `parse_error` with line/column; `invalid_input` for a zero polynomial, more than one
/// variable, or `digits` out of range; `budget_exceeded` naming the stage.
pub fn roots(req: &RootsRequest) -> Result<RootsReply, ApiError> {
    let digits = req.digits.unwrap_or(DEFAULT_DIGITS);
    if digits > MAX_DIGITS {
        return Err(ApiError::invalid("digits", format!("{digits} is more than the limit of {MAX_DIGITS}")));
    }
    let budget = budget_of(req.budget);
    let src = req.poly.as_str();
    let p = parse_poly(src, &budget).map_err(|e| ApiError::from_error(&e, Some(src)))?;
    let vars = p.vars();
    if vars.len() > 1 {
        let names: Vec<&str> = vars.iter().map(|v| v.name()).collect();
        return Err(ApiError::from_error(
            &Error::invalid(
                "poly",
                format!("the polynomial has {} variables ({}); roots needs a univariate polynomial", names.len(), names.join(", ")),
            ),
            None,
        ));
    }
    if p.is_zero() {
        return Err(ApiError::from_error(
            &Error::invalid("poly", "the zero polynomial vanishes everywhere: every real number is a root")
                .with_hint("give a non-zero polynomial"),
            None,
        ));
    }
    let v = vars.first().copied();
    let u = match v {
        Some(v) => p.to_upoly(v).expect("invariant: one variable"),
        None => crate::poly::UPoly::constant(p.constant_term()),
    };
    let err = |e: crate::BudgetExceeded| ApiError::from_error(&Error::Budget(e), None);
    // Each root is refined against its own square-free factor.
    let (factors, isolated) = roots::isolate_with_factors(&u, &budget).map_err(err)?;
    let width = Rat::new(crate::arith::Int::one(), crate::arith::Int::from(10u32).pow(digits + 2));
    let mut out = Vec::with_capacity(isolated.len());
    for (r, k) in &isolated {
        let sqfree = &factors[*k];
        let approx = if r.lo == r.hi {
            r.lo.to_decimal(digits as usize)
        } else {
            let fine = roots::refine(sqfree, r, &width, &budget).map_err(err)?;
            if fine.lo == fine.hi {
                fine.lo.to_decimal(digits as usize)
            } else {
                // Rounding is monotone: when both ends of the isolating interval round alike,
                // so does the root between them. Otherwise the algebraic number refines on.
                budget
                    .charge_words("root isolation", 4 * crate::budget::cost::mul(fine.lo.bit_len() as u64 + fine.hi.bit_len() as u64, 4 * u64::from(digits)))
                    .map_err(err)?;
                let (a, b) = (fine.lo.to_decimal(digits as usize), fine.hi.to_decimal(digits as usize));
                if a == b {
                    a
                } else {
                    Real::from_root_budgeted(sqfree, fine.lo.clone(), fine.hi.clone(), &budget).map_err(err)?.to_decimal_budgeted(digits as usize, &budget).map_err(err)?
                }
            }
        };
        out.push(RootInfo { interval: [r.lo.to_string(), r.hi.to_string()], multiplicity: r.multiplicity, approx });
    }
    Ok(RootsReply {
        polynomial: p.to_string(),
        variable: v.map(|v| v.name().to_string()),
        roots: out,
    })
}

/// The formula with its free variables replaced by the request's `at` values; every free
/// variable needs one, and only free variables may have one (or names written in the formula
/// whose terms cancel, such as `x` in `x - x + y > 0`).
fn at_values(
    f: &crate::logic::Formula,
    src: &str,
    values: &std::collections::BTreeMap<String, String>,
    budget: &crate::budget::Budget,
) -> Result<crate::logic::Formula, ApiError> {
    use crate::poly::Var;
    let free = f.free_vars();
    let bound = f.bound_vars();
    let written = written_names(src);
    let names: Vec<&str> = free.iter().map(|v| v.name()).collect();
    let mut map = std::collections::HashMap::new();
    for (name, text) in values {
        let field = format!("at.{name}");
        let cancelled = written.contains(name.as_str()) && !bound.iter().any(|b| b.name() == name.as_str());
        if !free.iter().any(|v| v.name() == name.as_str()) && !cancelled {
            let known = if names.is_empty() { "the formula has none".to_string() } else { names.join(", ") };
            let why = if bound.iter().any(|b| b.name() == name.as_str()) { "is bound by a quantifier, not free" } else { "does not occur in the formula" };
            return Err(ApiError::from_error(
                &Error::invalid(&field, format!("`{name}` {why} (free variables: {known})"))
                    .with_hint(format!("leave `{name}` out of the values")),
                None,
            ));
        }
        let r = parse_at_value(text).map_err(|m| ApiError::from_error(&Error::invalid(&field, m), None))?;
        if let Some(&v) = free.iter().find(|v| v.name() == name.as_str()) {
            map.insert(v, r);
        }
    }
    let missing: Vec<&str> = free.iter().filter(|v| !map.contains_key(*v)).map(|v: &Var| v.name()).collect();
    if !missing.is_empty() {
        return Err(ApiError::from_error(
            &Error::invalid("at", format!("no value for the free variable{} {}", if missing.len() == 1 { "" } else { "s" }, missing.join(", ")))
                .with_hint("give every free variable a value, or leave `at` out"),
            None,
        ));
    }
    f.subst_free_budgeted(&map, budget).map_err(|e| ApiError::from_error(&Error::Budget(e), None))
}

/// Eliminate the quantifiers of a formula (decide it, if closed).
///
/// Closed formulas in one variable use the exact one-variable decision and report its
/// `witness` as before (inside [`crate::qe::eliminate`]); everything goes through [`crate::qe::eliminate`].
///
/// # Errors
/// `parse_error` with line/column; `invalid_input` for an unknown `method` (field `method`) or a
/// bad `order` (field `order[i]` or `order`);
/// `unsupported` for formulas that need CAD (the variable and atom named); `budget_exceeded`
/// naming the stage.
pub fn qe(req: &QeRequest) -> Result<QeReply, ApiError> {
    use crate::qe::{eliminate, Method, QeOptions};
    let method = match req.method.as_deref().map(str::trim) {
        None | Some("auto") => Method::Auto,
        Some("vs") => Method::Vs,
        Some("cad") => Method::Cad,
        Some("ef") | Some("exists-forall") => Method::ExistsForall,
        Some(other) => {
            return Err(ApiError::from_error(
                &Error::invalid("method", format!("\"{other}\" is not a quantifier-elimination method"))
                    .with_hint("use auto, vs or cad (or ef: the exists-forall decision alone)"),
                None,
            ))
        }
    };
    let budget = Budget::new(req.budget.unwrap_or(QE_DEFAULT_STEPS));
    let src = req.formula.as_str();
    let f = parse_formula(src, &budget).map_err(|e| ApiError::from_error(&e, Some(src)))?;
    let order = match &req.order {
        None => None,
        Some(names) => Some(cad::order_vars(&f, src, names)?),
    };
    let opts = QeOptions { method, answers: req.answer, generic: req.generic, order: order.clone() };
    let points = |pt: &Vec<(crate::poly::Var, crate::algebraic::Real)>| -> Vec<PointValue> {
        pt.iter()
            .map(|(v, r)| PointValue {
                variable: v.name().to_string(),
                exact: r.to_string(),
                approx: r.to_decimal(DEFAULT_DIGITS as usize),
            })
            .collect()
    };
    // `at`: the values are substituted first and the instance decided on its own, so it is
    // answered whatever the parametric elimination can do (a parametric "needs CAD" or budget
    // overrun is then reported in `parametric_error`, not as the reply's error).
    let instance = match &req.at {
        None => None,
        Some(values) => {
            let closed = at_values(&f, src, values, &budget)?;
            // The instance keeps the order of the variables left (the free ones got values).
            let free = f.free_vars();
            let order = order.as_ref().map(|o| o.iter().copied().filter(|v| !free.contains(v)).collect());
            let exact = QeOptions { method, answers: false, generic: false, order };
            Some((closed.clone(), eliminate(&closed, &exact, &budget)))
        }
    };
    let mut at = None;
    let mut instance_error = None;
    if let Some((_, decided)) = &instance {
        match decided {
            Ok(o) => {
                let truth = match o.result {
                    crate::logic::Formula::True => true,
                    crate::logic::Formula::False => false,
                    ref other => {
                        return Err(ApiError::from_error(
                            &Error::unsupported(format!("the formula at the given values did not reduce to true or false (got `{other}`)"), None),
                            None,
                        ))
                    }
                };
                at = Some(AtReply { truth, point: o.point.as_ref().map(points), method: o.method.clone() });
            }
            Err(e @ Error::Unsupported { .. }) => instance_error = Some(e.clone()),
            Err(e) => return Err(ApiError::from_error(&e.clone().in_field("at"), None)),
        }
    }
    let out = match eliminate(&f, &opts, &budget) {
        Ok(out) => out,
        Err(e) if at.is_some() && matches!(e, Error::Unsupported { .. } | Error::Budget(_)) => {
            let pe = ApiError::from_error(&e, Some(src));
            return Ok(QeReply {
                result: pe.code.clone(),
                truth: None,
                witness: None,
                answers: Vec::new(),
                assumptions: Vec::new(),
                point: None,
                method: "the formula with parameters was not eliminated (see parametric_error); the instance at the given values was decided".to_string(),
                at,
                parametric_error: Some(pe),
                cad: None,
                exists_forall: None,
                steps: budget.spent(),
            });
        }
        Err(e) => return Err(ApiError::from_error(&e, Some(src))),
    };
    // The instance needs CAD but the parametric result exists: evaluate it at the values.
    if let (Some(e), Some(values)) = (&instance_error, &req.at) {
        let mut vals = std::collections::HashMap::new();
        for (k, v) in values {
            if let (Some(var), Ok(r)) = (f.free_vars().into_iter().find(|x| x.name() == k.as_str()), parse_at_value(v)) {
                vals.insert(var, r);
            }
        }
        match out.result.eval(&|v| vals.get(&v).cloned()) {
            Some(truth) => {
                let method = format!("the parametric result evaluated at the values (no point: the instance alone {})", e.message());
                at = Some(AtReply { truth, point: None, method });
            }
            None => return Err(ApiError::from_error(&e.clone().in_field("at"), None)),
        }
    }
    let truth = match out.result {
        crate::logic::Formula::True => Some(true),
        crate::logic::Formula::False => Some(false),
        _ => None,
    };
    // The one-variable decision's point is its witness (true `ex`) or counterexample (false
    // `all`) for the outermost quantifier: the driver says whether it decided.
    let witness = match (out.one_variable_witness(), truth) {
        (Some((v, p)), Some(t)) => {
            let (lo, hi) = p.enclosure();
            Some(Witness {
                variable: v.name().to_string(),
                kind: if t { "witness" } else { "counterexample" }.to_string(),
                exact: p.to_string(),
                interval: [lo.to_string(), hi.to_string()],
                approx: p.to_decimal(DEFAULT_DIGITS as usize),
            })
        }
        _ => None,
    };
    let answers = out
        .answers
        .iter()
        .map(|a| AnswerReply {
            guard: a.guard.to_string(),
            values: a
                .values
                .iter()
                .map(|(v, t)| AnswerValue { variable: v.name().to_string(), value: t.to_string() })
                .collect(),
        })
        .collect();
    let point = out.point.as_ref().map(points);
    Ok(QeReply {
        result: out.result.to_string(),
        truth,
        witness,
        answers,
        assumptions: out.assumptions.iter().map(|a| a.to_string()).collect(),
        point,
        method: out.method,
        at,
        parametric_error: None,
        cad: out.cad.as_ref().map(CadReply::from),
        exists_forall: out.exists_forall.as_ref().map(ExistsForallReply::from),
        steps: budget.spent(),
    })
}

// ---------------------------------------------------------------------------------------------
// Motion planning.

/// `plan`: a problem file (JSON text) in, the plan (JSON) out.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanRequest {
    /// The problem file: a JSON object (or its text).
    #[serde(deserialize_with = "crate::motion::json::strict_value")]
    pub problem: serde_json::Value,
    #[serde(default)]
    pub budget: Option<u64>,
}

/// `verify`: a problem plus a trajectory in the shape of plan's output.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VerifyRequest {
    /// The problem file with a `"trajectory"` field.
    #[serde(deserialize_with = "crate::motion::json::strict_value")]
    pub problem: serde_json::Value,
    #[serde(default)]
    pub budget: Option<u64>,
}

fn problem_value(v: &serde_json::Value) -> Result<serde_json::Value, ApiError> {
    match v {
        serde_json::Value::String(s) => {
            crate::motion::json::parse_strict(s, "the problem").map_err(|e| ApiError::from_error(&e, None))
        }
        other => Ok(other.clone()),
    }
}

/// Region texts by field path, so parse errors inside them can be underlined.
fn region_src<'a>(v: &'a serde_json::Value, e: &Error) -> Option<&'a str> {
    let field = e.field()?;
    if field == "workspace" {
        return v.get("workspace")?.as_str();
    }
    let rest = field.strip_prefix("obstacles[")?;
    let (i, tail) = rest.split_once(']')?;
    if tail != ".region" {
        return None;
    }
    v.get("obstacles")?.get(i.parse::<usize>().ok()?)?.get("region")?.as_str()
}

fn load_problem(v: &serde_json::Value, budget: &Budget) -> Result<crate::motion::Problem, ApiError> {
    let mut body = v.clone();
    if let Some(m) = body.as_object_mut() {
        m.remove("trajectory");
        m.remove("infeasibility_certificate");
    }
    crate::motion::Problem::from_json(&body, budget).map_err(|e| ApiError::from_error(&e, region_src(v, &e)))
}

/// Plan a motion: the verdict, per-segment exact trajectories, minimal durations, parameter
/// sets, the certificate, and the infeasibility explanation.
///
/// # Errors
/// `invalid_input` / `parse_error` naming the field (and line/column inside a region);
/// `budget_exceeded` naming the stage.
pub fn plan(req: &PlanRequest) -> Result<PlanReply, ApiError> {
    let budget = budget_of(req.budget);
    let v = problem_value(&req.problem)?;
    let p = load_problem(&v, &budget)?;
    let err = |e: Error| ApiError::from_error(&e, None);
    let out = crate::motion::plan::plan(&p, &budget).map_err(err)?;
    PlanReply::new(&p, out, budget.spent()).map_err(err)
}

/// Verify a trajectory against a problem, exactly, for all times.
///
/// # Errors
/// As [`plan`]; also `invalid_input` for a missing or malformed `trajectory`.
pub fn verify(req: &VerifyRequest) -> Result<VerifyReply, ApiError> {
    let budget = budget_of(req.budget);
    let v = problem_value(&req.problem)?;
    let p = load_problem(&v, &budget)?;
    if let Some(c) = v.get("infeasibility_certificate") {
        // A time set S of plan's curved refinement, re-checked by its own relaxation, or the
        // whole-segment sentence, rebuilt from the problem and decided again.
        let e = |e: Error| ApiError::from_error(&e, None);
        if v.get("trajectory").is_some() {
            return Err(e(Error::invalid("infeasibility_certificate", "is given with a trajectory").with_hint("verify checks one of them: remove the trajectory or the certificate")));
        }
        let field = "infeasibility_certificate";
        let cert = crate::motion::certificate::parse(c, field, &p).map_err(e)?;
        let report = crate::motion::certificate::check(&p, &cert, field, &budget).map_err(e)?;
        return Ok(VerifyReply { report, steps: budget.spent() });
    }
    let traj_v = v.get("trajectory").ok_or_else(|| {
        ApiError::from_error(&Error::invalid("trajectory", "is missing").with_hint("add the trajectory to check, in the shape of plan's output: {\"segments\": [...]}, or an infeasibility_certificate from plan's segments[i].curved: {\"segment\": i, \"times\": [...], \"times_are\": ...}, or {\"segment\": i, \"kind\": \"whole_segment\", \"sentence\": ..., \"method\": ...}"), None)
    })?;
    let traj = crate::motion::Trajectory::from_json(traj_v, "trajectory", p.dimension).map_err(|e| ApiError::from_error(&e, None))?;
    let report = crate::motion::verify::verify(&p, &traj, &budget).map_err(|e| ApiError::from_error(&e, None))?;
    Ok(VerifyReply { report, steps: budget.spent() })
}

/// `formula`: one of the paper's formulas for a problem, printed in a chosen syntax.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FormulaRequest {
    #[serde(deserialize_with = "crate::motion::json::strict_value")]
    pub problem: serde_json::Value,
    /// `8`, `9`, `10`, `11`, `12` or `segment`.
    pub form: String,
    /// `qeplan` (default), `qepcad` or `smtlib`.
    #[serde(default)]
    pub syntax: Option<String>,
    /// The segment for forms 11 and `segment` (default 0).
    #[serde(default)]
    pub segment: Option<usize>,
    /// The velocity pattern for forms 11 and `segment` (default: the displacement's signs).
    #[serde(default)]
    pub pattern: Option<String>,
    #[serde(default)]
    pub budget: Option<u64>,
}

#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct FormulaReply {
    pub form: String,
    pub syntax: String,
    pub description: String,
    pub text: String,
}

/// Print one of the paper's formulas (8)-(12) or the Problem 3 segment operator for a problem.
///
/// # Errors
/// `invalid_input` for an unknown form or syntax, a segment out of range, or a bad problem.
pub fn formula(req: &FormulaRequest) -> Result<FormulaReply, ApiError> {
    use crate::motion::formulas::{build_form, Form};
    let budget = budget_of(req.budget);
    let form = Form::parse(req.form.trim()).ok_or_else(|| {
        ApiError::from_error(&Error::invalid("form", format!("\"{}\" is not a formula of the paper", req.form)).with_hint(format!("use one of {}", Form::NAMES)), None)
    })?;
    let syntax = req.syntax.clone().unwrap_or_else(|| "qeplan".into());
    if !matches!(syntax.as_str(), "qeplan" | "qepcad" | "smtlib") {
        return Err(ApiError::from_error(&Error::invalid("syntax", format!("\"{syntax}\" is not a known syntax")).with_hint("use qeplan, qepcad or smtlib"), None));
    }
    let v = problem_value(&req.problem)?;
    let p = load_problem(&v, &budget)?;
    let pre = build_form(&p, form, req.segment.unwrap_or(0), req.pattern.as_deref()).map_err(|e| ApiError::from_error(&e, None))?;
    let text = match syntax.as_str() {
        "qepcad" => pre.qepcad_input(),
        "smtlib" => pre.smtlib(),
        _ => format!("{}\n", pre.formula()),
    };
    Ok(FormulaReply { form: req.form.clone(), syntax, description: pre.description.clone(), text })
}
