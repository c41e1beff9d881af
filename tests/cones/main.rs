//! Contact wrench cones: the kernel's rows from contacts, point contacts
//! (equality pairs), and the cones against cdd in exact arithmetic. One
//! module per aspect.

mod cdd;
mod exact;
mod point_contacts;
mod rows;
