//! The polynomial grammar: text to expanded polynomials.
//!
//! ```text
//! poly    := term (('+' | '-') term)*
//! term    := signed (('*' | '/') signed)*          division only by a non-zero constant
//! signed  := ('+' | '-')* power                      so -x^2 is -(x^2)
//! power   := primary ['^' exponent]                  a second '^' is an error (x^2^3 is ambiguous)
//! primary := number | name | '(' poly ')'
//! exponent:= natural-number literal | '(' poly ')' evaluating to a natural number
//! number  := digits ['.' digits]                     0.75 is 3/4 exactly; 51/16 is a division
//! name    := [A-Za-z_][A-Za-z0-9_]*                  except the keywords ex all not and or true false
//! ```
//!
//! Tokens, positions and the cursor come from [`crate::syntax`], shared with the formula grammar
//! in [`crate::logic`], which reads the polynomial parts of its atoms through the crate-private
//! `polynomial` and `difference`.
//!
//! Every polynomial is expanded as it is parsed, under a [`Budget`]: products and powers go
//! through [`MPoly::mul_budgeted`] / [`MPoly::pow_budgeted`], and degrees and coefficient sizes
//! are checked *before* the work is done, so `(x+y+z)^10000` fails fast: a power is refused
//! before its first product when [`MPoly::pow_bounds`] shows that its terms, its coefficients or
//! the steps its products are charged pass what is allowed.
//!
//! # Limits
//! Those of the text ([`crate::syntax`]: length, nesting, digits of a literal, length of a name),
//! and on what is built:
//!
//! | constant | value | what |
//! |---|---|---|
//! | [`MAX_DEGREE`] | 10000 | an exponent, and the total degree of every intermediate polynomial |
//! | [`Rat::MAX_DIGITS`] | 10000 | digits of each numerator and denominator built |
//! | [`MPoly::MAX_TERMS`] | 200000 | terms of a product or power (for powers, bounded in advance) |
//!
//! Limiting the coefficients built to the literal limit keeps the round trip: every parsed
//! polynomial prints as literals the parser reads back.
//!
//! Errors are [`Error::Parse`] with a 1-based line and column (columns count Unicode scalar
//! values) and the byte span of the offending text, or [`Error::Budget`] when the step budget runs
//! out during expansion.

use super::{MPoly, Monomial, Var};
use crate::arith::Rat;
use crate::budget::{Budget, BudgetExceeded};
use crate::error::Error;
use crate::syntax::{shorten, Cursor, Token, TokenKind};
use std::collections::BTreeMap;

pub use crate::syntax::{snippet, MAX_DEPTH, MAX_INPUT_BYTES};

/// Largest exponent, and largest total degree of any polynomial built while parsing.
pub const MAX_DEGREE: u32 = 10_000;
/// Numerators and denominators of fewer bits than this have at most [`Rat::MAX_DIGITS`]
/// digits (`2^33219 < 10^10000`); a few bits more need a count of the digits.
const SAFE_BITS: u64 = 33_219;

/// Parse a whole string as one polynomial, expanding it.
///
/// Given source text in the polynomial grammar (module docs) and a step budget;
/// returns the expanded polynomial, such that its `Display` parses back to an equal polynomial.
///
/// # Errors
/// [`Error::Parse`] with line, column and span for text that is not a polynomial or passes a
/// limit (module docs); [`Error::Budget`] when the expansion runs out of steps.
///
/// # Example
/// ```
/// use qeplan::{poly::parse::parse_poly, Budget};
/// let p = parse_poly("(x + 1)^2 - 3/4*x", &Budget::default()).unwrap();
/// assert_eq!(p.to_string(), "x^2 + 5/4*x + 1");
/// ```
pub fn parse_poly(src: &str, budget: &Budget) -> Result<MPoly, Error> {
    let mut c = Cursor::new(src)?;
    if c.peek() == TokenKind::Eof {
        return Err(c.error_at_current("empty polynomial"));
    }
    let poly = polynomial(&mut c, budget)?;
    if c.peek() != TokenKind::Eof {
        let hint = c.peek().is_formula_only().then_some("a polynomial was expected here, not a formula");
        return Err(c.unexpected("an operator or the end of the polynomial", hint));
    }
    Ok(poly)
}

/// `poly` at the cursor, expanded under `budget`; the cursor ends after it.
pub(crate) fn polynomial(c: &mut Cursor<'_>, budget: &Budget) -> Result<MPoly, Error> {
    Grammar { c, budget }.polynomial()
}

/// `a - b` under the budget (the formula grammar moves everything to the left of a relation).
/// `first` is the token where the compared text starts (for the error span).
pub(crate) fn difference(c: &Cursor<'_>, budget: &Budget, a: &MPoly, b: &MPoly, first: usize) -> Result<MPoly, Error> {
    let size_error = |e| coefficient_error(c, e, first);
    let mut s = Sum::new(budget);
    s.add(a, false).map_err(size_error)?;
    s.add(b, true).map_err(size_error)?;
    Ok(s.finish())
}

/// The polynomial grammar at a cursor, expanding under a budget.
struct Grammar<'c, 'a> {
    c: &'c mut Cursor<'a>,
    budget: &'c Budget,
}

impl Grammar<'_, '_> {
    /// `poly := term (('+' | '-') term)*`, expanded.
    fn polynomial(&mut self) -> Result<MPoly, Error> {
        let first = self.term()?;
        if matches!(self.c.peek(), TokenKind::Plus | TokenKind::Minus) {
            self.sum_rest(first)
        } else {
            Ok(first)
        }
    }

    /// The rest of a sum after its first term, accumulated in place so that `a + b + c + ...`
    /// stays linear in the number of terms.
    #[inline(never)]
    fn sum_rest(&mut self, first: MPoly) -> Result<MPoly, Error> {
        let start = self.c.mark();
        let mut acc = Sum::new(self.budget);
        acc.add(&first, false).map_err(|e| coefficient_error(self.c, e, start))?;
        while matches!(self.c.peek(), TokenKind::Plus | TokenKind::Minus) {
            let negate = self.c.bump().kind == TokenKind::Minus;
            let t = self.term()?;
            acc.add_owned(t, negate).map_err(|e| coefficient_error(self.c, e, start))?;
        }
        Ok(acc.finish())
    }

    /// `term := signed (('*' | '/') signed)*`.
    fn term(&mut self) -> Result<MPoly, Error> {
        let first = self.c.mark();
        if self.is_simple_term() {
            return self.simple_term(first);
        }
        let f = self.signed()?;
        if matches!(self.c.peek(), TokenKind::Star | TokenKind::Slash) {
            self.term_rest(f, first)
        } else {
            Ok(f)
        }
    }

    /// Whether the term ahead is a product of signed numbers and of names raised to literal
    /// exponents, divided only by non-zero number literals (`-3/4*x^2*y`, `210*x^19`), within
    /// [`MAX_DEGREE`]: the shape of nearly every term written, which [`Grammar::simple_term`]
    /// builds as one term instead of one polynomial per factor. Anything else (a group, a power
    /// of a number, a chained or non-literal exponent, a division by zero, a degree too large) is
    /// left to the general rules, which report its errors; nothing is consumed here.
    fn is_simple_term(&self) -> bool {
        let c = &*self.c;
        let signs = |mut k: usize| {
            while matches!(c.peek_at(k), TokenKind::Plus | TokenKind::Minus) {
                k += 1;
            }
            k
        };
        let mut k = 0;
        let mut degree = 0u32;
        loop {
            // A factor.
            k = signs(k);
            match c.peek_at(k) {
                TokenKind::Number => {
                    k += 1;
                    if c.peek_at(k) == TokenKind::Caret {
                        return false;
                    }
                }
                TokenKind::Name => {
                    k += 1;
                    if c.peek_at(k) == TokenKind::Caret {
                        let Some(e) = (c.peek_at(k + 1) == TokenKind::Number).then(|| small_natural(c.text_at(k + 1))).flatten() else {
                            return false;
                        };
                        k += 2;
                        if c.peek_at(k) == TokenKind::Caret {
                            return false;
                        }
                        degree += e;
                    } else {
                        degree += 1;
                    }
                    if degree > MAX_DEGREE {
                        return false;
                    }
                }
                _ => return false,
            }
            // Divisions by number literals, then a product or the end of the term.
            loop {
                match c.peek_at(k) {
                    TokenKind::Star => {
                        k += 1;
                        break;
                    }
                    TokenKind::Slash => {
                        k = signs(k + 1);
                        if c.peek_at(k) != TokenKind::Number || is_zero_literal(c.text_at(k)) || c.peek_at(k + 1) == TokenKind::Caret {
                            return false;
                        }
                        k += 1;
                    }
                    _ => return true,
                }
            }
        }
    }

    /// The term [`Grammar::is_simple_term`] accepted, starting at token `first`: its coefficient
    /// multiplied and divided out literal by literal (each product charged before it is made,
    /// and checked against the coefficient limit as [`Grammar::multiply`] and
    /// [`Grammar::divide`] check theirs), its exponents added.
    #[inline(never)]
    fn simple_term(&mut self, first: usize) -> Result<MPoly, Error> {
        let mut coefficient = Rat::one();
        let mut negate = false;
        let mut pairs: Vec<(Var, u32)> = Vec::new();
        let mut divide = false;
        loop {
            while matches!(self.c.peek(), TokenKind::Plus | TokenKind::Minus) {
                negate ^= self.c.bump().kind == TokenKind::Minus;
            }
            let t = self.c.bump();
            let text = self.c.text(&t);
            if t.kind == TokenKind::Number {
                self.charge(text.len() as u64 / 16 + 1)?;
                let value = parse_rat(text);
                self.charge(rational_cost(bits(&coefficient) + bits(&value)))?;
                if divide {
                    coefficient /= value;
                } else {
                    coefficient *= value;
                }
                if !coefficient_fits(&coefficient) {
                    return Err(coefficient_error(self.c, SizeError::Coefficient, first));
                }
            } else {
                let v = Var::new(text);
                let e = if self.c.peek() == TokenKind::Caret {
                    self.c.bump();
                    let t = self.c.bump();
                    small_natural(self.c.text(&t)).expect("invariant: is_simple_term checked the exponent")
                } else {
                    1
                };
                self.charge(1)?;
                pairs.push((v, e));
            }
            match self.c.peek() {
                TokenKind::Star => divide = false,
                TokenKind::Slash => divide = true,
                _ => break,
            }
            self.c.bump();
        }
        if negate {
            coefficient = -coefficient;
        }
        Ok(MPoly::term(coefficient, Monomial::from_pairs(&pairs)))
    }

    /// The rest of a product after its first factor `acc`, which starts at token `first`.
    #[inline(never)]
    fn term_rest(&mut self, mut acc: MPoly, first: usize) -> Result<MPoly, Error> {
        loop {
            match self.c.peek() {
                TokenKind::Star => {
                    self.c.bump();
                    let f = self.signed()?;
                    acc = self.multiply(&acc, &f, first)?;
                }
                TokenKind::Slash => {
                    self.c.bump();
                    let at = self.c.mark();
                    let d = self.signed()?;
                    acc = self.divide(&acc, &d, first, at)?;
                }
                _ => return Ok(acc),
            }
        }
    }

    /// `p / d` for the divisor `d` parsed from token `at` on.
    #[inline(never)]
    fn divide(&self, p: &MPoly, d: &MPoly, first: usize, at: usize) -> Result<MPoly, Error> {
        let c = match d.as_constant() {
            Some(c) if c.is_zero() => {
                return Err(Error::parse("division by zero", self.c.span_from(at))
                    .with_hint("divide by a non-zero constant, or remove the division"))
            }
            Some(c) => c,
            None => {
                let span = self.c.span_from(at);
                return Err(Error::parse(
                    format!("division by a non-constant `{}`", shorten(self.c.text_of(&span))),
                    span,
                )
                .with_hint("only division by a non-zero constant is allowed; multiply out the denominator"));
            }
        };
        let k = Rat::one() / &c;
        self.charge(p.len() as u64 * rational_cost(bits(&k) + max_bits(p)))?;
        let q = p.scale(&k);
        self.check_coefficients(&q, first)?;
        Ok(q)
    }

    /// `signed := ('+' | '-')* power`, without recursion on the signs.
    fn signed(&mut self) -> Result<MPoly, Error> {
        let mut negate = false;
        while matches!(self.c.peek(), TokenKind::Plus | TokenKind::Minus) {
            negate ^= self.c.bump().kind == TokenKind::Minus;
        }
        let p = self.power()?;
        Ok(if negate { -p } else { p })
    }

    /// `power := primary ['^' exponent]`.
    fn power(&mut self) -> Result<MPoly, Error> {
        let first = self.c.mark();
        let base = self.primary()?;
        if self.c.peek() == TokenKind::Caret {
            self.c.bump();
            self.raise(base, first)
        } else {
            Ok(base)
        }
    }

    /// `base ^ exponent`, after the `^`, for a power starting at token `first`.
    #[inline(never)]
    fn raise(&mut self, base: MPoly, first: usize) -> Result<MPoly, Error> {
        let e = self.exponent()?;
        if self.c.peek() == TokenKind::Caret {
            return Err(self
                .c
                .error_at_current("chained `^` is ambiguous")
                .with_hint("write (x^2)^3 or x^(2^3)"));
        }
        let degree = u64::from(base.total_degree()) * u64::from(e);
        if degree > u64::from(MAX_DEGREE) {
            return Err(Error::parse(
                format!("degree {degree} is more than the limit of {MAX_DEGREE}"),
                self.c.span_from(first),
            ));
        }
        // Refuse before computing when the result is bound to be too large: exactly for one
        // term (c^e has at least e * (bits(c) - 1) bits), by `MPoly::pow_bounds` for more.
        let too_large = |bits: u64| {
            Error::parse(
                format!(
                    "coefficients too large: the power may need numbers of {} digits, more than the limit of {}",
                    (bits as f64 * std::f64::consts::LOG10_2).ceil(),
                    Rat::MAX_DIGITS
                ),
                self.c.span_from(first),
            )
        };
        if base.len() <= 1 {
            let c = base.terms().next().map_or_else(Rat::zero, |(_, c)| c.clone());
            let bits = c.numer().bit_len().max(c.denom().bit_len()) as u64;
            let least = bits.saturating_sub(1).saturating_mul(u64::from(e));
            if least > SAFE_BITS + 4 {
                return Err(too_large(least));
            }
            // pow_budgeted charges a single term's power by its coefficient's size.
            let p = base.pow_budgeted(e, self.budget)?;
            self.check_coefficients(&p, first)?;
            return Ok(p);
        }
        let b = base.pow_bounds(e);
        if b.bits > SAFE_BITS {
            return Err(too_large(b.bits));
        }
        if b.terms > MPoly::MAX_TERMS as f64 {
            return Err(Error::parse(
                format!("the power may have up to {:.0} terms, more than the limit of {}", b.terms, MPoly::MAX_TERMS),
                self.c.span_from(first),
            ));
        }
        if b.steps > self.budget.remaining() as f64 {
            return Err(Error::Budget(BudgetExceeded::new("polynomial power", self.budget.limit())));
        }
        // pow_budgeted charges every product as mul_budgeted does, so nothing more is charged
        // here; the coefficients are within the limit by the bound checked above.
        Ok(base.pow_budgeted(e, self.budget)?)
    }

    /// A natural-number literal or a parenthesised constant expression with a natural value.
    fn exponent(&mut self) -> Result<u32, Error> {
        let first = self.c.mark();
        let value = match self.c.peek() {
            TokenKind::Number => {
                let t = self.c.bump();
                self.literal_exponent(&t)?
            }
            TokenKind::LParen => {
                self.c.enter()?;
                self.c.bump();
                let p = self.polynomial()?;
                self.c.close(first, "`)` or an operator")?;
                self.c.leave();
                self.constant_exponent(&p, first)?
            }
            _ => return Err(self.bad_exponent()),
        };
        self.natural_exponent(&value, first)
    }

    fn literal_exponent(&self, t: &Token) -> Result<Rat, Error> {
        let text = self.c.text(t);
        if text.contains('.') {
            return Err(Error::parse(format!("exponent must be a natural number, found `{}`", shorten(text)), self.c.span(t))
                .with_hint("fractional powers are not polynomials"));
        }
        Ok(parse_rat(text))
    }

    fn constant_exponent(&self, p: &MPoly, first: usize) -> Result<Rat, Error> {
        p.as_constant().ok_or_else(|| {
            let span = self.c.span_from(first);
            Error::parse(
                format!("exponent must be a natural number, found the non-constant `{}`", shorten(self.c.text_of(&span))),
                span,
            )
        })
    }

    fn natural_exponent(&self, value: &Rat, first: usize) -> Result<u32, Error> {
        let span = self.c.span_from(first);
        if !value.is_integer() || value.is_negative() {
            return Err(Error::parse(format!("exponent must be a natural number, found {value}"), span));
        }
        match value.numer().to_i64() {
            Some(k) if k <= i64::from(MAX_DEGREE) => Ok(k as u32),
            _ => Err(Error::parse(format!("exponent {} is more than the limit of {MAX_DEGREE}", shorten(&value.to_string())), span)),
        }
    }

    #[cold]
    fn bad_exponent(&self) -> Error {
        match self.c.peek() {
            TokenKind::Minus => self
                .c
                .error_at_current("exponent must be a natural number, found `-`")
                .with_hint("negative powers are not polynomials"),
            TokenKind::Name => self
                .c
                .error_at_current(format!("exponent must be a natural number, found `{}`", shorten(self.c.current_text())))
                .with_hint("write a number like x^2, or a constant in parentheses like x^(2*3)"),
            _ => self.c.unexpected("an exponent (a natural number)", None),
        }
    }

    /// `primary := number | name | '(' poly ')'`.
    fn primary(&mut self) -> Result<MPoly, Error> {
        match self.c.peek() {
            TokenKind::Number => self.number(),
            TokenKind::Name => {
                let t = self.c.bump();
                Ok(MPoly::var(Var::new(self.c.text(&t))))
            }
            TokenKind::LParen => self.group(),
            _ => Err(self.not_a_polynomial()),
        }
    }

    #[inline(never)]
    fn number(&mut self) -> Result<MPoly, Error> {
        let t = self.c.bump();
        let text = self.c.text(&t);
        self.charge(text.len() as u64 / 16 + 1)?;
        Ok(MPoly::constant(parse_rat(text)))
    }

    /// `'(' poly ')'`.
    fn group(&mut self) -> Result<MPoly, Error> {
        let open = self.c.mark();
        self.c.enter()?;
        self.c.bump();
        if self.c.peek() == TokenKind::RParen {
            return Err(self.c.unexpected("a polynomial", Some("empty parentheses")));
        }
        let p = self.polynomial()?;
        self.c.close(open, "`)` or an operator")?;
        self.c.leave();
        Ok(p)
    }

    #[cold]
    fn not_a_polynomial(&self) -> Error {
        self.c.unexpected("a polynomial", self.c.reserved_word_hint().as_deref())
    }

    /// `a * b` under the budget, with the degree and coefficient size checked first.
    #[inline(never)]
    fn multiply(&self, a: &MPoly, b: &MPoly, first: usize) -> Result<MPoly, Error> {
        let degree = u64::from(a.total_degree()) + u64::from(b.total_degree());
        if degree > u64::from(MAX_DEGREE) {
            return Err(Error::parse(format!("degree {degree} is more than the limit of {MAX_DEGREE}"), self.c.span_from(first)));
        }
        // mul_budgeted charges the term products and the coefficient limbs.
        let p = a.mul_budgeted(b, self.budget)?;
        self.check_coefficients(&p, first)?;
        Ok(p)
    }

    fn check_coefficients(&self, p: &MPoly, first: usize) -> Result<(), Error> {
        if !p.terms().all(|(_, c)| coefficient_fits(c)) {
            return Err(coefficient_error(self.c, SizeError::Coefficient, first));
        }
        Ok(())
    }

    fn charge(&self, cost: u64) -> Result<(), Error> {
        Ok(self.budget.spend("parsing", cost)?)
    }
}

/// A natural-number literal of at most [`MAX_DEGREE`] written in digits only (`19`, `007`), as
/// the general rules read it; `None` for anything else (they report it).
fn small_natural(text: &str) -> Option<u32> {
    if text.is_empty() || text.len() > 9 || !text.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    text.parse::<u32>().ok().filter(|&e| e <= MAX_DEGREE)
}

/// Whether a number literal is zero (`0`, `0.00`).
fn is_zero_literal(text: &str) -> bool {
    text.bytes().all(|b| b == b'0' || b == b'.')
}

/// A literal the lexer has validated.
fn parse_rat(text: &str) -> Rat {
    Rat::parse(text).expect("invariant: the lexer only emits well-formed numbers")
}

/// Bits of a coefficient: numerator plus denominator.
fn bits(c: &Rat) -> u64 {
    c.numer().bit_len() as u64 + c.denom().bit_len() as u64
}

/// Whether the numerator and the denominator of `c` have at most [`Rat::MAX_DIGITS`] digits.
fn coefficient_fits(c: &Rat) -> bool {
    let (n, d) = (c.numer(), c.denom());
    let b = n.bit_len().max(d.bit_len()) as u64;
    if b <= SAFE_BITS {
        return true;
    }
    // 10^10000 has 33220 bits: only a few bit lengths need the digits counted.
    b <= SAFE_BITS + 4 && n.abs().to_string().len() <= Rat::MAX_DIGITS && d.to_string().len() <= Rat::MAX_DIGITS
}

fn max_bits(p: &MPoly) -> u64 {
    p.terms().map(|(_, c)| bits(c)).max().unwrap_or(0)
}

/// Steps for one rational addition or scaling whose operand or result has `bits` bits: at
/// least 1, growing with the square of the size for the gcd that keeps it in lowest terms.
fn rational_cost(bits: u64) -> u64 {
    let w = bits / 64 + 1;
    1 + w * w / 64
}

/// The error for a coefficient past [`Rat::MAX_DIGITS`] in the text from token `first` on.
fn coefficient_error(c: &Cursor<'_>, e: SizeError, first: usize) -> Error {
    match e {
        SizeError::Budget(b) => Error::Budget(b),
        SizeError::Coefficient => Error::parse(
            format!("coefficient too large: more than {} digits", Rat::MAX_DIGITS),
            c.span_from(first),
        ),
    }
}

enum SizeError {
    Budget(BudgetExceeded),
    Coefficient,
}

/// A running sum of polynomials, added term by term in place.
struct Sum<'b> {
    terms: BTreeMap<Monomial, Rat>,
    budget: &'b Budget,
}

impl<'b> Sum<'b> {
    fn new(budget: &'b Budget) -> Sum<'b> {
        Sum { terms: BTreeMap::new(), budget }
    }
    fn add(&mut self, p: &MPoly, negate: bool) -> Result<(), SizeError> {
        self.budget.spend("parsing", p.len() as u64 + 1).map_err(SizeError::Budget)?;
        for (m, c) in p.terms() {
            let c = if negate { -c } else { c.clone() };
            match self.terms.get_mut(m) {
                None => {
                    self.terms.insert(m.clone(), c);
                }
                Some(acc) => Self::accumulate(self.budget, acc, c)?,
            }
        }
        Ok(())
    }
    /// [`Sum::add`] of a polynomial no longer needed, its terms moved in.
    fn add_owned(&mut self, p: MPoly, negate: bool) -> Result<(), SizeError> {
        use std::collections::btree_map::Entry;
        self.budget.spend("parsing", p.len() as u64 + 1).map_err(SizeError::Budget)?;
        for (m, c) in p.into_terms() {
            let c = if negate { -c } else { c };
            match self.terms.entry(m) {
                Entry::Vacant(e) => {
                    e.insert(c);
                }
                Entry::Occupied(mut e) => Self::accumulate(self.budget, e.get_mut(), c)?,
            }
        }
        Ok(())
    }
    fn accumulate(budget: &Budget, acc: &mut Rat, c: Rat) -> Result<(), SizeError> {
        *acc += c;
        if !coefficient_fits(acc) {
            return Err(SizeError::Coefficient);
        }
        budget.spend("parsing", rational_cost(bits(acc))).map_err(SizeError::Budget)
    }
    fn finish(self) -> MPoly {
        MPoly::from_terms(self.terms.into_iter().map(|(m, c)| (c, m)))
    }
}
