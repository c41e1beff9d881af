//! The cones of the phases given by contacts: the contacts read from C,
//! their wrench cones computed into the solver, and a bad contact named by
//! its path in the C problem. Without the `contacts` feature, a library
//! that takes cone rows only: no double description is linked, and a
//! phase given by contacts is refused.

#[cfg(feature = "contacts")]
pub(crate) use computed::Cones;
#[cfg(not(feature = "contacts"))]
pub(crate) use refused::Cones;

#[cfg(feature = "contacts")]
mod computed {

    use croc_kernel::cone::{
        check_contact_field, check_contacts, wrench_cone, ConeError, ConeWorkspace, Contact,
        HalfSpaces, Orientation,
    };
    use croc_kernel::problem::{Support, WrenchCone};
    use croc_kernel::Real;

    use crate::error::{info, Name};
    use crate::limits::{
        CROC_MAX_CONE_ROWS, CROC_MAX_CONTACTS, CROC_MAX_PHASES, CROC_MAX_RAYS, INCIDENCE_WORDS,
    };
    use crate::pointer::slice;
    use crate::{
        CrocContact, CrocError, CrocErrorInfo, CrocPhase, CROC_CONTACT_POINT,
        CROC_CONTACT_RECTANGLE, CROC_CONTACT_RECTANGLE_ROTATED, CROC_SUPPORT_CONTACTS,
    };

    /// The double description's workspace of this build.
    pub(crate) type Rays<F> = ConeWorkspace<F, CROC_MAX_RAYS, INCIDENCE_WORDS>;

    /// The cone storage of a solver: the double description's rays, each
    /// phase's rows and their zero right-hand sides.
    pub(crate) struct Cones<F> {
        rays: Rays<F>,
        cones: [HalfSpaces<F, CROC_MAX_CONE_ROWS>; CROC_MAX_PHASES],
        zeros: [F; CROC_MAX_CONE_ROWS],
    }

    impl<F: Real> Cones<F> {
        const EMPTY_CONE: HalfSpaces<F, CROC_MAX_CONE_ROWS> = HalfSpaces::new();
        pub(crate) const NEW: Self = Cones {
            rays: ConeWorkspace::new(),
            cones: [Self::EMPTY_CONE; CROC_MAX_PHASES],
            zeros: [F::ZERO; CROC_MAX_CONE_ROWS],
        };

        /// Checks the contacts of every phase given by contacts, as the
        /// cone computation does first, without computing a cone.
        ///
        /// # Safety
        /// The contact pointers of `phases` are null or valid for their
        /// counts.
        pub(crate) unsafe fn check(
            &mut self,
            phases: &[CrocPhase<F>],
        ) -> Result<(), CrocErrorInfo> {
            // Each contact's own fields first, every phase's, read from C
            // one at a time (about 320 instructions a contact on a
            // Cortex-M4F), then each phase's points (their pairwise
            // duplicate test). Within a phase the kinds come first, as
            // for a cone alone (`read_contacts`); across phases, a later
            // phase's bad field is found before an earlier one's
            // duplicate point.
            for (i, ph) in phases.iter().enumerate() {
                if ph.support != CROC_SUPPORT_CONTACTS {
                    continue;
                }
                // SAFETY: `ph.contacts` is null or valid for `ph.contact_count`
                // contacts, what `given` needs: this function's contract, which
                // `solve` has from its C caller's (every pointer of the problem
                // null or valid for its count).
                let given = unsafe { given(ph.contacts, ph.contact_count, i) }?;
                if !given.iter().all(|c| known_kind(c.kind)) {
                    return Err(info(CrocError::BadChoice, i, "contact.kind"));
                }
                for (k, c) in given.iter().enumerate() {
                    if let Some(c) = contact(c) {
                        check_contact_field(&c, k).map_err(|e| cone_error(i, &e))?;
                    }
                }
            }
            for (i, ph) in phases.iter().enumerate() {
                if ph.support != CROC_SUPPORT_CONTACTS {
                    continue;
                }
                // SAFETY: `ph.contacts` is null or valid for `ph.contact_count`
                // contacts, what `read_contacts` needs: this function's
                // contract, as above.
                let list = unsafe { read_contacts(ph.contacts, ph.contact_count, i) }?;
                let list = list.get(..ph.contact_count).unwrap_or(&[]);
                check_contacts(list, &mut self.rays).map_err(|e| cone_error(i, &e))?;
            }
            Ok(())
        }

        /// The cone of every phase given by contacts.
        ///
        /// # Safety
        /// The contact pointers of `phases` are null or valid for their
        /// counts.
        pub(crate) unsafe fn compute(
            &mut self,
            phases: &[CrocPhase<F>],
        ) -> Result<(), CrocErrorInfo> {
            for (i, (ph, cone)) in phases.iter().zip(self.cones.iter_mut()).enumerate() {
                if ph.support != CROC_SUPPORT_CONTACTS {
                    continue;
                }
                // SAFETY: `ph.contacts` is null or valid for `ph.contact_count`
                // contacts, what `cone_into` needs: this function's contract,
                // which `solve` has from its C caller's.
                unsafe { cone_into(&mut self.rays, cone, ph.contacts, ph.contact_count, i) }?;
            }
            Ok(())
        }

        /// The cone of `count` contacts at `contacts` alone (`croc_cone_*`),
        /// computed into the first phase's storage: its rows.
        ///
        /// # Safety
        /// `contacts` is null or valid for `count` contacts.
        pub(crate) unsafe fn alone(
            &mut self,
            contacts: *const CrocContact<F>,
            count: usize,
        ) -> Result<&[[F; 6]], CrocErrorInfo> {
            let cone = self
                .cones
                .first_mut()
                .ok_or_else(|| info(CrocError::Cone, 0, "cone"))?;
            // SAFETY: `contacts` is null or valid for `count` contacts, what
            // `cone_into` needs: this function's contract, which `croc_cone_*`
            // has from its C caller's.
            unsafe { cone_into(&mut self.rays, cone, contacts, count, 0) }?;
            Ok(cone.rows())
        }

        /// The support of phase `i`, given by contacts: the cone
        /// [`Self::compute`] wrote.
        pub(crate) fn support(&self, i: usize) -> Result<Support<'_, F>, CrocErrorInfo> {
            let cone = self
                .cones
                .get(i)
                .ok_or_else(|| info(CrocError::Capacity, i, "phases"))?;
            Ok(Support::Contact(WrenchCone {
                h_rows: cone.rows(),
                h_rhs: self.zeros.get(..cone.rows().len()).unwrap_or(&[]),
            }))
        }
    }

    /// The `count` contacts at `contacts` (phase `phase`'s, for the errors'
    /// names) as the kernel's, in a list of [`CROC_MAX_CONTACTS`] of which
    /// the first `count` are filled: the count, the pointer and each
    /// contact's kind checked.
    ///
    /// # Safety
    /// `contacts` is null or valid for `count` contacts.
    unsafe fn read_contacts<F: Real>(
        contacts: *const CrocContact<F>,
        count: usize,
        phase: usize,
    ) -> Result<[Contact<'static, F>; CROC_MAX_CONTACTS], CrocErrorInfo> {
        // SAFETY: `contacts` is null or valid for `count` contacts, what
        // `given` needs: this function's contract, passed on.
        let given = unsafe { given(contacts, count, phase) }?;
        let mut list = [Contact::Point {
            position: [F::ZERO; 3],
            normal: [F::ZERO; 3],
            mu: F::ZERO,
        }; CROC_MAX_CONTACTS];
        for (slot, c) in list.iter_mut().zip(given) {
            *slot = contact(c).ok_or_else(|| info(CrocError::BadChoice, phase, "contact.kind"))?;
        }
        Ok(list)
    }

    /// The `count` contacts at `contacts` as C gave them (phase `phase`'s,
    /// for the errors' names): the count and the pointer checked.
    ///
    /// # Safety
    /// `contacts` is null or valid for `count` contacts.
    unsafe fn given<'c, F: Real>(
        contacts: *const CrocContact<F>,
        count: usize,
        phase: usize,
    ) -> Result<&'c [CrocContact<F>], CrocErrorInfo> {
        if count == 0 || count > CROC_MAX_CONTACTS {
            return Err(info(CrocError::BadCount, phase, "contacts"));
        }
        // SAFETY: `slice` needs a non-null `contacts` to point to `count` valid
        // contacts that outlive `'c`: the contract gives `count` valid ones,
        // which the C caller keeps for the whole call, the only span the slice
        // lives in (no entry point keeps it); `slice` itself refuses a null or
        // misaligned pointer.
        unsafe { slice(contacts, count) }
            .ok_or_else(|| info(CrocError::NullPointer, phase, "contacts"))
    }

    /// The cone of the `count` contacts at `contacts` (phase `phase`'s, for
    /// the errors' names) into `cone`.
    ///
    /// # Safety
    /// `contacts` is null or valid for `count` contacts.
    unsafe fn cone_into<F: Real>(
        rays: &mut Rays<F>,
        cone: &mut HalfSpaces<F, CROC_MAX_CONE_ROWS>,
        contacts: *const CrocContact<F>,
        count: usize,
        phase: usize,
    ) -> Result<(), CrocErrorInfo> {
        // SAFETY: `contacts` is null or valid for `count` contacts, what
        // `read_contacts` needs: this function's contract, passed on.
        let list = unsafe { read_contacts(contacts, count, phase) }?;
        let list = list.get(..count).unwrap_or(&[]);
        wrench_cone(list, rays, cone).map_err(|e| cone_error(phase, &e))
    }

    /// `what` for contact `contact` of phase `phase`: its path in the C
    /// problem, `phases[p].contacts[c]`, and the field at fault (`.mu`,
    /// `.normal`, `.position`, `.rotation`, `.size` for length or width; none
    /// when the kernel does not say which, as for a non-finite number).
    fn contact_info(code: CrocError, phase: usize, contact: usize, field: &str) -> CrocErrorInfo {
        // Written by hand, not with `core::fmt`: its machinery was most of
        // a bad contact's refusal (some 3,000 instructions on a Cortex-M4F).
        let mut name = Name::default();
        name.push(b"phases[");
        name.push(decimal(phase).digits());
        name.push(b"].contacts[");
        name.push(decimal(contact).digits());
        name.push(b"]");
        name.push(field.as_bytes());
        name.info(code, phase.saturating_mul(256).saturating_add(contact))
    }

    /// A number's decimal digits, most significant first, from `start`.
    struct Decimal {
        bytes: [u8; 20],
        start: usize,
    }

    impl Decimal {
        fn digits(&self) -> &[u8] {
            self.bytes.get(self.start..).unwrap_or(&[])
        }
    }

    fn decimal(mut n: usize) -> Decimal {
        let mut out = Decimal {
            bytes: [b'0'; 20],
            start: 20,
        };
        loop {
            out.start -= 1;
            if let Some(d) = out.bytes.get_mut(out.start) {
                *d = b'0' + (n % 10) as u8;
            }
            n /= 10;
            if n == 0 || out.start == 0 {
                return out;
            }
        }
    }

    fn cone_error(phase: usize, e: &ConeError) -> CrocErrorInfo {
        use CrocError as E;
        let bad = |contact, field| contact_info(E::BadContact, phase, contact, field);
        match *e {
            ConeError::NonFinite { contact } => contact_info(E::NonFinite, phase, contact, ""),
            ConeError::OutOfRange { contact, what, .. } => {
                let field = match what {
                    "mu" => ".mu",
                    "length" => ".length",
                    "width" => ".width",
                    "normal" => ".normal",
                    _ => ".position",
                };
                contact_info(E::OutOfRange, phase, contact, field)
            }
            ConeError::NoContact => info(E::BadCount, phase, "contacts"),
            ConeError::ZeroNormal { contact } => bad(contact, ".normal"),
            ConeError::NonPositiveFriction { contact } => bad(contact, ".mu"),
            ConeError::NonPositiveSize { contact, what } => match what {
                "length" => bad(contact, ".length"),
                _ => bad(contact, ".width"),
            },
            ConeError::NotARotation { contact } => bad(contact, ".rotation"),
            ConeError::DuplicatePoint { contact } => bad(contact, ".position"),
            ConeError::TooManyPoints { .. } => info(E::BadCount, phase, "contacts"),
            // The build's capacities: `index` is the rows the cone has
            // (more than `CROC_MAX_CONE_ROWS`), or for the rays the
            // capacity run past (`CROC_MAX_RAYS`: how many more the
            // double description would have held is not known).
            ConeError::TooManyFacets { needed, .. } => info(E::Capacity, needed, "cone_rows"),
            ConeError::TooManyRays { capacity } => info(E::Capacity, capacity, "rays"),
            _ => info(E::Cone, phase, "cone"),
        }
    }

    /// Whether `kind` is one [`contact`] reads.
    fn known_kind(kind: u32) -> bool {
        matches!(
            kind,
            CROC_CONTACT_POINT | CROC_CONTACT_RECTANGLE | CROC_CONTACT_RECTANGLE_ROTATED
        )
    }

    fn contact<F: Real>(c: &CrocContact<F>) -> Option<Contact<'static, F>> {
        Some(match c.kind {
            CROC_CONTACT_POINT => Contact::Point {
                position: c.position,
                normal: c.normal,
                mu: c.mu,
            },
            CROC_CONTACT_RECTANGLE | CROC_CONTACT_RECTANGLE_ROTATED => Contact::Rectangle {
                center: c.position,
                orientation: if c.kind == CROC_CONTACT_RECTANGLE {
                    Orientation::Normal(c.normal)
                } else {
                    Orientation::Rotation(c.rotation)
                },
                length: c.length,
                width: c.width,
                mu: c.mu,
            },
            _ => return None,
        })
    }

    #[cfg(test)]
    #[allow(clippy::indexing_slicing)]
    mod tests {
        use super::{cone_error, decimal, ConeError};

        #[test]
        fn a_contacts_name_spells_its_indices_in_decimal() {
            for (n, text) in [
                (0, "0"),
                (7, "7"),
                (10, "10"),
                (255, "255"),
                (1 << 31, "2147483648"),
            ] {
                assert_eq!(decimal(n).digits(), text.as_bytes());
            }
            #[cfg(target_pointer_width = "64")]
            assert_eq!(decimal(usize::MAX).digits(), b"18446744073709551615");
            let e = cone_error(12, &ConeError::NonPositiveFriction { contact: 3 });
            let expected = b"phases[12].contacts[3].mu";
            assert!(e.what.iter().zip(expected).all(|(c, b)| *c as u8 == *b));
            assert_eq!(e.what[expected.len()], 0);
            assert_eq!(e.index, 12 * 256 + 3);
            // Cut short, NUL-terminated, past 31 bytes.
            let e = cone_error(
                123_456_789,
                &ConeError::DuplicatePoint {
                    contact: 987_654_321,
                },
            );
            assert_eq!(e.what[31], 0);
            assert!(e.what[..31].iter().all(|c| *c != 0));
        }
    }
}

#[cfg(not(feature = "contacts"))]
mod refused {
    use core::marker::PhantomData;

    use croc_kernel::problem::Support;

    use crate::error::info;
    use crate::{CrocError, CrocErrorInfo, CrocPhase, CROC_SUPPORT_CONTACTS};

    /// No cone storage: a library built without the `contacts` feature.
    pub(crate) struct Cones<F>(PhantomData<F>);

    impl<F> Cones<F> {
        pub(crate) const NEW: Self = Cones(PhantomData);

        /// Refuses the first phase given by contacts (`"support"`).
        ///
        /// # Safety
        /// None needed; `unsafe` as the `contacts` build's.
        pub(crate) unsafe fn check(
            &mut self,
            phases: &[CrocPhase<F>],
        ) -> Result<(), CrocErrorInfo> {
            // SAFETY: this build's `compute` reads no pointer (it refuses the
            // first phase given by contacts); its `unsafe` only matches the
            // contacts build's signature.
            unsafe { self.compute(phases) }
        }

        /// Refuses the first phase given by contacts (`"support"`).
        ///
        /// # Safety
        /// None needed; `unsafe` as the `contacts` build's.
        pub(crate) unsafe fn compute(
            &mut self,
            phases: &[CrocPhase<F>],
        ) -> Result<(), CrocErrorInfo> {
            match phases
                .iter()
                .position(|p| p.support == CROC_SUPPORT_CONTACTS)
            {
                Some(i) => Err(self.refuse(i)),
                None => Ok(()),
            }
        }

        /// Refuses phase `i`.
        pub(crate) fn support(&self, i: usize) -> Result<Support<'_, F>, CrocErrorInfo> {
            Err(self.refuse(i))
        }

        fn refuse(&self, i: usize) -> CrocErrorInfo {
            info(CrocError::BadChoice, i, "support")
        }
    }
}
