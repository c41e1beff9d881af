//! A walking step as a transition: double support, the left foot alone
//! while the right foot swings 0.3 m forward, double support again; the
//! CoM from rest to rest 0.15 m forward. Three phase durations are tried
//! in turn and the first feasible answer kept.
//!
//!     cargo run --release -p croc-kernel --example walking_step

mod common;

use croc_kernel::cone::{ConeCache, ConeWorkspace};
use croc_kernel::problem::{solve_first_feasible, Workspace};

fn main() -> Result<(), Box<dyn core::error::Error>> {
    let mut cones = ConeCache::<f64, 4, 512>::new();
    let mut cone_workspace = ConeWorkspace::<f64, 1024>::new();
    let phases = common::walking::phases(&mut cones, &mut cone_workspace)?;
    let problem = common::walking::problem(phases.as_slice())?;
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
        None => println!("no candidate is feasible ({})", answer.status),
    }
    Ok(())
}
