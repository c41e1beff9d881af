//! Test phases built the way a user builds them: from contacts, whose cone
//! the kernel computes (checked against an independent computation in
//! `cones/rows.rs` and `cones/cdd.rs`), and every answer checked by the
//! independent verifier of `croc_cli::verify` against the contacts' own
//! friction-pyramid generators, never against the kernel's rows.

use croc_cli::scenario::ContactSpec;
use croc_cli::verify::{self, PhaseCheck, Report, Requirements, Support, Tolerances};
use croc_kernel::cone::{wrench_cone, ConeWorkspace, Contact, HalfSpaces, Orientation};
use croc_kernel::problem::{Formulation, Phase, Problem, ProblemKind, Solution, State};

/// The reference implementation's foot: 0.2172 x 0.138 m.
pub const FOOT: (f64, f64) = (0.2172, 0.138);

/// A flat rectangular foot (normal +z, length along x), mu = 0.5.
pub fn foot(center: [f64; 3]) -> ContactSpec {
    ContactSpec::Rectangle {
        center,
        orientation: Orientation::Normal([0.0, 0.0, 1.0]),
        length: FOOT.0,
        width: FOOT.1,
        mu: 0.5,
    }
}

/// One point contact.
pub fn point(position: [f64; 3], normal: [f64; 3], mu: f64) -> ContactSpec {
    let n = (normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]).sqrt();
    ContactSpec::Points {
        points: vec![position],
        normal: normal.map(|v| v / n),
        mu,
    }
}

/// What holds the robot up in a test phase.
#[derive(Debug, Clone)]
pub enum TestSupport {
    /// Contacts and the kernel's cone of them.
    Contacts {
        /// The contacts.
        contacts: Vec<ContactSpec>,
        /// The kernel's rows `H w_full <= 0`.
        rows: Vec<[f64; 6]>,
        /// Zeros, one per row.
        zeros: Vec<f64>,
    },
    /// Rows given directly.
    Rows {
        /// `H`.
        h: Vec<[f64; 6]>,
        /// `h`.
        rhs: Vec<f64>,
    },
    /// No contact.
    Flight,
}

/// A phase owned by a test.
#[derive(Debug, Clone)]
pub struct TestPhase {
    /// Its support.
    pub support: TestSupport,
    /// `K c <= k`.
    pub kinematics: Option<(Vec<[f64; 3]>, Vec<f64>)>,
}

/// The kernel's cone rows of `contacts`.
pub fn kernel_cone(contacts: &[ContactSpec]) -> Vec<[f64; 6]> {
    let kernel: Vec<_> = contacts.iter().map(croc_cli::run::kernel_contact).collect();
    let mut ws: Box<ConeWorkspace<f64, 4096>> = Box::default();
    let mut out: Box<HalfSpaces<f64, 1024>> = Box::default();
    wrench_cone(&kernel, &mut ws, &mut out).expect("a valid stance");
    out.rows().to_vec()
}

impl TestPhase {
    /// In contact through `contacts`.
    pub fn contacts(contacts: Vec<ContactSpec>) -> TestPhase {
        let rows = kernel_cone(&contacts);
        let zeros = vec![0.0; rows.len()];
        TestPhase {
            support: TestSupport::Contacts {
                contacts,
                rows,
                zeros,
            },
            kinematics: None,
        }
    }

    /// A cone given as rows.
    pub fn rows(h: Vec<[f64; 6]>, rhs: Vec<f64>) -> TestPhase {
        TestPhase {
            support: TestSupport::Rows { h, rhs },
            kinematics: None,
        }
    }

    /// No contact.
    pub fn flight() -> TestPhase {
        TestPhase {
            support: TestSupport::Flight,
            kinematics: None,
        }
    }

    /// The same phase with the CoM kept in the box `lo <= c <= hi`.
    pub fn with_box(mut self, lo: [f64; 3], hi: [f64; 3]) -> TestPhase {
        self.kinematics = Some(crate::box_rows(lo, hi));
        self
    }

    /// The kernel's view.
    pub fn phase(&self) -> Phase<'_, f64> {
        let mut phase = match &self.support {
            TestSupport::Contacts { rows, zeros, .. } => Phase::contact(rows, zeros),
            TestSupport::Rows { h, rhs } => Phase::contact(h, rhs),
            TestSupport::Flight => Phase::flight(),
        };
        if let Some((a, b)) = &self.kinematics {
            phase = phase.with_kinematics(a, b);
        }
        phase
    }

    /// The verifier's view (contacts as their own generators).
    pub fn check(&self, duration: f64) -> PhaseCheck {
        PhaseCheck {
            support: match &self.support {
                TestSupport::Contacts { contacts, .. } => verify::generators(contacts),
                TestSupport::Rows { h, rhs } => Support::Rows {
                    h: h.clone(),
                    rhs: rhs.clone(),
                },
                TestSupport::Flight => Support::Flight,
            },
            kinematics: self.kinematics.clone(),
            duration,
        }
    }
}

/// The kernel phases of a list of test phases.
pub fn kernel_phases(phases: &[TestPhase]) -> Vec<Phase<'_, f64>> {
    phases.iter().map(TestPhase::phase).collect()
}

/// What the verifier checks for `p` with `durations`.
pub fn requirements(p: &Problem<'_, f64>, phases: &[TestPhase], durations: &[f64]) -> Requirements {
    Requirements {
        mass: p.mass,
        gravity: p.gravity,
        phases: phases
            .iter()
            .zip(durations)
            .map(|(ph, d)| ph.check(*d))
            .collect(),
        constraints: p.variant.info().constraints,
        start: p.start,
        goal: if p.kind == ProblemKind::Transition {
            p.goal
        } else {
            State::default()
        },
        max_velocity: p.max_velocity,
        max_acceleration: p.max_acceleration,
        max_angular_momentum: p.max_angular_momentum,
        max_angular_rate: p.max_angular_rate,
        region: p.region,
    }
}

/// Checks a feasible answer with the independent verifier: at `samples`
/// times per phase for the continuous formulation (which promises every
/// time), at the formulation's samples otherwise. The report, or why the
/// answer fails.
pub fn verify_answer(
    p: &Problem<'_, f64>,
    phases: &[TestPhase],
    durations: &[f64],
    s: &Solution<f64>,
    samples: usize,
) -> Result<Report, String> {
    let req = requirements(p, phases, durations);
    let angular = s.angular.map(Vec::from).unwrap_or_default();
    let motion = verify::Motion {
        com: s.curve.control_points(),
        angular: &angular,
    };
    let report = match p.formulation {
        Formulation::Continuous
        | Formulation::Subdivided(_)
        | Formulation::Elevated(_)
        | Formulation::Adaptive { .. } => verify::check(&req, motion, samples),
        f => {
            let times = move |_: usize, d: f64| verify::formulation_times(f, d).unwrap_or_default();
            verify::check_at(&req, motion, &times, 0)
        }
    };
    if report.passes(&Tolerances::default()) {
        Ok(report)
    } else {
        Err(format!(
            "the verifier rejects the answer ({:?}):\n{report}",
            p.formulation
        ))
    }
}

/// `contact` slid by `along`'s part in its own plane (its part along the
/// contact's normal removed): a foot, or a hand on its wall, moved over
/// the surface it stands on.
pub fn slid(contact: &ContactSpec, along: [f64; 3]) -> ContactSpec {
    let in_plane = |n: &[f64; 3]| -> [f64; 3] {
        let (dn, nn) = (dot3(&along, n), dot3(n, n));
        std::array::from_fn(|k| along[k] - dn / nn * n[k])
    };
    let shift = |p: &mut [f64; 3], d: [f64; 3]| (0..3).for_each(|k| p[k] += d[k]);
    let mut c = contact.clone();
    match &mut c {
        ContactSpec::Rectangle {
            center,
            orientation,
            ..
        } => {
            let n = match orientation {
                Orientation::Normal(n) => *n,
                // Its columns: the length and width axes, the normal.
                Orientation::Rotation(r) => [r[0][2], r[1][2], r[2][2]],
            };
            shift(center, in_plane(&n));
        }
        ContactSpec::Points { points, normal, .. } => {
            let d = in_plane(normal);
            points.iter_mut().for_each(|p| shift(p, d));
        }
    }
    c
}

fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// [`verify_answer`], panicking when the answer fails.
pub fn assert_verified(
    p: &Problem<'_, f64>,
    phases: &[TestPhase],
    durations: &[f64],
    s: &Solution<f64>,
    samples: usize,
) -> Report {
    verify_answer(p, phases, durations, s, samples).unwrap_or_else(|e| panic!("{e}"))
}

/// A point or rectangle contact with each number converted by `to` (to
/// f32 and back, for the cones' cross-checks in both floats). A
/// `Contact::Points` borrows its positions and has no owner to convert
/// into: the tests' stances have none.
pub fn converted<F: Copy, G>(
    c: &Contact<'_, F>,
    to: impl Fn(F) -> G + Copy,
) -> Contact<'static, G> {
    let v = |a: [F; 3]| a.map(to);
    match *c {
        Contact::Rectangle {
            center,
            orientation,
            length,
            width,
            mu,
        } => Contact::Rectangle {
            center: v(center),
            orientation: match orientation {
                Orientation::Normal(n) => Orientation::Normal(v(n)),
                Orientation::Rotation(r) => Orientation::Rotation(r.map(v)),
            },
            length: to(length),
            width: to(width),
            mu: to(mu),
        },
        Contact::Point {
            position,
            normal,
            mu,
        } => Contact::Point {
            position: v(position),
            normal: v(normal),
            mu: to(mu),
        },
        Contact::Points { .. } => unreachable!("the tests' stances have no `Contact::Points`"),
    }
}
