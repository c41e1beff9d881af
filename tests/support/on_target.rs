//! The cases the Cortex-M4F image runs (`croc-ffi/qemu/src/cases.rs`),
//! written from the shipped scenarios that fit a firmware: every number
//! rounded once to f32 and printed so that it reads back exactly.

use std::fmt::Write;

use croc_cli::scenario::{load, ContactSpec, Scenario, SupportSpec};
use croc_kernel::cone::Orientation;

/// The scenarios of the image, in the order it runs them.
pub const SCENARIOS: [&str; 5] = [
    "walking_step",
    "zero_step_capturable",
    "zero_step_too_fast",
    "standing_on_a_point",
    "flight_arc",
];

/// Where the generated file lives, from the repository root.
pub const PATH: &str = "croc-ffi/qemu/src/cases.rs";

/// An f32 as a Rust literal that reads back to the same bits.
fn lit(v: f64) -> String {
    format!("{:?}", v as f32)
}

fn vec3(v: [f64; 3]) -> String {
    format!("[{}, {}, {}]", lit(v[0]), lit(v[1]), lit(v[2]))
}

fn contact(c: &ContactSpec) -> String {
    match c {
        ContactSpec::Rectangle {
            center,
            orientation,
            length,
            width,
            mu,
        } => {
            let orientation = match orientation {
                Orientation::Normal(n) => format!("Orientation::Normal({})", vec3(*n)),
                Orientation::Rotation(r) => format!(
                    "Orientation::Rotation([{}, {}, {}])",
                    vec3(r[0]),
                    vec3(r[1]),
                    vec3(r[2])
                ),
            };
            format!(
                "Contact::Rectangle {{ center: {}, orientation: {orientation}, length: {}, width: {}, mu: {} }}",
                vec3(*center),
                lit(*length),
                lit(*width),
                lit(*mu)
            )
        }
        ContactSpec::Points { points, normal, mu } => {
            let points: Vec<String> = points.iter().map(|p| vec3(*p)).collect();
            format!(
                "Contact::Points {{ points: &[{}], normal: {}, mu: {} }}",
                points.join(", "),
                vec3(*normal),
                lit(*mu)
            )
        }
    }
}

/// The generated type of a variant name (`c0_dc0_dc1_c1` is `C0Dc0Dc1C1`).
fn variant_type(name: &str) -> String {
    name.split('_')
        .map(|part| {
            let mut chars = part.chars();
            chars.next().map_or(String::new(), |first| {
                first.to_ascii_uppercase().to_string() + chars.as_str()
            })
        })
        .collect()
}

fn case(name: &str, s: &Scenario) -> Result<String, String> {
    if s.problem.region.is_some() || s.problem.settings != Default::default() {
        return Err(format!(
            "{name}: a region or solver settings (not in the image's cases)"
        ));
    }
    let mut phases = Vec::new();
    for (p, phase) in s.phases.iter().enumerate() {
        let contacts = match &phase.support {
            SupportSpec::Contacts(list) => list.iter().map(contact).collect::<Vec<_>>(),
            SupportSpec::Flight => Vec::new(),
            SupportSpec::Rows { .. } => return Err(format!("{name}: phase {p} gives cone rows")),
        };
        let kinematics = match &phase.kinematics {
            None => "None".to_string(),
            Some((a, b)) => {
                let rows: Vec<String> = a.iter().map(|r| vec3(*r)).collect();
                let rhs: Vec<String> = b.iter().map(|v| lit(*v)).collect();
                format!(
                    "Some(Kinematics {{ rows: &[{}], rhs: &[{}] }})",
                    rows.join(", "),
                    rhs.join(", ")
                )
            }
        };
        phases.push(format!(
            "        CasePhase {{\n            contacts: &[{}],\n            kinematics: {kinematics},\n        }},\n",
            contacts.join(", ")
        ));
    }
    let durations: Vec<String> = s
        .durations
        .iter()
        .map(|d| {
            format!(
                "&[{}]",
                d.iter().map(|v| lit(*v)).collect::<Vec<_>>().join(", ")
            )
        })
        .collect();
    let option = |v: Option<f64>| v.map_or("None".to_string(), |v| format!("Some({})", lit(v)));
    // The image's numbers are f32 (the M4F's); `lit` writes f64s as f32s.
    let p32 = s.problem.map(&[], |v| v as f32);
    let mut out = String::new();
    let _ = write!(
        out,
        "/// `croc-cli/scenarios/{name}.toml`.\npub static {upper}: Case = Case {{\n    name: \"{name}\",\n    mass: {mass},\n    gravity: {gravity},\n    kind: ProblemKind::{kind:?},\n    start: {start:?},\n    goal: {goal:?},\n    cost: Cost::{cost:?},\n    formulation: Formulation::{formulation:?},\n    margin: {margin},\n    max_velocity: {vmax},\n    max_acceleration: {amax},\n    phases: &[\n{phases}    ],\n    durations: &[{durations}],\n}};\n",
        upper = name.to_uppercase(),
        mass = lit(s.problem.mass),
        gravity = vec3(s.problem.gravity),
        kind = s.problem.kind,
        start = p32.start,
        goal = p32.goal,
        cost = p32.cost,
        formulation = p32.formulation,
        margin = lit(s.problem.margin),
        vmax = option(s.problem.max_velocity),
        amax = option(s.problem.max_acceleration),
        phases = phases.concat(),
        durations = durations.join(", "),
    );
    Ok(out)
}

/// The whole generated file, from the scenarios under `root`, formatted
/// by rustfmt as `cargo fmt` would (the image's crate is checked with it).
pub fn render(root: &std::path::Path) -> Result<String, String> {
    rustfmt(&unformatted(root)?)
}

/// `code` through `rustfmt --edition 2021` (standard input to output).
fn rustfmt(code: &str) -> Result<String, String> {
    use std::io::Write as _;
    use std::process::{Command, Stdio};
    let mut child = Command::new("rustfmt")
        .args(["--edition", "2021"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot run rustfmt: {e}"))?;
    child
        .stdin
        .take()
        .ok_or("rustfmt has no standard input")?
        .write_all(code.as_bytes())
        .map_err(|e| format!("cannot write to rustfmt: {e}"))?;
    let out = child
        .wait_with_output()
        .map_err(|e| format!("rustfmt failed: {e}"))?;
    if !out.status.success() {
        return Err(format!("rustfmt: {}", String::from_utf8_lossy(&out.stderr)));
    }
    String::from_utf8(out.stdout).map_err(|e| format!("rustfmt wrote no text: {e}"))
}

fn unformatted(root: &std::path::Path) -> Result<String, String> {
    let mut statics = String::new();
    let mut calls = String::new();
    for name in SCENARIOS {
        let path = root.join("croc-cli/scenarios").join(format!("{name}.toml"));
        let s = load(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        statics.push_str(&case(name, &s)?);
        statics.push('\n');
        let _ = writeln!(
            calls,
            "    runner.run(&{}, croc_kernel::variants::{});",
            name.to_uppercase(),
            variant_type(s.problem.variant.name())
        );
    }
    Ok(format!(
        "//! Generated from the shipped scenarios by `tests/support/on_target.rs`;\n\
         //! do not edit. Rewrite it with\n\
         //! `CROC_UPDATE_SNAPSHOTS=1 cargo test -p croc-tests --test problems -- on_target_cases`.\n\
         //! Every number is the scenario's, rounded once to f32 (the f64 image\n\
         //! reads the same literals as f64).\n\n\
         use croc_kernel::cone::{{Contact, Orientation}};\n\
         use croc_kernel::problem::{{Cost, Formulation, Kinematics, ProblemKind, State}};\n\n\
         use crate::run::{{Case, CasePhase, Meter, Out, Runner}};\n\n\
         {statics}\
         /// Every case, each on its scenario's variant (fixed at compile time).\n\
         pub fn run_all<M: Meter, O: Out>(runner: &mut Runner<'_, M, O>) {{\n{calls}}}\n"
    ))
}
