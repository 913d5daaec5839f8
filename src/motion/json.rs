//! Reading structured JSON input with precise errors: every problem names the field path
//! (`waypoints[3].position[1]`), the value, and how to fix it; unknown fields are refused with
//! the known ones listed.

use crate::arith::Rat;
use crate::error::Error;
use serde_json::{Map, Value};

/// A JSON object being read: tracks which fields were consumed so unknown ones can be refused.
pub struct Obj<'a> {
    pub path: String,
    map: &'a Map<String, Value>,
    known: Vec<&'static str>,
}

// ---------------------------------------------------------------------------------------------
// Strict reading: serde_json's `Value` keeps the last of two equal keys, so `"obstacles"` given
// twice would silently drop the first list. These readers refuse a repeated key at any depth,
// naming the key's path (and, from text, its line and column).

/// A JSON value read with every object's keys checked for repeats; `path` names where it is.
struct StrictSeed {
    path: String,
}

/// What a repeated key is called in the error: its full path and the key itself.
const DUPLICATE_TAG: &str = "\u{1}duplicate\u{1}";

impl<'de> serde::de::DeserializeSeed<'de> for StrictSeed {
    type Value = Value;
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> serde::de::Visitor<'de> for StrictSeed {
    type Value = Value;
    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E>(self, b: bool) -> Result<Value, E> {
        Ok(Value::Bool(b))
    }
    fn visit_i64<E>(self, n: i64) -> Result<Value, E> {
        Ok(Value::from(n))
    }
    fn visit_u64<E>(self, n: u64) -> Result<Value, E> {
        Ok(Value::from(n))
    }
    fn visit_f64<E>(self, x: f64) -> Result<Value, E> {
        // Non-finite numbers cannot come from JSON text; a JS caller's NaN becomes null.
        Ok(serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number))
    }
    fn visit_str<E>(self, s: &str) -> Result<Value, E> {
        Ok(Value::String(s.to_string()))
    }
    fn visit_string<E>(self, s: String) -> Result<Value, E> {
        Ok(Value::String(s))
    }
    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_none<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_some<D: serde::Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut out = Vec::new();
        while let Some(v) = seq.next_element_seed(StrictSeed { path: index(&self.path, out.len()) })? {
            out.push(v);
        }
        Ok(Value::Array(out))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            let path = join(&self.path, &key);
            if out.contains_key(&key) {
                // The tag lets the caller tell this error from a syntax error and rebuild it
                // with the path; the key follows the path after a second tag.
                return Err(serde::de::Error::custom(format!("{DUPLICATE_TAG}{path}{DUPLICATE_TAG}{key}")));
            }
            let v = map.next_value_seed(StrictSeed { path })?;
            out.insert(key, v);
        }
        Ok(Value::Object(out))
    }
}

/// The error for a repeated key, from the tagged serde message (`None` if it is another error).
fn duplicate_error(text: &str, place: &str) -> Option<Error> {
    let start = text.find(DUPLICATE_TAG)? + DUPLICATE_TAG.len();
    let rest = &text[start..];
    let (path, tail) = rest.split_once(DUPLICATE_TAG)?;
    // serde_json appends " at line L column C" after the message; the key ends before it.
    let key = tail.split(" at line ").next().unwrap_or(tail);
    Some(
        Error::invalid(path, format!("appears twice in the same object{place}"))
            .with_hint(format!("keep one \"{key}\": a repeated key is refused because only the last would count")),
    )
}

/// Parse JSON text, refusing a key repeated in any object.
///
/// # Errors
/// [`Error::Invalid`] naming the repeated key's path (`waypoints[2].position`) with the line and
/// column of its second occurrence; `what` names the text in other messages (`the problem is not
/// valid JSON: ...`).
pub fn parse_strict(text: &str, what: &str) -> Result<Value, Error> {
    use serde::de::DeserializeSeed;
    let mut de = serde_json::Deserializer::from_str(text);
    let v = StrictSeed { path: String::new() }.deserialize(&mut de).and_then(|v| de.end().map(|()| v));
    v.map_err(|e| {
        let place = if e.line() > 0 { format!(" (the second time at line {}, column {})", e.line(), e.column()) } else { String::new() };
        duplicate_error(&e.to_string(), &place)
            .unwrap_or_else(|| Error::invalid("", format!("{what} is not valid JSON: {e}")))
    })
}

/// Deserialize a `serde_json::Value` refusing a repeated key at any depth (for request fields
/// that hold a problem: `#[serde(deserialize_with = "strict_value")]`).
///
/// # Errors
/// The deserializer's error, with a message naming the repeated key's path.
pub fn strict_value<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Value, D::Error> {
    use serde::de::DeserializeSeed;
    StrictSeed { path: String::new() }.deserialize(d).map_err(|e| {
        let text = e.to_string();
        match duplicate_error(&text, "") {
            Some(err) => serde::de::Error::custom(err.message()),
            None => e,
        }
    })
}

/// A short rendering of a JSON value for messages.
pub fn show(v: &Value) -> String {
    let s = v.to_string();
    if s.chars().count() > 60 {
        let cut: String = s.chars().take(57).collect();
        format!("{cut}...")
    } else {
        s
    }
}

/// What was found instead, said once: `null`, `true`, `the number 3`, `an array [1, 2]`.
pub fn found(v: &Value) -> String {
    match v {
        Value::Null => "null".to_string(),
        Value::Bool(b) => b.to_string(),
        other => format!("{} {}", kind(other), show(other)),
    }
}

pub fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

pub fn join(path: &str, field: &str) -> String {
    if path.is_empty() {
        field.to_string()
    } else {
        format!("{path}.{field}")
    }
}

pub fn index(path: &str, i: usize) -> String {
    format!("{path}[{i}]")
}

impl<'a> Obj<'a> {
    /// View `v` (at `path`) as an object.
    pub fn new(v: &'a Value, path: &str) -> Result<Obj<'a>, Error> {
        match v {
            Value::Object(map) => Ok(Obj { path: path.to_string(), map, known: Vec::new() }),
            other => Err(Error::invalid(
                path,
                format!("expected an object, found {}", found(other)),
            )),
        }
    }
    /// The field `name` if present and not null.
    pub fn get(&mut self, name: &'static str) -> Option<&'a Value> {
        self.known.push(name);
        match self.map.get(name) {
            None | Some(Value::Null) => None,
            Some(v) => Some(v),
        }
    }
    /// Whether the field is present (even as null).
    pub fn has(&self, name: &str) -> bool {
        self.map.contains_key(name)
    }
    /// The required field `name`.
    pub fn req(&mut self, name: &'static str) -> Result<&'a Value, Error> {
        let path = self.field(name);
        self.get(name).ok_or_else(|| Error::invalid(path, "is missing").with_hint(format!("add the field `{name}`")))
    }
    pub fn field(&self, name: &str) -> String {
        join(&self.path, name)
    }
    /// Refuse any field that was never asked for.
    pub fn finish(self) -> Result<(), Error> {
        for k in self.map.keys() {
            if !self.known.iter().any(|n| n == k) {
                let mut known = self.known.clone();
                known.dedup();
                return Err(Error::invalid(self.field(k), "is not a known field")
                    .with_hint(format!("known fields here: {}", known.join(", "))));
            }
        }
        Ok(())
    }
}

/// An exact number: a JSON integer, or a string holding an integer, decimal or fraction.
pub fn number(v: &Value, path: &str) -> Result<Rat, Error> {
    number_with_limit(v, path, Rat::MAX_DIGITS)
}

/// [`number`] with at most `limit` digits (a trajectory's coefficients, see
/// [`super::trajectory::MAX_COEFFICIENT_DIGITS`]).
pub fn number_with_limit(v: &Value, path: &str, limit: usize) -> Result<Rat, Error> {
    match v {
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                Ok(Rat::from_i64(i))
            } else if let Some(u) = n.as_u64() {
                Ok(Rat::from_int(crate::arith::Int::from(u)))
            } else {
                Err(Error::invalid(path, format!("{} is not an exact number in JSON", n))
                    .with_hint(format!("write it as a string, e.g. \"{n}\", so it stays exact")))
            }
        }
        Value::String(s) => Rat::parse_with_limit(s, limit).map_err(|e| {
            Error::invalid(path, format!("\"{}\": {e}", shorten(s)))
                .with_hint("write an integer, a decimal like \"0.75\" or a fraction like \"51/16\"")
        }),
        other => Err(Error::invalid(path, format!("expected a number, found {}", found(other)))
            .with_hint("write an integer, or a string like \"0.75\" or \"51/16\"")),
    }
}

fn shorten(s: &str) -> String {
    if s.chars().count() > 40 {
        let cut: String = s.chars().take(37).collect();
        format!("{cut}...")
    } else {
        s.to_string()
    }
}

/// A natural number within `[lo, hi]`.
pub fn natural(v: &Value, path: &str, lo: u64, hi: u64) -> Result<u64, Error> {
    match v.as_u64() {
        Some(n) if (lo..=hi).contains(&n) => Ok(n),
        _ => Err(Error::invalid(path, format!("{} is not allowed", show(v)))
            .with_hint(format!("use a whole number from {lo} to {hi}"))),
    }
}

/// An array (with at most `max` items).
pub fn array<'a>(v: &'a Value, path: &str, max: usize) -> Result<&'a Vec<Value>, Error> {
    match v {
        Value::Array(a) if a.len() <= max => Ok(a),
        Value::Array(a) => Err(Error::invalid(path, format!("has {} items, more than the limit of {max}", a.len()))),
        other => Err(Error::invalid(path, format!("expected an array, found {}", found(other)))),
    }
}

/// A list of exactly `n` exact numbers.
pub fn vector(v: &Value, path: &str, n: usize, what: &str) -> Result<Vec<Rat>, Error> {
    let a = array(v, path, 64)?;
    if a.len() != n {
        let count = if a.len() == 1 { "1 number".to_string() } else { format!("{} numbers", a.len()) };
        return Err(Error::invalid(path, format!("has {count}, but the dimension is {n}"))
            .with_hint(format!("give one {what} per axis")));
    }
    a.iter().enumerate().map(|(i, x)| number(x, &index(path, i))).collect()
}

pub fn string<'a>(v: &'a Value, path: &str) -> Result<&'a str, Error> {
    v.as_str().ok_or_else(|| Error::invalid(path, format!("expected a string, found {}", found(v))))
}
