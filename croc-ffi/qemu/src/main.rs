//! The firmware-sized cases (`cases.rs`, generated from the shipped
//! scenarios) solved in f32, or in f64 with the `f64` feature. On the host
//! it prints their answers; built for `thumbv7em-none-eabihf` and run in
//! QEMU (`run.sh`: f32 on the Cortex-M4F, f64 on the Cortex-M7) it prints
//! the same answers computed on the target, with the instructions and the
//! peak stack of every call (`target.rs`).

#![cfg_attr(target_os = "none", no_std, no_main)]

mod c_abi;
mod case;
#[rustfmt::skip] // generated
mod cases;
mod run;
mod stances;
#[cfg(target_os = "none")]
mod target;

#[cfg(not(target_os = "none"))]
fn main() {
    use run::{Call, Figures, Memory, Meter, Out, Runner};

    /// The host measures nothing: its lines are the answers alone.
    struct Unmeasured;
    impl Meter for Unmeasured {
        fn measure<R>(&mut self, _: Call, f: impl FnOnce() -> R) -> (R, Option<Figures>) {
            (f(), None)
        }
    }
    struct Stdout;
    impl Out for Stdout {
        fn line(&mut self, args: core::fmt::Arguments<'_>) {
            println!("{args}");
        }
    }
    let mut memory = Box::new(Memory::new());
    let mut runner = Runner {
        memory: &mut memory,
        meter: Unmeasured,
        out: Stdout,
    };
    cases::run_all(&mut runner);
    runner.stances();
}
