//! 0-step capturability on one flat foot: can the robot, moving at `v`,
//! come to rest over its foot within one second? The cone is computed from
//! the contact; the answer is a curve or a certificate.
//!
//!     cargo run --release -p croc-kernel --example zero_step

use croc_kernel::cone::{ConeCache, ConeWorkspace, Contact, Orientation};
use croc_kernel::problem::{solve, Problem, ProblemKind, Stance, State, Status, Workspace};
use croc_kernel::VariantId;

fn main() -> Result<(), Box<dyn core::error::Error>> {
    let foot = [Contact::Rectangle {
        center: [0.0; 3],
        orientation: Orientation::Normal([0.0, 0.0, 1.0]),
        length: 0.2172,
        width: 0.138,
        mu: 0.5,
    }];
    let mut cones = ConeCache::<f64, 4, 512>::new();
    let mut cone_workspace = ConeWorkspace::<f64, 1024>::new();
    let phases = cones.phases(
        &[Stance {
            contacts: &foot,
            kinematics: None,
        }],
        &mut cone_workspace,
    )?;
    let variant = VariantId::from_name("c0_dc0_dc1_ddc1").ok_or("no such variant")?;
    // The workspace is a few tens of kilobytes: on the heap here, a
    // `static` in firmware.
    let mut workspace = Box::new(Workspace::<f64, 1024>::new());
    for speed in [0.1, 0.5, 1.0, 3.0] {
        let problem = Problem {
            start: State {
                c: [0.0, 0.0, 0.8],
                dc: [speed, 0.0, 0.0],
                ..State::default()
            },
            ..Problem::new(50.0, ProblemKind::ZeroStep, variant, phases.as_slice())
        };
        let answer = solve(&problem, &[1.0], &mut workspace)?;
        match answer.status {
            Status::Feasible => println!(
                "{speed} m/s: captured, free point {:.3?}, at rest over {:.3?}",
                answer.y,
                answer.curve.position(1.0)
            ),
            Status::Infeasible => {
                let rows = answer.certificate.map_or(0, |c| c.len);
                println!("{speed} m/s: not capturable in 1 s (a certificate of {rows} rows)");
            }
            other => println!("{speed} m/s: no verdict ({})", other.name()),
        }
    }
    Ok(())
}
