//! Polynomials over Q: dense univariate ([`UPoly`], and [`ZPoly`] over Z for root isolation) and
//! sparse multivariate ([`MPoly`]) in interned variables ([`Var`]).
//!
//! Coefficients are stored lowest degree first everywhere. Printing writes the highest degree
//! first in the qeplan grammar (`3/4*x^2 - y + 1`), which the formula parser reads back.

mod mpoly;
mod print;
mod upoly;
mod var;
mod zpoly;

pub use mpoly::{Composer, MPoly, Monomial, PowBounds};
pub use linalg::{bareiss_det, div_exact};
pub use print::format_univariate;
pub use upoly::UPoly;
pub use var::Var;
pub use zpoly::ZPoly;

// Algorithms (each file adds `impl` blocks and free functions to the types above).
pub mod gcd;
mod linalg;
mod order;
pub mod parse;
pub mod resultant;
pub mod sqfree;
