//! The lexer: source text to tokens, with the lexical hints of the grammar.
//!
//! One token kind set serves both grammars: the polynomial grammar ([`crate::poly::parse`]) is
//! the subset without relations, connectives and quantifiers. The whole input is tokenised
//! first; a lexical error becomes a final [`TokenKind::Bad`] token, and the error is returned
//! beside the list, so errors are still reported left to right by the parser that reaches it.
//! [`match_parentheses`] then pairs the parentheses and marks formula groups in one linear pass.

use super::{shorten, span_of, MAX_NAME_LEN};
use crate::arith::{Rat, Rel};
use crate::error::Error;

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
    pub(crate) fn is_keyword(self) -> bool {
        use TokenKind::*;
        matches!(self, Ex | All | Not | And | Or | True | False)
    }
}

/// The reserved words and their tokens.
const KEYWORDS: [(&str, TokenKind); 7] = [
    ("and", TokenKind::And),
    ("or", TokenKind::Or),
    ("not", TokenKind::Not),
    ("ex", TokenKind::Ex),
    ("all", TokenKind::All),
    ("true", TokenKind::True),
    ("false", TokenKind::False),
];

/// The token of a reserved word, if `word` is one (case-sensitive: keywords are lowercase).
pub(crate) fn keyword(word: &str) -> Option<TokenKind> {
    KEYWORDS.iter().find(|(k, _)| *k == word).map(|&(_, t)| t)
}

/// The keyword a name is one edit away from (a letter added, dropped, changed, or two
/// neighbours swapped), for a "did you mean" hint: `andd` -> `and`, `nto` -> `not`. Names of
/// one or two letters are left alone unless the keyword is longer (`an` -> `and`), so `ox`
/// stays a variable.
pub(crate) fn keyword_near(name: &str) -> Option<&'static str> {
    let n = name.to_ascii_lowercase();
    if keyword(&n).is_some() {
        return None;
    }
    KEYWORDS
        .iter()
        .map(|&(k, _)| k)
        .find(|k| n.len() >= 2 && (n.len() >= 3 || k.len() > n.len()) && one_edit(n.as_bytes(), k.as_bytes()))
}

/// The hint for a name that reads as a variable but looks like a keyword: a keyword in
/// capitals (`AND`), or one edit away from one (`andd`).
pub(crate) fn keyword_hint(name: &str) -> Option<String> {
    let lower = name.to_ascii_lowercase();
    if lower != name && keyword(&lower).is_some() {
        return Some(format!("keywords are lowercase: {lower}"));
    }
    did_you_mean(name)
}

/// "did you mean `and`? `andd` is read as a variable name", for a name one edit away from a
/// keyword ([`keyword_near`]).
pub(crate) fn did_you_mean(name: &str) -> Option<String> {
    keyword_near(name).map(|k| format!("did you mean `{k}`? `{name}` is read as a variable name"))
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
pub(super) const NO_PARTNER: u32 = u32::MAX;

/// A token: its kind and byte range. Line and column are computed only when an error needs
/// them, which keeps a token at 16 bytes for a megabyte of input.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Token {
    pub(crate) kind: TokenKind,
    pub(super) start: u32,
    pub(super) end: u32,
    /// For a parenthesis, the index of its partner, else [`NO_PARTNER`].
    pub(super) partner: u32,
    /// For `(`: the group holds a relation, connective or quantifier at its own level.
    pub(super) formula_group: bool,
}

struct Lexer<'a> {
    src: &'a str,
    pos: usize,
    toks: Vec<Token>,
}

/// Tokenise `src` (at most [`MAX_INPUT_BYTES`] long). On a lexical error the token list ends
/// with a `Bad` token and the error is returned beside it.
pub(super) fn lex(src: &str) -> (Vec<Token>, Option<Error>) {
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
        if text.len() > MAX_NAME_LEN {
            return Err(self.error(
                format!("name `{}` is longer than {} characters", shorten(text), MAX_NAME_LEN),
                start,
                self.pos,
                None,
            ));
        }
        let kind = keyword(text).unwrap_or(TokenKind::Name);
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

/// Match parentheses and mark formula groups, in one pass with an explicit stack.
pub(super) fn match_parentheses(toks: &mut [Token]) {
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
