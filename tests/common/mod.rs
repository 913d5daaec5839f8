//! Shared test helpers: a small seeded generator with degenerate-biased choices.
//!
//! Every property test prints its seed; set `QEPLAN_SEED` to replay one and `QEPLAN_CASES` to
//! run more or fewer cases.
#![allow(dead_code)]

use qeplan::arith::{Int, Rat};
use qeplan::poly::UPoly;

/// splitmix64: tiny, fast, good enough for test-case generation.
pub struct Gen {
    state: u64,
}

impl Gen {
    /// A generator seeded from `QEPLAN_SEED` or from `default_seed`; prints the seed.
    pub fn new(test: &str, default_seed: u64) -> Gen {
        let seed = std::env::var("QEPLAN_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(default_seed);
        eprintln!("{test}: seed {seed} (replay with QEPLAN_SEED={seed})");
        Gen { state: seed }
    }
    pub fn u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^ (z >> 31)
    }
    /// Uniform in `0..n` (`n > 0`).
    pub fn below(&mut self, n: u64) -> u64 {
        self.u64() % n
    }
    pub fn range(&mut self, lo: i64, hi: i64) -> i64 {
        lo + self.below((hi - lo + 1) as u64) as i64
    }
    pub fn chance(&mut self, num: u64, den: u64) -> bool {
        self.below(den) < num
    }
    pub fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len() as u64) as usize]
    }
    /// An integer biased to 0, ±1, ±2 and small values, sometimes large.
    pub fn int(&mut self) -> Int {
        match self.below(10) {
            0 => Int::zero(),
            1 => Int::from(*self.pick(&[1i64, -1, 2, -2])),
            2..=6 => Int::from(self.range(-10, 10)),
            7 | 8 => Int::from(self.range(-1000, 1000)),
            _ => {
                let a = Int::from(self.u64() >> 1);
                let b = Int::from(self.u64());
                let v = a * b;
                if self.chance(1, 2) { -v } else { v }
            }
        }
    }
    /// A rational biased to simple values (0, ±1, ±1/2, small fractions).
    pub fn rat(&mut self) -> Rat {
        match self.below(8) {
            0 => Rat::zero(),
            1 => Rat::from_i64(*self.pick(&[1i64, -1, 2, -2])),
            2 => Rat::frac(*self.pick(&[1i64, -1, 3, -3]), 2),
            3..=5 => Rat::frac(self.range(-20, 20), self.range(1, 12)),
            _ => {
                let d = loop {
                    let d = self.int();
                    if !d.is_zero() {
                        break d;
                    }
                };
                Rat::new(self.int(), d)
            }
        }
    }
    /// A univariate polynomial of degree at most `max_deg`, often with repeated or rational
    /// roots (built as a product of small factors).
    pub fn upoly(&mut self, max_deg: usize) -> UPoly {
        if self.chance(1, 2) {
            // product of linear and quadratic factors, some repeated
            let mut p = UPoly::constant(Rat::from_i64(self.range(1, 3)));
            while p.degree().unwrap_or(0) < max_deg {
                let f = if self.chance(2, 3) {
                    UPoly::new(vec![-self.rat(), Rat::one()])
                } else {
                    UPoly::new(vec![self.rat(), self.rat(), Rat::one()])
                };
                let e = if self.chance(1, 4) { 2 } else { 1 };
                let q = &p * &f.pow(e);
                if q.degree().unwrap_or(0) > max_deg {
                    break;
                }
                p = q;
                if self.chance(1, 4) {
                    break;
                }
            }
            p
        } else {
            let d = self.below(max_deg as u64 + 1) as usize;
            let mut c: Vec<Rat> = (0..=d).map(|_| if self.chance(1, 3) { Rat::zero() } else { self.rat() }).collect();
            if let Some(last) = c.last_mut() {
                if last.is_zero() {
                    *last = Rat::one();
                }
            }
            UPoly::new(c)
        }
    }
}

/// Number of cases for a property test: `QEPLAN_CASES` or `default`.
pub fn cases(default: usize) -> usize {
    std::env::var("QEPLAN_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

/// The Python interpreter that has the test oracles (z3-solver, sympy): `QEPLAN_PYTHON` when
/// set, else the repository's virtual environment `.venv` (made by `scripts/setup.sh`, since
/// Debian's system Python refuses `pip install`), else `python3` from `PATH`.
pub fn python() -> std::ffi::OsString {
    if let Some(p) = std::env::var_os("QEPLAN_PYTHON") {
        return p;
    }
    let venv = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python3");
    if venv.exists() {
        venv.into_os_string()
    } else {
        "python3".into()
    }
}
