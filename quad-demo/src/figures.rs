//! PNG figures of the studies, drawn with plotters: the paper's Figs. 6-11 for `paper`, the
//! box plot of `robustness` and the alpha/beta curves of `fou`.
//!
//! Text uses DejaVu Sans embedded from the workspace's `assets/fonts` through plotters'
//! `ab_glyph` backend, registered once per process, so figures render on a machine with
//! no system fonts (the root crate's `plot` module does the same; its helper is private,
//! hence this copy). Fig. 6 (membership functions and control surfaces) is drawn by the
//! root crate's `fuzzy_toolkit::plot`.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use anyhow::{anyhow, Context};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::model::{idx, StateVector};
use crate::sim::Flight;
use crate::study::fou::FouPoint;
use crate::study::paper::PaperReport;
use crate::study::robustness::RobustnessReport;
use crate::study::{norm, Actuators, Family, GainSource, Setup};
use crate::trajectory::Reference;

/// DejaVu Sans (Bitstream Vera licence, `assets/fonts/DejaVuSans.LICENSE`).
static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// The family name the embedded font is registered under.
const FAMILY_NAME: &str = "sans-serif";

/// Figure size (pixels).
const WIDTH: u32 = 1200;
/// Height of one panel of a stacked figure (pixels).
const PANEL_HEIGHT: u32 = 330;

/// Bars of a panel: per family, the RMSE of x, y, z.
type Bars = Vec<(Family, [f64; 3])>;

/// One curve of a panel.
struct Series {
    label: String,
    color: RGBColor,
    dashed: bool,
    points: Vec<(f64, f64)>,
}

/// One panel of a stacked figure.
struct Panel {
    y_label: String,
    series: Vec<Series>,
}

/// Register the embedded font (once).
///
/// # Errors
/// When the embedded font does not load.
pub fn ensure_font() -> anyhow::Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FAMILY_NAME, FontStyle::Normal, FONT).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(anyhow!("the embedded font does not load"))
    }
}

fn font(size: f64) -> TextStyle<'static> {
    (FAMILY_NAME, size).into_font().color(&BLACK)
}

/// Colour of a family (fixed across figures) — Tableau 10.
#[must_use]
pub fn color(family: Family) -> RGBColor {
    match family {
        Family::Pid => RGBColor(214, 39, 40),
        Family::T1Fpd => RGBColor(255, 127, 14),
        Family::It2FpdBmm => RGBColor(31, 119, 180),
        Family::It2FpdKm => RGBColor(23, 190, 207),
        Family::It2Fpid => RGBColor(44, 160, 44),
    }
}

fn draw_err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> anyhow::Error + '_ {
    move |e| anyhow!("cannot draw '{}': {e}", path.display())
}

/// Range of finite values with a 5 % margin (a unit range around a constant).
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span < 1e-9 {
        (lo - 0.5, hi + 0.5)
    } else {
        (lo - 0.05 * span, hi + 0.05 * span)
    }
}

/// Stacked panels sharing the time axis.
fn stacked(path: &Path, title: &str, x_label: &str, panels: &[Panel]) -> anyhow::Result<()> {
    ensure_font()?;
    let height = PANEL_HEIGHT * panels.len() as u32 + 60;
    let root = BitMapBackend::new(path, (WIDTH, height)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err(path))?;
    let root = root.titled(title, font(26.0)).map_err(draw_err(path))?;
    let areas = root.split_evenly((panels.len(), 1));
    for (area, panel) in areas.iter().zip(panels) {
        draw_panel(area, panel, x_label).map_err(draw_err(path))?;
    }
    root.present().map_err(draw_err(path))?;
    Ok(())
}

fn draw_panel(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    panel: &Panel,
    x_label: &str,
) -> Result<(), Box<dyn std::error::Error>> {
    let x_range = range(
        panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0)),
    );
    let y_range = range(
        panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1)),
    );
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(panel.y_label.as_str())
        .label_style(font(15.0))
        .axis_desc_style(font(17.0))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for s in &panel.series {
        let color = s.color;
        let style = ShapeStyle::from(&color).stroke_width(2);
        // Break lines at non-finite points (diverged flights end early anyway).
        let segments = s.points.split(|p| !p.1.is_finite() || !p.0.is_finite());
        let mut first = true;
        for segment in segments {
            let points = segment.to_vec();
            let anno = if s.dashed {
                chart.draw_series(DashedLineSeries::new(points, 8, 5, style))?
            } else {
                chart.draw_series(LineSeries::new(points, style))?
            };
            if first {
                first = false;
                anno.label(s.label.as_str()).legend(move |(x, y)| {
                    PathElement::new(
                        vec![(x, y), (x + 20, y)],
                        ShapeStyle::from(&color).stroke_width(2),
                    )
                });
            }
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(font(14.0))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

/// The paper's figures from `report` into `out`: `fig6_mfs_it2.png`,
/// `fig6_surface_t1.png`, `fig6_surface_it2_bmm.png`, `fig6_surface_it2_km.png`,
/// `fig7_position.png`, `fig8_errors.png`, `fig9_attitude.png`, `fig10_path3d.png`,
/// `fig11_rmse.png` (tuned gains), and Figs. 7-11 again with hand-set gains,
/// `fig7_position_hand.png` to `fig11_rmse_hand.png`.
///
/// # Errors
/// When a figure cannot be drawn or written.
pub fn paper_figures(
    report: &PaperReport,
    setup: &Setup,
    out: &Path,
) -> anyhow::Result<Vec<PathBuf>> {
    let mut files = fig6(setup, out)?;
    files.extend(flight_figures(report, GainSource::Tuned, out)?);
    files.extend(flight_figures(report, GainSource::Hand, out)?);
    Ok(files)
}

/// Figs. 7-11 for the flights of one gain source (unlimited rotors, main inversion);
/// hand-set ones get the suffix `_hand`.
fn flight_figures(
    report: &PaperReport,
    source: GainSource,
    out: &Path,
) -> anyhow::Result<Vec<PathBuf>> {
    let (flights, suffix) = match source {
        GainSource::Tuned => (&report.flights, ""),
        GainSource::Hand => (&report.hand_flights, "_hand"),
    };
    let setting = format!("{} gains, unlimited rotors", source.label());
    let mut files = Vec::new();
    let reference = flights
        .iter()
        .max_by_key(|(_, f)| f.t.len())
        .map(|(_, f)| f)
        .context("no flight to draw")?;
    let names = ["x (m)", "y (m)", "z (m)"];
    // Fig. 7: positions against the reference.
    let panels: Vec<Panel> = (0..3)
        .map(|axis| {
            let mut series = vec![Series {
                label: String::from("reference"),
                color: BLACK,
                dashed: true,
                points: reference
                    .t
                    .iter()
                    .zip(&reference.reference)
                    .map(|(t, r)| (*t, r.position[axis]))
                    .collect(),
            }];
            series.extend(family_series(flights, |s, _| s[idx::X + axis]));
            Panel {
                y_label: names[axis].to_string(),
                series,
            }
        })
        .collect();
    let path = out.join(format!("fig7_position{suffix}.png"));
    stacked(
        &path,
        &format!("Fig. 7: position tracking ({setting})"),
        "t (s)",
        &panels,
    )?;
    files.push(path);
    // Fig. 8: errors.
    let names = ["e_x (m)", "e_y (m)", "e_z (m)"];
    let panels: Vec<Panel> = (0..3)
        .map(|axis| Panel {
            y_label: names[axis].to_string(),
            series: family_series(flights, |s, r| r.position[axis] - s[idx::X + axis]),
        })
        .collect();
    let path = out.join(format!("fig8_errors{suffix}.png"));
    stacked(
        &path,
        &format!("Fig. 8: position errors ({setting})"),
        "t (s)",
        &panels,
    )?;
    files.push(path);
    // Fig. 9: attitude, with yaw reference.
    let names = ["phi (rad)", "theta (rad)", "psi (rad)"];
    let panels: Vec<Panel> = (0..3)
        .map(|axis| {
            let mut series = Vec::new();
            if axis == 2 {
                series.push(Series {
                    label: String::from("psi_d"),
                    color: BLACK,
                    dashed: true,
                    points: reference
                        .t
                        .iter()
                        .zip(&reference.reference)
                        .map(|(t, r)| (*t, r.psi))
                        .collect(),
                });
            }
            series.extend(family_series(flights, |s, _| s[idx::PHI + axis]));
            Panel {
                y_label: names[axis].to_string(),
                series,
            }
        })
        .collect();
    let path = out.join(format!("fig9_attitude{suffix}.png"));
    stacked(
        &path,
        &format!("Fig. 9: attitude ({setting})"),
        "t (s)",
        &panels,
    )?;
    files.push(path);
    let path = out.join(format!("fig10_path3d{suffix}.png"));
    path3d(flights, &format!("Fig. 10: 3D path ({setting})"), &path)?;
    files.push(path);
    let path = out.join(format!("fig11_rmse{suffix}.png"));
    rmse_bars(
        report,
        source,
        &format!("Fig. 11: RMSE per axis ({setting})"),
        &path,
    )?;
    files.push(path);
    Ok(files)
}

/// One series per controller of `value(state, reference)` against time.
fn family_series(
    flights: &[(Family, Flight)],
    value: impl Fn(&StateVector, &Reference) -> f64,
) -> Vec<Series> {
    flights
        .iter()
        .map(|(family, f)| Series {
            label: family.label().to_string(),
            color: color(*family),
            dashed: false,
            points: f
                .t
                .iter()
                .zip(&f.state)
                .zip(&f.reference)
                .map(|((t, s), r)| (*t, value(s, r)))
                .collect(),
        })
        .collect()
}

/// Fig. 6 with the root crate's plots: the IT2 input terms (upper and lower membership)
/// and the control surfaces of the T1, IT2 (BMM) and IT2 (KM) controllers.
fn fig6(setup: &Setup, out: &Path) -> anyhow::Result<Vec<PathBuf>> {
    use fuzzy_core::TypeReducer;
    use fuzzy_toolkit::plot::{self, SurfaceOptions, TermsOptions};
    let load = |c: &crate::controller::fuzzy::FuzzyController| {
        fuzzy_dsl::load_str(c.source(), c.name(), &[])
            .map_err(|e| anyhow!("{}", fuzzy_dsl::render(&e, c.source())))
    };
    let it2 = load(&setup.controllers.it2)?;
    let t1 = load(&setup.controllers.t1)?;
    let mut files = Vec::new();
    let path = out.join("fig6_mfs_it2.png");
    plot::terms(
        &it2,
        &TermsOptions {
            var: Some(String::from("E")),
            ..TermsOptions::default()
        },
        &path,
    )?;
    files.push(path);
    for (system, reducer, name) in [
        (&t1, None, "fig6_surface_t1.png"),
        (&it2, None, "fig6_surface_it2_bmm.png"),
        (
            &it2,
            Some(TypeReducer::KarnikMendel),
            "fig6_surface_it2_km.png",
        ),
    ] {
        let path = out.join(name);
        plot::surface(
            system,
            &SurfaceOptions {
                reducer,
                ..SurfaceOptions::default()
            },
            &path,
        )?;
        files.push(path);
    }
    Ok(files)
}

/// Fig. 10: 3D paths against the helix.
fn path3d(flights: &[(Family, Flight)], title: &str, path: &Path) -> anyhow::Result<()> {
    ensure_font()?;
    let root = BitMapBackend::new(path, (1000, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err(path))?;
    let all = || flights.iter().flat_map(|(_, f)| f.state.iter());
    let xr = range(all().map(|s| s[idx::X]));
    let yr = range(all().map(|s| s[idx::Y]));
    let zr = range(all().map(|s| s[idx::Z]));
    let mut chart = ChartBuilder::on(&root)
        .caption(title, font(26.0))
        .margin(20)
        .build_cartesian_3d(xr.0..xr.1, zr.0..zr.1, yr.0..yr.1)
        .map_err(draw_err(path))?;
    chart.with_projection(|mut p| {
        p.pitch = 0.35;
        p.yaw = 0.6;
        p.scale = 0.85;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .label_style(font(14.0))
        .light_grid_style(RGBColor(235, 235, 235))
        .max_light_lines(3)
        .draw()
        .map_err(draw_err(path))?;
    if let Some((_, f)) = flights.first() {
        chart
            .draw_series(LineSeries::new(
                f.reference
                    .iter()
                    .map(|r| (r.position[0], r.position[2], r.position[1])),
                ShapeStyle::from(&BLACK).stroke_width(1),
            ))
            .map_err(draw_err(path))?
            .label("reference")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    }
    for (family, f) in flights {
        let c = color(*family);
        chart
            .draw_series(LineSeries::new(
                f.state.iter().map(|s| (s[idx::X], s[idx::Z], s[idx::Y])),
                ShapeStyle::from(&c).stroke_width(2),
            ))
            .map_err(draw_err(path))?
            .label(family.label())
            .legend(move |(x, y)| {
                PathElement::new(
                    vec![(x, y), (x + 20, y)],
                    ShapeStyle::from(&c).stroke_width(2),
                )
            });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(font(15.0))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(draw_err(path))?;
    root.present().map_err(draw_err(path))?;
    Ok(())
}

/// Fig. 11: RMSE bars per axis: the paper's Table 3, ours over the whole run and ours for
/// t >= 5 s (gains of `source`, unlimited rotors, main inversion).
fn rmse_bars(
    report: &PaperReport,
    source: GainSource,
    title: &str,
    path: &Path,
) -> anyhow::Result<()> {
    ensure_font()?;
    let root = BitMapBackend::new(path, (WIDTH, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err(path))?;
    let root = root.titled(title, font(24.0)).map_err(draw_err(path))?;
    let areas = root.split_evenly((1, 3));
    let panels: [(&str, Bars); 3] = [
        (
            "paper's Table 3 (quoted)",
            [Family::Pid, Family::T1Fpd, Family::It2FpdBmm]
                .iter()
                .filter_map(|&f| f.paper_rmse().map(|r| (f, r)))
                .collect(),
        ),
        (
            "ours, whole run",
            Family::ALL
                .iter()
                .filter_map(|&f| {
                    report
                        .row(f, source, Actuators::Unlimited, report.inversion)
                        .map(|r| (f, r.outcome.rmse))
                })
                .collect(),
        ),
        (
            "ours, t >= 5 s",
            Family::ALL
                .iter()
                .filter_map(|&f| {
                    report
                        .row(f, source, Actuators::Unlimited, report.inversion)
                        .map(|r| (f, r.outcome.rmse_after))
                })
                .collect(),
        ),
    ];
    for (area, (title, bars)) in areas.iter().zip(&panels) {
        bar_panel(area, title, bars).map_err(draw_err(path))?;
    }
    root.present().map_err(draw_err(path))?;
    Ok(())
}

fn bar_panel(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    title: &str,
    bars: &[(Family, [f64; 3])],
) -> Result<(), Box<dyn std::error::Error>> {
    let top = bars
        .iter()
        .flat_map(|(_, r)| r.iter().copied())
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max)
        .max(1e-6)
        * 1.1;
    let n = bars.len().max(1) as f64;
    let mut chart = ChartBuilder::on(area)
        .caption(title, font(18.0))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..3.0, 0.0..top)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(7)
        .x_label_formatter(&|x: &f64| match (x * 2.0).round() as i64 {
            1 => String::from("x"),
            3 => String::from("y"),
            5 => String::from("z"),
            _ => String::new(),
        })
        .y_desc("RMSE (m)")
        .label_style(font(14.0))
        .axis_desc_style(font(15.0))
        .draw()?;
    for (i, (family, rmse)) in bars.iter().enumerate() {
        let c = color(*family);
        let width = 0.8 / n;
        chart
            .draw_series((0..3).filter(|a| rmse[*a].is_finite()).map(|axis| {
                let x0 = axis as f64 + 0.1 + width * i as f64;
                Rectangle::new([(x0, 0.0), (x0 + width * 0.9, rmse[axis])], c.filled())
            }))?
            .label(family.label())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], c.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(font(13.0))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

/// A short label for crowded axes.
fn short_label(family: Family) -> &'static str {
    match family {
        Family::Pid => "PID",
        Family::T1Fpd => "T1-FPD",
        Family::It2FpdBmm => "IT2 BMM",
        Family::It2FpdKm => "IT2 KM",
        Family::It2Fpid => "IT2-FPID",
    }
}

/// Box plot of the norm RMSE per controller (whole run and t >= 5 s), completed runs.
///
/// # Errors
/// When the figure cannot be drawn or written.
pub fn robustness_box(report: &RobustnessReport, path: &Path) -> anyhow::Result<()> {
    ensure_font()?;
    let root = BitMapBackend::new(path, (WIDTH, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err(path))?;
    let title = format!(
        "Monte Carlo, {} runs, {} gains, {}: norm RMSE of completed runs (worst in robustness.md)",
        report.options.runs,
        report.options.source.label(),
        report.options.actuators.label()
    );
    let root = root.titled(&title, font(22.0)).map_err(draw_err(path))?;
    let areas = root.split_evenly((1, 2));
    for (panel, area) in areas.iter().enumerate() {
        let values: Vec<Vec<f32>> = report
            .families
            .iter()
            .enumerate()
            .map(|(f, _)| {
                report
                    .outcomes
                    .iter()
                    .map(|row| &row[f])
                    .filter(|o| o.completed())
                    .map(|o| if panel == 0 { o.total() } else { o.total_after() } as f32)
                    .collect()
            })
            .collect();
        // The axis ends at the highest upper whisker (1.5 IQR fence): the worst runs are
        // in robustness.md, and drawing them would squash every box.
        let top = values
            .iter()
            .filter(|v| !v.is_empty())
            .map(|v| Quartiles::new(v).values()[4])
            .filter(|v| v.is_finite())
            .fold(0.0f32, f32::max)
            .max(1e-6)
            * 1.1;
        let labels: Vec<String> = report
            .families
            .iter()
            .zip(&report.summaries)
            .map(|(f, s)| format!("{} ({} div.)", short_label(*f), s.diverged))
            .collect();
        let mut chart = ChartBuilder::on(area)
            .caption(
                if panel == 0 { "whole run" } else { "t >= 5 s" },
                font(18.0),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(labels.as_slice().into_segmented(), 0.0f32..top)
            .map_err(draw_err(path))?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_label_formatter(&|v: &SegmentValue<&String>| match v {
                SegmentValue::CenterOf(label) => (*label).clone(),
                _ => String::new(),
            })
            .y_desc("norm RMSE (m)")
            .label_style(font(12.0))
            .axis_desc_style(font(15.0))
            .draw()
            .map_err(draw_err(path))?;
        for ((label, v), family) in labels.iter().zip(&values).zip(&report.families) {
            if v.is_empty() {
                continue;
            }
            let quartiles = Quartiles::new(v);
            chart
                .draw_series(std::iter::once(
                    Boxplot::new_vertical(SegmentValue::CenterOf(label), &quartiles)
                        .width(40)
                        .style(ShapeStyle::from(&color(*family)).stroke_width(2)),
                ))
                .map_err(draw_err(path))?;
        }
    }
    root.present().map_err(draw_err(path))?;
    Ok(())
}

/// The FOU sweep: norm RMSE against alpha, one curve per beta (whole run and t >= 5 s).
///
/// # Errors
/// When the figure cannot be drawn or written.
pub fn fou(points: &[FouPoint], path: &Path) -> anyhow::Result<()> {
    let mut betas: Vec<f64> = points.iter().map(|p| p.beta).collect();
    betas.sort_by(f64::total_cmp);
    betas.dedup();
    let ramp = |i: usize| {
        let t = if betas.len() > 1 {
            i as f64 / (betas.len() - 1) as f64
        } else {
            0.0
        };
        RGBColor(
            (30.0 + 200.0 * t) as u8,
            (80.0 + 60.0 * (1.0 - t)) as u8,
            (220.0 - 180.0 * t) as u8,
        )
    };
    let panels: Vec<Panel> = [false, true]
        .iter()
        .map(|&after| Panel {
            y_label: if after {
                "log10 norm RMSE, t >= 5 s (m)"
            } else {
                "log10 norm RMSE, whole run (m)"
            }
            .to_string(),
            series: betas
                .iter()
                .enumerate()
                .map(|(i, &beta)| Series {
                    label: format!("beta = {beta:.2}"),
                    color: ramp(i),
                    dashed: false,
                    points: points
                        .iter()
                        .filter(|p| p.beta == beta)
                        .map(|p| {
                            let r = if after {
                                p.outcome.rmse_after
                            } else {
                                p.outcome.rmse
                            };
                            (
                                p.alpha,
                                if p.outcome.completed() {
                                    norm(&r).log10()
                                } else {
                                    f64::NAN
                                },
                            )
                        })
                        .collect(),
                })
                .collect(),
        })
        .collect();
    stacked(
        path,
        "IT2-FPD: RMSE against alpha (FOU) and beta (BMM); gaps: diverged",
        "alpha",
        &panels,
    )
}
