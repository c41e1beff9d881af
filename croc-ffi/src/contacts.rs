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
    use core::ffi::c_char;

    use croc_kernel::cone::{
        check_contacts, wrench_cone, ConeError, ConeWorkspace, Contact, HalfSpaces, Orientation,
    };
    use croc_kernel::problem::{Support, WrenchCone};
    use croc_kernel::Real;

    use crate::error::info;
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
            for (i, ph) in phases.iter().enumerate() {
                if ph.support != CROC_SUPPORT_CONTACTS {
                    continue;
                }
                // SAFETY: as documented.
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
                // SAFETY: as documented.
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
                .ok_or(info(CrocError::Cone, 0, "cone"))?;
            // SAFETY: as documented.
            unsafe { cone_into(&mut self.rays, cone, contacts, count, 0) }?;
            Ok(cone.rows())
        }

        /// The support of phase `i`, given by contacts: the cone
        /// [`Self::compute`] wrote.
        pub(crate) fn support(&self, i: usize) -> Result<Support<'_, F>, CrocErrorInfo> {
            let cone = self
                .cones
                .get(i)
                .ok_or(info(CrocError::Capacity, i, "phases"))?;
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
        if count == 0 || count > CROC_MAX_CONTACTS {
            return Err(info(CrocError::BadCount, phase, "contacts"));
        }
        // SAFETY: as documented.
        let given = unsafe { slice(contacts, count) }.ok_or(info(
            CrocError::NullPointer,
            phase,
            "contacts",
        ))?;
        let mut list = [Contact::Point {
            position: [F::ZERO; 3],
            normal: [F::ZERO; 3],
            mu: F::ZERO,
        }; CROC_MAX_CONTACTS];
        for (slot, c) in list.iter_mut().zip(given) {
            *slot = contact(c).ok_or(info(CrocError::BadChoice, phase, "contact.kind"))?;
        }
        Ok(list)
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
        // SAFETY: as documented.
        let list = unsafe { read_contacts(contacts, count, phase) }?;
        let list = list.get(..count).unwrap_or(&[]);
        wrench_cone(list, rays, cone).map_err(|e| cone_error(phase, &e))
    }

    /// `what` for contact `contact` of phase `phase`: its path in the C
    /// problem, `phases[p].contacts[c]`, and the field at fault (`.mu`,
    /// `.normal`, `.position`, `.rotation`, `.size` for length or width; none
    /// when the kernel does not say which, as for a non-finite number).
    fn contact_info(code: CrocError, phase: usize, contact: usize, field: &str) -> CrocErrorInfo {
        /// The `what` buffer as a `fmt::Write` (a name too long is cut short).
        struct Name {
            bytes: [c_char; 32],
            len: usize,
        }
        impl core::fmt::Write for Name {
            fn write_str(&mut self, s: &str) -> core::fmt::Result {
                for b in s.bytes() {
                    // The last byte stays 0.
                    if let Some(slot) = self.bytes.get_mut(self.len).filter(|_| self.len < 31) {
                        *slot = b as c_char;
                        self.len += 1;
                    }
                }
                Ok(())
            }
        }
        let mut name = Name {
            bytes: [0; 32],
            len: 0,
        };
        let _ = core::fmt::write(
            &mut name,
            format_args!("phases[{phase}].contacts[{contact}]{field}"),
        );
        CrocErrorInfo {
            code,
            index: u32::try_from(phase.saturating_mul(256).saturating_add(contact))
                .unwrap_or(u32::MAX),
            what: name.bytes,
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
            // SAFETY: none needed.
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
