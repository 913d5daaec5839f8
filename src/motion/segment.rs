//! Segment decomposition (paper Problem 3, formulas (11)-(12); MATH.md §3).
//!
//! A segment joins two boundary states in local time `t in [0, T]`. Per axis the boundary
//! conditions are linear equations in the input coefficients (see [`super::dynamics`]).
//!
//! **Scalable segments** (every boundary derivative of order >= 1 is zero at both ends, e.g.
//! rest to rest): substituting `t = T s` shows that the solutions for duration `T` are exactly
//! `x(t) = x0 + P(t / T)` where `P` solves the problem for `T = 1`. So the *path* does not depend
//! on `T`, the `j`-th derivative is `P^(j)(s) / T^j`, and a bound `lo <= x^(j) <= hi` holds for
//! every time iff `T^j >= max P^(j) / hi` and `T^j >= min P^(j) / lo` (where those are positive).
//! The minimal duration is then an exact algebraic number (e.g. `sqrt(12)` for the paper's
//! `|a| <= 1`, `d = 1`). When the boundary conditions determine `P` (the paper's class: rest to
//! rest, `a(0) = 0`, `r = 2`, giving `P = d (4 s^3 - 3 s^4)`; also `r = 1` with a free `a(0)`,
//! giving `P = d (3 s^2 - 2 s^3)`), the decision is complete: the path is fixed, so a collision
//! can be fixed by no duration.
//!
//! **Other segments** (free coefficients, or non-zero boundary velocities): an exact search over
//! simple candidate coefficients and durations; every candidate is certified exactly, and when
//! none passes the answer is "unknown" with the reason, never a guess.

use super::dynamics;
use super::linear::{self, Affine};
use super::model::{InitialAcceleration, Problem, State};
use crate::algebraic::Real;
use crate::arith::{Interval, Rat, Rel};
use crate::budget::Budget;
use crate::error::Result;
use crate::logic::{Atom, Formula};
use crate::poly::{MPoly, Monomial, UPoly, Var};
use crate::qe::{decide_interval, Quantifier};

/// Candidate values tried for each free coefficient, simplest first.
const FREE_CANDIDATES: [(i64, i64); 11] = [(0, 1), (1, 1), (-1, 1), (2, 1), (-2, 1), (4, 1), (-4, 1), (1, 2), (-1, 2), (8, 1), (-8, 1)];
/// Candidate durations for segments whose shape depends on the duration.
const DURATION_CANDIDATES: [(i64, i64); 12] = [(1, 1), (2, 1), (4, 1), (8, 1), (16, 1), (32, 1), (64, 1), (1, 2), (1, 4), (128, 1), (3, 2), (3, 1)];
/// At most this many free-coefficient combinations per segment.
const MAX_COMBINATIONS: usize = 400;

/// The minimal duration of a scalable segment.
#[derive(Debug, Clone)]
pub enum MinDuration {
    /// No bound limits the duration: every `T > 0` works (the infimum 0 is not attained).
    Unconstrained,
    /// The exact minimum (attained: the bounds are closed).
    Exact(Real),
    /// The minimum lies in `[lower, upper]`; `upper` is certified to work (used when the
    /// profile's extremes are irrational).
    Bracket { lower: Rat, upper: Rat },
    /// No duration satisfies the bounds (e.g. a maximum velocity of 0 on an axis that must move).
    Impossible(String),
}

/// Which input coefficients are unknowns (the others are fixed to 0 by `a(0) = 0`).
pub fn unknown_mask(p: &Problem) -> Vec<bool> {
    let r = p.input_degree;
    let mut mask = vec![true; r + 1];
    if p.initial_acceleration == InitialAcceleration::Zero {
        // acceleration = x''; the input is x^(k): k = 1 -> u'(0) = c1, k = 2 -> u(0) = c0.
        match p.integrators {
            1 if r >= 1 => mask[1] = false,
            2 => mask[0] = false,
            _ => {}
        }
    }
    mask
}

/// Solve the boundary equations of one axis for duration `t`: the affine set of input
/// coefficient vectors (length r + 1).
///
/// `from` and `to` hold the derivatives `0 .. k-1` of the boundary states; an extra entry `k`
/// (a segment of a two-integrator chain under `"continuity": "acceleration"`, see
/// [`Problem::shares_input`]) is the input's value at that end: `u(0) = c_0` and
/// `u(T) = sum_j c_j T^j` join the equations.
pub fn solve_axis(p: &Problem, from: &[Rat], to: &[Rat], t: &Rat) -> Option<Affine> {
    let (k, r) = (p.integrators, p.input_degree);
    let mut a = Vec::new();
    let mut b = Vec::new();
    for (i, (coefs, constant)) in dynamics::end_state_rows(k, r, &from[..k], t).into_iter().enumerate() {
        a.push(coefs);
        b.push(&to[i] - &constant);
    }
    if let Some(u0) = from.get(k) {
        let mut row = vec![Rat::zero(); r + 1];
        row[0] = Rat::one();
        a.push(row);
        b.push(u0.clone());
    }
    if let Some(u1) = to.get(k) {
        a.push((0..=r).map(|j| t.pow_u(j as u32)).collect());
        b.push(u1.clone());
    }
    for (j, free) in unknown_mask(p).iter().enumerate() {
        if !free {
            let mut row = vec![Rat::zero(); r + 1];
            row[j] = Rat::one();
            a.push(row);
            b.push(Rat::zero());
        }
    }
    linear::solve(&a, &b, r + 1)
}

/// Whether a segment is scalable: all boundary derivatives of order >= 1 vanish at both ends.
pub fn is_scalable(a: &State, b: &State) -> bool {
    a.derivs[1..].iter().chain(b.derivs[1..].iter()).all(|v| v.iter().all(|x| x.is_zero()))
}

/// Derivative `j` of `p`.
pub fn nth_derivative(p: &UPoly, j: usize) -> UPoly {
    let mut q = p.clone();
    for _ in 0..j {
        q = q.derivative();
    }
    q
}

/// The position polynomial (in local time) of one axis for input coefficients `c`, from the
/// initial state `initial` (derivatives `0 .. k-1`; an extra entry, the input's value at the
/// start, is not part of the state and is ignored).
pub fn position_from_input(k: usize, c: &[Rat], initial: &[Rat]) -> UPoly {
    dynamics::integrate(k, &UPoly::new(c.to_vec()), &initial[..k]).swap_remove(0)
}

/// `x0 + P(t / T)`.
///
/// # Errors
/// [`crate::Error::Budget`] (stage `"planning"`) when the scaled coefficients, which grow by
/// `i * bits(T)` bits in degree `i`, would not fit the budget: they are charged first.
pub fn scaled(x0: &Rat, profile: &UPoly, t: &Rat, budget: &Budget) -> Result<UPoly> {
    charge_scale(profile, t, budget)?;
    let inv = t.recip().expect("positive duration");
    Ok(&profile.scale_var(&inv) + &UPoly::constant(x0.clone()))
}

/// Charge `p(k x)` for a rational `k` before it is built: coefficient `i` is multiplied by
/// `k^i` (a number of `i * bits(k)` bits) and normalised by a gcd, so about
/// `n * (b + n bits(k))^2` word operations and `n * (b + n bits(k))` words in all.
pub(crate) fn charge_scale(p: &UPoly, k: &Rat, budget: &Budget) -> Result<()> {
    use crate::budget::cost;
    let n = p.coeffs().len() as u64;
    let b = p.coeffs().iter().map(|c| c.bit_len() as u64).max().unwrap_or(0);
    let grown = b.saturating_add(n.saturating_mul(k.bit_len() as u64));
    budget.alloc("planning", 2 * u128::from(n) * u128::from(cost::limbs(grown)))?;
    budget.charge_words("planning", u128::from(n) * cost::mul(grown, grown))?;
    Ok(())
}

/// Exact extremes (min, max) of `g` on `[0, 1]` when every extreme point is rational.
fn rational_extremes(g: &UPoly, budget: &Budget) -> Result<Option<(Rat, Rat)>> {
    let mut vals = vec![g.eval(&Rat::zero()), g.eval(&Rat::one())];
    let dg = g.derivative();
    if !dg.is_zero() {
        for (r, _) in Real::roots_of(&dg, budget)? {
            if r.cmp_rat_budgeted(&Rat::zero(), budget)?.is_gt() && r.cmp_rat_budgeted(&Rat::one(), budget)?.is_lt() {
                match r.as_rat() {
                    Some(q) => vals.push(g.eval(q)),
                    None => return Ok(None),
                }
            }
        }
    }
    let min = vals.iter().min().cloned().expect("non-empty");
    let max = vals.iter().max().cloned().expect("non-empty");
    Ok(Some((min, max)))
}

/// The positive real `c^(1/j)` for a rational `c > 0`.
fn positive_root(c: &Rat, j: usize, budget: &Budget) -> Result<Real> {
    if j == 1 {
        return Ok(Real::from_rat(c.clone()));
    }
    // T^j - c
    let mut coeffs = vec![Rat::zero(); j + 1];
    coeffs[0] = -c.clone();
    coeffs[j] = Rat::one();
    // The roots come sorted: the last one is the largest, positive since c > 0.
    let roots = Real::roots_of(&UPoly::new(coeffs), budget)?;
    let r = roots.into_iter().map(|(r, _)| r).next_back().expect("c > 0 has a positive j-th root");
    debug_assert!(r.sign() == crate::arith::Sign::Positive);
    Ok(r)
}

/// Whether the bounds hold for every time for profiles `ps` (per axis, on `[0, 1]`) and
/// duration `t`: `lo T^j <= P^(j)(s) <= hi T^j` for all `s in [0, 1]`.
fn bounds_hold(p: &Problem, ps: &[UPoly], t: &Rat, budget: &Budget) -> Result<bool> {
    let s = Var::new("s");
    let unit = Interval::closed(Real::from_rat(Rat::zero()), Real::from_rat(Rat::one()));
    for (j, bounds) in [(1usize, &p.velocity_bounds), (2usize, &p.acceleration_bounds)] {
        for (axis, b) in bounds.iter().enumerate() {
            let Some((lo, hi)) = b else { continue };
            let g = MPoly::from_upoly(&nth_derivative(&ps[axis], j), s);
            budget.charge_words("planning", crate::budget::cost::mul(t.bit_len() as u64 * j as u64, t.bit_len() as u64 * j as u64))?;
            let tj = t.pow_u(j as u32);
            let phi = Formula::And(vec![
                Formula::Atom(Atom { poly: &g - &MPoly::constant(hi * &tj), rel: Rel::Le }),
                Formula::Atom(Atom { poly: &g - &MPoly::constant(lo * &tj), rel: Rel::Ge }),
            ]);
            if !decide_interval(Quantifier::Forall, s, &phi, &unit, budget)?.holds {
                return Ok(false);
            }
        }
    }
    Ok(true)
}

/// The minimal duration for profiles `ps` (per axis, on `[0, 1]`) under the problem's bounds.
pub fn min_duration(p: &Problem, ps: &[UPoly], budget: &Budget) -> Result<MinDuration> {
    let mut best: Option<Real> = None;
    let mut irrational = false;
    for (j, bounds, name) in [(1usize, &p.velocity_bounds, "velocity"), (2usize, &p.acceleration_bounds, "acceleration")] {
        for (axis, b) in bounds.iter().enumerate() {
            let Some((lo, hi)) = b else { continue };
            let g = nth_derivative(&ps[axis], j);
            if g.is_zero() {
                continue;
            }
            let Some((gmin, gmax)) = rational_extremes(&g, budget)? else {
                irrational = true;
                continue;
            };
            let var = p.variables[axis];
            for (extreme, bound, side) in [(&gmax, hi, "max"), (&gmin, lo, "min")] {
                let needs = if side == "max" { extreme.is_positive() } else { extreme.is_negative() };
                if !needs {
                    continue;
                }
                let same_sign = if side == "max" { bound.is_positive() } else { bound.is_negative() };
                if !same_sign {
                    return Ok(MinDuration::Impossible(format!(
                        "the {name} on axis {var} must reach {} a positive multiple of {extreme} but its bound {side} is {bound}",
                        if side == "max" { "up to" } else { "down to" }
                    )));
                }
                let c = extreme / bound;
                let tau = positive_root(&c, j, budget)?;
                let larger = match &best {
                    Some(b) => tau.cmp_budgeted(b, budget)?.is_gt(),
                    None => true,
                };
                if larger {
                    best = Some(tau);
                }
            }
        }
    }
    if !irrational {
        return Ok(match best {
            None => MinDuration::Unconstrained,
            Some(t) => MinDuration::Exact(t),
        });
    }
    // Some profile has irrational extremes: bracket the minimum by exact bisection.
    let mut lower = match &best {
        Some(t) => t.enclosure().0.max(Rat::zero()),
        None => Rat::zero(),
    };
    let mut upper = Rat::one();
    let mut guard = 0;
    while !bounds_hold(p, ps, &upper, budget)? {
        lower = upper.clone();
        upper = &upper * &Rat::from_i64(2);
        guard += 1;
        if guard > 200 {
            return Ok(MinDuration::Impossible("no duration up to 2^200 satisfies the bounds".into()));
        }
    }
    let width = Rat::frac(1, 1000);
    while &upper - &lower > width {
        let mid = Rat::midpoint(&lower, &upper);
        if bounds_hold(p, ps, &mid, budget)? {
            upper = mid;
        } else {
            lower = mid;
        }
    }
    Ok(MinDuration::Bracket { lower, upper })
}

/// A rational duration at or just above the minimum, and how it was chosen.
///
/// # Errors
/// [`crate::Error::Budget`] when the budget runs out choosing the simplest rational.
pub fn choose_duration(m: &MinDuration, budget: &Budget) -> Result<Option<(Rat, String)>> {
    Ok(match m {
        MinDuration::Unconstrained => Some((Rat::one(), "no velocity or acceleration bound limits the duration (every T > 0 meets the bounds); chose T = 1".into())),
        MinDuration::Exact(t) => match t.as_rat() {
            Some(q) => Some((q.clone(), "the minimal duration itself (it is rational)".into())),
            None => {
                let above = t.add_rat_budgeted(&Rat::frac(1, 1000), budget)?;
                Some((Real::simplest_between_budgeted(t, &above, budget)?, "the simplest rational in (T_min, T_min + 1/1000)".into()))
            }
        },
        MinDuration::Bracket { upper, .. } => Some((upper.clone(), "the certified upper end of the bracket [lower, upper] of width <= 1/1000 found by exact bisection".into())),
        MinDuration::Impossible(_) => None,
    })
}

/// Human-friendly exact form of a real: `sqrt(12)` for roots of `a x^2 - b`, else its Display.
pub fn nice_real(r: &Real) -> String {
    if let Some(q) = r.as_rat() {
        return q.to_string();
    }
    if let Some(p) = r.defining_poly() {
        let c = p.coeffs();
        // The sign needs one evaluation at 0 at most (no refinement): no budget is needed.
        if c.len() == 3 && c[1].is_zero() && r.sign() == crate::arith::Sign::Positive {
            let v = Rat::new(-c[0].clone(), c[2].clone());
            return format!("sqrt({v})");
        }
    }
    r.to_string()
}

/// The paper's parameter naming: input coefficients of axis `i` are `a0, a1, ...` for `i = 0`,
/// `b0, ...` for 1, `c0, ...` for 2.
pub fn coeff_var(axis: usize, j: usize) -> Var {
    let letter = ["a", "b", "c"][axis.min(2)];
    Var::new(&format!("{letter}{j}"))
}

/// The boundary equations of a segment as a formula in the duration `T` and the input
/// coefficients (exact, any segment): `T > 0`, one equation per axis and state component, and
/// `c = 0` for the coefficients fixed by `a(0) = 0`.
pub fn boundary_formula(p: &Problem, from: &State, to: &State) -> Formula {
    let tv = Var::new("T");
    let (k, r) = (p.integrators, p.input_degree);
    let mut parts = vec![Formula::Atom(Atom { poly: MPoly::var(tv), rel: Rel::Gt })];
    for axis in 0..p.dimension {
        let c: Vec<MPoly> = (0..=r).map(|j| MPoly::var(coeff_var(axis, j))).collect();
        let s: Vec<MPoly> = (0..k).map(|i| MPoly::constant(from.derivs[i][axis].clone())).collect();
        let ds = dynamics::chain(k, &c, &s, tv);
        for i in 0..k {
            let eq = &ds[i] - &MPoly::constant(to.derivs[i][axis].clone());
            parts.push(Formula::Atom(Atom { poly: eq, rel: Rel::Eq }));
        }
        // The input's values at the ends, where given (acceleration continuity, two integrators).
        for (end, state) in [(Rat::zero(), from), (Rat::one(), to)] {
            if let Some(u) = state.derivs.get(k) {
                let at = if end.is_zero() { ds[k].subst_rat(tv, &end) } else { ds[k].clone() };
                parts.push(Formula::Atom(Atom { poly: &at - &MPoly::constant(u[axis].clone()), rel: Rel::Eq }));
            }
        }
        for (j, free) in unknown_mask(p).iter().enumerate() {
            if !free {
                parts.push(Formula::Atom(Atom { poly: MPoly::var(coeff_var(axis, j)), rel: Rel::Eq }));
            }
        }
    }
    Formula::And(parts)
}

/// The duration condition of a scalable segment with profiles `ps`, as a formula in `T`.
pub fn duration_formula(p: &Problem, ps: &[UPoly], budget: &Budget) -> Result<Formula> {
    let tv = Var::new("T");
    let s = Var::new("s");
    let mut parts = Vec::new();
    for (j, bounds) in [(1usize, &p.velocity_bounds), (2usize, &p.acceleration_bounds)] {
        for (axis, b) in bounds.iter().enumerate() {
            let Some((lo, hi)) = b else { continue };
            let g = nth_derivative(&ps[axis], j);
            if g.is_zero() {
                continue;
            }
            let tj = MPoly::term(Rat::one(), Monomial::var(tv, j as u32));
            match rational_extremes(&g, budget)? {
                Some((gmin, gmax)) => {
                    // hi T^j - gmax >= 0 and gmin - lo T^j >= 0
                    if !(gmax.is_zero() && !hi.is_negative()) {
                        parts.push(Formula::Atom(Atom { poly: &tj.scale(hi) - &MPoly::constant(gmax), rel: Rel::Ge }));
                    }
                    if !(gmin.is_zero() && !lo.is_positive()) {
                        parts.push(Formula::Atom(Atom { poly: &MPoly::constant(gmin) - &tj.scale(lo), rel: Rel::Ge }));
                    }
                }
                None => {
                    let gs = MPoly::from_upoly(&g, s);
                    let body = Formula::Implies(
                        Box::new(Formula::And(vec![
                            Formula::Atom(Atom { poly: -&MPoly::var(s), rel: Rel::Le }),
                            Formula::Atom(Atom { poly: &MPoly::var(s) - &MPoly::one(), rel: Rel::Le }),
                        ])),
                        Box::new(Formula::And(vec![
                            Formula::Atom(Atom { poly: &gs - &tj.scale(hi), rel: Rel::Le }),
                            Formula::Atom(Atom { poly: &gs - &tj.scale(lo), rel: Rel::Ge }),
                        ])),
                    );
                    parts.push(Formula::Forall(vec![s], Box::new(body)));
                }
            }
        }
    }
    Ok(Formula::And(parts))
}

/// Free-coefficient combinations to try, simplest first, for `dims[i]` free directions on axis i.
pub fn combinations(dims: &[usize]) -> Vec<Vec<Vec<Rat>>> {
    let total: usize = dims.iter().sum();
    let cands: Vec<Rat> = FREE_CANDIDATES.iter().map(|&(n, d)| Rat::frac(n, d)).collect();
    let mut out: Vec<Vec<Rat>> = Vec::new();
    // Enumerate vectors of indices into cands, by increasing max index.
    let mut frontier: Vec<Vec<usize>> = vec![vec![0; total]];
    let mut seen = std::collections::HashSet::new();
    while let Some(v) = frontier.first().cloned() {
        frontier.remove(0);
        if !seen.insert(v.clone()) {
            continue;
        }
        out.push(v.iter().map(|&i| cands[i].clone()).collect());
        if out.len() >= MAX_COMBINATIONS {
            break;
        }
        for pos in 0..total {
            if v[pos] + 1 < cands.len() {
                let mut w = v.clone();
                w[pos] += 1;
                frontier.push(w);
            }
        }
        frontier.sort_by_key(|w| (w.iter().copied().max().unwrap_or(0), w.iter().sum::<usize>()));
    }
    // Split each flat vector per axis.
    out.into_iter()
        .map(|flat| {
            let mut parts = Vec::with_capacity(dims.len());
            let mut at = 0;
            for &d in dims {
                parts.push(flat[at..at + d].to_vec());
                at += d;
            }
            parts
        })
        .collect()
}

/// `particular + sum coeffs[i] * directions[i]`.
pub fn affine_point(a: &Affine, coeffs: &[Rat]) -> Vec<Rat> {
    let mut x = a.particular.clone();
    for (c, d) in coeffs.iter().zip(&a.directions) {
        for (xi, di) in x.iter_mut().zip(d) {
            *xi += c * di;
        }
    }
    x
}

/// Candidate durations for segments whose shape depends on the duration.
pub fn duration_candidates() -> Vec<Rat> {
    DURATION_CANDIDATES.iter().map(|&(n, d)| Rat::frac(n, d)).collect()
}

