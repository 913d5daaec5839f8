//! The paper's reachability formulas for any problem file, in prenex form, printable in the
//! qeplan grammar, QEPCAD B input and SMT-LIB 2 (paper eqs. (8)-(12) and the Problem 3 segment
//! Post operator).
//!
//! Naming: the time is `t`, the inner universal time (the paper's `t'`) is `s`; axis `i`'s
//! input coefficients are `a0, a1, ...` (`b...`, `c...` for axes 1 and 2; in (12) the segment
//! number is appended, `a1s2`); for a position variable `x` the end velocity is `vx`, the initial
//! state `x0`, `vx0` (higher derivatives `accx`, `d3x`, ...).
//!
//! (8) and (9) follow the paper literally (no `a(0) = 0`); (10)-(12) and `segment` add the
//! problem's initial-acceleration condition, the workspace, the obstacles and the bounds for all
//! `s in [0, t]`.

use super::dynamics;
use super::model::{InitialAcceleration, Problem, State};
use crate::arith::{Rat, Rel};
use crate::error::{Error, Result};
use crate::logic::{to_qepcad, to_smtlib_script, Atom, Formula};
use crate::poly::{MPoly, Var};

/// Which formula.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// (8) `Post_I`: parameters and end states reachable from the start.
    Post,
    /// (9) feasibility without obstacles (closed).
    Feasible,
    /// (10) feasibility with workspace, obstacles and bounds for all times (closed).
    WithObstacles,
    /// (11) `Post_I^p` for one segment with velocity pattern `p`.
    Pattern,
    /// (12) the decomposition through the waypoints (closed).
    Decomposition,
    /// Problem 3's segment Post operator (rest to rest, pattern, bounds) for one segment.
    Segment,
}

impl Form {
    pub fn parse(s: &str) -> Option<Form> {
        Some(match s {
            "8" | "post" => Form::Post,
            "9" | "feasible" => Form::Feasible,
            "10" | "obstacles" => Form::WithObstacles,
            "11" | "pattern" => Form::Pattern,
            "12" | "decomposition" => Form::Decomposition,
            "segment" | "problem3" => Form::Segment,
            _ => return None,
        })
    }
    pub const NAMES: &'static str = "8, 9, 10, 11, 12, segment";
}

/// A formula in prenex form with its variable order (free variables first).
#[derive(Debug, Clone)]
pub struct Prenex {
    pub description: String,
    pub free: Vec<Var>,
    /// Quantifier blocks, outermost first: (exists?, variables).
    pub blocks: Vec<(bool, Vec<Var>)>,
    pub matrix: Formula,
}

impl Prenex {
    pub fn formula(&self) -> Formula {
        let mut f = self.matrix.clone();
        for (ex, vs) in self.blocks.iter().rev() {
            if vs.is_empty() {
                continue;
            }
            f = if *ex { Formula::Exists(vs.clone(), Box::new(f)) } else { Formula::Forall(vs.clone(), Box::new(f)) };
        }
        f
    }
    /// QEPCAD B input: description, variable list, number of free variables, the formula,
    /// `finish`.
    pub fn qepcad_input(&self) -> String {
        let mut vars: Vec<&str> = self.free.iter().map(|v| v.name()).collect();
        for (_, vs) in &self.blocks {
            vars.extend(vs.iter().map(|v| v.name()));
        }
        format!(
            "[ {} ]\n({})\n{}\n{}.\nfinish\n",
            self.description.replace(['[', ']'], ""),
            vars.join(","),
            self.free.len(),
            to_qepcad(&self.formula())
        )
    }
    pub fn smtlib(&self) -> String {
        format!("; {}\n{}", self.description, to_smtlib_script(&self.formula()))
    }
}

fn v(name: &str) -> MPoly {
    MPoly::var(Var::new(name))
}
fn eq(a: MPoly, b: MPoly) -> Formula {
    Formula::Atom(Atom { poly: &a - &b, rel: Rel::Eq })
}
fn rel(a: MPoly, r: Rel, b: MPoly) -> Formula {
    Formula::Atom(Atom { poly: &a - &b, rel: r })
}
fn c(q: &Rat) -> MPoly {
    MPoly::constant(q.clone())
}

fn deriv_var(name: &str, j: usize) -> String {
    match j {
        0 => name.to_string(),
        1 => format!("v{name}"),
        2 => format!("acc{name}"),
        _ => format!("d{j}{name}"),
    }
}

/// The input coefficient variable of axis `axis`, degree `j`, in segment `seg` (None: no suffix).
fn coeff(axis: usize, j: usize, seg: Option<usize>) -> Var {
    let letter = ["a", "b", "c"][axis.min(2)];
    match seg {
        None => Var::new(&format!("{letter}{j}")),
        Some(s) => Var::new(&format!("{letter}{j}s{s}")),
    }
}

struct Built {
    /// Derivatives per axis as polynomials in the time variable, coefficients and initial state.
    derivs: Vec<Vec<MPoly>>,
    coeffs: Vec<Var>,
}

/// The chain's state at time `tv` with symbolic coefficients and initial state `init`.
fn build(p: &Problem, seg: Option<usize>, init: &[Vec<MPoly>], tv: Var) -> Built {
    let (k, r) = (p.integrators, p.input_degree);
    let mut derivs = Vec::with_capacity(p.dimension);
    let mut coeffs = Vec::new();
    for axis in 0..p.dimension {
        let cs: Vec<Var> = (0..=r).map(|j| coeff(axis, j, seg)).collect();
        coeffs.extend(cs.iter().copied());
        let cm: Vec<MPoly> = cs.iter().map(|&x| MPoly::var(x)).collect();
        derivs.push(dynamics::chain(k, &cm, &init[axis], tv));
    }
    Built { derivs, coeffs }
}

/// Symbolic initial state variables `x0, vx0, ...` and the predicate `I` tying them to `state`.
fn initial(p: &Problem, state: &State) -> (Vec<Vec<MPoly>>, Vec<Var>, Vec<Formula>) {
    let mut init = Vec::new();
    let mut vars = Vec::new();
    let mut pred = Vec::new();
    for axis in 0..p.dimension {
        let name = p.variables[axis].name();
        let mut row = Vec::new();
        for j in 0..p.integrators {
            let var = Var::new(&format!("{}0", deriv_var(name, j)));
            vars.push(var);
            row.push(MPoly::var(var));
            pred.push(eq(MPoly::var(var), c(&state.derivs[j][axis])));
        }
        init.push(row);
    }
    (init, vars, pred)
}

fn zero_initial_acceleration(p: &Problem, coeffs_of_axis: &dyn Fn(usize, usize) -> Var) -> Vec<Formula> {
    if p.initial_acceleration != InitialAcceleration::Zero {
        return Vec::new();
    }
    let mut out = Vec::new();
    for (j, free) in super::segment::unknown_mask(p).iter().enumerate() {
        if !free {
            for axis in 0..p.dimension {
                out.push(eq(MPoly::var(coeffs_of_axis(axis, j)), MPoly::zero()));
            }
        }
    }
    out
}

/// End state variables `x, vx, ...` and the predicate `F` tying them to `state`.
fn final_state(p: &Problem, state: &State) -> (Vec<Var>, Vec<Formula>) {
    let mut vars = Vec::new();
    let mut pred = Vec::new();
    for axis in 0..p.dimension {
        let name = p.variables[axis].name();
        for j in 0..p.integrators {
            let var = Var::new(&deriv_var(name, j));
            vars.push(var);
            pred.push(eq(MPoly::var(var), c(&state.derivs[j][axis])));
        }
    }
    (vars, pred)
}

/// `x = phi_x(t) and vx = psi_x(t) ...` for end-state variables.
fn reach(p: &Problem, b: &Built) -> Vec<Formula> {
    let mut out = Vec::new();
    for axis in 0..p.dimension {
        let name = p.variables[axis].name();
        for j in 0..p.integrators {
            out.push(eq(v(&deriv_var(name, j)), b.derivs[axis][j].clone()));
        }
    }
    out
}

/// Every constraint at time `s`: workspace, not in any obstacle, the bounds.
fn constraints_at(p: &Problem, b_s: &Built) -> Vec<Formula> {
    let s = Var::new("s");
    let mut out = Vec::new();
    let positions: Vec<MPoly> = b_s.derivs.iter().map(|d| d[0].clone()).collect();
    let subst = |f: &Formula| -> Formula {
        f.map_atoms(&mut |a: &Atom| {
            let mut q = a.poly.clone();
            for (var, pos) in p.variables.iter().zip(&positions) {
                if q.contains_var(*var) {
                    q = q.subst(*var, pos);
                }
            }
            Formula::Atom(Atom { poly: q, rel: a.rel })
        })
    };
    if let Some(w) = &p.workspace {
        out.push(subst(&w.formula));
    }
    for ob in &p.obstacles {
        out.push(Formula::Not(Box::new(subst(&ob.formula))));
    }
    for (j, bounds) in [(1usize, &p.velocity_bounds), (2usize, &p.acceleration_bounds)] {
        for (axis, bd) in bounds.iter().enumerate() {
            let Some((lo, hi)) = bd else { continue };
            let mut d = b_s.derivs[axis][0].clone();
            for _ in 0..j {
                d = d.derivative(s);
            }
            out.push(rel(c(lo), Rel::Le, d.clone()));
            out.push(rel(d, Rel::Le, c(hi)));
        }
    }
    out
}

fn in_0_t(s: Var, t: Var) -> Formula {
    Formula::And(vec![rel(MPoly::zero(), Rel::Le, MPoly::var(s)), rel(MPoly::var(s), Rel::Le, MPoly::var(t))])
}

/// The velocity pattern of a segment: the signs of its displacement (`0` for none).
pub fn displacement_pattern(from: &State, to: &State) -> String {
    from.position()
        .iter()
        .zip(to.position())
        .map(|(a, b)| match (b - a).sign() {
            crate::arith::Sign::Positive => '+',
            crate::arith::Sign::Negative => '-',
            crate::arith::Sign::Zero => '0',
        })
        .collect()
}

fn pattern_atoms(p: &Problem, b_s: &Built, pattern: &str) -> Vec<Formula> {
    pattern
        .chars()
        .enumerate()
        .filter(|(axis, _)| *axis < p.dimension)
        .filter_map(|(axis, ch)| {
            let vel = b_s.derivs[axis].get(1).cloned()?;
            Some(match ch {
                '+' => rel(vel, Rel::Ge, MPoly::zero()),
                '-' => rel(vel, Rel::Le, MPoly::zero()),
                _ => eq(vel, MPoly::zero()),
            })
        })
        .collect()
}

fn form_name(f: Form) -> &'static str {
    match f {
        Form::Post => "(8)",
        Form::Feasible => "(9)",
        Form::WithObstacles => "(10)",
        Form::Pattern => "(11)",
        Form::Decomposition => "(12)",
        Form::Segment => "segment",
    }
}

/// Build a formula for the problem.
///
/// # Errors
/// [`Error::Invalid`] for a segment index out of range or a malformed pattern.
pub fn build_form(p: &Problem, form: Form, segment: usize, pattern: Option<&str>) -> Result<Prenex> {
    let t = Var::new("t");
    let s = Var::new("s");
    let states = p.states();
    let nseg = p.segment_count();
    if segment >= nseg {
        return Err(Error::invalid("segment", format!("segment {segment} does not exist: the problem has {nseg} (0 to {})", nseg - 1)));
    }
    if let Some(pt) = pattern {
        if pt.chars().count() != p.dimension || !pt.chars().all(|ch| matches!(ch, '+' | '-' | '0')) {
            return Err(Error::invalid("pattern", format!("\"{pt}\" is not a velocity pattern for dimension {}", p.dimension))
                .with_hint("one of + - 0 per axis, e.g. +-"));
        }
    }
    if p.coupled() && matches!(form, Form::Pattern | Form::Decomposition | Form::Segment) {
        // These forms take each waypoint's state as given; a shared (continuity) state is not.
        return Err(Error::unsupported(
            format!("formula {} for a problem whose waypoint states are shared under continuity \"{}\" (not yet: the forms take every waypoint state as given)", form_name(form), p.continuity.as_str()),
            Some("give the waypoint velocities, or use \"continuity\": \"position\"".into()),
        ));
    }
    let t_nonneg = rel(MPoly::var(t), Rel::Ge, MPoly::zero());
    Ok(match form {
        Form::Post | Form::Feasible | Form::WithObstacles => {
            let (init, init_vars, ipred) = initial(p, &p.start);
            let b = build(p, None, &init, t);
            let (end_vars, fpred) = final_state(p, &p.goal);
            let mut parts = vec![t_nonneg];
            parts.extend(reach(p, &b));
            parts.extend(ipred);
            let mut ex: Vec<Var> = vec![t];
            ex.extend(init_vars);
            if form == Form::Post {
                let mut free = b.coeffs.clone();
                free.extend(end_vars);
                return Ok(Prenex {
                    description: "(8) Post_I: parameters and end states reachable from the start".into(),
                    free,
                    blocks: vec![(true, ex)],
                    matrix: Formula::And(parts),
                });
            }
            parts.extend(fpred);
            let mut all_ex = ex;
            all_ex.extend(b.coeffs.iter().copied());
            all_ex.extend(end_vars);
            if form == Form::Feasible {
                return Ok(Prenex {
                    description: "(9) feasibility without obstacles: exists parameters reaching the goal".into(),
                    free: vec![],
                    blocks: vec![(true, all_ex)],
                    matrix: Formula::And(parts),
                });
            }
            parts.extend(zero_initial_acceleration(p, &|axis, j| coeff(axis, j, None)));
            let b_s = build(p, None, &init, s);
            let inner = Formula::Implies(Box::new(in_0_t(s, t)), Box::new(Formula::And(constraints_at(p, &b_s))));
            parts.push(inner);
            Prenex {
                description: "(10) feasibility with the workspace, obstacles and bounds for all s in [0, t]".into(),
                free: vec![],
                blocks: vec![(true, all_ex), (false, vec![s])],
                matrix: Formula::And(parts),
            }
        }
        Form::Pattern | Form::Segment => {
            let (from, to) = (states[segment], states[segment + 1]);
            let pt = pattern.map(str::to_string).unwrap_or_else(|| displacement_pattern(from, to));
            let (init, init_vars, ipred) = initial(p, from);
            let b = build(p, None, &init, t);
            let b_s = build(p, None, &init, s);
            let (end_vars, fpred) = final_state(p, to);
            let mut parts = vec![t_nonneg];
            parts.extend(reach(p, &b));
            parts.extend(ipred);
            parts.extend(zero_initial_acceleration(p, &|axis, j| coeff(axis, j, None)));
            let mut inner = pattern_atoms(p, &b_s, &pt);
            let mut ex = vec![t];
            ex.extend(init_vars);
            let mut free = b.coeffs.clone();
            let description;
            if form == Form::Segment {
                // Problem 3: the end state is the next waypoint's; bounds hold throughout.
                parts.extend(fpred);
                ex.extend(end_vars);
                inner.extend(constraints_at(p, &b_s));
                description = format!("Problem 3 segment Post operator, segment {segment}, pattern {pt}");
            } else {
                free.extend(end_vars);
                description = format!("(11) Post_I^p for segment {segment} with pattern {pt}");
            }
            parts.push(Formula::Implies(Box::new(in_0_t(s, t)), Box::new(Formula::And(inner))));
            Prenex { description, free, blocks: vec![(true, ex), (false, vec![s])], matrix: Formula::And(parts) }
        }
        Form::Decomposition => {
            // (12): per segment its own duration, coefficients and pattern; all existential.
            let mut ex: Vec<Var> = Vec::new();
            let mut parts = Vec::new();
            let mut inner = Vec::new();
            let mut univ = Vec::new();
            for i in 0..nseg {
                let (from, to) = (states[i], states[i + 1]);
                let ti = Var::new(&format!("t{}", i + 1));
                let si = Var::new(&format!("s{}", i + 1));
                let init: Vec<Vec<MPoly>> = (0..p.dimension)
                    .map(|axis| (0..p.integrators).map(|j| c(&from.derivs[j][axis])).collect())
                    .collect();
                let cvar = |axis: usize, j: usize| coeff(axis, j, Some(i + 1));
                let (k, r) = (p.integrators, p.input_degree);
                let mut b = Built { derivs: Vec::new(), coeffs: Vec::new() };
                let mut b_s = Built { derivs: Vec::new(), coeffs: Vec::new() };
                for axis in 0..p.dimension {
                    let cs: Vec<MPoly> = (0..=r).map(|j| MPoly::var(cvar(axis, j))).collect();
                    b.coeffs.extend((0..=r).map(|j| cvar(axis, j)));
                    b.derivs.push(dynamics::chain(k, &cs, &init[axis], ti));
                    b_s.derivs.push(dynamics::chain(k, &cs, &init[axis], si));
                }
                ex.push(ti);
                ex.extend(b.coeffs.iter().copied());
                parts.push(rel(MPoly::var(ti), Rel::Gt, MPoly::zero()));
                for axis in 0..p.dimension {
                    for j in 0..p.integrators {
                        parts.push(eq(b.derivs[axis][j].clone(), c(&to.derivs[j][axis])));
                    }
                }
                parts.extend(zero_initial_acceleration(p, &cvar));
                let mut body = pattern_atoms(p, &b_s, &displacement_pattern(from, to));
                body.extend(constraints_at_var(p, &b_s, si));
                inner.push(Formula::Implies(Box::new(in_0_t(si, ti)), Box::new(Formula::And(body))));
                univ.push(si);
            }
            parts.extend(inner);
            Prenex {
                description: format!("(12) the decomposition through {} waypoint(s), each segment with its displacement's velocity pattern", p.waypoints.len()),
                free: vec![],
                blocks: vec![(true, ex), (false, univ)],
                matrix: Formula::And(parts),
            }
        }
    })
}

/// [`constraints_at`] for a segment-specific time variable.
fn constraints_at_var(p: &Problem, b_s: &Built, si: Var) -> Vec<Formula> {
    let s = Var::new("s");
    let renamed = Built {
        derivs: b_s.derivs.iter().map(|d| d.iter().map(|q| q.rename(&|x| if x == si { s } else { x })).collect()).collect(),
        coeffs: Vec::new(),
    };
    constraints_at(p, &renamed)
        .into_iter()
        .map(|f| f.map_atoms(&mut |a: &Atom| Formula::Atom(Atom { poly: a.poly.rename(&|x| if x == s { si } else { x }), rel: a.rel })))
        .collect()
}
