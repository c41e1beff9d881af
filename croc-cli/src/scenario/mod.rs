//! Scenario files: one schema, TOML for people and JSON for machines.
//!
//! Reading is three steps. Serde reads the file into the types of `raw`
//! (unknown fields and wrong types are errors, with their path, thanks to
//! `serde_path_to_error`); `validate` then checks its structure (names,
//! one-of choices, what is missing) and builds the typed [`Scenario`];
//! [`kernel::check`] last asks the kernel, which owns the rules for
//! numbers, about every number. Each error names the offending field
//! (`phase[2].contacts[0].normal: zero vector`).

use std::fmt;
use std::path::Path;

use crate::capacity::MAX_ROWS;
use croc_kernel::cone::Orientation;
use croc_kernel::limits::{self, Range};
use croc_kernel::problem::{
    Cost, Formulation, Problem, ProblemKind, Region, State, MAX_ELEVATION, MAX_SUBDIVISIONS,
};
use croc_kernel::{Constraint, ConstraintSet, Settings, VariantId, VariantInfo};

/// The schema version this command reads.
pub const SCHEMA: u32 = 1;

/// The shipped flat-ground walking step (`scenarios/walking_step.toml`),
/// what `croc solve` solves without a file.
pub const DEFAULT_SCENARIO: &str = include_str!("../../scenarios/walking_step.toml");

/// The name [`DEFAULT_SCENARIO`] is reported under.
pub const DEFAULT_SCENARIO_FILE: &str = "scenarios/walking_step.toml";

/// A bad scenario: which field, and what is wrong with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScenarioError {
    /// Path of the field (`problem.durations[1]`), or the file for syntax errors.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl ScenarioError {
    /// An error at `field`.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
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

/// The cover of tests/results/DURATIONS.md: the duration combinations (s)
/// that covered every random walking and platform step some combination of
/// the paper's grid makes feasible, most covering first. A scenario names
/// them `durations = "steps"` (three phases); with `search = "first"` a
/// planner solves at most this many QPs per step.
pub const STEP_DURATIONS: [[f64; 3]; 6] = [
    [0.4, 0.2, 0.4],
    [0.55, 0.65, 0.5],
    [0.3, 0.2, 0.25],
    [0.2, 0.2, 0.2],
    [0.3, 0.2, 0.35],
    [0.4, 0.4, 0.4],
];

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

impl ContactSpec {
    /// Its friction coefficient, to change in place (a sweep over it).
    pub fn mu_mut(&mut self) -> &mut f64 {
        match self {
            ContactSpec::Rectangle { mu, .. } | ContactSpec::Points { mu, .. } => mu,
        }
    }
}

/// What holds the robot up during a phase.
#[derive(Debug, Clone, PartialEq)]
pub enum SupportSpec {
    /// Contacts, whose cone is computed.
    Contacts(Vec<ContactSpec>),
    /// A cone given as rows `H w_full <= h` (no rows: every wrench allowed,
    /// written `cone = "unconstrained"`).
    Rows {
        /// `H`.
        h: Vec<[f64; 6]>,
        /// `h`.
        rhs: Vec<f64>,
    },
    /// No contact: the contact wrench is zero (a ballistic CoM).
    Flight,
}

/// One contact phase.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseSpec {
    /// What holds the robot up.
    pub support: SupportSpec,
    /// Optional `A c <= b`.
    pub kinematics: Option<(Vec<[f64; 3]>, Vec<f64>)>,
}

/// A validated scenario: the kernel's problem without its phases, which
/// are computed from `phases` when it runs (each contact phase's cone),
/// and what a scenario adds, its duration candidates and their search.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Every number, choice and bound of the problem (mass, gravity, kind,
    /// variant, states, formulation, cost, bounds, margin, region,
    /// settings), its `phases` empty: [`kernel::kernel_problem`] puts the
    /// kernel's phases in.
    pub problem: Problem<'static, f64>,
    /// Candidate duration combinations, one duration per phase each.
    pub durations: Vec<Vec<f64>>,
    /// How they are searched.
    pub search: Search,
    /// The phases, as the scenario gives them (contacts, cone rows or
    /// flight, kinematics).
    pub phases: Vec<PhaseSpec>,
}

pub mod kernel;
mod raw;

/// Checks the numbers of a scenario changed in place after it was read (a
/// sweep's item: another start, goal or durations), as reading it checks
/// them: the kernel's rules, each error naming its field.
pub fn check(s: &Scenario) -> Result<(), ScenarioError> {
    kernel::check(s)
}

/// Reads and validates a scenario file (`.json` as JSON, anything else as
/// TOML; `-` reads standard input).
pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
    if path == Path::new("-") {
        return load_stdin();
    }
    let file = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| ScenarioError::new(&file, e.to_string()))?;
    let is_json = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    parse(&text, is_json, &file)
}

/// A scenario piped in (the path `-`): JSON when it starts with `{` (a
/// TOML document cannot: it starts with a key, a table header or a
/// comment), TOML otherwise; errors name `<stdin>`.
fn load_stdin() -> Result<Scenario, ScenarioError> {
    use std::io::Read as _;
    const STDIN: &str = "<stdin>";
    let mut text = String::new();
    std::io::stdin()
        .read_to_string(&mut text)
        .map_err(|e| ScenarioError::new(STDIN, e.to_string()))?;
    let is_json = text.trim_start().starts_with('{');
    parse(&text, is_json, STDIN)
}

/// `file:line:column` of a byte offset in `text`.
fn position(file: &str, text: &str, offset: usize) -> String {
    let mut end = offset.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let before = &text[..end];
    let line = before.matches('\n').count() + 1;
    let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    format!("{file}:{line}:{column}")
}

/// The field a TOML text's byte `offset` is in, as the scenario's errors
/// name fields (`problem.max_iterations`, `phase[1].contacts`): the key
/// written at the start of its line, under the last table header above it
/// (an array of tables numbered by its headers so far); `None` when the
/// line starts with no key.
fn key_at(text: &str, offset: usize) -> Option<String> {
    let start = text.get(..offset)?.rfind('\n').map_or(0, |i| i + 1);
    let line = text.get(start..)?.lines().next()?;
    let (key, _) = line.split_once('=')?;
    let key = key.trim();
    let plain = |k: &str| {
        !k.is_empty()
            && k.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.')
    };
    if !plain(key) {
        return None;
    }
    let mut table = String::new();
    let mut counts: Vec<(String, usize)> = Vec::new();
    for header in text.get(..start)?.lines().map(str::trim) {
        if let Some(name) = header.strip_prefix("[[").and_then(|h| h.split_once("]]")) {
            let name = name.0.trim().to_string();
            let index = match counts.iter_mut().find(|(n, _)| *n == name) {
                Some((_, c)) => {
                    *c += 1;
                    *c - 1
                }
                None => {
                    counts.push((name.clone(), 1));
                    0
                }
            };
            table = format!("{name}[{index}]");
        } else if let Some(name) = header.strip_prefix('[').and_then(|h| h.split_once(']')) {
            table = name.0.trim().to_string();
        }
    }
    Some(if table.is_empty() {
        key.to_string()
    } else {
        format!("{table}.{key}")
    })
}

/// Parses and validates scenario text.
pub fn parse(text: &str, is_json: bool, file: &str) -> Result<Scenario, ScenarioError> {
    let raw: raw::Scenario = if is_json {
        // Syntax first, so that a syntax error names the line and column
        // (a typed read would only know the field it was in), and a top
        // level that is not an object is said as such.
        match serde_json::from_str::<serde_json::Value>(text) {
            Err(e) => {
                let at = format!("{file}:{}:{}", e.line(), e.column());
                let message = e.to_string();
                let message = message
                    .rsplit_once(" at line ")
                    .map_or(message.as_str(), |(m, _)| m);
                return Err(ScenarioError::new(at, message));
            }
            Ok(v) if !v.is_object() => {
                return Err(ScenarioError::new(
                    file,
                    format!(
                        "the top level must be an object {{ \"schema\": 1, ... }}, found {}",
                        json_kind(&v)
                    ),
                ))
            }
            Ok(_) => {}
        }
        let de = &mut serde_json::Deserializer::from_str(text);
        serde_path_to_error::deserialize(de).map_err(|e| {
            let inner = e.inner();
            let message = inner.to_string();
            let message = message
                .rsplit_once(" at line ")
                .map_or(message.as_str(), |(m, _)| m)
                .to_string();
            let at = format!("{file}:{}:{}", inner.line(), inner.column());
            path_error(&at, e.path().to_string(), message)
        })?
    } else {
        let de = toml::Deserializer::new(text);
        serde_path_to_error::deserialize(de).map_err(|e| {
            // Syntax errors have no field: name the line and column instead.
            let at = match e.inner().span() {
                Some(span) => position(file, text, span.start),
                None => file.to_string(),
            };
            // toml gives some syntax errors (a lone carriage return, a
            // control character in a comment) an empty message.
            let message = match e.inner().message().trim() {
                "" => "invalid TOML syntax (a control character or a lone carriage return?)",
                m => m,
            };
            // An error in a value TOML itself cannot read (an integer past
            // 64 bits) has no field path either: the key written on its
            // line names it.
            let key = e.inner().span().and_then(|span| key_at(text, span.start));
            let message = match key {
                Some(key) if e.path().to_string().is_empty() || e.path().to_string() == "." => {
                    format!("{message} (in `{key}`)")
                }
                _ => message.to_string(),
            };
            path_error(&at, e.path().to_string(), message)
        })?
    };
    validate(raw)
}

/// Validates a scenario given as a JSON value (what a host language builds
/// from its own dicts and arrays, without writing text first); errors name
/// the field, or `file` for the top level. Read through a reference: a
/// host that keeps the value (the Python package keeps its document) does
/// not copy it.
pub fn from_value(value: &serde_json::Value, file: &str) -> Result<Scenario, ScenarioError> {
    if !value.is_object() {
        return Err(ScenarioError::new(
            file,
            format!(
                "the top level must be an object {{ \"schema\": 1, ... }}, found {}",
                json_kind(value)
            ),
        ));
    }
    let raw: raw::Scenario = serde_path_to_error::deserialize(value)
        .map_err(|e| path_error(file, e.path().to_string(), e.inner().to_string()))?;
    validate(raw)
}

fn json_kind(v: &serde_json::Value) -> &'static str {
    match v {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "an object",
    }
}

/// The field path when there is one (`problem.kind`), with where it is
/// (`file:line:column`) otherwise.
///
/// A missing field is named itself (`problem.durations`, or `schema` at the
/// top level), not the table or place it is missing from.
fn path_error(at: &str, path: String, message: String) -> ScenarioError {
    let root = path.is_empty() || path == "." || path == "?";
    let missing = message
        .trim()
        .strip_prefix("missing field `")
        .and_then(|m| m.split_once('`'))
        .map(|(name, _)| name);
    let field = match (missing, root) {
        (Some(name), true) => name.to_string(),
        (Some(name), false) => format!("{path}.{name}"),
        (None, true) => at.to_string(),
        (None, false) => path,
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

/// Finite and within `range` (one of [`croc_kernel::limits`]), in `unit`.
fn in_range(field: &str, values: &[f64], range: Range, unit: &str) -> Result<(), ScenarioError> {
    finite(field, values)?;
    limits::check(values, range).map_err(|v| {
        let accepted = if range.signed {
            format!("magnitude at most {:e}", range.max)
        } else {
            format!("{:e} to {:e}", range.min, range.max)
        };
        out_of_range(field, v, &accepted, unit)
    })
}

/// "`v` is out of range (accepted: `accepted` `unit`)", without a space
/// where the quantity has no unit.
fn out_of_range(field: &str, v: f64, accepted: &str, unit: &str) -> ScenarioError {
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    ScenarioError::new(
        field,
        format!("{v:e} is out of range (accepted: {accepted}{unit})"),
    )
}

const COEFFICIENT: Range = Range::magnitude(limits::COEFFICIENT);

fn unit(field: &str, n: [f64; 3]) -> Result<[f64; 3], ScenarioError> {
    in_range(field, &n, COEFFICIENT, "")?;
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if len < 1e-12 {
        return Err(ScenarioError::new(field, "zero vector"));
    }
    // People write normals like [0.42, 0, 0.906]: normalised, as the kernel
    // normalises a normal of any length (one rule for the command, C and
    // Python); the verifier reads the unit normal from here.
    Ok(n.map(|v| v / len))
}

/// The rotation matrix of a quaternion `[x, y, z, w]` (normalised first).
fn rotation(field: &str, q: [f64; 4]) -> Result<[[f64; 3]; 3], ScenarioError> {
    in_range(field, &q, COEFFICIENT, "")?;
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

/// A rotation as written (a quaternion or a matrix), as a matrix.
fn rotation_of(field: &str, r: &raw::Rotation) -> Result<[[f64; 3]; 3], ScenarioError> {
    match r {
        raw::Rotation::Quaternion(q) => rotation(field, *q),
        raw::Rotation::Matrix(rows) => {
            let mut m = [[0.0; 3]; 3];
            for (out, row) in m.iter_mut().zip(rows) {
                *out = <[f64; 3]>::try_from(row.as_slice()).map_err(|_| {
                    ScenarioError::new(field, "a 3x3 rotation matrix: three rows of three")
                })?;
            }
            rotation_matrix(field, m)
        }
    }
}

/// How far a rotation matrix may be from orthonormal: the kernel's own
/// tolerance for a rectangle's rotation (a placement read from a robot
/// model in float64 is orthonormal to 1e-15).
const ROTATION_TOLERANCE: f64 = 1e-6;

/// A matrix given by its rows, checked to be a rotation: its columns (the
/// frame's axes in the world) unit and orthogonal, right-handed.
fn rotation_matrix(field: &str, m: [[f64; 3]; 3]) -> Result<[[f64; 3]; 3], ScenarioError> {
    finite(field, m.as_flattened())?;
    let column = |j: usize| m.map(|row| row[j]);
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (x, y, z) = (column(0), column(1), column(2));
    let cross = [
        x[1] * y[2] - x[2] * y[1],
        x[2] * y[0] - x[0] * y[2],
        x[0] * y[1] - x[1] * y[0],
    ];
    let off = [
        dot(x, x) - 1.0,
        dot(y, y) - 1.0,
        dot(z, z) - 1.0,
        dot(x, y),
        dot(y, z),
        dot(x, z),
        cross[0] - z[0],
        cross[1] - z[1],
        cross[2] - z[2],
    ];
    if off.iter().any(|v| v.abs() > ROTATION_TOLERANCE) {
        return Err(ScenarioError::new(
            field,
            "not a rotation matrix: its columns (the frame's axes) must be unit, orthogonal and right-handed (to 1e-6)",
        ));
    }
    Ok(m)
}

/// A placement as written: its rotation (by rows) and its translation.
fn placement(field: &str, p: &raw::Placement) -> Result<([[f64; 3]; 3], [f64; 3]), ScenarioError> {
    match p {
        raw::Placement::Table(t) => {
            finite(&format!("{field}.translation"), &t.translation)?;
            Ok((
                rotation_of(&format!("{field}.rotation"), &t.rotation)?,
                t.translation,
            ))
        }
        raw::Placement::Matrix(rows) => {
            let row = |i: usize| -> Result<[f64; 4], ScenarioError> {
                rows.get(i)
                    .and_then(|r| <[f64; 4]>::try_from(r.as_slice()).ok())
                    .ok_or_else(|| {
                        ScenarioError::new(field, "a 4x4 homogeneous matrix: four rows of four")
                    })
            };
            let [r0, r1, r2, last] = [row(0)?, row(1)?, row(2)?, row(3)?];
            finite(field, &[r0, r1, r2, last].concat())?;
            if last != [0.0, 0.0, 0.0, 1.0] {
                return Err(ScenarioError::new(
                    field,
                    format!("the last row of a homogeneous matrix is [0, 0, 0, 1], found {last:?}"),
                ));
            }
            let m = [r0, r1, r2].map(|r| [r[0], r[1], r[2]]);
            Ok((rotation_matrix(field, m)?, [r0[3], r1[3], r2[3]]))
        }
    }
}

/// A state's position (if written), and the state with its derivatives (0
/// where not written) and a zero position.
type StateParts = (Option<[f64; 3]>, State<f64>);

/// The parts of a state that were written (their numbers are the
/// kernel's to check, [`kernel::check`]).
fn state_parts(s: &raw::StateSpec) -> StateParts {
    let state = State {
        c: [0.0; 3],
        dc: s.dc.unwrap_or([0.0; 3]),
        ddc: s.ddc.unwrap_or([0.0; 3]),
        dddc: s.dddc.unwrap_or([0.0; 3]),
        l: s.l.unwrap_or([0.0; 3]),
    };
    (s.c, state)
}

/// One rule for both ends: a part of `init` or `goal` that no constraint
/// uses is refused, naming the constraint that would use it (a value that
/// is silently ignored looks constrained). `uses` pairs the parts `c`,
/// `dc`, `ddc`, `dddc`, `L` with their constraints at this end.
fn refuse_unused(
    end: &str,
    spec: &raw::StateSpec,
    uses: [Constraint; 5],
    set: ConstraintSet,
) -> Result<(), ScenarioError> {
    let given = [
        spec.c.is_some(),
        spec.dc.is_some(),
        spec.ddc.is_some(),
        spec.dddc.is_some(),
        spec.l.is_some(),
    ];
    let parts = ["c", "dc", "ddc", "dddc", "L"];
    for ((given, constraint), part) in given.into_iter().zip(uses).zip(parts) {
        if given && !set.contains(constraint) {
            return Err(ScenarioError::new(
                format!("{end}.{part}"),
                format!(
                    "the constraints have no {}, so nothing uses it: remove {end}.{part} or add {}",
                    constraint.name(),
                    constraint.name()
                ),
            ));
        }
    }
    Ok(())
}

/// The goal of a transition: exactly the parts its end constraints use.
fn goal_state(g: Option<&raw::StateSpec>, set: ConstraintSet) -> Result<State<f64>, ScenarioError> {
    let empty = raw::StateSpec {
        c: None,
        dc: None,
        ddc: None,
        dddc: None,
        l: None,
    };
    let g = g.unwrap_or(&empty);
    refuse_unused(
        "goal",
        g,
        [
            Constraint::EndPos,
            Constraint::EndVel,
            Constraint::EndAcc,
            Constraint::EndJerk,
            Constraint::EndAm,
        ],
        set,
    )?;
    let (c, state) = state_parts(g);
    let c = match (c, set.contains(Constraint::EndPos)) {
        (Some(c), _) => c,
        (None, false) => [0.0; 3],
        (None, true) => {
            return Err(ScenarioError::new(
                "goal.c",
                "missing: the constraints have end_pos",
            ))
        }
    };
    Ok(State { c, ..state })
}

fn contact(field: &str, c: &raw::Contact) -> Result<ContactSpec, ScenarioError> {
    let mu = c.mu;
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
        if c.placement.is_some() {
            return Err(ScenarioError::new(
                format!("{field}.placement"),
                "a rectangle takes its placement inside `rectangle`",
            ));
        }
        let rf = format!("{field}.rectangle");
        let (center, orientation) = match (&r.placement, r.center, r.normal, &r.rotation) {
            (Some(p), None, None, None) => {
                let (rows, translation) = placement(&format!("{rf}.placement"), p)?;
                (translation, Orientation::Rotation(rows))
            }
            (Some(_), ..) => {
                return Err(ScenarioError::new(
                    format!("{rf}.placement"),
                    "a placement gives the centre and the orientation: leave out `center`, `normal` and `rotation`",
                ))
            }
            (None, None, ..) => {
                return Err(ScenarioError::new(
                    format!("{rf}.center"),
                    "missing field `center` (or give a `placement`)",
                ))
            }
            (None, Some(center), Some(n), None) => {
                (center, Orientation::Normal(unit(&format!("{rf}.normal"), n)?))
            }
            (None, Some(center), None, Some(q)) => (
                center,
                Orientation::Rotation(rotation_of(&format!("{rf}.rotation"), q)?),
            ),
            _ => {
                return Err(ScenarioError::new(
                    &rf,
                    "needs exactly one of `normal`, `rotation` or `placement`",
                ))
            }
        };
        return Ok(ContactSpec::Rectangle {
            center,
            orientation,
            length: r.length,
            width: r.width,
            mu,
        });
    }
    let points = match (&c.points, c.point) {
        (Some(list), _) => list.clone(),
        (None, Some(p)) => vec![p],
        (None, None) => Vec::new(),
    };
    let Some(p) = &c.placement else {
        let normal = unit(
            &format!("{field}.normal"),
            c.normal
                .ok_or_else(|| ScenarioError::new(format!("{field}.normal"), "missing"))?,
        )?;
        if points.is_empty() {
            return Err(ScenarioError::new(format!("{field}.points"), "empty list"));
        }
        return Ok(ContactSpec::Points { points, normal, mu });
    };
    // Points in the placement's frame: moved into the world, the normal
    // the frame's z axis (a sole's frame, a hand's).
    if c.normal.is_some() {
        return Err(ScenarioError::new(
            format!("{field}.normal"),
            "a placement sets the normal (its z axis): leave out `normal`",
        ));
    }
    let (r, t) = placement(&format!("{field}.placement"), p)?;
    if points.is_empty() {
        return Err(ScenarioError::new(format!("{field}.points"), "empty list"));
    }
    let moved = |p: [f64; 3]| {
        [0, 1, 2].map(|i| {
            r.get(i)
                .map_or(0.0, |row| row[0] * p[0] + row[1] * p[1] + row[2] * p[2])
                + t[i]
        })
    };
    let normal = r.map(|row| row[2]);
    Ok(ContactSpec::Points {
        points: points.into_iter().map(moved).collect(),
        normal,
        mu,
    })
}

fn support(field: &str, p: &raw::Phase) -> Result<SupportSpec, ScenarioError> {
    let given = [p.contacts.is_some(), p.cone.is_some(), p.flight.is_some()];
    if given.iter().filter(|g| **g).count() != 1 {
        return Err(ScenarioError::new(
            field,
            "needs exactly one of `contacts`, `cone` or `flight = true`",
        ));
    }
    if let Some(list) = &p.contacts {
        if list.is_empty() {
            return Err(ScenarioError::new(
                format!("{field}.contacts"),
                "empty list (a phase without contact is written `flight = true`)",
            ));
        }
        let contacts = list
            .iter()
            .enumerate()
            .map(|(i, c)| contact(&format!("{field}.contacts[{i}]"), c))
            .collect::<Result<Vec<_>, _>>()?;
        return Ok(SupportSpec::Contacts(contacts));
    }
    if let Some(flight) = p.flight {
        if !flight {
            return Err(ScenarioError::new(
                format!("{field}.flight"),
                "only `flight = true` is meaningful: give `contacts` or `cone` otherwise",
            ));
        }
        return Ok(SupportSpec::Flight);
    }
    match &p.cone {
        Some(raw::NameOr::Name(n)) if n == "unconstrained" => Ok(SupportSpec::Rows {
            h: Vec::new(),
            rhs: Vec::new(),
        }),
        Some(raw::NameOr::Name(n)) => Err(ScenarioError::new(
            format!("{field}.cone"),
            format!("unknown cone `{n}` (\"unconstrained\" or {{ H = [...], h = [...] }})"),
        )),
        Some(raw::NameOr::Table(c)) => {
            if c.h_rows.is_empty() {
                return Err(ScenarioError::new(
                    format!("{field}.cone"),
                    "no rows: write `cone = \"unconstrained\"` if every wrench is allowed, \
                     or `flight = true` for a phase without contact",
                ));
            }
            Ok(SupportSpec::Rows {
                h: c.h_rows.clone(),
                rhs: c.h.clone(),
            })
        }
        None => Err(ScenarioError::new(field, "no support")),
    }
}

fn phase(field: &str, p: &raw::Phase) -> Result<PhaseSpec, ScenarioError> {
    let support = support(field, p)?;
    let kinematics = p.kinematics.as_ref().map(|k| (k.a.clone(), k.b.clone()));
    Ok(PhaseSpec {
        support,
        kinematics,
    })
}

/// The curve variant of a constraint set, or what is wrong with the set.
fn variant_of(set: ConstraintSet) -> Result<VariantId, ScenarioError> {
    if let Some(v) = VariantId::from_constraints(set) {
        return Ok(v);
    }
    let names: Vec<&str> = set.iter().map(Constraint::name).collect();
    let hint = if !set.contains(Constraint::InitPos) {
        "every curve starts at the initial position: add init_pos".to_string()
    } else if set.contains(Constraint::InitAcc) && !set.contains(Constraint::InitVel) {
        "init_acc needs init_vel".to_string()
    } else if set.contains(Constraint::InitJerk) && !set.contains(Constraint::InitAcc) {
        "init_jerk needs init_acc".to_string()
    } else if set.contains(Constraint::EndJerk) && !set.contains(Constraint::EndAcc) {
        "end_jerk needs end_acc".to_string()
    } else if set.contains(Constraint::InitAm) != set.contains(Constraint::EndAm) {
        "init_am and end_am come together (L(0) and L(T) given, one free point)".to_string()
    } else {
        let known: Vec<&str> = VariantId::ALL.iter().map(|v| v.name()).collect();
        format!("the generated variants are {}", known.join(", "))
    };
    Err(ScenarioError::new(
        "problem.constraints",
        format!(
            "no generated curve variant has exactly [{}]: {hint}",
            names.join(", ")
        ),
    ))
}

fn formulation(
    f: Option<&raw::NameOr<raw::FormulationTable>>,
) -> Result<Formulation<f64>, ScenarioError> {
    match f {
        None => Ok(Formulation::Continuous),
        Some(raw::NameOr::Name(n)) if n == "continuous" => Ok(Formulation::Continuous),
        Some(raw::NameOr::Name(n)) => Err(ScenarioError::new(
            "problem.formulation",
            format!("unknown formulation `{n}` (\"continuous\", {{ continuous = {{ ... }} }} or {{ discretized = {{ ... }} }})"),
        )),
        Some(raw::NameOr::Table(raw::FormulationTable {
            discretized: None,
            continuous: Some(pieces),
        })) => continuous(pieces),
        Some(raw::NameOr::Table(raw::FormulationTable {
            discretized: Some(s),
            continuous: None,
        })) => {
            match (s.points_per_phase, s.time_step) {
                (Some(k), None) if k >= 2 => Ok(Formulation::PointsPerPhase(k)),
                (Some(_), None) => Err(ScenarioError::new(
                    "problem.formulation.discretized.points_per_phase",
                    "at least 2",
                )),
                (None, Some(dt)) => Ok(Formulation::TimeStep(dt)),
                _ => Err(ScenarioError::new(
                    "problem.formulation.discretized",
                    "needs exactly one of `points_per_phase` or `time_step`",
                )),
            }
        }
        Some(raw::NameOr::Table(_)) => Err(ScenarioError::new(
            "problem.formulation",
            "needs exactly one of `continuous` or `discretized`",
        )),
    }
}

/// `{ continuous = { subdivisions = k } }` or
/// `{ continuous = { refine = "adaptive", max_rows = .., max_rounds = .. } }`.
fn continuous(p: &raw::Pieces) -> Result<Formulation<f64>, ScenarioError> {
    let field = "problem.formulation.continuous";
    if let Some(r) = p.elevation {
        if p.subdivisions.is_some() || p.refine.is_some() {
            return Err(ScenarioError::new(
                field,
                "needs one of `subdivisions`, `elevation` or `refine`",
            ));
        }
        return match r {
            0 => Ok(Formulation::Continuous),
            r if r <= MAX_ELEVATION => Ok(Formulation::Elevated(r)),
            _ => Err(ScenarioError::new(
                format!("{field}.elevation"),
                format!("0 to {MAX_ELEVATION} degrees"),
            )),
        };
    }
    match (p.subdivisions, p.refine.as_deref()) {
        (Some(k), None) => {
            if p.max_rows.is_some() || p.max_rounds.is_some() {
                return Err(ScenarioError::new(
                    field,
                    "max_rows and max_rounds go with refine = \"adaptive\", not subdivisions",
                ));
            }
            match k {
                1 => Ok(Formulation::Continuous),
                k if (1..=MAX_SUBDIVISIONS).contains(&k) => Ok(Formulation::Subdivided(k)),
                _ => Err(ScenarioError::new(
                    format!("{field}.subdivisions"),
                    format!("1 to {MAX_SUBDIVISIONS} sub-pieces per phase"),
                )),
            }
        }
        (None, Some("adaptive")) => {
            let max_rows = p.max_rows.unwrap_or(MAX_ROWS);
            if !(1..=MAX_ROWS).contains(&max_rows) {
                return Err(ScenarioError::new(
                    format!("{field}.max_rows"),
                    format!("1 to {MAX_ROWS} rows"),
                ));
            }
            let max_rounds = p.max_rounds.unwrap_or(DEFAULT_ROUNDS);
            if !(1..=MAX_ROUNDS).contains(&max_rounds) {
                return Err(ScenarioError::new(
                    format!("{field}.max_rounds"),
                    format!("1 to {MAX_ROUNDS} rounds"),
                ));
            }
            Ok(Formulation::Adaptive {
                max_rows,
                max_rounds,
            })
        }
        (None, Some(other)) => Err(ScenarioError::new(
            format!("{field}.refine"),
            format!("unknown refinement `{other}` (\"adaptive\")"),
        )),
        (Some(_), Some(_)) => Err(ScenarioError::new(
            field,
            "needs one of `subdivisions` or `refine`, not both",
        )),
        (None, None) => Err(ScenarioError::new(
            field,
            "needs `subdivisions = k`, `elevation = r` or `refine = \"adaptive\"`",
        )),
    }
}

/// Rounds of adaptive refinement when the scenario does not say.
pub const DEFAULT_ROUNDS: usize = 16;
/// Most rounds a scenario may ask for (each halves at most four pieces).
pub const MAX_ROUNDS: usize = 256;

fn cost(
    c: Option<&raw::NameOr<raw::CostTable>>,
    variant: &VariantInfo,
) -> Result<Cost<f64>, ScenarioError> {
    let angular = variant.angular_momentum();
    match c {
        None => Ok(Cost::None),
        Some(raw::NameOr::Name(n)) => Cost::from_name(n).ok_or_else(|| {
            let named: Vec<&str> = Cost::<f64>::UNPARAMETERISED.iter().map(Cost::name).collect();
            ScenarioError::new(
                "problem.cost",
                format!("unknown cost `{n}` ({}, {{ end_target = [x, y, z] }}, {{ end_velocity = [vx, vy, vz] }}, {{ free_point = [x, y, z] }}, {{ acceleration = {{ angular_weight = w }} }})", named.join(", ")),
            )
        }),
        Some(raw::NameOr::Table(table)) => match (
            table.end_target,
            table.end_velocity,
            table.free_point,
            &table.acceleration,
        ) {
            (Some(end_target), None, None, None) => Ok(Cost::EndTarget(end_target)),
            (None, Some(end_velocity), None, None) => Ok(Cost::EndVelocity(end_velocity)),
            (None, None, Some(point), None) => Ok(Cost::FreePoint(point)),
            (None, None, None, Some(raw::Acceleration { angular_weight })) => {
                // The kernel accepts a weight a variant without angular
                // momentum ignores; a scenario says it is ignored.
                if !angular {
                    return Err(ScenarioError::new(
                        "problem.cost.acceleration.angular_weight",
                        "weighs the angular momentum, which these constraints do not have: add init_am",
                    ));
                }
                Ok(Cost::Effort {
                    angular_weight: *angular_weight,
                })
            }
            _ => Err(ScenarioError::new(
                "problem.cost",
                "a cost table holds one of `end_target`, `end_velocity`, `free_point` or `acceleration`",
            )),
        },
    }
}

fn region(r: Option<&raw::Region>) -> Option<Region<f64>> {
    r.map(|r| Region {
        min: r.min,
        max: r.max,
    })
}

fn validate(raw: raw::Scenario) -> Result<Scenario, ScenarioError> {
    if raw.schema != SCHEMA {
        return Err(ScenarioError::new(
            "schema",
            format!("version {} is not the supported {SCHEMA}", raw.schema),
        ));
    }
    let mass = raw.robot.mass;
    let gravity = raw.robot.gravity.unwrap_or([0.0, 0.0, -9.81]);
    let p = &raw.problem;
    let kind = ProblemKind::from_name(&p.kind).ok_or_else(|| {
        let known: Vec<&str> = ProblemKind::ALL.iter().map(|k| k.name()).collect();
        ScenarioError::new(
            "problem.kind",
            format!("unknown kind `{}` ({})", p.kind, known.join(", ")),
        )
    })?;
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
        // End at rest: dc = ddc = 0 (and dddc = 0 with end_jerk) at the
        // free end point, and L = 0 with angular momentum.
        set = set.with(Constraint::EndVel).with(Constraint::EndAcc);
        if set.contains(Constraint::InitAm) {
            set = set.with(Constraint::EndAm);
        }
    }
    let variant = variant_of(set)?;
    let formulation = formulation(p.formulation.as_ref())?;
    let cost = cost(p.cost.as_ref(), &variant.info())?;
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
    let region = region(p.region.as_ref());
    let mut settings = Settings::default();
    if let Some(n) = p.max_iterations {
        if n == 0 {
            // Zero would end every solve at once, with no verdict.
            return Err(ScenarioError::new(
                "problem.max_iterations",
                "0 allows no iteration: at least 1 (absent: 200)",
            ));
        }
        settings.max_iterations = n;
    }
    if let Some(t) = p.tolerance {
        settings.tolerance = t;
    }
    settings.warm_start = p.warm_start.unwrap_or(false);
    settings.rows_on_demand = p.rows_on_demand.unwrap_or(false);

    refuse_unused(
        "init",
        &raw.init,
        [
            Constraint::InitPos,
            Constraint::InitVel,
            Constraint::InitAcc,
            Constraint::InitJerk,
            Constraint::InitAm,
        ],
        set,
    )?;
    let (c0, start) = state_parts(&raw.init);
    let start = State {
        c: c0.ok_or_else(|| ScenarioError::new("init.c", "missing"))?,
        ..start
    };
    let goal = match kind {
        ProblemKind::Transition => goal_state(raw.goal.as_ref(), set)?,
        _ if raw.goal.is_some() => {
            return Err(ScenarioError::new(
                "goal",
                "capturability has no goal: the end point is free",
            ))
        }
        _ => State::default(),
    };
    let phases = raw
        .phases
        .iter()
        .enumerate()
        .map(|(i, ph)| phase(&format!("phase[{i}]"), ph))
        .collect::<Result<Vec<_>, _>>()?;
    let durations = match &p.durations {
        raw::Durations::List(list) => list.clone(),
        raw::Durations::Name(name) if name == "steps" => {
            if phases.len() != 3 {
                return Err(ScenarioError::new(
                    "problem.durations",
                    format!(
                        "\"steps\" is a list for three phases (a step: both feet, one, both); this scenario has {}",
                        phases.len()
                    ),
                ));
            }
            STEP_DURATIONS.iter().map(|d| d.to_vec()).collect()
        }
        raw::Durations::Name(name) => {
            return Err(ScenarioError::new(
                "problem.durations",
                format!("unknown list {name:?}: a list of combinations, or \"steps\""),
            ))
        }
    };
    if durations.is_empty() {
        return Err(ScenarioError::new(
            "problem.durations",
            "no duration combination",
        ));
    }
    let scenario = Scenario {
        problem: Problem {
            mass,
            gravity,
            kind,
            variant,
            phases: &[],
            start,
            goal,
            formulation,
            cost,
            max_velocity: p.max_velocity,
            max_acceleration: p.max_acceleration,
            max_angular_momentum: p.max_angular_momentum,
            max_angular_rate: p.max_angular_rate,
            margin,
            region,
            settings,
        },
        durations,
        search,
        phases,
    };
    kernel::check(&scenario)?;
    Ok(scenario)
}
