//! The scenario file as serde reads it: every field as written, nothing
//! checked yet beyond its type.

use std::fmt;
use std::marker::PhantomData;

use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::Deserialize;

/// A value written either as a name (`"continuous"`) or as a table.
/// Hand-written instead of `#[serde(untagged)]` so that an error inside
/// the table keeps its field path and message.
pub enum NameOr<T> {
    Name(String),
    Table(T),
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for NameOr<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = NameOr<T>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a name in quotes or a table")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Ok(NameOr::Name(v.to_string()))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
                T::deserialize(de::value::MapAccessDeserializer::new(map)).map(NameOr::Table)
            }
        }
        d.deserialize_any(V(PhantomData))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub schema: u32,
    pub robot: Robot,
    pub problem: Problem,
    pub init: StateSpec,
    pub goal: Option<StateSpec>,
    #[serde(rename = "phase", default)]
    pub phases: Vec<Phase>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Robot {
    pub mass: f64,
    pub gravity: Option<[f64; 3]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Problem {
    pub kind: String,
    pub constraints: Vec<String>,
    pub formulation: Option<NameOr<FormulationTable>>,
    pub cost: Option<NameOr<CostTable>>,
    pub durations: Vec<Vec<f64>>,
    pub search: Option<String>,
    pub margin: Option<f64>,
    pub max_velocity: Option<f64>,
    pub max_acceleration: Option<f64>,
    pub max_angular_momentum: Option<f64>,
    pub max_angular_rate: Option<f64>,
    pub region: Option<Region>,
    pub max_iterations: Option<usize>,
    pub tolerance: Option<f64>,
    pub warm_start: Option<bool>,
    pub rows_on_demand: Option<bool>,
}

/// `{ discretized = { ... } }` or `{ continuous = { ... } }`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FormulationTable {
    pub discretized: Option<Sampling>,
    pub continuous: Option<Pieces>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pieces {
    pub subdivisions: Option<usize>,
    pub elevation: Option<usize>,
    pub refine: Option<String>,
    pub max_rows: Option<usize>,
    pub max_rounds: Option<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sampling {
    pub points_per_phase: Option<usize>,
    pub time_step: Option<f64>,
}

/// `{ end_target = [x, y, z] }`, `{ end_velocity = [vx, vy, vz] }` or
/// `{ acceleration = { angular_weight = w } }`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CostTable {
    pub end_target: Option<[f64; 3]>,
    pub end_velocity: Option<[f64; 3]>,
    pub acceleration: Option<Acceleration>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Acceleration {
    pub angular_weight: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    pub min: [f64; 3],
    pub max: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateSpec {
    pub c: Option<[f64; 3]>,
    pub dc: Option<[f64; 3]>,
    pub ddc: Option<[f64; 3]>,
    pub dddc: Option<[f64; 3]>,
    /// Angular momentum about the CoM (kg m^2/s).
    #[serde(rename = "L")]
    pub l: Option<[f64; 3]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Phase {
    pub contacts: Option<Vec<Contact>>,
    pub cone: Option<NameOr<Cone>>,
    pub flight: Option<bool>,
    pub kinematics: Option<Kinematics>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    pub rectangle: Option<Rectangle>,
    pub points: Option<Vec<[f64; 3]>>,
    pub point: Option<[f64; 3]>,
    pub normal: Option<[f64; 3]>,
    pub mu: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rectangle {
    pub center: [f64; 3],
    pub normal: Option<[f64; 3]>,
    pub rotation: Option<[f64; 4]>,
    pub length: f64,
    pub width: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cone {
    #[serde(rename = "H")]
    pub h_rows: Vec<[f64; 6]>,
    pub h: Vec<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Kinematics {
    #[serde(rename = "A")]
    pub a: Vec<[f64; 3]>,
    pub b: Vec<f64>,
}
