//! The float bundle trait: f32 and f64 share every code path.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real number type the kernel computes with (`f32` or `f64`).
///
/// The square root goes through `libm`, since `core` has no `sqrt` without
/// std (on an Arm FPU, through its `vsqrt` instruction). `abs`, `max` and
/// `min` are `core`'s own: they inline to a few instructions, where
/// `libm::fmax` is an out-of-line call (a quarter of a transition's time
/// went to it).
pub trait Real:
    Copy
    + Default
    + Debug
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + 'static
{
    /// 0
    const ZERO: Self;
    /// 1
    const ONE: Self;
    /// Machine epsilon.
    const EPSILON: Self;
    /// Below this (relative, on unit vectors) geometric data counts as
    /// degenerate: a generator this close to a plane is on it. It must sit
    /// well above the rounding of the data, which is rarely given to more
    /// than single precision (1.2e-7), and of the arithmetic. f64: 6e-6
    /// (`EPSILON^(1/3)`); f32: 3.5e-5 (`sqrt(EPSILON) / 10`).
    const DEGENERACY: Self;
    /// A second, finer tolerance for the double description, where the
    /// rays are accurate enough for one (0: none). f64: 1e-10, 45 times
    /// the rays' error; f32: none (its rays are good to 8.6e-6 only). A
    /// cone on which some product of a ray and a generator fell between
    /// the two is computed at both and its rows are both sets'
    /// (`cone::polar`): either tolerance alone drops facets at some
    /// scales of near-degeneracy.
    const FINE_DEGENERACY: Self;
    /// The solver's default tolerance, `sqrt(EPSILON) / 10` (1.5e-9 in
    /// f64, 3.5e-5 in f32), as a constant.
    const TOLERANCE: Self;
    /// The nearest value of this type (generated constants go through this).
    fn from_f64(x: f64) -> Self;
    /// Widens to f64 (for hosts: the kernel's own arithmetic never
    /// leaves the type, so f32 code on a single-precision FPU has no
    /// double-precision work).
    fn to_f64(self) -> f64;
    /// The nearest value of this type to `n`.
    fn from_usize(n: usize) -> Self;
    /// `self` rounded towards zero, saturating (`as` semantics: NaN is 0).
    fn to_usize(self) -> usize;
    /// The bit pattern, widened to 64 bits (for hashing).
    fn to_bits_u64(self) -> u64;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Neither NaN nor infinite.
    fn is_finite(self) -> bool;
    /// The larger of two values (NaN-ignoring like `f64::max`).
    fn max(self, other: Self) -> Self;
    /// The smaller of two values.
    fn min(self, other: Self) -> Self;
}

/// The largest `|v|` over `values`, or 0 if there is none: a NaN is
/// passed over, as a fold of [`Real::max`] passes it over, but by one
/// comparison and select per value. `max`'s NaN rule costs several
/// instructions more where the FPU has no `vmaxnm` (a Cortex-M4F's), and
/// the magnitudes of every wrench point and cone row are taken this way.
#[inline(always)]
pub(crate) fn largest_abs<F: Real>(values: impl IntoIterator<Item = F>) -> F {
    values.into_iter().fold(F::ZERO, |m, v| {
        let a = v.abs();
        if a > m {
            a
        } else {
            m
        }
    })
}

macro_rules! impl_real {
    ($t:ty, $degeneracy:expr, $fine:expr, $tolerance:expr, $sqrt:path) => {
        impl Real for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const EPSILON: Self = <$t>::EPSILON;
            const DEGENERACY: Self = $degeneracy;
            const FINE_DEGENERACY: Self = $fine;
            const TOLERANCE: Self = $tolerance;
            #[inline(always)]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn from_usize(n: usize) -> Self {
                n as $t
            }
            #[inline(always)]
            fn to_usize(self) -> usize {
                self as usize
            }
            #[inline(always)]
            fn to_bits_u64(self) -> u64 {
                u64::from(self.to_bits())
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                $sqrt(self)
            }
            #[inline(always)]
            fn abs(self) -> Self {
                <$t>::abs(self)
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
            #[inline(always)]
            fn max(self, other: Self) -> Self {
                <$t>::max(self, other)
            }
            #[inline(always)]
            fn min(self, other: Self) -> Self {
                <$t>::min(self, other)
            }
        }
    };
}

impl_real!(
    f64,
    6.055_454_452_393_343e-6,
    1e-10,
    1.490_116_119_384_765_7e-9,
    sqrt_f64
);
impl_real!(f32, 3.452_669_8e-5, 0.0, 3.452_67e-5, sqrt_f32);

/// `sqrt` in f32: `libm`'s, except on an Arm FPU with the hard-float ABI,
/// where it is the `vsqrt.f32` instruction (every hard-float Arm target
/// has an FPU, and every Arm FPU has it; the cfg is stable, where the FPU's
/// target features are not). `libm` has no 32-bit Arm path
/// and computes it in software (7% of the instructions of the firmware
/// cases on a Cortex-M4F: `croc-ffi/qemu`); both are correctly rounded, so
/// the bits are the same.
#[inline(always)]
fn sqrt_f32(x: f32) -> f32 {
    #[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
    {
        // SAFETY: `croc_kernel_vsqrtf` below: an AAPCS-VFP function of one
        // f32 in s0 returning s0, touching nothing else.
        unsafe { croc_kernel_vsqrtf(x) }
    }
    #[cfg(not(all(target_arch = "arm", target_abi = "eabihf")))]
    {
        libm::sqrtf(x)
    }
}

// A function, not inline `asm!`: the compiler accepts single-precision
// registers as asm operands only with double precision (`vfp2`), which a
// Cortex-M4F's FPv4-SP lacks. Every Arm FPU has `vsqrt.f32`.
#[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
core::arch::global_asm!(
    ".section .text.croc_kernel_vsqrtf,\"ax\",%progbits",
    ".global croc_kernel_vsqrtf",
    ".type croc_kernel_vsqrtf,%function",
    ".thumb_func",
    // The assembler of module-level asm is not told the target's FPU.
    ".fpu fpv4-sp-d16",
    "croc_kernel_vsqrtf:",
    "    vsqrt.f32 s0, s0",
    "    bx lr",
);

#[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
extern "C" {
    fn croc_kernel_vsqrtf(x: f32) -> f32;
}

/// `sqrt` in f64: `libm`'s, except on an Arm FPU with double precision
/// (a Cortex-M7's FPv5-D16), where it is `vsqrt.f64` (see [`sqrt_f32`]).
/// `croc_arm_fpu_f64` is set by `build.rs` from the target and its flags
/// (`-C target-cpu=cortex-m7`), on a stable compiler as on any other.
#[inline(always)]
fn sqrt_f64(x: f64) -> f64 {
    #[cfg(all(target_arch = "arm", croc_arm_fpu_f64))]
    {
        let root: f64;
        // SAFETY: a register-only instruction of double-precision FPUs.
        unsafe {
            // d0-d15: a D16 FPU has no more (`dreg` wants d32).
            core::arch::asm!("vsqrt.f64 {0}, {1}", out(dreg_low16) root, in(dreg_low16) x,
                options(pure, nomem, nostack, preserves_flags));
        }
        root
    }
    #[cfg(not(all(target_arch = "arm", croc_arm_fpu_f64)))]
    {
        libm::sqrt(x)
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::Real;

    #[test]
    fn degeneracy_tolerances_are_what_they_say() {
        assert!((libm::cbrt(f64::EPSILON) - f64::DEGENERACY).abs() < 1e-20);
        assert!((libm::sqrtf(f32::EPSILON) / 10.0 - f32::DEGENERACY).abs() < 1e-10);
    }

    #[test]
    fn the_default_tolerance_is_sqrt_eps_over_ten_exactly() {
        fn computed<F: Real>() -> F {
            F::EPSILON.sqrt() * F::from_f64(0.1)
        }
        assert_eq!(computed::<f64>().to_bits(), f64::TOLERANCE.to_bits());
        assert_eq!(computed::<f32>().to_bits(), f32::TOLERANCE.to_bits());
    }

    #[test]
    fn largest_abs_is_the_fold_of_max_nan_and_signed_zeros_included() {
        // Awkward values, in every order of up to four of them, and runs
        // of a small generator's values: the same bits as folding `max`.
        let awkward = [
            0.0,
            -0.0,
            1.5,
            -2.5,
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE / 4.0,
            -1e300,
        ];
        let by_max = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let mut sets: std::vec::Vec<std::vec::Vec<f64>> = std::vec::Vec::new();
        for a in awkward {
            sets.push(std::vec![a]);
            for b in awkward {
                sets.push(std::vec![a, b]);
                for c in awkward {
                    sets.push(std::vec![a, b, c, 0.25]);
                }
            }
        }
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..1000 {
            let run = (0..7)
                .map(|_| {
                    state = state
                        .wrapping_mul(6_364_136_223_846_793_005)
                        .wrapping_add(1);
                    f64::from_bits(state) // any bits: NaNs, infinities, subnormals
                })
                .collect();
            sets.push(run);
        }
        sets.push(std::vec::Vec::new());
        for v in &sets {
            let ours = super::largest_abs(v.iter().copied());
            assert_eq!(ours.to_bits(), by_max(v).to_bits(), "{v:?}");
            let ours32 = super::largest_abs(v.iter().map(|x| *x as f32));
            let max32 = v.iter().fold(0.0f32, |m, x| m.max((*x as f32).abs()));
            assert_eq!(ours32.to_bits(), max32.to_bits(), "{v:?}");
        }
    }
}
