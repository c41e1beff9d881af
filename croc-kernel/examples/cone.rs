//! A stance's contact wrench cone alone: two feet, one ahead of the other
//! (the double description: 38 rows), and what it says about two wrenches:
//! standing still over the feet (inside) and pulling the robot sideways
//! harder than friction allows (outside).
//!
//!     cargo run --release -p croc-kernel --example cone

use croc_kernel::cone::{wrench_cone, ConeWorkspace, Contact, HalfSpaces, Orientation};

const fn foot(x: f64, y: f64) -> Contact<'static, f64> {
    Contact::Rectangle {
        center: [x, y, 0.0],
        orientation: Orientation::Normal([0.0, 0.0, 1.0]),
        length: 0.2172,
        width: 0.138,
        mu: 0.5,
    }
}

/// The most a wrench violates the rows `H w <= 0` by (negative: inside).
fn violation(cone: &HalfSpaces<f64, 512>, w: [f64; 6]) -> f64 {
    cone.rows()
        .iter()
        .map(|h| h.iter().zip(&w).map(|(a, b)| a * b).sum::<f64>())
        .fold(f64::NEG_INFINITY, f64::max)
}

fn main() -> Result<(), Box<dyn core::error::Error>> {
    // Both on the heap: tens of kilobytes (a `static` in firmware).
    let mut workspace = Box::new(ConeWorkspace::<f64, 1024>::new());
    let mut cone = Box::new(HalfSpaces::<f64, 512>::new());
    wrench_cone(
        &[foot(0.3, 0.1), foot(0.0, -0.1)],
        &mut workspace,
        &mut cone,
    )?;
    println!(
        "{} rows H w <= 0 on w = [f; tau] about the origin",
        cone.rows().len()
    );
    // The weight of 50 kg carried at (0.15, 0, 0.8): f = m g up, tau = c x f.
    let (m, g, c) = (50.0, 9.81, [0.15, 0.0, 0.8]);
    let still = [0.0, 0.0, m * g, m * g * c[1], -m * g * c[0], 0.0];
    // The same with a sideways push of 0.6 m g: more than mu = 0.5 allows.
    let pushed = [
        0.0,
        0.6 * m * g,
        m * g,
        m * g * c[1] - c[2] * 0.6 * m * g,
        -m * g * c[0],
        0.0,
    ];
    for (name, w) in [("standing still", still), ("pushed sideways", pushed)] {
        let v = violation(&cone, w);
        let verdict = if v <= 1e-9 { "inside" } else { "outside" };
        println!("{name}: {verdict} (largest row value {v:.3})");
    }
    Ok(())
}
