//! A scenario in the kernel's terms, and the kernel's errors in the
//! scenario's. The kernel owns the rules for numbers (ranges, signs, which
//! constraint a cost or bound needs, what a contact may be); reading a
//! scenario asks it through [`check`], and a [`ProblemError`] or
//! [`ConeError`] comes back under the scenario's own name for the field
//! ([`scenario_field`]).

use croc_kernel::cone::{ConeError, Contact, Orientation};
use croc_kernel::problem::{
    Field, Kinematics, Phase, Problem, ProblemError, StatePart, Support, WrenchCone,
};

use super::{ContactSpec, Scenario, ScenarioError, SupportSpec};

/// A phase's cone as rows `H` and right-hand sides `h`.
pub type ConeRows = (Vec<[f64; 6]>, Vec<f64>);

/// The kernel's view of a validated contact (points borrowed).
pub fn kernel_contact(c: &ContactSpec) -> Contact<'_, f64> {
    match c {
        ContactSpec::Rectangle {
            center,
            orientation,
            length,
            width,
            mu,
        } => Contact::Rectangle {
            center: *center,
            orientation: *orientation,
            length: *length,
            width: *width,
            mu: *mu,
        },
        ContactSpec::Points { points, normal, mu } => Contact::Points {
            points,
            normal: *normal,
            mu: *mu,
        },
    }
}

/// The kernel's contacts for a phase's contact specs.
pub fn kernel_contacts(contacts: &[ContactSpec]) -> Vec<Contact<'_, f64>> {
    contacts.iter().map(kernel_contact).collect()
}

/// The kernel's phases of a scenario, over its cones' rows
/// ([`crate::run::Runner::cones`]).
pub fn kernel_phases<'a>(s: &'a Scenario, cones: &'a [Option<ConeRows>]) -> Vec<Phase<'a, f64>> {
    cones
        .iter()
        .zip(&s.phases)
        .map(|(cone, spec)| Phase {
            support: match cone {
                Some((h, rhs)) => Support::Contact(WrenchCone {
                    h_rows: h,
                    h_rhs: rhs,
                }),
                None => Support::Flight,
            },
            kinematics: spec
                .kinematics
                .as_ref()
                .map(|(a, b)| Kinematics { rows: a, rhs: b }),
        })
        .collect()
}

/// The kernel's problem of a scenario, over its phases ([`kernel_phases`]).
pub fn kernel_problem<'a>(s: &Scenario, phases: &'a [Phase<'a, f64>]) -> Problem<'a, f64> {
    Problem {
        phases,
        ..s.problem
    }
}

/// Asks the kernel about every number of a scenario before any work: each
/// phase's contacts as its cone would read them, then the problem for each
/// duration combination. A contact phase's rows come from its cone, which
/// is computed when the scenario runs: one row `0 <= 1`, which every
/// wrench meets, stands in for them here.
pub(super) fn check(s: &Scenario) -> Result<(), ScenarioError> {
    for (i, phase) in s.phases.iter().enumerate() {
        if let SupportSpec::Contacts(contacts) = &phase.support {
            croc_kernel::cone::contact_points(&kernel_contacts(contacts))
                .map_err(|e| cone_error(i, contacts, e))?;
        }
    }
    let cones: Vec<Option<ConeRows>> = s
        .phases
        .iter()
        .map(|phase| match &phase.support {
            SupportSpec::Rows { h, rhs } => Some((h.clone(), rhs.clone())),
            SupportSpec::Contacts(_) => Some((vec![[0.0; 6]], vec![1.0])),
            SupportSpec::Flight => None,
        })
        .collect();
    let phases = kernel_phases(s, &cones);
    let problem = kernel_problem(s, &phases);
    for (candidate, durations) in s.durations.iter().enumerate() {
        problem
            .validate(durations)
            .map_err(|e| problem_error(&e, Some(candidate)))?;
    }
    Ok(())
}

/// The kernel's error under the scenario's name for its field;
/// `candidate` is the duration combination it was checked with, if known.
pub fn problem_error(e: &ProblemError, candidate: Option<usize>) -> ScenarioError {
    ScenarioError::new(scenario_field(e.field(), candidate), e.reason().to_string())
}

/// The scenario's name for a kernel [`Field`] (`Field::Start(Velocity)` is
/// `init.dc`); `candidate` is the index of the duration combination.
pub fn scenario_field(field: Field, candidate: Option<usize>) -> String {
    let durations = match candidate {
        Some(c) => format!("problem.durations[{c}]"),
        None => "problem.durations".to_string(),
    };
    let name = match field {
        Field::Start(part) => return format!("init.{}", state_part(part)),
        Field::Goal(part) => return format!("goal.{}", state_part(part)),
        Field::Durations => return durations,
        Field::Duration(k) => return format!("{durations}[{k}]"),
        Field::ConeRows { phase, row } => return format!("phase[{phase}].cone.H[{row}]"),
        Field::ConeRhs(phase) => return format!("phase[{phase}].cone.h"),
        Field::KinematicRows { phase, row } => {
            return format!("phase[{phase}].kinematics.A[{row}]")
        }
        Field::KinematicRhs(phase) => return format!("phase[{phase}].kinematics.b"),
        Field::Mass => "robot.mass",
        Field::Gravity => "robot.gravity",
        Field::Margin => "problem.margin",
        Field::Tolerance => "problem.tolerance",
        Field::Phases => "phase",
        Field::Variant => "problem.constraints",
        Field::MaxVelocity => "problem.max_velocity",
        Field::MaxAcceleration => "problem.max_acceleration",
        Field::MaxAngularMomentum => "problem.max_angular_momentum",
        Field::MaxAngularRate => "problem.max_angular_rate",
        Field::Cost => "problem.cost",
        Field::EndTarget => "problem.cost.end_target",
        Field::EndVelocity => "problem.cost.end_velocity",
        Field::FreePoint => "problem.cost.free_point",
        Field::AngularWeight => "problem.cost.acceleration.angular_weight",
        Field::Region => "problem.region",
        Field::RegionMin => "problem.region.min",
        Field::RegionMax => "problem.region.max",
        Field::Formulation => "problem.formulation",
        Field::TimeStep => "problem.formulation.discretized.time_step",
        Field::MaxRows => "problem.formulation.continuous.max_rows",
        Field::Workspace => "problem",
    };
    name.to_string()
}

/// A state part as scenario files spell it (`L` for the angular momentum).
fn state_part(part: StatePart) -> &'static str {
    match part {
        StatePart::AngularMomentum => "L",
        other => other.name(),
    }
}

/// The first field of `c` that is not a finite number, as [`cone_error`]'s
/// `part` names fields (the kernel's error names only the contact).
fn non_finite_part(c: &ContactSpec) -> Option<&'static str> {
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    match c {
        ContactSpec::Rectangle {
            center,
            orientation,
            length,
            width,
            mu,
        } => {
            let orientation = match orientation {
                Orientation::Normal(n) => (finite(n), "normal"),
                Orientation::Rotation(r) => (r.iter().all(|row| finite(row)), "rotation"),
            };
            [
                (mu.is_finite(), "mu"),
                (
                    finite(&[*length, *width]),
                    if length.is_finite() {
                        "width"
                    } else {
                        "length"
                    },
                ),
                (finite(center), "center"),
                orientation,
            ]
            .into_iter()
            .find(|(ok, _)| !ok)
            .map(|(_, what)| what)
        }
        ContactSpec::Points { points, normal, mu } => [
            (finite(normal), "normal"),
            (points.iter().all(|p| finite(p)), "position"),
            (mu.is_finite(), "mu"),
        ]
        .into_iter()
        .find(|(ok, _)| !ok)
        .map(|(_, what)| what),
    }
}

/// The cone's error about phase `phase`'s `contacts`, under the scenario's
/// name for the contact's field at fault.
pub fn cone_error(phase: usize, contacts: &[ContactSpec], e: ConeError) -> ScenarioError {
    let at = |contact: usize| format!("phase[{phase}].contacts[{contact}]");
    let part = |contact: usize, part: &str| {
        let rectangle = matches!(contacts.get(contact), Some(ContactSpec::Rectangle { .. }));
        match (part, rectangle) {
            ("mu", _) => format!("{}.mu", at(contact)),
            ("position", false) => match contacts.get(contact) {
                Some(ContactSpec::Points { points, .. }) if points.len() == 1 => {
                    format!("{}.point", at(contact))
                }
                _ => format!("{}.points", at(contact)),
            },
            ("normal", false) => format!("{}.normal", at(contact)),
            (part, true) => format!("{}.rectangle.{part}", at(contact)),
            (part, false) => format!("{}.{part}", at(contact)),
        }
    };
    // The number as written, where the field is one number (the kernel's
    // error names the field, not its value).
    let written = |contact: usize, what: &str| match (contacts.get(contact), what) {
        (Some(ContactSpec::Rectangle { length, .. }), "length") => Some(*length),
        (Some(ContactSpec::Rectangle { width, .. }), "width") => Some(*width),
        (Some(ContactSpec::Rectangle { mu, .. } | ContactSpec::Points { mu, .. }), "mu") => {
            Some(*mu)
        }
        _ => None,
    };
    let positive = |contact: usize, what: &str| match written(contact, what) {
        Some(v) => format!("must be positive, found {v}"),
        None => "must be positive".to_string(),
    };
    let (field, message) = match e {
        ConeError::NonFinite { contact } => {
            let field = contacts
                .get(contact)
                .and_then(non_finite_part)
                .map_or_else(|| at(contact), |what| part(contact, what));
            (field, "not a finite number".to_string())
        }
        ConeError::ZeroNormal { contact } => (part(contact, "normal"), "zero vector".to_string()),
        ConeError::NonPositiveFriction { contact } => {
            (part(contact, "mu"), positive(contact, "mu"))
        }
        ConeError::NonPositiveSize { contact, what } => {
            (part(contact, what), positive(contact, what))
        }
        ConeError::NotARotation { contact } => {
            (part(contact, "rotation"), "not a rotation".to_string())
        }
        ConeError::DuplicatePoint { contact } => (
            at(contact),
            "two contact points at the same place".to_string(),
        ),
        ConeError::OutOfRange { contact, what } => {
            let max = ConeError::accepted_magnitude(what);
            let accepted = match what {
                "length" | "width" => format!("above 0, at most {max:e} m"),
                "mu" => format!("above 0, at most {max:e}"),
                "normal" => format!("magnitude at most {max:e}"),
                _ => format!("magnitude at most {max:e} m"),
            };
            let message = match written(contact, what) {
                Some(v) => format!("{v:e} is out of range (accepted: {accepted})"),
                None => format!("out of range (accepted: {accepted})"),
            };
            (part(contact, what), message)
        }
        other => (format!("phase[{phase}].contacts"), other.to_string()),
    };
    ScenarioError::new(field, message)
}
