//! The accuracy/cost plots: error against time per tick a scene, and error over the ticks of
//! the scene that stops halfway.

use super::*;

/// Per scene, FLIP error against R(t) over cost (the Pareto front of the methods); and the
/// error of every method over the ticks of the scene that stops halfway.
/// One method on one scene: its time per tick against full redraw and its mean errors.
pub(super) struct Point {
    pub scene: String,
    pub method: String,
    /// Median time per tick / full redraw's.
    pub ratio: f64,
    /// Mean FLIP against R(t) (NaN when FLIP was left out).
    pub flip_r: f64,
    /// Mean PSNR against R(t), exact ticks counted as 99 dB.
    pub psnr_r: f64,
}

/// Writes the error-against-time plot of each scene, and the stopping scene's curves when it
/// ran: FLIP against R(t) when `flip`, else PSNR against R(t).
pub(super) fn plots(
    out: &Path,
    scenes: &[&str],
    summary: &[Point],
    stop_curves: &[(String, Vec<f64>)],
    flip: bool,
) -> Result<(), String> {
    use plotters::prelude::*;
    static FONT: &[u8] = epaint_default_fonts::UBUNTU_LIGHT;
    // Registering twice (a second run in one process) is harmless.
    let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    let err = |e: &dyn std::fmt::Display| format!("plot: {e}");
    let y_desc = match flip {
        true => "mean FLIP against R(t)",
        false => "mean PSNR against R(t), dB (exact = 99)",
    };
    for &scene in scenes {
        let points: Vec<(f64, f64, &str)> = summary
            .iter()
            .filter(|p| p.scene == scene)
            .map(|p| {
                (
                    p.ratio,
                    if flip { p.flip_r } else { p.psnr_r },
                    p.method.as_str(),
                )
            })
            .collect();
        let max_x = points.iter().map(|p| p.0).fold(1.0, f64::max) * 1.1;
        let max_y = points.iter().map(|p| p.1).fold(0.01, f64::max) * 1.15;
        for svg in [true, false] {
            let path = out.join(format!(
                "pareto-{scene}.{}",
                if svg { "svg" } else { "png" }
            ));
            macro_rules! draw {
                ($root:expr) => {{
                    let root = $root.into_drawing_area();
                    root.fill(&WHITE).map_err(|e| err(&e))?;
                    let mut chart = ChartBuilder::on(&root)
                        .caption(
                            format!("{scene}: error against time per tick"),
                            ("sans-serif", 20),
                        )
                        .margin(12)
                        .x_label_area_size(36)
                        .y_label_area_size(56)
                        .build_cartesian_2d(0.0..max_x, 0.0..max_y)
                        .map_err(|e| err(&e))?;
                    chart
                        .configure_mesh()
                        .x_desc("time per tick / full redraw")
                        .y_desc(y_desc)
                        .label_style(("sans-serif", 13))
                        .draw()
                        .map_err(|e| err(&e))?;
                    for (k, p) in points.iter().enumerate() {
                        let colour = Palette99::pick(k).to_rgba();
                        chart
                            .draw_series(std::iter::once(Circle::new(
                                (p.0, p.1),
                                5,
                                colour.filled(),
                            )))
                            .map_err(|e| err(&e))?
                            .label(p.2.to_string())
                            .legend(move |(x, y)| Circle::new((x, y), 4, colour.filled()));
                    }
                    chart
                        .configure_series_labels()
                        .background_style(WHITE.mix(0.85))
                        .border_style(BLACK)
                        .label_font(("sans-serif", 12))
                        .draw()
                        .map_err(|e| err(&e))?;
                    root.present().map_err(|e| err(&e))?;
                }};
            }
            if svg {
                draw!(SVGBackend::new(&path, (760, 480)));
            } else {
                draw!(BitMapBackend::new(&path, (760, 480)));
            }
        }
    }
    // The scene that stops halfway was not run (`--scene` chose others): no curves to draw.
    if stop_curves.is_empty() {
        return Ok(());
    }
    let ticks = stop_curves.first().map_or(1, |c| c.1.len());
    let max_y = stop_curves
        .iter()
        .flat_map(|c| c.1.iter().copied())
        .fold(0.01f64, f64::max)
        * 1.1;
    for svg in [true, false] {
        let path = out.join(format!(
            "drag-stops-over-time.{}",
            if svg { "svg" } else { "png" }
        ));
        macro_rules! draw {
            ($root:expr) => {{
                let root = $root.into_drawing_area();
                root.fill(&WHITE).map_err(|e| err(&e))?;
                let mut chart = ChartBuilder::on(&root)
                    .caption(
                        "drag-stops: error against R(t) over the ticks (motion stops halfway)",
                        ("sans-serif", 18),
                    )
                    .margin(12)
                    .x_label_area_size(36)
                    .y_label_area_size(56)
                    .build_cartesian_2d(0..ticks, 0.0f64..max_y)
                    .map_err(|e| err(&e))?;
                chart
                    .configure_mesh()
                    .x_desc("tick")
                    .y_desc(y_desc)
                    .label_style(("sans-serif", 13))
                    .draw()
                    .map_err(|e| err(&e))?;
                for (k, (name, curve)) in stop_curves.iter().enumerate() {
                    let colour = Palette99::pick(k).to_rgba();
                    chart
                        .draw_series(LineSeries::new(
                            curve.iter().enumerate().map(|(t, &v)| (t, v)),
                            colour.stroke_width(2),
                        ))
                        .map_err(|e| err(&e))?
                        .label(name.clone())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 16, y)], colour.stroke_width(2))
                        });
                }
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .label_font(("sans-serif", 12))
                    .draw()
                    .map_err(|e| err(&e))?;
                root.present().map_err(|e| err(&e))?;
            }};
        }
        if svg {
            draw!(SVGBackend::new(&path, (900, 500)));
        } else {
            draw!(BitMapBackend::new(&path, (900, 500)));
        }
    }
    Ok(())
}
