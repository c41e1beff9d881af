//! Unit tests of `contact`: the points, hulls and generators of a contact.

use super::{contact_points, front_generators, generators, hull_vertices, Contact};
use crate::cone::Orientation;

fn foot(center: [f64; 3], normal: [f64; 3], mu: f64) -> Contact<'static, f64> {
    Contact::Rectangle {
        center,
        orientation: Orientation::Normal(normal),
        length: 0.2,
        width: 0.1,
        mu,
    }
}

const FLAT: [f64; 3] = [0.0, 0.0, 1.0];

/// Which of the corners (four per foot, in order) are kept.
fn kept(contacts: &[Contact<'_, f64>]) -> u32 {
    hull_vertices(&contact_points(contacts).unwrap())
}

/// The bits of `points`.
fn bits(points: &[usize]) -> u32 {
    points.iter().fold(0, |m, p| m | (1 << p))
}

#[test]
fn side_by_side_feet_keep_their_outer_corners_only() {
    // On flat ground the axes are t1 = -x, t2 = -y, so the corners
    // come in the order (-x-y, +x-y, +x+y, -x+y): the left foot's -y
    // corners and the right foot's +y ones lie on the hull's edges.
    let feet = [
        foot([0.0, 0.1, 0.0], FLAT, 0.5),
        foot([0.0, -0.1, 0.0], FLAT, 0.5),
    ];
    assert_eq!(kept(&feet), bits(&[2, 3, 4, 5]));
}

#[test]
fn a_foot_ahead_keeps_the_corners_of_the_hexagon() {
    // The right foot 0.3 ahead: the hull is a hexagon; the left foot's
    // +x-y corner (1) and the right foot's -x+y corner (7) are inside.
    let feet = [
        foot([0.0, 0.1, 0.0], FLAT, 0.5),
        foot([0.3, -0.1, 0.0], FLAT, 0.5),
    ];
    assert_eq!(kept(&feet), bits(&[0, 2, 3, 4, 5, 6]));
}

#[test]
fn points_of_another_kind_or_plane_are_all_kept() {
    let other_friction = [
        foot([0.0, 0.1, 0.0], FLAT, 0.5),
        foot([0.0, -0.1, 0.0], FLAT, 0.4),
    ];
    assert_eq!(kept(&other_friction), 0xff);
    let step = [
        foot([0.0, 0.1, 0.0], FLAT, 0.5),
        foot([0.0, -0.1, 0.05], FLAT, 0.5),
    ];
    assert_eq!(kept(&step), 0xff);
    let tilt = 0.3f64;
    let inclined = [tilt.sin(), 0.0, tilt.cos()];
    let mixed = [
        foot([0.0, 0.1, 0.0], FLAT, 0.5),
        foot([0.3, -0.1, 0.1], inclined, 0.5),
    ];
    assert_eq!(kept(&mixed), 0xff);
}

#[test]
fn points_on_a_line_keep_their_ends() {
    let line = [
        [0.0, 0.0, 0.0],
        [0.1, 0.0, 0.0],
        [0.25, 0.0, 0.0],
        [0.05, 0.0, 0.0],
    ];
    let contact = [Contact::Points {
        points: &line,
        normal: FLAT,
        mu: 0.7,
    }];
    assert_eq!(kept(&contact), bits(&[0, 2]));
}

#[test]
fn kept_generators_move_to_the_front_in_order() {
    let feet = [
        foot([0.0, 0.1, 0.0], FLAT, 0.5),
        foot([0.0, -0.1, 0.0], FLAT, 0.5),
    ];
    let points = contact_points(&feet).unwrap();
    let before = generators(&points);
    let mut after = before.clone();
    let keep = hull_vertices(&points);
    assert_eq!(front_generators(&mut after, keep), 16);
    let order = [2, 3, 4, 5, 0, 1, 6, 7]
        .iter()
        .flat_map(|p| 4 * p..4 * p + 4);
    for (moved, g) in after.as_slice().iter().zip(order) {
        assert_eq!(*moved, before.as_slice()[g]);
    }
}
