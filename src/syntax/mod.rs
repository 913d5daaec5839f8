//! The text layer shared by the polynomial and formula grammars: one lexer, one cursor, the
//! positions they report and the limits they enforce.
//!
//! ```text
//! src --lexer::lex--> tokens --match_parentheses--> Cursor --> poly::parse (polynomials)
//!                                                          \-> logic::parse (formulas)
//! ```
//!
//! The lexer knows every token of the formula grammar; the polynomial grammar is the subset
//! without relations, connectives, quantifiers and `:`. A linear pre-pass matches parentheses
//! and marks each group that contains a relation, connective or quantifier at its own level
//! (or a child group that does); the formula grammar uses that mark to tell `(x > 0) and ...`
//! from `(x + 1)^2 > 0` without backtracking.
//!
//! Positions are byte offsets in the tokens; a [`Span`] with 1-based line and column (columns
//! count Unicode scalar values) is computed only when an error needs it.
//!
//! # Limits
//! | constant | value | what |
//! |---|---|---|
//! | [`MAX_INPUT_BYTES`] | 1 MiB | length of the source text |
//! | [`MAX_DEPTH`] | 200 | nesting of parentheses, `not`, quantifiers and `==>` |
//! | [`Rat::MAX_DIGITS`] | 10000 | digits of a number literal |
//! | [`MAX_NAME_LEN`] | 64 | bytes of a name |
//!
//! The grammars add their own limits on what they build (degrees, terms, coefficient sizes:
//! [`crate::poly::parse`]).

mod cursor;
mod lexer;

pub(crate) use cursor::Cursor;
pub(crate) use lexer::{did_you_mean, keyword_hint, Token, TokenKind};

use crate::error::Span;
#[cfg(doc)]
use crate::arith::Rat;

/// Longest accepted source text, in bytes.
pub const MAX_INPUT_BYTES: usize = 1 << 20;
/// Deepest accepted nesting of parentheses, `not`, quantifiers and implications (combined).
pub const MAX_DEPTH: usize = 200;
/// Longest accepted name, in bytes (names are ASCII identifiers).
pub const MAX_NAME_LEN: usize = 64;

/// The span of `start..end` in `src`, with 1-based line and column.
pub(crate) fn span_of(src: &str, start: usize, end: usize) -> Span {
    let before = &src[..start];
    let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    Span { line: line as u32, column: column as u32, start, end }
}

/// Two lines locating `span` in `src`: the source line and a caret line under the offending text.
///
/// ```
/// use qeplan::{poly::parse::parse_poly, syntax::snippet, Budget, Error};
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

/// At most 24 characters of `s`, with an ellipsis when cut (for quoting user text in a message).
pub(crate) fn shorten(s: &str) -> String {
    match s.char_indices().nth(24) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s.to_string(),
    }
}
