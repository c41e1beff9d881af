//! The scenario file as serde reads it: every field as written, nothing
//! checked yet beyond its type.

use std::fmt;
use std::marker::PhantomData;

use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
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

/// `durations`: the candidate combinations, or the name of a shipped list
/// (`"steps"`).
pub enum Durations {
    Name(String),
    List(Vec<Vec<f64>>),
}

impl<'de> Deserialize<'de> for Durations {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Durations;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a list of duration combinations or a list's name in quotes")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Ok(Durations::Name(v.to_string()))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
                Vec::deserialize(de::value::SeqAccessDeserializer::new(seq)).map(Durations::List)
            }
        }
        d.deserialize_any(V)
    }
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
    pub durations: Durations,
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

/// `{ end_target = [x, y, z] }`, `{ end_velocity = [vx, vy, vz] }`,
/// `{ free_point = [x, y, z] }` or `{ acceleration = { angular_weight = w } }`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CostTable {
    pub end_target: Option<[f64; 3]>,
    pub end_velocity: Option<[f64; 3]>,
    pub free_point: Option<[f64; 3]>,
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
    /// For `points` / `point`: they are given in this frame, and the
    /// normal is its z axis.
    pub placement: Option<Placement>,
    pub mu: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rectangle {
    pub center: Option<[f64; 3]>,
    pub normal: Option<[f64; 3]>,
    pub rotation: Option<Rotation>,
    /// The foot frame (its origin the centre, its x axis the length, its
    /// z axis the normal), in place of `center` and `normal` / `rotation`.
    pub placement: Option<Placement>,
    pub length: f64,
    pub width: f64,
}

/// A number, or a row of numbers: the elements of a rotation or placement
/// as written, sorted out by [`Rotation`] and [`Placement`].
enum NumberOrRow {
    Number(f64),
    Row(Vec<f64>),
}

impl<'de> Deserialize<'de> for NumberOrRow {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = NumberOrRow;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number or a row of numbers")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
                Ok(NumberOrRow::Number(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
                Ok(NumberOrRow::Number(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
                Ok(NumberOrRow::Number(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut row = Vec::new();
                while let Some(v) = seq.next_element::<f64>()? {
                    row.push(v);
                }
                Ok(NumberOrRow::Row(row))
            }
        }
        d.deserialize_any(V)
    }
}

/// The rows of a matrix written as a list of rows, or a message saying
/// what was expected (`what`).
fn rows<E: de::Error>(items: Vec<NumberOrRow>, what: &str) -> Result<Vec<Vec<f64>>, E> {
    items
        .into_iter()
        .map(|item| match item {
            NumberOrRow::Row(r) => Ok(r),
            NumberOrRow::Number(_) => Err(E::custom(format!(
                "{what}: a list of rows, found a number among them"
            ))),
        })
        .collect()
}

/// A rotation as written: a quaternion `[x, y, z, w]`, or a 3x3 matrix
/// given by its rows (its columns the frame's axes in world coordinates,
/// as pinocchio's `SE3.rotation` and `numpy` write it).
pub enum Rotation {
    Quaternion([f64; 4]),
    Matrix(Vec<Vec<f64>>),
}

const ROTATION: &str = "a quaternion [x, y, z, w] or a 3x3 rotation matrix (a list of its rows)";

impl<'de> Deserialize<'de> for Rotation {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let items = Vec::<NumberOrRow>::deserialize(d)?;
        if items.iter().all(|i| matches!(i, NumberOrRow::Number(_))) {
            let q: Vec<f64> = items
                .iter()
                .filter_map(|i| match i {
                    NumberOrRow::Number(v) => Some(*v),
                    NumberOrRow::Row(_) => None,
                })
                .collect();
            return <[f64; 4]>::try_from(q.as_slice())
                .map(Rotation::Quaternion)
                .map_err(|_| {
                    de::Error::custom(format!("{ROTATION}, found {} number(s)", q.len()))
                });
        }
        let rows = rows(items, ROTATION)?;
        if rows.len() != 3 || rows.iter().any(|r| r.len() != 3) {
            let shape: Vec<usize> = rows.iter().map(Vec::len).collect();
            return Err(de::Error::custom(format!(
                "{ROTATION}, found rows of {shape:?} number(s)"
            )));
        }
        Ok(Rotation::Matrix(rows))
    }
}

/// A placement (an SE3 transform, the contact frame in the world) as
/// written: a 4x4 homogeneous matrix by its rows, or a table of a
/// `rotation` and a `translation`.
pub enum Placement {
    Matrix(Vec<Vec<f64>>),
    Table(PlacementTable),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlacementTable {
    pub rotation: Rotation,
    pub translation: [f64; 3],
}

const PLACEMENT: &str =
    "a 4x4 homogeneous matrix (a list of its rows) or { rotation, translation }";

impl<'de> Deserialize<'de> for Placement {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Placement;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(PLACEMENT)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut items = Vec::new();
                while let Some(item) = seq.next_element::<NumberOrRow>()? {
                    items.push(item);
                }
                let rows = rows(items, PLACEMENT)?;
                if rows.len() != 4 || rows.iter().any(|r| r.len() != 4) {
                    let shape: Vec<usize> = rows.iter().map(Vec::len).collect();
                    return Err(de::Error::custom(format!(
                        "{PLACEMENT}, found rows of {shape:?} number(s)"
                    )));
                }
                Ok(Placement::Matrix(rows))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
                PlacementTable::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(Placement::Table)
            }
        }
        d.deserialize_any(V)
    }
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
