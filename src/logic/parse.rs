//! The formula parser: recursive descent over the tokens of [`crate::poly::parse`].
//!
//! Recursion happens only where the tree nests (parentheses, quantifier bodies), and every such
//! step first passes [`Parser::enter`], which refuses more than [`MAX_DEPTH`] levels; runs of
//! `not` and chains of `==>` are read in loops and count towards the same limit. So a formula
//! nested ten thousand deep fails at level 201 with a parse error, never with a stack overflow.
//!
//! [`MAX_DEPTH`]: crate::poly::parse::MAX_DEPTH

use super::{Atom, Formula};
use crate::budget::Budget;
use crate::error::Error;
use crate::poly::parse::{Parser, TokenKind};
use crate::poly::Var;

// Binding strengths of the binary connectives, weakest first.
const EQUIV: u8 = 1;
const IMPLIES: u8 = 2;
const OR: u8 = 3;
const AND: u8 = 4;

/// What may follow a complete formula.
const CONNECTIVES: &str = "`and`, `or`, `==>`, `<==>` or the end of the formula";
/// What may follow a complete formula inside parentheses.
const IN_GROUP: &str = "`)`, `and`, `or`, `==>` or `<==>`";

/// Parse a formula in the qeplan grammar (module docs of [`crate::logic`]).
///
/// Given source text and a step budget for expanding its polynomials; returns the formula with
/// every atom as `poly rel 0`, such that `parse_formula(&f.to_string())` gives back `f`.
///
/// # Errors
/// [`Error::Parse`] with 1-based line and column, byte span, a message naming the offending
/// token and often a hint; [`Error::Budget`] when expanding a polynomial runs out of steps.
/// The limits are those of [`crate::poly::parse`].
///
/// # Example
/// ```
/// use qeplan::{logic::parse_formula, Budget};
/// let f = parse_formula("x > 0 and ex y: y^2 = x", &Budget::default()).unwrap();
/// assert_eq!(f.to_string(), "x > 0 and ex y: y^2 - x = 0");
/// let e = parse_formula("x ** 2 > 0", &Budget::default()).unwrap_err();
/// assert_eq!(e.to_string(), "unknown operator `**` at line 1, column 3 (hint: use ^ for powers: x^2)");
/// ```
pub fn parse_formula(src: &str, budget: &Budget) -> Result<Formula, Error> {
    let mut p = FormulaParser { p: Parser::new(src, budget)? };
    if p.p.peek() == TokenKind::Eof {
        return Err(p.p.error_at_current("empty formula"));
    }
    let f = p.formula()?;
    if p.p.peek() != TokenKind::Eof {
        let hint = p.juxtaposition_hint();
        return Err(p.p.unexpected(CONNECTIVES, hint.as_deref()));
    }
    Ok(f)
}

struct FormulaParser<'a> {
    p: Parser<'a>,
}

impl FormulaParser<'_> {
    /// A whole formula: `equiv`.
    fn formula(&mut self) -> Result<Formula, Error> {
        self.connectives(EQUIV)
    }

    /// The binary connectives, weakest first: `equiv := implies ['<==>' implies]`,
    /// `implies := disj ['==>' implies]`, `disj := conj ('or' conj)*`,
    /// `conj := unary ('and' unary)*`, reading only those at least as strong as `min`.
    ///
    /// One function for all four levels keeps the recursion per nesting level to two or three
    /// frames (`unary`, this, and for a later disjunct this again).
    fn connectives(&mut self, min: u8) -> Result<Formula, Error> {
        let (f, chain) = self.unary()?;
        self.connectives_after(f, chain, min)
    }

    /// [`Self::connectives`] after its first operand `f` (a relation chain if `chain`). Kept
    /// apart so that the frames on the path into nested parentheses stay small.
    #[inline(never)]
    fn connectives_after(&mut self, mut f: Formula, chain: bool, min: u8) -> Result<Formula, Error> {
        // Step 1: conj. The conjuncts of a chain `a < b < c` are spliced in.
        if self.p.peek() == TokenKind::And {
            let mut items = Vec::new();
            push_conjunct(&mut items, f, chain);
            while self.p.peek() == TokenKind::And {
                self.p.bump();
                let (g, chain) = self.unary()?;
                push_conjunct(&mut items, g, chain);
            }
            f = Formula::And(items);
        }
        // Step 2: disj.
        if min > OR {
            return Ok(f);
        }
        if self.p.peek() == TokenKind::Or {
            let mut items = vec![f];
            while self.p.peek() == TokenKind::Or {
                self.p.bump();
                items.push(self.connectives(AND)?);
            }
            f = Formula::Or(items);
        }
        // Step 3: implies, right associative: read as a list and folded from the right; each
        // `==>` nests the tree one level deeper.
        if min > IMPLIES {
            return Ok(f);
        }
        if self.p.peek() == TokenKind::Implies {
            let mut parts = vec![f];
            while self.p.peek() == TokenKind::Implies {
                self.p.enter()?;
                self.p.bump();
                parts.push(self.connectives(OR)?);
            }
            self.p.leave_n(parts.len() - 1);
            f = parts.pop().expect("invariant: at least one operand");
            while let Some(a) = parts.pop() {
                f = Formula::Implies(Box::new(a), Box::new(f));
            }
        }
        // Step 4: equiv, not associative.
        if min > EQUIV || self.p.peek() != TokenKind::Equiv {
            return Ok(f);
        }
        self.p.bump();
        let rhs = self.connectives(IMPLIES)?;
        if self.p.peek() == TokenKind::Equiv {
            return Err(self.chained_equivalence());
        }
        Ok(Formula::Equiv(Box::new(f), Box::new(rhs)))
    }

    #[cold]
    fn chained_equivalence(&self) -> Error {
        self.p.error_at_current("chained `<==>` is ambiguous").with_hint("add parentheses: (a <==> b) <==> c")
    }

    /// `unary := 'not' unary | 'true' | 'false' | '(' formula ')' | quantifier | atom`.
    /// Returns the formula and whether it is a relation chain (an `And` of its atoms).
    fn unary(&mut self) -> Result<(Formula, bool), Error> {
        // A run of `not` is read in a loop, each one level deeper.
        let mut nots = 0;
        while self.p.peek() == TokenKind::Not {
            self.p.enter()?;
            self.p.bump();
            nots += 1;
        }
        let operand = self.operand()?;
        Ok(self.negate(operand, nots))
    }

    fn negate(&mut self, (mut f, chain): (Formula, bool), nots: usize) -> (Formula, bool) {
        self.p.leave_n(nots);
        for _ in 0..nots {
            f = Formula::Not(Box::new(f));
        }
        (f, chain && nots == 0)
    }

    /// The operand of a unary, after any `not`.
    fn operand(&mut self) -> Result<(Formula, bool), Error> {
        match self.p.peek() {
            TokenKind::True | TokenKind::False => {
                let t = self.p.bump();
                Ok((if t.kind == TokenKind::True { Formula::True } else { Formula::False }, false))
            }
            TokenKind::Ex | TokenKind::All => Ok((self.quantifier()?, false)),
            TokenKind::LParen if self.p.at_formula_group() => Ok((self.group()?, false)),
            TokenKind::Number | TokenKind::Name | TokenKind::LParen | TokenKind::Plus | TokenKind::Minus => self.atom(),
            _ => Err(self.not_a_formula()),
        }
    }

    /// `'(' formula ')'`.
    fn group(&mut self) -> Result<Formula, Error> {
        let open = self.p.mark();
        self.p.enter()?;
        self.p.bump();
        let f = self.connectives(EQUIV)?;
        self.p.close(open, IN_GROUP)?;
        self.p.leave();
        Ok(f)
    }

    /// `('ex' | 'all') name (',' name)* ':' formula`.
    fn quantifier(&mut self) -> Result<Formula, Error> {
        self.p.enter()?;
        let q = self.p.bump();
        let vars = self.quantified_vars(self.p.text(&q))?;
        let body = Box::new(self.formula()?);
        self.p.leave();
        Ok(if q.kind == TokenKind::Ex { Formula::Exists(vars, body) } else { Formula::Forall(vars, body) })
    }

    /// `name (',' name)* ':'` after the quantifier `word`.
    #[inline(never)]
    fn quantified_vars(&mut self, word: &str) -> Result<Vec<Var>, Error> {
        let mut vars: Vec<Var> = Vec::new();
        loop {
            if self.p.peek() != TokenKind::Name {
                return Err(self.not_a_variable(word));
            }
            let t = self.p.bump();
            let v = Var::new(self.p.text(&t));
            if vars.contains(&v) {
                return Err(Error::parse(format!("variable `{v}` appears twice after `{word}`"), self.p.span(&t))
                    .with_hint(format!("drop the second `{v}`, or rename it if another variable was meant")));
            }
            vars.push(v);
            if self.p.peek() != TokenKind::Comma {
                break;
            }
            self.p.bump();
        }
        if self.p.peek() != TokenKind::Colon {
            let hint = format!("write `{word} x, y: ...`");
            return Err(self.p.unexpected("`,` or `:` after the quantified variables", Some(&hint)));
        }
        self.p.bump();
        Ok(vars)
    }

    #[cold]
    fn not_a_variable(&self, word: &str) -> Error {
        use TokenKind::*;
        let hint = match self.p.peek() {
            Colon => format!("name the quantified variables: `{word} x: ...`"),
            Ex | All | Not | And | Or | True | False => {
                format!("`{}` is a reserved word and cannot name a variable", self.p.current_text())
            }
            _ => format!("write `{word} x, y: ...`"),
        };
        self.p.unexpected(&format!("a variable name after `{word}`"), Some(&hint))
    }

    /// `atom := poly rel poly (rel poly)*`; a chain becomes the `And` of its links.
    #[inline(never)]
    fn atom(&mut self) -> Result<(Formula, bool), Error> {
        let word = self.p.current_text();
        if self.p.peek() == TokenKind::Name && matches!(word, "exists" | "forall") && self.p.peek_at(1) == TokenKind::Name {
            let short = if word == "exists" { "ex" } else { "all" };
            return Err(self
                .p
                .error_at_current(format!("`{word}` is not a keyword"))
                .with_hint(format!("write `{short} x: ...`")));
        }
        let first = self.p.mark();
        let mut lhs = self.p.polynomial()?;
        let TokenKind::Rel(_) = self.p.peek() else {
            let hint = self.juxtaposition_hint().or_else(|| {
                (self.p.peek() == TokenKind::Eof && first == 0)
                    .then(|| "a formula compares polynomials, as in x^2 + y^2 <= 1".to_string())
            });
            return Err(self.p.unexpected("a relation (=, <>, <, <=, >, >=)", hint.as_deref()));
        };
        let mut atoms = Vec::new();
        while let TokenKind::Rel(rel) = self.p.peek() {
            self.p.bump();
            let rhs = self.p.polynomial()?;
            let poly = self.p.difference(&lhs, &rhs, first)?;
            atoms.push(Formula::Atom(Atom { poly, rel }));
            lhs = rhs;
        }
        Ok(if atoms.len() == 1 { (atoms.pop().expect("one atom"), false) } else { (Formula::And(atoms), true) })
    }

    #[cold]
    fn not_a_formula(&self) -> Error {
        self.p.unexpected("a formula", None)
    }

    /// A hint for two operands side by side (`2x`, `x y`, `1e5`), if that is what the current
    /// token follows.
    fn juxtaposition_hint(&self) -> Option<String> {
        let cur = self.p.peek();
        let prev = self.p.previous()?;
        let operand_end = matches!(prev.kind, TokenKind::Number | TokenKind::Name | TokenKind::RParen);
        if !operand_end || !matches!(cur, TokenKind::Number | TokenKind::Name | TokenKind::LParen) {
            return None;
        }
        let text = self.p.current_text();
        let lower = text.to_ascii_lowercase();
        if cur == TokenKind::Name && matches!(lower.as_str(), "ex" | "all" | "not" | "and" | "or" | "true" | "false") {
            return Some(format!("keywords are lowercase: {lower}"));
        }
        // A misspelt keyword reads as a name: say which keyword it is near.
        if cur == TokenKind::Name {
            if let Some(k) = crate::poly::parse::keyword_near(text) {
                return Some(format!("did you mean `{k}`? `{text}` is read as a variable name"));
            }
        }
        if prev.kind == TokenKind::Name {
            let before = self.p.text(&prev);
            if let Some(k) = crate::poly::parse::keyword_near(before) {
                return Some(format!("did you mean `{k}`? `{before}` is read as a variable name"));
            }
        }
        let touching = self.p.touches_previous();
        if prev.kind == TokenKind::Number
            && touching
            && text.len() > 1
            && text.starts_with(['e', 'E'])
            && text[1..].bytes().all(|b| b.is_ascii_digit())
        {
            return Some(format!("scientific notation is not supported: write 10^{} as a power", &text[1..]));
        }
        Some(format!("write `*` for products, as in {}*{}", self.p.text(&prev), text))
    }
}

fn push_conjunct(items: &mut Vec<Formula>, f: Formula, chain: bool) {
    match f {
        Formula::And(inner) if chain => items.extend(inner),
        f => items.push(f),
    }
}
