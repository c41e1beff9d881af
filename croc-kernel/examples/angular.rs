//! Angular momentum (docs/MATH.md section 9): pushed forward at 0.35 m/s
//! on one foot, the robot cannot stop over it by moving its CoM alone, but
//! it can by also swinging its upper body. The curve then has six
//! unknowns (the free CoM point and the free angular-momentum point), so
//! the workspace is an `AngularWorkspace`; a bound on the angular momentum
//! shows what that swing needs.
//!
//!     cargo run --release -p croc-kernel --example angular

use croc_kernel::cone::{rectangle_cone, Contact, Orientation};
use croc_kernel::problem::{solve, AngularWorkspace, Phase, Problem, ProblemKind, State};
use croc_kernel::VariantId;

fn main() -> Result<(), Box<dyn core::error::Error>> {
    let foot = Contact::Rectangle {
        center: [0.0; 3],
        orientation: Orientation::Normal([0.0, 0.0, 1.0]),
        length: 0.2172,
        width: 0.138,
        mu: 0.5,
    };
    let rows = rectangle_cone(&foot)?.ok_or("not a lined-up rectangle")?;
    let phases = [Phase::contact(&rows, &[0.0; 16])];
    let start = State {
        c: [0.0, 0.0, 0.8],
        dc: [0.35, 0.0, 0.0],
        ..State::default()
    };
    let mut workspace = Box::new(AngularWorkspace::<f64, 2048>::new());
    let com_only = VariantId::from_name("c0_dc0_dc1_ddc1").ok_or("no such variant")?;
    let problem = Problem::new(50.0, ProblemKind::ZeroStep, com_only, &phases).with_start(start);
    // The CoM alone: three unknowns, a workspace of three columns.
    let mut three = Box::new(croc_kernel::problem::Workspace::<f64, 2048>::new());
    println!("CoM alone: {}", solve(&problem, &[0.5], &mut three)?.status);
    let swinging = VariantId::from_name("c0_dc0_dc1_ddc1_l0_l1").ok_or("no such variant")?;
    for bound in [None, Some(2.0), Some(0.5)] {
        let problem = Problem {
            max_angular_momentum: bound,
            ..Problem::new(50.0, ProblemKind::ZeroStep, swinging, &phases).with_start(start)
        };
        let answer = solve(&problem, &[0.5], &mut workspace)?;
        println!(
            "with the upper body, |L| <= {bound:?} kg m^2/s: {}",
            answer.status
        );
    }
    Ok(())
}
