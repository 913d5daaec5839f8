//! The polynomial parser: exact tables of parses and of errors (with their line and column),
//! the limits, the round trip through `Display`, a semantic check against an independent
//! evaluator of random expressions, and a mutation fuzz for panics and bad spans.

mod common;

use common::{cases, Gen};
use qeplan::arith::Rat;
use qeplan::error::Span;
use qeplan::poly::parse::{parse_poly, MAX_DEPTH, MAX_INPUT_BYTES};
use qeplan::poly::{MPoly, Monomial, Var};
use qeplan::{Budget, Error};

fn poly(s: &str) -> MPoly {
    poly_in(s, &Budget::default())
}

fn poly_in(s: &str, b: &Budget) -> MPoly {
    parse_poly(s, b).unwrap_or_else(|e| panic!("{s:?} should parse: {e}"))
}

fn parse_error(s: &str) -> (String, Span, Option<String>) {
    parse_error_in(s, &Budget::default())
}

fn parse_error_in(s: &str, b: &Budget) -> (String, Span, Option<String>) {
    match parse_poly(s, b) {
        Err(Error::Parse { message, span, hint }) => (message, span, hint),
        other => panic!("{:?} should be a parse error, got {other:?}", short(s)),
    }
}

fn short(s: &str) -> String {
    s.chars().take(60).collect()
}

fn x() -> MPoly {
    MPoly::var(Var::new("x"))
}

// ---------------------------------------------------------------------------------------------
// Tables

#[test]
fn constants_are_exact() {
    let table: &[(&str, Rat)] = &[
        ("3", Rat::from_i64(3)),
        ("-2", Rat::from_i64(-2)),
        ("0.75", Rat::frac(3, 4)),
        ("-0.75", Rat::frac(-3, 4)),
        ("51/16", Rat::frac(51, 16)),
        ("1.50", Rat::frac(3, 2)),
        ("007", Rat::from_i64(7)),
        ("0.000", Rat::zero()),
        ("0.1", Rat::frac(1, 10)),
        ("2^10", Rat::from_i64(1024)),
        ("-2^2", Rat::from_i64(-4)),
        ("(-2)^2", Rat::from_i64(4)),
        ("(1/2)^3", Rat::frac(1, 8)),
        ("0^0", Rat::one()),
        ("x^0", Rat::one()),
        ("(x - x)^0", Rat::one()),
        ("x - x", Rat::zero()),
        ("0*x", Rat::zero()),
        ("1/2/3", Rat::frac(1, 6)),
        ("2/3*3/2", Rat::one()),
        ("--3", Rat::from_i64(3)),
        ("+-+3", Rat::from_i64(-3)),
        ("0.5/0.25", Rat::from_i64(2)),
    ];
    for (s, want) in table {
        assert_eq!(poly(s).as_constant().as_ref(), Some(want), "{s}");
    }
}

#[test]
fn polynomials_print_canonically() {
    // Each input and the canonical Display of what it parses to.
    let table = [
        ("x", "x"),
        ("x + 1", "x + 1"),
        ("1 + x", "x + 1"),
        ("-x^2", "-x^2"),
        ("(-x)^2", "x^2"),
        ("-x^3", "-x^3"),
        ("x - -1", "x + 1"),
        ("2*-x", "-2*x"),
        ("+x", "x"),
        ("x/2", "1/2*x"),
        ("x/(1+1)", "1/2*x"),
        ("3/4*x", "3/4*x"),
        ("x/2/2", "1/4*x"),
        ("x/2*3", "3/2*x"),
        ("x / -2", "-1/2*x"),
        ("x/2^2", "1/4*x"),
        ("(x+1)^2", "x^2 + 2*x + 1"),
        ("(x-1)*(x+1)", "x^2 - 1"),
        ("x^(1+1)", "x^2"),
        ("x^(2^3)", "x^8"),
        ("x^(6/3)", "x^2"),
        ("x*y*x", "x^2*y"),
        ("y*x", "x*y"),
        ("((((x))))", "x"),
        ("0.75*x^2 - y + 1", "3/4*x^2 - y + 1"),
        ("x^2 - 2*x*y/3 + 0.5", "x^2 - 2/3*x*y + 1/2"),
        (" \n x \t +\r\n 1 ", "x + 1"),
        ("_a1 + B", "B + _a1"),
        ("x1*x2 - x2*x1", "0"),
        ("(x + y)^3", "x^3 + 3*x^2*y + 3*x*y^2 + y^3"),
        ("-(x - y)", "-x + y"),
    ];
    for (s, want) in table {
        assert_eq!(poly(s).to_string(), want, "{s}");
    }
}

#[test]
fn decimal_and_fraction_literals_agree_exactly() {
    assert_eq!(poly("0.75*x"), poly("3/4*x"));
    assert_eq!(poly("0.75*x"), x().scale(&Rat::frac(3, 4)));
    assert_eq!(poly("3.1875"), poly("51/16"));
    assert_eq!(poly("x^10000"), MPoly::term(Rat::one(), Monomial::var(Var::new("x"), 10000)));
}

/// `(input, message, line, column, hint)`; `hint` `None` means no hint is checked.
type BadCase<'a> = (&'a str, &'a str, u32, u32, Option<&'a str>);

#[test]
fn bad_polynomials_report_position() {
    let table: &[BadCase] = &[
        ("", "empty polynomial", 1, 1, None),
        ("   ", "empty polynomial", 1, 4, None),
        ("x +* 1", "unexpected `*`; expected a polynomial", 1, 4, None),
        ("x ** 2", "unknown operator `**`", 1, 3, Some("use ^ for powers: x^2")),
        ("x^-1", "exponent must be a natural number, found `-`", 1, 3, Some("negative powers are not polynomials")),
        ("x^1.5", "exponent must be a natural number, found `1.5`", 1, 3, Some("fractional powers are not polynomials")),
        ("x^y", "exponent must be a natural number, found `y`", 1, 3, None),
        ("x^(y)", "exponent must be a natural number, found the non-constant `(y)`", 1, 3, None),
        ("x^(1/2)", "exponent must be a natural number, found 1/2", 1, 3, None),
        ("x^(0-1)", "exponent must be a natural number, found -1", 1, 3, None),
        ("x^", "unexpected end of input; expected an exponent (a natural number)", 1, 3, None),
        ("x^2^3", "chained `^` is ambiguous", 1, 4, Some("write (x^2)^3 or x^(2^3)")),
        ("x/0", "division by zero", 1, 3, None),
        ("x/y", "division by a non-constant `y`", 1, 3, None),
        ("x/(y-y)", "division by zero", 1, 3, Some("divide by a non-zero constant, or remove the division")),
        ("x/(y+1)", "division by a non-constant `(y+1)`", 1, 3, None),
        ("x^10001", "exponent 10001 is more than the limit of 10000", 1, 3, None),
        ("x^99999999999999999999", "exponent 99999999999999999999 is more than the limit of 10000", 1, 3, None),
        ("x^5000*x^5001", "degree 10001 is more than the limit of 10000", 1, 1, None),
        ("(x*y)^5001", "degree 10002 is more than the limit of 10000", 1, 1, None),
        ("(x+1", "unexpected end of input; expected `)` or an operator", 1, 5,
            Some("unbalanced parentheses: `(` at line 1, column 1 is never closed")),
        ("x+1)", "unexpected `)`; expected an operator or the end of the polynomial", 1, 4,
            Some("unbalanced parentheses: this `)` has no matching `(`")),
        ("x > 0", "unexpected `>`; expected an operator or the end of the polynomial", 1, 3,
            Some("a polynomial was expected here, not a formula")),
        ("x + and", "unexpected `and`; expected a polynomial", 1, 5,
            Some("`and` is a reserved word and cannot name a variable")),
        ("()", "unexpected `)`; expected a polynomial", 1, 2, Some("empty parentheses")),
        ("2x", "unexpected `x`; expected an operator or the end of the polynomial", 1, 2, None),
        ("x # 1", "unexpected character `#`", 1, 3, None),
        ("x ≤ 1", "unexpected character `≤` (U+2264)", 1, 3, Some("use <=")),
        ("x − 1", "unexpected character `−` (U+2212)", 1, 3, Some("use the ASCII minus sign -")),
        ("x²", "unexpected character `²` (U+00B2)", 1, 2, Some("use ^2")),
        ("é", "unexpected character `é` (U+00E9)", 1, 1, Some("names use only ASCII letters, digits and _")),
        ("1.", "malformed number `1.`", 1, 1, Some("digits must follow the decimal point: write 1 or 1.0")),
        (".5", "malformed number `.5`", 1, 1, Some("write 0.5")),
        ("x . y", "unexpected character `.`", 1, 3, None),
        ("x & y", "unknown operator `&`", 1, 3, Some("use and")),
        ("[x]", "unexpected `[`", 1, 1, Some("use ( and ) for grouping")),
        ("x\n+ 1\n+ * 2", "unexpected `*`; expected a polynomial", 3, 3, None),
        ("x +\u{0} 1", "unexpected control character U+0000", 1, 4, None),
        ("\u{feff}x +* 1", "unexpected `*`; expected a polynomial", 1, 5, None),
        // Columns count Unicode scalar values: U+3000 (ideographic space) is 3 bytes, 1 column.
        ("x\u{3000}+* 1", "unexpected `*`; expected a polynomial", 1, 4, None),
    ];
    for &(src, message, line, column, hint) in table {
        let (m, span, h) = parse_error(src);
        assert_eq!((m.as_str(), span.line, span.column), (message, line, column), "{src:?}");
        if let Some(hint) = hint {
            assert_eq!(h.as_deref(), Some(hint), "hint for {src:?}");
        }
        check_span(src, &span);
    }
}

#[test]
fn spans_cover_the_offending_text() {
    let (_, span, _) = parse_error("x ** 2");
    assert_eq!((span.start, span.end), (2, 4));
    let (_, span, _) = parse_error("x/(y-y)");
    assert_eq!((span.start, span.end), (2, 7));
    let (_, span, _) = parse_error("1 + x^10001");
    assert_eq!((span.start, span.end), (6, 11));
    let (_, span, _) = parse_error("(x+1");
    assert_eq!((span.start, span.end), (4, 4));
}

// ---------------------------------------------------------------------------------------------
// Limits: each is a quick, clear error.

/// Steps a limit case may spend: 2 s at the nominal rate (`budget::STEPS_PER_SECOND`), far
/// above what they need; steps, not wall time, so the bound holds on a loaded machine.
const QUICK_STEPS: u64 = 20_000_000;

/// Run `f` under the default budget and check that it spent at most [`QUICK_STEPS`], or ran
/// the budget out (then the case itself checks the error names the stage).
fn quick<T>(what: &str, f: impl FnOnce(&Budget) -> T) -> T {
    let b = Budget::default();
    let r = f(&b);
    assert!(b.spent() <= QUICK_STEPS || b.remaining() == 0, "{what} spent {} steps", b.spent());
    r
}

#[test]
fn huge_literal_is_refused_with_its_span() {
    let src = format!("x + {}", "7".repeat(20_000));
    let (m, span, _) = quick("20000 digits", |b| parse_error_in(&src, b));
    assert_eq!(m, "number has 20000 digits, more than the limit of 10000");
    assert_eq!((span.line, span.column, span.start, span.end), (1, 5, 4, 20_004));
    // The limit itself is accepted.
    let ok = "9".repeat(Rat::MAX_DIGITS);
    assert!(parse_poly(&ok, &Budget::default()).is_ok());
}

#[test]
fn coefficients_stay_printable() {
    // Regression (found by cargo fuzz): a power built a coefficient of 10329 digits, whose
    // printed form the lexer then refused. Cause: the size limit was in bits and larger than the
    // literal limit. Fix: numerators and denominators are limited to Rat::MAX_DIGITS digits.
    let p = poly("9*10^9999");
    assert_eq!(p.to_string().len(), Rat::MAX_DIGITS);
    assert_eq!(poly(&p.to_string()), p);
    let q = poly("x/(9*10^9999)");
    assert_eq!(poly(&q.to_string()), q);
    let (m, _, _) = parse_error("10^5000 * 10^5000");
    assert_eq!(m, "coefficient too large: more than 10000 digits");
    let (m, _, _) = parse_error("(10^5000)^2");
    assert_eq!(m, "coefficient too large: more than 10000 digits");
    let (m, _, _) = quick("(10^5000)^3", |b| parse_error_in("(10^5000)^3", b));
    assert_eq!(m, "coefficients too large: the power may need numbers of 15000 digits, more than the limit of 10000");
    let (m, _, _) = quick("((10^5000)^3)^10000", |b| parse_error_in("((9^9999)^9999)^9999", b));
    assert!(m.starts_with("coefficients too large"), "{m}");
    let (m, _, _) = parse_error(&format!("{0} + {0} + x", "9".repeat(10_000)));
    assert_eq!(m, "coefficient too large: more than 10000 digits");
}

#[test]
fn degree_limit_is_exact() {
    assert_eq!(poly("x^10000").total_degree(), 10000);
    assert_eq!(poly("x^5000*y^5000").total_degree(), 10000);
    let (m, span, _) = parse_error("x^10001");
    assert_eq!((m.as_str(), span.column), ("exponent 10001 is more than the limit of 10000", 3));
    let (m, _, _) = parse_error("x^5000*y^5001");
    assert_eq!(m, "degree 10001 is more than the limit of 10000");
    let (m, _, _) = parse_error("(x^2)^5001");
    assert_eq!(m, "degree 10002 is more than the limit of 10000");
}

#[test]
fn expansion_that_cannot_fit_fails_fast() {
    let (m, span, _) = quick("(x+y+z)^10000", |b| parse_error_in("(x+y+z)^10000", b));
    assert_eq!(m, "the power may have up to 50015001 terms, more than the limit of 200000");
    assert_eq!((span.column, span.end), (1, 13));
    // Within the term limit but past the budget: refused before the work is done.
    let r = quick("(x+y+z)^300", |b| parse_poly("(x+y+z)^300", b));
    assert!(matches!(r, Err(Error::Budget(ref b)) if b.stage == "polynomial power"), "{r:?}");
    // Coefficients that would pass the size limit.
    let src = "(2^10000*x + 1)^14";
    let (m, _, _) = quick("big coefficients", |b| parse_error_in(src, b));
    assert!(m.starts_with("coefficients too large: the power may need"), "{m}");
    // A small budget is honoured by products too.
    let r = parse_poly("(x+y+z)^6*(x+y+z)^6", &Budget::new(1000));
    assert!(matches!(r, Err(Error::Budget(_))), "{r:?}");
}

#[test]
fn long_sums_stay_linear() {
    let src = vec!["x"; 100_000].join(" + ");
    let p = quick("100000-term sum", |b| poly_in(&src, b));
    assert_eq!(p, x().scale(&Rat::from_i64(100_000)));
    let src = (0..20_000).map(|k| format!("x{k}")).collect::<Vec<_>>().join(" - ");
    assert_eq!(quick("20000 variables", |b| poly_in(&src, b)).len(), 20_000);
}

#[test]
fn sums_of_growing_fractions_are_bounded() {
    // 1/2 + 1/3 + ... has ever larger denominators; the budget or the size limit stops it.
    let src = (2..60_000).map(|k| format!("1/{k}")).collect::<Vec<_>>().join(" + ");
    let r = quick("harmonic sum", |b| parse_poly(&src, b));
    assert!(r.is_err());
}

#[test]
fn nesting_deeper_than_the_limit_is_refused_early() {
    let deep = format!("{}x{}", "(".repeat(10_000), ")".repeat(10_000));
    let (m, span, _) = quick("10000 parentheses", |b| parse_error_in(&deep, b));
    assert!(m.starts_with("nested too deeply: more than 200 levels"), "{m}");
    assert_eq!(span.column as usize, MAX_DEPTH + 1);
    let ok = format!("{}x{}", "(".repeat(MAX_DEPTH), ")".repeat(MAX_DEPTH));
    assert_eq!(poly(&ok), x());
    // Exponent groups count too.
    let deep_exp = format!("x^{}1{}", "(".repeat(MAX_DEPTH + 1), ")".repeat(MAX_DEPTH + 1));
    assert!(parse_error(&deep_exp).0.starts_with("nested too deeply"));
    // Signs are read in a loop: no depth, no recursion.
    let signs = format!("{}x", "-".repeat(100_001));
    assert_eq!(quick("100001 signs", |b| poly_in(&signs, b)), -x());
}

#[test]
fn input_length_is_limited() {
    let src = "x".repeat(MAX_INPUT_BYTES + 1);
    let (m, span, _) = quick("long input", |b| parse_error_in(&src, b));
    assert_eq!(m, format!("input is {} bytes long, more than the limit of {MAX_INPUT_BYTES} bytes", MAX_INPUT_BYTES + 1));
    assert_eq!(span.start, MAX_INPUT_BYTES);
}

#[test]
fn long_names_are_refused() {
    let name = "v".repeat(Var::MAX_NAME_LEN + 1);
    let (m, span, _) = parse_error(&format!("1 + {name}"));
    assert_eq!(m, "name `vvvvvvvvvvvvvvvvvvvvvvvv…` is longer than 64 characters");
    assert_eq!(span.column, 5);
    assert!(parse_poly(&"v".repeat(Var::MAX_NAME_LEN), &Budget::default()).is_ok());
}

// ---------------------------------------------------------------------------------------------
// Properties

/// A random polynomial with degenerate-biased coefficients and exponents.
fn random_poly(g: &mut Gen) -> MPoly {
    let names = ["x", "y", "z", "t", "a_1", "B"];
    let n = g.below(6) as usize;
    MPoly::from_terms((0..n).map(|_| {
        let k = g.below(3) as usize;
        let pairs: Vec<(Var, u32)> = (0..k).map(|_| (Var::new(g.pick::<&str>(&names)), g.below(5) as u32)).collect();
        (g.rat(), Monomial::from_pairs(&pairs))
    }))
}

#[test]
fn display_round_trips() {
    let mut g = Gen::new("display_round_trips", 0x5eed_0001);
    for _ in 0..cases(500) {
        let p = random_poly(&mut g);
        let s = p.to_string();
        assert_eq!(poly(&s), p, "{s}");
    }
}

/// An expression tree with its own exact evaluator: the oracle for the parser's arithmetic.
enum Expr {
    Num(Rat, String),
    Var(usize),
    Add(Box<Expr>, Box<Expr>),
    Sub(Box<Expr>, Box<Expr>),
    Mul(Box<Expr>, Box<Expr>),
    Div(Box<Expr>, Rat, String),
    Neg(Box<Expr>),
    Pow(Box<Expr>, u32),
}

const NAMES: [&str; 3] = ["x", "y", "z"];

fn random_expr(g: &mut Gen, depth: u32) -> Expr {
    if depth == 0 || g.chance(1, 4) {
        return if g.chance(1, 2) {
            Expr::Var(g.below(3) as usize)
        } else {
            let (r, s) = random_literal(g);
            Expr::Num(r, s)
        };
    }
    let sub = |g: &mut Gen| Box::new(random_expr(g, depth - 1));
    match g.below(7) {
        0 => Expr::Add(sub(g), sub(g)),
        1 => Expr::Sub(sub(g), sub(g)),
        2 => Expr::Mul(sub(g), sub(g)),
        3 => {
            let (r, s) = loop {
                let (r, s) = random_literal(g);
                if !r.is_zero() {
                    break (r, s);
                }
            };
            Expr::Div(sub(g), r, s)
        }
        4 => Expr::Neg(sub(g)),
        _ => Expr::Pow(sub(g), g.below(4) as u32),
    }
}

/// A literal in one of the accepted spellings, with its exact value.
fn random_literal(g: &mut Gen) -> (Rat, String) {
    match g.below(3) {
        0 => {
            let n = g.range(0, 40);
            (Rat::from_i64(n), n.to_string())
        }
        1 => {
            let (i, f) = (g.range(0, 9), g.range(0, 99));
            (Rat::frac(i * 100 + f, 100), format!("{i}.{f:02}"))
        }
        _ => {
            let (n, d) = (g.range(0, 30), g.range(1, 12));
            (Rat::frac(n, d), format!("({n}/{d})"))
        }
    }
}

impl Expr {
    fn eval(&self, at: &[Rat; 3]) -> Rat {
        match self {
            Expr::Num(r, _) => r.clone(),
            Expr::Var(i) => at[*i].clone(),
            Expr::Add(a, b) => a.eval(at) + b.eval(at),
            Expr::Sub(a, b) => a.eval(at) - b.eval(at),
            Expr::Mul(a, b) => a.eval(at) * b.eval(at),
            Expr::Div(a, r, _) => a.eval(at) / r,
            Expr::Neg(a) => -a.eval(at),
            Expr::Pow(a, e) => a.eval(at).pow_u(*e),
        }
    }
    /// Printed with as few parentheses as the grammar needs (sometimes more), random spacing.
    fn print(&self, g: &mut Gen, out: &mut String) {
        let sp = |g: &mut Gen| if g.chance(1, 2) { " " } else { "" };
        match self {
            Expr::Num(_, s) => out.push_str(s),
            Expr::Var(i) => out.push_str(NAMES[*i]),
            Expr::Add(a, b) | Expr::Sub(a, b) => {
                a.print_at(g, out, 1);
                let s = sp(g);
                out.push_str(s);
                out.push(if matches!(self, Expr::Add(..)) { '+' } else { '-' });
                out.push_str(s);
                b.print_at(g, out, 2);
            }
            Expr::Mul(a, b) => {
                a.print_at(g, out, 2);
                out.push('*');
                b.print_at(g, out, 3);
            }
            Expr::Div(a, _, s) => {
                a.print_at(g, out, 2);
                out.push('/');
                out.push_str(s);
            }
            Expr::Neg(a) => {
                out.push('-');
                a.print_at(g, out, 3);
            }
            Expr::Pow(a, e) => {
                // A chained `^` is refused, so the base of a power is a primary.
                a.print_at(g, out, 5);
                out.push_str(&format!("^{e}"));
            }
        }
    }
    /// Precedence: sum 1, term 2, signed 3, power 4, primary 5.
    fn prec(&self) -> u8 {
        match self {
            Expr::Add(..) | Expr::Sub(..) => 1,
            Expr::Mul(..) | Expr::Div(..) => 2,
            Expr::Neg(..) => 3,
            Expr::Pow(..) => 4,
            Expr::Num(..) | Expr::Var(_) => 5,
        }
    }
    fn print_at(&self, g: &mut Gen, out: &mut String, min: u8) {
        if self.prec() < min || g.chance(1, 10) {
            out.push('(');
            self.print(g, out);
            out.push(')');
        } else {
            self.print(g, out);
        }
    }
}

#[test]
fn parsed_expressions_evaluate_like_an_independent_evaluator() {
    let mut g = Gen::new("parsed_expressions_evaluate", 0x5eed_0002);
    for _ in 0..cases(400) {
        let e = random_expr(&mut g, 4);
        let mut src = String::new();
        e.print(&mut g, &mut src);
        let p = poly(&src);
        for _ in 0..3 {
            let at = [g.rat(), g.rat(), g.rat()];
            let value = p.eval(&|v| NAMES.iter().position(|n| *n == v.name()).map(|i| at[i].clone()));
            assert_eq!(value, Some(e.eval(&at)), "{src} at {at:?}");
        }
    }
}

/// Terms made only of signed literals and names with literal exponents take the parser's fast
/// path (one term, no polynomial per factor): they must build what an independent product
/// builds, and what the general rules build for the same term with every factor parenthesised
/// (which the fast path does not take), inside sums too.
#[test]
fn simple_terms_build_what_the_general_rules_build() {
    let mut g = Gen::new("simple_terms", 0x5eed_0007);
    let names = ["x", "y", "z1", "B_"];
    for _ in 0..cases(600) {
        let mut fast = String::new();
        let mut general = String::new();
        let mut coefficient = Rat::one();
        let mut pairs: Vec<(Var, u32)> = Vec::new();
        let n = 1 + g.below(4);
        for i in 0..n {
            if i > 0 && g.chance(1, 4) {
                // A divisor: a non-zero literal (the fast path reads literals, not
                // parenthesised fractions).
                let (r, s) = loop {
                    let (r, s) = random_literal(&mut g);
                    if !s.starts_with('(') && !r.is_zero() {
                        break (r, s);
                    }
                };
                fast.push('/');
                general.push('/');
                let signs = "-".repeat(g.below(3) as usize);
                if signs.len() % 2 == 1 {
                    coefficient = -coefficient;
                }
                fast.push_str(&format!("{signs}{s}"));
                general.push_str(&format!("({signs}{s})"));
                coefficient = coefficient / r;
                continue;
            }
            if i > 0 {
                fast.push('*');
                general.push('*');
            }
            let signs = "-".repeat(g.below(3) as usize);
            if signs.len() % 2 == 1 {
                coefficient = -coefficient;
            }
            if g.chance(1, 2) {
                let (r, s) = loop {
                    let (r, s) = random_literal(&mut g);
                    if !s.starts_with('(') {
                        break (r, s);
                    }
                };
                fast.push_str(&format!("{signs}{s}"));
                general.push_str(&format!("({signs}{s})"));
                coefficient = coefficient * r;
            } else {
                let v = *g.pick(&names);
                let e = g.below(12) as u32;
                let spelled = if g.chance(1, 5) { format!("00{e}") } else { e.to_string() };
                if g.chance(1, 4) {
                    fast.push_str(&format!("{signs}{v}"));
                    general.push_str(&format!("({signs}{v})"));
                    pairs.push((Var::new(v), 1));
                } else {
                    fast.push_str(&format!("{signs}{v}^{spelled}"));
                    general.push_str(&format!("({signs}({v})^({e}))"));
                    pairs.push((Var::new(v), e));
                }
            }
        }
        let expected = MPoly::from_terms([(coefficient, Monomial::from_pairs(&pairs))]);
        assert_eq!(poly(&fast), expected, "{fast}");
        assert_eq!(poly(&general), expected, "{general}");
        let sum = format!("{fast} - 2*x + ({general}) - 3/7");
        let twice = expected.scale(&Rat::from_i64(2)) - x().scale(&Rat::from_i64(2)) - MPoly::constant(Rat::frac(3, 7));
        assert_eq!(poly(&sum), twice, "{sum}");
    }
    // Shapes the fast path leaves to the general rules keep their errors.
    for (src, message) in [
        ("x^2^3", "chained `^` is ambiguous"),
        ("3*x/0", "division by zero"),
        ("3*x/0.00", "division by zero"),
        ("x^10001", "exponent 10001 is more than the limit of 10000"),
        ("x^5000*y^5000*z", "degree 10001 is more than the limit of 10000"),
        ("x^1.5", "exponent must be a natural number, found `1.5`"),
    ] {
        assert_eq!(parse_error(src).0, message, "{src}");
    }
    assert_eq!(poly("2^3*x^0*y/4"), poly("2*y"));
}

/// The span is within the text, on character boundaries, and its line and column agree with
/// its start offset.
fn check_span(src: &str, span: &Span) {
    assert!(span.start <= span.end && span.end <= src.len(), "{span:?} in {}", short(src));
    assert!(src.is_char_boundary(span.start) && src.is_char_boundary(span.end));
    let before = &src[..span.start];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    assert_eq!((span.line as usize, span.column as usize), (line, column), "{span:?} in {}", short(src));
}

#[test]
fn mutated_inputs_never_panic_and_spans_are_sound() {
    let mut g = Gen::new("mutated_inputs", 0x5eed_0003);
    let pieces = ["x", "y", "1", "0.5", "3/4", "+", "-", "*", "/", "^", "(", ")", " ", "\n", "2", "0", "é", "≤", "**", ".", "^(", "10001", "and", "<"];
    for _ in 0..cases(2000) {
        let e = random_expr(&mut g, 3);
        let mut src = String::new();
        e.print(&mut g, &mut src);
        let mut chars: Vec<String> = src.chars().map(String::from).collect();
        for _ in 0..=g.below(3) {
            let i = g.below(chars.len() as u64 + 1) as usize;
            match g.below(3) {
                0 if i < chars.len() => {
                    chars.remove(i);
                }
                1 if i < chars.len() => chars[i] = g.pick(&pieces).to_string(),
                _ => chars.insert(i, g.pick(&pieces).to_string()),
            }
        }
        let src: String = chars.concat();
        match parse_poly(&src, &Budget::new(1_000_000)) {
            Ok(p) => assert!(p.is_valid()),
            Err(Error::Parse { span, message, .. }) => {
                assert!(!message.is_empty() && message.chars().next().is_some_and(|c| !c.is_uppercase()), "{message}");
                check_span(&src, &span);
            }
            Err(Error::Budget(_)) => {}
            Err(e) => panic!("unexpected error kind for {src:?}: {e:?}"),
        }
    }
}
