//! A walking step as a transition: double support, the left foot alone
//! while the right foot swings 0.3 m forward, double support again; the
//! CoM from rest to rest 0.15 m forward. Three phase durations are tried
//! in turn and the first feasible answer kept.
//!
//!     cargo run --release -p croc-kernel --example walking_step

use croc_kernel::cone::{ConeCache, ConeWorkspace, Contact, Orientation};
use croc_kernel::problem::{
    solve_first_feasible, Cost, Problem, ProblemKind, Stance, State, Workspace,
};
use croc_kernel::VariantId;

fn foot(x: f64, y: f64) -> Contact<'static, f64> {
    Contact::Rectangle {
        center: [x, y, 0.0],
        orientation: Orientation::Normal([0.0, 0.0, 1.0]),
        length: 0.2172,
        width: 0.138,
        mu: 0.5,
    }
}

fn main() -> Result<(), Box<dyn core::error::Error>> {
    let (both, left, ahead) = (
        [foot(0.0, 0.1), foot(0.0, -0.1)],
        [foot(0.0, 0.1)],
        [foot(0.0, 0.1), foot(0.3, -0.1)],
    );
    let stances = [&both[..], &left[..], &ahead[..]].map(|contacts| Stance {
        contacts,
        kinematics: None,
    });
    let mut cones = ConeCache::<f64, 4, 512>::new();
    let mut cone_workspace = ConeWorkspace::<f64, 1024>::new();
    let phases = cones.phases(&stances, &mut cone_workspace)?;
    let variant = VariantId::from_name("c0_dc0_ddc0_ddc1_dc1_c1").ok_or("no such variant")?;
    let problem = Problem {
        start: State {
            c: [0.0, 0.0, 0.8],
            ..State::default()
        },
        goal: State {
            c: [0.15, 0.0, 0.8],
            ..State::default()
        },
        cost: Cost::Acceleration,
        ..Problem::new(50.0, ProblemKind::Transition, variant, phases.as_slice())
    };
    let candidates: [&[f64]; 3] = [&[0.3; 3], &[0.6; 3], &[0.8; 3]];
    let mut workspace = Box::new(Workspace::<f64, 2048>::new());
    let (answer, winner) = solve_first_feasible(&problem, &candidates, &mut workspace)?;
    match winner {
        Some(i) => {
            println!("feasible with durations {:?} s", candidates[i]);
            println!("free point {:.4?}, cost {:.4?}", answer.y, answer.cost);
            for (k, piece) in answer.pieces().enumerate() {
                println!(
                    "phase {k}: {:.2} s to {:.2} s, {} control points",
                    piece.t_min,
                    piece.t_max,
                    piece.control_points().len()
                );
            }
        }
        None => println!("no candidate is feasible ({})", answer.status.name()),
    }
    Ok(())
}
