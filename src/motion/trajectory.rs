//! Piecewise-polynomial trajectories with exact rational coefficients.
//!
//! Each segment runs on its own local time `t in [0, duration]`. Per axis it stores the
//! position polynomial; velocity and input are its derivatives (the input is derivative `k` for a
//! chain of `k` integrators). On the wire (plan's output, verify's input) every polynomial is a
//! list of exact coefficient strings, lowest degree first.

use super::json::{self, Obj};
use crate::arith::Rat;
use crate::error::Error;
use crate::poly::UPoly;
use serde_json::Value;

/// One segment: a duration and, per axis, the position polynomial in local time.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    pub duration: Rat,
    pub position: Vec<UPoly>,
    /// A velocity pattern claimed by the input file (e.g. the paper's printed labels), if any.
    pub claimed_pattern: Option<String>,
    /// Velocity and input polynomials as given in the input file (checked against the
    /// position's derivatives by `verify`), if any.
    pub claimed_velocity: Option<Vec<UPoly>>,
    pub claimed_input: Option<Vec<UPoly>>,
}

impl Segment {
    /// Derivative `j` of the position on every axis.
    pub fn derivative(&self, j: usize) -> Vec<UPoly> {
        self.position
            .iter()
            .map(|p| {
                let mut q = p.clone();
                for _ in 0..j {
                    q = q.derivative();
                }
                q
            })
            .collect()
    }
}

/// A trajectory: consecutive segments.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pub segments: Vec<Segment>,
}

/// Most digits (numerator and denominator together) of one coefficient of a trajectory's
/// polynomials, as `verify` reads them: more than a number of the problem file
/// ([`Rat::MAX_DIGITS`]), because the planner's coefficients are built from the problem's
/// numbers (a position coefficient of degree `j` of a segment of duration `T` is a displacement
/// over `T^j`, and degrees reach `MAX_INTEGRATORS + MAX_INPUT_DEGREE`). `api` refuses, with a
/// clear error, to print a plan with a longer coefficient, so what `plan` prints `verify` reads.
pub const MAX_COEFFICIENT_DIGITS: usize =
    (super::model::MAX_INTEGRATORS as usize + super::model::MAX_INPUT_DEGREE as usize + 4) * Rat::MAX_DIGITS;

fn parse_poly_list(v: &Value, path: &str, dimension: usize) -> Result<Vec<UPoly>, Error> {
    let axes = json::array(v, path, 64)?;
    if axes.len() != dimension {
        return Err(Error::invalid(path, format!("has {} axes, but the dimension is {dimension}", axes.len())));
    }
    let mut out = Vec::with_capacity(dimension);
    for (i, a) in axes.iter().enumerate() {
        let p = json::index(path, i);
        let cs = json::array(a, &p, 64)?;
        let coeffs = cs
            .iter()
            .enumerate()
            .map(|(j, c)| json::number_with_limit(c, &json::index(&p, j), MAX_COEFFICIENT_DIGITS))
            .collect::<Result<Vec<_>, _>>()?;
        out.push(UPoly::new(coeffs));
    }
    Ok(out)
}

impl Trajectory {
    /// Read the `trajectory` field (the shape of plan's output: `{"segments": [...]}`).
    ///
    /// # Errors
    /// [`Error::Invalid`] with the field path.
    pub fn from_json(v: &Value, path: &str, dimension: usize) -> Result<Trajectory, Error> {
        let mut o = Obj::new(v, path)?;
        let segs_path = o.field("segments");
        let segs = json::array(o.req("segments")?, &segs_path, super::model::MAX_WAYPOINTS + 1)?;
        // plan's output carries other fields (feasible, reason, ...): accept and ignore them.
        // (`live` and `replanned` are a live re-plan's, which the page may export too.)
        for k in ["feasible", "reason", "version", "infeasibility", "certificate", "total_duration", "live", "replanned", "steps"] {
            o.get(k);
        }
        o.finish()?;
        let mut segments = Vec::with_capacity(segs.len());
        for (i, s) in segs.iter().enumerate() {
            let sp = json::index(&segs_path, i);
            let mut so = Obj::new(s, &sp)?;
            let duration = json::number(so.req("duration")?, &so.field("duration"))?;
            if !duration.is_positive() {
                return Err(Error::invalid(so.field("duration"), format!("{duration} is not a positive duration")));
            }
            let position = parse_poly_list(so.req("position")?, &so.field("position"), dimension)?;
            let claimed_velocity = match so.get("velocity") {
                None => None,
                Some(v) => Some(parse_poly_list(v, &so.field("velocity"), dimension)?),
            };
            let claimed_input = match so.get("input") {
                None => None,
                Some(v) => Some(parse_poly_list(v, &so.field("input"), dimension)?),
            };
            let claimed_pattern = match so.get("pattern") {
                None => None,
                Some(p) => Some(json::string(p, &so.field("pattern"))?.to_string()),
            };
            // Fields of plan's output that verify recomputes itself (`curved` is the search's report).
            for k in ["index", "from", "to", "decision", "reason", "method", "duration_approx", "duration_choice", "min_duration", "parameter_set", "failure", "duration_independent", "curved", "parameter_region"] {
                so.get(k);
            }
            so.finish()?;
            segments.push(Segment { duration, position, claimed_pattern, claimed_velocity, claimed_input });
        }
        Ok(Trajectory { segments })
    }

    /// Sampled points for drawing and CSV export (floats, labelled approximations).
    pub fn samples(&self, per_segment: usize) -> Vec<(f64, Vec<f64>)> {
        let mut out = Vec::new();
        let mut t0 = 0.0;
        for s in &self.segments {
            let d = s.duration.to_f64_approx();
            for i in 0..=per_segment {
                let t = Rat::from_i64(i as i64) * &s.duration / Rat::from_i64(per_segment.max(1) as i64);
                let pos = s.position.iter().map(|p| p.eval(&t).to_f64_approx()).collect();
                out.push((t0 + t.to_f64_approx(), pos));
            }
            t0 += d;
        }
        out
    }
}
