//! Charts for the commands: paths seen from the top and the side (`lingo
//! run --plot`), time series in panels (`lingo mpc`, `lingo train`), and
//! mean lines with ranges (`lingo experiment`).

use std::path::Path;

use anyhow::{anyhow, Result};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// One episode's paths: gripper, objects, goal points.
#[derive(Default)]
pub struct EpisodePaths {
    pub gripper: Vec<[f64; 3]>,
    pub objects: Vec<Vec<[f64; 3]>>,
    pub goals: Vec<[f64; 3]>,
    pub success: bool,
    /// Ended by an error (a controller or physics failure).
    pub failed: bool,
}

/// Register a system sans-serif font for labels, if there is one. Without
/// it the plot is drawn without text.
fn font() -> bool {
    const CANDIDATES: &[&str] = &[
        "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
        "/usr/share/fonts/TTF/DejaVuSans.ttf",
        "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    ];
    for path in CANDIDATES {
        if let Ok(bytes) = std::fs::read(path) {
            // plotters keeps fonts for the whole process.
            let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            if plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok() {
                return true;
            }
        }
    }
    false
}

/// The range `[lo, hi]` of `values` padded by 8% (and at least 2 cm), so
/// paths fill the panel instead of a fixed workspace box.
fn fitted(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (-0.3, 0.3);
    }
    let pad = ((hi - lo) * 0.08).max(0.02);
    (lo - pad, hi + pad)
}

/// Draw `episodes` into a PNG: top view (x–y) left, side view (x–z) right.
/// Each episode has its colour; the gripper's path is the thick line, each
/// object's the thin one, the target a circle (filled when the episode
/// succeeded), the start a square, the end a triangle, and an episode that
/// ended in an error a cross at its last point. The legend names them.
pub fn draw(path: &Path, title: &str, episodes: &[EpisodePaths]) -> Result<bool> {
    let labelled = font();
    let root = BitMapBackend::new(path, (1200, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
    let root = if labelled {
        root.titled(title, ("sans-serif", 22))
            .map_err(|e| anyhow!("{e}"))?
    } else {
        root
    };
    let all = || {
        episodes.iter().flat_map(|ep| {
            ep.gripper
                .iter()
                .chain(ep.objects.iter().flatten())
                .chain(&ep.goals)
        })
    };
    let xs = fitted(all().map(|p| p[0]));
    let panels = root.split_evenly((1, 2));
    for (k, panel) in panels.iter().enumerate() {
        // Axis 1 is y (top view) or z (side view).
        let axis = if k == 0 { 1 } else { 2 };
        let (lo, hi) = fitted(all().map(|p| p[axis]));
        let mut b = ChartBuilder::on(panel);
        b.margin(15).x_label_area_size(35).y_label_area_size(50);
        if labelled {
            b.caption(
                if k == 0 { "top view" } else { "side view" },
                ("sans-serif", 18),
            );
        }
        let mut chart = b
            .build_cartesian_2d(xs.0..xs.1, lo..hi)
            .map_err(|e| anyhow!("{e}"))?;
        if labelled {
            chart
                .configure_mesh()
                .x_desc("x (m)")
                .y_desc(if k == 0 { "y (m)" } else { "z (m)" })
                .draw()
                .map_err(|e| anyhow!("{e}"))?;
        }
        let at = |q: &[f64; 3]| (q[0], q[axis]);
        let draw_err = |e: DrawingAreaErrorKind<_>| anyhow!("{e}");
        for (i, ep) in episodes.iter().enumerate() {
            let hue = Palette99::pick(i);
            let line = |p: &Vec<[f64; 3]>| p.iter().map(at).collect::<Vec<_>>();
            chart
                .draw_series(LineSeries::new(line(&ep.gripper), hue.stroke_width(2)))
                .map_err(draw_err)?;
            for o in &ep.objects {
                chart
                    .draw_series(LineSeries::new(line(o), hue.mix(0.5).stroke_width(1)))
                    .map_err(draw_err)?;
            }
            if let (Some(first), Some(last)) = (ep.gripper.first(), ep.gripper.last()) {
                chart
                    .draw_series(std::iter::once(
                        EmptyElement::at(at(first))
                            + Rectangle::new([(-4, -4), (4, 4)], hue.filled()),
                    ))
                    .map_err(draw_err)?;
                chart
                    .draw_series(std::iter::once(TriangleMarker::new(
                        at(last),
                        6,
                        hue.filled(),
                    )))
                    .map_err(draw_err)?;
                if ep.failed {
                    chart
                        .draw_series(std::iter::once(Cross::new(
                            at(last),
                            9,
                            RED.stroke_width(3),
                        )))
                        .map_err(draw_err)?;
                }
            }
            chart
                .draw_series(ep.goals.iter().map(|g| {
                    Circle::new(
                        at(g),
                        6,
                        if ep.success {
                            hue.filled()
                        } else {
                            hue.stroke_width(2)
                        },
                    )
                }))
                .map_err(draw_err)?;
        }
        if labelled && k == 0 {
            // Legend lines with no data: what each mark and line means.
            macro_rules! entry {
                ($name:expr, $mark:expr) => {
                    chart
                        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                        .map_err(draw_err)?
                        .label($name)
                        .legend($mark);
                };
            }
            entry!("gripper", |(x, y)| PathElement::new(
                vec![(x, y), (x + 16, y)],
                BLACK.stroke_width(2)
            ));
            entry!("object", |(x, y)| PathElement::new(
                vec![(x, y), (x + 16, y)],
                BLACK.mix(0.5).stroke_width(1)
            ));
            entry!("target (filled: success)", |(x, y)| Circle::new(
                (x + 8, y),
                5,
                BLACK.stroke_width(2)
            ));
            entry!("start", |(x, y)| Rectangle::new(
                [(x + 4, y - 4), (x + 12, y + 4)],
                BLACK.filled()
            ));
            entry!("end", |(x, y)| TriangleMarker::new(
                (x + 8, y),
                6,
                BLACK.filled()
            ));
            if episodes.iter().any(|e| e.failed) {
                entry!("ended by an error", |(x, y)| Cross::new(
                    (x + 8, y),
                    6,
                    RED.stroke_width(3)
                ));
            }
            draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        }
    }
    root.present()
        .map_err(|e| anyhow!("writing {}: {e}", path.display()))?;
    Ok(labelled)
}

/// One panel of a time-series plot: a title and named series of
/// (time, value) points.
pub struct Panel {
    pub title: String,
    pub series: Vec<(String, Vec<(f64, f64)>)>,
}

/// The shared x axis of a time-series plot.
pub struct XAxis<'a> {
    /// Its label, e.g. "time (s)".
    pub desc: &'a str,
    /// Whether its values are counts (environment steps), labelled as
    /// integers.
    pub integer: bool,
}

/// The panels worth drawing: those with at least one finite point (a
/// panel of NaN losses before the first update is left out, not drawn
/// empty).
fn shown(panels: &[Panel]) -> Vec<&Panel> {
    panels
        .iter()
        .filter(|p| {
            p.series
                .iter()
                .any(|(_, pts)| pts.iter().any(|(_, v)| v.is_finite()))
        })
        .collect()
}

/// Width of the legend column beside each time-series panel: a reward
/// term's name is up to about 30 characters at 13 px.
const LEGEND_WIDTH: u32 = 240;

/// Draw panels stacked vertically, sharing the x axis (`lingo mpc`,
/// `lingo train`). Panels with no series are left out.
pub fn draw_time_series(path: &Path, title: &str, x: &XAxis, panels: &[Panel]) -> Result<bool> {
    let labelled = font();
    let panels = shown(panels);
    let height = 40 + 260 * panels.len().max(1) as u32;
    let root = BitMapBackend::new(path, (1100, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
    let root = if labelled {
        root.titled(title, ("sans-serif", 22))
            .map_err(|e| anyhow!("{e}"))?
    } else {
        root
    };
    let areas = root.split_evenly((panels.len().max(1), 1));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        // The legend has a column of its own beside the chart, so it never
        // covers a line, however many terms a reward has.
        let (width, _) = area.dim_in_pixel();
        let (area, legend) = area.split_horizontally(width.saturating_sub(LEGEND_WIDTH));
        let points = panel.series.iter().flat_map(|(_, p)| p.iter());
        let (mut t1, mut lo, mut hi) = (1e-3f64, f64::INFINITY, f64::NEG_INFINITY);
        for &(t, v) in points {
            if v.is_finite() {
                t1 = t1.max(t);
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        if !lo.is_finite() {
            (lo, hi) = (0.0, 1.0);
        }
        let pad = ((hi - lo) * 0.1).max(1e-3);
        let mut b = ChartBuilder::on(&area);
        b.margin(12).x_label_area_size(30).y_label_area_size(55);
        if labelled {
            b.caption(&panel.title, ("sans-serif", 17));
        }
        let mut chart = b
            .build_cartesian_2d(0.0..t1, (lo - pad)..(hi + pad))
            .map_err(|e| anyhow!("{e}"))?;
        if labelled {
            let integer = |v: &f64| format!("{v:.0}");
            let mut mesh = chart.configure_mesh();
            mesh.x_desc(x.desc);
            if x.integer {
                mesh.x_label_formatter(&integer);
            }
            mesh.draw().map_err(|e| anyhow!("{e}"))?;
        }
        for (i, (name, pts)) in panel.series.iter().enumerate() {
            draw_line(&mut chart, (i, 2), name, pts.iter().copied(), false)?;
        }
        if labelled {
            for (i, (name, _)) in panel.series.iter().enumerate() {
                let y = 40 + 17 * i as i32;
                let colour = Palette99::pick(i);
                legend
                    .draw(&PathElement::new(
                        vec![(6, y), (24, y)],
                        colour.stroke_width(2),
                    ))
                    .map_err(|e| anyhow!("{e}"))?;
                legend
                    .draw(&Text::new(name.as_str(), (30, y - 7), ("sans-serif", 13)))
                    .map_err(|e| anyhow!("{e}"))?;
            }
        }
    }
    root.present()
        .map_err(|e| anyhow!("writing {}: {e}", path.display()))?;
    Ok(labelled)
}

/// A mean line with a shaded range: (x, mean, low, high) points.
pub struct Band {
    pub name: String,
    pub points: Vec<(f64, f64, f64, f64)>,
}

/// Draw mean lines with shaded ranges on one chart with y in [0, 1]
/// (`lingo experiment`).
pub fn draw_bands(path: &Path, title: &str, x_desc: &str, bands: &[Band]) -> Result<bool> {
    let labelled = font();
    let root = BitMapBackend::new(path, (1000, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
    let x1 = bands
        .iter()
        .flat_map(|b| b.points.iter().map(|p| p.0))
        .fold(1.0, f64::max);
    let mut b = ChartBuilder::on(&root);
    b.margin(16).x_label_area_size(40).y_label_area_size(55);
    if labelled {
        b.caption(title, ("sans-serif", 20));
    }
    let mut chart = b
        .build_cartesian_2d(0.0..x1, 0.0..1.05)
        .map_err(|e| anyhow!("{e}"))?;
    if labelled {
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_desc("success")
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
    }
    for (i, band) in bands.iter().enumerate() {
        let colour = Palette99::pick(i);
        let mut outline: Vec<(f64, f64)> = band.points.iter().map(|p| (p.0, p.3)).collect();
        outline.extend(band.points.iter().rev().map(|p| (p.0, p.2)));
        chart
            .draw_series(std::iter::once(Polygon::new(
                outline,
                colour.mix(0.2).filled(),
            )))
            .map_err(|e| anyhow!("{e}"))?;
        let mean = band.points.iter().map(|p| (p.0, p.1));
        // Curves often coincide (every run at 1.0, or at 0.0): each one is
        // drawn 3 px narrower than the one before, so those beneath still
        // show as a margin around those above.
        let width = 2 + 3 * (bands.len() - 1 - i) as u32;
        draw_line(&mut chart, (i, width), &band.name, mean, labelled)?;
    }
    if labelled {
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight)?;
    }
    root.present()
        .map_err(|e| anyhow!("writing {}: {e}", path.display()))?;
    Ok(labelled)
}

type Chart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Series `index`'s line in its palette colour, `width` pixels wide, with
/// a legend entry when the plot has labels; non-finite points are left out.
fn draw_line(
    chart: &mut Chart,
    (index, width): (usize, u32),
    name: &str,
    points: impl Iterator<Item = (f64, f64)>,
    labelled: bool,
) -> Result<()> {
    let colour = Palette99::pick(index);
    // A NaN (a training loss before the first update) would drag the line
    // to the chart's edge.
    let points = points.filter(|(x, y)| x.is_finite() && y.is_finite());
    let series = chart
        .draw_series(LineSeries::new(points, colour.stroke_width(width)))
        .map_err(|e| anyhow!("{e}"))?;
    if labelled {
        series.label(name).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 16, y)], colour.stroke_width(width))
        });
    }
    Ok(())
}

fn draw_legend<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>, position: SeriesLabelPosition) -> Result<()> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| anyhow!("{e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panels_without_a_finite_point_are_left_out() {
        let panel = |title: &str, v: f64| Panel {
            title: title.into(),
            series: vec![("s".into(), vec![(0.0, v), (1.0, v)])],
        };
        let empty = Panel {
            title: "no series".into(),
            series: Vec::new(),
        };
        let panels = [panel("kept", 1.0), panel("all NaN", f64::NAN), empty];
        let titles: Vec<&str> = shown(&panels).iter().map(|p| p.title.as_str()).collect();
        assert_eq!(titles, ["kept"]);
    }

    #[test]
    fn fitted_ranges_pad_the_data() {
        let (lo, hi) = fitted([0.1, 0.3].into_iter());
        assert!(lo < 0.1 && lo > 0.05 && hi > 0.3 && hi < 0.35, "{lo} {hi}");
        assert_eq!(fitted(std::iter::empty()), (-0.3, 0.3));
    }
}
