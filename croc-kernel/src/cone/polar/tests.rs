//! The double description's own cases (the stances are in tests/cones).

use super::{cone_facets, ConeWorkspace, HalfSpaces};

/// A cone of rank 2: the simplicial start (the first two generators)
/// leaves the third outside, and the pair of rays across its plane
/// share no tight generator, so only the count of rays held says they
/// are adjacent. The cone is that of `e1` and `(-1, 1)` (`e2` lies
/// between them), plus the pairs confining it to its plane.
#[test]
fn a_cone_of_rank_two() {
    let generators = [
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        [-1.0, 1.0, 0.0, 0.0, 0.0, 0.0],
    ];
    let mut ws = ConeWorkspace::<f64, 16>::new();
    let mut out = HalfSpaces::<f64, 16>::new();
    cone_facets(&generators, &mut ws, &mut out).unwrap();
    assert_eq!((out.dimension, out.facets, out.rows().len()), (2, 2, 10));
    let facets = &out.rows()[..2];
    let near = |a: &[f64; 6], b: &[f64; 6]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
    let h = core::f64::consts::FRAC_1_SQRT_2;
    assert!(
        facets
            .iter()
            .any(|f| near(f, &[0.0, -1.0, 0.0, 0.0, 0.0, 0.0])),
        "{facets:?}"
    );
    assert!(
        facets
            .iter()
            .any(|f| near(f, &[-h, -h, 0.0, 0.0, 0.0, 0.0])),
        "{facets:?}"
    );
}
