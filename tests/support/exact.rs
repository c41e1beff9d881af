//! Cones in exact arithmetic, written apart from the kernel: the double
//! description on big integers (every `f64` is an integer times a power of
//! two, so a vector of them is exactly an integer vector up to a positive
//! scale), and the two measures of how far the kernel's rows `H w <= 0` are
//! from the cone of their generators (issue 35 item 3):
//!
//! - **soundness**: the most a row cuts a unit generator, `max h . g / |g|`
//!   (a row is unit norm), computed on the exact values;
//! - **completeness**: the most a wrench the rows admit lies outside an
//!   exact facet `F` of `cone(G)`: `max F . w / (|F| |w|)` over the `w`
//!   with `H w <= 0`, which is the distance from the unit `F` to the cone
//!   of the rows (see [`gap`]).
//!
//! Both are relative: to the generators' length, and to the wrench's.
//! Slow by design (no pruning beyond the combinatorial adjacency test), so
//! plain that each step can be read against a textbook (Fukuda and Prodon,
//! "Double description method revisited", 1996).

use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// An exact vector: integers, up to a positive scale.
pub type Exact = [BigInt; 6];

/// `x` as `m 2^e` (`m` an integer), exactly.
fn mantissa_exponent(x: f64) -> (BigInt, i32) {
    let bits = x.to_bits();
    let sign = if bits >> 63 == 1 { -1 } else { 1 };
    let field = ((bits >> 52) & 0x7ff) as i32;
    let fraction = (bits & ((1u64 << 52) - 1)) as i64;
    let (m, e) = if field == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1i64 << 52), field - 1075)
    };
    (BigInt::from(sign * m), e)
}

/// The finite `v`, exactly, as a primitive integer vector (same direction).
pub fn exact(v: &[f64; 6]) -> Exact {
    assert!(v.iter().all(|x| x.is_finite()), "{v:?}");
    let parts = v.map(mantissa_exponent);
    let low = parts
        .iter()
        .filter(|(m, _)| !m.is_zero())
        .map(|(_, e)| *e)
        .min()
        .unwrap_or(0);
    primitive(parts.map(|(m, e)| m << ((e - low) as usize)))
}

/// `v` divided by the gcd of its entries.
fn primitive(v: Exact) -> Exact {
    let g = v.iter().fold(BigInt::zero(), |g, x| g.gcd(x));
    if g.is_zero() || g.is_one() {
        v
    } else {
        v.map(|x| x / &g)
    }
}

/// `a . b`, exactly.
pub fn dot(a: &Exact, b: &Exact) -> BigInt {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `v / |v|` in `f64` (to rounding), however large its entries.
pub fn unit(v: &Exact) -> [f64; 6] {
    let bits = v.iter().map(|x| x.bits()).max().unwrap_or(0);
    let shift = bits.saturating_sub(60) as usize;
    let w = v.clone().map(|x| (x >> shift).to_f64().unwrap_or(0.0));
    let n = w.iter().map(|x| x * x).sum::<f64>().sqrt();
    w.map(|x| x / n)
}

/// `a . b / (|a| |b|)`: the sign exact, the value to rounding.
pub fn cosine(a: &Exact, b: &Exact) -> f64 {
    let d = dot(a, b);
    if d.is_zero() {
        return 0.0;
    }
    let (ua, ub) = (unit(a), unit(b));
    let value = ua.iter().zip(&ub).map(|(x, y)| x * y).sum::<f64>();
    // Rounding cannot flip a sign the integers decide.
    if d.is_positive() {
        value.max(f64::MIN_POSITIVE)
    } else {
        value.min(-f64::MIN_POSITIVE)
    }
}

/// Determinant of a square integer matrix (Bareiss' fraction-free
/// elimination).
fn determinant(mut a: Vec<Vec<BigInt>>) -> BigInt {
    let n = a.len();
    let mut sign = BigInt::one();
    let mut previous = BigInt::one();
    for k in 0..n {
        if a[k][k].is_zero() {
            match (k + 1..n).find(|&i| !a[i][k].is_zero()) {
                Some(i) => {
                    a.swap(i, k);
                    sign = -sign;
                }
                None => return BigInt::zero(),
            }
        }
        for i in k + 1..n {
            for j in k + 1..n {
                let v = (&a[i][j] * &a[k][k] - &a[i][k] * &a[k][j]) / &previous;
                a[i][j] = v;
            }
        }
        previous = a[k][k].clone();
    }
    sign * &a[n - 1][n - 1]
}

/// Rank of integer vectors (fraction-free elimination).
fn rank(vectors: &[&Exact]) -> usize {
    let mut rows: Vec<Vec<BigInt>> = vectors.iter().map(|v| v.to_vec()).collect();
    let mut r = 0;
    for col in 0..6 {
        let Some(p) = (r..rows.len()).find(|&i| !rows[i][col].is_zero()) else {
            continue;
        };
        rows.swap(r, p);
        let pivot = rows[r].clone();
        for row in rows.iter_mut().skip(r + 1) {
            let b = row[col].clone();
            for (x, p) in row.iter_mut().zip(&pivot) {
                *x = &*x * &pivot[col] - p * &b;
            }
        }
        r += 1;
    }
    r
}

/// A set of generators, by index.
#[derive(Clone, PartialEq, Eq)]
struct Bits(Vec<u64>);

impl Bits {
    fn new(n: usize) -> Self {
        Bits(vec![0; n.div_ceil(64)])
    }
    fn set(&mut self, i: usize) {
        self.0[i / 64] |= 1 << (i % 64);
    }
    fn and(&self, other: &Bits) -> Bits {
        Bits(self.0.iter().zip(&other.0).map(|(a, b)| a & b).collect())
    }
    fn count(&self) -> u32 {
        self.0.iter().map(|w| w.count_ones()).sum()
    }
    fn contains(&self, other: &Bits) -> bool {
        self.0.iter().zip(&other.0).all(|(a, b)| a & b == *b)
    }
}

/// The extreme rays of the polar `{h : h . g <= 0 for every g}` of the
/// cone of `generators`, exactly: the facets of that cone (outward
/// normals). `None` unless the generators span all six dimensions (the
/// polar is then pointed, and the combinatorial adjacency test exact).
pub fn polar_rays(generators: &[Exact]) -> Option<Vec<Exact>> {
    let g: Vec<&Exact> = generators
        .iter()
        .filter(|v| v.iter().any(|x| !x.is_zero()))
        .collect();
    let n = g.len();
    // Six independent generators, greedily.
    let mut chosen: Vec<usize> = Vec::new();
    for j in 0..n {
        let mut trial: Vec<&Exact> = chosen.iter().map(|&i| g[i]).collect();
        trial.push(g[j]);
        if rank(&trial) == trial.len() {
            chosen.push(j);
            if chosen.len() == 6 {
                break;
            }
        }
    }
    if chosen.len() < 6 {
        return None;
    }
    // The simplicial start: h_k . g_{chosen i} = -|det| delta_ik, from the
    // adjugate of the matrix whose rows are the chosen generators.
    let b: Vec<Vec<BigInt>> = chosen.iter().map(|&i| g[i].to_vec()).collect();
    let det = determinant(b.clone());
    let minor = |row: usize, col: usize| {
        determinant(
            b.iter()
                .enumerate()
                .filter(|(i, _)| *i != row)
                .map(|(_, r)| {
                    r.iter()
                        .enumerate()
                        .filter(|(j, _)| *j != col)
                        .map(|(_, x)| x.clone())
                        .collect()
                })
                .collect(),
        )
    };
    let mut rays: Vec<(Exact, Bits)> = Vec::new();
    for k in 0..6 {
        let h: Exact = std::array::from_fn(|i| {
            let cofactor = if (i + k) % 2 == 0 {
                minor(k, i)
            } else {
                -minor(k, i)
            };
            if det.is_positive() {
                -cofactor
            } else {
                cofactor
            }
        });
        let mut tight = Bits::new(n);
        for (i, &c) in chosen.iter().enumerate() {
            if i != k {
                tight.set(c);
            }
        }
        debug_assert!(chosen
            .iter()
            .enumerate()
            .all(|(i, &c)| dot(&h, g[c]).is_negative() == (i == k)));
        rays.push((primitive(h), tight));
    }
    // The other generators, one at a time.
    for j in (0..n).filter(|j| !chosen.contains(j)) {
        let values: Vec<BigInt> = rays.iter().map(|(h, _)| dot(h, g[j])).collect();
        let positive: Vec<usize> = (0..rays.len())
            .filter(|&i| values[i].is_positive())
            .collect();
        if positive.is_empty() {
            for (i, v) in values.iter().enumerate() {
                if v.is_zero() {
                    rays[i].1.set(j);
                }
            }
            continue;
        }
        let negative: Vec<usize> = (0..rays.len())
            .filter(|&i| values[i].is_negative())
            .collect();
        let mut born: Vec<(Exact, Bits)> = Vec::new();
        for &p in &positive {
            for &q in &negative {
                let common = rays[p].1.and(&rays[q].1);
                if common.count() < 4 {
                    continue;
                }
                let adjacent = !rays
                    .iter()
                    .enumerate()
                    .any(|(i, (_, t))| i != p && i != q && t.contains(&common));
                if !adjacent {
                    continue;
                }
                let (vp, vq) = (&values[p], &values[q]);
                let h: Exact = std::array::from_fn(|k| vp * &rays[q].0[k] - vq * &rays[p].0[k]);
                let mut tight = common;
                tight.set(j);
                born.push((primitive(h), tight));
            }
        }
        let mut kept: Vec<(Exact, Bits)> = Vec::new();
        for (i, (h, mut t)) in std::mem::take(&mut rays).into_iter().enumerate() {
            if values[i].is_zero() {
                t.set(j);
            }
            if !values[i].is_positive() {
                kept.push((h, t));
            }
        }
        kept.extend(born);
        rays = kept;
    }
    Some(rays.into_iter().map(|(h, _)| h).collect())
}

/// How far rows `rows` (unit, `H w <= 0`) are from `cone(generators)`:
/// see the module's documentation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Gap {
    /// The most a row cuts a unit generator (`<= 0`: none is cut), on the
    /// exact values.
    pub soundness: f64,
    /// The most a unit wrench the rows admit lies outside an exact facet
    /// (`<= 0`: the rows admit nothing outside the cone).
    pub completeness: f64,
    /// Exact facets of `cone(G)`.
    pub facets: usize,
    /// The unit exact facet behind `completeness`.
    pub worst_facet: [f64; 6],
}

/// The [`Gap`] of `rows` from `cone(generators)`; `None` if the generators
/// do not span all six dimensions (the measure is written for
/// full-dimensional cones).
///
/// Completeness by duality: for a unit facet `F` of `cone(G)`, the most
/// `F . w` over unit `w` with `H w <= 0` is the distance from `F` to the
/// cone of the rows (Moreau: `{w : H w <= 0}` is that cone's polar), a
/// non-negative least-squares residual in `f64` (to some 1e-14) of an
/// exact facet.
pub fn gap(rows: &[[f64; 6]], generators: &[[f64; 6]]) -> Option<Gap> {
    let g: Vec<Exact> = generators.iter().map(exact).collect();
    let h: Vec<Exact> = rows.iter().map(exact).collect();
    let facets = polar_rays(&g)?;
    let soundness = h
        .iter()
        .flat_map(|row| g.iter().map(move |gj| cosine(row, gj)))
        .fold(f64::NEG_INFINITY, f64::max);
    let a = nalgebra::DMatrix::from_fn(6, rows.len(), |i, j| rows[j][i]);
    let (completeness, worst_facet) = facets
        .iter()
        .map(|f| {
            let b = nalgebra::DVector::from_iterator(6, unit(f));
            let d = if rows.is_empty() {
                1.0
            } else {
                croc_cli::verify::nnls(&a, &b)
            };
            (d, unit(f))
        })
        .fold(
            (f64::NEG_INFINITY, [0.0; 6]),
            |a, b| if b.0 > a.0 { b } else { a },
        );
    Some(Gap {
        soundness,
        completeness,
        facets: facets.len(),
        worst_facet,
    })
}

/// A lower bound on `F . w / |w|` over the `w` with `rows w <= 0`, for a
/// unit `f`, independent of the non-negative least squares behind
/// [`Gap::completeness`] (an upper bound: an active-set iteration stopped
/// early overstates it): clarabel's `w` maximising `f . w` in the box
/// `|w_i| <= 1`, its rows' violation subtracted. Returns the bound and the
/// violation.
pub fn certified(rows: &[[f64; 6]], f: [f64; 6]) -> (f64, f64) {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT};
    let mut a: Vec<Vec<f64>> = rows.iter().map(|r| r.to_vec()).collect();
    for i in 0..6 {
        for s in [1.0, -1.0] {
            let mut e = vec![0.0; 6];
            e[i] = s;
            a.push(e);
        }
    }
    let mut b = vec![0.0; rows.len()];
    b.extend(std::iter::repeat_n(1.0, 12));
    let q: Vec<f64> = f.iter().map(|x| -x).collect();
    let p = CscMatrix::<f64>::zeros((6, 6));
    let cones = [NonnegativeConeT(a.len())];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-12)
        .tol_gap_rel(1e-12)
        .tol_feas(1e-12)
        .max_iter(400)
        .build()
        .unwrap();
    let a = CscMatrix::from(&a);
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).unwrap();
    solver.solve();
    let w = &solver.solution.x;
    let norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
    if norm == 0.0 {
        return (0.0, 0.0);
    }
    let violation = rows
        .iter()
        .map(|r| r.iter().zip(w).map(|(a, b)| a * b).sum::<f64>() / norm)
        .fold(0.0, f64::max);
    let value = f.iter().zip(w).map(|(a, b)| a * b).sum::<f64>() / norm;
    (value - violation, violation)
}
