//! A small cache of contact wrench cones keyed by stance: a planner revisits
//! the same stances constantly, and a cone computed once is then free.
//!
//! The key is the validated list of contact points (position, normal,
//! friction), compared exactly; a hash over their bits makes misses cheap.
//! Least recently used entries are replaced. Fixed capacity, no heap.

use super::contact::{Contact, ContactPoints};
use super::halfspaces::HalfSpaces;
use super::polar::ConeWorkspace;
use super::{wrench_cone, ConeError};
use crate::real::Real;

struct Entry<F, const ROWS: usize> {
    /// Last use (0: empty).
    used: u64,
    hash: u64,
    key: ContactPoints<F>,
    cone: HalfSpaces<F, ROWS>,
}

impl<F: Real, const ROWS: usize> Entry<F, ROWS> {
    const EMPTY: Self = Entry {
        used: 0,
        hash: 0,
        key: ContactPoints::new(),
        cone: HalfSpaces::new(),
    };
}

/// Up to `ENTRIES` cones of up to `ROWS` rows each.
pub struct ConeCache<F, const ENTRIES: usize, const ROWS: usize> {
    entries: [Entry<F, ROWS>; ENTRIES],
    zeros: [F; ROWS],
    clock: u64,
    hits: u64,
    misses: u64,
}

fn fnv<F: Real>(points: &ContactPoints<F>) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for (p, n, mu) in points.as_slice() {
        for v in p.iter().chain(n).chain([mu]) {
            h ^= v.to_bits_u64();
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

fn same<F: Real>(a: &ContactPoints<F>, b: &ContactPoints<F>) -> bool {
    a.as_slice().len() == b.as_slice().len()
        && a.as_slice()
            .iter()
            .zip(b.as_slice())
            .all(|(x, y)| x.0 == y.0 && x.1 == y.1 && x.2 == y.2)
}

impl<F: Real, const ENTRIES: usize, const ROWS: usize> ConeCache<F, ENTRIES, ROWS> {
    /// Bytes the cache occupies.
    pub const BYTES: usize = core::mem::size_of::<Self>();

    /// An empty cache (a `const fn`: it can be a `static`).
    pub const fn new() -> Self {
        ConeCache {
            entries: [Entry::EMPTY; ENTRIES],
            zeros: [F::ZERO; ROWS],
            clock: 0,
            hits: 0,
            misses: 0,
        }
    }

    /// `(hits, misses)` so far.
    pub fn stats(&self) -> (u64, u64) {
        (self.hits, self.misses)
    }

    /// The slot holding the cone of `contacts`, computing it on a miss.
    /// Slots whose bit is set in `pinned` are not replaced.
    fn slot<const RAYS: usize, const WORDS: usize>(
        &mut self,
        contacts: &[Contact<'_, F>],
        workspace: &mut ConeWorkspace<F, RAYS, WORDS>,
        pinned: u64,
    ) -> Result<usize, ConeError> {
        // The key is listed in the workspace (no copy on the stack);
        // `wrench_cone` lists the same points there again.
        super::contact::list_points(contacts, &mut workspace.points)?;
        let key = &workspace.points;
        let hash = fnv(key);
        self.clock += 1;
        let clock = self.clock;
        if let Some((i, e)) = self
            .entries
            .iter_mut()
            .enumerate()
            .find(|(_, e)| e.used != 0 && e.hash == hash && same(&e.key, key))
        {
            e.used = clock;
            self.hits += 1;
            return Ok(i);
        }
        let victim = self
            .entries
            .iter()
            .enumerate()
            .filter(|(i, _)| *i >= 64 || pinned & (1u64 << i) == 0)
            .min_by_key(|(_, e)| e.used)
            .map(|(i, _)| i)
            .ok_or(ConeError::CacheFull { capacity: ENTRIES })?;
        let entry = self
            .entries
            .get_mut(victim)
            .ok_or(ConeError::CacheFull { capacity: ENTRIES })?;
        entry.used = 0; // stays empty if the computation fails
        wrench_cone(contacts, workspace, &mut entry.cone)?;
        entry.key.clone_from(&workspace.points);
        entry.hash = hash;
        entry.used = clock;
        self.misses += 1;
        Ok(victim)
    }

    /// The cone of `contacts` (computed once, then served from the cache).
    pub fn cone<const RAYS: usize, const WORDS: usize>(
        &mut self,
        contacts: &[Contact<'_, F>],
        workspace: &mut ConeWorkspace<F, RAYS, WORDS>,
    ) -> Result<&HalfSpaces<F, ROWS>, ConeError> {
        let i = self.slot(contacts, workspace, 0)?;
        self.entries
            .get(i)
            .map(|e| &e.cone)
            .ok_or(ConeError::CacheFull { capacity: ENTRIES })
    }

    /// The slots of the cones of `sets`, computed on a miss, all kept in
    /// the cache together (`CacheFull` when they do not fit): what
    /// [`Self::rows_of`] then reads, for the phases of a contact sequence.
    pub(crate) fn pin_all<'a, const RAYS: usize, const WORDS: usize, const M: usize>(
        &mut self,
        sets: impl Iterator<Item = &'a [Contact<'a, F>]>,
        workspace: &mut ConeWorkspace<F, RAYS, WORDS>,
    ) -> Result<[usize; M], ConeError> {
        let mut slots = [0usize; M];
        let mut pinned = 0u64;
        for (slot, contacts) in slots.iter_mut().zip(sets) {
            *slot = self.slot(contacts, workspace, pinned)?;
            if *slot < 64 {
                pinned |= 1u64 << *slot;
            }
        }
        Ok(slots)
    }

    /// The rows of slot `slot`'s cone and as many zeros (its right-hand
    /// sides: a cone of contacts is `H w <= 0`).
    pub(crate) fn rows_of(&self, slot: usize) -> (&[[F; 6]], &[F]) {
        let rows = self.entries.get(slot).map(|e| e.cone.rows()).unwrap_or(&[]);
        (rows, self.zeros.get(..rows.len()).unwrap_or(&[]))
    }
}

impl<F: Real, const ENTRIES: usize, const ROWS: usize> Default for ConeCache<F, ENTRIES, ROWS> {
    fn default() -> Self {
        Self::new()
    }
}
