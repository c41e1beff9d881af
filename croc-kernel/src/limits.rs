//! The ranges of input the kernel accepts.
//!
//! They are wide enough for any legged robot on Earth or elsewhere, and
//! narrow enough that no intermediate product (mass times cone row times
//! `c / T^2`, ...) can overflow or lose every digit, in f32 as in f64. A
//! number outside its range is bad input ([`crate::problem::ProblemError::OutOfRange`]),
//! never a silent wrong answer. The scenario reader checks the same ranges
//! with [`check`] to name the field at fault.

/// Positions, sizes, kinematic and region bounds, margins: at most 10 km.
pub const LENGTH: f64 = 1.0e4;
/// Speeds: at most 1 km/s.
pub const SPEED: f64 = 1.0e3;
/// Accelerations, gravity and acceleration bounds: at most 10^4 m/s^2.
pub const ACCELERATION: f64 = 1.0e4;
/// Jerks: at most 10^6 m/s^3.
pub const JERK: f64 = 1.0e6;
/// Angular momenta about the CoM: at most 10^6 kg m^2/s (a tonne spinning
/// at a thousand metres per second, squared).
pub const ANGULAR_MOMENTUM: f64 = 1.0e6;
/// Rates of the angular momentum (torques about the CoM): at most 10^7
/// kg m^2/s^2.
pub const ANGULAR_RATE: f64 = 1.0e7;
/// Phase durations and time steps: 1 ms to 1000 s.
pub const DURATION: (f64, f64) = (1.0e-3, 1.0e3);
/// Robot mass: 1 g to 1000 t.
pub const MASS: (f64, f64) = (1.0e-3, 1.0e6);
/// Friction coefficients: at most 1000.
pub const FRICTION: f64 = 1.0e3;
/// Solver tolerances ([`crate::Settings::tolerance`], a distance in
/// metres): 1e-12 to 1 cm. A tolerance near the float type's rounding
/// (about 1e-6 m in f32) may not be met, and the solve then ends in
/// `NumericalError`.
pub const TOLERANCE: (f64, f64) = (1.0e-12, 1.0e-2);
/// The weight of the angular momentum's rate against the acceleration in
/// [`crate::problem::Cost::Effort`]: 10^-6 to 10^6.
pub const WEIGHT: (f64, f64) = (1.0e-6, 1.0e6);
/// Entries of given cone rows `H`, `h` and kinematic rows `K`, `k`.
pub const COEFFICIENT: f64 = 1.0e9;

/// A closed range of magnitudes `[min, max]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Smallest accepted value (0 for signed quantities: any magnitude up to `max`).
    pub min: f64,
    /// Largest accepted magnitude.
    pub max: f64,
    /// Whether negative values are accepted (`|v| <= max`).
    pub signed: bool,
}

impl Range {
    /// `|v| <= max`, either sign.
    pub const fn magnitude(max: f64) -> Range {
        Range {
            min: 0.0,
            max,
            signed: true,
        }
    }

    /// `min <= v <= max`, positive.
    pub const fn positive(min: f64, max: f64) -> Range {
        Range {
            min,
            max,
            signed: false,
        }
    }

    /// Whether `v` lies in the range (false for NaN).
    pub fn contains(&self, v: f64) -> bool {
        if self.signed {
            v.abs() <= self.max
        } else {
            v >= self.min && v <= self.max
        }
    }
}

/// `Ok` when every value lies in `range`; the first one that does not otherwise.
pub fn check(values: &[f64], range: Range) -> Result<(), f64> {
    match values.iter().find(|v| !range.contains(**v)) {
        Some(v) => Err(*v),
        None => Ok(()),
    }
}

/// A number of the input, kept as it was given (f32 or f64) for an error
/// to show. Kept as bits, not widened: an f32 build on a single-precision
/// FPU converts it to f64 (a double-precision library call) only if it
/// prints it ([`InputValue::to_f64`], `Display`).
///
/// 12 bytes, aligned to 4 (two words, not a `u64`): errors carry it by
/// value, and on a 32-bit target an 8-byte alignment would widen every
/// `Result` that can hold one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InputValue {
    /// The bit pattern, low word first (an f32's in `bits[0]`).
    bits: [u32; 2],
    single: bool,
}

impl InputValue {
    /// The value `v` of the input.
    pub fn of<F: crate::real::Real>(v: F) -> InputValue {
        let bits = v.to_bits_u64();
        InputValue {
            bits: [bits as u32, (bits >> 32) as u32],
            single: core::mem::size_of::<F>() == 4,
        }
    }

    /// The value, widened to f64.
    pub fn to_f64(self) -> f64 {
        if self.single {
            f64::from(self.single_value())
        } else {
            self.double_value()
        }
    }

    fn single_value(self) -> f32 {
        f32::from_bits(self.bits[0])
    }

    fn double_value(self) -> f64 {
        f64::from_bits(u64::from(self.bits[0]) | (u64::from(self.bits[1]) << 32))
    }
}

impl From<f64> for InputValue {
    fn from(v: f64) -> InputValue {
        InputValue::of(v)
    }
}

impl From<f32> for InputValue {
    fn from(v: f32) -> InputValue {
        InputValue::of(v)
    }
}

/// The number in its own width (`0.1`, not the widened
/// `0.10000000149011612` of an f32): `{}` and `{:e}` format it.
impl core::fmt::Display for InputValue {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self.single {
            true => core::fmt::Display::fmt(&self.single_value(), f),
            false => core::fmt::Display::fmt(&self.double_value(), f),
        }
    }
}

impl core::fmt::LowerExp for InputValue {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self.single {
            true => core::fmt::LowerExp::fmt(&self.single_value(), f),
            false => core::fmt::LowerExp::fmt(&self.double_value(), f),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::InputValue;

    #[test]
    fn an_input_value_is_the_number_given_in_either_width() {
        assert_eq!(InputValue::of(0.1f32).to_f64(), f64::from(0.1f32));
        assert_eq!(InputValue::of(-1e300f64).to_f64(), -1e300);
        // The same number in f32 and f64 is two values: the error says
        // what was given.
        assert_ne!(InputValue::of(0.5f32), InputValue::of(0.5f64));
        assert!(InputValue::of(f32::NAN).to_f64().is_nan());
        // Shown as written, in its own width.
        extern crate std;
        use std::format;
        assert_eq!(format!("{}", InputValue::of(0.1f32)), "0.1");
        assert_eq!(format!("{:e}", InputValue::of(2.5e6f64)), "2.5e6");
    }
}
