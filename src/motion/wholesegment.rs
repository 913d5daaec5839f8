//! The whole-segment sentence of a curved family (issue 12): no finite time set, every time of
//! the segment at once, for the QE engine's complete method (CAD) when the refinement over
//! finite time sets does not close.
//!
//! A free duration whose witnesses escape every finite set of fractions (Figure 1 with
//! `a(0) = 0` arriving with velocity `(0, -4)`: every duration meets the disk, at a fraction
//! that tends to 0 as `T` grows) has no time-set certificate. The sentence itself has one
//! universal variable, the fraction `s = t/T`, and is decided exactly:
//!
//! `ex z: T(z) > 0 and all s: (s < 0 or s > 1 or (outside every obstacle, inside the workspace and within the bounds at X(z, s)))`
//!
//! **Encoding** (low degrees, as [`super::freeduration`]): the time change `X(s) = x(sT)` turns
//! the chain into `X^(k)(s) = sum_j A_j s^j` with the scaled coefficients `A_j = c_j T^(j+k)`
//! and the initial state `X^(m)(0) = T^m x0^(m)`; the end state `X^(m)(1) = T^m x1^(m)` and
//! `a(0) = 0` (`A_0 = 0`) are then linear in `(A, T)` for chains of at most two integrators (or
//! any chain at a fixed duration). Their exact solution over Q is an affine set in parameters
//! `z`, each named after the unknown it stands for (`T`, `A2`, ...), and `X` is affine in `z`,
//! of degree `r + k` in `s`. The bounds are multiplied out by the positive `T` and `T^2`:
//! `lo T <= X'(s) <= hi T`, `lo T^2 <= X''(s) <= hi T^2`.
//!
//! Three cases, as the time-set certificates ([`super::certificate`]):
//! - a free duration the shape depends on: `T` one more unknown, the bounds included (the
//!   sentence is exact: true iff some member of some duration is feasible);
//! - a fixed duration: `T` that number, the bounds included (exact);
//! - rest to rest with a free duration: `T = 1` (the time change carries every duration's family
//!   to this one) and the bounds left out (a long enough duration meets them; a relaxation, so
//!   false is still a proof).
//!
//! Waypoint states shared under continuity ([`Shared`], `"continuity": "velocity"`) are
//! unknowns too: through `W_m = T^m x^(m)` (named `w_start{m}_{axis}`, `w_end{m}_{axis}`) the
//! boundary equations stay linear, and the duration is then an unknown (a fixed one stays
//! fixed). This is the segment alone with its neighbours' constraints dropped, a relaxation of
//! the coupled problem: false proves the coupled problem infeasible, true proves nothing.
//!
//! The sentence is built here from the problem alone ([`super::dynamics::chain`], the boundary
//! states, the regions): the planner's search is not involved, and `verify` rebuilds it with this
//! same construction to re-decide it ([`super::certificate`]).

use super::dynamics;
use super::linear;
use super::model::{Problem, State};
use super::segment as sg;
use crate::arith::{Rat, Rel};
use crate::budget::Budget;
use crate::error::{Error, Result};
use crate::logic::Formula;
use crate::poly::{MPoly, Var};

/// How the duration enters the sentence.
#[derive(Debug, Clone, PartialEq)]
pub enum DurationRole {
    /// An unknown `T > 0` (a free duration the family's shape depends on).
    Free,
    /// The segment's fixed duration.
    Fixed(Rat),
    /// `T = 1`, rest to rest with a free duration (the time change).
    Scaled,
}

/// Which boundary derivatives of a segment are unknowns: its waypoint states shared under
/// continuity (`from[m]`, `to[m]` for the derivative of order `m`; positions are never shared).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Shared {
    pub from: Vec<bool>,
    pub to: Vec<bool>,
}

impl Shared {
    /// The shared states of segment `i` of `p` ([`Problem::shares`]).
    pub fn of(p: &Problem, i: usize) -> Shared {
        Shared { from: (0..p.integrators).map(|m| p.shares(i, m)).collect(), to: (0..p.integrators).map(|m| p.shares(i + 1, m)).collect() }
    }
    /// Whether any boundary derivative is an unknown.
    pub fn any(&self) -> bool {
        self.from.iter().chain(&self.to).any(|b| *b)
    }
    fn at(v: &[bool], m: usize) -> bool {
        v.get(m).copied().unwrap_or(false)
    }
}

/// The sentence and what it is made of.
#[derive(Debug, Clone)]
pub struct WholeSegment {
    /// The closed sentence (`false` when the boundary equations have no solution).
    pub sentence: Formula,
    /// The parameters of the boundary equations' solution, outermost first.
    pub params: Vec<Var>,
    pub role: DurationRole,
    /// The duration as an affine polynomial in the parameters.
    pub duration: MPoly,
    /// Per axis, the scaled input coefficients `A_j` as affine polynomials in the parameters.
    pub scaled_input: Vec<Vec<MPoly>>,
    /// Whether the bounds are part of the sentence.
    pub with_bounds: bool,
    /// Whether the boundary equations have a solution (else the sentence is `false`: no input of
    /// this degree joins the two states, for any duration covered).
    pub consistent: bool,
    /// Whether shared waypoint states are unknowns (the sentence is then a relaxation of the
    /// coupled problem).
    pub coupled: bool,
    /// The conjuncts of the body at the fraction `s` (every region and bound, `and`s
    /// flattened), and `T(z) > 0` for a free duration: what [`WholeSegment::parts`] splits.
    conjuncts: Vec<Formula>,
    positivity: Option<Formula>,
}

/// The fraction of the segment, the universal variable.
pub fn fraction_var() -> Var {
    Var::new("s")
}

/// The scaled coefficient `A_j` of an axis (`A`, `B`, `C` for axes 0, 1, 2).
fn scaled_var(axis: usize, j: usize) -> Var {
    Var::new(&format!("{}{j}", ["A", "B", "C"][axis.min(2)]))
}

/// Build the sentence of segment `from -> to` (module header).
///
/// Given: the problem, the segment's boundary states, its fixed duration if any, which boundary
/// derivatives are shared unknowns (continuity; [`Shared::default`] for none), a budget (the
/// substitutions of the positions into the regions are charged before they are computed, stage
/// [`STAGE`]).
/// Returns: the sentence with its parametrisation.
///
/// # Errors
/// [`Error::Unsupported`] when the boundary equations are not linear in the scaled coordinates
/// (a free duration with three or more integrators and a non-zero boundary acceleration or
/// higher derivative); budget errors.
pub fn build(p: &Problem, from: &State, to: &State, fixed: Option<&Rat>, shared: &Shared, budget: &Budget) -> Result<WholeSegment> {
    let (k, r, dim) = (p.integrators, p.input_degree, p.dimension);
    let coupled = shared.any();
    let role = match fixed {
        Some(t) => DurationRole::Fixed(t.clone()),
        None if sg::is_scalable(from, to) && !coupled => DurationRole::Scaled,
        None => DurationRole::Free,
    };
    let s = fraction_var();
    let tv = Var::new("T");
    // The unknowns, T last (so the elimination below keeps T as a parameter when it can).
    let mut unknowns: Vec<Var> = (0..dim).flat_map(|a| (0..=r).map(move |j| scaled_var(a, j))).collect();
    // The shared boundary derivatives W_m = T^m x^(m), per axis, after the coefficients.
    for (end, mask) in [("start", &shared.from), ("end", &shared.to)] {
        for m in (1..k).filter(|&m| Shared::at(mask, m)) {
            unknowns.extend((0..dim).map(|a| shared_var(end, m, a)));
        }
    }
    let t_poly = match &role {
        DurationRole::Free => {
            unknowns.push(tv);
            MPoly::var(tv)
        }
        DurationRole::Fixed(t) => MPoly::constant(t.clone()),
        DurationRole::Scaled => MPoly::one(),
    };
    let powers: Vec<MPoly> = (0..=k).scan(MPoly::one(), |acc, _| {
        let cur = acc.clone();
        *acc = &*acc * &t_poly;
        Some(cur)
    }).collect();
    // Step 1: the chain in the fraction s, per axis, and the boundary equations.
    let mut equations: Vec<MPoly> = Vec::new();
    let mut positions: Vec<MPoly> = Vec::with_capacity(dim);
    let mask = sg::unknown_mask(p);
    for axis in 0..dim {
        let c: Vec<MPoly> = (0..=r).map(|j| MPoly::var(scaled_var(axis, j))).collect();
        let s0: Vec<MPoly> = (0..k)
            .map(|m| if Shared::at(&shared.from, m) { MPoly::var(shared_var("start", m, axis)) } else { powers[m].scale(&from.derivs[m][axis]) })
            .collect();
        let ds = dynamics::chain(k, &c, &s0, s);
        for m in 0..k {
            let end = if Shared::at(&shared.to, m) { MPoly::var(shared_var("end", m, axis)) } else { powers[m].scale(&to.derivs[m][axis]) };
            equations.push(&ds[m].subst_rat(s, &Rat::one()) - &end);
        }
        // The input's given values at the ends (a planned segment under acceleration continuity
        // with two integrators): X^(k)(0) = T^k u(0), X^(k)(1) = T^k u(1); linear when T is a
        // number or the value is 0, else refused below as not linear.
        for (at, state) in [(Rat::zero(), from), (Rat::one(), to)] {
            if let Some(u) = state.derivs.get(k) {
                equations.push(&ds[k].subst_rat(s, &at) - &powers[k].scale(&u[axis]));
            }
        }
        for (j, free) in mask.iter().enumerate() {
            if !free {
                equations.push(MPoly::var(scaled_var(axis, j)));
            }
        }
        positions.push(ds[0].clone());
    }
    // Step 2: the equations are linear in the unknowns; solve them exactly over Q.
    let n = unknowns.len();
    let (mut rows, mut rhs) = (Vec::with_capacity(equations.len()), Vec::with_capacity(equations.len()));
    for e in &equations {
        let mut row = vec![Rat::zero(); n];
        let mut constant = Rat::zero();
        for (m, c) in e.terms() {
            match m.pairs() {
                [] => constant = c.clone(),
                [(v, 1)] => match unknowns.iter().position(|u| u == v) {
                    Some(i) => row[i] = c.clone(),
                    None => return Err(nonlinear()),
                },
                _ => return Err(nonlinear()),
            }
        }
        rows.push(row);
        rhs.push(-constant);
    }
    let with_bounds = role != DurationRole::Scaled;
    let Some(set) = linear::solve(&rows, &rhs, n) else {
        return Ok(WholeSegment { sentence: Formula::False, params: Vec::new(), role, duration: t_poly, scaled_input: Vec::new(), with_bounds, consistent: false, coupled, conjuncts: Vec::new(), positivity: None });
    };
    // The parameter of each direction is the unknown of its free column: in reduced row echelon
    // form a direction is non-zero only at its free column and at pivot columns before it.
    let params: Vec<Var> = set
        .directions
        .iter()
        .map(|d| unknowns[(0..n).rev().find(|&i| !d[i].is_zero()).expect("invariant: a null-space basis vector is not zero")])
        .collect();
    let value = |i: usize| -> MPoly {
        let mut q = MPoly::constant(set.particular[i].clone());
        for (d, z) in set.directions.iter().zip(&params) {
            if !d[i].is_zero() {
                q = &q + &MPoly::var(*z).scale(&d[i]);
            }
        }
        q
    };
    let subs: Vec<(Var, MPoly)> = (0..n).map(|i| (unknowns[i], value(i))).filter(|(v, q)| *q != MPoly::var(*v)).collect();
    let substitute = |q: &MPoly| -> Result<MPoly> {
        subs.iter().try_fold(q.clone(), |acc, (v, val)| if acc.contains_var(*v) { Ok(acc.subst_budgeted(*v, val, STAGE, budget)?) } else { Ok(acc) })
    };
    let duration = substitute(&t_poly)?;
    let positions: Vec<MPoly> = positions.iter().map(&substitute).collect::<Result<_>>()?;
    let scaled_input: Vec<Vec<MPoly>> = (0..dim).map(|a| (0..=r).map(|j| substitute(&MPoly::var(scaled_var(a, j)))).collect::<Result<_>>()).collect::<Result<_>>()?;
    // Step 3: the body at the fraction s: the regions, and the bounds multiplied out.
    let mut body = Vec::new();
    for ob in &p.obstacles {
        body.push(Formula::Not(Box::new(region_at(&ob.formula, &p.variables, &positions, budget)?)));
    }
    if let Some(w) = &p.workspace {
        body.push(region_at(&w.formula, &p.variables, &positions, budget)?);
    }
    if with_bounds {
        let t2 = &duration * &duration;
        for (axis, x) in positions.iter().enumerate() {
            let v = x.derivative(s);
            let a = v.derivative(s);
            for (b, g, scale) in [(&p.velocity_bounds[axis], &v, &duration), (&p.acceleration_bounds[axis], &a, &t2)] {
                let Some((lo, hi)) = b else { continue };
                body.push(Formula::atom_folded(g - &scale.scale(hi), Rel::Le));
                body.push(Formula::atom_folded(g - &scale.scale(lo), Rel::Ge));
            }
        }
    }
    fn flatten(f: Formula, out: &mut Vec<Formula>) {
        match f {
            Formula::And(v) => v.into_iter().for_each(|g| flatten(g, out)),
            g => out.push(g),
        }
    }
    let mut conjuncts = Vec::new();
    flatten(Formula::And(body.clone()).fold_constants(), &mut conjuncts);
    let positivity = (role == DurationRole::Free).then(|| Formula::atom_folded(duration.clone(), Rel::Gt));
    let mut matrix = Vec::new();
    matrix.extend(positivity.clone());
    matrix.push(Formula::forall(vec![s], guard(Formula::And(body))));
    let sentence = Formula::exists(params.clone(), Formula::And(matrix).fold_constants());
    Ok(WholeSegment { sentence, params, role, duration, scaled_input, with_bounds, consistent: true, coupled, conjuncts, positivity })
}

/// `s < 0 or s > 1 or body`.
fn guard(body: Formula) -> Formula {
    let s = fraction_var();
    Formula::Or(vec![Formula::atom(MPoly::var(s), Rel::Lt), Formula::atom(&MPoly::var(s) - &MPoly::one(), Rel::Gt), body])
}

/// One independent part of the sentence: its parameters and its closed sentence.
#[derive(Debug, Clone)]
pub struct Part {
    pub params: Vec<Var>,
    pub sentence: Formula,
}

impl WholeSegment {
    /// The sentence split into closed parts whose conjunction is equivalent to it: `all s`
    /// distributes over `and`, and `ex z` over a conjunction whose conjuncts share no
    /// parameter, so the body's conjuncts are grouped by the parameters they share (a wall
    /// in `x` and a corridor in `y` are decided as two CADs of two variables, not one of three).
    /// A parameter in no conjunct is unconstrained and dropped.
    pub fn parts(&self) -> Vec<Part> {
        if !self.consistent {
            return vec![Part { params: Vec::new(), sentence: Formula::False }];
        }
        // Union-find over the conjuncts (positivity first), linked by shared parameters.
        let mut items: Vec<Formula> = self.positivity.iter().cloned().collect();
        let first_body = items.len();
        items.extend(self.conjuncts.iter().cloned());
        let vars: Vec<Vec<Var>> = items.iter().map(|f| f.free_vars().into_iter().filter(|v| self.params.contains(v)).collect()).collect();
        let mut group: Vec<usize> = (0..items.len()).collect();
        fn root(g: &mut [usize], i: usize) -> usize {
            let mut r = i;
            while g[r] != r {
                r = g[r];
            }
            g[i] = r;
            r
        }
        for i in 0..items.len() {
            for j in 0..i {
                if vars[i].iter().any(|v| vars[j].contains(v)) {
                    let (a, b) = (root(&mut group, i), root(&mut group, j));
                    group[a] = b;
                }
            }
        }
        let mut roots: Vec<usize> = Vec::new();
        for i in 0..items.len() {
            let r = root(&mut group, i);
            if !roots.contains(&r) {
                roots.push(r);
            }
        }
        roots
            .into_iter()
            .map(|r| {
                let members: Vec<usize> = (0..items.len()).filter(|&i| root(&mut group, i) == r).collect();
                let params: Vec<Var> = self.params.iter().copied().filter(|p| members.iter().any(|&i| vars[i].contains(p))).collect();
                let mut matrix: Vec<Formula> = members.iter().filter(|&&i| i < first_body).map(|&i| items[i].clone()).collect();
                let body: Vec<Formula> = members.iter().filter(|&&i| i >= first_body).map(|&i| items[i].clone()).collect();
                if !body.is_empty() {
                    matrix.push(Formula::forall(vec![fraction_var()], guard(Formula::And(body))));
                }
                Part { sentence: Formula::exists(params.clone(), Formula::And(matrix).fold_constants()), params }
            })
            .collect()
    }

    /// Decide the sentence part by part ([`WholeSegment::parts`]) by CAD under `budget`, the
    /// first false part ending it. Returns the truth value (`None` when a part decided to a
    /// formula, which a closed sentence should not), the method in words, and for a true
    /// sentence the witness point per parameter (0 for one in no part) when CAD gave one.
    ///
    /// # Errors
    /// The QE engine's errors (budget exhaustion of `budget` among them).
    pub fn decide_parts(&self, budget: &Budget) -> Result<(Option<bool>, String, Option<Vec<crate::algebraic::Real>>)> {
        use crate::qe::{eliminate, Method, QeOptions};
        let parts = self.parts();
        let n = parts.len();
        let mut methods = Vec::new();
        let mut point: Option<Vec<crate::algebraic::Real>> = Some(vec![crate::algebraic::Real::from_rat(Rat::zero()); self.params.len()]);
        let describe = |methods: &[String]| {
            if n == 1 {
                methods.join("")
            } else {
                format!("{n} independent parts (no parameter shared), decided in turn until one is false: {} ({} decided)", methods.join("; "), methods.len())
            }
        };
        for part in parts {
            let out = eliminate(&part.sentence, &QeOptions { method: Method::Cad, ..QeOptions::default() }, budget)?;
            methods.push(out.method.clone());
            match out.result {
                Formula::False => return Ok((Some(false), describe(&methods), None)),
                Formula::True => match (out.point, point.as_mut()) {
                    (Some(pt), Some(z)) if pt.len() == part.params.len() => {
                        for (v, r) in pt {
                            if let Some(i) = self.params.iter().position(|w| *w == v) {
                                z[i] = r;
                            }
                        }
                    }
                    _ if part.params.is_empty() => {}
                    _ => point = None,
                },
                _ => return Ok((None, describe(&methods), None)),
            }
        }
        Ok((Some(true), describe(&methods), point))
    }
}

/// The shared boundary derivative `W_m = T^m x^(m)` of an axis at the segment's `end` ("start"
/// or "end"), the names `verify`'s time-set relaxation uses.
fn shared_var(end: &str, m: usize, axis: usize) -> Var {
    Var::new(&format!("w_{end}{m}_{axis}"))
}

/// The budget stage of building and deciding the sentence.
pub const STAGE: &str = "curved whole segment";

/// The region with the position variables replaced by the positions, each substitution charged
/// before it is computed.
fn region_at(region: &Formula, vars: &[Var], xs: &[MPoly], budget: &Budget) -> Result<Formula> {
    let mut failed = None;
    let out = region.map_atoms(&mut |a| {
        if failed.is_some() {
            return Formula::True;
        }
        let mut q = a.poly.clone();
        for (v, x) in vars.iter().zip(xs) {
            if q.contains_var(*v) {
                match q.subst_budgeted(*v, x, STAGE, budget) {
                    Ok(r) => q = r,
                    Err(e) => {
                        failed = Some(e);
                        return Formula::True;
                    }
                }
            }
        }
        Formula::Atom(crate::logic::Atom { poly: q, rel: a.rel })
    });
    match failed {
        Some(e) => Err(e.into()),
        None => Ok(out),
    }
}

fn nonlinear() -> Error {
    Error::unsupported(
        "the whole-segment sentence needs boundary equations linear in the scaled coordinates (a free duration with at most two integrators, or a fixed duration)",
        Some("fix the segment's duration in `durations`".to_string()),
    )
}

impl WholeSegment {
    /// The member at rational parameter values `z`: its duration and its input coefficients
    /// `c_j = A_j / T^(j+k)` per axis; `None` unless the duration is positive.
    pub fn member(&self, k: usize, z: &[Rat]) -> Option<(Rat, Vec<Vec<Rat>>)> {
        let at = |q: &MPoly| q.eval(&|v| self.params.iter().position(|w| *w == v).map(|i| z[i].clone()));
        let t = match &self.role {
            DurationRole::Scaled => Rat::one(),
            _ => at(&self.duration)?,
        };
        if !t.is_positive() {
            return None;
        }
        let inputs = self
            .scaled_input
            .iter()
            .map(|axis| axis.iter().enumerate().map(|(j, a)| Some(&at(a)? * &t.pow_u((j + k) as u32).recip()?)).collect::<Option<Vec<Rat>>>())
            .collect::<Option<Vec<_>>>()?;
        Some((t, inputs))
    }
}

/// Steps the whole-segment decision may use at most (and at most a third of what is left). It
/// is the segment's last attempt; Figure 1 arriving with a velocity needs about 0.6M steps with
/// two integrators and 11.5M with three (input degree 2: degree 10 in `s`), so the default plan
/// budget of 50M covers both.
pub const WHOLE_STEPS: u64 = 16_000_000;

/// What deciding the whole-segment sentence gave the planner.
#[derive(Debug, Clone)]
pub enum Decided {
    /// False: no member of the family, for any duration covered, avoids every obstacle (and
    /// stays in the workspace and, `with_bounds`, the bounds) at all times. The sentence and the
    /// method.
    Infeasible { sentence: String, method: String, with_bounds: bool },
    /// The boundary equations have no solution (in the scaled coordinates, for any duration).
    NoMember { sentence: String },
    /// True, with a member certified exactly at its duration: its input coefficients (at `T = 1`
    /// for a rest-to-rest family with a free duration, whose duration is then chosen from the
    /// exact minimal one, `min_duration`, as `duration_choice` says).
    Feasible { duration: Rat, inputs: Vec<Vec<Rat>>, positions: Vec<crate::poly::UPoly>, method: String, min_duration: Option<sg::MinDuration>, duration_choice: Option<String> },
    /// No verdict (out of its share, a true sentence whose witness did not certify, or a true
    /// relaxation of a coupled problem, which proves nothing): why.
    Open(String),
}

/// Decide the whole-segment sentence of `from -> to` (its shared states as `shared` says) with
/// the QE engine (CAD, the complete method) under [`WHOLE_STEPS`] or a third of `budget`'s
/// remainder, charged to `budget` (stage "curved whole segment").
///
/// # Errors
/// Budget errors of the plan's own budget (the share's exhaustion is [`Decided::Open`]).
pub fn decide(p: &Problem, from: &State, to: &State, fixed: Option<&Rat>, shared: &Shared, budget: &Budget) -> Result<Decided> {
    let ws = match build(p, from, to, fixed, shared, budget) {
        Ok(ws) => ws,
        Err(Error::Unsupported { what, .. }) => return Ok(Decided::Open(what)),
        Err(e) => return Err(e),
    };
    let text = ws.sentence.to_string();
    if !ws.consistent {
        return Ok(Decided::NoMember { sentence: text });
    }
    // Charged before it is paid: the share is spent from the plan's budget up front, and what
    // the decision did not use is not given back (the cooperative budget has no refunds).
    let share = WHOLE_STEPS.min(budget.remaining() / 3).max(1);
    let sub = Budget::new(share);
    let out = ws.decide_parts(&sub);
    budget.spend(STAGE, if out.is_err() { share } else { sub.spent().max(1) })?;
    let (truth, method, point) = match out {
        Ok(o) => o,
        Err(Error::Budget(b)) => return Ok(Decided::Open(format!("deciding it ran out of its share of {share} steps ({b})"))),
        Err(Error::Unsupported { what, .. }) => return Ok(Decided::Open(format!("deciding it is not handled yet ({what})"))),
        Err(e) => return Err(e),
    };
    match truth {
        Some(false) => Ok(Decided::Infeasible { sentence: text, method, with_bounds: ws.with_bounds }),
        Some(true) if ws.coupled => Ok(Decided::Open(format!(
            "it is true (decided by {method}): some member of this segment alone, its shared waypoint states free, avoids every obstacle at all times; the neighbours' constraints are dropped in it, so a true relaxation proves nothing about the coupled problem"
        ))),
        Some(true) => {
            let Some(point) = point else {
                return Ok(Decided::Open(format!("it is true (decided by {method}), but the decision gave no witness point to certify")));
            };
            let z: Vec<Rat> = point.iter().map(super::curved::simple_rational).collect();
            let Some((duration, inputs)) = ws.member(p.integrators, &z) else {
                return Ok(Decided::Open(format!("it is true (decided by {method}), but its witness has no positive duration")));
            };
            let start = |a: usize| from.derivs.iter().map(|d| d[a].clone()).collect::<Vec<_>>();
            let positions: Vec<crate::poly::UPoly> = (0..p.dimension).map(|a| sg::position_from_input(p.integrators, &inputs[a], &start(a))).collect();
            let failed = || format!("it is true (decided by {method}), but its witness rounded to rationals did not certify");
            if super::plan::path_failure(p, &positions, &duration, budget)?.is_some() {
                return Ok(Decided::Open(failed()));
            }
            if ws.role == DurationRole::Scaled {
                // The member at T = 1 is a profile for every duration: the bounds give the exact
                // minimal duration, and the chosen duration's time change keeps the path.
                let profiles: Vec<crate::poly::UPoly> = positions.iter().zip(0..).map(|(q, a)| q - &crate::poly::UPoly::constant(from.derivs[0][a].clone())).collect();
                let md = sg::min_duration(p, &profiles, budget)?;
                let Some((t, how)) = sg::choose_duration(&md, budget)? else {
                    return Ok(Decided::Open(format!("it is true (decided by {method}), but its witness keeps no bound for any duration")));
                };
                let scaled = (0..p.dimension).map(|a| sg::scaled(&from.derivs[0][a], &profiles[a], &t, budget)).collect::<Result<Vec<_>>>()?;
                return Ok(Decided::Feasible { duration: t, inputs, positions: scaled, method, min_duration: Some(md), duration_choice: Some(how) });
            }
            let seg = super::trajectory::Segment { duration: duration.clone(), position: positions.clone(), claimed_pattern: None, claimed_velocity: None, claimed_input: None };
            if !super::plan::bounds_hold_t(p, &seg, budget)? {
                return Ok(Decided::Open(failed()));
            }
            Ok(Decided::Feasible { duration, inputs, positions, method, min_duration: None, duration_choice: None })
        }
        None => Ok(Decided::Open(format!("the decision (by {method}) left a formula where a truth value was expected"))),
    }
}
