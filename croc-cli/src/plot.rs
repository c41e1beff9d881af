//! `croc plot`: an SVG of the answer: the CoM path over the contacts (top
//! view) with the curve's control points, and c, dc, ddc against time with
//! the phase boundaries marked.

use std::path::Path;

use plotters::prelude::*;

use crate::run::Outcome;
use crate::scenario::{ContactSpec, Scenario, SupportSpec};

use crate::verify::{casteljau as bezier, derivative};

/// The outline of a contact in the x-y plane: rectangle corners or points.
fn outline(c: &ContactSpec) -> Vec<(f64, f64)> {
    let contacts = [crate::run::kernel_contact(c)];
    match croc_kernel::cone::contact_points(&contacts) {
        Ok(points) => points
            .as_slice()
            .iter()
            .map(|(p, _, _)| (p[0], p[1]))
            .collect(),
        Err(_) => Vec::new(),
    }
}

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

const SAMPLES: usize = 400;
const AXES: [&str; 3] = ["x", "y", "z"];
const COLORS: [RGBColor; 3] = [
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(31, 119, 180),
];

/// Writes the SVG. Only a feasible answer has a curve to draw; otherwise
/// the contacts are drawn and the title says why there is no curve.
pub fn write_svg(s: &Scenario, o: &Outcome, path: &Path) -> Result<(), String> {
    let sol = &o.solution;
    let feasible = sol.status == croc_kernel::problem::Status::Feasible;
    let points = if feasible {
        sol.curve.control_points().to_vec()
    } else {
        Vec::new()
    };
    let total = sol.curve.t_max;
    let dp = derivative(&points, total);
    let ddp = derivative(&dp, total);
    let times: Vec<f64> = if feasible {
        (0..=SAMPLES)
            .map(|j| total * j as f64 / SAMPLES as f64)
            .collect()
    } else {
        Vec::new()
    };
    let sample = |cp: &[[f64; 3]]| {
        times
            .iter()
            .map(|t| bezier(cp, t / total))
            .collect::<Vec<_>>()
    };
    let (c, dc, ddc) = (sample(&points), sample(&dp), sample(&ddp));
    let boundaries: Vec<f64> = sol.pieces().map(|p| p.t_max).collect();

    let root = SVGBackend::new(path, (1200, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let title = format!(
        "{} - {}{} - durations {:?} s",
        s.variant.name(),
        sol.status.name(),
        if feasible { "" } else { " (no curve)" },
        o.durations
    );
    let root = root.titled(&title, ("sans-serif", 22)).map_err(err)?;
    let panels = root.split_evenly((2, 2));

    // Top view: contacts of every phase, the CoM path and control points.
    let mut xs: Vec<f64> = c
        .iter()
        .map(|p| p[0])
        .chain(points.iter().map(|p| p[0]))
        .collect();
    let mut ys: Vec<f64> = c
        .iter()
        .map(|p| p[1])
        .chain(points.iter().map(|p| p[1]))
        .collect();
    let outlines: Vec<(usize, Vec<(f64, f64)>)> = s
        .phases
        .iter()
        .enumerate()
        .flat_map(|(i, ph)| match &ph.support {
            SupportSpec::Contacts(list) => list.iter().map(|c| (i, outline(c))).collect::<Vec<_>>(),
            SupportSpec::Rows { .. } | SupportSpec::Flight => Vec::new(),
        })
        .collect();
    for (_, o) in &outlines {
        xs.extend(o.iter().map(|p| p.0));
        ys.extend(o.iter().map(|p| p.1));
    }
    let range = |v: &[f64]| {
        if v.is_empty() {
            return -1.0..1.0;
        }
        let (lo, hi) = v
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
        let pad = ((hi - lo) * 0.1).max(0.05);
        (lo - pad)..(hi + pad)
    };
    let mut top = ChartBuilder::on(&panels[0])
        .caption("top view: CoM path over the contacts", ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(45)
        .build_cartesian_2d(range(&xs), range(&ys))
        .map_err(err)?;
    top.configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .draw()
        .map_err(err)?;
    for (phase, o) in &outlines {
        let color = Palette99::pick(*phase).mix(0.8);
        let mut closed = o.clone();
        if o.len() > 2 {
            closed.push(o[0]);
        }
        top.draw_series(LineSeries::new(closed, color.stroke_width(2)))
            .map_err(err)?;
        top.draw_series(o.iter().map(|p| Circle::new(*p, 3, color.filled())))
            .map_err(err)?;
    }
    top.draw_series(LineSeries::new(
        c.iter().map(|p| (p[0], p[1])),
        BLACK.stroke_width(2),
    ))
    .map_err(err)?
    .label("CoM path")
    .legend(|(x, y)| PathElement::new([(x, y), (x + 15, y)], BLACK));
    top.draw_series(
        points
            .iter()
            .map(|p| Cross::new((p[0], p[1]), 5, RED.stroke_width(2))),
    )
    .map_err(err)?
    .label("control points")
    .legend(|(x, y)| Cross::new((x + 7, y), 4, RED));
    top.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;

    // c, dc, ddc against time.
    for (panel, (name, unit, data)) in
        panels[1..]
            .iter()
            .zip([("c", "m", &c), ("dc", "m/s", &dc), ("ddc", "m/s^2", &ddc)])
    {
        let values: Vec<f64> = data.iter().flatten().copied().collect();
        let mut chart = ChartBuilder::on(panel)
            .caption(
                format!("{name} against time (phase boundaries dashed)"),
                ("sans-serif", 16),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..total, range(&values))
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(format!("{name} ({unit})"))
            .draw()
            .map_err(err)?;
        let y_range = range(&values);
        for t in &boundaries[..boundaries.len().saturating_sub(1)] {
            chart
                .draw_series(DashedLineSeries::new(
                    [(*t, y_range.start), (*t, y_range.end)],
                    6,
                    4,
                    BLACK.mix(0.5).into(),
                ))
                .map_err(err)?;
        }
        for k in 0..3 {
            chart
                .draw_series(LineSeries::new(
                    times.iter().zip(data.iter()).map(|(t, v)| (*t, v[k])),
                    COLORS[k].stroke_width(2),
                ))
                .map_err(err)?
                .label(format!("{name}_{}", AXES[k]))
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 15, y)], COLORS[k]));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
    }
    root.present().map_err(err)
}
