//! The crate's error type.
//!
//! Every error names what is wrong, where (line and column for text, field path for JSON) and,
//! where one exists, how to fix it. Each variant has a stable snake_case [`Error::code`] used on
//! the wire (CLI `--json`, wasm, the page).

use crate::budget::BudgetExceeded;
use std::fmt;

/// A position in user text: 1-based line and column (columns count Unicode scalar values).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Span {
    pub line: u32,
    pub column: u32,
    /// 0-based byte offsets of the offending text, `start..end`.
    pub start: usize,
    pub end: usize,
}

/// What can go wrong.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// Text that does not parse.
    Parse { message: String, span: Span, hint: Option<String> },
    /// A well-formed input that is not acceptable (bad field value, limit exceeded, ...).
    Invalid { field: String, message: String, hint: Option<String> },
    /// A valid input that no method here handles yet.
    Unsupported { what: String, alternative: Option<String> },
    /// The cooperative budget ran out.
    Budget(BudgetExceeded),
    /// An error inside one field of a structured input (e.g. a region that does not parse:
    /// `field` is `obstacles[2].region` and the inner span is relative to that field's text).
    InField { field: String, inner: Box<Error> },
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// The stable wire code.
    pub fn code(&self) -> &'static str {
        match self {
            Error::Parse { .. } => "parse_error",
            Error::Invalid { .. } => "invalid_input",
            Error::Unsupported { .. } => "unsupported",
            Error::Budget(_) => "budget_exceeded",
            Error::InField { inner, .. } => inner.code(),
        }
    }

    pub fn parse(message: impl Into<String>, span: Span) -> Error {
        Error::Parse { message: message.into(), span, hint: None }
    }

    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Error {
        Error::Invalid { field: field.into(), message: message.into(), hint: None }
    }

    pub fn unsupported(what: impl Into<String>, alternative: Option<String>) -> Error {
        Error::Unsupported { what: what.into(), alternative }
    }

    /// Attach a hint (replaces an earlier one).
    pub fn with_hint(mut self, h: impl Into<String>) -> Error {
        match &mut self {
            Error::Parse { hint, .. } | Error::Invalid { hint, .. } => *hint = Some(h.into()),
            Error::Unsupported { alternative, .. } => *alternative = Some(h.into()),
            Error::Budget(_) => {}
            Error::InField { inner, .. } => {
                let i = std::mem::replace(inner.as_mut(), Error::unsupported("", None));
                **inner = i.with_hint(h);
            }
        }
        self
    }

    /// The hint, if any.
    pub fn hint(&self) -> Option<&str> {
        match self {
            Error::Parse { hint, .. } | Error::Invalid { hint, .. } => hint.as_deref(),
            Error::Unsupported { alternative, .. } => alternative.as_deref(),
            Error::Budget(_) => None,
            Error::InField { inner, .. } => inner.hint(),
        }
    }

    /// Place the error inside the named field of a structured input (e.g.
    /// `obstacles[2].region`): an `Invalid` error's field path is prefixed; a parse error keeps
    /// its span (relative to the field's text) and records the field.
    pub fn in_field(self, field: &str) -> Error {
        match self {
            Error::Invalid { field: f, message, hint } => Error::Invalid {
                field: if f.is_empty() { field.to_string() } else { format!("{field}.{f}") },
                message,
                hint,
            },
            Error::InField { field: f, inner } => Error::InField { field: format!("{field}.{f}"), inner },
            Error::Budget(b) => Error::Budget(b),
            other => Error::InField { field: field.to_string(), inner: Box::new(other) },
        }
    }

    /// The field path for errors inside a structured input.
    pub fn field(&self) -> Option<&str> {
        match self {
            Error::Invalid { field, .. } if !field.is_empty() => Some(field),
            Error::InField { field, .. } => Some(field),
            _ => None,
        }
    }

    /// The innermost error (through [`Error::InField`]).
    pub fn innermost(&self) -> &Error {
        match self {
            Error::InField { inner, .. } => inner.innermost(),
            other => other,
        }
    }
}

impl Error {
    /// The message without the hint: what is wrong and where (line and column for text, the
    /// field path for JSON). The wire carries this and [`Error::hint`] separately, so neither is
    /// said twice; [`Display`](fmt::Display) joins them as `message (hint: ...)`.
    pub fn message(&self) -> String {
        match self {
            Error::Parse { message, span, .. } => format!("{message} at line {}, column {}", span.line, span.column),
            Error::Invalid { field, message, .. } if field.is_empty() => message.clone(),
            Error::Invalid { field, message, .. } => format!("{field}: {message}"),
            Error::Unsupported { what, .. } => format!("unsupported: {what}"),
            Error::Budget(b) => b.to_string(),
            Error::InField { field, inner } => format!("{field}: {}", inner.message()),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Parse { message, span, hint } => {
                write!(f, "{message} at line {}, column {}", span.line, span.column)?;
                if let Some(h) = hint {
                    write!(f, " (hint: {h})")?;
                }
                Ok(())
            }
            Error::Invalid { field, message, hint } => {
                if field.is_empty() {
                    write!(f, "{message}")?;
                } else {
                    write!(f, "{field}: {message}")?;
                }
                if let Some(h) = hint {
                    write!(f, " (hint: {h})")?;
                }
                Ok(())
            }
            Error::Unsupported { what, alternative } => {
                write!(f, "unsupported: {what}")?;
                if let Some(a) = alternative {
                    write!(f, " ({a})")?;
                }
                Ok(())
            }
            Error::Budget(b) => write!(f, "{b}"),
            Error::InField { field, inner } => write!(f, "{field}: {inner}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<BudgetExceeded> for Error {
    fn from(b: BudgetExceeded) -> Error {
        Error::Budget(b)
    }
}
