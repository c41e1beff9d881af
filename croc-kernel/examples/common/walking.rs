//! The walking step both examples solve: double support, the left foot
//! alone while the right foot swings 0.3 m forward, double support again;
//! the CoM from rest to rest 0.15 m forward, the acceleration cost.

use croc_kernel::cone::{ConeCache, ConeError, ConeWorkspace, Contact, Orientation};
use croc_kernel::problem::{CachedPhases, Cost, Phase, Problem, ProblemKind, Stance, State};
use croc_kernel::VariantId;

const fn foot(x: f64, y: f64) -> Contact<'static, f64> {
    Contact::Rectangle {
        center: [x, y, 0.0],
        orientation: Orientation::Normal([0.0, 0.0, 1.0]),
        length: 0.2172,
        width: 0.138,
        mu: 0.5,
    }
}

/// Both feet, the left foot, both feet with the right one ahead.
static BOTH: [Contact<'static, f64>; 2] = [foot(0.0, 0.1), foot(0.0, -0.1)];
static LEFT: [Contact<'static, f64>; 1] = [foot(0.0, 0.1)];
static AHEAD: [Contact<'static, f64>; 2] = [foot(0.0, 0.1), foot(0.3, -0.1)];

/// The three stances' phases, their cones computed into `cones`.
pub fn phases<'c>(
    cones: &'c mut ConeCache<f64, 4, 512>,
    workspace: &mut ConeWorkspace<f64, 1024>,
) -> Result<CachedPhases<'c, f64>, ConeError> {
    let stances = [&BOTH[..], &LEFT[..], &AHEAD[..]].map(|contacts| Stance {
        contacts,
        kinematics: None,
    });
    cones.phases(&stances, workspace)
}

/// The transition over `phases` (the stances' cones).
pub fn problem<'a>(phases: &'a [Phase<'a, f64>]) -> Result<Problem<'a, f64>, &'static str> {
    let variant = VariantId::from_name("c0_dc0_ddc0_ddc1_dc1_c1").ok_or("no such variant")?;
    Ok(Problem {
        start: State {
            c: [0.0, 0.0, 0.8],
            ..State::default()
        },
        goal: State {
            c: [0.15, 0.0, 0.8],
            ..State::default()
        },
        cost: Cost::Acceleration,
        ..Problem::new(50.0, ProblemKind::Transition, variant, phases)
    })
}
