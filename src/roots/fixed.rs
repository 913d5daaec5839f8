//! Integer coefficient vectors in fixed-width two's complement, for the Taylor shifts of the
//! Descartes bisection.
//!
//! A [`Fx`] holds `len` integers of `w` 64-bit limbs each, little-endian, in one contiguous
//! buffer. Every operation is exact: the width is chosen from the coefficients' bit length plus
//! the growth the operation can cause (a Taylor shift by one of `n + 1` coefficients multiplies
//! the largest absolute value by at most `2^n`), so nothing ever overflows, and the additions of
//! a shift are plain carry loops over a few limbs, with no allocation and no branching on signs.
//! (Big-number additions through the general integer type cost an allocation or a
//! normalisation each, several times the addition itself at these sizes.)

use crate::arith::Int;

/// `len` integers of `w` limbs each (two's complement, little-endian).
#[derive(Clone, Debug)]
pub(crate) struct Fx {
    w: usize,
    len: usize,
    d: Vec<u64>,
}

/// Limbs for a signed number of magnitude below `2^bits` (one sign bit more).
pub(crate) fn width_for(bits: u64) -> usize {
    (bits / 64 + 1) as usize
}

#[inline(always)]
fn add_w<const W: usize>(a: &mut [u64], b: &[u64]) {
    let mut carry = false;
    for j in 0..W {
        let (s1, c1) = a[j].overflowing_add(b[j]);
        let (s2, c2) = s1.overflowing_add(u64::from(carry));
        a[j] = s2;
        carry = c1 | c2;
    }
}

/// `a += b` over `min(len)` limbs, four limbs per round (an unrolled carry chain), then the rest.
#[inline(always)]
fn add_dyn(a: &mut [u64], b: &[u64]) {
    let n = a.len().min(b.len());
    let (a, b) = (&mut a[..n], &b[..n]);
    let mut carry = false;
    let mut ac = a.chunks_exact_mut(4);
    let mut bc = b.chunks_exact(4);
    for (x, y) in (&mut ac).zip(&mut bc) {
        for j in 0..4 {
            let (s1, c1) = x[j].overflowing_add(y[j]);
            let (s2, c2) = s1.overflowing_add(u64::from(carry));
            x[j] = s2;
            carry = c1 | c2;
        }
    }
    for (x, y) in ac.into_remainder().iter_mut().zip(bc.remainder()) {
        let (s1, c1) = x.overflowing_add(*y);
        let (s2, c2) = s1.overflowing_add(u64::from(carry));
        *x = s2;
        carry = c1 | c2;
    }
}

/// `d[k] += d[k + 1]` for `k` from `hi - 1` down to `lo` (one pass of a Taylor shift).
#[inline(always)]
fn pass<const W: usize>(d: &mut [u64], lo: usize, hi: usize) {
    for k in (lo..hi).rev() {
        let (a, b) = d.split_at_mut((k + 1) * W);
        add_w::<W>(&mut a[k * W..], &b[..W]);
    }
}

fn pass_dyn(d: &mut [u64], w: usize, lo: usize, hi: usize) {
    for k in (lo..hi).rev() {
        let (a, b) = d.split_at_mut((k + 1) * w);
        add_dyn(&mut a[k * w..], &b[..w]);
    }
}

/// Copy one coefficient into `dst` of any width, sign-extending or dropping limbs that are
/// pure sign (the caller knows the value fits).
#[inline]
fn copy_coef(src: &[u64], dst: &mut [u64]) {
    let ext = if (src[src.len() - 1] as i64) < 0 { u64::MAX } else { 0 };
    let m = src.len().min(dst.len());
    dst[..m].copy_from_slice(&src[..m]);
    for l in dst[m..].iter_mut() {
        *l = ext;
    }
}

/// The sign of one coefficient: -1, 0 or 1.
#[inline]
fn sign_of(c: &[u64]) -> i8 {
    if (c[c.len() - 1] as i64) < 0 {
        -1
    } else if c.iter().all(|&x| x == 0) {
        0
    } else {
        1
    }
}

impl Fx {
    /// The integers `c` at a width with room for `extra` more bits of growth.
    pub(crate) fn from_ints(c: &[Int], extra: u64) -> Fx {
        let bits = c.iter().map(Int::bit_len).max().unwrap_or(0) as u64;
        let w = width_for(bits.saturating_add(extra));
        let mut d = vec![0u64; w * c.len()];
        for (i, x) in c.iter().enumerate() {
            // The magnitude's machine words (64 bits natively, 32 in wasm).
            let (_, words) = x.0.as_sign_words();
            let out = &mut d[i * w..(i + 1) * w];
            let wb = words.first().map_or(64, std::mem::size_of_val) * 8;
            let mut bit = 0usize;
            for &wd in words {
                #[allow(clippy::unnecessary_cast)]
                let v = wd as u64;
                out[bit / 64] |= v << (bit % 64);
                bit += wb;
            }
            if x.is_negative() {
                // two's complement: invert and add one
                let mut carry = true;
                for l in out.iter_mut() {
                    let (s, c2) = (!*l).overflowing_add(u64::from(carry));
                    *l = s;
                    carry = c2;
                }
            }
        }
        Fx { w, len: c.len(), d }
    }

    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// The limbs stored: what a pass over every coefficient reads.
    pub(crate) fn limbs(&self) -> usize {
        self.len * self.w
    }

    #[inline]
    fn coef(&self, i: usize) -> &[u64] {
        &self.d[i * self.w..(i + 1) * self.w]
    }

    pub(crate) fn sign(&self, i: usize) -> i8 {
        sign_of(self.coef(i))
    }

    pub(crate) fn is_zero_at(&self, i: usize) -> bool {
        self.coef(i).iter().all(|&x| x == 0)
    }

    /// The two's complement width (sign bit included) of the widest coefficient: every
    /// coefficient lies in `[-2^(bits - 1), 2^(bits - 1))`.
    pub(crate) fn bits(&self) -> u64 {
        let w = self.w;
        // On the stack for the usual widths (this runs several times per bisection node).
        let mut small = [0u64; 16];
        let mut big = Vec::new();
        let top: &mut [u64] = if w <= small.len() {
            &mut small[..w]
        } else {
            big.resize(w, 0);
            &mut big
        };
        for i in 0..self.len {
            let c = self.coef(i);
            let neg = (c[w - 1] as i64) < 0;
            for j in 0..w {
                top[j] |= if neg { !c[j] } else { c[j] };
            }
        }
        for j in (0..w).rev() {
            if top[j] != 0 {
                return (j as u64) * 64 + u64::from(64 - top[j].leading_zeros()) + 1;
            }
        }
        1
    }

    /// Sign variations of the coefficient sequence, stopping at `cap`.
    pub(crate) fn variations_capped(&self, cap: u32) -> u32 {
        let mut last = 0i8;
        let mut v = 0;
        for i in 0..self.len {
            let s = self.sign(i);
            if s == 0 {
                continue;
            }
            if last != 0 && s != last {
                v += 1;
                if v >= cap {
                    return v;
                }
            }
            last = s;
        }
        v
    }

    /// The sign of the sum of the coefficients (the value at 1), computed at a width with room
    /// for the sum.
    pub(crate) fn sign_of_sum(&self, bits: u64) -> i8 {
        let w = width_for(bits + 64);
        let mut acc = vec![0u64; w];
        let mut tmp = vec![0u64; w];
        for i in 0..self.len {
            self.extend_into(i, &mut tmp);
            add_dyn(&mut acc, &tmp);
        }
        sign_of(&acc)
    }

    /// Coefficient `i` into `out` (wide enough for its value).
    fn extend_into(&self, i: usize, out: &mut [u64]) {
        copy_coef(self.coef(i), out);
    }

    /// `a(x) -> a(x + 1)` in place. Given room for `len - 1` more bits.
    pub(crate) fn taylor_shift_one(&mut self) {
        let n = self.len;
        let w = self.w;
        macro_rules! run {
            ($W:literal) => {
                for i in 0..n.saturating_sub(1) {
                    pass::<$W>(&mut self.d, i, n - 1);
                }
            };
        }
        match w {
            1 => run!(1),
            2 => run!(2),
            3 => run!(3),
            4 => run!(4),
            5 => run!(5),
            6 => run!(6),
            7 => run!(7),
            8 => run!(8),
            9 => run!(9),
            10 => run!(10),
            11 => run!(11),
            12 => run!(12),
            _ => {
                for i in 0..n.saturating_sub(1) {
                    pass_dyn(&mut self.d, w, i, n - 1);
                }
            }
        }
    }

    /// Descartes' bound, capped at 2, for the roots in `(0, 1)`: the sign variations of
    /// `(x + 1)^n a(1 / (x + 1))`, computed in `scratch` by a shift whose coefficients become
    /// final one at a time (stopping at two variations).
    pub(crate) fn transformed_variations(&self, bits: u64, scratch: &mut Fx) -> u32 {
        let n = self.len;
        let w = width_for(bits + n as u64);
        scratch.w = w;
        scratch.len = n;
        scratch.d.clear();
        scratch.d.resize(w * n, 0);
        for i in 0..n {
            let (src, dst) = (n - 1 - i, i);
            copy_coef(&self.d[src * self.w..(src + 1) * self.w], &mut scratch.d[dst * w..(dst + 1) * w]);
        }
        let mut last = 0i8;
        let mut v = 0;
        macro_rules! run {
            ($W:literal) => {
                for i in 0..n {
                    if i + 1 < n {
                        pass::<$W>(&mut scratch.d, i, n - 1);
                    }
                    let s = sign_of(&scratch.d[i * $W..(i + 1) * $W]);
                    if s == 0 {
                        continue;
                    }
                    if last != 0 && s != last {
                        v += 1;
                        if v >= 2 {
                            return 2;
                        }
                    }
                    last = s;
                }
            };
        }
        match w {
            1 => run!(1),
            2 => run!(2),
            3 => run!(3),
            4 => run!(4),
            5 => run!(5),
            6 => run!(6),
            7 => run!(7),
            8 => run!(8),
            9 => run!(9),
            10 => run!(10),
            11 => run!(11),
            12 => run!(12),
            _ => {
                for i in 0..n {
                    if i + 1 < n {
                        pass_dyn(&mut scratch.d, w, i, n - 1);
                    }
                    let s = sign_of(&scratch.d[i * w..(i + 1) * w]);
                    if s == 0 {
                        continue;
                    }
                    if last != 0 && s != last {
                        v += 1;
                        if v >= 2 {
                            return 2;
                        }
                    }
                    last = s;
                }
            }
        }
        v
    }

    /// Descartes' bound (capped at 2) for the roots in `(0, 1)`, as
    /// [`super::descartes::descartes_01`]: at most one variation of `a` itself is decided by the
    /// signs at 0+ and 1 (no shift).
    pub(crate) fn descartes_01(&self, scratch: &mut Fx) -> u32 {
        self.descartes_01_bits(self.bits(), scratch)
    }

    /// [`Fx::descartes_01`] given `bits = self.bits()`.
    pub(crate) fn descartes_01_bits(&self, bits: u64, scratch: &mut Fx) -> u32 {
        match self.variations_capped(2) {
            0 => 0,
            1 => {
                let s1 = self.sign_of_sum(bits);
                let first = (0..self.len).map(|i| self.sign(i)).find(|&s| s != 0).unwrap_or(0);
                u32::from(s1 != 0 && s1 != first)
            }
            _ => self.transformed_variations(bits, scratch),
        }
    }

    /// The left child `2^n a(y / 2)` (coefficient `i` shifted left by `n - i`), at a width with
    /// room for `extra` more bits beyond that, written into `out`.
    #[cfg(test)]
    pub(crate) fn scaled_left_into(&self, extra: u64, out: &mut Fx) {
        self.scaled_left_into_bits(self.bits(), extra, out);
    }

    /// [`Fx::scaled_left_into`] given `bits = self.bits()`.
    pub(crate) fn scaled_left_into_bits(&self, bits: u64, extra: u64, out: &mut Fx) {
        let n = self.len.saturating_sub(1);
        self.remapped_into_bits(bits, |i| i, |i| n - i, n as u64, extra, out);
    }

    /// The exact bit length of `|coefficient i|` (0 for zero), from its two's complement
    /// limbs: for a negative value `v`, `!v = |v| - 1`, one bit shorter exactly when `|v|` is a
    /// power of two.
    pub(crate) fn coef_bit_len(&self, i: usize) -> u64 {
        let c = self.coef(i);
        let neg = (c[self.w - 1] as i64) < 0;
        let mut bl = 0u64;
        let mut ones_below = true; // whether the magnitude (or !v) is 2^bl - 1 so far
        for (j, &l) in c.iter().enumerate().rev() {
            let x = if neg { !l } else { l };
            if x != 0 {
                bl = j as u64 * 64 + u64::from(64 - x.leading_zeros());
                let top_ok = (x.wrapping_add(1) & x) == 0; // x = 2^k - 1 within this limb
                ones_below = top_ok && c[..j].iter().all(|&y| (if neg { !y } else { y }) == u64::MAX);
                break;
            }
        }
        if !neg {
            return bl;
        }
        // !v = |v| - 1 has `bl` bits; |v| has one more iff !v = 2^bl - 1.
        if bl == 0 || ones_below {
            bl + 1
        } else {
            bl
        }
    }

    /// Coefficient `src_index(i)` shifted left by `shift(i)` bits, for every `i`, into `out` at
    /// the width for the widest shifted value plus `extra` bits of room (`max_shift` bounds
    /// every `shift(i)`).
    fn remapped_into(&self, src_index: impl Fn(usize) -> usize, shift: impl Fn(usize) -> usize, max_shift: u64, extra: u64, out: &mut Fx) {
        self.remapped_into_bits(self.bits(), src_index, shift, max_shift, extra, out);
    }

    #[allow(clippy::too_many_arguments)]
    fn remapped_into_bits(&self, bits: u64, src_index: impl Fn(usize) -> usize, shift: impl Fn(usize) -> usize, max_shift: u64, extra: u64, out: &mut Fx) {
        let w = width_for(bits.saturating_add(max_shift).saturating_add(extra));
        out.w = w;
        out.len = self.len;
        out.d.clear();
        out.d.resize(w * self.len, 0);
        for i in 0..self.len {
            let s = shift(i);
            let c = self.coef(src_index(i));
            let ext = if (c[self.w - 1] as i64) < 0 { u64::MAX } else { 0 };
            let get = |j: isize| -> u64 {
                if j < 0 {
                    0
                } else if (j as usize) < self.w {
                    c[j as usize]
                } else {
                    ext
                }
            };
            let (q, r) = ((s / 64) as isize, (s % 64) as u32);
            let o = &mut out.d[i * w..(i + 1) * w];
            for (j, l) in o.iter_mut().enumerate() {
                let j = j as isize;
                let hi = get(j - q) << r;
                let lo = if r > 0 { get(j - q - 1) >> (64 - r) } else { 0 };
                *l = hi | lo;
            }
        }
    }

    /// A copy into `out` at the width for the coefficients plus `extra` bits of room (wider or
    /// narrower than `self`'s).
    pub(crate) fn copy_with_room(&self, extra: u64, out: &mut Fx) {
        self.remapped_into(|i| i, |_| 0, 0, extra, out);
    }

    /// The reversed coefficients (`y^n a(1 / y)`) into `out`, with `extra` bits of room.
    pub(crate) fn reversed_with_room(&self, extra: u64, out: &mut Fx) {
        let n = self.len;
        self.remapped_into(|i| n - 1 - i, |_| 0, 0, extra, out);
    }

    /// `a(2^t y)` (coefficient `i` shifted left by `t i`) into `out`, with `extra` bits of room.
    pub(crate) fn scaled_by_pow2_into(&self, t: usize, extra: u64, out: &mut Fx) {
        let max = (t as u64).saturating_mul(self.len.saturating_sub(1) as u64);
        self.remapped_into(|i| i, |i| t * i, max, extra, out);
    }

    /// Divide out the largest power of two common to all coefficients; the number of bits
    /// divided out.
    pub(crate) fn remove_two_content(&mut self) -> u64 {
        let w = self.w;
        let mut tz = u64::MAX;
        for i in 0..self.len {
            let c = self.coef(i);
            if let Some(j) = c.iter().position(|&x| x != 0) {
                tz = tz.min(j as u64 * 64 + u64::from(c[j].trailing_zeros()));
                if tz == 0 {
                    return 0;
                }
            }
        }
        if tz == u64::MAX || tz == 0 {
            return 0;
        }
        let (q, r) = ((tz / 64) as usize, (tz % 64) as u32);
        let mut tmp = vec![0u64; w];
        for i in 0..self.len {
            let c = &mut self.d[i * w..(i + 1) * w];
            let ext = if (c[w - 1] as i64) < 0 { u64::MAX } else { 0 };
            let get = |j: usize| if j < w { c[j] } else { ext };
            for (j, t) in tmp.iter_mut().enumerate() {
                let lo = get(j + q) >> r;
                let hi = if r > 0 { get(j + q + 1) << (64 - r) } else { 0 };
                *t = lo | hi;
            }
            c.copy_from_slice(&tmp);
        }
        tz
    }

    /// Repack at the width for the coefficients plus `room` bits, when that is narrower (after
    /// [`Fx::remove_two_content`] took many bits off, say): every later pass over the
    /// coefficients then reads fewer limbs. The values are unchanged (the limbs dropped are
    /// pure sign extension).
    pub(crate) fn narrow(&mut self, room: u64) {
        let w = self.w;
        let nw = width_for(self.bits().saturating_add(room));
        if nw >= w {
            return;
        }
        // Front to back: coefficient i moves from i w to i nw <= i w.
        for i in 1..self.len {
            self.d.copy_within(i * w..i * w + nw, i * nw);
        }
        self.d.truncate(self.len * nw);
        self.w = nw;
    }

    /// Drop coefficient 0 (division by `y` when it is zero).
    pub(crate) fn drop_first(&mut self) {
        self.d.drain(..self.w);
        self.len -= 1;
    }

    /// Divide by `y - 1`, given that 1 is a root: synthetic division, then drop the zero
    /// remainder. Partial sums need `log2(len)` bits of room.
    pub(crate) fn divide_by_y_minus_one(&mut self) {
        let w = self.w;
        for j in (1..self.len).rev() {
            let (a, b) = self.d.split_at_mut(j * w);
            add_dyn(&mut a[(j - 1) * w..], &b[..w]);
        }
        debug_assert!(self.is_zero_at(0));
        self.drop_first();
    }

    /// The coefficients as general integers.
    #[cfg(test)]
    pub(crate) fn to_ints(&self) -> Vec<Int> {
        (0..self.len).map(|i| fx_to_int(self.coef(i))).collect()
    }

    /// An empty vector, to be filled by the `*_into` operations (buffers reused).
    pub(crate) fn empty() -> Fx {
        Fx { w: 1, len: 0, d: Vec::new() }
    }

    /// A copy of `self` into `out`, reusing its buffer.
    pub(crate) fn copy_into(&self, out: &mut Fx) {
        out.w = self.w;
        out.len = self.len;
        out.d.clear();
        out.d.extend_from_slice(&self.d);
    }
}

/// The full product of two words. wasm32 has no 64 x 64 -> 128 multiply, and the `u128`
/// product there is a call to the general 128 x 128 routine (`__multi3`, 5% of Chebyshev T60's
/// refinement in wasm): four 32 x 32 -> 64 products inline instead.
#[inline(always)]
fn mul_wide(x: u64, y: u64) -> u128 {
    #[cfg(not(target_arch = "wasm32"))]
    {
        u128::from(x) * u128::from(y)
    }
    #[cfg(target_arch = "wasm32")]
    {
        mul_wide_split(x, y)
    }
}

/// [`mul_wide`] from four 32 x 32 -> 64 products (no partial sum overflows: each is below 2^64).
#[inline(always)]
#[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
fn mul_wide_split(x: u64, y: u64) -> u128 {
    const LO: u64 = 0xffff_ffff;
    let (x0, x1, y0, y1) = (x & LO, x >> 32, y & LO, y >> 32);
    let (p00, p01, p10, p11) = (x0 * y0, x0 * y1, x1 * y0, x1 * y1);
    let mid = (p00 >> 32) + (p01 & LO) + (p10 & LO);
    let lo = (p00 & LO) | (mid << 32);
    let hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
    (u128::from(hi) << 64) | u128::from(lo)
}

#[cfg(test)]
mod wide_tests {
    /// The wasm32 product equals the native one, on the extremes and pseudo-random words.
    #[test]
    fn split_product_is_the_full_product() {
        let mut s = 7u64;
        let mut words = vec![0, 1, u64::MAX, u64::MAX - 1, 1 << 63, (1 << 32) - 1, 1 << 32, 0xffff_ffff_0000_0000];
        for _ in 0..2000 {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            words.push(s);
        }
        for &x in &words {
            for &y in words.iter().take(60) {
                assert_eq!(super::mul_wide_split(x, y), u128::from(x) * u128::from(y), "{x} * {y}");
            }
        }
    }
}

/// Horner's rule in fixed point on machine words: for `x = m / 2^e` and `cf` the coefficients of
/// `p` times `2^f` (all in one width with room for `(n + 1) max |c_i| 2^f max(1, |x|)^n`), the
/// value `v` of [`super::refine::horner_floor`] (every product rounded down), the same integer
/// computed without an allocation per step.
///
/// Returns `None` when `m` has more than `MAX_M_LIMBS` limbs or an accumulator would not fit the
/// width (the caller uses the general path).
pub(crate) fn horner_floor_fixed(cf: &Fx, m: &Int, e: usize) -> Option<Int> {
    const MAX_M_LIMBS: usize = 8;
    let (_, words) = m.0.as_sign_words();
    let wb = words.first().map_or(64, std::mem::size_of_val) * 8;
    let mut mag = [0u64; MAX_M_LIMBS];
    let mut bit = 0usize;
    for &wd in words {
        #[allow(clippy::unnecessary_cast)]
        let v = wd as u64;
        if bit / 64 >= MAX_M_LIMBS {
            return None;
        }
        mag[bit / 64] |= v << (bit % 64);
        bit += wb;
    }
    let kl = mag.iter().rposition(|&x| x != 0).map_or(0, |i| i + 1);
    let mag = &mag[..kl];
    let m_neg = m.is_negative();
    let w = cf.w;
    let n = cf.len.checked_sub(1)?;
    let mut acc = cf.coef(n).to_vec();
    // The signed product acc * m in two's complement over w + kl limbs, then floor division by
    // 2^e as an arithmetic shift (floor is exactly what a two's complement shift gives). `prod`
    // has q + 2 limbs past the product for the shift's reads, holding its sign extension.
    let pl = w + kl;
    let (q, r) = (e / 64, (e % 64) as u32);
    let mut prod = vec![0u64; pl + q + 2];
    for i in (0..n).rev() {
        // acc's bit pattern as an unsigned number times |m|, one limb of m at a time (m has
        // one or two limbs at the precisions of refinement); the first row is written, not added.
        let y = mag.first().copied().unwrap_or(0);
        let mut carry = 0u64;
        for (j, &x) in acc.iter().enumerate() {
            let cur = mul_wide(x, y) + u128::from(carry);
            prod[j] = cur as u64;
            carry = (cur >> 64) as u64;
        }
        prod[w] = carry;
        for (t, &y) in mag.iter().enumerate().skip(1) {
            let mut carry = 0u64;
            for (j, &x) in acc.iter().enumerate() {
                let cur = u128::from(prod[j + t]) + mul_wide(x, y) + u128::from(carry);
                prod[j + t] = cur as u64;
                carry = (cur >> 64) as u64;
            }
            prod[w + t] = carry;
        }
        // ... minus |m| 2^(64 w) when acc is negative (its pattern is acc + 2^(64 w)); the
        // product then fits pl limbs as a signed number.
        if (acc[w - 1] as i64) < 0 {
            let mut borrow = false;
            for t in 0..kl {
                let (d1, b1) = prod[w + t].overflowing_sub(mag[t]);
                let (d2, b2) = d1.overflowing_sub(u64::from(borrow));
                prod[w + t] = d2;
                borrow = b1 | b2;
            }
        }
        prod[pl] = if (prod[pl - 1] as i64) < 0 { u64::MAX } else { 0 };
        if m_neg {
            let mut carry = true;
            for l in prod[..=pl].iter_mut() {
                let (v, c) = (!*l).overflowing_add(u64::from(carry));
                *l = v;
                carry = c;
            }
        }
        let ext = if (prod[pl] as i64) < 0 { u64::MAX } else { 0 };
        prod[pl + 1..].fill(ext);
        // The quotient's limbs: limb j is bits 64 j + e .. 64 (j + 1) + e of the product. It
        // must fit w limbs with two bits of room for the addition (else the caller's width
        // assumption failed: give up, the general path decides).
        let src = &prod[q..];
        if r == 0 {
            if src[w..=pl].iter().any(|&l| l != ext) {
                return None;
            }
            acc.copy_from_slice(&src[..w]);
        } else {
            let join = |pair: &[u64]| (pair[0] >> r) | (pair[1] << (64 - r));
            if src[w..pl + 2].windows(2).any(|pair| join(pair) != ext) {
                return None;
            }
            for (l, pair) in acc.iter_mut().zip(src.windows(2)) {
                *l = join(pair);
            }
        }
        if ((acc[w - 1] as i64) >> 61) != ext as i64 {
            return None;
        }
        add_dyn(&mut acc, cf.coef(i));
    }
    Some(fx_to_int(&acc))
}

/// A two's complement number back to an integer (one conversion from its bytes, instead of a
/// shift and an addition per limb).
pub(crate) fn fx_to_int(c: &[u64]) -> Int {
    let mut bytes = Vec::with_capacity(8 * c.len());
    for l in c {
        bytes.extend_from_slice(&l.to_le_bytes());
    }
    Int(dashu_int::IBig::from_le_bytes(&bytes))
}
