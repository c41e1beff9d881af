//! `croc plot`: an SVG of the answer: the CoM path over each phase's
//! contacts (coloured and labelled by phase) from above and from the side,
//! with the curve's control points; c, dc, ddc against time with the phase
//! boundaries marked; and what the answer says, phase by phase.

use std::path::Path;

use plotters::prelude::*;

use crate::run::Outcome;
use crate::scenario::{Scenario, SupportSpec};

use croc_kernel::problem::CurvePiece;

use crate::run::outline;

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

/// A tick's label: the value to six decimals in its shortest form, and
/// `0` for a value that rounds to zero (no `-0.0`).
fn tick(v: &f64) -> String {
    let rounded = (v * 1e6).round() / 1e6;
    if rounded == 0.0 {
        "0".to_string()
    } else {
        format!("{rounded}")
    }
}

/// The fraction of a view's height added above its contents for the legend.
const LEGEND_HEADROOM: f64 = 0.45;

/// The ranges `x` and `y` on a plotting area of `w` by `h` pixels, the
/// shorter widened about its middle so that a metre is as many pixels
/// along both axes.
fn equal_scale(
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    w: f64,
    h: f64,
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let (dx, dy) = (x.end - x.start, y.end - y.start);
    let widen = |r: std::ops::Range<f64>, span: f64| {
        let mid = 0.5 * (r.start + r.end);
        (mid - 0.5 * span)..(mid + 0.5 * span)
    };
    if dx / w < dy / h {
        (widen(x, dy / h * w), y)
    } else {
        // Widened upwards only: the headroom stays above the contents.
        let span = dx / w * h;
        (x, y.start..y.start + span)
    }
}

/// How long a contact's normal is drawn, m.
const NORMAL_LENGTH: f64 = 0.1;

/// Each contact of points (a hand on a wall, a point foot) as where it
/// touches and its normal: what its outline, a dot, does not show.
fn normals(s: &Scenario) -> Vec<(usize, [f64; 3], [f64; 3])> {
    s.phases
        .iter()
        .enumerate()
        .flat_map(|(i, ph)| match &ph.support {
            SupportSpec::Contacts(list) => list
                .iter()
                .filter_map(|c| match c {
                    crate::scenario::ContactSpec::Points { points, normal, .. } => {
                        let n = points.len().max(1) as f64;
                        let at = points.iter().fold([0.0; 3], |a, p| {
                            [a[0] + p[0] / n, a[1] + p[1] / n, a[2] + p[2] / n]
                        });
                        Some((i, at, *normal))
                    }
                    crate::scenario::ContactSpec::Rectangle { .. } => None,
                })
                .collect::<Vec<_>>(),
            SupportSpec::Rows { .. } | SupportSpec::Flight => Vec::new(),
        })
        .collect()
}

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
    // The kernel's own evaluation of its curve (the verifier keeps an
    // independent one).
    let total = sol.curve.t_max;
    let dc = sol.curve.derivative();
    let (c, ddc) = (sol.curve, dc.derivative());
    let times: Vec<f64> = if feasible {
        (0..=SAMPLES)
            .map(|j| total * j as f64 / SAMPLES as f64)
            .collect()
    } else {
        Vec::new()
    };
    let sample =
        |piece: &CurvePiece<f64>| times.iter().map(|t| piece.position(*t)).collect::<Vec<_>>();
    let (c, dc, ddc) = (sample(&c), sample(&dc), sample(&ddc));
    let boundaries: Vec<f64> = sol.pieces().map(|p| p.t_max).collect();

    let root = SVGBackend::new(path, (1200, 1300)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let title = format!(
        "{} - {}{} - durations {:?} s",
        s.problem.variant.name(),
        sol.status,
        if feasible { "" } else { " (no curve)" },
        o.durations
    );
    let root = root.titled(&title, ("sans-serif", 22)).map_err(err)?;
    let panels = root.split_evenly((3, 2));

    // Every phase's contacts, the CoM path and the control points, from
    // above (x, y) and from the side (x, z): the contacts of phase i in
    // colour i, labelled once.
    let outlines: Vec<(usize, Vec<[f64; 3]>)> = s
        .phases
        .iter()
        .enumerate()
        .flat_map(|(i, ph)| match &ph.support {
            SupportSpec::Contacts(list) => list.iter().map(|c| (i, outline(c))).collect::<Vec<_>>(),
            SupportSpec::Rows { .. } | SupportSpec::Flight => Vec::new(),
        })
        .collect();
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
    let contact_normals = normals(s);
    let views = [
        ("top view: CoM path over the contacts", 0, 1),
        ("side view: CoM height over the contacts", 0, 2),
    ];
    for (panel, (caption, a, b)) in panels.iter().zip(views) {
        let panel = panel.titled(caption, ("sans-serif", 16)).map_err(err)?;
        let along = |k: usize| -> Vec<f64> {
            c.iter()
                .map(|p| p[k])
                .chain(points.iter().map(|p| p[k]))
                .chain(
                    outlines
                        .iter()
                        .flat_map(|(_, o)| o.iter().map(move |p| p[k])),
                )
                .chain(
                    contact_normals
                        .iter()
                        .map(move |(_, p, n)| p[k] + NORMAL_LENGTH * n[k]),
                )
                .collect()
        };
        // Headroom above everything for the legend (upper right), so that
        // it covers no contact; then both axes at one scale (metres per
        // pixel), the shorter range widened about its middle: a side view
        // whose x and z are stretched differently misstates the heights.
        let (x_range, y_range) = {
            let (x, y) = (range(&along(a)), range(&along(b)));
            let y = y.start..y.end + LEGEND_HEADROOM * (y.end - y.start);
            let build = |x: std::ops::Range<f64>, y: std::ops::Range<f64>| {
                ChartBuilder::on(&panel)
                    .margin(10)
                    .x_label_area_size(30)
                    .y_label_area_size(45)
                    .build_cartesian_2d(x, y)
            };
            // Building a chart without a caption draws nothing: this one
            // only measures the plotting area.
            let (w, h) = build(x.clone(), y.clone())
                .map_err(err)?
                .plotting_area()
                .dim_in_pixel();
            equal_scale(x, y, f64::from(w.max(1)), f64::from(h.max(1)))
        };
        let mut view = ChartBuilder::on(&panel)
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(45)
            .build_cartesian_2d(x_range, y_range)
            .map_err(err)?;
        view.configure_mesh()
            .x_desc(format!("{} (m)", AXES[a]))
            .y_desc(format!("{} (m)", AXES[b]))
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .draw()
            .map_err(err)?;
        // A contact of points is a dot from any side: its normal, an arrow
        // from where it touches, shows which way it pushes.
        let arrows: Vec<Vec<(f64, f64)>> = contact_normals
            .iter()
            .map(|(_, p, n)| {
                let tip = [0, 1, 2].map(|k| p[k] + NORMAL_LENGTH * n[k]);
                vec![(p[a], p[b]), (tip[a], tip[b])]
            })
            .collect();
        for (k, arrow) in arrows.into_iter().enumerate() {
            let color = Palette99::pick(contact_normals[k].0).mix(0.8);
            let series = view
                .draw_series(LineSeries::new(arrow, color.stroke_width(1)))
                .map_err(err)?;
            if k == 0 {
                series
                    .label("contact normals (points)")
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 15, y)], color));
            }
        }
        let mut labelled = Vec::new();
        for (k, (phase, o)) in outlines.iter().enumerate() {
            let color = Palette99::pick(*phase).mix(0.8);
            // A contact held over several phases is drawn once per phase,
            // each later phase's outline a little inside the one before,
            // so that none hides another (a contact of one phase keeps
            // its true size).
            let earlier = outlines[..k].iter().filter(|(_, e)| e == o).count();
            let flat: Vec<(f64, f64)> = o.iter().map(|p| (p[a], p[b])).collect();
            let n = flat.len().max(1) as f64;
            let (ca, cb) = flat
                .iter()
                .fold((0.0, 0.0), |(x, y), p| (x + p.0 / n, y + p.1 / n));
            let shrink = 1.0 - 0.06 * earlier.min(8) as f64;
            let flat: Vec<(f64, f64)> = flat
                .iter()
                .map(|p| (ca + (p.0 - ca) * shrink, cb + (p.1 - cb) * shrink))
                .collect();
            let mut closed = flat.clone();
            if flat.len() > 2 {
                closed.push(flat[0]);
            }
            let series = view
                .draw_series(LineSeries::new(closed, color.stroke_width(2)))
                .map_err(err)?;
            if !labelled.contains(phase) {
                labelled.push(*phase);
                series
                    .label(format!("phase {phase} contacts"))
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 15, y)], color));
            }
            view.draw_series(flat.iter().map(|p| Circle::new(*p, 3, color.filled())))
                .map_err(err)?;
        }
        view.draw_series(LineSeries::new(
            c.iter().map(|p| (p[a], p[b])),
            BLACK.stroke_width(2),
        ))
        .map_err(err)?
        .label("CoM path")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 15, y)], BLACK));
        view.draw_series(
            points
                .iter()
                .map(|p| Cross::new((p[a], p[b]), 5, RED.stroke_width(2))),
        )
        .map_err(err)?
        .label("control points")
        .legend(|(x, y)| Cross::new((x + 7, y), 4, RED));
        view.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
    }

    // c, dc, ddc against time.
    for (panel, (name, unit, data)) in
        panels[2..]
            .iter()
            .zip([("c", "m", &c), ("dc", "m/s", &dc), ("ddc", "m/s^2", &ddc)])
    {
        let values: Vec<f64> = data.iter().flatten().copied().collect();
        // Headroom above the curves for the legend (upper right), so that
        // it covers none of them.
        let y_range = {
            let r = range(&values);
            r.start..r.end + 0.45 * (r.end - r.start)
        };
        let mut chart = ChartBuilder::on(panel)
            .caption(
                format!("{name} against time (phase boundaries dashed)"),
                ("sans-serif", 16),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..total, y_range.clone())
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(format!("{name} ({unit})"))
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .draw()
            .map_err(err)?;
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
    // The last panel: what the answer says, phase by phase.
    if let Some(panel) = panels.get(5) {
        let mut lines = vec![
            format!("status: {}", sol.status),
            format!("durations: {:?} s", o.durations),
        ];
        for (i, piece) in sol.pieces().enumerate() {
            let support = match s.phases.get(i).map(|ph| &ph.support) {
                Some(SupportSpec::Contacts(list)) => format!("{} contact(s)", list.len()),
                Some(SupportSpec::Rows { .. }) => "given cone rows".to_string(),
                Some(SupportSpec::Flight) | None => "flight".to_string(),
            };
            lines.push(format!(
                "phase {i}: t in [{:.3}, {:.3}] s, {support}",
                piece.t_min, piece.t_max
            ));
        }
        if let Some(cost) = sol.cost {
            lines.push(format!("cost: {cost:.6}"));
        }
        if let Some(m) = sol.margin {
            let m = crate::report::display_margin(m, sol.tolerance);
            lines.push(format!("margin: {m:.6} m"));
        }
        for (k, line) in lines.iter().enumerate() {
            let y = 30 + 26 * i32::try_from(k).unwrap_or(0);
            panel
                .draw(&Text::new(line.as_str(), (30, y), ("sans-serif", 18)))
                .map_err(err)?;
        }
    }
    root.present().map_err(err)
}

#[cfg(test)]
mod tests {
    use super::equal_scale;

    #[test]
    fn both_axes_get_one_scale_and_the_contents_stay_in_view() {
        // A 1 m wide, 4 m tall view on 400 x 200 pixels: x widened.
        let (x, y) = equal_scale(0.0..1.0, 0.0..4.0, 400.0, 200.0);
        assert_eq!(y, 0.0..4.0);
        assert!(((x.end - x.start) / 400.0 - 4.0 / 200.0).abs() < 1e-12);
        assert!(x.start <= 0.0 && x.end >= 1.0);
        // 4 m wide, 1 m tall on 200 x 400: y widened upwards only.
        let (x, y) = equal_scale(0.0..4.0, -0.5..0.5, 200.0, 400.0);
        assert_eq!(x, 0.0..4.0);
        assert_eq!(y.start, -0.5);
        assert!(((y.end - y.start) / 400.0 - 4.0 / 200.0).abs() < 1e-12);
    }
}
