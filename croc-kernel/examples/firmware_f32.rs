//! The firmware's way: single precision, one foot's closed-form cone as
//! given rows (no contact code linked), a workspace of fixed capacity whose
//! size is known at compile time, no heap. A 0-step capture: can the
//! robot, moving at `v`, stop over its foot?
//!
//!     cargo run --release -p croc-kernel --example firmware_f32

use croc_kernel::cone::{rectangle_cone, Contact, Orientation};
use croc_kernel::problem::{solve, Phase, Problem, ProblemKind, State, Workspace};
use croc_kernel::VariantId;

/// Rows the capture needs at most (its cone's 16 at each control point of
/// the wrench curve, and a margin): the capacity is the type's.
type Solver = Workspace<f32, 256>;

fn main() -> Result<(), Box<dyn core::error::Error>> {
    let foot = Contact::Rectangle {
        center: [0.0f32; 3],
        orientation: Orientation::Normal([0.0, 0.0, 1.0]),
        length: 0.2172,
        width: 0.138,
        mu: 0.5,
    };
    let rows = rectangle_cone(&foot)?.ok_or("not a lined-up rectangle")?;
    let phases = [Phase::contact(&rows, &[0.0; 16])];
    let variant = VariantId::from_name("c0_dc0_dc1_ddc1").ok_or("no such variant")?;
    println!("workspace: {} bytes, known at compile time", Solver::BYTES);
    // On the stack here; a firmware makes it a `static`.
    let mut workspace = Solver::new();
    for speed in [0.1f32, 0.3, 0.6] {
        let problem =
            Problem::new(50.0, ProblemKind::ZeroStep, variant, &phases).with_start(State {
                c: [0.0, 0.0, 0.8],
                dc: [speed, 0.0, 0.0],
                ..State::default()
            });
        let answer = solve(&problem, &[0.8], &mut workspace)?;
        println!(
            "at {speed} m/s: {} ({} rows, {} iterations)",
            answer.status, answer.rows, answer.iterations
        );
    }
    Ok(())
}
