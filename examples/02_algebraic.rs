//! Example 2: exact real algebraic numbers.
//!
//! Run with `cargo run --release --example 02_algebraic`. Builds roots of polynomials, compares
//! them exactly (including two representations of the same number), evaluates polynomial signs
//! at them, and picks simple rationals between them, e.g. as sample points for a
//! one-variable decision procedure.

use qeplan::algebraic::Real;
use qeplan::arith::Rat;
use qeplan::budget::Budget;
use qeplan::poly::{UPoly, ZPoly};

fn main() {
    // Roots of (x^2 - 2)(x^3 - x - 1)(2x - 1)^2.
    let p = &(&UPoly::from_i64s(&[-2, 0, 1]) * &UPoly::from_i64s(&[-1, -1, 0, 1])) * &UPoly::from_i64s(&[-1, 2]).pow(2);
    println!("p = {p}");
    let roots = Real::roots_of(&p, &Budget::default()).expect("within the default budget");
    for (x, m) in &roots {
        // Display shows the current interval; to_decimal refines it, so print it first.
        let shown = x.to_string();
        println!("  {shown}  ~ {}  (multiplicity {m})", x.to_decimal(15));
    }

    // Sample points: one rational in each open interval between consecutive roots.
    let samples: Vec<Rat> = roots.windows(2).map(|w| Real::simplest_between(&w[0].0, &w[1].0)).collect();
    println!("simplest rationals between consecutive roots: {}", samples.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", "));

    // The same number, sqrt 2, from two different polynomials.
    let a = Real::sqrt_of_rat(&Rat::from_i64(2)).expect("non-negative");
    // x^4 - 5x^2 + 4 = (x^2 - 1)(x^2 - 4) has no root in (13/10, 3/2): refused.
    let none = Real::try_from_root(&ZPoly::from_i64s(&[4, 0, -5, 0, 1]), Rat::frac(13, 10), Rat::frac(3, 2));
    println!("a root of x^4 - 5x^2 + 4 in (13/10, 3/2)? {}", none.map_or("none".to_string(), |x| x.to_string()));
    let c = Real::from_root(&ZPoly::from_i64s(&[-4, 0, 0, 0, 1]), Rat::zero(), Rat::from_i64(10)); // x^4 - 4
    // Comparisons refine, so they take a budget (and may run out for very close numbers).
    let budget = Budget::default();
    println!("sqrt 2 == root of x^4 - 4 in (0, 10): {}", a.eq_budgeted(&c, &budget).expect("within budget"));
    println!("plastic number (root of x^3 - x - 1) < sqrt 2: {}", roots[2].0.cmp_budgeted(&a, &budget).expect("within budget").is_lt());

    // Exact signs of polynomials at algebraic numbers.
    let q = UPoly::from_i64s(&[-1_414_213_562, 1_000_000_000]); // 10^9 x - 1414213562
    println!("sign of {q} at sqrt 2: {:?}", a.sign_of(&q));
    println!("sign of x^4 - 4 at sqrt 2: {:?}", a.sign_of(&UPoly::from_i64s(&[-4, 0, 0, 0, 1])));
}
