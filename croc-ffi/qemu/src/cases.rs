//! Generated from the shipped scenarios by `tests/support/on_target.rs`;
//! do not edit. Rewrite it with
//! `CROC_UPDATE_SNAPSHOTS=1 cargo test -p croc-tests --test problems -- on_target_cases`.
//! Every number is the scenario's, rounded once to f32 (the f64 image
//! reads the same literals as f64).

use croc_kernel::cone::{Contact, Orientation};
use croc_kernel::problem::{Cost, Formulation, Kinematics, ProblemKind, State};

use crate::run::{Case, CasePhase, Meter, Out, Runner};

/// `croc-cli/scenarios/walking_step.toml`.
pub static WALKING_STEP: Case = Case {
    name: "walking_step",
    mass: 50.0,
    gravity: [0.0, 0.0, -9.81],
    kind: ProblemKind::Transition,
    start: State {
        c: [0.0, 0.0, 0.8],
        dc: [0.0, 0.0, 0.0],
        ddc: [0.0, 0.0, 0.0],
        dddc: [0.0, 0.0, 0.0],
        l: [0.0, 0.0, 0.0],
    },
    goal: State {
        c: [0.15, 0.0, 0.8],
        dc: [0.0, 0.0, 0.0],
        ddc: [0.0, 0.0, 0.0],
        dddc: [0.0, 0.0, 0.0],
        l: [0.0, 0.0, 0.0],
    },
    cost: Cost::Acceleration,
    formulation: Formulation::Continuous,
    margin: 0.0,
    max_velocity: None,
    max_acceleration: None,
    phases: &[
        CasePhase {
            contacts: &[
                Contact::Rectangle {
                    center: [0.0, 0.1, 0.0],
                    orientation: Orientation::Normal([0.0, 0.0, 1.0]),
                    length: 0.2172,
                    width: 0.138,
                    mu: 0.5,
                },
                Contact::Rectangle {
                    center: [0.0, -0.1, 0.0],
                    orientation: Orientation::Normal([0.0, 0.0, 1.0]),
                    length: 0.2172,
                    width: 0.138,
                    mu: 0.5,
                },
            ],
            kinematics: Some(Kinematics {
                rows: &[[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]],
                rhs: &[0.9, -0.6],
            }),
        },
        CasePhase {
            contacts: &[Contact::Rectangle {
                center: [0.0, 0.1, 0.0],
                orientation: Orientation::Normal([0.0, 0.0, 1.0]),
                length: 0.2172,
                width: 0.138,
                mu: 0.5,
            }],
            kinematics: Some(Kinematics {
                rows: &[[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]],
                rhs: &[0.9, -0.6],
            }),
        },
        CasePhase {
            contacts: &[
                Contact::Rectangle {
                    center: [0.0, 0.1, 0.0],
                    orientation: Orientation::Normal([0.0, 0.0, 1.0]),
                    length: 0.2172,
                    width: 0.138,
                    mu: 0.5,
                },
                Contact::Rectangle {
                    center: [0.3, -0.1, 0.0],
                    orientation: Orientation::Normal([0.0, 0.0, 1.0]),
                    length: 0.2172,
                    width: 0.138,
                    mu: 0.5,
                },
            ],
            kinematics: Some(Kinematics {
                rows: &[[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]],
                rhs: &[0.9, -0.6],
            }),
        },
    ],
    durations: &[&[0.3, 0.3, 0.3], &[0.6, 0.6, 0.6], &[0.8, 0.8, 0.8]],
};

/// `croc-cli/scenarios/zero_step_capturable.toml`.
pub static ZERO_STEP_CAPTURABLE: Case = Case {
    name: "zero_step_capturable",
    mass: 50.0,
    gravity: [0.0, 0.0, -9.81],
    kind: ProblemKind::ZeroStep,
    start: State {
        c: [0.0, 0.0, 0.8],
        dc: [0.1, 0.0, 0.0],
        ddc: [0.0, 0.0, 0.0],
        dddc: [0.0, 0.0, 0.0],
        l: [0.0, 0.0, 0.0],
    },
    goal: State {
        c: [0.0, 0.0, 0.0],
        dc: [0.0, 0.0, 0.0],
        ddc: [0.0, 0.0, 0.0],
        dddc: [0.0, 0.0, 0.0],
        l: [0.0, 0.0, 0.0],
    },
    cost: Cost::Acceleration,
    formulation: Formulation::Continuous,
    margin: 0.0,
    max_velocity: None,
    max_acceleration: None,
    phases: &[CasePhase {
        contacts: &[Contact::Rectangle {
            center: [0.0, 0.0, 0.0],
            orientation: Orientation::Normal([0.0, 0.0, 1.0]),
            length: 0.2172,
            width: 0.138,
            mu: 0.5,
        }],
        kinematics: None,
    }],
    durations: &[&[0.5], &[1.0], &[1.5]],
};

/// `croc-cli/scenarios/zero_step_too_fast.toml`.
pub static ZERO_STEP_TOO_FAST: Case = Case {
    name: "zero_step_too_fast",
    mass: 50.0,
    gravity: [0.0, 0.0, -9.81],
    kind: ProblemKind::ZeroStep,
    start: State {
        c: [0.0, 0.0, 0.8],
        dc: [1.5, 0.0, 0.0],
        ddc: [0.0, 0.0, 0.0],
        dddc: [0.0, 0.0, 0.0],
        l: [0.0, 0.0, 0.0],
    },
    goal: State {
        c: [0.0, 0.0, 0.0],
        dc: [0.0, 0.0, 0.0],
        ddc: [0.0, 0.0, 0.0],
        dddc: [0.0, 0.0, 0.0],
        l: [0.0, 0.0, 0.0],
    },
    cost: Cost::Acceleration,
    formulation: Formulation::Continuous,
    margin: 0.0,
    max_velocity: None,
    max_acceleration: None,
    phases: &[CasePhase {
        contacts: &[Contact::Rectangle {
            center: [0.0, 0.0, 0.0],
            orientation: Orientation::Normal([0.0, 0.0, 1.0]),
            length: 0.2172,
            width: 0.138,
            mu: 0.5,
        }],
        kinematics: None,
    }],
    durations: &[&[0.5], &[1.0], &[1.5], &[2.0]],
};

/// `croc-cli/scenarios/standing_on_a_point.toml`.
pub static STANDING_ON_A_POINT: Case = Case {
    name: "standing_on_a_point",
    mass: 50.0,
    gravity: [0.0, 0.0, -9.81],
    kind: ProblemKind::ZeroStep,
    start: State {
        c: [0.1, 0.1, 0.8],
        dc: [0.0, 0.0, 0.0],
        ddc: [0.0, 0.0, 0.0],
        dddc: [0.0, 0.0, 0.0],
        l: [0.0, 0.0, 0.0],
    },
    goal: State {
        c: [0.0, 0.0, 0.0],
        dc: [0.0, 0.0, 0.0],
        ddc: [0.0, 0.0, 0.0],
        dddc: [0.0, 0.0, 0.0],
        l: [0.0, 0.0, 0.0],
    },
    cost: Cost::Acceleration,
    formulation: Formulation::Continuous,
    margin: 0.0,
    max_velocity: None,
    max_acceleration: None,
    phases: &[CasePhase {
        contacts: &[Contact::Points {
            points: &[[0.1, 0.1, 0.0]],
            normal: [0.0, 0.0, 1.0],
            mu: 0.5,
        }],
        kinematics: None,
    }],
    durations: &[&[0.5], &[1.0]],
};

/// `croc-cli/scenarios/flight_arc.toml`.
pub static FLIGHT_ARC: Case = Case {
    name: "flight_arc",
    mass: 50.0,
    gravity: [0.0, 0.0, -9.81],
    kind: ProblemKind::Transition,
    start: State {
        c: [0.0, 0.0, 1.0],
        dc: [1.2, 0.0, 2.0],
        ddc: [0.0, 0.0, 0.0],
        dddc: [0.0, 0.0, 0.0],
        l: [0.0, 0.0, 0.0],
    },
    goal: State {
        c: [0.0, 0.0, 0.0],
        dc: [0.0, 0.0, 0.0],
        ddc: [0.0, 0.0, 0.0],
        dddc: [0.0, 0.0, 0.0],
        l: [0.0, 0.0, 0.0],
    },
    cost: Cost::None,
    formulation: Formulation::Continuous,
    margin: 0.0,
    max_velocity: None,
    max_acceleration: None,
    phases: &[CasePhase {
        contacts: &[],
        kinematics: None,
    }],
    durations: &[&[0.4]],
};

/// Every case, each on its scenario's variant (fixed at compile time).
pub fn run_all<M: Meter, O: Out>(runner: &mut Runner<'_, M, O>) {
    runner.run(&WALKING_STEP, croc_kernel::variants::C0Dc0Ddc0Ddc1Dc1C1);
    runner.run(&ZERO_STEP_CAPTURABLE, croc_kernel::variants::C0Dc0Dc1Ddc1);
    runner.run(&ZERO_STEP_TOO_FAST, croc_kernel::variants::C0Dc0Dc1Ddc1);
    runner.run(&STANDING_ON_A_POINT, croc_kernel::variants::C0Dc0Dc1Ddc1);
    runner.run(&FLIGHT_ARC, croc_kernel::variants::C0Dc0);
}
