//! Printing formulas: in the qeplan grammar (`Display`), for QEPCAD B and as SMT-LIB 2.
//!
//! `Display` writes the fewest parentheses that parse back to the same tree. Binding strength,
//! weakest first: `<==>` (not associative), `==>` (right associative), `or`, `and`, then `not`
//! and atoms. A quantifier takes everything to its right, so it needs parentheses exactly when
//! something of the enclosing formula follows it: `(ex x: x > 0) and y > 0` but
//! `y > 0 and ex x: x > 0`. The printer tracks that as a `tail` flag.
//!
//! The round trip `parse_formula(&f.to_string()) == f` holds for every tree the parser builds.
//! Trees built by hand may hold nodes the parser never makes (`And` or `Or` of fewer than two
//! formulas, a quantifier over no variable, a variable named like a keyword); the first print
//! as what they mean (`true`, `false`, the single child, the body), the last as they are.

use super::{Atom, Formula};
use crate::arith::{Rat, Rel};
use crate::poly::{MPoly, Var};
use std::fmt::{self, Write};

// Binding strengths, weakest first.
const ANY: u8 = 0;
const EQUIV: u8 = 1;
const IMPLIES: u8 = 2;
const OR: u8 = 3;
const AND: u8 = 4;
const UNARY: u8 = 5;

impl fmt::Display for Atom {
    /// `poly rel 0`, e.g. `x^2 + y^2 - 1 <= 0`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {} 0", self.poly, self.rel.symbol())
    }
}

impl fmt::Display for Formula {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_formula(self, ANY, true, f)
    }
}

/// The binding strength of the node at the root of `f`.
fn strength(f: &Formula) -> u8 {
    match f {
        Formula::Equiv(..) => EQUIV,
        Formula::Implies(..) => IMPLIES,
        Formula::Or(_) => OR,
        Formula::And(_) => AND,
        _ => UNARY,
    }
}

/// Write `f` where the context needs binding strength at least `min`; `tail` says that nothing
/// of the enclosing formula follows `f`.
fn write_formula(f: &Formula, min: u8, tail: bool, out: &mut fmt::Formatter<'_>) -> fmt::Result {
    // Degenerate nodes the parser never builds print as their meaning.
    match f {
        Formula::And(v) | Formula::Or(v) if v.len() == 1 => return write_formula(&v[0], min, tail, out),
        Formula::And(v) if v.is_empty() => return out.write_str("true"),
        Formula::Or(v) if v.is_empty() => return out.write_str("false"),
        Formula::Exists(vs, body) | Formula::Forall(vs, body) if vs.is_empty() => {
            return write_formula(body, min, tail, out)
        }
        _ => {}
    }
    let parens = match f {
        Formula::Exists(..) | Formula::Forall(..) => !tail,
        _ => strength(f) < min,
    };
    if parens {
        out.write_char('(')?;
        write_node(f, true, out)?;
        out.write_char(')')
    } else {
        write_node(f, tail, out)
    }
}

fn write_node(f: &Formula, tail: bool, out: &mut fmt::Formatter<'_>) -> fmt::Result {
    let list = |v: &[Formula], sep: &str, min: u8, out: &mut fmt::Formatter<'_>| -> fmt::Result {
        for (i, c) in v.iter().enumerate() {
            if i > 0 {
                out.write_str(sep)?;
            }
            write_formula(c, min, tail && i + 1 == v.len(), out)?;
        }
        Ok(())
    };
    match f {
        Formula::True => out.write_str("true"),
        Formula::False => out.write_str("false"),
        Formula::Atom(a) => write!(out, "{a}"),
        Formula::Not(a) => {
            out.write_str("not ")?;
            write_formula(a, UNARY, tail, out)
        }
        Formula::And(v) => list(v, " and ", UNARY, out),
        Formula::Or(v) => list(v, " or ", AND, out),
        Formula::Implies(a, b) => {
            write_formula(a, OR, false, out)?;
            out.write_str(" ==> ")?;
            write_formula(b, IMPLIES, tail, out)
        }
        Formula::Equiv(a, b) => {
            write_formula(a, IMPLIES, false, out)?;
            out.write_str(" <==> ")?;
            write_formula(b, IMPLIES, tail, out)
        }
        Formula::Exists(vs, body) | Formula::Forall(vs, body) => {
            out.write_str(if matches!(f, Formula::Exists(..)) { "ex " } else { "all " })?;
            for (i, v) in vs.iter().enumerate() {
                if i > 0 {
                    out.write_str(", ")?;
                }
                out.write_str(v.name())?;
            }
            out.write_str(": ")?;
            write_formula(body, ANY, true, out)
        }
    }
}

// ---------------------------------------------------------------------------------------------
// QEPCAD B

/// The formula in QEPCAD B's syntax, e.g. `(Ey)[ x^2 + y^2 - 1 = 0 /\ x > 0 ]`.
///
/// Connectives `/\`, `\/`, `~`, `==>`, `<==>`; relations `=`, `/=`, `<`, `<=`, `>`, `>=`;
/// quantifiers `(Ex)`, `(Ax)`; products by juxtaposition (`3 x^2 y`). QEPCAD B's reader takes
/// no `TRUE` or `FALSE` and no bare `~` operand, so `true` and `false` print as `0 = 0` and
/// `1 = 0`, and every compound operand (a negation too) is bracketed, as is a whole
/// quantifier-free formula (checked against QEPCAD B 1.74's reader). Each atom is
/// multiplied by the positive lcm of its denominators, so every coefficient is an integer and
/// the relation is unchanged.
///
/// QEPCAD B reads prenex formulas only (plus a variable list with the free variables first);
/// a quantifier below a connective is printed in place, and writing the full QEPCAD input is
/// the caller's job. Names are printed as they are; QEPCAD B's are letters and digits, so a
/// name with `_` needs renaming first.
///
/// ```
/// use qeplan::{logic::{parse_formula, to_qepcad}, Budget};
/// let f = parse_formula("ex y: x^2 + y^2 = 1 and x <> 1/2", &Budget::default()).unwrap();
/// assert_eq!(to_qepcad(&f), "(Ey)[ x^2 + y^2 - 1 = 0 /\\ 2 x - 1 /= 0 ]");
/// ```
pub fn to_qepcad(f: &Formula) -> String {
    let (s, grouped) = qepcad(f);
    if grouped {
        s
    } else {
        format!("[ {s} ]")
    }
}

/// The QEPCAD text of `f` and whether it is already one bracketed or quantified group.
fn qepcad(f: &Formula) -> (String, bool) {
    let operand = |g: &Formula| -> String {
        let (s, grouped) = qepcad(g);
        if grouped || matches!(g, Formula::Atom(_) | Formula::True | Formula::False) {
            s
        } else {
            format!("[ {s} ]")
        }
    };
    let binary = |v: &[&Formula], op: &str| -> String {
        let parts: Vec<String> = v.iter().map(|g| operand(g)).collect();
        format!("[ {} ]", parts.join(op))
    };
    match f {
        Formula::True => ("0 = 0".into(), false),
        Formula::False => ("1 = 0".into(), false),
        Formula::Atom(a) => (qepcad_atom(a), false),
        Formula::Not(a) => {
            let (s, grouped) = qepcad(a);
            (if grouped { format!("~{s}") } else { format!("~[ {s} ]") }, false)
        }
        Formula::And(v) | Formula::Or(v) if v.len() < 2 => match v.first() {
            Some(g) => qepcad(g),
            None => qepcad(if matches!(f, Formula::And(_)) { &Formula::True } else { &Formula::False }),
        },
        Formula::And(v) => (binary(&v.iter().collect::<Vec<_>>(), " /\\ "), true),
        Formula::Or(v) => (binary(&v.iter().collect::<Vec<_>>(), " \\/ "), true),
        Formula::Implies(a, b) => (binary(&[a, b], " ==> "), true),
        Formula::Equiv(a, b) => (binary(&[a, b], " <==> "), true),
        Formula::Exists(vs, body) | Formula::Forall(vs, body) => {
            let q = if matches!(f, Formula::Exists(..)) { 'E' } else { 'A' };
            let prefix: String = vs.iter().map(|v| format!("({q}{v})")).collect();
            let (s, grouped) = qepcad(body);
            (if grouped { format!("{prefix}{s}") } else { format!("{prefix}[ {s} ]") }, true)
        }
    }
}

fn qepcad_atom(a: &Atom) -> String {
    let rel = match a.rel {
        Rel::Eq => "=",
        Rel::Ne => "/=",
        r => r.symbol(),
    };
    format!("{} {rel} 0", qepcad_poly(&integer_multiple(&a.poly)))
}

/// `p` times the positive lcm of its coefficients' denominators.
fn integer_multiple(p: &MPoly) -> MPoly {
    let l = p.denominator_lcm();
    if l.is_one() {
        p.clone()
    } else {
        p.scale(&Rat::from_int(l))
    }
}

/// A polynomial in QEPCAD syntax: `3 x^2 y - x + 1`.
fn qepcad_poly(p: &MPoly) -> String {
    let mut out = String::new();
    for (m, c) in p.sorted_terms() {
        let mono: Vec<String> = sorted_pairs(m.pairs())
            .into_iter()
            .map(|(v, e)| if e == 1 { v.to_string() } else { format!("{v}^{e}") })
            .collect();
        let mono = mono.join(" ");
        let neg = c.is_negative();
        if out.is_empty() {
            if neg {
                out.push('-');
            }
        } else {
            out.push_str(if neg { " - " } else { " + " });
        }
        let a = c.abs();
        match (mono.is_empty(), a.is_one()) {
            (true, _) => out.push_str(&a.to_string()),
            (false, true) => out.push_str(&mono),
            (false, false) => {
                let _ = write!(out, "{a} {mono}");
            }
        }
    }
    if out.is_empty() {
        out.push('0');
    }
    out
}

/// A monomial's `(variable, exponent)` pairs sorted by name.
fn sorted_pairs(pairs: &[(Var, u32)]) -> Vec<(&'static str, u32)> {
    let mut ps: Vec<(&'static str, u32)> = pairs.iter().map(|&(v, e)| (v.name(), e)).collect();
    ps.sort();
    ps
}

// ---------------------------------------------------------------------------------------------
// SMT-LIB 2

/// The formula as an SMT-LIB 2 term of sort `Bool`, to be used as `(assert <term>)`.
///
/// Atoms are `(<= p 0)` (`<>` as `(not (= p 0))`); polynomials are `(+ ...)` of `(* ...)`
/// products with powers written out (`x^3` is `(* x x x)`); rationals are `(/ 3 4)`, negative
/// numbers `(- 5)` and `(- (/ 3 4))`; `==>` is `=>`, `<==>` is `=` on Booleans; quantifiers are
/// `(exists ((x Real)) ...)`. A name SMT-LIB reserves gets a `!` appended (`as!`).
///
/// ```
/// use qeplan::{logic::{parse_formula, to_smtlib}, Budget};
/// let f = parse_formula("ex y: y^2 = x and 3/4*x > -5", &Budget::default()).unwrap();
/// assert_eq!(to_smtlib(&f), "(exists ((y Real)) (and (= (+ (* y y) (* (- 1) x)) 0) (> (+ (* (/ 3 4) x) 5) 0)))");
/// ```
pub fn to_smtlib(f: &Formula) -> String {
    let mut out = String::new();
    smt(f, &mut out);
    out
}

/// A complete SMT-LIB 2 script asking whether the formula is satisfiable: `set-logic`
/// (`QF_NRA` or `NRA`), a `declare-const` of sort `Real` for each free variable (sorted by
/// name), the `assert` and `check-sat`.
pub fn to_smtlib_script(f: &Formula) -> String {
    let logic = if f.is_quantifier_free() { "QF_NRA" } else { "NRA" };
    let mut out = format!("(set-logic {logic})\n");
    for v in f.free_vars() {
        let _ = writeln!(out, "(declare-const {} Real)", smt_name(v.name()));
    }
    let _ = writeln!(out, "(assert {})\n(check-sat)", to_smtlib(f));
    out
}

fn smt(f: &Formula, out: &mut String) {
    let list = |op: &str, v: &[&Formula], out: &mut String| {
        out.push('(');
        out.push_str(op);
        for g in v {
            out.push(' ');
            smt(g, out);
        }
        out.push(')');
    };
    match f {
        Formula::True => out.push_str("true"),
        Formula::False => out.push_str("false"),
        Formula::Atom(a) => {
            let p = smt_poly(&a.poly);
            let _ = match a.rel {
                Rel::Ne => write!(out, "(not (= {p} 0))"),
                r => write!(out, "({} {p} 0)", r.symbol()),
            };
        }
        Formula::Not(a) => list("not", &[a], out),
        Formula::And(v) | Formula::Or(v) if v.len() < 2 => match v.first() {
            Some(g) => smt(g, out),
            None => out.push_str(if matches!(f, Formula::And(_)) { "true" } else { "false" }),
        },
        Formula::And(v) => list("and", &v.iter().collect::<Vec<_>>(), out),
        Formula::Or(v) => list("or", &v.iter().collect::<Vec<_>>(), out),
        Formula::Implies(a, b) => list("=>", &[a, b], out),
        Formula::Equiv(a, b) => list("=", &[a, b], out),
        Formula::Exists(vs, body) | Formula::Forall(vs, body) if vs.is_empty() => smt(body, out),
        Formula::Exists(vs, body) | Formula::Forall(vs, body) => {
            out.push_str(if matches!(f, Formula::Exists(..)) { "(exists (" } else { "(forall (" });
            for (i, v) in vs.iter().enumerate() {
                if i > 0 {
                    out.push(' ');
                }
                let _ = write!(out, "({} Real)", smt_name(v.name()));
            }
            out.push_str(") ");
            smt(body, out);
            out.push(')');
        }
    }
}

/// A rational as an SMT-LIB real term: `3`, `(- 3)`, `(/ 3 4)`, `(- (/ 3 4))`.
fn smt_rat(c: &Rat) -> String {
    let a = c.abs();
    let body = if a.is_integer() { a.to_string() } else { format!("(/ {} {})", a.numer(), a.denom()) };
    if c.is_negative() {
        format!("(- {body})")
    } else {
        body
    }
}

fn smt_poly(p: &MPoly) -> String {
    let terms: Vec<String> = p
        .sorted_terms()
        .into_iter()
        .map(|(m, c)| {
            let mut factors = Vec::new();
            if !c.is_one() || m.is_one() {
                factors.push(smt_rat(c));
            }
            for (v, e) in sorted_pairs(m.pairs()) {
                factors.extend(std::iter::repeat(smt_name(v)).take(e as usize));
            }
            if factors.len() == 1 {
                factors.pop().expect("one factor")
            } else {
                format!("(* {})", factors.join(" "))
            }
        })
        .collect();
    match terms.len() {
        0 => "0".to_string(),
        1 => terms.into_iter().next().expect("one term"),
        _ => format!("(+ {})", terms.join(" ")),
    }
}

/// A variable name as an SMT-LIB symbol. A name that SMT-LIB reserves or that names a function
/// of the core or real-integer theories gets a `!` appended (`as` becomes `as!`): quoting would
/// not help (`|as|` is the symbol `as`), and no qeplan name contains a `!`.
fn smt_name(name: &str) -> String {
    const RESERVED: &[&str] = &[
        "_", "as", "let", "exists", "forall", "match", "par", "BINARY", "DECIMAL", "HEXADECIMAL", "NUMERAL",
        "STRING", "distinct", "ite", "xor", "abs", "div", "mod", "to_real", "to_int", "is_int",
    ];
    if RESERVED.contains(&name) {
        format!("{name}!")
    } else {
        name.to_string()
    }
}
