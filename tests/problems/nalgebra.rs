//! The nalgebra conversions at the API boundary (croc-kernel's `nalgebra`
//! feature): a rotation or quaternion orients a rectangle by what it means
//! (patch frame to world), so its corners are where the rotation puts them.

use croc_kernel::cone::{contact_points, Contact, Orientation};
use croc_kernel::problem::State;
use nalgebra::{Rotation3, Unit, UnitQuaternion, Vector3};

fn corners(orientation: Orientation<f64>) -> Vec<[f64; 3]> {
    let rect = Contact::Rectangle {
        center: [0.3, -0.1, 0.05],
        orientation,
        length: 0.22,
        width: 0.14,
        mu: 0.6,
    };
    contact_points(&[rect])
        .unwrap()
        .as_slice()
        .iter()
        .map(|(p, _, _)| *p)
        .collect()
}

#[test]
fn a_quaternion_puts_the_corners_where_it_turns_the_patch_axes() {
    let axis = Unit::new_normalize(Vector3::new(0.3, -0.2, 1.0));
    for angle in [0.0, 0.4, -1.1, 2.5] {
        let q = UnitQuaternion::from_axis_angle(&axis, angle);
        let (x, y, n) = (q * Vector3::x(), q * Vector3::y(), q * Vector3::z());
        let centre = Vector3::new(0.3, -0.1, 0.05);
        let expected: Vec<Vector3<f64>> = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
            .iter()
            .map(|(sx, sy)| centre + x * (0.11 * sx) + y * (0.07 * sy))
            .collect();
        let got = corners(Orientation::from_quaternion(&q));
        for (g, e) in got.iter().zip(&expected) {
            assert!(
                (Vector3::from(*g) - e).norm() < 1e-12,
                "{angle}: {g:?} vs {e}"
            );
        }
        // The rotation matrix gives the same; its normal is the third column.
        assert_eq!(
            got,
            corners(Orientation::from_rotation(&q.to_rotation_matrix()))
        );
        let points = contact_points(&[Contact::Rectangle {
            center: [0.0; 3],
            orientation: Orientation::from_quaternion(&q),
            length: 0.2,
            width: 0.1,
            mu: 0.5,
        }])
        .unwrap();
        let normal = Vector3::from(points.as_slice()[0].1);
        assert!((normal - n).norm() < 1e-12);
    }
}

#[test]
fn the_raw_matrix_transposed_is_a_different_patch() {
    // What the typed conversion prevents: the same numbers read as rows
    // instead of columns put the corners elsewhere.
    let q = UnitQuaternion::from_euler_angles(0.2, -0.3, 0.9);
    let m = *q.to_rotation_matrix().matrix();
    let transposed = Orientation::Rotation([
        [m.m11, m.m21, m.m31],
        [m.m12, m.m22, m.m32],
        [m.m13, m.m23, m.m33],
    ]);
    assert_ne!(
        corners(transposed),
        corners(Orientation::from_rotation(&Rotation3::from(q)))
    );
}

#[test]
fn states_and_normals_from_vectors() {
    let s = State::from_vectors(
        &Vector3::new(0.0, 0.1, 0.8),
        &Vector3::new(0.2, 0.0, 0.0),
        &Vector3::zeros(),
    );
    assert_eq!(s.c, [0.0, 0.1, 0.8]);
    assert_eq!(s.dc, [0.2, 0.0, 0.0]);
    let n = Orientation::from_normal(&Vector3::z());
    assert_eq!(n, Orientation::Normal([0.0, 0.0, 1.0]));
}
