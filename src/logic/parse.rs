//! The formula grammar: recursive descent over the tokens of [`crate::syntax`], with the
//! polynomial parts of atoms read by [`crate::poly::parse`].
//!
//! Recursion happens only where the tree nests (parentheses, quantifier bodies), and every such
//! step first passes [`Cursor::enter`], which refuses more than [`MAX_DEPTH`] levels; runs of
//! `not` and chains of `==>` are read in loops and count towards the same limit. So a formula
//! nested ten thousand deep fails at level 201 with a parse error, never with a stack overflow.
//!
//! [`MAX_DEPTH`]: crate::syntax::MAX_DEPTH

use super::{Atom, Formula};
use crate::budget::Budget;
use crate::error::Error;
use crate::poly::parse::{difference, polynomial};
use crate::poly::Var;
use crate::syntax::{did_you_mean, keyword_hint, Cursor, TokenKind};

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
/// The limits are those of [`crate::syntax`] and [`crate::poly::parse`].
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
    let mut p = FormulaParser { c: Cursor::new(src)?, budget };
    if p.c.peek() == TokenKind::Eof {
        return Err(p.c.error_at_current("empty formula"));
    }
    let f = p.formula()?;
    if p.c.peek() != TokenKind::Eof {
        let hint = p.juxtaposition_hint();
        return Err(p.c.unexpected(CONNECTIVES, hint.as_deref()));
    }
    Ok(f)
}

struct FormulaParser<'a> {
    c: Cursor<'a>,
    budget: &'a Budget,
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
        if self.c.peek() == TokenKind::And {
            let mut items = Vec::new();
            push_conjunct(&mut items, f, chain);
            while self.c.peek() == TokenKind::And {
                self.c.bump();
                let (g, chain) = self.unary()?;
                push_conjunct(&mut items, g, chain);
            }
            f = Formula::And(items);
        }
        // Step 2: disj.
        if min > OR {
            return Ok(f);
        }
        if self.c.peek() == TokenKind::Or {
            let mut items = vec![f];
            while self.c.peek() == TokenKind::Or {
                self.c.bump();
                items.push(self.connectives(AND)?);
            }
            f = Formula::Or(items);
        }
        // Step 3: implies, right associative: read as a list and folded from the right; each
        // `==>` nests the tree one level deeper.
        if min > IMPLIES {
            return Ok(f);
        }
        if self.c.peek() == TokenKind::Implies {
            let mut parts = vec![f];
            while self.c.peek() == TokenKind::Implies {
                self.c.enter()?;
                self.c.bump();
                parts.push(self.connectives(OR)?);
            }
            self.c.leave_n(parts.len() - 1);
            f = parts.pop().expect("invariant: at least one operand");
            while let Some(a) = parts.pop() {
                f = Formula::Implies(Box::new(a), Box::new(f));
            }
        }
        // Step 4: equiv, not associative.
        if min > EQUIV || self.c.peek() != TokenKind::Equiv {
            return Ok(f);
        }
        self.c.bump();
        let rhs = self.connectives(IMPLIES)?;
        if self.c.peek() == TokenKind::Equiv {
            return Err(self.chained_equivalence());
        }
        Ok(Formula::Equiv(Box::new(f), Box::new(rhs)))
    }

    #[cold]
    fn chained_equivalence(&self) -> Error {
        self.c.error_at_current("chained `<==>` is ambiguous").with_hint("add parentheses: (a <==> b) <==> c")
    }

    /// `unary := 'not' unary | 'true' | 'false' | '(' formula ')' | quantifier | atom`.
    /// Returns the formula and whether it is a relation chain (an `And` of its atoms).
    fn unary(&mut self) -> Result<(Formula, bool), Error> {
        // A run of `not` is read in a loop, each one level deeper.
        let mut nots = 0;
        while self.c.peek() == TokenKind::Not {
            self.c.enter()?;
            self.c.bump();
            nots += 1;
        }
        let operand = self.operand()?;
        Ok(self.negate(operand, nots))
    }

    fn negate(&mut self, (mut f, chain): (Formula, bool), nots: usize) -> (Formula, bool) {
        self.c.leave_n(nots);
        for _ in 0..nots {
            f = Formula::Not(Box::new(f));
        }
        (f, chain && nots == 0)
    }

    /// The operand of a unary, after any `not`.
    fn operand(&mut self) -> Result<(Formula, bool), Error> {
        match self.c.peek() {
            TokenKind::True | TokenKind::False => {
                let t = self.c.bump();
                Ok((if t.kind == TokenKind::True { Formula::True } else { Formula::False }, false))
            }
            TokenKind::Ex | TokenKind::All => Ok((self.quantifier()?, false)),
            TokenKind::LParen if self.c.at_formula_group() => Ok((self.group()?, false)),
            TokenKind::Number | TokenKind::Name | TokenKind::LParen | TokenKind::Plus | TokenKind::Minus => self.atom(),
            _ => Err(self.not_a_formula()),
        }
    }

    /// `'(' formula ')'`.
    fn group(&mut self) -> Result<Formula, Error> {
        let open = self.c.mark();
        self.c.enter()?;
        self.c.bump();
        let f = self.connectives(EQUIV)?;
        self.c.close(open, IN_GROUP)?;
        self.c.leave();
        Ok(f)
    }

    /// `('ex' | 'all') name (',' name)* ':' formula`.
    fn quantifier(&mut self) -> Result<Formula, Error> {
        self.c.enter()?;
        let q = self.c.bump();
        let vars = self.quantified_vars(self.c.text(&q))?;
        let body = Box::new(self.formula()?);
        self.c.leave();
        Ok(if q.kind == TokenKind::Ex { Formula::Exists(vars, body) } else { Formula::Forall(vars, body) })
    }

    /// `name (',' name)* ':'` after the quantifier `word`.
    #[inline(never)]
    fn quantified_vars(&mut self, word: &str) -> Result<Vec<Var>, Error> {
        let mut vars: Vec<Var> = Vec::new();
        loop {
            if self.c.peek() != TokenKind::Name {
                return Err(self.not_a_variable(word));
            }
            let t = self.c.bump();
            let v = Var::new(self.c.text(&t));
            if vars.contains(&v) {
                return Err(Error::parse(format!("variable `{v}` appears twice after `{word}`"), self.c.span(&t))
                    .with_hint(format!("drop the second `{v}`, or rename it if another variable was meant")));
            }
            vars.push(v);
            if self.c.peek() != TokenKind::Comma {
                break;
            }
            self.c.bump();
        }
        if self.c.peek() != TokenKind::Colon {
            let hint = format!("write `{word} x, y: ...`");
            return Err(self.c.unexpected("`,` or `:` after the quantified variables", Some(&hint)));
        }
        self.c.bump();
        Ok(vars)
    }

    #[cold]
    fn not_a_variable(&self, word: &str) -> Error {
        let hint = match self.c.peek() {
            TokenKind::Colon => format!("name the quantified variables: `{word} x: ...`"),
            _ => self.c.reserved_word_hint().unwrap_or_else(|| format!("write `{word} x, y: ...`")),
        };
        self.c.unexpected(&format!("a variable name after `{word}`"), Some(&hint))
    }

    /// `atom := poly rel poly (rel poly)*`; a chain becomes the `And` of its links.
    #[inline(never)]
    fn atom(&mut self) -> Result<(Formula, bool), Error> {
        let word = self.c.current_text();
        if self.c.peek() == TokenKind::Name && matches!(word, "exists" | "forall") && self.c.peek_at(1) == TokenKind::Name {
            let short = if word == "exists" { "ex" } else { "all" };
            return Err(self
                .c
                .error_at_current(format!("`{word}` is not a keyword"))
                .with_hint(format!("write `{short} x: ...`")));
        }
        let first = self.c.mark();
        let mut lhs = polynomial(&mut self.c, self.budget)?;
        let TokenKind::Rel(_) = self.c.peek() else {
            let hint = self.juxtaposition_hint().or_else(|| {
                (self.c.peek() == TokenKind::Eof && first == 0)
                    .then(|| "a formula compares polynomials, as in x^2 + y^2 <= 1".to_string())
            });
            return Err(self.c.unexpected("a relation (=, <>, <, <=, >, >=)", hint.as_deref()));
        };
        let mut atoms = Vec::new();
        while let TokenKind::Rel(rel) = self.c.peek() {
            self.c.bump();
            let rhs = polynomial(&mut self.c, self.budget)?;
            let poly = difference(&self.c, self.budget, &lhs, &rhs, first)?;
            atoms.push(Formula::Atom(Atom { poly, rel }));
            lhs = rhs;
        }
        Ok(if atoms.len() == 1 { (atoms.pop().expect("one atom"), false) } else { (Formula::And(atoms), true) })
    }

    #[cold]
    fn not_a_formula(&self) -> Error {
        self.c.unexpected("a formula", None)
    }

    /// A hint for two operands side by side (`2x`, `x y`, `1e5`), if that is what the current
    /// token follows.
    fn juxtaposition_hint(&self) -> Option<String> {
        let cur = self.c.peek();
        let prev = self.c.previous()?;
        let operand_end = matches!(prev.kind, TokenKind::Number | TokenKind::Name | TokenKind::RParen);
        if !operand_end || !matches!(cur, TokenKind::Number | TokenKind::Name | TokenKind::LParen) {
            return None;
        }
        let text = self.c.current_text();
        // A keyword in capitals or misspelt reads as a name: say which keyword it is near.
        if cur == TokenKind::Name {
            if let Some(h) = keyword_hint(text) {
                return Some(h);
            }
        }
        if prev.kind == TokenKind::Name {
            if let Some(h) = did_you_mean(self.c.text(&prev)) {
                return Some(h);
            }
        }
        let touching = self.c.touches_previous();
        if prev.kind == TokenKind::Number
            && touching
            && text.len() > 1
            && text.starts_with(['e', 'E'])
            && text[1..].bytes().all(|b| b.is_ascii_digit())
        {
            return Some(format!("scientific notation is not supported: write 10^{} as a power", &text[1..]));
        }
        Some(format!("write `*` for products, as in {}*{}", self.c.text(&prev), text))
    }
}

fn push_conjunct(items: &mut Vec<Formula>, f: Formula, chain: bool) {
    match f {
        Formula::And(inner) if chain => items.extend(inner),
        f => items.push(f),
    }
}
