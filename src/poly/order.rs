//! Monomial orders on [`Monomial`]s, with variables compared by their index ([`Var`]'s `Ord`).
//!
//! * [`Monomial::lex_cmp`]: lexicographic, the smallest-index variable most significant.
//! * [`Monomial::grlex_cmp`]: graded lexicographic (total degree first, then `lex_cmp`).
//!
//! Both are monomial orders (total, compatible with multiplication, `1` smallest), so the
//! largest term of a polynomial leads in exact division and its coefficient's sign is a
//! normalisation that is independent of how terms are stored. A variable's index depends on
//! interning order, so the orders are fixed within one process, which is all callers need.

use std::cmp::Ordering;

use super::{MPoly, Monomial};
use crate::arith::{Rat, Sign};

impl Monomial {
    /// Lexicographic comparison of exponent vectors, the smallest-index variable most
    /// significant.
    ///
    /// ```
    /// use qeplan::poly::{Monomial, Var};
    /// use std::cmp::Ordering;
    /// let (x, y) = (Var::new("order_x"), Var::new("order_y")); // x interned first
    /// assert_eq!(Monomial::var(x, 1).lex_cmp(&Monomial::var(y, 5)), Ordering::Greater);
    /// assert_eq!(Monomial::var(x, 1).grlex_cmp(&Monomial::var(y, 5)), Ordering::Less);
    /// ```
    pub fn lex_cmp(&self, o: &Monomial) -> Ordering {
        let (a, b) = (self.pairs(), o.pairs());
        let (mut i, mut j) = (0, 0);
        loop {
            match (a.get(i), b.get(j)) {
                (None, None) => return Ordering::Equal,
                (Some(_), None) => return Ordering::Greater,
                (None, Some(_)) => return Ordering::Less,
                (Some(&(va, ea)), Some(&(vb, eb))) => {
                    if va == vb {
                        if ea != eb {
                            return ea.cmp(&eb);
                        }
                        i += 1;
                        j += 1;
                    } else if va < vb {
                        return Ordering::Greater; // self has va, o has exponent 0 there
                    } else {
                        return Ordering::Less;
                    }
                }
            }
        }
    }

    /// Graded lexicographic comparison: total degree, then [`Monomial::lex_cmp`].
    pub fn grlex_cmp(&self, o: &Monomial) -> Ordering {
        self.degree().cmp(&o.degree()).then_with(|| self.lex_cmp(o))
    }
}

impl MPoly {
    /// The leading term in the graded lexicographic order (`None` for zero).
    pub fn grlex_leading_term(&self) -> Option<(&Monomial, &Rat)> {
        self.terms().max_by(|x, y| x.0.grlex_cmp(y.0))
    }

    /// The sign of the leading coefficient in the lexicographic order ([`Sign::Zero`] for zero).
    pub fn lex_leading_sign(&self) -> Sign {
        let mut best: Option<(&Monomial, &Rat)> = None;
        for (m, c) in self.terms() {
            if best.map_or(true, |(bm, _)| m.lex_cmp(bm) == Ordering::Greater) {
                best = Some((m, c));
            }
        }
        best.map_or(Sign::Zero, |(_, c)| c.sign())
    }
}
