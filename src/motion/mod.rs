//! Motion planning (paper §§2-4, MATH.md §§1-5): the problem model and its validation, the
//! dynamics, the segment decomposition with exact minimal durations, certification of any
//! piecewise-polynomial trajectory, and the planner that puts them together.

pub mod certificate;
pub mod curved;
pub mod dynamics;
pub mod formulas;
pub mod freeduration;
pub mod json;
pub mod linear;
pub mod model;
pub mod numeric;
pub mod plan;
pub mod region;
pub mod segment;
pub mod trajectory;
pub mod validate;
pub mod verify;
pub mod wholesegment;

pub use model::{Continuity, FamilyChoice, InitialAcceleration, Problem, Region, State};
pub use trajectory::{Segment, Trajectory};
