//! The cursor: a position in the token list of one source text, the nesting depth, and the
//! errors both grammars report at a token (unexpected token, unbalanced parentheses, too deep).

use super::lexer::{lex, match_parentheses, Token, TokenKind, NO_PARTNER};
use super::{shorten, span_of, MAX_DEPTH, MAX_INPUT_BYTES};
use crate::error::{Error, Span};

/// A cursor over the tokens of one source text, with the nesting depth. The formula parser in
/// [`crate::logic`] drives it and hands it to [`crate::poly::parse`] for the polynomial parts.
pub(crate) struct Cursor<'a> {
    src: &'a str,
    toks: Vec<Token>,
    lex_error: Option<Error>,
    pos: usize,
    depth: usize,
}

impl<'a> Cursor<'a> {
    /// Tokenise `src` and match its parentheses.
    ///
    /// # Errors
    /// Input longer than [`MAX_INPUT_BYTES`] (lexical errors are reported later, in order).
    pub(crate) fn new(src: &'a str) -> Result<Cursor<'a>, Error> {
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
        Ok(Cursor { src, toks, lex_error, pos: 0, depth: 0 })
    }

    pub(crate) fn peek(&self) -> TokenKind {
        self.toks[self.pos].kind
    }
    /// The kind of the token `k` places ahead (the last token past the end).
    pub(crate) fn peek_at(&self, k: usize) -> TokenKind {
        self.toks[(self.pos + k).min(self.toks.len() - 1)].kind
    }
    /// The text of the token `k` places ahead (the last token past the end).
    pub(crate) fn text_at(&self, k: usize) -> &'a str {
        self.text(&self.toks[(self.pos + k).min(self.toks.len() - 1)])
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
    /// Index of the current token (to build spans with [`Cursor::span_from`]).
    pub(crate) fn mark(&self) -> usize {
        self.pos
    }
    /// Whether the current token is a `(` opening a formula group (see the module docs).
    pub(crate) fn at_formula_group(&self) -> bool {
        let t = &self.toks[self.pos];
        t.kind == TokenKind::LParen && t.formula_group
    }

    /// The text of `span` (a span of this source).
    pub(crate) fn text_of(&self, span: &Span) -> &'a str {
        &self.src[span.start..span.end]
    }

    /// For a reserved word where a name was expected: "`and` is a reserved word and cannot
    /// name a variable".
    pub(crate) fn reserved_word_hint(&self) -> Option<String> {
        self.peek()
            .is_keyword()
            .then(|| format!("`{}` is a reserved word and cannot name a variable", self.current_text()))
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
}
