//! Intervals of an ordered type with open, closed or infinite ends.

use std::cmp::Ordering;
use std::fmt;

/// One end of an interval.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Bound<T> {
    /// `-inf` as a lower end, `+inf` as an upper end.
    Unbounded,
    Closed(T),
    Open(T),
}

impl<T> Bound<T> {
    pub fn value(&self) -> Option<&T> {
        match self {
            Bound::Unbounded => None,
            Bound::Closed(v) | Bound::Open(v) => Some(v),
        }
    }
    pub fn is_closed(&self) -> bool {
        matches!(self, Bound::Closed(_))
    }
    pub fn map<U>(self, f: impl FnOnce(T) -> U) -> Bound<U> {
        match self {
            Bound::Unbounded => Bound::Unbounded,
            Bound::Closed(v) => Bound::Closed(f(v)),
            Bound::Open(v) => Bound::Open(f(v)),
        }
    }
}

/// The set `{x : lo ≺ x ≺ hi}`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Interval<T> {
    pub lo: Bound<T>,
    pub hi: Bound<T>,
}

// Constructors need no order: intervals of real algebraic numbers, whose comparisons take a
// budget, are built here too (and tested with the budgeted comparisons in `qe::onevar`).
impl<T> Interval<T> {
    pub fn new(lo: Bound<T>, hi: Bound<T>) -> Interval<T> {
        Interval { lo, hi }
    }
    pub fn closed(a: T, b: T) -> Interval<T> {
        Interval { lo: Bound::Closed(a), hi: Bound::Closed(b) }
    }
    pub fn open(a: T, b: T) -> Interval<T> {
        Interval { lo: Bound::Open(a), hi: Bound::Open(b) }
    }
    pub fn whole() -> Interval<T> {
        Interval { lo: Bound::Unbounded, hi: Bound::Unbounded }
    }
}

impl<T: Ord> Interval<T> {
    /// Whether `x` lies in the interval.
    pub fn contains(&self, x: &T) -> bool {
        let lo_ok = match &self.lo {
            Bound::Unbounded => true,
            Bound::Closed(a) => a <= x,
            Bound::Open(a) => a < x,
        };
        let hi_ok = match &self.hi {
            Bound::Unbounded => true,
            Bound::Closed(b) => x <= b,
            Bound::Open(b) => x < b,
        };
        lo_ok && hi_ok
    }
    /// Whether the interval has no points.
    pub fn is_empty(&self) -> bool {
        match (&self.lo, &self.hi) {
            (Bound::Closed(a), Bound::Closed(b)) => a > b,
            (Bound::Closed(a) | Bound::Open(a), Bound::Closed(b) | Bound::Open(b)) => {
                a.cmp(b) != Ordering::Less
            }
            _ => false,
        }
    }
}

impl<T: fmt::Display> fmt::Display for Interval<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.lo {
            Bound::Unbounded => write!(f, "(-inf")?,
            Bound::Closed(a) => write!(f, "[{a}")?,
            Bound::Open(a) => write!(f, "({a}")?,
        }
        match &self.hi {
            Bound::Unbounded => write!(f, ", +inf)"),
            Bound::Closed(b) => write!(f, ", {b}]"),
            Bound::Open(b) => write!(f, ", {b})"),
        }
    }
}
