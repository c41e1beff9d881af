//! The target side: start-up (cortex-m-rt), semihosting output, and the
//! two ways of measuring a call on QEMU's Cortex-M4F.
//!
//! - **Instructions.** QEMU runs with `-icount shift=0`: every instruction
//!   advances the virtual clock by 1 ns, and SysTick, on the 25 MHz
//!   processor clock, counts down once per 40 instructions. A call's count
//!   is the SysTick ticks it took times the instructions per tick, which
//!   [`calibrate`] measures on a loop of known length; the result is
//!   repeatable under any load of the host.
//! - **Stack.** The free stack below the caller is painted before the
//!   call; the deepest word no longer holding the paint is the peak.
//! - **Profile** (feature `profile`): SysTick interrupts every
//!   [`SAMPLE_TICKS`] ticks and records the interrupted program counter;
//!   `run.sh` maps the counts to functions.

use core::ptr::{addr_of_mut, read_volatile, write_volatile};

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};

use crate::run::{Call, Figures, Memory, Meter, Out, Runner};

const SYST_CSR: *mut u32 = 0xE000_E010 as *mut u32;
const SYST_RVR: *mut u32 = 0xE000_E014 as *mut u32;
const SYST_CVR: *mut u32 = 0xE000_E018 as *mut u32;
/// CSR bits: counter on, processor clock; interrupt; wrapped since read.
const ENABLE_PROCESSOR_CLOCK: u32 = 0b101;
#[cfg(feature = "profile")]
const TICKINT: u32 = 0b010;
const COUNTFLAG: u32 = 1 << 16;
const RELOAD_MAX: u32 = 0x00FF_FFFF;

/// Bytes of stack painted below the caller of a measured call.
const STACK_WINDOW: usize = 64 * 1024;
const PAINT: u32 = 0xC5AC_C5AC;

/// Everything the cases run in, in `.bss` (or `.data`, if not zero).
static mut MEMORY: Memory = Memory::new();

#[cfg(not(feature = "profile"))]
struct Semihosting;
#[cfg(not(feature = "profile"))]
impl Out for Semihosting {
    fn line(&mut self, args: core::fmt::Arguments<'_>) {
        hprintln!("{}", args);
    }
}

/// The SysTick count now (it counts down).
fn now() -> u32 {
    // SAFETY: SysTick's registers exist on every Cortex-M.
    unsafe { read_volatile(SYST_CVR) }
}

/// Restarts the count at its top, the wrap flag cleared.
fn restart() {
    // SAFETY: as in `now`; writing CVR clears it and the flag.
    unsafe {
        write_volatile(SYST_CVR, 0);
        let _ = read_volatile(SYST_CSR);
    }
}

fn wrapped() -> bool {
    // SAFETY: as in `now`.
    unsafe { read_volatile(SYST_CSR) & COUNTFLAG != 0 }
}

/// Ticks `f` took (`None` past the 24-bit counter).
#[inline(never)]
fn ticks<R>(f: impl FnOnce() -> R) -> (R, Option<u32>) {
    restart();
    // The first tick after the restart reloads the counter.
    while now() == 0 {}
    let start = now();
    let r = core::hint::black_box(f());
    let end = now();
    let t = (!wrapped()).then(|| start.wrapping_sub(end) & RELOAD_MAX);
    (r, t)
}

/// Counts instructions and stack.
struct Counted {
    /// Instructions per SysTick tick ([`calibrate`]).
    per_tick: u32,
    /// Ticks of an empty call, subtracted.
    overhead: u32,
}

impl Counted {
    fn calibrate() -> Self {
        const LOOPS: u32 = 100_000;
        let (_, t) = ticks(|| {
            // Two instructions a round (subs, bne).
            // SAFETY: a register-only loop.
            unsafe {
                core::arch::asm!("1:", "subs {0}, #1", "bne 1b", inout(reg) LOOPS => _, options(nomem, nostack));
            }
        });
        let (_, empty) = ticks(|| ());
        let per_tick = t.map_or(40, |t| (2 * LOOPS + t / 2) / t.max(1));
        Counted {
            per_tick,
            overhead: empty.unwrap_or(0),
        }
    }
}

/// The stack pointer now.
#[inline(always)]
fn stack_pointer() -> usize {
    let sp: usize;
    // SAFETY: reads a register.
    unsafe { core::arch::asm!("mov {}, sp", out(reg) sp, options(nomem, nostack)) };
    sp
}

impl Meter for Counted {
    #[inline(never)]
    fn measure<R>(&mut self, _: Call, f: impl FnOnce() -> R) -> (R, Option<Figures>) {
        let top = stack_pointer() & !3;
        let bottom = top - STACK_WINDOW;
        // SAFETY: the window is below the stack pointer, free stack that
        // nothing else uses (no interrupt is enabled while counting).
        unsafe {
            let mut p = bottom as *mut u32;
            while (p as usize) < top - 64 {
                write_volatile(p, PAINT);
                p = p.add(1);
            }
        }
        let (r, t) = ticks(f);
        let mut deepest = top - 64;
        // SAFETY: as above; the window is read back.
        unsafe {
            let mut p = bottom as *const u32;
            while (p as usize) < top - 64 {
                if read_volatile(p) != PAINT {
                    deepest = p as usize;
                    break;
                }
                p = p.add(1);
            }
        }
        let figures = t.map(|t| Figures {
            instructions: t.saturating_sub(self.overhead) * self.per_tick,
            stack: (top - deepest) as u32,
        });
        (r, figures)
    }
}

#[entry]
fn main() -> ! {
    // SAFETY: the only reference to MEMORY, taken once.
    let memory = unsafe { &mut *addr_of_mut!(MEMORY) };
    // SAFETY: SysTick's registers; counting, no interrupt.
    unsafe {
        write_volatile(SYST_RVR, RELOAD_MAX);
        write_volatile(SYST_CSR, ENABLE_PROCESSOR_CLOCK);
    }
    let meter = Counted::calibrate();
    hprintln!(
        "target instructions_per_tick={} overhead_ticks={}",
        meter.per_tick,
        meter.overhead
    );
    #[cfg(feature = "profile")]
    {
        let _ = meter;
        profile::run(memory);
    }
    #[cfg(not(feature = "profile"))]
    {
        let mut runner = Runner {
            memory,
            meter,
            out: Semihosting,
        };
        crate::cases::run_all(&mut runner);
        runner.stances();
    }
    debug::exit(debug::EXIT_SUCCESS);
    loop {}
}

/// PC sampling: every measured call of the cases runs with SysTick
/// interrupting each [`SAMPLE_TICKS`] ticks; the handler records the
/// program counter the exception stacked, tagged with the kind of call
/// ([`Call`]). Printed as `pc <call> <address> <samples>` lines.
#[cfg(feature = "profile")]
mod profile {
    use core::ptr::{addr_of, addr_of_mut, write_volatile};

    use cortex_m_semihosting::hprintln;

    use super::{Call, Figures, Memory, Meter, Out, Runner};
    use super::{ENABLE_PROCESSOR_CLOCK, RELOAD_MAX, SYST_CSR, SYST_CVR, SYST_RVR, TICKINT};

    /// One sample per 25 ticks: about every 1,000 instructions.
    pub const SAMPLE_TICKS: u32 = 25;
    const CAPACITY: usize = 1 << 16;

    static mut SAMPLES: [u32; CAPACITY] = [0; CAPACITY];
    static mut TAKEN: usize = 0;
    /// The kind of the call being sampled, in the top bits of each sample
    /// (addresses of the image are below 4 MiB).
    static mut TAG: u32 = 0;
    const TAG_SHIFT: u32 = 28;

    /// Called by the SysTick handler with the exception frame (r0-r3,
    /// r12, lr, pc, xpsr): the interrupted pc is its seventh word.
    #[no_mangle]
    extern "C" fn croc_record_sample(frame: *const u32) {
        // SAFETY: the handler passes the stacked frame; SAMPLES and TAKEN
        // are touched only here while sampling runs.
        unsafe {
            let pc = frame.add(6).read_volatile() | *addr_of!(TAG);
            let taken = &mut *addr_of_mut!(TAKEN);
            if let Some(slot) = (*addr_of_mut!(SAMPLES)).get_mut(*taken) {
                *slot = pc;
                *taken += 1;
            }
        }
    }

    // The exception entry pushed the frame on the main stack, and nothing
    // has been pushed since: msp points at it.
    core::arch::global_asm!(
        ".section .text.SysTick,\"ax\",%progbits",
        ".global SysTick",
        ".type SysTick,%function",
        ".thumb_func",
        "SysTick:",
        "    mrs r0, msp",
        "    b croc_record_sample",
    );

    /// Samples inside each measured call only.
    struct Sampled;
    impl Meter for Sampled {
        fn measure<R>(&mut self, call: Call, f: impl FnOnce() -> R) -> (R, Option<Figures>) {
            let number = Call::ALL.iter().position(|c| *c == call).unwrap_or(0) as u32;
            // SAFETY: SysTick's registers; TAG is read only by the handler,
            // which is not enabled yet.
            unsafe {
                *addr_of_mut!(TAG) = number << TAG_SHIFT;
                write_volatile(SYST_RVR, SAMPLE_TICKS - 1);
                write_volatile(SYST_CVR, 0);
                write_volatile(SYST_CSR, ENABLE_PROCESSOR_CLOCK | TICKINT);
            }
            let r = core::hint::black_box(f());
            // SAFETY: as above.
            unsafe {
                write_volatile(SYST_CSR, ENABLE_PROCESSOR_CLOCK);
                write_volatile(SYST_RVR, RELOAD_MAX);
            }
            (r, None)
        }
    }

    struct Quiet;
    impl Out for Quiet {
        fn line(&mut self, _: core::fmt::Arguments<'_>) {}
    }

    pub fn run(memory: &mut Memory) {
        crate::cases::run_all(&mut Runner {
            memory,
            meter: Sampled,
            out: Quiet,
        });
        // SAFETY: sampling has stopped.
        let samples = unsafe {
            let taken = *addr_of!(TAKEN);
            (*addr_of_mut!(SAMPLES)).get_mut(..taken).unwrap_or(&mut [])
        };
        hprintln!("samples {} every {} ticks", samples.len(), SAMPLE_TICKS);
        samples.sort_unstable();
        let mut rest = &samples[..];
        while let Some(&sample) = rest.first() {
            let n = rest.iter().take_while(|&&p| p == sample).count();
            let call = Call::ALL
                .get((sample >> TAG_SHIFT) as usize)
                .map_or("?", |c| c.name());
            hprintln!("pc {} {:08x} {}", call, sample & ((1 << TAG_SHIFT) - 1), n);
            rest = rest.get(n..).unwrap_or(&[]);
        }
    }
}

/// A panic in the image (its own code: the kernel has no reachable panic,
/// which the firmware and C library builds prove at link time) ends the
/// run as a failure.
#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    hprintln!("panic: {}", info);
    debug::exit(debug::EXIT_FAILURE);
    loop {}
}
