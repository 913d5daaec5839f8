//! A fast, deterministic hasher for the engine's own maps (caches keyed by polynomials, atoms
//! and formulas).
//!
//! The standard library's SipHash resists hash flooding, which these maps do not need: their
//! keys come from the engine's own computations, and a collision costs a comparison, never a
//! wrong answer. SipHash cost about an eighth of a QE run on the x-axis ellipse (every key is a
//! polynomial whose monomials and rational coefficients are hashed word by word). Here each
//! word is folded in with one rotate, xor and multiply, and the result is mixed once at the end
//! (so that the table's low and high bits both depend on every word). It is also deterministic:
//! the same input gives the same table layout in every run and on every platform.

use std::collections::{HashMap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};

/// The hasher of [`FastMap`] and [`FastSet`].
#[derive(Default, Clone, Copy, Debug)]
pub struct WordHasher {
    h: u64,
}

/// An odd constant with well spread bits (2^64 divided by the golden ratio).
const MUL: u64 = 0x9e37_79b9_7f4a_7c15;

impl WordHasher {
    #[inline]
    fn add(&mut self, w: u64) {
        self.h = (self.h.rotate_left(26) ^ w).wrapping_mul(MUL);
    }
}

impl Hasher for WordHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            let mut w = [0u8; 8];
            w.copy_from_slice(c);
            self.add(u64::from_le_bytes(w));
        }
        let rest = chunks.remainder();
        if !rest.is_empty() {
            let mut w = [0u8; 8];
            w[..rest.len()].copy_from_slice(rest);
            // The length tells "ab" from "ab\0".
            self.add(u64::from_le_bytes(w) ^ ((rest.len() as u64) << 56));
        }
    }
    #[inline]
    fn write_u8(&mut self, x: u8) {
        self.add(u64::from(x));
    }
    #[inline]
    fn write_u16(&mut self, x: u16) {
        self.add(u64::from(x));
    }
    #[inline]
    fn write_u32(&mut self, x: u32) {
        self.add(u64::from(x));
    }
    #[inline]
    fn write_u64(&mut self, x: u64) {
        self.add(x);
    }
    #[inline]
    fn write_usize(&mut self, x: usize) {
        self.add(x as u64);
    }
    #[inline]
    fn finish(&self) -> u64 {
        // A final avalanche (the xor-shift-multiply rounds of SplitMix64's output function).
        let mut z = self.h;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

/// A `HashMap` with [`WordHasher`]: build it with `FastMap::default()`.
pub type FastMap<K, V> = HashMap<K, V, BuildHasherDefault<WordHasher>>;
/// A `HashSet` with [`WordHasher`]: build it with `FastSet::default()`.
pub type FastSet<K> = HashSet<K, BuildHasherDefault<WordHasher>>;

#[cfg(test)]
mod tests {
    use super::*;
    use std::hash::{BuildHasher, Hash};

    fn h<T: Hash>(x: &T) -> u64 {
        BuildHasherDefault::<WordHasher>::default().hash_one(x)
    }

    #[test]
    fn equal_keys_hash_equal_and_near_keys_apart() {
        assert_eq!(h(&"x^2 - 1"), h(&String::from("x^2 - 1")));
        assert_ne!(h(&"ab"), h(&"ab\0"));
        assert_ne!(h(&(1u32, 2u32)), h(&(2u32, 1u32)));
        // Keys that differ in one word spread over the low bits a table uses: 4096 consecutive
        // integers fill at least 4/5 of 4096 buckets (a uniform hash fills about 63 %).
        let mut used = std::collections::BTreeSet::new();
        for i in 0..4096u64 {
            used.insert(h(&i) & 4095);
        }
        assert!(used.len() > 2400, "{} buckets", used.len());
        let mut high = std::collections::BTreeSet::new();
        for i in 0..4096u64 {
            high.insert(h(&i) >> 57);
        }
        assert_eq!(high.len(), 128, "the top seven bits (hashbrown's tags) vary");
    }

    #[test]
    fn maps_work() {
        let mut m: FastMap<String, usize> = FastMap::default();
        for i in 0..1000 {
            m.insert(format!("k{i}"), i);
        }
        assert!((0..1000).all(|i| m[&format!("k{i}")] == i));
        let s: FastSet<u32> = (0..10).collect();
        assert!(s.contains(&7) && !s.contains(&10));
    }
}
