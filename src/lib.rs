//! qeplan: an exact motion-planning feasibility checker built on real quantifier elimination.
//!
//! Layers point one way; a module uses only what stands to its left:
//!
//! ```text
//! arith → syntax → poly → roots → algebraic → logic → qe → api → wasm (shim)
//!           budget and error are used by all
//! ```
//!
//! * [`arith`]: integers, rationals, dyadic rationals, intervals, signs and relations
//!   (the only module that names the big-number crate).
//! * [`syntax`]: the lexer and token cursor shared by the polynomial and formula grammars, with
//!   positions, hints and the limits on the text.
//! * [`poly`]: dense univariate polynomials over Q and Z, sparse multivariate polynomials over Q,
//!   gcd, resultants, subresultants, square-free decomposition, parsing and printing.
//! * [`roots`]: root bounds, Descartes / Vincent–Collins–Akritas isolation, Sturm sequences,
//!   refinement and multiplicities.
//! * [`algebraic`]: real algebraic numbers (square-free primitive integer polynomial plus an
//!   isolating interval), exact comparison and sign evaluation.
//! * [`logic`]: the formula language (AST, parser with line/column errors, printer, evaluator).
//! * [`qe`]: decision procedures; in this release the exact one-variable decision.
//! * [`api`]: plain-Rust, serde-shaped entry points used by the CLI and the wasm shim.
//!
//! No floating-point number ever decides a sign, a root count or a truth value: floats appear
//! only as labelled approximations for display.

pub mod arith;
pub mod budget;
pub mod error;
pub mod syntax;
pub mod poly;
pub mod roots;
pub mod algebraic;
pub mod logic;
pub mod qe;
pub mod motion;
pub mod api;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

pub use budget::{Budget, BudgetExceeded};
pub use error::{Error, Result};
