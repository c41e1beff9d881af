//! The benchmark cases, written once and instantiated for each side (this
//! tree's kernel and CLI, and the baseline's): `side!(module, kernel, cli)`.
//! Both sides get the same inputs (the same scenario files, stances and
//! rows), each through its own types.

/// One benchmark case: a name shared by both sides and the work, which
/// returns something derived from its answer so that it is not optimised
/// away.
pub struct Case {
    pub name: String,
    pub run: Box<dyn FnMut() -> u64>,
}

/// Rows handed to the QP alone and to clarabel: `rows y <= rhs`.
pub struct QpRows {
    pub name: String,
    pub rows: Vec<[f64; 3]>,
    pub rhs: Vec<f64>,
    pub reference: [f64; 3],
}

/// Scenarios whose discretized variant (6 points per phase) is a case too.
pub const DISCRETIZED: &[&str] = &["walking_step", "inclined_platform"];

/// Scenarios solved with rows on demand too (the margin not asked for:
/// issue 34's transitions and zero-step), a case of the sides that read
/// the setting.
pub const ON_DEMAND: &[&str] = &["walking_step", "inclined_platform", "zero_step_capturable"];

/// One side of the comparison: the kernel and command crates it is built
/// on.
macro_rules! side {
    ($module:ident, $kernel:ident, $cli:ident) => {
        pub mod $module {
            use std::hint::black_box;
            use std::path::PathBuf;

            use super::{Case, QpRows, DISCRETIZED, ON_DEMAND};
            use $cli::run::{kernel_contact, Runner};
            use $cli::scenario::{load, parse, Scenario, Search, SupportSpec};
            use $kernel::cone::{
                cone_facets, contact_points, generators, wrench_cone, ConeWorkspace, Contact,
                HalfSpaces, Orientation,
            };
            use $kernel::problem::{
                solve, solve_best, solve_first_feasible, Phase, Problem, Status, Support,
                Workspace, WrenchCone,
            };
            use $kernel::solver::{solve_qp, DenseRows, Settings};

            type Rows = Workspace<f64, 8192>;

            fn status(s: Status) -> u64 {
                s as u64
            }

            /// The stances of the cone cases.
            fn stances() -> Vec<(&'static str, Vec<Contact<'static, f64>>)> {
                let foot = |center: [f64; 3], normal: [f64; 3]| Contact::Rectangle {
                    center,
                    orientation: Orientation::Normal(normal),
                    length: 0.2172,
                    width: 0.138,
                    mu: 0.5,
                };
                let flat = [0.0, 0.0, 1.0];
                let tilt = 25f64.to_radians();
                let inclined = [tilt.sin(), 0.0, tilt.cos()];
                let hand = |y: f64| Contact::Point {
                    position: [0.5, y, 0.8],
                    normal: flat,
                    mu: 0.5,
                };
                vec![
                    ("one rectangle", vec![foot([0.0, 0.0, 0.0], flat)]),
                    (
                        "two flat feet",
                        vec![foot([0.0, 0.1, 0.0], flat), foot([0.0, -0.1, 0.0], flat)],
                    ),
                    (
                        "two feet offset in x",
                        vec![foot([0.3, 0.1, 0.0], flat), foot([0.0, -0.1, 0.0], flat)],
                    ),
                    (
                        "inclined 25 deg + flat foot",
                        vec![
                            foot([0.3, 0.1, 0.1], inclined),
                            foot([0.0, -0.1, 0.0], flat),
                        ],
                    ),
                    (
                        "four contacts (two feet, two hands)",
                        vec![
                            foot([0.3, 0.1, 0.1], inclined),
                            foot([0.0, -0.1, 0.0], flat),
                            hand(0.3),
                            hand(-0.3),
                        ],
                    ),
                ]
            }

            fn cone_cases(want: &dyn Fn(&str) -> bool, out: &mut Vec<Case>) {
                for (name, contacts) in stances() {
                    let name = format!("cone: {name}");
                    if !want(&name) {
                        continue;
                    }
                    let mut ws: Box<ConeWorkspace<f64, 4096>> = Box::default();
                    let mut hs: Box<HalfSpaces<f64, 1024>> = Box::default();
                    out.push(Case {
                        name,
                        run: Box::new(move || {
                            wrench_cone(black_box(&contacts), &mut ws, &mut hs)
                                .map_or(0, |_| hs.rows().len() as u64)
                        }),
                    });
                }
                let name = "cone: one rectangle, general algorithm".to_string();
                if want(&name) {
                    let (_, contacts) = stances().swap_remove(0);
                    let g = generators(&contact_points(&contacts).unwrap());
                    let mut ws: Box<ConeWorkspace<f64, 4096>> = Box::default();
                    let mut hs: Box<HalfSpaces<f64, 1024>> = Box::default();
                    out.push(Case {
                        name,
                        run: Box::new(move || {
                            cone_facets(black_box(g.as_slice()), &mut ws, &mut hs)
                                .map_or(0, |_| hs.rows().len() as u64)
                        }),
                    });
                }
            }

            /// The kernel's phases over given cone rows and the problem of a
            /// scenario over them: the command's own conversion.
            pub use $cli::run::{kernel_phases as phases, kernel_problem as problem};

            /// The scenario's winning durations (the last tried if none wins).
            fn winning(s: &Scenario) -> Vec<f64> {
                Runner::default()
                    .run(s)
                    .map(|o| o.durations)
                    .unwrap_or_default()
            }

            fn search(
                s: &Scenario,
                problem: &Problem<'_, f64>,
                candidates: &[&[f64]],
                ws: &mut Rows,
            ) -> u64 {
                let found = match s.search {
                    Search::First => solve_first_feasible(problem, candidates, ws),
                    Search::Best => solve_best(problem, candidates, ws),
                };
                found.map_or(0, |(sol, w)| status(sol.status) + w.unwrap_or(99) as u64)
            }

            fn scenario_cases(
                name: &str,
                s: &'static Scenario,
                want: &dyn Fn(&str) -> bool,
                out: &mut Vec<Case>,
            ) {
                let names = [
                    format!("solve from H: {name}"),
                    format!("search from H: {name}"),
                    format!("end to end (cones + search): {name}"),
                ];
                if !names.iter().any(|n| want(n)) {
                    // (Set-up is slow under valgrind: only what is asked for.)
                    return;
                }
                let cones: &'static [_] = Runner::default().cones(s).unwrap().leak();
                let phases: &'static [Phase<'static, f64>] = phases(s, cones).leak();
                let candidates: &'static [&'static [f64]] = s
                    .durations
                    .iter()
                    .map(Vec::as_slice)
                    .collect::<Vec<_>>()
                    .leak();
                // A scenario this side's three-column workspace does not
                // take (angular momentum: six unknowns) would time an
                // input error: it has no case here.
                let mut probe: Box<Rows> = Box::default();
                if solve(&problem(s, phases), &winning(s), &mut probe).is_err() {
                    return;
                }
                let one = format!("solve from H: {name}");
                if want(&one) {
                    let durations = winning(s);
                    let problem = problem(s, phases);
                    let mut ws: Box<Rows> = Box::default();
                    out.push(Case {
                        name: one,
                        run: Box::new(move || {
                            solve(black_box(&problem), &durations, &mut ws)
                                .map_or(0, |sol| status(sol.status))
                        }),
                    });
                }
                let all = format!("search from H: {name}");
                if want(&all) && candidates.len() > 1 {
                    let problem = problem(s, phases);
                    let mut ws: Box<Rows> = Box::default();
                    out.push(Case {
                        name: all,
                        run: Box::new(move || search(s, black_box(&problem), candidates, &mut ws)),
                    });
                }
                let from_contacts = s
                    .phases
                    .iter()
                    .any(|p| matches!(p.support, SupportSpec::Contacts(_)));
                let e2e = format!("end to end (cones + search): {name}");
                if want(&e2e) && from_contacts {
                    let mut cws: Box<ConeWorkspace<f64, 4096>> = Box::default();
                    let mut hs: Vec<Box<HalfSpaces<f64, 1024>>> =
                        s.phases.iter().map(|_| Box::default()).collect();
                    let contacts: Vec<Option<Vec<Contact<'static, f64>>>> = s
                        .phases
                        .iter()
                        .map(|p| match &p.support {
                            SupportSpec::Contacts(c) => {
                                Some(c.iter().map(kernel_contact).collect())
                            }
                            _ => None,
                        })
                        .collect();
                    let mut ws: Box<Rows> = Box::default();
                    let zeros = vec![0.0; 1024];
                    out.push(Case {
                        name: e2e,
                        run: Box::new(move || {
                            for ((c, h), given) in contacts.iter().zip(hs.iter_mut()).zip(phases) {
                                if let (Some(c), Support::Contact(_)) = (c, &given.support) {
                                    if wrench_cone(c, &mut cws, h).is_err() {
                                        return 0;
                                    }
                                }
                            }
                            let fresh: Vec<Phase<'_, f64>> = phases
                                .iter()
                                .zip(&contacts)
                                .zip(&hs)
                                .map(|((given, c), h)| match c {
                                    Some(_) => Phase {
                                        support: Support::Contact(WrenchCone {
                                            h_rows: h.rows(),
                                            h_rhs: &zeros[..h.rows().len()],
                                        }),
                                        kinematics: given.kinematics,
                                    },
                                    None => *given,
                                })
                                .collect();
                            let problem = problem(s, &fresh);
                            search(s, &problem, candidates, &mut ws)
                        }),
                    });
                }
            }

            /// Every case of this side whose name `want` accepts.
            pub fn cases(
                scenarios: &[PathBuf],
                qp_rows: &[QpRows],
                want: &dyn Fn(&str) -> bool,
            ) -> Vec<Case> {
                let mut out = Vec::new();
                cone_cases(want, &mut out);
                for path in scenarios {
                    let name = path.file_stem().unwrap().to_string_lossy().into_owned();
                    // A scenario newer than this side's schema (the baseline
                    // predates the refined formulations) has nothing to
                    // compare.
                    let Ok(s) = load(path) else { continue };
                    let s: &'static Scenario = Box::leak(Box::new(s));
                    scenario_cases(&name, s, want, &mut out);
                    let label = format!("{name}, 6 points per phase");
                    if DISCRETIZED.contains(&name.as_str())
                        && want(&format!("solve from H: {label}"))
                    {
                        // Through the text, which both sides read alike
                        // (their `Scenario`s differ in layout).
                        let text = std::fs::read_to_string(path).unwrap().replace(
                            "formulation = \"continuous\"",
                            "formulation = { discretized = { points_per_phase = 6 } }",
                        );
                        let d = parse(&text, false, &label).unwrap();
                        let d: &'static Scenario = Box::leak(Box::new(d));
                        scenario_cases(&label, d, &|n| want(n) && n.starts_with("solve"), &mut out);
                    }
                    let on_demand = format!("{name}, rows on demand");
                    if ON_DEMAND.contains(&name.as_str())
                        && want(&format!("solve from H: {on_demand}"))
                    {
                        let text = std::fs::read_to_string(path).unwrap().replacen(
                            "[problem]\n",
                            "[problem]\nrows_on_demand = true\n",
                            1,
                        );
                        // A side older than the setting refuses it: no case.
                        if let Ok(d) = parse(&text, false, &on_demand) {
                            let d: &'static Scenario = Box::leak(Box::new(d));
                            let solve_only = |n: &str| want(n) && n.starts_with("solve");
                            scenario_cases(&on_demand, d, &solve_only, &mut out);
                        }
                    }
                }
                for q in qp_rows {
                    let name = format!("QP alone: {}", q.name);
                    if !want(&name) {
                        continue;
                    }
                    let (rows, rhs, reference) = (q.rows.clone(), q.rhs.clone(), q.reference);
                    let hessian = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
                    let linear = reference.map(|v| -v);
                    let settings = Settings::default();
                    out.push(Case {
                        name,
                        run: Box::new(move || {
                            let set = DenseRows {
                                rows: black_box(&rows),
                                rhs: &rhs,
                            };
                            let s = solve_qp::<f64, 3, 4>(&hessian, &linear, &set, &settings);
                            status(s.status) + s.iterations as u64
                        }),
                    });
                }
                out
            }
        }
    };
}

side!(new, croc_kernel, croc_cli);
side!(base, base_kernel, base_cli);
