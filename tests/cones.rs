//! Contact wrench cones computed by the kernel from contacts.

use croc_kernel::cone::{wrench_cone, ConeWorkspace, Contact, HalfSpaces, Orientation};

const FOOT: (f64, f64) = (0.2172, 0.138);

fn foot(center: [f64; 3]) -> Contact<'static, f64> {
    Contact::Rectangle {
        center,
        orientation: Orientation::Normal([0.0, 0.0, 1.0]),
        length: FOOT.0,
        width: FOOT.1,
        mu: 0.5,
    }
}

fn facets(contacts: &[Contact<'_, f64>]) -> Box<HalfSpaces<f64, 1024>> {
    let mut ws: Box<ConeWorkspace<f64, 4096>> = Box::default();
    let mut out: Box<HalfSpaces<f64, 1024>> = Box::default();
    wrench_cone(contacts, &mut ws, &mut out).unwrap();
    out
}

#[test]
fn reference_facet_counts() {
    let one = facets(&[foot([0.0, 0.0, 0.0])]);
    let side = facets(&[foot([0.0, 0.1, 0.0]), foot([0.0, -0.1, 0.0])]);
    let offset = facets(&[foot([0.3, 0.1, 0.0]), foot([0.0, -0.1, 0.0])]);
    eprintln!(
        "one {} side {} offset {}",
        one.facets, side.facets, offset.facets
    );
    assert_eq!(one.facets, 16);
    assert_eq!(side.facets, 16);
    assert_eq!(offset.facets, 38);
}
