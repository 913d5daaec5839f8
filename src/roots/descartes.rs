//! Descartes' rule of signs and the Vincent–Collins–Akritas bisection.
//!
//! All work is on integer coefficient vectors (lowest degree first). A node of the bisection
//! tree is the polynomial `g(y) = C p(2^K (c + y) / 2^d)` (some `C > 0`) whose roots in `(0, 1)`
//! are the roots of `p` in `(2^K c / 2^d, 2^K (c+1) / 2^d)`. Descartes' rule applied to
//! `(y + 1)^n g(1 / (y + 1))` bounds the number of those roots, with the right parity, and is
//! exact when it says 0 or 1 (Collins & Akritas 1976; the one- and two-circle theorems,
//! Obreshkoff; Krandick & Mehlhorn 2006).
//!
//! Cost-saving devices, all exact:
//! * if `g` itself has at most one sign variation, it has at most one positive root, and the
//!   signs of `g(0)` and `g(1)` decide (no Taylor shift);
//! * the transformed polynomial is built by a Taylor shift whose coefficients become final one
//!   at a time, so the count stops as soon as it reaches 2 (Rouillier & Zimmermann 2004,
//!   "Efficient isolation of polynomial's real roots", §3);
//! * shifts use additions only and run in place, on fixed-width two's complement vectors
//!   ([`Fx`]) whose buffers are pooled; powers of two are divided out of the children's
//!   coefficients;
//! * a root at a midpoint is recognised as a zero constant term of the right child, recorded
//!   exactly, and divided out of both children (so no node polynomial vanishes at 0 or 1).

use crate::arith::{Int, Rat};
#[cfg(test)]
use crate::arith::Sign;
use crate::budget::{cost, Budget, BudgetExceeded};
use crate::poly::ZPoly;

use super::fixed::Fx;

pub(crate) const STAGE: &str = "root isolation";

/// `a(x) -> a(x + 1)` in place (`n^2 / 2` additions).
pub(crate) fn taylor_shift_one(a: &mut [Int]) {
    let n = a.len();
    for i in 0..n.saturating_sub(1) {
        for k in (i..n - 1).rev() {
            let (lo, hi) = a.split_at_mut(k + 1);
            lo[k] += &hi[0];
        }
    }
}

/// `a(x) -> a(x + s)` in place for an integer `s`.
pub(crate) fn taylor_shift(a: &mut [Int], s: &Int) {
    if s.is_zero() {
        return;
    }
    if s.is_one() {
        taylor_shift_one(a);
        return;
    }
    let n = a.len();
    for i in 0..n.saturating_sub(1) {
        for k in (i..n - 1).rev() {
            let (lo, hi) = a.split_at_mut(k + 1);
            lo[k] += &hi[0] * s;
        }
    }
}

#[cfg(test)]
fn first_sign(a: &[Int]) -> Sign {
    a.iter().map(Int::sign).find(|s| *s != Sign::Zero).unwrap_or(Sign::Zero)
}

/// Sign variations of `a` (zeros skipped), stopping at `cap`.
#[cfg(test)]
pub(crate) fn variations_capped(a: &[Int], cap: u32) -> u32 {
    let mut last = Sign::Zero;
    let mut v = 0;
    for c in a {
        let s = c.sign();
        if s == Sign::Zero {
            continue;
        }
        if last != Sign::Zero && s != last {
            v += 1;
            if v >= cap {
                return v;
            }
        }
        last = s;
    }
    v
}

#[cfg(test)]
fn sum(a: &[Int]) -> Int {
    let mut s = Int::zero();
    for c in a {
        s += c;
    }
    s
}

/// Descartes' bound for the roots of `a` in the open interval `(0, 1)`, capped at 2: 0 and 1
/// are exact, 2 means "two or more, or a pair of complex roots near the interval".
///
/// Given a non-zero vector `a` (its ends may vanish). `scratch` is reused between calls.
///
/// The reference implementation on general integers; the bisection uses [`Fx::descartes_01`],
/// and the unit tests compare the two.
#[cfg(test)]
pub(crate) fn descartes_01(a: &[Int], scratch: &mut Vec<Int>) -> u32 {
    // Step 1: at most one positive root of a itself; the signs at 0+ and 1 decide.
    match variations_capped(a, 2) {
        0 => return 0,
        1 => {
            let s1 = sum(a).sign();
            return u32::from(s1 != Sign::Zero && s1 != first_sign(a));
        }
        _ => {}
    }
    // Step 2: sign variations of (x+1)^n a(1/(x+1)), stopping at two.
    scratch.clear();
    scratch.extend(a.iter().rev().cloned());
    let b = &mut scratch[..];
    let n = b.len();
    let mut last = Sign::Zero;
    let mut v = 0;
    for i in 0..n {
        if i + 1 < n {
            for k in (i..n - 1).rev() {
                let (lo, hi) = b.split_at_mut(k + 1);
                lo[k] += &hi[0];
            }
        }
        // b[i] is final now.
        let s = b[i].sign();
        if s == Sign::Zero {
            continue;
        }
        if last != Sign::Zero && s != last {
            v += 1;
            if v >= 2 {
                return 2;
            }
        }
        last = s;
    }
    v
}

/// The polynomial `D^n p(lo + (hi - lo) y)` (for a suitable `D > 0`) whose roots in `(0, 1)`
/// are the roots of `p` in `(lo, hi)`. Given `lo < hi`.
pub(crate) fn to_unit_interval(p: &ZPoly, lo: &Rat, hi: &Rat) -> Vec<Int> {
    let n = p.coeffs().len().saturating_sub(1);
    let d = lo.denom().lcm(&hi.denom());
    let a = (lo * &Rat::from_int(d.clone())).numer();
    let w = (hi * &Rat::from_int(d.clone())).numer() - &a;
    // D^n p(y / D), then shift by a, then scale by w.
    let mut c: Vec<Int> = Vec::with_capacity(n + 1);
    let mut dp = Int::one();
    let mut pows = Vec::with_capacity(n + 1);
    for _ in 0..=n {
        pows.push(dp.clone());
        dp *= &d;
    }
    for (i, ci) in p.coeffs().iter().enumerate() {
        c.push(ci * &pows[n - i]);
    }
    taylor_shift(&mut c, &a);
    let mut wp = Int::one();
    for ci in c.iter_mut() {
        *ci = &*ci * &wp;
        wp *= &w;
    }
    c
}

/// Word operations of a Taylor shift (or the transform of [`descartes_01`]) of `n`
/// coefficients of at most `bits` bits by a number of `s_bits` bits: `n^2 / 2` additions
/// (products when `s_bits > 1`) of numbers that grow to `bits + n s_bits` bits.
pub(crate) fn shift_words(n: u64, bits: u64, s_bits: u64) -> u128 {
    let grown = bits.saturating_add(n.saturating_mul(s_bits.max(1)));
    let per = if s_bits <= 1 { u128::from(cost::limbs(grown)) } else { super::refine::mul_words(grown, s_bits) + u128::from(cost::limbs(grown)) };
    u128::from(n) * u128::from(n) / 2 * per + u128::from(n)
}

/// Word operations of [`to_unit_interval`] followed by [`descartes_01`], from bit sizes alone.
fn descartes_in_words(p: &ZPoly, lo: &Rat, hi: &Rat) -> u128 {
    let n = p.coeffs().len() as u64;
    let b = p.max_bits() as u64;
    // D, a and w have at most about the bits of both ends together.
    let k = (lo.bit_len() as u64).saturating_add(hi.bit_len() as u64);
    let nk = n.saturating_mul(k);
    // Powers of D and the products c_i D^(n-i); the shift by a; the scaling by powers of w.
    let mul = super::refine::mul_words;
    let scale = u128::from(n) * (mul(nk, k) + mul(b, nk));
    let shift = shift_words(n, b.saturating_add(nk), k);
    let widen = u128::from(n) * (mul(nk, k) + mul(b.saturating_add(2 * nk), nk));
    // The transform of descartes_01 on coefficients of about b + 3 n k bits.
    let transform = shift_words(n, b.saturating_add(3 * nk), 1);
    scale + shift + widen + transform
}

/// Descartes' bound (capped at 2) for the roots of `p` in the open interval `(lo, hi)`, with
/// its cost ([`descartes_in_words`]) charged to `budget` in `stage` first.
pub(crate) fn descartes_in(p: &ZPoly, lo: &Rat, hi: &Rat, stage: &'static str, budget: &Budget) -> Result<u32, BudgetExceeded> {
    if p.is_zero() {
        return Ok(2);
    }
    budget.alloc(stage, u128::from(p.coeffs().len() as u64) * u128::from(cost::limbs((p.max_bits() as u64).saturating_add(3 * (p.coeffs().len() as u64).saturating_mul(lo.bit_len() as u64 + hi.bit_len() as u64)))))?;
    budget.charge_words(stage, descartes_in_words(p, lo, hi))?;
    let q = to_unit_interval(p, lo, hi);
    Ok(Fx::from_ints(&q, 0).descartes_01(&mut Fx::empty()))
}

/// One isolated piece found by the bisection.
#[derive(Debug, Clone)]
pub(crate) enum Piece {
    Exact(Rat),
    /// Exactly one root in the open interval.
    Open(Rat, Rat),
}

/// Divide out the largest power of two common to all coefficients.
fn remove_two_content(g: &mut [Int]) {
    let tz = g.iter().filter_map(Int::trailing_zeros).min().unwrap_or(0);
    if tz > 0 {
        for c in g.iter_mut() {
            *c = c.shr_floor(tz);
        }
    }
}

/// The depth below which the bisection hands a node with two or more sign variations to the
/// continued fractions of [`super::cf`]: `2 log2(n) + 12` levels under the root bound's scale.
///
/// Bisection is the faster method while the roots are about as far apart as `n` roots spread
/// over the bound's interval (a depth of about `log2(n)` plus a few levels for roots that come
/// in pairs near an end), since its node polynomials are fixed-width and it needs no bound; a
/// node still unresolved this deep is most likely a cluster, where bisection would descend one
/// level per bit of the roots' separation and continued fractions jump with a lower bound.
pub(crate) fn cf_depth(n: usize) -> i64 {
    #[cfg(test)]
    if let Some(d) = CF_DEPTH.with(std::cell::Cell::get) {
        return d;
    }
    2 * i64::from(usize::BITS - n.leading_zeros()) + 12
}

#[cfg(test)]
thread_local! {
    /// A test override of [`cf_depth`] (0: continued fractions from the root node on).
    pub(crate) static CF_DEPTH: std::cell::Cell<Option<i64>> = const { std::cell::Cell::new(None) };
}

struct Node {
    g: Fx,
    c: Int,
    depth: i64,
    /// The node's Descartes count on (0, 1), capped at 2 (1 or 2: nodes with none are dropped).
    v: u32,
    /// How many splits in a row kept every root of the parent in this one child (the sibling
    /// had no sign variation and the midpoint was no root).
    streak: u32,
}

/// Splits in a row that keep every root in one child after which a node with two or more sign
/// variations goes to continued fractions whatever its depth: the roots are a cluster (or a
/// complex pair near the axis) that the bisection is closing in on one level per bit, where a
/// continued fraction jumps by the lower bound on its roots.
const CF_STREAK: u32 = 2;

/// The positive real roots of a square-free `p` with `p(0) != 0`, isolated by VCA bisection
/// and appended to `out` (unordered).
///
/// The node polynomials live in fixed-width two's complement ([`Fx`]), each at a width with
/// room for the growth of the next shift; their buffers are recycled through a pool, so the
/// bisection allocates only while the tree deepens. A node's Descartes test is run when it is
/// made, so a child without roots is never stacked and a split that leaves every root in one
/// child is seen at once (see [`CF_STREAK`]).
///
/// # Errors
/// [`BudgetExceeded`] in stage `"root isolation"`.
pub(crate) fn isolate_positive(p: &ZPoly, budget: &Budget, out: &mut Vec<Piece>) -> Result<(), BudgetExceeded> {
    debug_assert!(p.coeffs().first().is_some_and(|c| !c.is_zero()));
    let Some(k) = super::bounds::positive_root_bound_log2(p) else { return Ok(()) };
    // The LMQ bound is usually tighter (a factor of 2 to 2^4 on the bench's Chebyshev and sparse
    // inputs), and every level it saves is one of the costliest: the top nodes' coefficients
    // carry n bits per level of the scale. Charged as the n^2 / 4 pairs it compares.
    budget.charge_words(STAGE, (p.coeffs().len() as u128).pow(2) / 4)?;
    let k = super::cf::lmq_log2(p.coeffs()).map_or(k, |u| u.min(k));
    // Step 1: map (0, 2^k) onto (0, 1) (shifts of n coefficients by up to n |k| bits).
    let n0 = p.coeffs().len() as u64;
    let grown = (p.max_bits() as u64).saturating_add(n0.saturating_mul(k.unsigned_abs()));
    budget.alloc(STAGE, u128::from(n0) * u128::from(cost::limbs(grown)))?;
    let mut g0 = if k >= 0 { p.scale_up_pow2(k as usize) } else { p.scale_down_pow2((-k) as usize) }.into_coeffs();
    remove_two_content(&mut g0);
    let at = |c: &Int, depth: i64| Rat::from_int(c.clone()).mul_pow2(k - depth);
    let mut scratch = Fx::empty();
    let mut pool: Vec<Fx> = Vec::new();
    // The Descartes test is a Taylor shift by one: n^2 / 2 additions of numbers of the
    // coefficients' bit length plus n (the shift grows them by up to n bits).
    let count = |g: &Fx, scratch: &mut Fx| -> Result<u32, BudgetExceeded> {
        let bits = g.bits();
        budget.charge_words(STAGE, shift_words(g.len() as u64, bits, 1))?;
        Ok(g.descartes_01_bits(bits, scratch))
    };
    let root = Fx::from_ints(&g0, 0);
    drop(g0);
    let v = count(&root, &mut scratch)?;
    let mut stack = Vec::new();
    if v > 0 {
        stack.push(Node { g: root, c: Int::zero(), depth: 0, v, streak: 0 });
    }
    let deep = cf_depth(p.coeffs().len());
    // Step 2: depth-first bisection.
    while let Some(Node { g, c, depth, v, streak }) = stack.pop() {
        if v == 1 {
            let c1 = &c + &Int::one();
            out.push(Piece::Open(at(&c, depth), at(&c1, depth)));
            pool.push(g);
            continue;
        }
        if depth >= deep || streak >= CF_STREAK {
            // A cluster, or still unresolved deep in the tree: continued fractions from here
            // (the node's roots in (0, 1) are those of (y + 1)^n g(1 / (y + 1)) in (0, inf)).
            let h = super::cf::invert_shift(&g, budget)?;
            let to_caller = |x: Rat| (Rat::from_int(c.clone()) + x).mul_pow2(k - depth);
            super::cf::isolate_cf(h, &to_caller, budget, out)?;
            pool.push(g);
            continue;
        }
        // Step 3: children g_l(y) = 2^n g(y/2) on (0, 1/2), g_r(y) = g_l(y + 1) on (1/2, 1).
        // Children: n shifts of up to n bits, then one Taylor shift by one.
        let n = g.len() as u64;
        let bits = g.bits();
        budget.alloc(STAGE, 2 * u128::from(n) * u128::from(cost::limbs(bits.saturating_add(2 * n))))?;
        budget.charge_words(STAGE, shift_words(n, bits.saturating_add(n), 1))?;
        let mut left = pool.pop().unwrap_or_else(Fx::empty);
        // Room for the right child's shift (n - 1 bits) and the partial sums of a division
        // by y - 1 (log2 n bits).
        g.scaled_left_into_bits(bits, n, &mut left);
        // The left child of the root node (the bound's scale 2^k, one of `k i` bits on
        // coefficient i) loses that scale again as content: narrowed, the right child's shift
        // runs at its own width instead of up to `k n` bits wider (a third of the width on
        // sparse1000). A content under a limb cannot narrow anything.
        if left.remove_two_content() >= 64 {
            left.narrow(n);
        }
        let mut right = pool.pop().unwrap_or_else(Fx::empty);
        left.copy_into(&mut right);
        right.taylor_shift_one();
        pool.push(g);
        let c2 = c.shl(1);
        let c2p1 = &c2 + &Int::one();
        let mid_root = right.is_zero_at(0);
        if mid_root {
            // The midpoint is a root: record it, divide y out of g_r and (y - 1) out of g_l.
            out.push(Piece::Exact(at(&c2p1, depth + 1)));
            right.drop_first();
            left.divide_by_y_minus_one();
        }
        let vl = count(&left, &mut scratch)?;
        let vr = count(&right, &mut scratch)?;
        // Every root stayed in one child. Not counted when that child has an end at 0 or at the
        // root bound: that is a loose bound (or roots near 0) being narrowed, which bisection
        // does well, not a cluster being closed in on.
        let kept = !mid_root
            && ((vl == 0 && c2p1 != Int::one().shl(depth as usize + 1) - Int::one()) || (vr == 0 && !c2.is_zero()));
        let streak = if kept { streak + 1 } else { 0 };
        for (g, c, v) in [(right, c2p1, vr), (left, c2, vl)] {
            if v == 0 {
                pool.push(g);
            } else {
                stack.push(Node { g, c, depth: depth + 1, v, streak });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(s: &mut u64) -> u64 {
        *s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        *s >> 11
    }

    fn random_int(s: &mut u64) -> Int {
        let bits = lcg(s) % 300;
        let mut x = Int::zero();
        for _ in 0..bits / 50 + 1 {
            x = x.shl(50) + Int::from(lcg(s) % (1 << 50));
        }
        x = x.shr_floor((lcg(s) % 60) as usize);
        match lcg(s) % 5 {
            0 => Int::zero(),
            1 => -x,
            2 => Int::from((lcg(s) % 7) as i64 - 3),
            _ => x,
        }
    }

    /// A profiling target (`cargo test --release --lib isolate_clusters -- --ignored` under
    /// callgrind): the clustered product of two Mignotte polynomials and x^300 - 3x^117 + 2.
    #[test]
    #[ignore]
    fn isolate_clusters() {
        use crate::poly::ZPoly;
        let m = |n: usize, a: i64| {
            let mut c = vec![Int::zero(); n + 1];
            c[n] = Int::one();
            c[0] = Int::from(-2);
            c[1] = Int::from(4 * a);
            c[2] = Int::from(-2 * a * a);
            c
        };
        let (a, b) = (m(20, 100), m(30, 1000));
        let mut c = vec![Int::zero(); a.len() + b.len() - 1];
        for (i, x) in a.iter().enumerate() {
            for (j, y) in b.iter().enumerate() {
                c[i + j] += x * y;
            }
        }
        let p = ZPoly::new(c);
        assert_eq!(crate::roots::isolate_zpoly(&p, &Budget::unlimited()).unwrap().len(), 8);
        let mut s = vec![Int::zero(); 301];
        s[300] = Int::one();
        s[117] = Int::from(-3);
        s[0] = Int::from(2);
        let _ = crate::roots::isolate_zpoly(&ZPoly::new(s), &Budget::unlimited()).unwrap();
    }

    /// The fixed-width kernel agrees with the general-integer reference on every operation the
    /// bisection uses (shift, Descartes test, children, content, divisions).
    #[test]
    fn fixed_width_matches_reference() {
        let mut s = 12345u64;
        for case in 0..400 {
            let n = 1 + (lcg(&mut s) % 40) as usize;
            let mut a: Vec<Int> = (0..n).map(|_| random_int(&mut s)).collect();
            if a.iter().all(Int::is_zero) {
                a[0] = Int::one();
            }
            if case % 4 == 3 {
                // The root node's shape after scaling a bound 2^k to 1: a_i 2^(k i), whose
                // left child loses 2^(k deg) as content (and is narrowed).
                let k = 1 + case % 7;
                a = a.iter().enumerate().map(|(i, x)| x.shl(k * i)).collect();
            }
            let fx = Fx::from_ints(&a, 0);
            assert_eq!(fx.descartes_01(&mut Fx::empty()), descartes_01(&a, &mut Vec::new()), "case {case}: {a:?}");
            let mut sh = Fx::from_ints(&a, n as u64);
            sh.taylor_shift_one();
            let mut b = a.clone();
            taylor_shift_one(&mut b);
            let back = Fx::from_ints(&b, 0);
            for i in 0..n {
                assert_eq!(sh.sign(i), back.sign(i), "case {case}: shift sign {i}");
            }
            let bits = b.iter().map(Int::bit_len).max().unwrap_or(0) as u64 + 1;
            assert!(sh.bits() + 1 >= bits && sh.bits() <= bits + 1, "case {case}: bits {} vs {bits}", sh.bits());
            // children
            let deg = n - 1;
            let mut left_ref: Vec<Int> = a.iter().enumerate().map(|(i, x)| x.shl(deg - i)).collect();
            remove_two_content(&mut left_ref);
            let mut left = Fx::empty();
            fx.scaled_left_into(n as u64, &mut left);
            left.remove_two_content();
            left.narrow(n as u64);
            assert_eq!(left.to_ints(), left_ref, "case {case}: left");
            let mut right = Fx::empty();
            left.copy_into(&mut right);
            right.taylor_shift_one();
            let mut r = left_ref.clone();
            taylor_shift_one(&mut r);
            assert_eq!(right.to_ints(), r, "case {case}: right");
            assert_eq!(right.descartes_01(&mut Fx::empty()), descartes_01(&r, &mut Vec::new()));
            // and the division by y - 1 the left child may need, at the narrowed width
            let mut with_root: Vec<Int> = vec![Int::zero(); n + 1];
            for (i, x) in left_ref.iter().enumerate() {
                with_root[i + 1] += x;
                with_root[i] -= x;
            }
            let mut wr = Fx::from_ints(&with_root, 700);
            wr.narrow(n as u64 + 1);
            wr.divide_by_y_minus_one();
            assert_eq!(wr.to_ints(), left_ref, "case {case}: division by y - 1");
        }
        // division by y - 1 of (y - 1)(y^2 - 3y + 5) = y^3 - 4y^2 + 8y - 5
        let mut f = Fx::from_ints(&[Int::from(-5), Int::from(8), Int::from(-4), Int::from(1)], 8);
        f.divide_by_y_minus_one();
        assert_eq!((f.len(), f.sign(0), f.sign(1), f.sign(2)), (3, 1, -1, 1));
    }
}
