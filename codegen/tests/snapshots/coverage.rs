/// Highest curve degree among the generated variants.
pub const MAX_DEGREE: usize = 2;
/// Highest wrench-curve degree among the generated variants.
pub const MAX_WRENCH_DEGREE: usize = 2;
/// Variant `c0`: init_pos. Degree 1, free point the end point, wrench degree 1.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct C0;
impl ::croc_kernel::CurveVariant for C0 {
    const INFO: ::croc_kernel::VariantInfo = ::croc_kernel::VariantInfo {
        name: "c0",
        constraints: ::croc_kernel::ConstraintSet::EMPTY
            .with(::croc_kernel::Constraint::InitPos),
        degree: 1,
        free_index: 1,
        wrench_degree: 1,
    };
    /// Control points `P_i = alpha_i y + b_i` of the CoM curve (degree n, on [0, T]).
    ///
    /// Variant `c0`, generated from `croc-kernel/curves.json` (`control_points`): 3 temporaries, 25 ops: 9 add/sub, 10 mul, 4 div, 2 neg.
    #[inline(never)]
    #[allow(non_snake_case, unused_parens, unused_variables, clippy::all)]
    fn control_points_into<F: ::croc_kernel::Real>(
        bc: &::croc_kernel::BoundaryConditions<F>,
        out: &mut ::croc_kernel::ControlPoints<F>,
    ) {
        let c0x = bc.c0[0];
        let c0y = bc.c0[1];
        let c0z = bc.c0[2];
        let T = bc.duration;
        let x0 = -(T + c0x) * T * T * T * F::from_f64(0.14285714285714285f64)
            - c0y / (c0z * T);
        let x1 = F::ONE / (T * T) - F::from_f64(0.6f64) + x0 * (c0x - (c0y - c0z));
        let x2 = (x1 + T) * (x1 + T) - F::ONE / T + F::ONE / (c0x * c0x * c0x);
        const {
            assert!(
                2 <= ::croc_kernel::MAX_CURVE_POINTS,
                "more points than the kernel's buffer holds"
            )
        };
        out.clear();
        out.push(::croc_kernel::AffinePoint {
            alpha: F::ZERO,
            b: [x0, x1, x2],
        });
        out.push(::croc_kernel::AffinePoint {
            alpha: F::ONE,
            b: [-x2, F::ZERO, F::from_f64(-0.5f64)],
        });
    }
    /// Bezier control points `w_i = W_i y + s_i` of the wrench curve `w = [ddc; c x ddc + g x c]`.
    ///
    /// Variant `c0`, generated from `croc-kernel/curves.json` (`wrench_points`): 0 temporaries, 12 ops: 3 add/sub, 6 mul, 0 div, 3 neg.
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
        let gx = g[0];
        let gy = g[1];
        let gz = g[2];
        const {
            assert!(
                2 <= ::croc_kernel::MAX_WRENCH_POINTS,
                "more points than the kernel's buffer holds"
            )
        };
        out.clear();
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
            ],
            ws: [
                F::ZERO,
                F::ZERO,
                F::ZERO,
                c0z * gy - c0y * gz,
                c0x * gz - c0z * gx,
                c0y * gx - c0x * gy,
            ],
        });
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, -gz, gy],
                [gz, F::ZERO, -gx],
                [-gy, gx, F::ZERO],
            ],
            ws: [F::ZERO, F::ZERO, F::ZERO, F::ZERO, F::ZERO, F::ZERO],
        });
    }
    /// Power-basis coefficients (in `s = t / T`) of the wrench curve: `w(s) = sum_k s^k (W_k y + s_k)`.
    ///
    /// Variant `c0`, generated from `croc-kernel/curves.json` (`wrench_polynomial`): 3 temporaries, 15 ops: 3 add/sub, 6 mul, 0 div, 6 neg.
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
        let gx = g[0];
        let gy = g[1];
        let gz = g[2];
        let x0 = c0y * gz - c0z * gy;
        let x1 = c0x * gz - c0z * gx;
        let x2 = c0x * gy - c0y * gx;
        const {
            assert!(
                2 <= ::croc_kernel::MAX_WRENCH_POINTS,
                "more points than the kernel's buffer holds"
            )
        };
        out.clear();
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
            ],
            ws: [F::ZERO, F::ZERO, F::ZERO, -x0, x1, -x2],
        });
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, -gz, gy],
                [gz, F::ZERO, -gx],
                [-gy, gx, F::ZERO],
            ],
            ws: [F::ZERO, F::ZERO, F::ZERO, x0, -x1, x2],
        });
    }
    /// Power-basis coefficients (in `s = t / T`) of `c`, `dc/dt` and `d2c/dt2`.
    ///
    /// Variant `c0`, generated from `croc-kernel/curves.json` (`curve_polynomial`): 1 temporaries, 10 ops: 0 add/sub, 3 mul, 1 div, 6 neg.
    #[inline(never)]
    #[allow(non_snake_case, unused_parens, unused_variables, clippy::all)]
    fn curve_polynomial_into<F: ::croc_kernel::Real>(
        bc: &::croc_kernel::BoundaryConditions<F>,
        out: &mut ::croc_kernel::CurvePolynomial<F>,
    ) {
        let c0x = bc.c0[0];
        let c0y = bc.c0[1];
        let c0z = bc.c0[2];
        let T = bc.duration;
        let x0 = F::ONE / T;
        const {
            assert!(
                2 <= ::croc_kernel::MAX_CURVE_POINTS,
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
                alpha: F::ONE,
                b: [-c0x, -c0y, -c0z],
            });
        const {
            assert!(
                1 <= ::croc_kernel::MAX_CURVE_POINTS,
                "more points than the kernel's buffer holds"
            )
        };
        out.velocity.clear();
        out.velocity
            .push(::croc_kernel::AffinePoint {
                alpha: x0,
                b: [-c0x * x0, -c0y * x0, -c0z * x0],
            });
        const {
            assert!(
                1 <= ::croc_kernel::MAX_CURVE_POINTS,
                "more points than the kernel's buffer holds"
            )
        };
        out.acceleration.clear();
        out.acceleration
            .push(::croc_kernel::AffinePoint {
                alpha: F::ZERO,
                b: [F::ZERO, F::ZERO, F::ZERO],
            });
    }
    /// Exact `integral_0^T |ddc|^2 dt = y^T Q y + q^T y + r`.
    ///
    /// Variant `c0`, generated from `croc-kernel/curves.json` (`acceleration_cost`): 0 temporaries, 0 ops: 0 add/sub, 0 mul, 0 div, 0 neg.
    #[inline(never)]
    #[allow(non_snake_case, unused_parens, unused_variables, clippy::all)]
    fn acceleration_cost<F: ::croc_kernel::Real>(
        bc: &::croc_kernel::BoundaryConditions<F>,
    ) -> ::croc_kernel::QuadraticCost<F> {
        ::croc_kernel::QuadraticCost {
            q_matrix: [
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
            ],
            q_vector: [F::ZERO, F::ZERO, F::ZERO],
            r: F::ZERO,
        }
    }
}
/// Variant `c0_c1`: init_pos, end_pos. Degree 2, free point `P1`, wrench degree 2.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct C0C1;
impl ::croc_kernel::CurveVariant for C0C1 {
    const INFO: ::croc_kernel::VariantInfo = ::croc_kernel::VariantInfo {
        name: "c0_c1",
        constraints: ::croc_kernel::ConstraintSet::EMPTY
            .with(::croc_kernel::Constraint::InitPos)
            .with(::croc_kernel::Constraint::EndPos),
        degree: 2,
        free_index: 1,
        wrench_degree: 2,
    };
    /// Control points `P_i = alpha_i y + b_i` of the CoM curve (degree n, on [0, T]).
    ///
    /// Variant `c0_c1`, generated from `croc-kernel/curves.json` (`control_points`): 0 temporaries, 0 ops: 0 add/sub, 0 mul, 0 div, 0 neg.
    #[inline(never)]
    #[allow(non_snake_case, unused_parens, unused_variables, clippy::all)]
    fn control_points_into<F: ::croc_kernel::Real>(
        bc: &::croc_kernel::BoundaryConditions<F>,
        out: &mut ::croc_kernel::ControlPoints<F>,
    ) {
        let c0x = bc.c0[0];
        let c0y = bc.c0[1];
        let c0z = bc.c0[2];
        let c1x = bc.c1[0];
        let c1y = bc.c1[1];
        let c1z = bc.c1[2];
        const {
            assert!(
                3 <= ::croc_kernel::MAX_CURVE_POINTS,
                "more points than the kernel's buffer holds"
            )
        };
        out.clear();
        out.push(::croc_kernel::AffinePoint {
            alpha: F::ZERO,
            b: [c0x, c0y, c0z],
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
    /// Variant `c0_c1`, generated from `croc-kernel/curves.json` (`wrench_points`): 26 temporaries, 68 ops: 24 add/sub, 33 mul, 1 div, 10 neg.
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
        let c1x = bc.c1[0];
        let c1y = bc.c1[1];
        let c1z = bc.c1[2];
        let gx = g[0];
        let gy = g[1];
        let gz = g[2];
        let T = bc.duration;
        let x0 = F::ONE / (T * T);
        let x1 = F::from_f64(4f64) * x0;
        let x2 = -x1;
        let x3 = c0z * x1;
        let x4 = c0y * x1;
        let x5 = c0x * x1;
        let x6 = F::from_f64(2f64) * x0;
        let x7 = c0z * x6;
        let x8 = c1z * x6;
        let x9 = x7 + x8;
        let x10 = x9 - gz;
        let x11 = c0y * x6;
        let x12 = c1y * x6;
        let x13 = x11 + x12;
        let x14 = x13 - gy;
        let x15 = c0x * x6 + c1x * x6;
        let x16 = x15 - gx;
        let x17 = c1z * x1;
        let x18 = c1y * x1;
        let x19 = c1x * x1;
        let x20 = c0y * x8;
        let x21 = c1y * x7;
        let x22 = c0x * x8;
        let x23 = c1x * x7;
        let x24 = c0x * x12;
        let x25 = c1x * x11;
        const {
            assert!(
                3 <= ::croc_kernel::MAX_WRENCH_POINTS,
                "more points than the kernel's buffer holds"
            )
        };
        out.clear();
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [x2, F::ZERO, F::ZERO],
                [F::ZERO, x2, F::ZERO],
                [F::ZERO, F::ZERO, x2],
                [F::ZERO, x3, -x4],
                [-x3, F::ZERO, x5],
                [x4, -x5, F::ZERO],
            ],
            ws: [
                x15,
                x13,
                x9,
                x20 - x21 + c0z * gy - c0y * gz,
                x23 - x22 + c0x * gz - c0z * gx,
                x24 - x25 + c0y * gx - c0x * gy,
            ],
        });
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [x2, F::ZERO, F::ZERO],
                [F::ZERO, x2, F::ZERO],
                [F::ZERO, F::ZERO, x2],
                [F::ZERO, x10, -x14],
                [-x10, F::ZERO, x16],
                [x14, -x16, F::ZERO],
            ],
            ws: [x15, x13, x9, F::ZERO, F::ZERO, F::ZERO],
        });
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [x2, F::ZERO, F::ZERO],
                [F::ZERO, x2, F::ZERO],
                [F::ZERO, F::ZERO, x2],
                [F::ZERO, x17, -x18],
                [-x17, F::ZERO, x19],
                [x18, -x19, F::ZERO],
            ],
            ws: [
                x15,
                x13,
                x9,
                x21 - x20 + c1z * gy - c1y * gz,
                x22 - x23 + c1x * gz - c1z * gx,
                x25 - x24 + c1y * gx - c1x * gy,
            ],
        });
    }
    /// Power-basis coefficients (in `s = t / T`) of the wrench curve: `w(s) = sum_k s^k (W_k y + s_k)`.
    ///
    /// Variant `c0_c1`, generated from `croc-kernel/curves.json` (`wrench_polynomial`): 19 temporaries, 106 ops: 33 add/sub, 57 mul, 1 div, 15 neg.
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
        let c1x = bc.c1[0];
        let c1y = bc.c1[1];
        let c1z = bc.c1[2];
        let gx = g[0];
        let gy = g[1];
        let gz = g[2];
        let T = bc.duration;
        let x0 = F::ONE / (T * T);
        let x1 = F::from_f64(4f64) * x0;
        let x2 = -x1;
        let x3 = c0z * x1;
        let x4 = c0y * x1;
        let x5 = c0x * x1;
        let x6 = F::from_f64(2f64) * gz;
        let x7 = x3 + x6 - F::from_f64(4f64) * c1z * x0;
        let x8 = F::from_f64(2f64) * gy;
        let x9 = x4 + x8 - c1y * x1;
        let x10 = F::from_f64(2f64) * gx;
        let x11 = x10 + x5 - F::from_f64(4f64) * c1x * x0;
        let x12 = F::from_f64(2f64) * x0;
        let x13 = c0x * x12;
        let x14 = c1x * x12;
        let x15 = c1y * x12;
        let x16 = c0y * gz - c0z * gy;
        let x17 = c0x * gz - c0z * gx;
        let x18 = c0x * gy - c0y * gx;
        const {
            assert!(
                3 <= ::croc_kernel::MAX_WRENCH_POINTS,
                "more points than the kernel's buffer holds"
            )
        };
        out.clear();
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [x2, F::ZERO, F::ZERO],
                [F::ZERO, x2, F::ZERO],
                [F::ZERO, F::ZERO, x2],
                [F::ZERO, x3, -x4],
                [-x3, F::ZERO, x5],
                [x4, -x5, F::ZERO],
            ],
            ws: [
                x13 + x14,
                x15 + c0y * x12,
                c0z * x12 + c1z * x12,
                -x16 - c0z * x15 + F::from_f64(2f64) * c0y * c1z * x0,
                x17 + c0z * x14 - c1z * x13,
                -x18 - c0y * x14 + F::from_f64(2f64) * c0x * c1y * x0,
            ],
        });
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, -x7, x9],
                [x7, F::ZERO, -x11],
                [-x9, x11, F::ZERO],
            ],
            ws: [
                F::ZERO,
                F::ZERO,
                F::ZERO,
                c0y * x6 + c1y * x3 - c0z * x8 - c1z * x4,
                -c0x * x6 - c1x * x3 + F::from_f64(2f64) * c0z * gx
                    + F::from_f64(4f64) * c0x * c1z * x0,
                c0x * x8 + c1x * x4 - c0y * x10 - c1y * x5,
            ],
        });
        out.push(::croc_kernel::AffineWrench {
            wy: [
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, F::ZERO, F::ZERO],
                [F::ZERO, x6, -x8],
                [-x6, F::ZERO, x10],
                [x8, -x10, F::ZERO],
            ],
            ws: [
                F::ZERO,
                F::ZERO,
                F::ZERO,
                -x16 + c1z * gy - c1y * gz,
                x17 + c1x * gz - c1z * gx,
                -x18 + c1y * gx - c1x * gy,
            ],
        });
    }
    /// Power-basis coefficients (in `s = t / T`) of `c`, `dc/dt` and `d2c/dt2`.
    ///
    /// Variant `c0_c1`, generated from `croc-kernel/curves.json` (`curve_polynomial`): 10 temporaries, 37 ops: 9 add/sub, 20 mul, 2 div, 6 neg.
    #[inline(never)]
    #[allow(non_snake_case, unused_parens, unused_variables, clippy::all)]
    fn curve_polynomial_into<F: ::croc_kernel::Real>(
        bc: &::croc_kernel::BoundaryConditions<F>,
        out: &mut ::croc_kernel::CurvePolynomial<F>,
    ) {
        let c0x = bc.c0[0];
        let c0y = bc.c0[1];
        let c0z = bc.c0[2];
        let c1x = bc.c1[0];
        let c1y = bc.c1[1];
        let c1z = bc.c1[2];
        let T = bc.duration;
        let x0 = F::from_f64(2f64) * c0x;
        let x1 = F::from_f64(2f64) * c0y;
        let x2 = F::from_f64(2f64) * c0z;
        let x3 = F::ONE / T;
        let x4 = F::from_f64(2f64) * x3;
        let x5 = x0 * x3;
        let x6 = x1 * x3;
        let x7 = x2 * x3;
        let x8 = F::ONE / (T * T);
        let x9 = F::from_f64(2f64) * x8;
        const {
            assert!(
                3 <= ::croc_kernel::MAX_CURVE_POINTS,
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
                alpha: F::from_f64(2f64),
                b: [-x0, -x1, -x2],
            });
        out.position
            .push(::croc_kernel::AffinePoint {
                alpha: F::from_f64(-2f64),
                b: [c0x + c1x, c0y + c1y, c0z + c1z],
            });
        const {
            assert!(
                2 <= ::croc_kernel::MAX_CURVE_POINTS,
                "more points than the kernel's buffer holds"
            )
        };
        out.velocity.clear();
        out.velocity
            .push(::croc_kernel::AffinePoint {
                alpha: x4,
                b: [-x5, -x6, -x7],
            });
        out.velocity
            .push(::croc_kernel::AffinePoint {
                alpha: F::from_f64(-4f64) * x3,
                b: [x5 + c1x * x4, x6 + c1y * x4, x7 + c1z * x4],
            });
        const {
            assert!(
                1 <= ::croc_kernel::MAX_CURVE_POINTS,
                "more points than the kernel's buffer holds"
            )
        };
        out.acceleration.clear();
        out.acceleration
            .push(::croc_kernel::AffinePoint {
                alpha: F::from_f64(-4f64) * x8,
                b: [c1x * x9 + x0 * x8, c1y * x9 + x1 * x8, c1z * x9 + x2 * x8],
            });
    }
    /// Exact `integral_0^T |ddc|^2 dt = y^T Q y + q^T y + r`.
    ///
    /// Variant `c0_c1`, generated from `croc-kernel/curves.json` (`acceleration_cost`): 5 temporaries, 39 ops: 5 add/sub, 23 mul, 8 div, 3 neg.
    #[inline(never)]
    #[allow(non_snake_case, unused_parens, unused_variables, clippy::all)]
    fn acceleration_cost<F: ::croc_kernel::Real>(
        bc: &::croc_kernel::BoundaryConditions<F>,
    ) -> ::croc_kernel::QuadraticCost<F> {
        let c0x = bc.c0[0];
        let c0y = bc.c0[1];
        let c0z = bc.c0[2];
        let c1x = bc.c1[0];
        let c1y = bc.c1[1];
        let c1z = bc.c1[2];
        let T = bc.duration;
        let d0x = F::from_f64(2f64) * c0x / (T * T) + F::from_f64(2f64) * c1x / (T * T);
        let d0y = F::from_f64(2f64) * c0y / (T * T) + F::from_f64(2f64) * c1y / (T * T);
        let d0z = F::from_f64(2f64) * c0z / (T * T) + F::from_f64(2f64) * c1z / (T * T);
        let x0 = F::from_f64(16f64) / (T * T * T);
        let x1 = F::from_f64(8f64) / T;
        ::croc_kernel::QuadraticCost {
            q_matrix: [
                [x0, F::ZERO, F::ZERO],
                [F::ZERO, x0, F::ZERO],
                [F::ZERO, F::ZERO, x0],
            ],
            q_vector: [-d0x * x1, -d0y * x1, -d0z * x1],
            r: T * d0x * d0x + T * d0y * d0y + T * d0z * d0z,
        }
    }
}
/// Every generated variant, for choosing one at run time.
///
///Derived with sympy 1.14.0 by derivation/derivate.py; generated by croc-codegen. Do not edit: regenerate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VariantId {
    ///The `c0` curve (see [`C0`]).
    C0,
    ///The `c0_c1` curve (see [`C0C1`]).
    C0C1,
}
impl VariantId {
    /// Every variant, in the order of the derivation's variant list.
    pub const ALL: [VariantId; 2] = [VariantId::C0, VariantId::C0C1];
    /// Name, constraints and degrees of this variant.
    pub const fn info(self) -> ::croc_kernel::VariantInfo {
        match self {
            VariantId::C0 => <C0 as ::croc_kernel::CurveVariant>::INFO,
            VariantId::C0C1 => <C0C1 as ::croc_kernel::CurveVariant>::INFO,
        }
    }
    ///Control points `P_i = alpha_i y + b_i` of the CoM curve (degree n, on [0, T]).
    #[inline]
    pub fn control_points_into<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
        out: &mut ::croc_kernel::ControlPoints<F>,
    ) {
        match self {
            VariantId::C0 => {
                <C0 as ::croc_kernel::CurveVariant>::control_points_into(bc, out)
            }
            VariantId::C0C1 => {
                <C0C1 as ::croc_kernel::CurveVariant>::control_points_into(bc, out)
            }
        }
    }
    /**Control points `P_i = alpha_i y + b_i` of the CoM curve (degree n, on [0, T]).

Returned by value (see `control_points_into`).*/
    #[inline]
    pub fn control_points<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
    ) -> ::croc_kernel::ControlPoints<F> {
        <Self as ::croc_kernel::Variant>::control_points(self, bc)
    }
    ///Bezier control points `w_i = W_i y + s_i` of the wrench curve `w = [ddc; c x ddc + g x c]`.
    #[inline]
    pub fn wrench_points_into<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
        g: &[F; 3],
        out: &mut ::croc_kernel::WrenchPoints<F>,
    ) {
        match self {
            VariantId::C0 => {
                <C0 as ::croc_kernel::CurveVariant>::wrench_points_into(bc, g, out)
            }
            VariantId::C0C1 => {
                <C0C1 as ::croc_kernel::CurveVariant>::wrench_points_into(bc, g, out)
            }
        }
    }
    /**Bezier control points `w_i = W_i y + s_i` of the wrench curve `w = [ddc; c x ddc + g x c]`.

Returned by value (see `wrench_points_into`).*/
    #[inline]
    pub fn wrench_points<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
        g: &[F; 3],
    ) -> ::croc_kernel::WrenchPoints<F> {
        <Self as ::croc_kernel::Variant>::wrench_points(self, bc, g)
    }
    ///Power-basis coefficients (in `s = t / T`) of the wrench curve: `w(s) = sum_k s^k (W_k y + s_k)`.
    #[inline]
    pub fn wrench_polynomial_into<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
        g: &[F; 3],
        out: &mut ::croc_kernel::WrenchPoints<F>,
    ) {
        match self {
            VariantId::C0 => {
                <C0 as ::croc_kernel::CurveVariant>::wrench_polynomial_into(bc, g, out)
            }
            VariantId::C0C1 => {
                <C0C1 as ::croc_kernel::CurveVariant>::wrench_polynomial_into(bc, g, out)
            }
        }
    }
    /**Power-basis coefficients (in `s = t / T`) of the wrench curve: `w(s) = sum_k s^k (W_k y + s_k)`.

Returned by value (see `wrench_polynomial_into`).*/
    #[inline]
    pub fn wrench_polynomial<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
        g: &[F; 3],
    ) -> ::croc_kernel::WrenchPoints<F> {
        <Self as ::croc_kernel::Variant>::wrench_polynomial(self, bc, g)
    }
    ///Power-basis coefficients (in `s = t / T`) of `c`, `dc/dt` and `d2c/dt2`.
    #[inline]
    pub fn curve_polynomial_into<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
        out: &mut ::croc_kernel::CurvePolynomial<F>,
    ) {
        match self {
            VariantId::C0 => {
                <C0 as ::croc_kernel::CurveVariant>::curve_polynomial_into(bc, out)
            }
            VariantId::C0C1 => {
                <C0C1 as ::croc_kernel::CurveVariant>::curve_polynomial_into(bc, out)
            }
        }
    }
    /**Power-basis coefficients (in `s = t / T`) of `c`, `dc/dt` and `d2c/dt2`.

Returned by value (see `curve_polynomial_into`).*/
    #[inline]
    pub fn curve_polynomial<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
    ) -> ::croc_kernel::CurvePolynomial<F> {
        <Self as ::croc_kernel::Variant>::curve_polynomial(self, bc)
    }
    ///Exact `integral_0^T |ddc|^2 dt = y^T Q y + q^T y + r`.
    #[inline]
    pub fn acceleration_cost<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
    ) -> ::croc_kernel::QuadraticCost<F> {
        match self {
            VariantId::C0 => <C0 as ::croc_kernel::CurveVariant>::acceleration_cost(bc),
            VariantId::C0C1 => {
                <C0C1 as ::croc_kernel::CurveVariant>::acceleration_cost(bc)
            }
        }
    }
    ///Control points `L_i = alpha_i z + b_i` of the angular momentum about the CoM (degree 2, on [0, T]; empty without it).
    #[inline]
    pub fn angular_points_into<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
        out: &mut ::croc_kernel::ControlPoints<F>,
    ) {
        match self {
            VariantId::C0 => {
                <C0 as ::croc_kernel::CurveVariant>::angular_points_into(bc, out)
            }
            VariantId::C0C1 => {
                <C0C1 as ::croc_kernel::CurveVariant>::angular_points_into(bc, out)
            }
        }
    }
    /**Control points `L_i = alpha_i z + b_i` of the angular momentum about the CoM (degree 2, on [0, T]; empty without it).

Returned by value (see `angular_points_into`).*/
    #[inline]
    pub fn angular_points<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
    ) -> ::croc_kernel::ControlPoints<F> {
        <Self as ::croc_kernel::Variant>::angular_points(self, bc)
    }
    ///Bezier points `mu_i z + nu_i` of `dL/dt` written at the wrench degree (empty without angular momentum).
    #[inline]
    pub fn angular_rate_points_into<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
        out: &mut ::croc_kernel::RatePoints<F>,
    ) {
        match self {
            VariantId::C0 => {
                <C0 as ::croc_kernel::CurveVariant>::angular_rate_points_into(bc, out)
            }
            VariantId::C0C1 => {
                <C0C1 as ::croc_kernel::CurveVariant>::angular_rate_points_into(bc, out)
            }
        }
    }
    /**Bezier points `mu_i z + nu_i` of `dL/dt` written at the wrench degree (empty without angular momentum).

Returned by value (see `angular_rate_points_into`).*/
    #[inline]
    pub fn angular_rate_points<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
    ) -> ::croc_kernel::RatePoints<F> {
        <Self as ::croc_kernel::Variant>::angular_rate_points(self, bc)
    }
    ///Exact `integral_0^T |dL/dt|^2 dt = z^T Q z + q^T z + r` (zero without angular momentum).
    #[inline]
    pub fn angular_cost<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
    ) -> ::croc_kernel::QuadraticCost<F> {
        match self {
            VariantId::C0 => <C0 as ::croc_kernel::CurveVariant>::angular_cost(bc),
            VariantId::C0C1 => <C0C1 as ::croc_kernel::CurveVariant>::angular_cost(bc),
        }
    }
}
impl ::croc_kernel::Variant for VariantId {
    #[inline]
    fn info(self) -> ::croc_kernel::VariantInfo {
        VariantId::info(self)
    }
    #[inline]
    fn control_points_into<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
        out: &mut ::croc_kernel::ControlPoints<F>,
    ) {
        VariantId::control_points_into(self, bc, out)
    }
    #[inline]
    fn wrench_points_into<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
        g: &[F; 3],
        out: &mut ::croc_kernel::WrenchPoints<F>,
    ) {
        VariantId::wrench_points_into(self, bc, g, out)
    }
    #[inline]
    fn wrench_polynomial_into<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
        g: &[F; 3],
        out: &mut ::croc_kernel::WrenchPoints<F>,
    ) {
        VariantId::wrench_polynomial_into(self, bc, g, out)
    }
    #[inline]
    fn curve_polynomial_into<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
        out: &mut ::croc_kernel::CurvePolynomial<F>,
    ) {
        VariantId::curve_polynomial_into(self, bc, out)
    }
    #[inline]
    fn acceleration_cost<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
    ) -> ::croc_kernel::QuadraticCost<F> {
        VariantId::acceleration_cost(self, bc)
    }
    #[inline]
    fn angular_points_into<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
        out: &mut ::croc_kernel::ControlPoints<F>,
    ) {
        VariantId::angular_points_into(self, bc, out)
    }
    #[inline]
    fn angular_rate_points_into<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
        out: &mut ::croc_kernel::RatePoints<F>,
    ) {
        VariantId::angular_rate_points_into(self, bc, out)
    }
    #[inline]
    fn angular_cost<F: ::croc_kernel::Real>(
        self,
        bc: &::croc_kernel::BoundaryConditions<F>,
    ) -> ::croc_kernel::QuadraticCost<F> {
        VariantId::angular_cost(self, bc)
    }
}
