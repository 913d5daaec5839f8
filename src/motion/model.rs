//! The planning problem: the robot, the boundary states, the bounds, the workspace and the
//! obstacles (paper §2, MATH.md §1), read from the versioned JSON problem file.
//!
//! ```json
//! { "version": 1, "dimension": 2, "integrators": 2, "input_degree": 2,
//!   "start": {"position": ["1","1"], "velocity": ["0","0"]},
//!   "goal":  {"position": ["4","4"]},
//!   "waypoints": [{"position": ["51/16","3/4"]}],
//!   "initial_acceleration": "zero",
//!   "velocity_bounds": [["-2","2"], ["-2","2"]], "acceleration_bounds": [["-1","1"], null],
//!   "workspace": "x >= 0 and y >= 0",
//!   "obstacles": [{"name": "disk", "region": "(x-2)^2 + (y-2)^2 <= 1"}],
//!   "durations": null }
//! ```
//! Numbers are exact: JSON integers or strings (`"0.75"`, `"51/16"`). A state's velocity left
//! out is 0 (rest); so are its higher derivatives for longer integrator chains.

use super::json::{self, Obj};
use crate::arith::Rat;
use crate::budget::Budget;
use crate::error::Error;
use crate::logic::{parse_formula, Formula};
use crate::poly::Var;
use serde_json::{json, Value};

/// The problem file's format version.
pub const FORMAT_VERSION: u64 = 1;
pub const MAX_DIMENSION: u64 = 3;
pub const MAX_INTEGRATORS: u64 = 4;
pub const MAX_INPUT_DEGREE: u64 = 8;
pub const MAX_WAYPOINTS: usize = 10_000;
pub const MAX_OBSTACLES: usize = 1_000;
/// Longest region text, in bytes.
pub const MAX_REGION_BYTES: usize = 64 * 1024;

/// A boundary state: position and its derivatives up to the chain length minus one.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// `derivs[0]` is the position, `derivs[1]` the velocity, ...; each has one entry per axis.
    pub derivs: Vec<Vec<Rat>>,
}

impl State {
    pub fn position(&self) -> &[Rat] {
        &self.derivs[0]
    }
    /// The velocity (all zeros for a one-integrator chain, whose state is the position only).
    pub fn velocity(&self) -> Vec<Rat> {
        self.derivs.get(1).cloned().unwrap_or_else(|| vec![Rat::zero(); self.derivs[0].len()])
    }
}

/// Whether each segment's input starts at zero (the paper's choice) or is free.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InitialAcceleration {
    Zero,
    Free,
}

/// How neighbouring segments are coupled at the waypoints (`"continuity"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Continuity {
    /// Each waypoint's full state is given (a derivative left out is 0): the segments are
    /// independent (the paper's setting, and the default).
    #[default]
    Position,
    /// A waypoint velocity left out is a shared unknown of its two segments.
    Velocity,
    /// A waypoint velocity or acceleration (chains of three or more integrators) left out is a
    /// shared unknown of its two segments. With two integrators the acceleration is the input,
    /// not a state: every waypoint's acceleration is shared, the input's value at the end of one
    /// segment and at the start of the next ([`Problem::shares_input`]).
    Acceleration,
}

impl Continuity {
    pub fn as_str(&self) -> &'static str {
        match self {
            Continuity::Position => "position",
            Continuity::Velocity => "velocity",
            Continuity::Acceleration => "acceleration",
        }
    }
    /// Derivative orders (1 velocity, 2 acceleration) shared across waypoints when left out.
    pub fn shared_orders(&self) -> usize {
        match self {
            Continuity::Position => 0,
            Continuity::Velocity => 1,
            Continuity::Acceleration => 2,
        }
    }
}

/// One entry of `"family_parameters"`: the family member chosen for a segment.
#[derive(Debug, Clone, PartialEq)]
pub struct FamilyChoice {
    pub segment: usize,
    pub values: Vec<Rat>,
}

/// Most `family_parameters` entries / values per entry.
pub const MAX_FAMILY_VALUES: usize = 8;

/// `[min, max]` per axis; `None` means unbounded on that axis.
pub type Bounds = Vec<Option<(Rat, Rat)>>;

/// A named region: the formula and the text it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Region {
    pub name: String,
    pub source: String,
    pub formula: Formula,
}

/// A validated planning problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub dimension: usize,
    /// Position variable names, one per axis.
    pub variables: Vec<Var>,
    /// Chain length per axis (2: position and velocity, the input is the acceleration).
    pub integrators: usize,
    /// Degree of each axis' input polynomial on a segment.
    pub input_degree: usize,
    pub start: State,
    pub goal: State,
    pub waypoints: Vec<State>,
    pub initial_acceleration: InitialAcceleration,
    pub velocity_bounds: Bounds,
    pub acceleration_bounds: Bounds,
    pub workspace: Option<Region>,
    pub obstacles: Vec<Region>,
    /// A fixed duration per segment, where given.
    pub durations: Vec<Option<Rat>>,
    /// How segments are coupled at the waypoints.
    pub continuity: Continuity,
    /// Per state (start, waypoints, goal), per derivative order: whether the file left it out.
    pub left_out: Vec<Vec<bool>>,
    /// Chosen family members, by segment.
    pub family_parameters: Vec<FamilyChoice>,
}

const DEFAULT_NAMES: [&str; 3] = ["x", "y", "z"];

/// Names the formulas use for time and parameters; position variables may not take them.
pub fn reserved_name(n: &str) -> bool {
    if matches!(n, "t" | "T" | "s" | "ex" | "all" | "and" | "or" | "not" | "true" | "false") {
        return true;
    }
    let mut cs = n.chars();
    match cs.next() {
        // input coefficients a0.., b0.., c0..; initial states x0, v..; durations T1..
        Some('a' | 'b' | 'c' | 'T') => {
            let rest: String = cs.collect();
            !rest.is_empty() && rest.chars().all(|c| c.is_ascii_digit() || c == '_')
        }
        _ => false,
    }
}

impl Problem {
    /// The obstacles as a reason names them: `obstacle "disk"`, or `one of the obstacles "a", "b"`.
    pub(crate) fn obstacles_phrase(&self) -> String {
        let names: Vec<String> = self.obstacles.iter().map(|o| format!("\"{}\"", o.name)).collect();
        if names.len() == 1 {
            format!("obstacle {}", names[0])
        } else {
            format!("one of the obstacles {}", names.join(", "))
        }
    }

    /// The states in order: start, waypoints, goal.
    pub fn states(&self) -> Vec<&State> {
        let mut v = vec![&self.start];
        v.extend(self.waypoints.iter());
        v.push(&self.goal);
        v
    }
    /// Whether derivative `j` of state `i` (of [`Problem::states`]) is a shared unknown of its
    /// two segments: a waypoint's velocity (or acceleration) left out under `"continuity"`.
    pub fn shares(&self, i: usize, j: usize) -> bool {
        j >= 1 && j <= self.continuity.shared_orders() && i > 0 && i < self.segment_count() && self.left_out.get(i).and_then(|l| l.get(j)).copied().unwrap_or(false)
    }
    /// Whether the input's value at state `i` (of [`Problem::states`]) is a shared unknown of its
    /// two segments: `"continuity": "acceleration"` with two integrators, where the acceleration
    /// is the input (not a state, so a waypoint cannot give it), at every waypoint. Under
    /// `"initial_acceleration": "zero"` the next segment's input starts at 0, so the shared
    /// value is 0.
    pub fn shares_input(&self, i: usize) -> bool {
        self.integrators == 2 && self.continuity == Continuity::Acceleration && i > 0 && i < self.segment_count()
    }
    /// Whether any waypoint state (or input value, [`Problem::shares_input`]) is shared (see
    /// [`Problem::shares`]).
    pub fn coupled(&self) -> bool {
        (1..self.segment_count()).any(|i| self.shares_input(i) || (1..self.integrators).any(|j| self.shares(i, j)))
    }
    /// Whether segment `i` has a shared waypoint quantity at either end.
    pub fn segment_coupled(&self, i: usize) -> bool {
        [i, i + 1].iter().any(|&e| self.shares_input(e) || (1..self.integrators).any(|j| self.shares(e, j)))
    }
    pub fn segment_count(&self) -> usize {
        self.waypoints.len() + 1
    }
    /// Field path of state `i` of [`Problem::states`].
    pub fn state_field(&self, i: usize) -> String {
        if i == 0 {
            "start".to_string()
        } else if i == self.segment_count() {
            "goal".to_string()
        } else {
            format!("waypoints[{}]", i - 1)
        }
    }

    /// Parse a problem file from JSON text.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the field path, the value and a hint; [`Error::InField`] with
    /// the line and column inside a region that does not parse.
    pub fn from_json_str(text: &str, budget: &Budget) -> Result<Problem, Error> {
        let v: Value = json::parse_strict(text, "the problem")?;
        Problem::from_json(&v, budget)
    }

    /// Read and validate a problem from a JSON value (see the module documentation).
    ///
    /// # Errors
    /// As [`Problem::from_json_str`].
    pub fn from_json(v: &Value, budget: &Budget) -> Result<Problem, Error> {
        let mut o = Obj::new(v, "")?;
        if let Some(ver) = o.get("version") {
            if ver.as_u64() != Some(FORMAT_VERSION) {
                return Err(Error::invalid("version", format!("{} is not a supported format version", json::show(ver)))
                    .with_hint(format!("this qeplan reads version {FORMAT_VERSION}")));
            }
        }
        let dimension = json::natural(o.req("dimension")?, "dimension", 1, MAX_DIMENSION)? as usize;
        let variables = match o.get("variables") {
            None => DEFAULT_NAMES[..dimension].iter().map(|n| Var::new(n)).collect(),
            Some(vs) => parse_variables(vs, dimension)?,
        };
        let integrators = match o.get("integrators") {
            None => 2,
            Some(k) => json::natural(k, "integrators", 1, MAX_INTEGRATORS)? as usize,
        };
        let input_degree = match o.get("input_degree") {
            None => 2,
            Some(r) => json::natural(r, "input_degree", 0, MAX_INPUT_DEGREE)? as usize,
        };
        let mut left_out = Vec::new();
        let start = parse_state(o.req("start")?, "start", dimension, integrators, &mut left_out)?;
        let waypoints = match o.get("waypoints") {
            None => Vec::new(),
            Some(w) => {
                let a = json::array(w, "waypoints", MAX_WAYPOINTS)?;
                a.iter()
                    .enumerate()
                    .map(|(i, s)| parse_state(s, &json::index("waypoints", i), dimension, integrators, &mut left_out))
                    .collect::<Result<Vec<_>, _>>()?
            }
        };
        let goal = parse_state(o.req("goal")?, "goal", dimension, integrators, &mut left_out)?;
        let initial_acceleration = match o.get("initial_acceleration") {
            None => InitialAcceleration::Zero,
            Some(Value::String(s)) if s == "zero" => InitialAcceleration::Zero,
            Some(Value::String(s)) if s == "free" => InitialAcceleration::Free,
            Some(other) => {
                return Err(Error::invalid("initial_acceleration", format!("{} is not allowed", json::show(other)))
                    .with_hint("use \"zero\" (the paper's choice) or \"free\""))
            }
        };
        let velocity_bounds = parse_bounds(o.get("velocity_bounds"), "velocity_bounds", dimension)?;
        let acceleration_bounds = parse_bounds(o.get("acceleration_bounds"), "acceleration_bounds", dimension)?;
        let workspace = match o.get("workspace") {
            None => None,
            Some(w) => Some(parse_region(w, "workspace", "workspace".to_string(), &variables, budget)?),
        };
        let obstacles = match o.get("obstacles") {
            None => Vec::new(),
            Some(a) => {
                let a = json::array(a, "obstacles", MAX_OBSTACLES)?;
                let mut out = Vec::with_capacity(a.len());
                for (i, ob) in a.iter().enumerate() {
                    let path = json::index("obstacles", i);
                    let mut oo = Obj::new(ob, &path)?;
                    let name = match oo.get("name") {
                        None => format!("obstacle {i}"),
                        Some(n) => json::string(n, &oo.field("name"))?.to_string(),
                    };
                    if name.chars().count() > 200 {
                        return Err(Error::invalid(oo.field("name"), "is longer than 200 characters"));
                    }
                    let field = oo.field("region");
                    let region = parse_region(oo.req("region")?, &field, name, &variables, budget)?;
                    oo.finish()?;
                    out.push(region);
                }
                out
            }
        };
        let segments = waypoints.len() + 1;
        let durations = match o.get("durations") {
            None => vec![None; segments],
            Some(d) => {
                let a = json::array(d, "durations", MAX_WAYPOINTS + 1)?;
                if a.len() != segments {
                    return Err(Error::invalid("durations", format!("has {} entries, but there are {segments} segments", a.len()))
                        .with_hint("give one duration (or null to let the planner choose) per segment"));
                }
                let mut out = Vec::with_capacity(a.len());
                for (i, x) in a.iter().enumerate() {
                    let path = json::index("durations", i);
                    if x.is_null() {
                        out.push(None);
                        continue;
                    }
                    let t = json::number(x, &path)?;
                    if !t.is_positive() {
                        return Err(Error::invalid(path, format!("{t} is not a positive duration")));
                    }
                    out.push(Some(t));
                }
                out
            }
        };
        let continuity = match o.get("continuity") {
            None => Continuity::Position,
            Some(Value::String(s)) if s == "position" => Continuity::Position,
            Some(Value::String(s)) if s == "velocity" => Continuity::Velocity,
            Some(Value::String(s)) if s == "acceleration" => Continuity::Acceleration,
            Some(other) => {
                return Err(Error::invalid("continuity", format!("{} is not allowed", json::show(other)))
                    .with_hint("use \"position\" (every waypoint state given; the default), \"velocity\" or \"acceleration\""))
            }
        };
        if continuity.shared_orders() >= 1 && integrators < 2 {
            return Err(Error::invalid("continuity", format!("\"{}\" needs a velocity state, but a chain of one integrator has none", continuity.as_str()))
                .with_hint("use \"integrators\": 2 or more, or \"continuity\": \"position\""));
        }
        if continuity == Continuity::Acceleration && integrators == 2 && !waypoints.is_empty() {
            // Each segment meets its end position and velocity, and the input's value at each
            // end that touches a waypoint (the shared acceleration) or the start under
            // "initial_acceleration": "zero": linearly independent conditions on the r + 1
            // input coefficients, so r + 1 must reach their number on every segment (with fewer
            // the proposed shared values cannot be met).
            let zero = initial_acceleration == InitialAcceleration::Zero;
            let segments = waypoints.len() + 1;
            let needed = (0..segments)
                .map(|i| 2 + usize::from(i > 0 || zero) + usize::from(i + 1 < segments))
                .max()
                .unwrap_or(2);
            if input_degree + 1 < needed {
                let which = if segments >= 3 {
                    "a segment between two waypoints meets its end position and velocity and the input's value at both ends (4 conditions per axis)".to_string()
                } else {
                    format!("a segment next to the waypoint meets its end position and velocity, the input's value at the waypoint{} ({needed} conditions per axis)", if zero { " and a(0) = 0 at its start (\"initial_acceleration\": \"zero\")" } else { "" })
                };
                return Err(Error::invalid("input_degree", format!("{input_degree} is too low for \"continuity\": \"acceleration\" with two integrators: {which}, which needs input_degree >= {}", needed - 1))
                    .with_hint(format!("use \"input_degree\": {} or more, or \"continuity\": \"velocity\"", needed - 1)));
            }
        }
        let family_parameters = match o.get("family_parameters") {
            None => Vec::new(),
            Some(a) => parse_family_parameters(a, segments)?,
        };
        o.finish()?;
        let p = Problem {
            dimension,
            variables,
            integrators,
            input_degree,
            start,
            goal,
            waypoints,
            initial_acceleration,
            velocity_bounds,
            acceleration_bounds,
            workspace,
            obstacles,
            durations,
            continuity,
            left_out,
            family_parameters,
        };
        super::validate::validate(&p, budget)?;
        Ok(p)
    }

    /// The canonical JSON form (exact numbers as strings), readable by [`Problem::from_json`].
    pub fn to_json(&self) -> Value {
        let state = |s: &State| {
            let mut m = serde_json::Map::new();
            m.insert("position".into(), strings(&s.derivs[0]));
            if s.derivs.len() > 1 {
                m.insert("velocity".into(), strings(&s.derivs[1]));
            }
            if s.derivs.len() > 2 {
                let higher: Vec<Value> = s.derivs[2..].iter().map(|d| strings(d)).collect();
                m.insert("higher".into(), Value::Array(higher));
            }
            Value::Object(m)
        };
        let bounds = |b: &Bounds| {
            if b.iter().all(|x| x.is_none()) {
                return Value::Null;
            }
            Value::Array(
                b.iter()
                    .map(|x| match x {
                        None => Value::Null,
                        Some((lo, hi)) => json!([lo.to_string(), hi.to_string()]),
                    })
                    .collect(),
            )
        };
        json!({
            "version": FORMAT_VERSION,
            "dimension": self.dimension,
            "variables": self.variables.iter().map(|v| v.name()).collect::<Vec<_>>(),
            "integrators": self.integrators,
            "input_degree": self.input_degree,
            "start": state(&self.start),
            "goal": state(&self.goal),
            "waypoints": self.waypoints.iter().map(state).collect::<Vec<_>>(),
            "initial_acceleration": match self.initial_acceleration { InitialAcceleration::Zero => "zero", InitialAcceleration::Free => "free" },
            "velocity_bounds": bounds(&self.velocity_bounds),
            "acceleration_bounds": bounds(&self.acceleration_bounds),
            "workspace": self.workspace.as_ref().map(|w| w.source.clone()),
            "obstacles": self.obstacles.iter().map(|o| json!({"name": o.name, "region": o.source})).collect::<Vec<_>>(),
            "continuity": self.continuity.as_str(),
            "family_parameters": self.family_parameters.iter().map(|c| json!({"segment": c.segment, "values": strings(&c.values)})).collect::<Vec<_>>(),
            "durations": if self.durations.iter().all(|d| d.is_none()) { Value::Null } else {
                Value::Array(self.durations.iter().map(|d| d.as_ref().map_or(Value::Null, |t| Value::String(t.to_string()))).collect())
            },
        })
    }
}

fn parse_family_parameters(v: &Value, segments: usize) -> Result<Vec<FamilyChoice>, Error> {
    let a = json::array(v, "family_parameters", MAX_WAYPOINTS + 1)?;
    let mut out: Vec<FamilyChoice> = Vec::with_capacity(a.len());
    for (i, e) in a.iter().enumerate() {
        let path = json::index("family_parameters", i);
        let mut o = Obj::new(e, &path)?;
        let sf = o.field("segment");
        let segment = json::natural(o.req("segment")?, &sf, 0, segments as u64 - 1)
            .map_err(|e| e.with_hint(format!("the problem has {segments} segment(s), numbered from 0")))? as usize;
        if out.iter().any(|c| c.segment == segment) {
            return Err(Error::invalid(sf, format!("segment {segment} is chosen twice")).with_hint("give one entry per segment"));
        }
        let vf = o.field("values");
        let vals = json::array(o.req("values")?, &vf, MAX_FAMILY_VALUES)?;
        let values = vals
            .iter()
            .enumerate()
            .map(|(j, x)| json::number(x, &json::index(&vf, j)).map_err(|e| e.with_hint("give each value as an exact rational string, e.g. \"3/2\" or \"-7\"")))
            .collect::<Result<Vec<_>, _>>()?;
        o.finish()?;
        out.push(FamilyChoice { segment, values });
    }
    Ok(out)
}

fn strings(v: &[Rat]) -> Value {
    Value::Array(v.iter().map(|x| Value::String(x.to_string())).collect())
}

fn parse_variables(v: &Value, dimension: usize) -> Result<Vec<Var>, Error> {
    let a = json::array(v, "variables", 64)?;
    if a.len() != dimension {
        return Err(Error::invalid("variables", format!("has {} names, but the dimension is {dimension}", a.len())));
    }
    let mut out: Vec<Var> = Vec::new();
    for (i, n) in a.iter().enumerate() {
        let path = json::index("variables", i);
        let s = json::string(n, &path)?;
        let ok = s.len() <= 32
            && s.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !ok {
            return Err(Error::invalid(path, format!("\"{s}\" is not a variable name"))
                .with_hint("use a letter or _ followed by letters, digits or _ (at most 32)"));
        }
        if reserved_name(s) {
            return Err(Error::invalid(path, format!("\"{s}\" is reserved for time, durations or input coefficients"))
                .with_hint("pick another name, e.g. x, y, z, px, py"));
        }
        let var = Var::new(s);
        if out.contains(&var) {
            return Err(Error::invalid(path, format!("\"{s}\" names two axes")));
        }
        out.push(var);
    }
    Ok(out)
}

fn parse_state(v: &Value, path: &str, dimension: usize, integrators: usize, left_out: &mut Vec<Vec<bool>>) -> Result<State, Error> {
    let mut o = Obj::new(v, path)?;
    left_out.push((0..integrators).map(|j| match j {
        0 => false,
        1 => !o.has("velocity"),
        _ => !o.has("higher"),
    }).collect());
    let position = json::vector(o.req("position")?, &o.field("position"), dimension, "coordinate")?;
    let mut derivs = vec![position];
    if integrators >= 2 {
        let vel = match o.get("velocity") {
            None => vec![Rat::zero(); dimension],
            Some(x) => json::vector(x, &o.field("velocity"), dimension, "velocity")?,
        };
        derivs.push(vel);
    } else if let Some(x) = o.get("velocity") {
        // A one-integrator chain has no velocity state; refuse a non-zero one rather than ignore it.
        let vel = json::vector(x, &o.field("velocity"), dimension, "velocity")?;
        if vel.iter().any(|x| !x.is_zero()) {
            return Err(Error::invalid(o.field("velocity"), "a chain of one integrator has no velocity state")
                .with_hint("remove the velocity or use \"integrators\": 2"));
        }
    }
    if integrators >= 3 {
        let higher = match o.get("higher") {
            None => vec![vec![Rat::zero(); dimension]; integrators - 2],
            Some(h) => {
                let path_h = o.field("higher");
                let a = json::array(h, &path_h, integrators - 2)?;
                if a.len() != integrators - 2 {
                    return Err(Error::invalid(path_h, format!("has {} entries; a chain of {integrators} integrators needs {} (acceleration, ...)", a.len(), integrators - 2)));
                }
                a.iter()
                    .enumerate()
                    .map(|(i, x)| json::vector(x, &json::index(&path_h, i), dimension, "value"))
                    .collect::<Result<Vec<_>, _>>()?
            }
        };
        derivs.extend(higher);
    } else {
        o.get("higher");
        if o.has("higher") {
            return Err(Error::invalid(o.field("higher"), format!("a chain of {integrators} integrators has no acceleration state")));
        }
    }
    o.finish()?;
    Ok(State { derivs })
}

fn parse_bounds(v: Option<&Value>, path: &str, dimension: usize) -> Result<Bounds, Error> {
    let Some(v) = v else { return Ok(vec![None; dimension]) };
    let a = json::array(v, path, 64)?;
    if a.len() != dimension {
        return Err(Error::invalid(path, format!("has {} entries, but the dimension is {dimension}", a.len()))
            .with_hint("give one [min, max] pair (or null) per axis"));
    }
    let mut out = Vec::with_capacity(dimension);
    for (i, b) in a.iter().enumerate() {
        let p = json::index(path, i);
        if b.is_null() {
            out.push(None);
            continue;
        }
        let pair = json::array(b, &p, 2)?;
        if pair.len() != 2 {
            return Err(Error::invalid(p, "expected [min, max]"));
        }
        let lo = json::number(&pair[0], &json::index(&p, 0))?;
        let hi = json::number(&pair[1], &json::index(&p, 1))?;
        if lo > hi {
            return Err(Error::invalid(p, format!("min {lo} is greater than max {hi}")).with_hint("swap them"));
        }
        out.push(Some((lo, hi)));
    }
    Ok(out)
}

fn parse_region(v: &Value, path: &str, name: String, variables: &[Var], budget: &Budget) -> Result<Region, Error> {
    let src = json::string(v, path)?;
    if src.len() > MAX_REGION_BYTES {
        return Err(Error::invalid(path, format!("is {} bytes long, more than the limit of {MAX_REGION_BYTES}", src.len())));
    }
    let formula = parse_formula(src, budget).map_err(|e| e.in_field(path))?;
    if !formula.is_quantifier_free() {
        return Err(Error::invalid(path, format!("\"{src}\" has a quantifier"))
            .with_hint("write regions without ex/all (quantified regions need quantifier elimination, not available yet)"));
    }
    for v in formula.free_vars() {
        if !variables.contains(&v) {
            let names: Vec<&str> = variables.iter().map(|x| x.name()).collect();
            return Err(Error::invalid(path, format!("unknown variable `{}` in \"{}\"", v.name(), src))
                .with_hint(format!("regions use the position variables {}", names.join(", "))));
        }
    }
    Ok(Region { name, source: src.to_string(), formula })
}
