//! Exact feasible-parameter sets of curved families (issue 12, item 3), and the planner's use of
//! one chosen family member (`"family_parameters"` of the problem).
//!
//! A segment family ([`super::curved::Family`]) is affine in its parameters `z` (one per
//! null-space direction of the boundary equations, axes concatenated): the input is
//! `particular + z_1 D_1 + z_2 D_2` per axis. With one or two parameters, the set of `z` whose
//! member avoids every obstacle and stays in the workspace for all times of the segment is
//!
//! `all s: 0 <= s <= T ==> (and_obstacles not O(x(z, s)) and W(x(z, s)) [and bounds])`
//!
//! a sentence with the parameters free, handed to the exact QE engine
//! ([`crate::qe::eliminate`], `Method::Auto`: virtual substitution, then CAD) under a share of
//! the plan's budget. Its quantifier-free answer is the set, exactly. In scaled mode (a
//! rest-to-rest segment with a free duration) the family is taken at `T = 1`, times are fractions
//! `s = t/T`, and the bounds are left out: the duration is chosen afterwards from them, as for
//! every scalable segment. With a fixed duration the times are local and the velocity and
//! acceleration bounds are part of the sentence.
//!
//! Nothing is approximated: when the engine runs out of its share (or meets a sentence it does not
//! handle) the formula is `None` and the reason names the stage.
//!
//! Budget stage: "parameter region" (the QE call's steps, charged after it ran under its share).

use super::curved::{certify, substitute, Family, Mode};
use super::model::{Problem, State};
use super::plan::{path_failure, Failure};
use super::segment::{self as sg, MinDuration};
use crate::arith::{Rat, Rel};
use crate::budget::Budget;
use crate::error::{Error, Result};
use crate::logic::{Atom, Formula};
use crate::poly::{MPoly, UPoly, Var};
use crate::qe::{eliminate, QeOptions};

/// Steps the QE calls of one region may use, at most (and at most a quarter of what is left).
/// One-parameter parts need far less (the 1-D overshoot family: under 60k); a two-parameter
/// disk part of Figure 1 needs more than 10^12 with today's CAD, so a larger share would only
/// slow every curved plan down (4M steps are about 140 ms natively).
pub const REGION_STEPS: u64 = 500_000;
/// Steps a part in two parameters may use: with today's CAD none of the measured ones (a disk
/// or a box against a two-parameter family) finishes under 10^12, so a small share keeps every
/// two-parameter curved plan fast while a better engine would still be used.
const TWO_PARAMETER_STEPS: u64 = 100_000;
/// Below this share the region is not attempted.
const MIN_REGION_STEPS: u64 = 20_000;

/// The exact feasible-parameter set of one segment's family (the plan's `parameter_region`).
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterRegion {
    /// One or two parameter names, in order.
    pub variables: Vec<String>,
    /// Per axis: the particular input's coefficients (lowest degree first).
    pub particular: Vec<Vec<Rat>>,
    /// Per variable, per axis: the direction's input coefficients.
    pub direction_inputs: Vec<Vec<Vec<Rat>>>,
    /// The quantifier-free formula in the variables (qeplan syntax); `None` when not computed.
    pub formula: Option<String>,
    /// The parameters of the planned (certified or chosen) member, when there is one.
    pub witness: Option<Vec<Rat>>,
    /// A suggested drawing box per variable.
    pub window: Vec<(Rat, Rat)>,
    /// Times of the sentence: fractions `s = t/T` (scaled mode) or local times.
    pub times_are_fractions: bool,
    /// The QE method that produced the formula (`cad`, `vs`, ...), when computed.
    pub method: Option<String>,
    /// One sentence: what the set is, or why it is `None`.
    pub reason: String,
    /// Scaled mode: the family is taken at `T = 1`.
    pub scaled: bool,
}

impl ParameterRegion {
    /// Mark `w` as the planned member (and centre the drawing box on it).
    pub fn set_witness(&mut self, w: Vec<Rat>) {
        self.window = window_of(Some(&w), w.len());
        self.witness = Some(w);
    }
}

/// The duration handling of a region: the family at `T = 1` for a scalable segment with a free
/// duration, or at its fixed duration.
fn family_for(p: &Problem, from: &State, to: &State, index: usize, budget: &Budget) -> Result<Option<(Family, Mode)>> {
    let mode = match (&p.durations[index], sg::is_scalable(from, to)) {
        (Some(t), _) => Mode::Fixed(t.clone()),
        (None, true) => Mode::Scaled,
        (None, false) => return Ok(None),
    };
    // The number of parameters does not depend on the duration (scaling the columns by `T^j`
    // and the rows by `T^i` turns the boundary matrix of `T` into that of `T = 1`), so count
    // them at `T = 1` first: a determined family costs nothing more, whatever its duration.
    let one = Rat::one();
    let Some(unit) = Family::new(p, from, to, &one, budget)? else { return Ok(None) };
    if !(1..=2).contains(&unit.params()) {
        return Ok(None);
    }
    match &mode {
        Mode::Fixed(t) if *t != one => Ok(Family::new(p, from, to, t, budget)?.map(|f| (f, mode))),
        _ => Ok(Some((unit, mode))),
    }
}

/// Parameter names that no position variable (and not `s`, `t`) uses: `p`, `q`, else with a
/// suffix.
fn names(p: &Problem, n: usize) -> Vec<Var> {
    let taken = |s: &str| p.variables.iter().any(|v| v.name() == s);
    let mut suffix = String::new();
    let mut k = 0;
    loop {
        let cands: Vec<String> = ["p", "q"].iter().take(n).map(|b| format!("{b}{suffix}")).collect();
        if cands.iter().all(|c| !taken(c)) {
            return cands.iter().map(|c| Var::new(c)).collect();
        }
        k += 1;
        suffix = format!("_{k}");
    }
}

/// The family's parameters for a planned member: the input of `position` (of duration
/// `duration`; scaled mode reads it back at `T = 1`) in the family's coordinates, checked exactly.
fn coordinates(p: &Problem, fam: &Family, scaled: bool, position: &[UPoly], duration: &Rat) -> Option<Vec<Rat>> {
    let k = p.integrators;
    let mut z = Vec::new();
    for (axis, set) in fam.sets.iter().enumerate() {
        // x_1(s) = x_T(T s) in scaled mode.
        let x = if scaled { position[axis].scale_var(duration) } else { position[axis].clone() };
        let mut u = sg::nth_derivative(&x, k).coeffs().to_vec();
        u.resize(set.particular.len().max(u.len()), Rat::zero());
        if u.len() != set.particular.len() {
            return None;
        }
        // Each direction has a free column where it is 1 and the others (and the particular
        // solution) are 0: that entry of the input is its coordinate.
        let mut zs = Vec::new();
        for (i, d) in set.directions.iter().enumerate() {
            let col = (0..d.len()).find(|&c| {
                d[c].is_one() && set.particular[c].is_zero() && set.directions.iter().enumerate().all(|(j, e)| j == i || e[c].is_zero())
            })?;
            zs.push(u[col].clone());
        }
        if sg::affine_point(set, &zs) != u {
            return None;
        }
        z.extend(zs);
    }
    Some(z)
}

/// Positions per axis as polynomials in the parameters and the time `s`.
fn positions_in(p: &Problem, fam: &Family, zs: &[Var], s: Var) -> Vec<MPoly> {
    let k = p.integrators;
    let zero = vec![Rat::zero(); k];
    let mut out: Vec<MPoly> = (0..fam.sets.len())
        .map(|a| MPoly::from_upoly(&sg::position_from_input(k, &fam.sets[a].particular, &fam.init[a]), s))
        .collect();
    let mut i = 0;
    for (axis, set) in fam.sets.iter().enumerate() {
        for d in &set.directions {
            let q = MPoly::from_upoly(&sg::position_from_input(k, d, &zero), s);
            out[axis] = &out[axis] + &(&MPoly::var(zs[i]) * &q);
            i += 1;
        }
    }
    out
}

fn atom(poly: MPoly, rel: Rel) -> Formula {
    Formula::Atom(Atom { poly, rel })
}

/// The sentence of the module header, with the parameters `zs` free, as its conjuncts: `all s`
/// distributes over `and`, so each obstacle, each conjunct of the workspace and each bound is
/// its own smaller sentence `all s: 0 <= s <= T ==> part` (often in one parameter only).
fn sentences(p: &Problem, fam: &Family, with_bounds: bool, zs: &[Var], s: Var) -> Vec<Formula> {
    let xs = positions_in(p, fam, zs, s);
    let mut parts = Vec::new();
    for ob in &p.obstacles {
        parts.push(Formula::Not(Box::new(substitute(&ob.formula, &p.variables, &xs))));
    }
    if let Some(w) = &p.workspace {
        match &w.formula {
            Formula::And(gs) => parts.extend(gs.iter().map(|g| substitute(g, &p.variables, &xs))),
            g => parts.push(substitute(g, &p.variables, &xs)),
        }
    }
    if with_bounds {
        for (j, bounds) in [(1usize, &p.velocity_bounds), (2usize, &p.acceleration_bounds)] {
            for (axis, b) in bounds.iter().enumerate() {
                let Some((lo, hi)) = b else { continue };
                let mut g = xs[axis].clone();
                for _ in 0..j {
                    g = g.derivative(s);
                }
                parts.push(atom(&g - &MPoly::constant(hi.clone()), Rel::Le));
                parts.push(atom(&g - &MPoly::constant(lo.clone()), Rel::Ge));
            }
        }
    }
    let range = Formula::And(vec![atom(-&MPoly::var(s), Rel::Le), atom(&MPoly::var(s) - &MPoly::constant(fam.t_end.clone()), Rel::Le)]);
    parts.into_iter().map(|part| Formula::Forall(vec![s], Box::new(Formula::Implies(Box::new(range.clone()), Box::new(part))))).collect()
}

/// Eliminate each part under the shared sub-budget; the conjunction of the answers (simplified
/// once more), the methods used, and the first part that failed with its error.
fn eliminate_parts(parts: &[Formula], sub: &Budget) -> Result<(Formula, Vec<String>, Vec<String>), (usize, Error)> {
    let mut answers = Vec::with_capacity(parts.len());
    let mut labels: Vec<String> = Vec::new();
    let mut methods: Vec<String> = Vec::new();
    // Parts in fewer parameters first: they are cheap, and one that is false decides the set.
    let mut order: Vec<usize> = (0..parts.len()).collect();
    order.sort_by_key(|&i| parts[i].free_vars().len());
    for i in order {
        let phi = &parts[i];
        // A part in two parameters gets a small share of its own (see [`TWO_PARAMETER_STEPS`]),
        // charged to `sub` afterwards.
        let o = if phi.free_vars().len() >= 2 {
            let two = Budget::new(TWO_PARAMETER_STEPS.min(sub.remaining()));
            let o = eliminate(phi, &QeOptions::default(), &two);
            let _ = sub.spend("parameter region", if o.is_err() { two.limit() } else { two.spent() });
            o
        } else {
            eliminate(phi, &QeOptions::default(), sub)
        };
        let o = o.map_err(|e| (i, e))?;
        if o.result == Formula::False {
            return Ok((Formula::False, vec![method_label(&o)], vec![o.method]));
        }
        let l = method_label(&o);
        if !labels.contains(&l) {
            labels.push(l);
        }
        if !methods.contains(&o.method) {
            methods.push(o.method.clone());
        }
        answers.push(o.result);
    }
    let conj = Formula::And(answers);
    // The conjunction is quantifier-free: the engine only simplifies it.
    let out = eliminate(&conj, &QeOptions::default(), sub).map(|o| o.result).unwrap_or(conj);
    Ok((out, labels, methods))
}

fn window_of(witness: Option<&[Rat]>, n: usize) -> Vec<(Rat, Rat)> {
    (0..n)
        .map(|i| {
            // A drawing suggestion only: floats pick a round box around the witness.
            let c = witness.map_or(0.0, |w| w[i].to_f64_approx());
            let c = if c.is_finite() { c.round() } else { 0.0 };
            let half = (2.0 * c.abs()).max(10.0).min(1e9).ceil();
            (Rat::from_i64((c - half) as i64), Rat::from_i64((c + half) as i64))
        })
        .collect()
}

/// A drawing box for a one-parameter region that shows its boundary: the real roots of its
/// atoms' polynomials (exact isolation; their enclosures only pick the box) and the witness,
/// widened by a quarter on each side.
fn window_around_roots(f: &Formula, z: Var, witness: Option<&[Rat]>, budget: &Budget) -> Result<Option<(Rat, Rat)>> {
    let mut pts: Vec<f64> = witness.map(|w| vec![w[0].to_f64_approx()]).unwrap_or_default();
    for a in f.atoms() {
        let Some(u) = a.poly.to_upoly(z) else { continue };
        if u.degree().unwrap_or(0) == 0 {
            continue;
        }
        for (r, _) in crate::algebraic::Real::roots_of(&u, budget)? {
            let (lo, hi) = r.enclosure();
            pts.push((lo.to_f64_approx() + hi.to_f64_approx()) / 2.0);
        }
    }
    let (Some(lo), Some(hi)) = (pts.iter().copied().reduce(f64::min), pts.iter().copied().reduce(f64::max)) else { return Ok(None) };
    let pad = ((hi - lo) / 4.0).max(1.0);
    let (lo, hi) = ((lo - pad).floor(), (hi + pad).ceil());
    if !lo.is_finite() || !hi.is_finite() || lo.abs() > 1e12 || hi.abs() > 1e12 {
        return Ok(None);
    }
    Ok(Some((Rat::from_i64(lo as i64), Rat::from_i64(hi as i64))))
}

fn method_label(out: &crate::qe::QeOutput) -> String {
    let m = out.method.to_lowercase();
    if out.cad.is_some() || m.contains("cylindrical") {
        "cad".into()
    } else if m.contains("virtual") {
        "vs".into()
    } else if m.contains("one-variable") || m.contains("one variable") {
        "one-variable decision".into()
    } else if m.contains("linear") {
        "linear equations".into()
    } else {
        "simplification".into()
    }
}

/// The parameter region of segment `index` (see the module header): `None` when the segment has
/// no family of one or two parameters (determined, more than two, or a free duration its shape
/// depends on). `planned` is the planned member (position per axis and duration), whose
/// coordinates become the witness.
///
/// # Errors
/// [`Error::Budget`] (stage "parameter region") only when the plan's own budget runs out; the QE
/// engine running out of its share gives a region without a formula.
pub fn region(p: &Problem, index: usize, from: &State, to: &State, planned: Option<(&[UPoly], &Rat)>, budget: &Budget) -> Result<Option<ParameterRegion>> {
    let Some((fam, mode)) = family_for(p, from, to, index, budget)? else { return Ok(None) };
    let n = fam.params();
    let scaled = mode == Mode::Scaled;
    let zs = names(p, n);
    let s = Var::new(if scaled { "s" } else { "t" });
    let witness = planned.and_then(|(pos, t)| coordinates(p, &fam, scaled, pos, t));
    let dim = p.dimension;
    let particular: Vec<Vec<Rat>> = fam.sets.iter().map(|a| a.particular.clone()).collect();
    let mut direction_inputs = Vec::new();
    for (axis, set) in fam.sets.iter().enumerate() {
        for d in &set.directions {
            direction_inputs.push((0..dim).map(|a| if a == axis { d.clone() } else { vec![Rat::zero(); d.len()] }).collect());
        }
    }
    let mut region = ParameterRegion {
        variables: zs.iter().map(|v| v.name().to_string()).collect(),
        particular,
        direction_inputs,
        formula: None,
        window: window_of(witness.as_deref(), n),
        witness,
        times_are_fractions: scaled,
        method: None,
        reason: String::new(),
        scaled,
    };
    let what = if scaled {
        "the parameter values whose path (the family at T = 1; every duration's path is its time change) avoids every obstacle and stays in the workspace for all fractions s = t/T in [0, 1]; the duration is then chosen from the bounds"
    } else {
        "the parameter values whose member of duration T avoids every obstacle, stays in the workspace and keeps the velocity and acceleration bounds for all t in [0, T]"
    };
    let share = REGION_STEPS.min(budget.remaining() / 4);
    if share < MIN_REGION_STEPS {
        region.reason = format!("not computed: the plan's budget has too little left for the QE engine ({} steps remain); the set would be {what}", budget.remaining());
        return Ok(Some(region));
    }
    let parts = sentences(p, &fam, !scaled, &zs, s);
    let sub = Budget::new(share);
    let out = eliminate_parts(&parts, &sub);
    // A failed attempt is charged its whole share (an engine stage that ran under its own
    // budget may not have passed all it spent back to `sub`).
    let cost = if out.is_err() { share } else { sub.spent().max(1) };
    budget.spend("parameter region", cost)?;
    let part_name = |i: usize| -> String {
        if i < p.obstacles.len() {
            format!("the sentence for obstacle \"{}\"", p.obstacles[i].name)
        } else {
            format!("sentence {} of {} (workspace and bounds)", i + 1, parts.len())
        }
    };
    match out {
        Ok((f, labels, methods)) => {
            if n == 1 {
                if let Some(w) = window_around_roots(&f, zs[0], region.witness.as_deref(), budget)? {
                    region.window = vec![w];
                }
            }
            // One word for the page: CAD if any part needed it, else the first method used.
            let label = if labels.iter().any(|l| l == "cad") { "cad".to_string() } else if labels.iter().any(|l| l == "vs") { "vs".to_string() } else { labels.first().cloned().unwrap_or_else(|| "simplification".into()) };
            region.method = Some(label);
            region.formula = Some(f.to_string());
            region.reason = format!("exactly {what} (quantifier elimination, one sentence per obstacle, workspace conjunct and bound: {})", methods.join("; "));
        }
        Err((i, Error::Budget(b))) => {
            region.reason = format!("not computed: the QE engine's share of the plan's budget ({share} steps, at most {TWO_PARAMETER_STEPS} for a part in two parameters) did not suffice for {} ({b}); the set would be {what}", part_name(i));
        }
        Err((i, Error::Unsupported { what: w, .. })) => {
            region.reason = format!("not computed: the QE engine does not handle {} yet ({w}); the set would be {what}", part_name(i));
        }
        Err((_, e)) => return Err(e),
    }
    Ok(Some(region))
}

/// What a chosen family member (`"family_parameters"`) gives.
pub enum Chosen {
    /// It passes: duration, how it was chosen, the minimal duration (scaled), positions.
    Feasible(Rat, String, Option<MinDuration>, Vec<UPoly>),
    /// It fails: why, and where (time and constraint) when it is a collision.
    Fails(String, Option<Failure>),
}

/// Plan segment `index` with the family member `values` (entry `entry` of
/// `family_parameters`), certified exactly.
///
/// # Errors
/// [`Error::Invalid`] naming `family_parameters[entry].values` (wrong count) or
/// `family_parameters[entry].segment` (no family of one or two parameters); budget errors.
pub fn chosen_member(p: &Problem, index: usize, entry: usize, values: &[Rat], from: &State, to: &State, budget: &Budget) -> Result<Chosen> {
    let field = format!("family_parameters[{entry}]");
    let fam = family_for(p, from, to, index, budget)?;
    let Some((fam, mode)) = fam else {
        return Err(Error::invalid(format!("{field}.segment"), format!("segment {index} has no family of one or two parameters (its parameter_region is null)"))
            .with_hint("choose parameters only for segments whose plan reports a parameter_region"));
    };
    let n = fam.params();
    if values.len() != n {
        return Err(Error::invalid(format!("{field}.values"), format!("has {} value(s), but the family of segment {index} has {n} parameter(s)", values.len()))
            .with_hint(format!("give {n} rational string(s), one per variable of parameter_region, in its order")));
    }
    let zs = names(p, n);
    let shown = format!(
        "({}) = ({})",
        zs.iter().map(|v| v.name().to_string()).collect::<Vec<_>>().join(", "),
        values.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(", ")
    );
    if let Some((t, how, md, pos)) = certify(p, &fam, &mode, values, budget)? {
        return Ok(Chosen::Feasible(t, format!("{how}; the family member chosen by family_parameters, {shown}"), md, pos));
    }
    // Why it fails: the first collision along the path, else the bounds.
    let positions = fam.positions(p.integrators, values);
    let failure = path_failure(p, &positions, &fam.t_end, budget)?;
    let unit = if mode == Mode::Scaled { "the fraction s = t/T =" } else { "t =" };
    let reason = match &failure {
        Some(f) => format!(
            "the chosen parameters {shown} give a path that {} at {unit} {}; other members of the family may be feasible: see parameter_region",
            f.message,
            f.time.as_ref().map(sg::nice_real).unwrap_or_default()
        ),
        None => format!("the chosen parameters {shown} give a path that cannot keep the velocity and acceleration bounds{}; other members of the family may be feasible: see parameter_region", if mode == Mode::Scaled { " at any duration" } else { " at the fixed duration" }),
    };
    Ok(Chosen::Fails(reason, failure.or(Some(Failure { constraint: "bounds".into(), message: "the chosen member breaks the bounds".into(), time: None, position: None }))))
}
