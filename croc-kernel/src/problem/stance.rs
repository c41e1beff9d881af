//! Phases specified from contacts alone: each stance's cone from a
//! [`ConeCache`], with the kinematic constraints of its phase.

use super::{Kinematics, Phase, MAX_PHASES};
use crate::cone::{ConeCache, ConeError, ConeWorkspace, Contact};
use crate::real::Real;

/// A stance and the kinematic constraints of its phase.
#[derive(Clone, Copy, Debug)]
pub struct Stance<'a, F> {
    /// The active contacts.
    pub contacts: &'a [Contact<'a, F>],
    /// Optional `K c <= k`.
    pub kinematics: Option<Kinematics<'a, F>>,
}

/// Phases whose cones live in a [`ConeCache`].
#[derive(Clone, Copy, Debug)]
pub struct CachedPhases<'c, F> {
    len: usize,
    phases: [Phase<'c, F>; MAX_PHASES],
}

impl<'c, F> CachedPhases<'c, F> {
    /// The phases, in stance order, ready for a [`super::Problem`].
    pub fn as_slice(&self) -> &[Phase<'c, F>] {
        self.phases.get(..self.len).unwrap_or(&[])
    }
}

impl<F: Real, const ENTRIES: usize, const ROWS: usize> ConeCache<F, ENTRIES, ROWS> {
    /// The phases of a contact sequence, each cone from the cache: a
    /// problem specified from contacts alone. All stances of one call stay
    /// in the cache together (`CacheFull` when they do not fit).
    pub fn phases<'c, const RAYS: usize, const WORDS: usize>(
        &'c mut self,
        stances: &[Stance<'c, F>],
        workspace: &mut ConeWorkspace<F, RAYS, WORDS>,
    ) -> Result<CachedPhases<'c, F>, ConeError> {
        if stances.len() > MAX_PHASES {
            return Err(ConeError::TooManyStances {
                capacity: MAX_PHASES,
            });
        }
        let slots: [usize; MAX_PHASES] =
            self.pin_all(stances.iter().map(|s| s.contacts), workspace)?;
        let this: &'c Self = self;
        let empty = Phase::contact(&[], &[]);
        let mut out = CachedPhases {
            len: 0,
            phases: [empty; MAX_PHASES],
        };
        for ((phase, slot), stance) in out.phases.iter_mut().zip(slots).zip(stances) {
            let (rows, zeros) = this.rows_of(slot);
            *phase = Phase {
                kinematics: stance.kinematics,
                ..Phase::contact(rows, zeros)
            };
            out.len += 1;
        }
        Ok(out)
    }
}
