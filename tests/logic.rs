//! The formula language: exact tables of parses (precedence, chains, quantifier scope), errors
//! with their line and column, the nesting limit, the printer (round trip and minimality on
//! random formulas), the evaluator against an independent one, the utilities and the QEPCAD and
//! SMT-LIB printers.

mod common;

use common::{cases, Gen};
use qeplan::arith::{Rat, Rel};
use qeplan::error::Span;
use qeplan::logic::{parse_formula, to_qepcad, to_smtlib, to_smtlib_script, Atom, Formula};
use qeplan::poly::parse::{parse_poly, MAX_DEPTH};
use qeplan::poly::{MPoly, Monomial, Var};
use qeplan::{Budget, Error};

fn f(s: &str) -> Formula {
    parse_formula(s, &Budget::default()).unwrap_or_else(|e| panic!("{:?} should parse: {e}", short(s)))
}

fn short(s: &str) -> String {
    s.chars().take(60).collect()
}

fn err(s: &str) -> (String, Span, Option<String>) {
    err_in(s, &Budget::default())
}

fn err_in(s: &str, b: &Budget) -> (String, Span, Option<String>) {
    match parse_formula(s, b) {
        Err(Error::Parse { message, span, hint }) => (message, span, hint),
        other => panic!("{:?} should be a parse error, got {other:?}", short(s)),
    }
}

/// The atom `p rel 0` with `p` given as text.
fn a(p: &str, rel: Rel) -> Formula {
    Formula::atom(parse_poly(p, &Budget::default()).expect("test polynomial"), rel)
}

fn v(name: &str) -> Var {
    Var::new(name)
}

fn not(x: Formula) -> Formula {
    Formula::Not(Box::new(x))
}
fn implies(x: Formula, y: Formula) -> Formula {
    Formula::Implies(Box::new(x), Box::new(y))
}
fn equiv(x: Formula, y: Formula) -> Formula {
    Formula::Equiv(Box::new(x), Box::new(y))
}
fn ex(vs: &[&str], body: Formula) -> Formula {
    Formula::Exists(vs.iter().map(|n| v(n)).collect(), Box::new(body))
}
fn all(vs: &[&str], body: Formula) -> Formula {
    Formula::Forall(vs.iter().map(|n| v(n)).collect(), Box::new(body))
}
use Formula::{And, Or};
use Rel::{Eq, Ge, Gt, Le, Lt, Ne};

// ---------------------------------------------------------------------------------------------
// Tables of parses

#[test]
fn precedence_and_associativity() {
    let (pa, pb, pc, pd) = (a("p", Gt), a("q", Gt), a("r", Gt), a("s", Gt));
    let table = vec![
        ("p > 0 or q > 0 and r > 0", Or(vec![pa.clone(), And(vec![pb.clone(), pc.clone()])])),
        ("p > 0 and q > 0 or r > 0", Or(vec![And(vec![pa.clone(), pb.clone()]), pc.clone()])),
        ("p > 0 or q > 0 or r > 0", Or(vec![pa.clone(), pb.clone(), pc.clone()])),
        ("p > 0 and (q > 0 and r > 0)", And(vec![pa.clone(), And(vec![pb.clone(), pc.clone()])])),
        ("not p > 0 and q > 0", And(vec![not(pa.clone()), pb.clone()])),
        ("not not p > 0", not(not(pa.clone()))),
        ("not (p > 0 and q > 0)", not(And(vec![pa.clone(), pb.clone()]))),
        ("p > 0 ==> q > 0 ==> r > 0", implies(pa.clone(), implies(pb.clone(), pc.clone()))),
        ("(p > 0 ==> q > 0) ==> r > 0", implies(implies(pa.clone(), pb.clone()), pc.clone())),
        ("p > 0 or q > 0 ==> r > 0 and s > 0",
            implies(Or(vec![pa.clone(), pb.clone()]), And(vec![pc.clone(), pd.clone()]))),
        ("p > 0 <==> q > 0 ==> r > 0", equiv(pa.clone(), implies(pb.clone(), pc.clone()))),
        ("p > 0 ==> q > 0 <==> r > 0", equiv(implies(pa.clone(), pb.clone()), pc.clone())),
        ("(p > 0 <==> q > 0) <==> r > 0", equiv(equiv(pa.clone(), pb.clone()), pc.clone())),
        ("true and false or not true", Or(vec![And(vec![Formula::True, Formula::False]), not(Formula::True)])),
        ("((p > 0))", pa.clone()),
    ];
    for (src, want) in table {
        assert_eq!(f(src), want, "{src}");
    }
}

#[test]
fn relations_move_everything_left() {
    let table = vec![
        ("x = y", a("x - y", Eq)),
        ("x <> 1", a("x - 1", Ne)),
        ("x != 1", a("x - 1", Ne)),
        ("x < 1", a("x - 1", Lt)),
        ("x <= 1", a("x - 1", Le)),
        ("x > 1", a("x - 1", Gt)),
        ("x >= 1", a("x - 1", Ge)),
        ("0 < x", a("-x", Lt)),
        ("x = 0.75", a("x - 3/4", Eq)),
        ("0.75 = 3/4", a("0", Eq)),
        ("x = 51/16", a("x - 51/16", Eq)),
        ("x > -2", a("x + 2", Gt)),
        ("x^0 = 1", a("0", Eq)),
        ("2^10 = x", a("1024 - x", Eq)),
        ("(x+1)^2 > 0", a("x^2 + 2*x + 1", Gt)),
        ("((x+1)) > 0", a("x + 1", Gt)),
        ("-x^2 < 0", a("-x^2", Lt)),
        ("x/2 >= y/3", a("1/2*x - 1/3*y", Ge)),
    ];
    for (src, want) in table {
        assert_eq!(f(src), want, "{src}");
    }
}

#[test]
fn relation_chains() {
    assert_eq!(f("0 <= t <= 1"), And(vec![a("-t", Le), a("t - 1", Le)]));
    assert_eq!(f("a < b < c < d"), And(vec![a("a - b", Lt), a("b - c", Lt), a("c - d", Lt)]));
    assert_eq!(f("0 < x = y"), And(vec![a("-x", Lt), a("x - y", Eq)]));
    // A chain inside a conjunction is spliced; negated or parenthesised it stays one node.
    assert_eq!(f("s > 0 and 0 <= t <= 1"), And(vec![a("s", Gt), a("-t", Le), a("t - 1", Le)]));
    assert_eq!(f("0 <= t <= 1 and s > 0"), And(vec![a("-t", Le), a("t - 1", Le), a("s", Gt)]));
    assert_eq!(f("not 0 <= t <= 1"), not(And(vec![a("-t", Le), a("t - 1", Le)])));
    assert_eq!(f("(0 <= t <= 1) and s > 0"), And(vec![And(vec![a("-t", Le), a("t - 1", Le)]), a("s", Gt)]));
    assert_eq!(f("s > 0 or 0 <= t <= 1"), Or(vec![a("s", Gt), And(vec![a("-t", Le), a("t - 1", Le)])]));
}

#[test]
fn quantifier_scope_extends_right() {
    let table = vec![
        ("ex x: x > 0 and y > 0", ex(&["x"], And(vec![a("x", Gt), a("y", Gt)]))),
        ("(ex x: x > 0) and y > 0", And(vec![ex(&["x"], a("x", Gt)), a("y", Gt)])),
        ("x > 0 and ex y: y^2 = x", And(vec![a("x", Gt), ex(&["y"], a("y^2 - x", Eq))])),
        ("x > 0 and ex y: y > 0 or z > 0",
            And(vec![a("x", Gt), ex(&["y"], Or(vec![a("y", Gt), a("z", Gt)]))])),
        ("x > 0 ==> all y: y^2 >= 0 ==> x > 1",
            implies(a("x", Gt), all(&["y"], implies(a("y^2", Ge), a("x - 1", Gt))))),
        ("ex x, y: x < y", ex(&["x", "y"], a("x - y", Lt))),
        ("ex x: ex y: x < y", ex(&["x"], ex(&["y"], a("x - y", Lt)))),
        ("all x: ex y: y > x", all(&["x"], ex(&["y"], a("y - x", Gt)))),
        ("not ex x: x^2 < 0", not(ex(&["x"], a("x^2", Lt)))),
        ("(not ex x: x < 0) or y = 0", Or(vec![not(ex(&["x"], a("x", Lt))), a("y", Eq)])),
        ("x > 0 <==> ex y: y^2 = x", equiv(a("x", Gt), ex(&["y"], a("y^2 - x", Eq)))),
        ("(ex x: x = 1) <==> true", equiv(ex(&["x"], a("x - 1", Eq)), Formula::True)),
    ];
    for (src, want) in table {
        assert_eq!(f(src), want, "{src}");
    }
}

#[test]
fn printing_is_minimal_and_reads_back() {
    let table = [
        ("p > 0 or q > 0 and r > 0", "p > 0 or q > 0 and r > 0"),
        ("(p > 0 or q > 0) and r > 0", "(p > 0 or q > 0) and r > 0"),
        ("((p > 0)) and ((q > 0))", "p > 0 and q > 0"),
        ("(ex x: x > 0) and y > 0", "(ex x: x > 0) and y > 0"),
        ("y > 0 and (ex x: x > 0)", "y > 0 and ex x: x > 0"),
        ("(y > 0 and (ex x: x > 0)) or z > 0", "y > 0 and (ex x: x > 0) or z > 0"),
        ("not (ex x: x > 0)", "not ex x: x > 0"),
        ("(not (ex x: x > 0)) and y > 0", "not (ex x: x > 0) and y > 0"),
        ("p > 0 ==> (q > 0 ==> r > 0)", "p > 0 ==> q > 0 ==> r > 0"),
        ("(p > 0 ==> q > 0) ==> r > 0", "(p > 0 ==> q > 0) ==> r > 0"),
        ("p > 0 <==> (q > 0 <==> r > 0)", "p > 0 <==> (q > 0 <==> r > 0)"),
        ("ex x, y: all z: x*y*z = 1", "ex x, y: all z: x*y*z - 1 = 0"),
        ("3/4*x^2 - y + 1 = 0", "3/4*x^2 - y + 1 = 0"),
        ("-2*x^2 + x/3 < 1", "-2*x^2 + 1/3*x - 1 < 0"),
        ("x^2 + y^2 <= 1", "x^2 + y^2 - 1 <= 0"),
        ("true ==> false", "true ==> false"),
    ];
    for (src, want) in table {
        let g = f(src);
        assert_eq!(g.to_string(), want, "{src}");
        assert_eq!(f(want), g, "{want} reads back");
    }
}

#[test]
fn atoms_print_as_poly_rel_zero() {
    let at = Atom::new(parse_poly("x^2 + y^2 - 1", &Budget::default()).expect("poly"), Le);
    assert_eq!(at.to_string(), "x^2 + y^2 - 1 <= 0");
    assert_eq!(at.negate().to_string(), "x^2 + y^2 - 1 > 0");
    assert_eq!(f("x != 0").to_string(), "x <> 0");
}

// ---------------------------------------------------------------------------------------------
// Errors

/// `(input, message, line, column, hint)`; `None` means the hint is not checked.
type BadCase<'a> = (&'a str, &'a str, u32, u32, Option<&'a str>);

#[test]
fn bad_formulas_report_position() {
    let table: &[BadCase] = &[
        ("", "empty formula", 1, 1, None),
        ("   ", "empty formula", 1, 4, None),
        (" \n\t ", "empty formula", 2, 3, None),
        ("(x > 0", "unexpected end of input; expected `)`, `and`, `or`, `==>` or `<==>`", 1, 7,
            Some("unbalanced parentheses: `(` at line 1, column 1 is never closed")),
        ("x > 0)", "unexpected `)`; expected `and`, `or`, `==>`, `<==>` or the end of the formula", 1, 6,
            Some("unbalanced parentheses: this `)` has no matching `(`")),
        ("(x > 0 and (y > 0)", "unexpected end of input; expected `)`, `and`, `or`, `==>` or `<==>`", 1, 19,
            Some("unbalanced parentheses: `(` at line 1, column 1 is never closed")),
        ("x +* 1 > 0", "unexpected `*`; expected a polynomial", 1, 4, None),
        ("x ** 2 > 0", "unknown operator `**`", 1, 3, Some("use ^ for powers: x^2")),
        ("x^-1 > 0", "exponent must be a natural number, found `-`", 1, 3, None),
        ("x^1.5 > 0", "exponent must be a natural number, found `1.5`", 1, 3, None),
        ("x^y > 0", "exponent must be a natural number, found `y`", 1, 3, None),
        ("x/0 > 0", "division by zero", 1, 3, None),
        ("x/y > 0", "division by a non-constant `y`", 1, 3, None),
        ("x/(y-y) > 0", "division by zero", 1, 3, Some("divide by a non-zero constant, or remove the division")),
        ("x^10001 > 0", "exponent 10001 is more than the limit of 10000", 1, 3, None),
        ("x ≤ 1", "unexpected character `≤` (U+2264)", 1, 3, Some("use <=")),
        ("x ≥ 0 ∧ y > 0", "unexpected character `≥` (U+2265)", 1, 3, Some("use >=")),
        ("∃x: x > 0", "unexpected character `∃` (U+2203)", 1, 1, Some("use ex, as in `ex x: x^2 = 2`")),
        ("x > 0 # comment", "unexpected character `#`", 1, 7, None),
        ("x > 0 and", "unexpected end of input; expected a formula", 1, 10, None),
        ("and x > 0", "unexpected `and`; expected a formula", 1, 1, None),
        ("x > 0 x > 1", "unexpected `x`; expected `and`, `or`, `==>`, `<==>` or the end of the formula", 1, 7, None),
        ("x + 1", "unexpected end of input; expected a relation (=, <>, <, <=, >, >=)", 1, 6,
            Some("a formula compares polynomials, as in x^2 + y^2 <= 1")),
        ("x > 2y", "unexpected `y`; expected `and`, `or`, `==>`, `<==>` or the end of the formula", 1, 6,
            Some("write `*` for products, as in 2*y")),
        ("x > 1e5", "unexpected `e5`; expected `and`, `or`, `==>`, `<==>` or the end of the formula", 1, 6,
            Some("scientific notation is not supported: write 10^5 as a power")),
        ("x > 0 AND y > 0", "unexpected `AND`; expected `and`, `or`, `==>`, `<==>` or the end of the formula", 1, 7,
            Some("keywords are lowercase: and")),
        // Regression (issue 14): a misspelt keyword got "write `*` for products, as in 4*andd".
        ("x <= 1/4 andd y > 0", "unexpected `andd`; expected `and`, `or`, `==>`, `<==>` or the end of the formula", 1, 10,
            Some("did you mean `and`? `andd` is read as a variable name")),
        ("nott x > 0", "unexpected `x`; expected a relation (=, <>, <, <=, >, >=)", 1, 6,
            Some("did you mean `not`? `nott` is read as a variable name")),
        ("x > 0 o y > 0", "unexpected `o`; expected `and`, `or`, `==>`, `<==>` or the end of the formula", 1, 7,
            Some("write `*` for products, as in 0*o")),
        // The hint adds to the message instead of restating it (issue 9).
        ("ex x, x: x > 0", "variable `x` appears twice after `ex`", 1, 7,
            Some("drop the second `x`, or rename it if another variable was meant")),
        ("x > 0 && y > 0", "unknown operator `&&`", 1, 7, Some("use and")),
        ("x > 0 || y > 0", "unknown operator `||`", 1, 7, Some("use or")),
        ("x > 0 => y > 0", "unknown operator `=>`", 1, 7, None),
        ("x > 0 <=> y > 0", "unknown operator `<=>`", 1, 7, Some("use <==> for equivalence")),
        ("!(x > 0)", "unknown operator `!`", 1, 1, Some("use not")),
        ("x == 1", "unknown operator `==`", 1, 3, Some("use = for equality")),
        ("x =< 1", "unknown operator `=<`", 1, 3, Some("use <=")),
        ("x = 1 <==> y = 1 <==> z = 1", "chained `<==>` is ambiguous", 1, 18,
            Some("add parentheses: (a <==> b) <==> c")),
        ("ex x, x: x > 0", "variable `x` appears twice after `ex`", 1, 7, None),
        ("ex and: x > 0", "unexpected `and`; expected a variable name after `ex`", 1, 4,
            Some("`and` is a reserved word and cannot name a variable")),
        ("all : x > 0", "unexpected `:`; expected a variable name after `all`", 1, 5,
            Some("name the quantified variables: `all x: ...`")),
        ("ex x x > 0", "unexpected `x`; expected `,` or `:` after the quantified variables", 1, 6,
            Some("write `ex x, y: ...`")),
        ("exists x: x > 0", "`exists` is not a keyword", 1, 1, Some("write `ex x: ...`")),
        ("forall x: x > 0", "`forall` is not a keyword", 1, 1, Some("write `all x: ...`")),
        ("x + true > 0", "unexpected `true`; expected a polynomial", 1, 5,
            Some("`true` is a reserved word and cannot name a variable")),
        ("(x > 0)^2 > 0", "unexpected `^`; expected `and`, `or`, `==>`, `<==>` or the end of the formula", 1, 8, None),
        ("x + (y > 0)", "unexpected `>`; expected `)` or an operator", 1, 8, None),
        ("() > 0", "unexpected `)`; expected a polynomial", 1, 2, Some("empty parentheses")),
        ("x > 0\nand y > 0\nand z +* 1 > 0", "unexpected `*`; expected a polynomial", 3, 8, None),
        ("x > 0 and\n  y > 0 and\n  (z > 0", "unexpected end of input; expected `)`, `and`, `or`, `==>` or `<==>`", 3, 9,
            Some("unbalanced parentheses: `(` at line 3, column 3 is never closed")),
        ("x > 0\r\nand\r\ny >> 0", "unexpected `>`; expected a polynomial", 3, 4, None),
        // Columns count Unicode scalar values (a no-break space is 2 bytes, 1 column).
        ("x\u{a0}>\u{a0}0 and\u{a0}*", "unexpected `*`; expected a formula", 1, 11, None),
    ];
    for &(src, message, line, column, hint) in table {
        let (m, span, h) = err(src);
        assert_eq!((m.as_str(), span.line, span.column), (message, line, column), "{src:?}");
        if let Some(hint) = hint {
            assert_eq!(h.as_deref(), Some(hint), "hint for {src:?}");
        }
        check_span(src, &span);
    }
}

#[test]
fn error_display_names_position_and_hint() {
    let e = parse_formula("x ** 2 > 0", &Budget::default()).unwrap_err();
    assert_eq!(e.code(), "parse_error");
    assert_eq!(e.to_string(), "unknown operator `**` at line 1, column 3 (hint: use ^ for powers: x^2)");
}

/// Steps a limit case may spend: 2 s at the nominal rate (`budget::STEPS_PER_SECOND`); steps,
/// not wall time, so the bound holds on a loaded machine.
const QUICK_STEPS: u64 = 20_000_000;

/// Run `run` under the default budget and check that it spent at most [`QUICK_STEPS`], or ran
/// the budget out (then the case itself checks the error).
fn quick<T>(what: &str, run: impl FnOnce(&Budget) -> T) -> T {
    let b = Budget::default();
    let r = run(&b);
    assert!(b.spent() <= QUICK_STEPS || b.remaining() == 0, "{what} spent {} steps", b.spent());
    r
}

#[test]
fn resource_limits_are_quick_clear_errors() {
    let digits = format!("x < {}", "1".repeat(20_000));
    let (m, span, _) = quick("20000 digits", |b| err_in(&digits, b));
    assert_eq!((m.as_str(), span.column), ("number has 20000 digits, more than the limit of 10000", 5));
    assert!(parse_formula("x^10000 > 0", &Budget::default()).is_ok());
    let (m, span, _) = quick("(x+y+z)^10000", |b| err_in("(x+y+z)^10000 > 0", b));
    assert_eq!((m.as_str(), span.column), ("the power may have up to 50015001 terms, more than the limit of 200000", 1));
    let r = quick("small budget", |_| parse_formula("(x+y+z)^20 > 0", &Budget::new(100)));
    assert!(matches!(r, Err(Error::Budget(_))), "{r:?}");
}

#[test]
fn nesting_ten_thousand_deep_is_refused_at_the_limit() {
    let n = 10_000;
    // Each case: the source and the column of the token that passes the limit.
    let cases = [
        ("parentheses", format!("{}x > 0{}", "(".repeat(n), ")".repeat(n)), MAX_DEPTH + 1),
        ("polynomial parentheses", format!("{}x{} > 0", "(".repeat(n), ")".repeat(n)), MAX_DEPTH + 1),
        ("not", format!("{}x > 0", "not ".repeat(n)), 4 * MAX_DEPTH + 1),
        ("quantifiers", format!("{}x > 0", "ex x: ".repeat(n)), 6 * MAX_DEPTH + 1),
        ("implications", format!("{}x > 0", "x > 0 ==> ".repeat(n)), 10 * MAX_DEPTH + 7),
        ("mixed", format!("{}x > 0{}", "(not ex y: ".repeat(n), ")".repeat(n)), 11 * (MAX_DEPTH / 3) + 6),
    ];
    for (what, src, column) in cases {
        let (m, span, h) = quick(what, |b| err_in(&src, b));
        assert!(m.starts_with(&format!("nested too deeply: more than {MAX_DEPTH} levels")), "{what}: {m}");
        assert_eq!(span.column as usize, column, "{what}");
        assert!(h.is_some());
    }
}

#[test]
fn formulas_at_the_depth_limit_parse_print_evaluate_and_drop() {
    let n = MAX_DEPTH;
    let value = |_: Var| Some(Rat::one());
    let parens = f(&format!("{}x > 0{}", "(".repeat(n), ")".repeat(n)));
    assert_eq!(parens, a("x", Gt));
    let nots = f(&format!("{}x > 0", "not ".repeat(n)));
    assert_eq!(nots.depth(), n + 1);
    assert_eq!(nots.eval(&value), Some(true));
    let quants = f(&format!("{}x > 0", "ex x: ".repeat(n)));
    assert_eq!(quants.depth(), n + 1);
    assert!(quants.is_closed());
    let implications = f(&format!("{}x > 0", "x > 0 ==> ".repeat(n)));
    assert_eq!(implications.depth(), n + 1);
    assert_eq!(implications.eval(&value), Some(true));
    let mixed = f(&format!("{}x > 0{}", "(y > 0 and not ".repeat(n / 2), ")".repeat(n / 2)));
    assert_eq!(mixed.depth(), n + 1);
    for g in [nots, quants, implications, mixed] {
        let s = g.to_string();
        assert_eq!(f(&s), g);
        let copy = g.clone();
        assert_eq!(copy.free_vars(), g.free_vars());
        let mapped = copy.map_atoms(&mut |at| Formula::Atom(at.negate()));
        drop(mapped);
        drop(copy);
    }
}

#[test]
fn the_depth_limit_keeps_the_stack_small() {
    // Natively about 1 KiB a level, so the 1 MiB stack of wasm32 has room to spare; debug
    // builds use about four times as much. A regression here would overflow this thread.
    let n = MAX_DEPTH;
    let sources = [
        format!("{}x > 0{}", "(".repeat(n), ")".repeat(n)),
        format!("{}x{} > 0", "(".repeat(n), ")".repeat(n)),
        format!("{}x > 0", "ex x: ".repeat(n)),
        format!("{}x > 0{}", "(y > 0 or not ".repeat(n / 2), ")".repeat(n / 2)),
        format!("x > 0 and {}", "x^(".repeat(n / 2 + 1) + "1" + &")".repeat(n / 2 + 1)),
        format!("{}x > 0{}", "(".repeat(10 * n), ")".repeat(10 * n)),
    ];
    let worker = std::thread::Builder::new().stack_size(1536 << 10).spawn(move || {
        for src in &sources {
            if let Ok(g) = parse_formula(src, &Budget::default()) {
                let printed = g.to_string();
                assert_eq!(parse_formula(&printed, &Budget::default()).as_ref(), Ok(&g));
                let _ = (g.clone(), g.depth(), g.free_vars(), g.eval(&|_| Some(Rat::one())));
            }
        }
    });
    worker.expect("spawn").join().expect("no overflow");
}

// ---------------------------------------------------------------------------------------------
// Round trip and minimality on random formulas

fn random_poly(g: &mut Gen) -> MPoly {
    let names = ["x", "y", "z", "t"];
    let n = g.below(4) as usize;
    MPoly::from_terms((0..n).map(|_| {
        let k = g.below(3) as usize;
        let pairs: Vec<(Var, u32)> = (0..k).map(|_| (v(g.pick::<&str>(&names)), g.below(4) as u32)).collect();
        (g.rat(), Monomial::from_pairs(&pairs))
    }))
}

/// A random formula of the shapes the parser builds: `And` and `Or` of two to four children,
/// quantifiers over one to three distinct variables.
fn random_formula(g: &mut Gen, depth: u32, quantifiers: bool) -> Formula {
    if depth == 0 || g.chance(1, 5) {
        return match g.below(12) {
            0 => Formula::True,
            1 => Formula::False,
            _ => Formula::atom(random_poly(g), *g.pick(&Rel::ALL)),
        };
    }
    let sub = |g: &mut Gen| random_formula(g, depth - 1, quantifiers);
    match g.below(if quantifiers { 8 } else { 6 }) {
        0 => Formula::Not(Box::new(sub(g))),
        1 => And((0..2 + g.below(3)).map(|_| sub(g)).collect()),
        2 => Or((0..2 + g.below(3)).map(|_| sub(g)).collect()),
        3 => Formula::Implies(Box::new(sub(g)), Box::new(sub(g))),
        4 => Formula::Equiv(Box::new(sub(g)), Box::new(sub(g))),
        5 => And((0..2).map(|_| sub(g)).collect()),
        k => {
            let mut vs: Vec<Var> = Vec::new();
            for _ in 0..=g.below(3) {
                let x = v(g.pick::<&str>(&["x", "y", "z", "t", "u"]));
                if !vs.contains(&x) {
                    vs.push(x);
                }
            }
            let body = Box::new(sub(g));
            if k == 6 {
                Formula::Exists(vs, body)
            } else {
                Formula::Forall(vs, body)
            }
        }
    }
}

#[test]
fn random_formulas_round_trip() {
    let mut g = Gen::new("random_formulas_round_trip", 0x1091_c0001);
    for _ in 0..cases(600) {
        let x = random_formula(&mut g, 4, true);
        let s = x.to_string();
        let back = parse_formula(&s, &Budget::default()).unwrap_or_else(|e| panic!("{s}: {e}"));
        assert_eq!(back, x, "{s}");
        assert_eq!(back.to_string(), s);
    }
}

/// The pairs of matching parentheses in `s`, as byte offsets.
fn paren_pairs(s: &str) -> Vec<(usize, usize)> {
    let mut open = Vec::new();
    let mut pairs = Vec::new();
    for (i, c) in s.char_indices() {
        match c {
            '(' => open.push(i),
            ')' => pairs.push((open.pop().expect("balanced"), i)),
            _ => {}
        }
    }
    pairs
}

#[test]
fn every_printed_parenthesis_is_needed() {
    let mut g = Gen::new("every_printed_parenthesis_is_needed", 0x1091_c0002);
    for _ in 0..cases(300) {
        let x = random_formula(&mut g, 4, true);
        let s = x.to_string();
        for (i, j) in paren_pairs(&s) {
            let without = format!("{}{}{}", &s[..i], &s[i + 1..j], &s[j + 1..]);
            if let Ok(y) = parse_formula(&without, &Budget::default()) {
                assert_ne!(y, x, "the parentheses at {i}..{j} of {s} are redundant");
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Evaluation

#[test]
fn evaluates_the_unit_interval_example() {
    let g = f("0 <= t <= 1 ==> t^2 - t + 1/4 >= 0");
    let h = f("0 <= t <= 1 ==> t^2 < t");
    let table = [
        (Rat::from_i64(-1), true, true),
        (Rat::zero(), true, false),
        (Rat::frac(1, 4), true, true),
        (Rat::frac(1, 2), true, true),
        (Rat::one(), true, false),
        (Rat::from_i64(2), true, true),
    ];
    for (t, want_g, want_h) in table {
        let at = |_: Var| Some(t.clone());
        assert_eq!(g.eval(&at), Some(want_g), "t = {t}");
        assert_eq!(h.eval(&at), Some(want_h), "t = {t}");
    }
}

#[test]
fn evaluation_is_none_for_quantifiers_and_unassigned_variables() {
    let one = |_: Var| Some(Rat::one());
    assert_eq!(f("ex x: x > 0").eval(&one), None);
    assert_eq!(f("y > 0 and ex x: x > 0").eval(&one), None);
    let only_x = |w: Var| (w.name() == "x").then(Rat::one);
    assert_eq!(f("x > 0").eval(&only_x), Some(true));
    assert_eq!(f("x > 5 and y > 0").eval(&only_x), None, "strict even where y does not matter");
    assert_eq!(f("true or false").eval(&|_| None), Some(true));
    assert_eq!(f("1 > 0 <==> 2 < 1").eval(&|_| None), Some(false));
}

/// A quantifier-free formula in a test-side tree with its own evaluator and its own printer:
/// the oracle for the parser's precedences.
enum Q {
    Atom(String, Rel, String),
    Not(Box<Q>),
    And(Box<Q>, Box<Q>),
    Or(Box<Q>, Box<Q>),
    Implies(Box<Q>, Box<Q>),
    Equiv(Box<Q>, Box<Q>),
}

impl Q {
    fn random(g: &mut Gen, depth: u32) -> Q {
        if depth == 0 || g.chance(1, 4) {
            let side = |g: &mut Gen| g.pick(&["x", "y", "x*y", "x^2", "1", "-1", "1/2", "x - y", "2*x + 1"]).to_string();
            return Q::Atom(side(g), *g.pick(&Rel::ALL), side(g));
        }
        let sub = |g: &mut Gen| Box::new(Q::random(g, depth - 1));
        match g.below(5) {
            0 => Q::Not(sub(g)),
            1 => Q::And(sub(g), sub(g)),
            2 => Q::Or(sub(g), sub(g)),
            3 => Q::Implies(sub(g), sub(g)),
            _ => Q::Equiv(sub(g), sub(g)),
        }
    }
    fn eval(&self, x: &Rat, y: &Rat) -> bool {
        match self {
            Q::Atom(l, r, rhs) => {
                let val = |s: &str| {
                    let p = parse_poly(s, &Budget::default()).expect("side");
                    p.eval(&|w| Some(if w.name() == "x" { x.clone() } else { y.clone() })).expect("assigned")
                };
                let (a, b) = (val(l), val(rhs));
                match r {
                    Eq => a == b,
                    Ne => a != b,
                    Lt => a < b,
                    Le => a <= b,
                    Gt => a > b,
                    Ge => a >= b,
                }
            }
            Q::Not(a) => !a.eval(x, y),
            Q::And(a, b) => a.eval(x, y) && b.eval(x, y),
            Q::Or(a, b) => a.eval(x, y) || b.eval(x, y),
            Q::Implies(a, b) => !a.eval(x, y) || b.eval(x, y),
            Q::Equiv(a, b) => a.eval(x, y) == b.eval(x, y),
        }
    }
    /// Binding strength: equiv 1, implies 2, or 3, and 4, not and atoms 5.
    fn strength(&self) -> u8 {
        match self {
            Q::Equiv(..) => 1,
            Q::Implies(..) => 2,
            Q::Or(..) => 3,
            Q::And(..) => 4,
            _ => 5,
        }
    }
    /// Printed with the parentheses that the precedence table demands, and some extra ones.
    fn print(&self, g: &mut Gen, min: u8) -> String {
        let body = match self {
            Q::Atom(l, r, rhs) => format!("{l} {} {rhs}", if *r == Ne && g.chance(1, 2) { "!=" } else { r.symbol() }),
            Q::Not(a) => format!("not {}", a.print(g, 5)),
            Q::And(a, b) => format!("{} and {}", a.print(g, 4), b.print(g, 5)),
            Q::Or(a, b) => format!("{} or {}", a.print(g, 3), b.print(g, 4)),
            Q::Implies(a, b) => format!("{} ==> {}", a.print(g, 3), b.print(g, 2)),
            Q::Equiv(a, b) => format!("{} <==> {}", a.print(g, 2), b.print(g, 2)),
        };
        if self.strength() < min || g.chance(1, 8) {
            format!("({body})")
        } else {
            body
        }
    }
}

#[test]
fn parsed_formulas_evaluate_like_an_independent_evaluator() {
    let mut g = Gen::new("parsed_formulas_evaluate", 0x1091_c0003);
    for _ in 0..cases(300) {
        let q = Q::random(&mut g, 4);
        let src = q.print(&mut g, 0);
        let parsed = f(&src);
        for _ in 0..4 {
            let (x, y) = (Rat::from_i64(g.range(-2, 2)), g.rat());
            let at = |w: Var| Some(if w.name() == "x" { x.clone() } else { y.clone() });
            assert_eq!(parsed.eval(&at), Some(q.eval(&x, &y)), "{src} at x = {x}, y = {y}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Utilities

fn names(vs: Vec<Var>) -> Vec<&'static str> {
    vs.into_iter().map(Var::name).collect()
}

#[test]
fn free_variables_respect_shadowing() {
    assert_eq!(names(f("x > 0 and ex x: x < y").free_vars()), ["x", "y"]);
    assert_eq!(names(f("ex x: x < y and all y: y > z").free_vars()), ["y", "z"]);
    assert_eq!(names(f("all x: ex y: x*y = z").free_vars()), ["z"]);
    assert_eq!(names(f("b > a and c = 0").free_vars()), ["a", "b", "c"]);
    assert_eq!(names(f("ex x, y: x < y").free_vars()), Vec::<&str>::new());
    assert_eq!(names(f("(ex x: x > 0) and x < 0").free_vars()), ["x"]);
    assert_eq!(names(f("ex w: x > 0").all_vars()), ["w", "x"]);
    assert_eq!(names(f("all x: ex y: x*y = z").all_vars()), ["x", "y", "z"]);
    assert!(f("all x: ex y: x*y = 1").is_closed());
    assert!(!f("all x: ex y: x*y = z").is_closed());
    assert!(f("1 < 2").is_closed());
}

#[test]
fn structural_queries() {
    let g = f("x > 0 and (ex y: y^2 = x) or not z = 1");
    assert!(!g.is_quantifier_free());
    assert!(f("x > 0 and not y = 1 ==> true").is_quantifier_free());
    let atoms: Vec<String> = g.atoms().iter().map(|at| at.to_string()).collect();
    assert_eq!(atoms, ["x > 0", "y^2 - x = 0", "z - 1 = 0"]);
    assert_eq!(g.depth(), 4);
    assert_eq!(f("x > 0").depth(), 1);
    assert_eq!(f("true").depth(), 1);
    assert_eq!(And(vec![]).depth(), 1);
}

#[test]
fn map_atoms_keeps_the_structure() {
    let g = f("x > 0 and ex y: y^2 = x ==> x < 1");
    let negated = g.map_atoms(&mut |at| Formula::Atom(at.negate()));
    assert_eq!(negated.to_string(), "x <= 0 and ex y: y^2 - x <> 0 ==> x - 1 >= 0");
    let trivial = g.map_atoms(&mut |_| Formula::True);
    assert_eq!(trivial.to_string(), "true and ex y: true ==> true");
    let mut seen = 0;
    let _ = g.map_atoms(&mut |at| {
        seen += 1;
        Formula::Atom(at.clone())
    });
    assert_eq!(seen, 3);
}

#[test]
fn smart_constructors_simplify_lightly() {
    let (p, q) = (a("x", Gt), a("y", Gt));
    assert_eq!(Formula::and(vec![]), Formula::True);
    assert_eq!(Formula::or(vec![]), Formula::False);
    assert_eq!(Formula::and(vec![p.clone()]), p);
    assert_eq!(Formula::and(vec![Formula::True, p.clone(), Formula::True]), p);
    assert_eq!(Formula::and(vec![p.clone(), Formula::False, q.clone()]), Formula::False);
    assert_eq!(Formula::or(vec![p.clone(), Formula::True]), Formula::True);
    assert_eq!(Formula::or(vec![Formula::False, q.clone()]), q);
    assert_eq!(
        Formula::and(vec![And(vec![p.clone(), q.clone()]), Formula::and(vec![q.clone(), p.clone()])]),
        And(vec![p.clone(), q.clone(), q.clone(), p.clone()])
    );
    assert_eq!(Formula::or(vec![Or(vec![p.clone(), q.clone()]), p.clone()]), Or(vec![p.clone(), q.clone(), p.clone()]));
    assert_eq!(Formula::True.not(), Formula::False);
    assert_eq!(Formula::False.not(), Formula::True);
    assert_eq!(p.clone().not().not(), p);
    assert_eq!(p.clone().not(), not(p.clone()));
    assert_eq!(Formula::implies(Formula::True, q.clone()), q);
    assert_eq!(Formula::implies(Formula::False, q.clone()), Formula::True);
    assert_eq!(Formula::exists(vec![], p.clone()), p);
    assert_eq!(Formula::forall(vec![v("x")], Formula::True), Formula::True);
    assert_eq!(Formula::exists(vec![v("x")], p.clone()), ex(&["x"], p.clone()));
}

// ---------------------------------------------------------------------------------------------
// Other printers

#[test]
fn qepcad_printing() {
    let table = [
        ("x > 0", "[ x > 0 ]"),
        ("x <> 1/2", "[ 2 x - 1 /= 0 ]"),
        ("3/4*x^2*y - y/6 <= 1", "[ 9 x^2 y - 2 y - 12 <= 0 ]"),
        ("-x = 0", "[ -x = 0 ]"),
        ("x > 0 and y < 0 and x = y", "[ x > 0 /\\ y < 0 /\\ x - y = 0 ]"),
        ("x > 0 or y < 0 and x >= y", "[ x > 0 \\/ [ y < 0 /\\ x - y >= 0 ] ]"),
        ("not x > 0", "[ ~[ x > 0 ] ]"),
        ("x > 0 ==> y > 0", "[ x > 0 ==> y > 0 ]"),
        ("x > 0 <==> y > 0", "[ x > 0 <==> y > 0 ]"),
        ("ex y: x^2 + y^2 = 1 and 3*x - 5*y + 1 = 0", "(Ey)[ x^2 + y^2 - 1 = 0 /\\ 3 x - 5 y + 1 = 0 ]"),
        ("all x, y: ex z: z > x*y", "(Ax)(Ay)(Ez)[ -x y + z > 0 ]"),
        ("true", "[ 0 = 0 ]"),
        ("x > 0 and not false", "[ x > 0 /\\ [ ~[ 1 = 0 ] ] ]"),
        ("x > 0 <==> true", "[ x > 0 <==> 0 = 0 ]"),
    ];
    for (src, want) in table {
        assert_eq!(to_qepcad(&f(src)), want, "{src}");
    }
}

#[test]
fn smtlib_printing() {
    let table = [
        ("x > 0", "(> x 0)"),
        ("x <> 1", "(not (= (+ x (- 1)) 0))"),
        ("3/4*x^2 - 5 <= 0", "(<= (+ (* (/ 3 4) x x) (- 5)) 0)"),
        ("-x*y^2 < -1/2", "(< (+ (* (- 1) x y y) (/ 1 2)) 0)"),
        ("-3/4*x = 0", "(= (* (- (/ 3 4)) x) 0)"),
        ("x > 0 and y > 0 or not x = y", "(or (and (> x 0) (> y 0)) (not (= (+ x (* (- 1) y)) 0)))"),
        ("x > 0 ==> y > 0", "(=> (> x 0) (> y 0))"),
        ("x > 0 <==> y > 0", "(= (> x 0) (> y 0))"),
        ("ex x, y: x < y", "(exists ((x Real) (y Real)) (< (+ x (* (- 1) y)) 0))"),
        ("all x: x^2 >= 0", "(forall ((x Real)) (>= (* x x) 0))"),
        ("true and false", "(and true false)"),
        ("0 = 0", "(= 0 0)"),
    ];
    for (src, want) in table {
        assert_eq!(to_smtlib(&f(src)), want, "{src}");
    }
    assert_eq!(
        to_smtlib_script(&f("ex y: y^2 = x and z > 0")),
        "(set-logic NRA)\n(declare-const x Real)\n(declare-const z Real)\n\
         (assert (exists ((y Real)) (and (= (+ (* y y) (* (- 1) x)) 0) (> z 0))))\n(check-sat)\n"
    );
    assert!(to_smtlib_script(&f("x > 0")).starts_with("(set-logic QF_NRA)\n"));
    // A name SMT-LIB reserves is renamed consistently (quoting would not help).
    assert_eq!(to_smtlib(&f("as > 0")), "(> as! 0)");
    assert_eq!(to_smtlib_script(&f("ex _: _ < let")), "(set-logic NRA)\n(declare-const let! Real)\n(assert (exists ((_! Real)) (< (+ _! (* (- 1) let!)) 0)))\n(check-sat)\n");
}

/// Run `program` with `input` on its standard input; `None` if it is not installed.
fn run_tool(program: &str, args: &[&str], input: &str) -> Option<String> {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let mut child =
        Command::new(program).args(args).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::null()).spawn().ok()?;
    child.stdin.take()?.write_all(input.as_bytes()).ok()?;
    let out = child.wait_with_output().ok()?;
    Some(String::from_utf8_lossy(&out.stdout).into_owned())
}

#[test]
fn exports_are_read_by_z3_and_qepcad_when_installed() {
    // Closed formulas and their truth values, including every connective, true and false,
    // rationals, a reserved SMT-LIB name and a negation inside a conjunction.
    let table = [
        ("ex t: 0 <= t <= 1 and (2*t - 1)^2 + (t^2)^2 < 1", true),
        ("all x: x^2 - x + 1/4 >= 0", true),
        ("ex x: x^2 < 0", false),
        ("all x: ex y: y^2 - x*y + 1/4 > 0 ==> x > 0", false),
        ("ex y: (y > 0 <==> 1 > y) and (y = 1 ==> false) and not y <> 3/4", true),
        ("ex as: as = 1 and (true or as > 2)", true),
    ];
    for (src, truth) in table {
        let g = f(src);
        if let Some(out) = run_tool("z3", &["-in"], &to_smtlib_script(&g)) {
            assert_eq!(out.trim(), if truth { "sat" } else { "unsat" }, "z3 on {}", to_smtlib_script(&g));
        }
        let vars: Vec<&str> = g.all_vars().into_iter().map(Var::name).collect();
        // QEPCAD wants the variables in quantifier order; these formulas list them that way.
        let mut order: Vec<&str> = Vec::new();
        let mut walk = &g;
        while let Formula::Exists(vs, body) | Formula::Forall(vs, body) = walk {
            order.extend(vs.iter().map(|x| x.name()));
            walk = body;
        }
        if order.len() != vars.len() || order.contains(&"as") {
            continue;
        }
        let input = format!("[ test ]\n({})\n0\n{}.\nfinish\n", order.join(","), to_qepcad(&g));
        if let Some(out) = run_tool("qepcad", &["+N2000000"], &input) {
            let answer = out.split("An equivalent quantifier-free formula:").nth(1).map(str::trim);
            let want = if truth { "TRUE" } else { "FALSE" };
            assert!(answer.is_some_and(|a| a.starts_with(want)), "qepcad on {input}: {out}");
        }
    }
}

// ---------------------------------------------------------------------------------------------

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
fn mutated_formulas_never_panic_and_spans_are_sound() {
    let mut g = Gen::new("mutated_formulas", 0x1091_c0004);
    let pieces = [
        "(", ")", " and ", " or ", "not ", "ex x: ", "all y, z: ", "==>", "<==>", "<", "<=", "=", "!=", "<>",
        ",", ":", "x", "1/2", "^", "*", "-", "true", "é", "≥", "\n", "&&", "0.", "9999999999",
    ];
    for _ in 0..cases(1500) {
        let s = random_formula(&mut g, 3, true).to_string();
        let mut chars: Vec<String> = s.chars().map(String::from).collect();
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
        match parse_formula(&src, &Budget::new(1_000_000)) {
            Ok(x) => assert_eq!(f(&x.to_string()), x, "{src}"),
            Err(Error::Parse { span, message, .. }) => {
                assert!(message.chars().next().is_some_and(|c| !c.is_uppercase()), "{message}");
                check_span(&src, &span);
            }
            Err(Error::Budget(_)) => {}
            Err(e) => panic!("unexpected error kind for {src:?}: {e:?}"),
        }
    }
}
