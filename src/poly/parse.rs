//! Lexer and parser for polynomial expressions in the qeplan grammar.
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
//! The lexer is shared with the formula parser in [`crate::logic`], which adds the relations and
//! connectives on top of the crate-private `Parser::polynomial`. The whole input is tokenised
//! first; a lexical error becomes a final `Bad` token, so errors are still reported left to right.
//! A linear pre-pass matches parentheses and marks each group that contains a relation,
//! connective or quantifier at its own level (or a child group that does); the formula parser uses
//! that mark to tell `(x > 0) and ...` from `(x + 1)^2 > 0` without backtracking.
//!
//! Every polynomial is expanded as it is parsed, under a [`Budget`]: products and powers go
//! through [`MPoly::mul_budgeted`] / [`MPoly::pow_budgeted`], and degrees and coefficient sizes
//! are checked *before* the work is done, so `(x+y+z)^10000` fails fast.
//!
//! # Limits
//! | constant | value | what |
//! |---|---|---|
//! | [`MAX_INPUT_BYTES`] | 1 MiB | length of the source text |
//! | [`MAX_DEPTH`] | 200 | nesting of parentheses, `not`, quantifiers and `==>` |
//! | [`MAX_DEGREE`] | 10000 | an exponent, and the total degree of every intermediate polynomial |
//! | [`Rat::MAX_DIGITS`] | 10000 | digits of a literal, and of each numerator and denominator built |
//! | [`MPoly::MAX_TERMS`] | 200000 | terms of a product or power (for powers, bounded in advance) |
//! | [`Var::MAX_NAME_LEN`] | 64 | bytes of a name |
//!
//! Limiting the coefficients built to the literal limit keeps the round trip: every parsed
//! polynomial prints as literals the parser reads back. Expansion also spends the [`Budget`]:
//! products and powers are charged by [`MPoly::mul_budgeted`]'s cost model (term products and
//! coefficient limbs, see [`crate::budget`]); a power whose estimated work exceeds what is left
//! is refused before its first product.
//!
//! Errors are [`Error::Parse`] with a 1-based line and column (columns count Unicode scalar
//! values) and the byte span of the offending text, or [`Error::Budget`] when the step budget runs
//! out during expansion.

use super::{MPoly, Monomial, Var};
use crate::arith::{Rat, Rel};
use crate::budget::{Budget, BudgetExceeded};
use crate::error::{Error, Span};
use std::collections::BTreeMap;

/// Longest accepted source text, in bytes.
pub const MAX_INPUT_BYTES: usize = 1 << 20;
/// Deepest accepted nesting of parentheses, `not`, quantifiers and implications (combined).
pub const MAX_DEPTH: usize = 200;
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
    let mut p = Parser::new(src, budget)?;
    if p.peek() == TokenKind::Eof {
        return Err(p.error_at_current("empty polynomial"));
    }
    let poly = p.polynomial()?;
    if p.peek() != TokenKind::Eof {
        let hint = p.peek().is_formula_only().then_some("a polynomial was expected here, not a formula");
        return Err(p.unexpected("an operator or the end of the polynomial", hint));
    }
    Ok(poly)
}

/// Two lines locating `span` in `src`: the source line and a caret line under the offending text.
///
/// ```
/// use qeplan::{poly::parse::{parse_poly, snippet}, Budget, Error};
/// let src = "x +* 1";
/// let Err(Error::Parse { span, .. }) = parse_poly(src, &Budget::default()) else { panic!() };
/// assert_eq!(snippet(src, &span), "x +* 1\n   ^");
/// ```
pub fn snippet(src: &str, span: &Span) -> String {
    let mut start = span.start.min(src.len());
    while !src.is_char_boundary(start) {
        start -= 1;
    }
    let line_start = src[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = src[start..].find('\n').map_or(src.len(), |i| start + i);
    let line = src[line_start..line_end].trim_end_matches('\r');
    let pad: String = src[line_start..start].chars().map(|c| if c == '\t' { '\t' } else { ' ' }).collect();
    let mut end = span.end.clamp(start, line_end);
    while !src.is_char_boundary(end) {
        end -= 1;
    }
    let width = src[start..end].chars().count().max(1);
    format!("{line}\n{pad}{}", "^".repeat(width))
}

// ---------------------------------------------------------------------------------------------
// Tokens

/// The kinds of token of the formula grammar (the polynomial grammar is a subset).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum TokenKind {
    Number,
    Name,
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    LParen,
    RParen,
    Comma,
    Colon,
    Rel(Rel),
    Implies,
    Equiv,
    Ex,
    All,
    Not,
    And,
    Or,
    True,
    False,
    Eof,
    /// A lexical error; the error itself is kept in the parser. Always the last token.
    Bad,
}

impl TokenKind {
    /// Tokens that occur in formulas but never in a polynomial.
    pub(crate) fn is_formula_only(self) -> bool {
        use TokenKind::*;
        matches!(self, Rel(_) | Implies | Equiv | Ex | All | Not | And | Or | True | False | Colon)
    }
    fn is_keyword(self) -> bool {
        use TokenKind::*;
        matches!(self, Ex | All | Not | And | Or | True | False)
    }
}

/// The keyword a name is one edit away from (a letter added, dropped, changed, or two
/// neighbours swapped), for a "did you mean" hint: `andd` -> `and`, `nto` -> `not`. Names of
/// one or two letters are left alone unless the keyword is longer (`an` -> `and`), so `ox`
/// stays a variable.
pub(crate) fn keyword_near(name: &str) -> Option<&'static str> {
    const KEYWORDS: [&str; 7] = ["and", "or", "not", "ex", "all", "true", "false"];
    let n = name.to_ascii_lowercase();
    if KEYWORDS.contains(&n.as_str()) {
        return None;
    }
    KEYWORDS.into_iter().find(|k| n.len() >= 2 && (n.len() >= 3 || k.len() > n.len()) && one_edit(n.as_bytes(), k.as_bytes()))
}

/// Whether `a` and `b` differ by exactly one insertion, deletion, substitution or swap of
/// neighbours (optimal string alignment distance 1).
fn one_edit(a: &[u8], b: &[u8]) -> bool {
    let (la, lb) = (a.len(), b.len());
    if la.abs_diff(lb) > 1 || a == b {
        return false;
    }
    let p = a.iter().zip(b).take_while(|(x, y)| x == y).count();
    let (ra, rb) = (&a[p..], &b[p..]);
    match la.cmp(&lb) {
        std::cmp::Ordering::Equal => {
            ra[1..] == rb[1..] || (ra.len() >= 2 && ra[0] == rb[1] && ra[1] == rb[0] && ra[2..] == rb[2..])
        }
        std::cmp::Ordering::Greater => ra[1..] == *rb,
        std::cmp::Ordering::Less => *ra == rb[1..],
    }
}

/// Sentinel for "no matching parenthesis".
const NO_PARTNER: u32 = u32::MAX;

/// A token: its kind and byte range. Line and column are computed only when an error needs
/// them, which keeps a token at 16 bytes for a megabyte of input.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Token {
    pub(crate) kind: TokenKind,
    start: u32,
    end: u32,
    /// For a parenthesis, the index of its partner, else [`NO_PARTNER`].
    partner: u32,
    /// For `(`: the group holds a relation, connective or quantifier at its own level.
    formula_group: bool,
}

/// The span of `start..end` in `src`, with 1-based line and column.
pub(crate) fn span_of(src: &str, start: usize, end: usize) -> Span {
    let before = &src[..start];
    let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    Span { line: line as u32, column: column as u32, start, end }
}

struct Lexer<'a> {
    src: &'a str,
    pos: usize,
    toks: Vec<Token>,
}

/// Tokenise `src` (at most [`MAX_INPUT_BYTES`] long). On a lexical error the token list ends
/// with a `Bad` token and the error is returned beside it.
fn lex(src: &str) -> (Vec<Token>, Option<Error>) {
    let mut lx = Lexer { src, pos: 0, toks: Vec::new() };
    loop {
        match lx.next_token() {
            Ok(TokenKind::Eof) => return (lx.toks, None),
            Ok(_) => {}
            Err(e) => {
                let (start, end) = match &e {
                    Error::Parse { span, .. } => (span.start, span.end),
                    _ => (lx.pos, lx.pos),
                };
                lx.push(TokenKind::Bad, start, end);
                return (lx.toks, Some(e));
            }
        }
    }
}

impl Lexer<'_> {
    fn push(&mut self, kind: TokenKind, start: usize, end: usize) {
        self.toks.push(Token { kind, start: start as u32, end: end as u32, partner: NO_PARTNER, formula_group: false });
    }
    fn byte(&self, at: usize) -> u8 {
        self.src.as_bytes().get(at).copied().unwrap_or(0)
    }
    fn error(&self, message: String, start: usize, end: usize, hint: Option<&str>) -> Error {
        let e = Error::parse(message, span_of(self.src, start, end));
        match hint {
            Some(h) => e.with_hint(h),
            None => e,
        }
    }

    /// Lex one token, push it and return its kind.
    fn next_token(&mut self) -> Result<TokenKind, Error> {
        // Whitespace, including non-ASCII spaces.
        while let Some(c) = self.src[self.pos..].chars().next() {
            // A byte-order mark is skipped like white space.
            if !c.is_whitespace() && c != '\u{feff}' {
                break;
            }
            self.pos += c.len_utf8();
        }
        let start = self.pos;
        let Some(c) = self.src[start..].chars().next() else {
            self.push(TokenKind::Eof, start, start);
            return Ok(TokenKind::Eof);
        };
        use TokenKind as T;
        let next = self.byte(start + 1);
        let (kind, len) = match c {
            '0'..='9' | '.' => return self.number(start),
            'A'..='Z' | 'a'..='z' | '_' => return self.name(start),
            '+' => (T::Plus, 1),
            '-' => (T::Minus, 1),
            '*' if next == b'*' => {
                return Err(self.error("unknown operator `**`".into(), start, start + 2, Some("use ^ for powers: x^2")))
            }
            '*' => (T::Star, 1),
            '/' if next == b'\\' => {
                return Err(self.error("unknown operator `/\\`".into(), start, start + 2, Some("use and")))
            }
            '/' if next == b'=' => {
                return Err(self.error("unknown operator `/=`".into(), start, start + 2, Some("use <> or != for `not equal`")))
            }
            '/' => (T::Slash, 1),
            '^' => (T::Caret, 1),
            '(' => (T::LParen, 1),
            ')' => (T::RParen, 1),
            ',' => (T::Comma, 1),
            ':' => (T::Colon, 1),
            '=' => {
                let rest = &self.src[start..];
                if rest.starts_with("==>") {
                    (T::Implies, 3)
                } else if rest.starts_with("==") {
                    return Err(self.error("unknown operator `==`".into(), start, start + 2, Some("use = for equality")));
                } else if rest.starts_with("=>") {
                    return Err(self.error("unknown operator `=>`".into(), start, start + 2, Some("use ==> for implication (or >= for `greater or equal`)")));
                } else if rest.starts_with("=<") {
                    return Err(self.error("unknown operator `=<`".into(), start, start + 2, Some("use <=")));
                } else {
                    (T::Rel(Rel::Eq), 1)
                }
            }
            '<' => {
                let rest = &self.src[start..];
                if rest.starts_with("<==>") {
                    (T::Equiv, 4)
                } else if rest.starts_with("<=>") {
                    return Err(self.error("unknown operator `<=>`".into(), start, start + 3, Some("use <==> for equivalence")));
                } else if rest.starts_with("<==") {
                    return Err(self.error("unknown operator `<==`".into(), start, start + 3, Some("use ==> with the sides swapped")));
                } else if rest.starts_with("<=") {
                    (T::Rel(Rel::Le), 2)
                } else if rest.starts_with("<>") {
                    (T::Rel(Rel::Ne), 2)
                } else {
                    (T::Rel(Rel::Lt), 1)
                }
            }
            '>' if next == b'=' => (T::Rel(Rel::Ge), 2),
            '>' => (T::Rel(Rel::Gt), 1),
            '!' if next == b'=' => (T::Rel(Rel::Ne), 2),
            '!' => return Err(self.error("unknown operator `!`".into(), start, start + 1, Some("use not"))),
            '&' => {
                let n = if next == b'&' { 2 } else { 1 };
                return Err(self.error(format!("unknown operator `{}`", &self.src[start..start + n]), start, start + n, Some("use and")));
            }
            '|' => {
                let n = if next == b'|' { 2 } else { 1 };
                return Err(self.error(format!("unknown operator `{}`", &self.src[start..start + n]), start, start + n, Some("use or")));
            }
            '\\' if next == b'/' => {
                return Err(self.error("unknown operator `\\/`".into(), start, start + 2, Some("use or")))
            }
            '~' => return Err(self.error("unknown operator `~`".into(), start, start + 1, Some("use not"))),
            '[' | ']' | '{' | '}' => {
                return Err(self.error(format!("unexpected `{c}`"), start, start + 1, Some("use ( and ) for grouping")))
            }
            _ => {
                let end = start + c.len_utf8();
                let hint = unicode_hint(c);
                let message = if c.is_control() {
                    format!("unexpected control character U+{:04X}", c as u32)
                } else if c.is_ascii() {
                    format!("unexpected character `{c}`")
                } else {
                    format!("unexpected character `{c}` (U+{:04X})", c as u32)
                };
                return Err(self.error(message, start, end, hint));
            }
        };
        self.pos = start + len;
        self.push(kind, start, self.pos);
        Ok(kind)
    }

    fn digits(&mut self) -> usize {
        let from = self.pos;
        while self.byte(self.pos).is_ascii_digit() {
            self.pos += 1;
        }
        self.pos - from
    }

    /// `digits ['.' digits]`, at most [`Rat::MAX_DIGITS`] digits.
    fn number(&mut self, start: usize) -> Result<TokenKind, Error> {
        let whole = self.digits();
        let mut count = whole;
        if self.byte(self.pos) == b'.' {
            if whole == 0 && !self.byte(self.pos + 1).is_ascii_digit() {
                return Err(self.error("unexpected character `.`".into(), start, start + 1, None));
            }
            self.pos += 1;
            let frac = self.digits();
            count += frac;
            let text = &self.src[start..self.pos];
            let hint = if whole == 0 {
                Some(format!("write 0{text}"))
            } else if frac == 0 {
                Some(format!("digits must follow the decimal point: write {} or {text}0", &text[..text.len() - 1]))
            } else {
                None
            };
            if let Some(hint) = hint {
                return Err(self.error(format!("malformed number `{}`", shorten(text)), start, self.pos, Some(&hint)));
            }
        }
        if count > Rat::MAX_DIGITS {
            return Err(self.error(
                format!("number has {count} digits, more than the limit of {}", Rat::MAX_DIGITS),
                start,
                self.pos,
                None,
            ));
        }
        self.push(TokenKind::Number, start, self.pos);
        Ok(TokenKind::Number)
    }

    /// `[A-Za-z_][A-Za-z0-9_]*`; keywords become their own tokens.
    fn name(&mut self, start: usize) -> Result<TokenKind, Error> {
        while matches!(self.byte(self.pos), b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'_') {
            self.pos += 1;
        }
        let text = &self.src[start..self.pos];
        if text.len() > Var::MAX_NAME_LEN {
            return Err(self.error(
                format!("name `{}` is longer than {} characters", shorten(text), Var::MAX_NAME_LEN),
                start,
                self.pos,
                None,
            ));
        }
        let kind = match text {
            "ex" => TokenKind::Ex,
            "all" => TokenKind::All,
            "not" => TokenKind::Not,
            "and" => TokenKind::And,
            "or" => TokenKind::Or,
            "true" => TokenKind::True,
            "false" => TokenKind::False,
            _ => TokenKind::Name,
        };
        self.push(kind, start, self.pos);
        Ok(kind)
    }
}

/// A suggestion for a non-ASCII character that has an ASCII spelling in the grammar.
fn unicode_hint(c: char) -> Option<&'static str> {
    Some(match c {
        '≤' | '⩽' => "use <=",
        '≥' | '⩾' => "use >=",
        '≠' => "use <> or !=",
        '∧' => "use and",
        '∨' => "use or",
        '¬' => "use not",
        '∃' => "use ex, as in `ex x: x^2 = 2`",
        '∀' => "use all, as in `all x: x^2 >= 0`",
        '→' | '⇒' | '⟹' => "use ==>",
        '↔' | '⇔' | '⟺' => "use <==>",
        '−' | '–' | '—' => "use the ASCII minus sign -",
        '×' | '·' | '⋅' | '∙' => "use *",
        '÷' => "use /",
        '²' => "use ^2",
        '³' => "use ^3",
        _ if c.is_alphabetic() => "names use only ASCII letters, digits and _",
        _ => return None,
    })
}

/// At most 24 characters of `s`, with an ellipsis when cut.
fn shorten(s: &str) -> String {
    match s.char_indices().nth(24) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s.to_string(),
    }
}

// ---------------------------------------------------------------------------------------------
// The parser

/// A cursor over the tokens of one source text, with the nesting depth and the budget.
/// The formula parser in [`crate::logic`] drives it and calls [`Parser::polynomial`] for the
/// polynomial parts.
pub(crate) struct Parser<'a> {
    src: &'a str,
    toks: Vec<Token>,
    lex_error: Option<Error>,
    pos: usize,
    depth: usize,
    budget: &'a Budget,
}

impl<'a> Parser<'a> {
    /// Tokenise `src` and match its parentheses.
    ///
    /// # Errors
    /// Input longer than [`MAX_INPUT_BYTES`] (lexical errors are reported later, in order).
    pub(crate) fn new(src: &'a str, budget: &'a Budget) -> Result<Parser<'a>, Error> {
        if src.len() > MAX_INPUT_BYTES {
            let mut at = MAX_INPUT_BYTES;
            while !src.is_char_boundary(at) {
                at -= 1;
            }
            return Err(Error::parse(
                format!("input is {} bytes long, more than the limit of {MAX_INPUT_BYTES} bytes", src.len()),
                span_of(src, at, src.len()),
            )
            .with_hint("split the input into smaller pieces"));
        }
        let (mut toks, lex_error) = lex(src);
        match_parentheses(&mut toks);
        Ok(Parser { src, toks, lex_error, pos: 0, depth: 0, budget })
    }

    pub(crate) fn peek(&self) -> TokenKind {
        self.toks[self.pos].kind
    }
    /// The kind of the token `k` places ahead (the last token past the end).
    pub(crate) fn peek_at(&self, k: usize) -> TokenKind {
        self.toks[(self.pos + k).min(self.toks.len() - 1)].kind
    }
    pub(crate) fn bump(&mut self) -> Token {
        let t = self.toks[self.pos];
        if self.pos + 1 < self.toks.len() {
            self.pos += 1;
        }
        t
    }
    /// The token before the current one.
    pub(crate) fn previous(&self) -> Option<Token> {
        self.pos.checked_sub(1).map(|i| self.toks[i])
    }
    /// Whether the current token starts right where the previous one ends (no space between).
    pub(crate) fn touches_previous(&self) -> bool {
        self.previous().is_some_and(|t| t.end == self.toks[self.pos].start)
    }
    pub(crate) fn text(&self, t: &Token) -> &'a str {
        &self.src[t.start as usize..t.end as usize]
    }
    /// The text of the current token.
    pub(crate) fn current_text(&self) -> &'a str {
        self.text(&self.toks[self.pos])
    }
    pub(crate) fn span(&self, t: &Token) -> Span {
        span_of(self.src, t.start as usize, t.end as usize)
    }
    /// The span from the start of token `first` to the end of the last consumed token.
    pub(crate) fn span_from(&self, first: usize) -> Span {
        let last = self.pos.saturating_sub(1).max(first);
        span_of(self.src, self.toks[first].start as usize, self.toks[last].end as usize)
    }
    /// Index of the current token (to build spans with [`Parser::span_from`]).
    pub(crate) fn mark(&self) -> usize {
        self.pos
    }
    /// Whether the current token is a `(` opening a formula group (see the module docs).
    pub(crate) fn at_formula_group(&self) -> bool {
        let t = &self.toks[self.pos];
        t.kind == TokenKind::LParen && t.formula_group
    }

    /// An error at the current token with `message`.
    pub(crate) fn error_at_current(&self, message: impl Into<String>) -> Error {
        Error::parse(message, self.span(&self.toks[self.pos]))
    }

    /// "unexpected X; expected `expected`" at the current token, or the lexical error if the
    /// current token is the bad one. A hint about unbalanced parentheses is added for a `)`
    /// without a partner.
    pub(crate) fn unexpected(&self, expected: &str, hint: Option<&str>) -> Error {
        let t = &self.toks[self.pos];
        if t.kind == TokenKind::Bad {
            if let Some(e) = &self.lex_error {
                return e.clone();
            }
        }
        let what = if t.kind == TokenKind::Eof { "end of input".to_string() } else { format!("`{}`", shorten(self.text(t))) };
        let e = self.error_at_current(format!("unexpected {what}; expected {expected}"));
        let hint = match t.kind {
            TokenKind::RParen if t.partner == NO_PARTNER => {
                Some("unbalanced parentheses: this `)` has no matching `(`".to_string())
            }
            _ => hint.map(str::to_string),
        };
        match hint {
            Some(h) => e.with_hint(h),
            None => e,
        }
    }

    /// Consume the `)` closing the `(` at token index `open`.
    pub(crate) fn close(&mut self, open: usize, expected: &str) -> Result<(), Error> {
        if self.peek() == TokenKind::RParen {
            self.bump();
            return Ok(());
        }
        let hint = (self.toks[open].partner == NO_PARTNER).then(|| {
            let s = self.span(&self.toks[open]);
            format!("unbalanced parentheses: `(` at line {}, column {} is never closed", s.line, s.column)
        });
        Err(self.unexpected(expected, hint.as_deref()))
    }

    /// Enter one level of nesting at the current token.
    ///
    /// # Errors
    /// More than [`MAX_DEPTH`] levels.
    pub(crate) fn enter(&mut self) -> Result<(), Error> {
        if self.depth >= MAX_DEPTH {
            return Err(self
                .error_at_current(format!("nested too deeply: more than {MAX_DEPTH} levels of parentheses, `not`, quantifiers or `==>`"))
                .with_hint("remove redundant parentheses or split the input"));
        }
        self.depth += 1;
        Ok(())
    }
    pub(crate) fn leave(&mut self) {
        debug_assert!(self.depth > 0, "invariant: leave without enter");
        self.depth -= 1;
    }
    /// Leave `n` levels at once.
    pub(crate) fn leave_n(&mut self, n: usize) {
        debug_assert!(self.depth >= n, "invariant: leave without enter");
        self.depth -= n;
    }

    // -- polynomials ---------------------------------------------------------------------------

    /// `poly := term (('+' | '-') term)*`, expanded.
    pub(crate) fn polynomial(&mut self) -> Result<MPoly, Error> {
        let first = self.term()?;
        if matches!(self.peek(), TokenKind::Plus | TokenKind::Minus) {
            self.sum_rest(first)
        } else {
            Ok(first)
        }
    }

    /// The rest of a sum after its first term, accumulated in place so that `a + b + c + ...`
    /// stays linear in the number of terms.
    #[inline(never)]
    fn sum_rest(&mut self, first: MPoly) -> Result<MPoly, Error> {
        let start = self.mark();
        let mut acc = Sum::new(self.budget);
        acc.add(&first, false).map_err(|e| self.coefficient_error(e, start))?;
        while matches!(self.peek(), TokenKind::Plus | TokenKind::Minus) {
            let negate = self.bump().kind == TokenKind::Minus;
            let t = self.term()?;
            acc.add(&t, negate).map_err(|e| self.coefficient_error(e, start))?;
        }
        Ok(acc.finish())
    }

    fn coefficient_error(&self, e: SizeError, first: usize) -> Error {
        match e {
            SizeError::Budget(b) => Error::Budget(b),
            SizeError::Coefficient => Error::parse(
                format!("coefficient too large: more than {} digits", Rat::MAX_DIGITS),
                self.span_from(first),
            ),
        }
    }

    /// `term := signed (('*' | '/') signed)*`.
    fn term(&mut self) -> Result<MPoly, Error> {
        let first = self.mark();
        let f = self.signed()?;
        if matches!(self.peek(), TokenKind::Star | TokenKind::Slash) {
            self.term_rest(f, first)
        } else {
            Ok(f)
        }
    }

    /// The rest of a product after its first factor `acc`, which starts at token `first`.
    #[inline(never)]
    fn term_rest(&mut self, mut acc: MPoly, first: usize) -> Result<MPoly, Error> {
        loop {
            match self.peek() {
                TokenKind::Star => {
                    self.bump();
                    let f = self.signed()?;
                    acc = self.multiply(&acc, &f, first)?;
                }
                TokenKind::Slash => {
                    self.bump();
                    let at = self.mark();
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
                return Err(Error::parse("division by zero", self.span_from(at))
                    .with_hint("the divisor is the constant polynomial 0"))
            }
            Some(c) => c,
            None => {
                let span = self.span_from(at);
                return Err(Error::parse(
                    format!("division by a non-constant `{}`", shorten(&self.src[span.start..span.end])),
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
        while matches!(self.peek(), TokenKind::Plus | TokenKind::Minus) {
            negate ^= self.bump().kind == TokenKind::Minus;
        }
        let p = self.power()?;
        Ok(if negate { -p } else { p })
    }

    /// `power := primary ['^' exponent]`.
    fn power(&mut self) -> Result<MPoly, Error> {
        let first = self.mark();
        let base = self.primary()?;
        if self.peek() == TokenKind::Caret {
            self.bump();
            self.raise(base, first)
        } else {
            Ok(base)
        }
    }

    /// `base ^ exponent`, after the `^`, for a power starting at token `first`.
    #[inline(never)]
    fn raise(&mut self, base: MPoly, first: usize) -> Result<MPoly, Error> {
        let e = self.exponent()?;
        if self.peek() == TokenKind::Caret {
            return Err(self
                .error_at_current("chained `^` is ambiguous")
                .with_hint("write (x^2)^3 or x^(2^3)"));
        }
        let degree = u64::from(base.total_degree()) * u64::from(e);
        if degree > u64::from(MAX_DEGREE) {
            return Err(Error::parse(
                format!("degree {degree} is more than the limit of {MAX_DEGREE}"),
                self.span_from(first),
            ));
        }
        // Refuse before computing when the result is bound to be too large: exactly for one
        // term (c^e has at least e * (bits(c) - 1) bits), by the bounds of `coefficient_growth`
        // and `power_bounds` for more.
        let too_large = |bits: u64| {
            Error::parse(
                format!(
                    "coefficients too large: the power may need numbers of {} digits, more than the limit of {}",
                    (bits as f64 * std::f64::consts::LOG10_2).ceil(),
                    Rat::MAX_DIGITS
                ),
                self.span_from(first),
            )
        };
        if base.len() <= 1 {
            let c = base.terms().next().map_or_else(Rat::zero, |(_, c)| c.clone());
            let bits = c.numer().bit_len().max(c.denom().bit_len()) as u64;
            let least = bits.saturating_sub(1).saturating_mul(u64::from(e));
            if least > SAFE_BITS + 4 {
                return Err(too_large(least));
            }
            self.charge(rational_cost(bits.saturating_mul(u64::from(e))))?;
            let p = base.pow_budgeted(e, self.budget)?;
            self.check_coefficients(&p, first)?;
            return Ok(p);
        }
        let growth = coefficient_growth(&base);
        let bits = growth.saturating_mul(u64::from(e));
        if bits > SAFE_BITS {
            return Err(too_large(bits));
        }
        let b = power_bounds(&base, e, growth);
        if b.terms > MPoly::MAX_TERMS as f64 {
            return Err(Error::parse(
                format!("the power may have up to {:.0} terms, more than the limit of {}", b.terms, MPoly::MAX_TERMS),
                self.span_from(first),
            ));
        }
        if b.work > self.budget.remaining() as f64 {
            let limit = self.budget.spent() + self.budget.remaining();
            return Err(Error::Budget(BudgetExceeded::new("polynomial power", limit)));
        }
        // pow_budgeted charges every product by its term count and coefficient limbs (at least
        // `b.work`, the estimate checked above), so nothing more is charged here.
        Ok(base.pow_budgeted(e, self.budget)?)
    }

    /// A natural-number literal or a parenthesised constant expression with a natural value.
    fn exponent(&mut self) -> Result<u32, Error> {
        let first = self.mark();
        let value = match self.peek() {
            TokenKind::Number => {
                let t = self.bump();
                self.literal_exponent(&t)?
            }
            TokenKind::LParen => {
                self.enter()?;
                self.bump();
                let p = self.polynomial()?;
                self.close(first, "`)` or an operator")?;
                self.leave();
                self.constant_exponent(&p, first)?
            }
            _ => return Err(self.bad_exponent()),
        };
        self.natural_exponent(&value, first)
    }

    fn literal_exponent(&self, t: &Token) -> Result<Rat, Error> {
        let text = self.text(t);
        if text.contains('.') {
            return Err(Error::parse(format!("exponent must be a natural number, found `{}`", shorten(text)), self.span(t))
                .with_hint("fractional powers are not polynomials"));
        }
        Ok(parse_rat(text))
    }

    fn constant_exponent(&self, p: &MPoly, first: usize) -> Result<Rat, Error> {
        p.as_constant().ok_or_else(|| {
            let span = self.span_from(first);
            Error::parse(
                format!("exponent must be a natural number, found the non-constant `{}`", shorten(&self.src[span.start..span.end])),
                span,
            )
        })
    }

    fn natural_exponent(&self, value: &Rat, first: usize) -> Result<u32, Error> {
        let span = self.span_from(first);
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
        match self.peek() {
            TokenKind::Minus => self
                .error_at_current("exponent must be a natural number, found `-`")
                .with_hint("negative powers are not polynomials"),
            TokenKind::Name => self
                .error_at_current(format!("exponent must be a natural number, found `{}`", shorten(self.current_text())))
                .with_hint("write a number like x^2, or a constant in parentheses like x^(2*3)"),
            _ => self.unexpected("an exponent (a natural number)", None),
        }
    }

    /// `primary := number | name | '(' poly ')'`.
    fn primary(&mut self) -> Result<MPoly, Error> {
        match self.peek() {
            TokenKind::Number => self.number(),
            TokenKind::Name => {
                let t = self.bump();
                Ok(MPoly::var(Var::new(self.text(&t))))
            }
            TokenKind::LParen => self.group(),
            _ => Err(self.not_a_polynomial()),
        }
    }

    #[inline(never)]
    fn number(&mut self) -> Result<MPoly, Error> {
        let t = self.bump();
        let text = self.text(&t);
        self.charge(text.len() as u64 / 16 + 1)?;
        Ok(MPoly::constant(parse_rat(text)))
    }

    /// `'(' poly ')'`.
    fn group(&mut self) -> Result<MPoly, Error> {
        let open = self.mark();
        self.enter()?;
        self.bump();
        if self.peek() == TokenKind::RParen {
            return Err(self.unexpected("a polynomial", Some("empty parentheses")));
        }
        let p = self.polynomial()?;
        self.close(open, "`)` or an operator")?;
        self.leave();
        Ok(p)
    }

    #[cold]
    fn not_a_polynomial(&self) -> Error {
        if self.peek().is_keyword() {
            let hint = format!("`{}` is a reserved word and cannot name a variable", self.current_text());
            self.unexpected("a polynomial", Some(&hint))
        } else {
            self.unexpected("a polynomial", None)
        }
    }

    /// `a * b` under the budget, with the degree and coefficient size checked first.
    #[inline(never)]
    fn multiply(&self, a: &MPoly, b: &MPoly, first: usize) -> Result<MPoly, Error> {
        let degree = u64::from(a.total_degree()) + u64::from(b.total_degree());
        if degree > u64::from(MAX_DEGREE) {
            return Err(Error::parse(format!("degree {degree} is more than the limit of {MAX_DEGREE}"), self.span_from(first)));
        }
        // mul_budgeted charges the term products and the coefficient limbs.
        let p = a.mul_budgeted(b, self.budget)?;
        self.check_coefficients(&p, first)?;
        Ok(p)
    }

    fn check_coefficients(&self, p: &MPoly, first: usize) -> Result<(), Error> {
        if !p.terms().all(|(_, c)| coefficient_fits(c)) {
            return Err(self.coefficient_error(SizeError::Coefficient, first));
        }
        Ok(())
    }

    fn charge(&self, cost: u64) -> Result<(), Error> {
        Ok(self.budget.spend("parsing", cost)?)
    }

    /// `a - b` under the budget (used by the formula parser to move everything to the left).
    /// `first` is the token where the compared text starts (for the error span).
    pub(crate) fn difference(&self, a: &MPoly, b: &MPoly, first: usize) -> Result<MPoly, Error> {
        let mut s = Sum::new(self.budget);
        s.add(a, false).map_err(|e| self.coefficient_error(e, first))?;
        s.add(b, true).map_err(|e| self.coefficient_error(e, first))?;
        Ok(s.finish())
    }
}

/// Match parentheses and mark formula groups, in one pass with an explicit stack.
fn match_parentheses(toks: &mut [Token]) {
    // (index of the `(`, whether its group holds formula syntax)
    let mut stack: Vec<(usize, bool)> = Vec::new();
    for i in 0..toks.len() {
        let kind = toks[i].kind;
        match kind {
            TokenKind::LParen => stack.push((i, false)),
            TokenKind::RParen => {
                if let Some((open, formula)) = stack.pop() {
                    toks[open].partner = i as u32;
                    toks[i].partner = open as u32;
                    toks[open].formula_group = formula;
                    if let Some(top) = stack.last_mut() {
                        top.1 |= formula;
                    }
                }
            }
            k if k.is_formula_only() => {
                if let Some(top) = stack.last_mut() {
                    top.1 = true;
                }
            }
            _ => {}
        }
    }
    // Unclosed groups: classify by what they hold up to the end.
    while let Some((open, formula)) = stack.pop() {
        toks[open].formula_group = formula;
        if let Some(top) = stack.last_mut() {
            top.1 |= formula;
        }
    }
}

/// An upper bound on the number of terms of `p^k`: the least of the number of multisets of `k`
/// terms, of monomials of total degree at most `k * deg p`, and of monomials with each degree at
/// most `k` times that of `p`.
fn term_bound(p: &MPoly, k: u32) -> f64 {
    if k == 0 {
        return 1.0;
    }
    // C(a + b, b) by a product of min(a, b) factors, saturating far above any limit.
    let binomial = |a: f64, b: f64| {
        let (a, b) = if a < b { (b, a) } else { (a, b) };
        let mut c = 1.0f64;
        let mut i = 1.0;
        while i <= b && c < 1e30 {
            c = c * (a + i) / i;
            i += 1.0;
        }
        c
    };
    let k = f64::from(k);
    let vars = p.vars();
    let multisets = binomial(p.len() as f64 - 1.0, k);
    let dense = binomial(vars.len() as f64, k * f64::from(p.total_degree()));
    let boxed = vars.iter().fold(1.0f64, |acc, &v| (acc * (k * f64::from(p.degree_in(v)) + 1.0)).min(1e30));
    multisets.min(dense).min(boxed)
}

/// Upper bounds for computing `p^e` by repeated squaring, as [`MPoly::pow_budgeted`] does.
struct PowerBounds {
    /// Terms of the result.
    terms: f64,
    /// Term products.
    products: f64,
    /// Work: term products weighted by [`product_cost`] of their coefficient sizes.
    work: f64,
}

fn power_bounds(p: &MPoly, e: u32, growth: u64) -> PowerBounds {
    let words = |k: u32| (u64::from(k) * growth / 64 + 1) as f64;
    let rational = has_fractions(p);
    let mut b = PowerBounds { terms: term_bound(p, e), products: 0.0, work: 0.0 };
    let (mut result, mut base, mut rest) = (0u32, 1u32, e);
    let step = |j: u32, k: u32, b: &mut PowerBounds| {
        let n = term_bound(p, j) * term_bound(p, k);
        b.products += n;
        b.work += n * product_cost(words(j), words(k), rational);
    };
    while rest > 0 {
        if rest & 1 == 1 {
            if result > 0 {
                step(result, base, &mut b);
            }
            result += base;
        }
        rest >>= 1;
        if rest > 0 {
            step(base, base, &mut b);
            base *= 2;
        }
    }
    b
}

/// A lower estimate of the steps [`MPoly::mul_budgeted`] charges for one product of terms whose
/// coefficients have `wa` and `wb` machine words (it charges two steps per term product plus
/// `wa * wb / 8`), used to refuse a power before its first product. Measured: integer
/// coefficients add little until they are hundreds of words long; rational ones pay for the
/// gcds that keep them in lowest terms.
fn product_cost(wa: f64, wb: f64, rational: bool) -> f64 {
    let w = wa + wb;
    1.0 + w * w / if rational { 64.0 } else { 2048.0 }
}

fn has_fractions(p: &MPoly) -> bool {
    p.terms().any(|(_, c)| !c.is_integer())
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

/// Bits per unit of exponent that bound the coefficients of a power of `p`: a coefficient of
/// `p^e` is `N / D` with `D | lcm(d)^e` and `|N / D| <= (terms * max |n|)^e`, so its size is at
/// most `e * (log terms + log max |n| + 2 log lcm(d))`, and `lcm(d) <= prod d`. Units count 0.
fn coefficient_growth(p: &MPoly) -> u64 {
    let nb = |n: &crate::arith::Int| if n.abs().is_one() { 0 } else { n.bit_len() as u64 };
    let num = p.terms().map(|(_, c)| nb(&c.numer())).max().unwrap_or(0);
    let den: u64 = p.terms().map(|(_, c)| nb(&c.denom())).sum();
    let terms = if p.len() > 1 { 64 - u64::from((p.len() as u64).leading_zeros()) } else { 0 };
    num + 2 * den + terms
}

/// Steps for one rational addition or scaling whose operand or result has `bits` bits: at
/// least 1, growing with the square of the size for the gcd that keeps it in lowest terms
/// (the same scale as [`product_cost`]).
fn rational_cost(bits: u64) -> u64 {
    let w = bits / 64 + 1;
    1 + w * w / 64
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
                Some(acc) => {
                    *acc += c;
                    if !coefficient_fits(acc) {
                        return Err(SizeError::Coefficient);
                    }
                    self.budget.spend("parsing", rational_cost(bits(acc))).map_err(SizeError::Budget)?;
                }
            }
        }
        Ok(())
    }
    fn finish(self) -> MPoly {
        MPoly::from_terms(self.terms.into_iter().map(|(m, c)| (c, m)))
    }
}
