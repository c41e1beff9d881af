//! The contact wrench cone of a stance, computed in the kernel: validated
//! contacts, the generators of their friction pyramids, and the cone's
//! H-representation `H w <= 0` (docs/MATH.md section 3).

pub mod cache;
pub mod contact;
mod error;
mod halfspaces;
mod incidence;
pub mod polar;
mod polish;
pub mod rectangle;
mod span;
mod wrench;

pub use cache::ConeCache;
pub use contact::{
    check_contact_field, check_contact_fields, contact_points, generators, Contact, ContactPoints,
    Generators, Orientation, MAX_GENERATORS, MAX_POINTS,
};
pub use error::ConeError;
pub use halfspaces::{half_spaces_bytes, HalfSpaces};
pub use incidence::INCIDENCE_WORDS;
pub use polar::{cone_facets, cone_workspace_bytes, ConeWorkspace};
pub use rectangle::rectangle_cone;
pub use wrench::{check_contacts, wrench_cone};
