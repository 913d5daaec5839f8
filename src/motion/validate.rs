//! Validation of a parsed problem: everything that makes the question ill-posed is refused with
//! the field, index and value, before any planning starts.

use super::model::Problem;
use crate::arith::Rat;
use crate::budget::Budget;
use crate::error::Error;
use crate::logic::Formula;
use crate::poly::Var;

fn fmt_point(p: &[Rat]) -> String {
    let parts: Vec<String> = p.iter().map(|x| x.to_string()).collect();
    format!("({})", parts.join(", "))
}

/// Exact truth of a quantifier-free region at a rational point.
pub fn region_holds(f: &Formula, vars: &[Var], point: &[Rat]) -> bool {
    f.eval(&|v| vars.iter().position(|&w| w == v).map(|i| point[i].clone()))
        .expect("invariant: regions are quantifier-free in the position variables")
}

/// Check the problem's consistency.
///
/// # Errors
/// [`Error::Invalid`] for: a state inside an obstacle or outside the workspace, a zero-length
/// segment, bounds that exclude a state's velocity or acceleration (or the zero initial
/// acceleration).
pub fn validate(p: &Problem, budget: &Budget) -> Result<(), Error> {
    let states = p.states();
    for (i, s) in states.iter().enumerate() {
        budget.spend("validation", 1 + p.obstacles.len() as u64)?;
        let field = p.state_field(i);
        let pos = s.position();
        for (k, ob) in p.obstacles.iter().enumerate() {
            if region_holds(&ob.formula, &p.variables, pos) {
                return Err(Error::invalid(
                    format!("{field}.position"),
                    format!("{} lies inside obstacle {k} \"{}\" ({})", fmt_point(pos), ob.name, ob.source),
                )
                .with_hint("move the point out of the obstacle (touching a closed obstacle counts as inside)"));
            }
        }
        if let Some(w) = &p.workspace {
            if !region_holds(&w.formula, &p.variables, pos) {
                return Err(Error::invalid(
                    format!("{field}.position"),
                    format!("{} lies outside the workspace ({})", fmt_point(pos), w.source),
                ));
            }
        }
        let vel = s.velocity();
        for axis in 0..p.dimension {
            if let Some((lo, hi)) = &p.velocity_bounds[axis] {
                if vel[axis] < *lo || vel[axis] > *hi {
                    return Err(Error::invalid(
                        format!("velocity_bounds[{axis}]"),
                        format!("[{lo}, {hi}] excludes the velocity {} of {field}", vel[axis]),
                    )
                    .with_hint(if vel[axis].is_zero() { "bounds must allow rest (0) at a waypoint at rest" } else { "widen the bounds or change the velocity" }));
                }
            }
            if let Some((lo, hi)) = &p.acceleration_bounds[axis] {
                if let Some(acc) = s.derivs.get(2) {
                    if acc[axis] < *lo || acc[axis] > *hi {
                        return Err(Error::invalid(
                            format!("acceleration_bounds[{axis}]"),
                            format!("[{lo}, {hi}] excludes the acceleration {} of {field}", acc[axis]),
                        ));
                    }
                }
                if p.initial_acceleration == super::model::InitialAcceleration::Zero
                    && (lo.is_positive() || hi.is_negative())
                {
                    return Err(Error::invalid(
                        format!("acceleration_bounds[{axis}]"),
                        format!("[{lo}, {hi}] excludes 0, but initial_acceleration \"zero\" starts every segment at a = 0"),
                    )
                    .with_hint("let the bounds contain 0, or use \"initial_acceleration\": \"free\""));
                }
            }
        }
        if i > 0 && states[i - 1] == *s {
            return Err(Error::invalid(
                field.clone(),
                format!("has the same state as {}: a segment of zero length", p.state_field(i - 1)),
            )
            .with_hint(if field.starts_with("waypoints") { "remove the repeated waypoint" } else { "move the goal away from the last point before it" }));
        }
    }
    Ok(())
}
