//! The paper's Fig. 4: Cartesian position error (CPE) of the iterative inverse per iteration,
//! on a log scale in millimetres, one line per solution branch.

use std::path::Path;

use anyhow::{Result, ensure};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::{
    Axes, BACKGROUND, Dash, Drawing, Figure, INK, Legend, LegendEntry, Line, Marker, PALETTE,
    Shape, Symbol, TITLE_SIZE, draw_line, draw_marker, draw_text, labelled_linear_ticks, log_ticks,
    quantity, render, sci, text,
};

/// CPE values at or below this (metres), including exact zeros, are drawn at this level as
/// hollow markers, so a branch that converged exactly does not break the log scale.
pub(crate) const CPE_FLOOR_M: f64 = 1e-16;

/// Everything the convergence plot shows.
#[derive(Debug, Clone, Default)]
pub(crate) struct ConvergenceData {
    /// Title above the plot.
    pub title: String,
    /// One entry per branch: its legend label and its CPE after iterations 1, 2, ... in
    /// metres. Non-finite values are left out (the line is broken there).
    pub series: Vec<(String, Vec<f64>)>,
    /// The termination tolerance ε in metres, drawn as a dashed line.
    pub tolerance: Option<f64>,
    /// A labelled reference level in metres, drawn dotted, e.g.
    /// `("offset L = 41 mm", 0.041)` (the CPE after the first iteration).
    pub reference: Option<(String, f64)>,
}

/// Writes the convergence plot to `path` (`.svg` or `.png`).
pub(crate) fn convergence(path: &Path, data: &ConvergenceData) -> Result<()> {
    render(path, data)
}

/// Figure size (px).
const WIDTH: u32 = 1000;
const HEIGHT: u32 = 700;

/// log₁₀ of a CPE in millimetres, clamped at the floor; `None` if not finite. The flag says
/// whether it was clamped.
fn log_mm(cpe_m: f64) -> Option<(f64, bool)> {
    if !cpe_m.is_finite() {
        return None;
    }
    let clamped = cpe_m <= CPE_FLOOR_M;
    Some(((cpe_m.max(CPE_FLOOR_M) * 1e3).log10(), clamped))
}

/// Style of the tolerance line.
fn tolerance_line() -> Line {
    Line {
        colour: INK,
        width: 2,
        dash: Dash::Dashed,
        halo: false,
    }
}

/// Style of the reference line.
fn reference_line() -> Line {
    Line {
        colour: RGBColor(110, 110, 110),
        width: 2,
        dash: Dash::Dotted,
        halo: false,
    }
}

/// Style of branch `k`'s line.
fn series_line(k: usize) -> Line {
    Line {
        colour: PALETTE[k % PALETTE.len()],
        width: 2,
        dash: Dash::Solid,
        halo: false,
    }
}

/// Marker of branch `k` (hollow when the value was clamped at the floor).
fn series_marker(k: usize, clamped: bool) -> Marker {
    let colour = PALETTE[k % PALETTE.len()];
    Marker {
        shape: Shape::ALL[k % Shape::ALL.len()],
        radius: 5,
        fill: if clamped { None } else { Some(colour) },
        edge: colour,
    }
}

impl ConvergenceData {
    /// Iterations on the x axis (the longest series).
    fn iterations(&self) -> usize {
        self.series.iter().map(|(_, s)| s.len()).max().unwrap_or(0)
    }

    /// The y range in log₁₀ mm, whole decades with some room around the data.
    fn y_range(&self) -> (f64, f64) {
        let mut levels: Vec<f64> = self
            .series
            .iter()
            .flat_map(|(_, s)| s.iter().filter_map(|&v| log_mm(v).map(|p| p.0)))
            .collect();
        levels.extend(self.tolerance.and_then(log_mm).map(|p| p.0));
        levels.extend(
            self.reference
                .as_ref()
                .and_then(|r| log_mm(r.1))
                .map(|p| p.0),
        );
        let lo = levels.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = levels.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        ((lo - 0.3).floor(), (hi + 0.3).ceil())
    }

    /// Whether any drawn value was clamped at the floor.
    fn any_clamped(&self) -> bool {
        self.series
            .iter()
            .flat_map(|(_, s)| s.iter())
            .any(|&v| log_mm(v).is_some_and(|p| p.1))
    }

    /// The legend entries.
    fn legend(&self) -> Legend {
        let mut entries: Vec<LegendEntry> = self
            .series
            .iter()
            .enumerate()
            .map(|(k, (label, _))| LegendEntry {
                symbol: Symbol {
                    line: Some(series_line(k)),
                    marker: Some(series_marker(k, false)),
                    swatch: None,
                },
                label: label.clone(),
            })
            .collect();
        if let Some(t) = self.tolerance {
            entries.push(LegendEntry {
                symbol: Symbol {
                    line: Some(tolerance_line()),
                    ..Symbol::default()
                },
                label: format!("tolerance ε = {} mm", quantity(t * 1e3)),
            });
        }
        if let Some((label, _)) = &self.reference {
            entries.push(LegendEntry {
                symbol: Symbol {
                    line: Some(reference_line()),
                    ..Symbol::default()
                },
                label: label.clone(),
            });
        }
        if self.any_clamped() {
            entries.push(LegendEntry {
                symbol: Symbol {
                    marker: Some(Marker {
                        shape: Shape::Circle,
                        radius: 5,
                        fill: None,
                        edge: INK,
                    }),
                    ..Symbol::default()
                },
                label: format!("CPE ≤ {} mm (drawn at the floor)", sci(CPE_FLOOR_M * 1e3)),
            });
        }
        Legend { entries }
    }
}

impl Figure for ConvergenceData {
    fn size(&self) -> (u32, u32) {
        (WIDTH, HEIGHT)
    }

    fn validate(&self) -> Result<()> {
        ensure!(
            self.series
                .iter()
                .flat_map(|(_, s)| s.iter())
                .any(|v| v.is_finite()),
            "convergence plot `{}` has no finite CPE values",
            self.title
        );
        if let Some(t) = self.tolerance {
            ensure!(
                t.is_finite() && t > 0.0,
                "convergence tolerance must be positive, got {t}"
            );
        }
        if let Some((label, v)) = &self.reference {
            ensure!(
                v.is_finite() && *v > 0.0,
                "convergence reference level `{label}` must be positive, got {v}"
            );
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let (w, h) = (WIDTH as i32, HEIGHT as i32);
        root.fill(&BACKGROUND).drawing()?;
        let title_h = 56;
        draw_text(
            root,
            &self.title,
            &text(TITLE_SIZE),
            (w / 2, 16),
            HPos::Center,
            VPos::Top,
        )?;
        let legend = self.legend();
        let legend_h = legend.height(root, w - 40)?;
        let chart_area = root.clone().shrink(
            (0, title_h),
            (w as u32, (h - title_h - legend_h - 20).max(100) as u32),
        );

        let n = self.iterations().max(1);
        let (ylo, yhi) = self.y_range();
        let (y_ticks, y_minor) = log_ticks(ylo, yhi, 9);
        let chart = ChartBuilder::on(&chart_area)
            .margin_left(130)
            .margin_right(30)
            .margin_top(6)
            .margin_bottom(74)
            .build_cartesian_2d(0.5..n as f64 + 0.5, ylo..yhi)
            .drawing()?;
        let axes = Axes {
            x_ticks: labelled_linear_ticks(1.0, n as f64, 16, true),
            y_ticks,
            y_minor,
            x_desc: "iteration N".to_owned(),
            y_desc: "CPE (mm), log scale".to_owned(),
            grid: true,
        };
        let bounds = (0.5, n as f64 + 0.5, ylo, yhi);
        let px = |x: f64, y: f64| chart.backend_coord(&(x, y));
        axes.draw_grid(root, &px, bounds)?;
        let (x_left, x_right) = (0.5, n as f64 + 0.5);
        if let Some((y, _)) = self.reference.as_ref().and_then(|r| log_mm(r.1)) {
            draw_line(root, &[px(x_left, y), px(x_right, y)], &reference_line())?;
        }
        if let Some(t) = self.tolerance.and_then(log_mm) {
            draw_line(
                root,
                &[px(x_left, t.0), px(x_right, t.0)],
                &tolerance_line(),
            )?;
        }
        for (k, (_, cpe)) in self.series.iter().enumerate() {
            let style = series_line(k);
            let mut run: Vec<(i32, i32)> = Vec::new();
            for (i, &v) in cpe.iter().enumerate() {
                match log_mm(v) {
                    Some((y, _)) => run.push(px((i + 1) as f64, y)),
                    None => draw_line(root, &std::mem::take(&mut run), &style)?,
                }
            }
            draw_line(root, &run, &style)?;
        }
        for (k, (_, cpe)) in self.series.iter().enumerate() {
            for (i, &v) in cpe.iter().enumerate() {
                if let Some((y, clamped)) = log_mm(v) {
                    draw_marker(root, px((i + 1) as f64, y), &series_marker(k, clamped))?;
                }
            }
        }

        axes.draw_frame(root, &px, bounds)?;
        if legend_h > 0 {
            legend.draw(root, 20, w - 20, h - legend_h - 10)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{Expected, assert_writes_svg_and_png, sample_dir};
    use super::*;

    /// CPE sequences like the paper's Fig. 4: L after the first iteration, then roughly a
    /// factor L/(2r) per iteration.
    fn fig4() -> ConvergenceData {
        let branch = |ratio: f64, n: usize| -> Vec<f64> {
            (0..n).map(|k| 0.041 * ratio.powi(k as i32)).collect()
        };
        let mut exact = branch(0.03, 8);
        exact.push(0.0);
        ConvergenceData {
            title: "Convergence of the iterative inverse (Fig. 4)".into(),
            series: vec![
                ("cylindrical".into(), branch(0.0205, 8)),
                ("spherical".into(), exact),
                ("articulated".into(), branch(0.1, 14)),
            ],
            tolerance: Some(1e-9),
            reference: Some(("offset L = 41 mm".into(), 0.041)),
        }
    }

    #[test]
    fn log_mm_clamps_zero_and_negative() {
        assert_eq!(log_mm(0.041).map(|p| p.1), Some(false));
        assert!((log_mm(0.001).unwrap().0 - 0.0).abs() < 1e-12);
        assert_eq!(log_mm(0.0), Some(((CPE_FLOOR_M * 1e3).log10(), true)));
        assert_eq!(log_mm(-1.0), log_mm(0.0));
        assert_eq!(log_mm(f64::NAN), None);
    }

    #[test]
    fn writes_svg_and_png() {
        let dir = tempfile::tempdir().unwrap();
        let data = fig4();
        assert_writes_svg_and_png(
            dir.path(),
            "fig4",
            |path| convergence(path, &data),
            &Expected {
                svg_min_bytes: 5_000,
                svg_labels: &[
                    "CPE (mm), log scale",
                    "iteration N",
                    "spherical",
                    "offset L = 41 mm",
                    "tolerance ε = 10⁻⁶ mm",
                ],
                png_min_bytes: 10_000,
                png_size: (WIDTH, HEIGHT),
            },
        );
    }

    #[test]
    fn bad_input_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let e = convergence(&dir.path().join("fig4.gif"), &fig4()).unwrap_err();
        assert!(e.to_string().contains(".gif"), "{e}");
        let empty = ConvergenceData {
            title: "empty".into(),
            series: vec![("a".into(), vec![]), ("b".into(), vec![f64::NAN])],
            ..ConvergenceData::default()
        };
        assert!(convergence(&dir.path().join("e.svg"), &empty).is_err());
        let mut bad_tol = fig4();
        bad_tol.tolerance = Some(0.0);
        assert!(convergence(&dir.path().join("t.svg"), &bad_tol).is_err());
    }

    #[test]
    fn edge_cases_draw() {
        let dir = tempfile::tempdir().unwrap();
        let cases = [
            vec![("one point".to_owned(), vec![0.041])],
            vec![("all zero".to_owned(), vec![0.0, 0.0, -0.0])],
            vec![("gap".to_owned(), vec![0.041, f64::NAN, 1e-5, f64::INFINITY])],
            (0..16)
                .map(|k| {
                    (
                        format!("branch {k}"),
                        vec![0.041, 1e-3 * (k + 1) as f64, 1e-6],
                    )
                })
                .collect(),
        ];
        for (i, series) in cases.into_iter().enumerate() {
            let data = ConvergenceData {
                title: format!("case {i}"),
                series,
                ..ConvergenceData::default()
            };
            convergence(&dir.path().join(format!("c{i}.svg")), &data).unwrap();
            convergence(&dir.path().join(format!("c{i}.png")), &data).unwrap();
        }
    }

    /// Renders the sample plots for visual inspection (into `$KIN_PLOT_SAMPLES` if set).
    #[test]
    fn sample_convergence() {
        let (_tmp, out) = sample_dir();
        convergence(&out.join("convergence.png"), &fig4()).unwrap();
        convergence(&out.join("convergence.svg"), &fig4()).unwrap();
        let many = ConvergenceData {
            title: "Articulated arm: 16 branches".into(),
            series: (0..16)
                .map(|k| {
                    let ratio = 0.02 + 0.01 * k as f64;
                    (
                        format!("branch {}", k + 1),
                        (0..(6 + k % 5)).map(|i| 0.041 * ratio.powi(i)).collect(),
                    )
                })
                .collect(),
            tolerance: Some(1e-12),
            reference: Some(("offset L = 41 mm".into(), 0.041)),
        };
        convergence(&out.join("convergence-16.png"), &many).unwrap();
    }
}
