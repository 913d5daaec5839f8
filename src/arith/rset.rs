//! Sets of reals with finitely many rational breakpoints.
//!
//! An [`RSet`] is a finite union of points and open intervals with rational ends, kept as its
//! breakpoints `t1 < ... < tk` and the membership of the `2 k + 1` regions
//! `(-inf, t1), {t1}, (t1, t2), ..., {tk}, (tk, inf)`. Canonical form: breakpoints strictly
//! increasing, `2 k + 1` memberships, and no breakpoint whose point and both neighbouring
//! intervals agree (so equal sets have equal representations). The simplifier describes the
//! atoms `N rel t` over one key `N` by such sets and intersects / unites them exactly.

use super::{Rat, Rel, Sign};

/// A finite union of points and open intervals with rational ends (see the module header).
///
/// ```
/// use qeplan::arith::{RSet, Rat, Rel};
/// let above_1 = RSet::from_rel(Rat::from_i64(1), Rel::Gt);
/// let below_3 = RSet::from_rel(Rat::from_i64(3), Rel::Lt);
/// assert_eq!(above_1.meet(&below_3).regions(), &[false, false, true, false, false]);
/// assert!(above_1.join(&below_3).is_full());
/// ```
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct RSet {
    pts: Vec<Rat>,
    ins: Vec<bool>,
}

impl RSet {
    /// Whether the representation is canonical (see the module header).
    pub fn is_valid(&self) -> bool {
        self.ins.len() == 2 * self.pts.len() + 1
            && self.pts.windows(2).all(|w| w[0] < w[1])
            && (0..self.pts.len()).all(|i| !(self.ins[2 * i] == self.ins[2 * i + 1] && self.ins[2 * i + 1] == self.ins[2 * i + 2]))
    }
    /// All reals.
    pub fn full() -> RSet {
        RSet { pts: Vec::new(), ins: vec![true] }
    }
    /// `{ N : N - t rel 0 }`.
    pub fn from_rel(t: Rat, rel: Rel) -> RSet {
        let ins = vec![rel.holds(Sign::Negative), rel.holds(Sign::Zero), rel.holds(Sign::Positive)];
        RSet { pts: vec![t], ins }.normalized()
    }
    /// The breakpoints, strictly increasing.
    pub fn breakpoints(&self) -> &[Rat] {
        &self.pts
    }
    /// Membership of the `2 k + 1` regions `(-inf, t1), {t1}, ..., {tk}, (tk, inf)`.
    pub fn regions(&self) -> &[bool] {
        &self.ins
    }
    /// `t` if the set is `{t}`.
    pub fn single_point(&self) -> Option<Rat> {
        (self.pts.len() == 1 && self.ins == [false, true, false]).then(|| self.pts[0].clone())
    }
    /// `+1` if the set lies in `(0, inf)`, `-1` if in `(-inf, 0)`, else 0.
    pub fn strict_sign(&self) -> i32 {
        if self.subset_of(&RSet::from_rel(Rat::zero(), Rel::Gt)) {
            1
        } else if self.subset_of(&RSet::from_rel(Rat::zero(), Rel::Lt)) {
            -1
        } else {
            0
        }
    }
    pub fn is_empty(&self) -> bool {
        self.ins.iter().all(|b| !b)
    }
    pub fn is_full(&self) -> bool {
        self.ins.iter().all(|&b| b)
    }
    /// Membership of the regions of the breakpoints `pts` (a superset of `self.pts`).
    fn refine(&self, pts: &[Rat]) -> Vec<bool> {
        let mut out = Vec::with_capacity(2 * pts.len() + 1);
        let mut j = 0; // number of self.pts strictly below the current position
        for p in pts {
            // The open interval before p: inside self's region 2j.
            out.push(self.ins[2 * j]);
            if j < self.pts.len() && &self.pts[j] == p {
                out.push(self.ins[2 * j + 1]);
                j += 1;
            } else {
                out.push(self.ins[2 * j]);
            }
        }
        out.push(self.ins[2 * j]);
        out
    }
    fn combine(&self, o: &RSet, op: impl Fn(bool, bool) -> bool) -> RSet {
        let mut pts: Vec<Rat> = self.pts.iter().chain(o.pts.iter()).cloned().collect();
        pts.sort();
        pts.dedup();
        let (a, b) = (self.refine(&pts), o.refine(&pts));
        let ins = a.iter().zip(&b).map(|(&x, &y)| op(x, y)).collect();
        RSet { pts, ins }.normalized()
    }
    /// The intersection.
    pub fn meet(&self, o: &RSet) -> RSet {
        self.combine(o, |x, y| x && y)
    }
    /// The union.
    pub fn join(&self, o: &RSet) -> RSet {
        self.combine(o, |x, y| x || y)
    }
    pub fn complement(&self) -> RSet {
        RSet { pts: self.pts.clone(), ins: self.ins.iter().map(|b| !b).collect() }
    }
    /// The reflection `{ -x : x in self }`.
    pub fn reflected(&self) -> RSet {
        let pts = self.pts.iter().rev().map(|t| -t).collect();
        let ins = self.ins.iter().rev().copied().collect();
        RSet { pts, ins }
    }
    pub fn subset_of(&self, o: &RSet) -> bool {
        self.combine(o, |x, y| !x || y).is_full()
    }
    fn normalized(mut self) -> RSet {
        let mut i = 0;
        while i < self.pts.len() {
            let (l, p, r) = (self.ins[2 * i], self.ins[2 * i + 1], self.ins[2 * i + 2]);
            if l == p && p == r {
                self.pts.remove(i);
                self.ins.drain(2 * i + 1..2 * i + 3);
            } else {
                i += 1;
            }
        }
        debug_assert!(self.is_valid());
        self
    }
    /// Maximal runs of regions with membership `want`, as `(first, last)` region indices.
    pub fn runs(&self, want: bool) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        let mut start = None;
        for (i, &b) in self.ins.iter().enumerate() {
            match (b == want, start) {
                (true, None) => start = Some(i),
                (false, Some(s)) => {
                    out.push((s, i - 1));
                    start = None;
                }
                _ => {}
            }
        }
        if let Some(s) = start {
            out.push((s, self.ins.len() - 1));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets() {
        let a = RSet::from_rel(Rat::from_i64(1), Rel::Gt);
        let b = RSet::from_rel(Rat::from_i64(3), Rel::Lt);
        let m = a.meet(&b);
        assert_eq!(m.breakpoints().len(), 2);
        assert_eq!(m.regions(), &[false, false, true, false, false]);
        assert!(a.join(&b).is_full());
        assert!(a.meet(&a.complement()).is_empty());
        assert!(RSet::from_rel(Rat::from_i64(3), Rel::Gt).subset_of(&a));
        assert_eq!(a.reflected(), RSet::from_rel(Rat::from_i64(-1), Rel::Lt));
        assert!(m.is_valid() && m.reflected().is_valid());
    }
}
