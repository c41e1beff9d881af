//! Bit sets over the rays' incidence: for each generator, the slots of the
//! rays tight on it, 64 rays a word, and the counting tests the double
//! description's adjacency check runs on them.

use super::contact::MAX_GENERATORS;

/// Words of a row of the double description's incidence rows, at most
/// and by default (a workspace may hold narrower rows: `WORDS` below;
/// the rays past them are paired by a scan).
pub const INCIDENCE_WORDS: usize = 8;

/// Sets bit `i` of a bit set over the slots (nothing past its words).
pub(super) fn set_bit<const WORDS: usize>(words: &mut [u64; WORDS], i: usize) {
    if let Some(w) = words.get_mut(i / 64) {
        *w |= 1u64 << (i % 64);
    }
}

/// Words of the incidence rows an insertion over `len` rays works on: two
/// (the stances of two or three contacts) or all of them, so that the
/// loops over them are unrolled (one instance per width: more instances
/// saved little and cost code a firmware pays for).
pub(super) fn width<const WORDS: usize>(len: usize) -> usize {
    if len <= 128 {
        2
    } else {
        WORDS
    }
}

/// The rays among `among` (a bit set over the rays, `width` words) tight
/// on at least `need` of the generators in `set`: their incidence rows
/// added up bit-sliced, 64 rays per word, in counters that saturate at four
/// (`need = r - 2` is at most 4). This replaces a test per pair of rays
/// (an AND and a count of two 128-bit sets), of which about 95% fail on
/// the benchmark stances, by a few word operations per generator of `set`.
pub(super) fn sharing<const WORDS: usize>(
    incidence: &[[u64; WORDS]; MAX_GENERATORS],
    set: u128,
    among: &[u64; WORDS],
    width: usize,
    need: u32,
    out: &mut [u64; WORDS],
) {
    match width {
        2 => sharing_in::<2, WORDS>(incidence, set, among, need, out),
        _ => sharing_in::<WORDS, WORDS>(incidence, set, among, need, out),
    }
}

/// [`sharing`] over the first `W` words (`W <= WORDS`).
pub(super) fn sharing_in<const W: usize, const WORDS: usize>(
    incidence: &[[u64; WORDS]; MAX_GENERATORS],
    set: u128,
    among: &[u64; WORDS],
    need: u32,
    out: &mut [u64; WORDS],
) {
    let Some(among) = among.first_chunk::<W>() else {
        return;
    };
    // Bit i of `ones`, `twos`: the count for ray i, modulo 4; of `fours`:
    // whether it reached 4.
    let mut ones = [0u64; W];
    let mut twos = [0u64; W];
    let mut fours = [0u64; W];
    for j in members(set) {
        let Some(row) = incidence.get(j).and_then(|row| row.first_chunk::<W>()) else {
            break;
        };
        for ((((o, t), f), r), a) in ones
            .iter_mut()
            .zip(&mut twos)
            .zip(&mut fours)
            .zip(row)
            .zip(among)
        {
            let x = *r & *a;
            let carry = *o & x;
            *o ^= x;
            *f |= *t & carry;
            *t ^= carry;
        }
    }
    for ((((slot, a), o), t), f) in out.iter_mut().zip(among).zip(&ones).zip(&twos).zip(&fours) {
        *slot = match need {
            0 => *a,
            1 => *o | *t | *f,
            2 => *t | *f,
            3 => (*t & *o) | *f,
            _ => *f,
        };
    }
}

/// Whether a ray besides the pair being tested (both tight on `common`) is
/// tight on every generator of `common`: the AND of their incidence rows,
/// `width` words of them. `held` is the number of rays: with an empty
/// `common` (a cone of rank 2 at most) every ray qualifies.
pub(super) fn third_ray_tight_on<const WORDS: usize>(
    incidence: &[[u64; WORDS]; MAX_GENERATORS],
    common: u128,
    width: usize,
    held: usize,
) -> bool {
    if common == 0 {
        return held > 2;
    }
    match width {
        2 => third_ray_tight_on_in::<2, WORDS>(incidence, common),
        _ => third_ray_tight_on_in::<WORDS, WORDS>(incidence, common),
    }
}

/// [`third_ray_tight_on`] over the first `W` words.
pub(super) fn third_ray_tight_on_in<const W: usize, const WORDS: usize>(
    incidence: &[[u64; WORDS]; MAX_GENERATORS],
    common: u128,
) -> bool {
    let mut all = [u64::MAX; W];
    for j in members(common) {
        if let Some(row) = incidence.get(j).and_then(|row| row.first_chunk::<W>()) {
            for (a, r) in all.iter_mut().zip(row) {
                *a &= *r;
            }
        }
    }
    // Bits past the rays are clear in every row (`common` is not empty).
    // More than the pair: counting up to three (no popcount instruction
    // on baseline x86-64 or Cortex-M; this was measured cheaper than
    // clearing the pair's bits and testing for any left).
    let mut seen = 0;
    for word in all {
        let mut x = word;
        while x != 0 {
            seen += 1;
            if seen > 2 {
                return true;
            }
            x &= x - 1;
        }
    }
    false
}

/// The members of a set of generators, in increasing order: a word at a
/// time (a 128-bit `trailing_zeros` and `x & (x - 1)` cost twice the
/// instructions on x86-64, four times on a Cortex-M).
#[inline(always)]
pub(super) fn members(set: u128) -> impl Iterator<Item = usize> {
    let bits = |mut word: u64, offset: usize| {
        core::iter::from_fn(move || {
            if word == 0 {
                return None;
            }
            let j = word.trailing_zeros() as usize;
            word &= word - 1;
            Some(offset + j)
        })
    };
    bits(set as u64, 0).chain(bits((set >> 64) as u64, 64))
}

/// Whether `bits` has at least `k` members (`k` is at most 4 here: `r - 2`);
/// cheaper than counting them all, which has no instruction on the
/// targets without `popcnt` (baseline x86-64, Cortex-M).
#[inline(always)]
pub(super) fn at_least(bits: u128, k: u32) -> bool {
    let drop = |b: u128| b & b.wrapping_sub(1);
    match k {
        0 => true,
        1 => bits != 0,
        2 => drop(bits) != 0,
        3 => drop(drop(bits)) != 0,
        4 => drop(drop(drop(bits))) != 0,
        _ => {
            let mut rest = bits;
            for _ in 1..k {
                rest = drop(rest);
            }
            rest != 0
        }
    }
}
