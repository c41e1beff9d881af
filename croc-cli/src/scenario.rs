//! Scenario files: one schema, TOML for people and JSON for machines.
//!
//! Reading is two steps. Serde reads the file into the raw types below
//! (unknown fields and wrong types are errors, with their path, thanks to
//! `serde_path_to_error`); [`validate`] then checks every value and builds
//! the typed [`Scenario`], naming the offending field in each error
//! (`phase[2].contacts[0].normal: zero vector`).

use std::fmt;
use std::path::Path;

use croc_kernel::cone::Orientation;
use croc_kernel::problem::{Cost, Formulation, ProblemKind, State};
use croc_kernel::{Constraint, ConstraintSet, VariantId};

/// The schema version this command reads.
pub const SCHEMA: u32 = 1;

/// A bad scenario: which field, and what is wrong with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScenarioError {
    /// Path of the field (`problem.durations[1]`), or the file for syntax errors.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl ScenarioError {
    fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        ScenarioError {
            field: field.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

impl std::error::Error for ScenarioError {}

/// How duration combinations are searched.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Search {
    /// The first feasible combination, in order.
    First,
    /// The feasible combination of lowest cost (largest margin).
    Best,
}

/// One contact, validated.
#[derive(Debug, Clone, PartialEq)]
pub enum ContactSpec {
    /// A rectangular foot.
    Rectangle {
        /// Centre.
        center: [f64; 3],
        /// Normal or rotation.
        orientation: Orientation<f64>,
        /// Full length.
        length: f64,
        /// Full width.
        width: f64,
        /// Friction.
        mu: f64,
    },
    /// Points sharing a normal (a single point is a list of one).
    Points {
        /// The points.
        points: Vec<[f64; 3]>,
        /// Their unit normal.
        normal: [f64; 3],
        /// Friction.
        mu: f64,
    },
}

/// Where a phase's wrench cone comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum ConeSpec {
    /// Computed from contacts.
    Contacts(Vec<ContactSpec>),
    /// Given as rows `H w_full <= h`.
    Rows {
        /// `H`.
        h: Vec<[f64; 6]>,
        /// `h`.
        rhs: Vec<f64>,
    },
}

/// One contact phase.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseSpec {
    /// Its cone.
    pub cone: ConeSpec,
    /// Optional `A c <= b`.
    pub kinematics: Option<(Vec<[f64; 3]>, Vec<f64>)>,
}

/// A validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Robot mass.
    pub mass: f64,
    /// Gravity.
    pub gravity: [f64; 3],
    /// The question.
    pub kind: ProblemKind,
    /// The curve variant the constraints select.
    pub variant: VariantId,
    /// Continuous or discretized.
    pub formulation: Formulation<f64>,
    /// What to minimise.
    pub cost: Cost<f64>,
    /// Candidate duration combinations, one duration per phase each.
    pub durations: Vec<Vec<f64>>,
    /// How they are searched.
    pub search: Search,
    /// Subtracted from each normalised dynamic row.
    pub margin: f64,
    /// Optional componentwise bounds.
    pub max_velocity: Option<f64>,
    /// Optional componentwise bounds.
    pub max_acceleration: Option<f64>,
    /// Start state.
    pub start: State<f64>,
    /// Goal state (transition only).
    pub goal: State<f64>,
    /// The phases.
    pub phases: Vec<PhaseSpec>,
}

mod raw {
    use serde::Deserialize;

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
        pub formulation: Option<Formulation>,
        pub cost: Option<Cost>,
        pub durations: Vec<Vec<f64>>,
        pub search: Option<String>,
        pub margin: Option<f64>,
        pub max_velocity: Option<f64>,
        pub max_acceleration: Option<f64>,
    }

    #[derive(Deserialize)]
    #[serde(untagged)]
    pub enum Formulation {
        Name(String),
        Discretized { discretized: Sampling },
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Sampling {
        pub points_per_phase: Option<usize>,
        pub time_step: Option<f64>,
    }

    #[derive(Deserialize)]
    #[serde(untagged)]
    pub enum Cost {
        Name(String),
        EndTarget { end_target: [f64; 3] },
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct StateSpec {
        pub c: [f64; 3],
        pub dc: Option<[f64; 3]>,
        pub ddc: Option<[f64; 3]>,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Phase {
        pub contacts: Option<Vec<Contact>>,
        pub cone: Option<Cone>,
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
}

/// Reads and validates a scenario file (`.json` as JSON, anything else as TOML).
pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
    let file = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| ScenarioError::new(&file, e.to_string()))?;
    let is_json = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    parse(&text, is_json, &file)
}

/// Parses and validates scenario text.
pub fn parse(text: &str, is_json: bool, file: &str) -> Result<Scenario, ScenarioError> {
    let raw: raw::Scenario = if is_json {
        let de = &mut serde_json::Deserializer::from_str(text);
        serde_path_to_error::deserialize(de)
            .map_err(|e| path_error(file, e.path().to_string(), e.inner().to_string()))?
    } else {
        let de = toml::Deserializer::new(text);
        serde_path_to_error::deserialize(de).map_err(|e| {
            // Syntax errors have no field: name the line and column instead.
            let at = match e.inner().span() {
                Some(span) => {
                    let before = &text[..span.start.min(text.len())];
                    let line = before.matches('\n').count() + 1;
                    let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
                    format!("{file}:{line}:{column}")
                }
                None => file.to_string(),
            };
            path_error(&at, e.path().to_string(), e.inner().message().to_string())
        })?
    };
    validate(raw)
}

fn path_error(file: &str, path: String, message: String) -> ScenarioError {
    let field = if path.is_empty() || path == "." {
        file.to_string()
    } else {
        path
    };
    ScenarioError::new(field, message.trim().to_string())
}

fn finite(field: &str, values: &[f64]) -> Result<(), ScenarioError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ScenarioError::new(field, "not a finite number"))
    }
}

fn positive(field: &str, v: f64) -> Result<f64, ScenarioError> {
    finite(field, &[v])?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(ScenarioError::new(
            field,
            format!("must be positive, found {v}"),
        ))
    }
}

fn unit(field: &str, n: [f64; 3]) -> Result<[f64; 3], ScenarioError> {
    finite(field, &n)?;
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if len < 1e-12 {
        return Err(ScenarioError::new(field, "zero vector"));
    }
    // People write normals like [0.42, 0, 0.906]: normalise them.
    Ok(n.map(|v| v / len))
}

/// The rotation matrix of a quaternion `[x, y, z, w]` (normalised first).
fn rotation(field: &str, q: [f64; 4]) -> Result<[[f64; 3]; 3], ScenarioError> {
    finite(field, &q)?;
    let len = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    if len < 1e-12 {
        return Err(ScenarioError::new(field, "zero quaternion"));
    }
    let [x, y, z, w] = q.map(|v| v / len);
    Ok([
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - z * w),
            2.0 * (x * z + y * w),
        ],
        [
            2.0 * (x * y + z * w),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - x * w),
        ],
        [
            2.0 * (x * z - y * w),
            2.0 * (y * z + x * w),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ])
}

fn state(field: &str, s: &raw::StateSpec) -> Result<State<f64>, ScenarioError> {
    finite(&format!("{field}.c"), &s.c)?;
    let dc = s.dc.unwrap_or([0.0; 3]);
    let ddc = s.ddc.unwrap_or([0.0; 3]);
    finite(&format!("{field}.dc"), &dc)?;
    finite(&format!("{field}.ddc"), &ddc)?;
    Ok(State { c: s.c, dc, ddc })
}

fn contact(field: &str, c: &raw::Contact) -> Result<ContactSpec, ScenarioError> {
    let mu = positive(&format!("{field}.mu"), c.mu)?;
    let kinds = [c.rectangle.is_some(), c.points.is_some(), c.point.is_some()];
    if kinds.iter().filter(|k| **k).count() != 1 {
        return Err(ScenarioError::new(
            field,
            "needs exactly one of `rectangle`, `points` or `point`",
        ));
    }
    if let Some(r) = &c.rectangle {
        if c.normal.is_some() {
            return Err(ScenarioError::new(
                format!("{field}.normal"),
                "a rectangle takes its normal inside `rectangle`",
            ));
        }
        let rf = format!("{field}.rectangle");
        finite(&format!("{rf}.center"), &r.center)?;
        let orientation = match (r.normal, r.rotation) {
            (Some(n), None) => Orientation::Normal(unit(&format!("{rf}.normal"), n)?),
            (None, Some(q)) => Orientation::Rotation(rotation(&format!("{rf}.rotation"), q)?),
            _ => {
                return Err(ScenarioError::new(
                    &rf,
                    "needs exactly one of `normal` or `rotation`",
                ))
            }
        };
        return Ok(ContactSpec::Rectangle {
            center: r.center,
            orientation,
            length: positive(&format!("{rf}.length"), r.length)?,
            width: positive(&format!("{rf}.width"), r.width)?,
            mu,
        });
    }
    let normal = unit(
        &format!("{field}.normal"),
        c.normal
            .ok_or_else(|| ScenarioError::new(format!("{field}.normal"), "missing"))?,
    )?;
    let points = match (&c.points, c.point) {
        (Some(list), _) => list.clone(),
        (None, Some(p)) => vec![p],
        (None, None) => Vec::new(),
    };
    if points.is_empty() {
        return Err(ScenarioError::new(format!("{field}.points"), "empty list"));
    }
    for (k, p) in points.iter().enumerate() {
        finite(&format!("{field}.points[{k}]"), p)?;
    }
    Ok(ContactSpec::Points { points, normal, mu })
}

fn phase(field: &str, p: &raw::Phase) -> Result<PhaseSpec, ScenarioError> {
    let cone = match (&p.contacts, &p.cone) {
        (Some(list), None) => {
            if list.is_empty() {
                return Err(ScenarioError::new(
                    format!("{field}.contacts"),
                    "empty list",
                ));
            }
            let contacts = list
                .iter()
                .enumerate()
                .map(|(i, c)| contact(&format!("{field}.contacts[{i}]"), c))
                .collect::<Result<Vec<_>, _>>()?;
            ConeSpec::Contacts(contacts)
        }
        (None, Some(c)) => {
            if c.h_rows.len() != c.h.len() {
                return Err(ScenarioError::new(
                    format!("{field}.cone"),
                    format!(
                        "{} rows in H but {} entries in h",
                        c.h_rows.len(),
                        c.h.len()
                    ),
                ));
            }
            for (i, row) in c.h_rows.iter().enumerate() {
                finite(&format!("{field}.cone.H[{i}]"), row)?;
            }
            finite(&format!("{field}.cone.h"), &c.h)?;
            ConeSpec::Rows {
                h: c.h_rows.clone(),
                rhs: c.h.clone(),
            }
        }
        _ => {
            return Err(ScenarioError::new(
                field,
                "needs exactly one of `contacts` or `cone`",
            ))
        }
    };
    let kinematics = match &p.kinematics {
        None => None,
        Some(k) => {
            if k.a.len() != k.b.len() {
                return Err(ScenarioError::new(
                    format!("{field}.kinematics"),
                    format!("{} rows in A but {} entries in b", k.a.len(), k.b.len()),
                ));
            }
            for (i, row) in k.a.iter().enumerate() {
                finite(&format!("{field}.kinematics.A[{i}]"), row)?;
            }
            finite(&format!("{field}.kinematics.b"), &k.b)?;
            Some((k.a.clone(), k.b.clone()))
        }
    };
    Ok(PhaseSpec { cone, kinematics })
}

fn validate(raw: raw::Scenario) -> Result<Scenario, ScenarioError> {
    if raw.schema != SCHEMA {
        return Err(ScenarioError::new(
            "schema",
            format!("version {} is not the supported {SCHEMA}", raw.schema),
        ));
    }
    let mass = positive("robot.mass", raw.robot.mass)?;
    let gravity = raw.robot.gravity.unwrap_or([0.0, 0.0, -9.81]);
    finite("robot.gravity", &gravity)?;
    let p = &raw.problem;
    let kind = match p.kind.as_str() {
        "transition" => ProblemKind::Transition,
        "zero_step" => ProblemKind::ZeroStep,
        "one_step" => ProblemKind::OneStep,
        other => {
            return Err(ScenarioError::new(
                "problem.kind",
                format!("unknown kind `{other}` (transition, zero_step, one_step)"),
            ))
        }
    };
    let mut set = ConstraintSet::EMPTY;
    for (i, name) in p.constraints.iter().enumerate() {
        let field = format!("problem.constraints[{i}]");
        let c = Constraint::from_name(name).ok_or_else(|| {
            let known: Vec<&str> = Constraint::ALL.iter().map(|c| c.name()).collect();
            ScenarioError::new(
                &field,
                format!("unknown constraint `{name}` (known: {})", known.join(", ")),
            )
        })?;
        if set.contains(c) {
            return Err(ScenarioError::new(&field, format!("`{name}` listed twice")));
        }
        if kind != ProblemKind::Transition && c == Constraint::EndPos {
            return Err(ScenarioError::new(
                &field,
                "capturability ends anywhere: end_pos is not allowed",
            ));
        }
        set = set.with(c);
    }
    if kind != ProblemKind::Transition {
        // End at rest: dc = ddc = 0 at the free end point.
        set = set.with(Constraint::EndVel).with(Constraint::EndAcc);
    }
    let variant = VariantId::from_constraints(set).ok_or_else(|| {
        let names: Vec<&str> = set.iter().map(Constraint::name).collect();
        ScenarioError::new(
            "problem.constraints",
            format!(
                "no generated curve variant has exactly [{}]",
                names.join(", ")
            ),
        )
    })?;
    let formulation = match &p.formulation {
        None => Formulation::Continuous,
        Some(raw::Formulation::Name(n)) if n == "continuous" => Formulation::Continuous,
        Some(raw::Formulation::Name(n)) => {
            return Err(ScenarioError::new(
                "problem.formulation",
                format!(
                    "unknown formulation `{n}` (\"continuous\" or {{ discretized = {{ ... }} }})"
                ),
            ))
        }
        Some(raw::Formulation::Discretized { discretized: s }) => {
            match (s.points_per_phase, s.time_step) {
                (Some(k), None) if k >= 2 => Formulation::PointsPerPhase(k),
                (Some(_), None) => {
                    return Err(ScenarioError::new(
                        "problem.formulation.discretized.points_per_phase",
                        "at least 2",
                    ))
                }
                (None, Some(dt)) => Formulation::TimeStep(positive(
                    "problem.formulation.discretized.time_step",
                    dt,
                )?),
                _ => {
                    return Err(ScenarioError::new(
                        "problem.formulation.discretized",
                        "needs exactly one of `points_per_phase` or `time_step`",
                    ))
                }
            }
        }
    };
    let cost = match &p.cost {
        None => Cost::None,
        Some(raw::Cost::Name(n)) => match n.as_str() {
            "none" => Cost::None,
            "acceleration" => Cost::Acceleration,
            "distance" => Cost::Distance,
            "margin" => Cost::RobustMargin,
            other => {
                return Err(ScenarioError::new(
                    "problem.cost",
                    format!("unknown cost `{other}` (none, acceleration, distance, margin, {{ end_target = [x, y, z] }})"),
                ))
            }
        },
        Some(raw::Cost::EndTarget { end_target }) => {
            finite("problem.cost.end_target", end_target)?;
            if kind == ProblemKind::Transition {
                return Err(ScenarioError::new("problem.cost.end_target", "a transition's end point is fixed"));
            }
            Cost::EndTarget(*end_target)
        }
    };
    let search = match p.search.as_deref() {
        None | Some("first") => Search::First,
        Some("best") => Search::Best,
        Some(other) => {
            return Err(ScenarioError::new(
                "problem.search",
                format!("unknown search `{other}` (first, best)"),
            ))
        }
    };
    let margin = p.margin.unwrap_or(0.0);
    finite("problem.margin", &[margin])?;
    let max_velocity = p
        .max_velocity
        .map(|v| positive("problem.max_velocity", v))
        .transpose()?;
    let max_acceleration = p
        .max_acceleration
        .map(|v| positive("problem.max_acceleration", v))
        .transpose()?;

    let start = state("init", &raw.init)?;
    let goal = match (&raw.goal, kind) {
        (Some(g), ProblemKind::Transition) => state("goal", g)?,
        (None, ProblemKind::Transition) => {
            return Err(ScenarioError::new(
                "goal",
                "a transition needs a goal state",
            ))
        }
        (Some(_), _) => {
            return Err(ScenarioError::new(
                "goal",
                "capturability has no goal: the end point is free",
            ))
        }
        (None, _) => State::default(),
    };
    let phases = raw
        .phases
        .iter()
        .enumerate()
        .map(|(i, ph)| phase(&format!("phase[{i}]"), ph))
        .collect::<Result<Vec<_>, _>>()?;
    let expected = match kind {
        ProblemKind::Transition => None,
        ProblemKind::ZeroStep => Some(1),
        ProblemKind::OneStep => Some(2),
    };
    if phases.is_empty() || expected.is_some_and(|n| n != phases.len()) {
        let want = expected.map_or("at least 1".to_string(), |n| n.to_string());
        return Err(ScenarioError::new(
            "phase",
            format!(
                "{} phase(s) for a {} problem, needs {want}",
                phases.len(),
                p.kind
            ),
        ));
    }
    if phases.len() > croc_kernel::problem::MAX_PHASES {
        return Err(ScenarioError::new(
            "phase",
            format!("at most {} phases", croc_kernel::problem::MAX_PHASES),
        ));
    }
    if p.durations.is_empty() {
        return Err(ScenarioError::new(
            "problem.durations",
            "no duration combination",
        ));
    }
    for (i, combo) in p.durations.iter().enumerate() {
        let field = format!("problem.durations[{i}]");
        if combo.len() != phases.len() {
            return Err(ScenarioError::new(
                &field,
                format!("{} durations for {} phases", combo.len(), phases.len()),
            ));
        }
        for (k, d) in combo.iter().enumerate() {
            positive(&format!("{field}[{k}]"), *d)?;
        }
    }
    Ok(Scenario {
        mass,
        gravity,
        kind,
        variant,
        formulation,
        cost,
        durations: p.durations.clone(),
        search,
        margin,
        max_velocity,
        max_acceleration,
        start,
        goal,
        phases,
    })
}
