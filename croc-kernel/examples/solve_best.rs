//! The walking step searched two ways over the same duration candidates:
//! the first feasible one (what a planner asks: is there a motion?), and
//! the one of lowest cost (which timing is smoothest?).
//!
//!     cargo run --release -p croc-kernel --example solve_best

mod common;

use croc_kernel::cone::{ConeCache, ConeWorkspace};
use croc_kernel::problem::{solve_best, solve_first_feasible, Workspace};

fn main() -> Result<(), Box<dyn core::error::Error>> {
    let mut cones = ConeCache::<f64, 4, 512>::new();
    let mut cone_workspace = ConeWorkspace::<f64, 1024>::new();
    let phases = common::walking::phases(&mut cones, &mut cone_workspace)?;
    let problem = common::walking::problem(phases.as_slice())?;
    let candidates: [&[f64]; 4] = [&[0.3; 3], &[0.6; 3], &[0.8; 3], &[1.2; 3]];
    let mut workspace = Box::new(Workspace::<f64, 2048>::new());
    let (first, winner) = solve_first_feasible(&problem, &candidates, &mut workspace)?;
    let first_cost = first.cost;
    println!(
        "first feasible: {:?}, cost {first_cost:.4?}",
        winner.map(|i| candidates[i])
    );
    // Every candidate solved; the best one solved again at the end if it
    // was not the last (the workspace holds one answer).
    let (best, winner) = solve_best(&problem, &candidates, &mut workspace)?;
    println!(
        "lowest cost:    {:?}, cost {:.4?}",
        winner.map(|i| candidates[i]),
        best.cost
    );
    Ok(())
}
