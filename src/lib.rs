//! qeplan: an exact motion-planning feasibility checker built on real quantifier elimination.
//!
//! Layers point one way; a module uses only what stands to its left:
//!
//! ```text
//! arith → syntax → poly → roots → algebraic → logic → qe → motion → api → wasm (shim)
//!                   budget and error are used by all
//! ```
//!
//! The map: [`arith`] holds the exact numbers (`Int`, `Rat`, dyadic rationals, intervals, signs,
//! relations, unions of rational intervals; the only module that names the big-number crate);
//! [`syntax`] the lexer and cursor shared by the polynomial and formula grammars, with positions
//! and hints; [`poly`] dense univariate polynomials over Q and Z and sparse multivariate ones
//! over Q, with gcds, resultants, square-free decomposition and the polynomial grammar;
//! [`roots`] real root isolation (Descartes / Vincent–Collins–Akritas, Sturm) and refinement;
//! [`algebraic`] real algebraic numbers (a square-free primitive integer polynomial and an
//! isolating interval) with exact comparison and signs; [`logic`] the formula language (AST,
//! parser, printers for qeplan, QEPCAD B and SMT-LIB, evaluator); [`qe`] the decision procedures
//! and quantifier elimination (the exact one-variable decision, normal forms, linear equations,
//! virtual substitution and the driver that dispatches between them, with answers and witness
//! points); [`motion`] the planning problem, its validation, the dynamics, the segment decision
//! with exact minimal durations, the planner (`plan`, a typed output) and the exact certificate
//! of any piecewise-polynomial trajectory (`verify`); [`api`] the serde request and reply types
//! (it owns the wire format) used by the CLI (`src/main.rs`) and by `wasm`, the thin
//! `cfg(target_arch = "wasm32")` shim the page (`www/`) runs in a worker. [`budget`] and
//! [`error`] are the cooperative work budget and the error type every layer returns.
//!
//! No floating-point number ever decides a sign, a root count or a truth value: floats appear
//! only as labelled approximations for display.

pub mod arith;
pub mod budget;
pub mod hash;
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
