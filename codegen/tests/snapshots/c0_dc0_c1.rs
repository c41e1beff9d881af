/// Variant `c0_dc0_c1`: init_pos, init_vel, end_pos. Degree 3, free point `P2`, wrench degree 3.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct C0Dc0C1;
impl ::croc_kernel::CurveVariant for C0Dc0C1 {
    const INFO: ::croc_kernel::VariantInfo = ::croc_kernel::VariantInfo {
        name: "c0_dc0_c1",
        constraints: ::croc_kernel::ConstraintSet::EMPTY
            .with(::croc_kernel::Constraint::InitPos)
            .with(::croc_kernel::Constraint::InitVel)
            .with(::croc_kernel::Constraint::EndPos),
        degree: 3,
        free_index: 2,
        wrench_degree: 3,
    };
    /// Control points `P_i = alpha_i y + b_i` of the CoM curve (degree n, on [0, T]).
    ///
    /// Variant `c0_dc0_c1`, generated from `croc-kernel/curves.json` (`control_points`): 1 temporaries, 7 ops: 3 add/sub, 4 mul, 0 div, 0 neg.
    #[inline(never)]
    #[allow(non_snake_case, unused_parens, unused_variables, clippy::all)]
    fn control_points_into<F: ::croc_kernel::Real>(
        bc: &::croc_kernel::BoundaryConditions<F>,
        out: &mut ::croc_kernel::ControlPoints<F>,
    ) {
        let c0x = bc.c0[0];
        let c0y = bc.c0[1];
        let c0z = bc.c0[2];
        let dc0x = bc.dc0[0];
        let dc0y = bc.dc0[1];
        let dc0z = bc.dc0[2];
        let c1x = bc.c1[0];
        let c1y = bc.c1[1];
        let c1z = bc.c1[2];
        let T = bc.duration;
        let x0 = T * F::from_f64(0.3333333333333333f64);
        const {
            assert!(
                4 <= ::croc_kernel::MAX_CURVE_POINTS,
                "more points than the kernel's buffer holds"
            )
        };
        out.clear();
        out.push(::croc_kernel::AffinePoint {
            alpha: F::ZERO,
            b: [c0x, c0y, c0z],
        });
        out.push(::croc_kernel::AffinePoint {
            alpha: F::ZERO,
            b: [c0x + dc0x * x0, c0y + dc0y * x0, c0z + dc0z * x0],
        });
        out.push(::croc_kernel::AffinePoint {
            alpha: F::ONE,
            b: [F::ZERO, F::ZERO, F::ZERO],
        });
        out.push(::croc_kernel::AffinePoint {
            alpha: F::ZERO,
            b: [c1x, c1y, c1z],
        });
    }
    /// Bezier control points `w_i = W_i y + s_i` of the wrench curve `w = [ddc; c x ddc + g x c]`.
    ///
    /// Variant `c0_dc0_c1`, generated from `croc-kernel/curves.json` (`wrench_points`): 43 temporaries, 154 ops: 57 add/sub, 78 mul, 1 div, 18 neg.
    #[inline(never)]
    #[allow(non_snake_case, unused_parens, unused_variables, clippy::all)]
    fn wrench_points_into<F: ::croc_kernel::Real>(
        bc: &::croc_kernel::BoundaryConditions<F>,
        g: &[F; 3],
        out: &mut ::croc_kernel::WrenchPoints<F>,
    ) {
        let c0x = bc.c0[0];
        let c0y = bc.c0[1];
        let c0z = bc.c0[2];
        let dc0x = bc.dc0[0];
        let dc0y = bc.dc0[1];
        let dc0z = bc.dc0[2];
        let c1x = bc.c1[0];
        let c1y = bc.c1[1];
        let c1z = bc.c1[2];
        let gx = g[0];
        let gy = g[1];
        let gz = g[2];
        let T = bc.duration;
        let p1x = c0x + dc0x * T * F::from_f64(0.3333333333333333f64);
        let p1y = c0y + dc0y * T * F::from_f64(0.3333333333333333f64);
        let p1z = c0z + dc0z * T * F::from_f64(0.3333333333333333f64);
        let x0 = F::ONE / (T * T);
        let x1 = F::from_f64(6f64) * x0;
        let x2 = c0z * x1;
        let x3 = c0y * x1;
        let x4 = c0x * x1;
        let x5 = p1z * x1;
        let x6 = -x5;
        let x7 = x2 + x6;
        let x8 = p1y * x1;
        let x9 = -x8;
        let x10 = x3 + x9;
        let x11 = p1x * x1;
        let x12 = -x11;
        let x13 = x12 + x4;
        let x14 = -x1;
        let x15 = gz + x6;
        let x16 = gy + x9;
        let x17 = gx + x12;
        let x18 = F::from_f64(12f64) * x0;
        let x19 = -x18;
        let x20 = c1z * x18;
        let x21 = c1y * x18;
        let x22 = c1x * x18;
        let x23 = p1x * x18;
        let x24 = p1y * x18;
        let x25 = p1z * x18;
        let x26 = F::from_f64(4f64) * x0;
        let x27 = F::from_f64(2f64) * x0;
        let x28 = c1x * x27;
        let x29 = c1y * x27;
        let x30 = c1z * x27;
        let x31 = c0y * x30 - c0z * x29;
        let x32 = c0x * x30 - c0z * x28;
        let x33 = c0x * x29 - c0y * x28;
        let x34 = c1z * x8;
        let x35 = c1y * x5;
        let x36 = c1z * x11;
        let x37 = c1x * x5;
        let x38 = c1y * x11;
        let x39 = c1x * x8;
        const {
            assert!(
                4 <= ::croc_kernel::MAX_WRENCH_POINTS,
                "more points than the kernel's buffer holds"
            )
        };
        out.clear();
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [x1, F::ZERO, F::ZERO],
                [F::ZERO, x1, F::ZERO],
                [F::ZERO, F::ZERO, x1],
                [F::ZERO, -x2, x3],
                [x2, F::ZERO, -x4],
                [-x3, x4, F::ZERO],
            ],
            ws: [
                x4 - x23,
                x3 - x24,
                x2 - x25,
                c0z * gy - c0y * gz - c0y * x25 + F::from_f64(12f64) * c0z * p1y * x0,
                c0x * gz + c0x * x25 - c0z * gx - c0z * x23,
                c0y * gx - c0x * gy - c0x * x24 + F::from_f64(12f64) * c0y * p1x * x0,
            ],
        });
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, x7, -x10],
                [-x7, F::ZERO, x13],
                [x10, -x13, F::ZERO],
            ],
            ws: [
                x12 + x28 + c0x * x26,
                x29 + x9 + c0y * x26,
                x30 + x6 + c0z * x26,
                x31 + gy * p1z - gz * p1y,
                -x32 + gz * p1x - gx * p1z,
                x33 + gx * p1y - gy * p1x,
            ],
        });
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [x14, F::ZERO, F::ZERO],
                [F::ZERO, x14, F::ZERO],
                [F::ZERO, F::ZERO, x14],
                [F::ZERO, -x15, x16],
                [x15, F::ZERO, -x17],
                [-x16, x17, F::ZERO],
            ],
            ws: [
                c0x * x27 + c1x * x26,
                c0y * x27 + c1y * x26,
                c0z * x27 + c1z * x26,
                x34 - x31 - x35,
                x32 + x37 - x36,
                x38 - x33 - x39,
            ],
        });
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [x19, F::ZERO, F::ZERO],
                [F::ZERO, x19, F::ZERO],
                [F::ZERO, F::ZERO, x19],
                [F::ZERO, x20, -x21],
                [-x20, F::ZERO, x22],
                [x21, -x22, F::ZERO],
            ],
            ws: [
                x11 + c1x * x1,
                x8 + c1y * x1,
                x5 + c1z * x1,
                x35 - x34 + c1z * gy - c1y * gz,
                x36 - x37 + c1x * gz - c1z * gx,
                x39 - x38 + c1y * gx - c1x * gy,
            ],
        });
    }
    /// Power-basis coefficients (in `s = t / T`) of the wrench curve: `w(s) = sum_k s^k (W_k y + s_k)`.
    ///
    /// Variant `c0_dc0_c1`, generated from `croc-kernel/curves.json` (`wrench_polynomial`): 53 temporaries, 269 ops: 99 add/sub, 150 mul, 1 div, 19 neg.
    #[inline(never)]
    #[allow(non_snake_case, unused_parens, unused_variables, clippy::all)]
    fn wrench_polynomial_into<F: ::croc_kernel::Real>(
        bc: &::croc_kernel::BoundaryConditions<F>,
        g: &[F; 3],
        out: &mut ::croc_kernel::WrenchPoints<F>,
    ) {
        let c0x = bc.c0[0];
        let c0y = bc.c0[1];
        let c0z = bc.c0[2];
        let dc0x = bc.dc0[0];
        let dc0y = bc.dc0[1];
        let dc0z = bc.dc0[2];
        let c1x = bc.c1[0];
        let c1y = bc.c1[1];
        let c1z = bc.c1[2];
        let gx = g[0];
        let gy = g[1];
        let gz = g[2];
        let T = bc.duration;
        let p1x = c0x + dc0x * T * F::from_f64(0.3333333333333333f64);
        let p1y = c0y + dc0y * T * F::from_f64(0.3333333333333333f64);
        let p1z = c0z + dc0z * T * F::from_f64(0.3333333333333333f64);
        let x0 = F::ONE / (T * T);
        let x1 = F::from_f64(6f64) * x0;
        let x2 = c0z * x1;
        let x3 = -x2;
        let x4 = c0y * x1;
        let x5 = c0x * x1;
        let x6 = -x5;
        let x7 = -x4;
        let x8 = F::from_f64(18f64) * x0;
        let x9 = -x8;
        let x10 = F::from_f64(36f64) * x0;
        let x11 = c0z * x10;
        let x12 = p1z * x8;
        let x13 = x11 - x12;
        let x14 = c0y * x10;
        let x15 = x14 - F::from_f64(18f64) * p1y * x0;
        let x16 = c0x * x10;
        let x17 = p1x * x8;
        let x18 = x16 - x17;
        let x19 = F::from_f64(3f64) * gz;
        let x20 = F::from_f64(54f64) * x0;
        let x21 = x19 + c0z * x20 - F::from_f64(54f64) * p1z * x0;
        let x22 = F::from_f64(3f64) * gy;
        let x23 = x22 + c0y * x20 - p1y * x20;
        let x24 = F::from_f64(3f64) * gx;
        let x25 = x24 + c0x * x20 - F::from_f64(54f64) * p1x * x0;
        let x26 = F::from_f64(24f64) * x0;
        let x27 = F::from_f64(12f64) * x0;
        let x28 = c1z * x27;
        let x29 = x19 + x28 + c0z * x26 - p1z * x10;
        let x30 = c1y * x27;
        let x31 = x22 + x30 + c0y * x26 - F::from_f64(36f64) * p1y * x0;
        let x32 = c1x * x27;
        let x33 = x24 + x32 + c0x * x26 - p1x * x10;
        let x34 = p1x * x27;
        let x35 = p1y * x27;
        let x36 = p1z * x27;
        let x37 = c0y * gz + c0y * x36 - c0z * gy - c0z * x35;
        let x38 = c0x * gz + c0x * x36 - c0z * gx - c0z * x34;
        let x39 = c0x * gy + c0x * x35 - c0y * gx - c0y * x34;
        let x40 = p1y * x8;
        let x41 = p1z * x22 - p1y * x19;
        let x42 = c0y * x19 + p1z * x14 - c0z * x22 - p1y * x11;
        let x43 = p1z * x24 - F::from_f64(3f64) * gz * p1x;
        let x44 = c0x * x19 + p1z * x16 - c0z * x24 - p1x * x11;
        let x45 = p1y * x24 - p1x * x22;
        let x46 = c0x * x22 + p1y * x16 - c0y * x24 - p1x * x14;
        let x47 = F::from_f64(6f64) * p1z;
        let x48 = c1z * x8;
        let x49 = p1z * x26;
        const {
            assert!(
                4 <= ::croc_kernel::MAX_WRENCH_POINTS,
                "more points than the kernel's buffer holds"
            )
        };
        out.clear();
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [x1, F::ZERO, F::ZERO],
                [F::ZERO, x1, F::ZERO],
                [F::ZERO, F::ZERO, x1],
                [F::ZERO, x3, x4],
                [x2, F::ZERO, x6],
                [x7, x5, F::ZERO],
            ],
            ws: [x5 - x34, x4 - x35, x2 - x36, -x37, x38, -x39],
        });
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [x9, F::ZERO, F::ZERO],
                [F::ZERO, x9, F::ZERO],
                [F::ZERO, F::ZERO, x9],
                [F::ZERO, x13, -x15],
                [-x13, F::ZERO, x18],
                [x15, -x18, F::ZERO],
            ],
            ws: [
                x17 + x6 + c1x * x1,
                x40 + x7 + c1y * x1,
                x12 + x3 + c1z * x1,
                x41 + x42 + c1z * x4 - c1y * x2,
                -x43 - x44 - c1z * x5 + F::from_f64(6f64) * c0z * c1x * x0,
                x45 + x46 + c1y * x5 - c1x * x4,
            ],
        });
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, -x21, x23],
                [x21, F::ZERO, -x25],
                [-x23, x25, F::ZERO],
            ],
            ws: [
                F::ZERO,
                F::ZERO,
                F::ZERO,
                -x42 - c0y * x48 - c1y * x12 - gy * x47 + F::from_f64(6f64) * gz * p1y
                    + F::from_f64(18f64) * c0z * c1y * x0
                    + F::from_f64(18f64) * c1z * p1y * x0,
                x44 + c0x * x48 + c1x * x12 + gx * x47 - c1z * x17
                    - F::from_f64(6f64) * gz * p1x - c0z * c1x * x8,
                -x46 - c1x * x40 - F::from_f64(6f64) * gx * p1y
                    + F::from_f64(6f64) * gy * p1x - c0x * c1y * x8
                    + F::from_f64(18f64) * c0y * c1x * x0
                    + F::from_f64(18f64) * c1y * p1x * x0,
            ],
        });
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, x29, -x31],
                [-x29, F::ZERO, x33],
                [x31, -x33, F::ZERO],
            ],
            ws: [
                F::ZERO,
                F::ZERO,
                F::ZERO,
                x37 + x41 + c0y * x28 + c1y * x49 + c1z * gy - c0z * x30 - c1y * gz
                    - c1z * p1y * x26,
                -x38 - x43 + c1x * gz - c0x * x28 - c1x * x49 - c1z * gx
                    + F::from_f64(12f64) * c0z * c1x * x0
                    + F::from_f64(24f64) * c1z * p1x * x0,
                x39 + x45 + c0x * x30 + c1y * gx - c0y * x32 - c1x * gy + c1x * p1y * x26
                    - c1y * p1x * x26,
            ],
        });
    }
    /// Power-basis coefficients (in `s = t / T`) of `c`, `dc/dt` and `d2c/dt2`.
    ///
    /// Variant `c0_dc0_c1`, generated from `croc-kernel/curves.json` (`curve_polynomial`): 21 temporaries, 111 ops: 36 add/sub, 59 mul, 2 div, 14 neg.
    #[inline(never)]
    #[allow(non_snake_case, unused_parens, unused_variables, clippy::all)]
    fn curve_polynomial_into<F: ::croc_kernel::Real>(
        bc: &::croc_kernel::BoundaryConditions<F>,
        out: &mut ::croc_kernel::CurvePolynomial<F>,
    ) {
        let c0x = bc.c0[0];
        let c0y = bc.c0[1];
        let c0z = bc.c0[2];
        let dc0x = bc.dc0[0];
        let dc0y = bc.dc0[1];
        let dc0z = bc.dc0[2];
        let c1x = bc.c1[0];
        let c1y = bc.c1[1];
        let c1z = bc.c1[2];
        let T = bc.duration;
        let p1x = c0x + dc0x * T * F::from_f64(0.3333333333333333f64);
        let p1y = c0y + dc0y * T * F::from_f64(0.3333333333333333f64);
        let p1z = c0z + dc0z * T * F::from_f64(0.3333333333333333f64);
        let x0 = F::from_f64(3f64) * c0x;
        let x1 = F::from_f64(3f64) * c0y;
        let x2 = F::from_f64(3f64) * c0z;
        let x3 = F::ONE / T;
        let x4 = F::from_f64(6f64) * x3;
        let x5 = F::from_f64(9f64) * x3;
        let x6 = x0 * x3;
        let x7 = x1 * x3;
        let x8 = x2 * x3;
        let x9 = F::from_f64(12f64) * x3;
        let x10 = F::from_f64(3f64) * x3;
        let x11 = F::ONE / (T * T);
        let x12 = F::from_f64(6f64) * x11;
        let x13 = F::from_f64(18f64) * x11;
        let x14 = c0x * x12;
        let x15 = F::from_f64(12f64) * x11;
        let x16 = c0y * x12;
        let x17 = c0z * x12;
        const {
            assert!(
                4 <= ::croc_kernel::MAX_CURVE_POINTS,
                "more points than the kernel's buffer holds"
            )
        };
        out.position.clear();
        out.position
            .push(::croc_kernel::AffinePoint {
                alpha: F::ZERO,
                b: [c0x, c0y, c0z],
            });
        out.position
            .push(::croc_kernel::AffinePoint {
                alpha: F::ZERO,
                b: [
                    -x0 + F::from_f64(3f64) * p1x,
                    -x1 + F::from_f64(3f64) * p1y,
                    -x2 + F::from_f64(3f64) * p1z,
                ],
            });
        out.position
            .push(::croc_kernel::AffinePoint {
                alpha: F::from_f64(3f64),
                b: [
                    x0 - F::from_f64(6f64) * p1x,
                    x1 - F::from_f64(6f64) * p1y,
                    x2 - F::from_f64(6f64) * p1z,
                ],
            });
        out.position
            .push(::croc_kernel::AffinePoint {
                alpha: F::from_f64(-3f64),
                b: [
                    c1x - c0x + F::from_f64(3f64) * p1x,
                    c1y - c0y + F::from_f64(3f64) * p1y,
                    c1z - c0z + F::from_f64(3f64) * p1z,
                ],
            });
        const {
            assert!(
                3 <= ::croc_kernel::MAX_CURVE_POINTS,
                "more points than the kernel's buffer holds"
            )
        };
        out.velocity.clear();
        out.velocity
            .push(::croc_kernel::AffinePoint {
                alpha: F::ZERO,
                b: [
                    -x6 + F::from_f64(3f64) * p1x * x3,
                    -x7 + F::from_f64(3f64) * p1y * x3,
                    -x8 + F::from_f64(3f64) * p1z * x3,
                ],
            });
        out.velocity
            .push(::croc_kernel::AffinePoint {
                alpha: x4,
                b: [c0x * x4 - p1x * x9, c0y * x4 - p1y * x9, c0z * x4 - p1z * x9],
            });
        out.velocity
            .push(::croc_kernel::AffinePoint {
                alpha: -x5,
                b: [
                    -x6 + c1x * x10 + p1x * x5,
                    -x7 + c1y * x10 + p1y * x5,
                    -x8 + c1z * x10 + p1z * x5,
                ],
            });
        const {
            assert!(
                2 <= ::croc_kernel::MAX_CURVE_POINTS,
                "more points than the kernel's buffer holds"
            )
        };
        out.acceleration.clear();
        out.acceleration
            .push(::croc_kernel::AffinePoint {
                alpha: x12,
                b: [x14 - p1x * x15, x16 - p1y * x15, x17 - p1z * x15],
            });
        out.acceleration
            .push(::croc_kernel::AffinePoint {
                alpha: -x13,
                b: [
                    -x14 + c1x * x12 + p1x * x13,
                    -x16 + c1y * x12 + p1y * x13,
                    -x17 + c1z * x12 + p1z * x13,
                ],
            });
    }
    /// Exact `integral_0^T |ddc|^2 dt = y^T Q y + q^T y + r`.
    ///
    /// Variant `c0_dc0_c1`, generated from `croc-kernel/curves.json` (`acceleration_cost`): 12 temporaries, 88 ops: 17 add/sub, 54 mul, 14 div, 3 neg.
    #[inline(never)]
    #[allow(non_snake_case, unused_parens, unused_variables, clippy::all)]
    fn acceleration_cost<F: ::croc_kernel::Real>(
        bc: &::croc_kernel::BoundaryConditions<F>,
    ) -> ::croc_kernel::QuadraticCost<F> {
        let c0x = bc.c0[0];
        let c0y = bc.c0[1];
        let c0z = bc.c0[2];
        let dc0x = bc.dc0[0];
        let dc0y = bc.dc0[1];
        let dc0z = bc.dc0[2];
        let c1x = bc.c1[0];
        let c1y = bc.c1[1];
        let c1z = bc.c1[2];
        let T = bc.duration;
        let p1x = c0x + dc0x * T * F::from_f64(0.3333333333333333f64);
        let p1y = c0y + dc0y * T * F::from_f64(0.3333333333333333f64);
        let p1z = c0z + dc0z * T * F::from_f64(0.3333333333333333f64);
        let d0x = F::from_f64(-12f64) * p1x / (T * T)
            + F::from_f64(6f64) * c0x / (T * T);
        let d0y = F::from_f64(-12f64) * p1y / (T * T)
            + F::from_f64(6f64) * c0y / (T * T);
        let d0z = F::from_f64(-12f64) * p1z / (T * T)
            + F::from_f64(6f64) * c0z / (T * T);
        let d1x = F::from_f64(6f64) * c1x / (T * T) + F::from_f64(6f64) * p1x / (T * T);
        let d1y = F::from_f64(6f64) * c1y / (T * T) + F::from_f64(6f64) * p1y / (T * T);
        let d1z = F::from_f64(6f64) * c1z / (T * T) + F::from_f64(6f64) * p1z / (T * T);
        let x0 = F::from_f64(36f64) / (T * T * T);
        let x1 = F::from_f64(6f64) / T;
        let x2 = T * F::from_f64(0.3333333333333333f64);
        ::croc_kernel::QuadraticCost {
            q_matrix: [
                [x0, F::ZERO, F::ZERO],
                [F::ZERO, x0, F::ZERO],
                [F::ZERO, F::ZERO, x0],
            ],
            q_vector: [-d1x * x1, -d1y * x1, -d1z * x1],
            r: x2 * d0x * d0x + x2 * d0y * d0y + x2 * d0z * d0z + x2 * d1x * d1x
                + x2 * d1y * d1y + x2 * d1z * d1z + d0x * d1x * x2 + d0y * d1y * x2
                + d0z * d1z * x2,
        }
    }
}
