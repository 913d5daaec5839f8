//! Exact arithmetic: integers, rationals, dyadic rationals, intervals, finite unions of
//! rational intervals ([`RSet`]), signs and relations.
//!
//! This is the only module that names the big-number crate (dashu): everything above works with
//! [`Int`] and [`Rat`]. With the `num` feature, [`Int`] and [`Rat`] convert to and from
//! num-bigint's `BigInt` and num-rational's `BigRational`.

mod int;
mod rat;
mod dyadic;
mod fiv;
mod interval;
mod rset;
#[cfg(feature = "num")]
mod num_conv;

pub use dyadic::Dyadic;
pub use fiv::{rat_down, rat_of, rat_up, FIv};
pub use int::Int;
pub use interval::{Bound, Interval};
pub use rat::{Rat, RatParseError};
pub use rset::RSet;

use std::cmp::Ordering;
use std::fmt;
use std::ops::{Mul, Neg};

/// The sign of a real number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Sign {
    Negative,
    Zero,
    Positive,
}

impl Sign {
    pub fn from_ordering(o: Ordering) -> Sign {
        match o {
            Ordering::Less => Sign::Negative,
            Ordering::Equal => Sign::Zero,
            Ordering::Greater => Sign::Positive,
        }
    }
    pub fn to_i32(self) -> i32 {
        match self {
            Sign::Negative => -1,
            Sign::Zero => 0,
            Sign::Positive => 1,
        }
    }
    pub fn is_zero(self) -> bool {
        self == Sign::Zero
    }
}

impl Mul for Sign {
    type Output = Sign;
    fn mul(self, o: Sign) -> Sign {
        Sign::from_ordering((self.to_i32() * o.to_i32()).cmp(&0))
    }
}

impl Neg for Sign {
    type Output = Sign;
    fn neg(self) -> Sign {
        match self {
            Sign::Negative => Sign::Positive,
            Sign::Zero => Sign::Zero,
            Sign::Positive => Sign::Negative,
        }
    }
}

/// A relation `p ρ 0` between a polynomial's value and zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Rel {
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
}

impl Rel {
    pub const ALL: [Rel; 6] = [Rel::Eq, Rel::Ne, Rel::Lt, Rel::Le, Rel::Gt, Rel::Ge];

    /// Whether a value of sign `s` satisfies `value ρ 0`.
    pub fn holds(self, s: Sign) -> bool {
        match self {
            Rel::Eq => s == Sign::Zero,
            Rel::Ne => s != Sign::Zero,
            Rel::Lt => s == Sign::Negative,
            Rel::Le => s != Sign::Positive,
            Rel::Gt => s == Sign::Positive,
            Rel::Ge => s != Sign::Negative,
        }
    }
    /// The relation of the logical negation: `not (p ρ 0)` is `p ρ' 0`.
    pub fn negate(self) -> Rel {
        match self {
            Rel::Eq => Rel::Ne,
            Rel::Ne => Rel::Eq,
            Rel::Lt => Rel::Ge,
            Rel::Le => Rel::Gt,
            Rel::Gt => Rel::Le,
            Rel::Ge => Rel::Lt,
        }
    }
    /// The relation after multiplying both sides by -1: `p ρ 0` iff `-p ρ' 0`.
    pub fn flip(self) -> Rel {
        match self {
            Rel::Eq => Rel::Eq,
            Rel::Ne => Rel::Ne,
            Rel::Lt => Rel::Gt,
            Rel::Le => Rel::Ge,
            Rel::Gt => Rel::Lt,
            Rel::Ge => Rel::Le,
        }
    }
    /// The relation's symbol in the qeplan grammar.
    pub fn symbol(self) -> &'static str {
        match self {
            Rel::Eq => "=",
            Rel::Ne => "<>",
            Rel::Lt => "<",
            Rel::Le => "<=",
            Rel::Gt => ">",
            Rel::Ge => ">=",
        }
    }
    /// Whether the set `{p ρ 0}` is closed for continuous `p` (`=`, `<=`, `>=`).
    pub fn is_weak(self) -> bool {
        matches!(self, Rel::Eq | Rel::Le | Rel::Ge)
    }
}

impl fmt::Display for Rel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}
