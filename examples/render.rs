//! Headless renderer: renders a scene or an SVG through frameless and writes the display after
//! every tick as PNG (and, with `--reference`, full redraw at the same tick time).
//!
//! cargo run --release --all-features --example render -- --scene drag --grid 2 --ticks 8 --out out/drag --reference

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use frameless::testing::scenes::{self, Scene, SceneOptions};
use frameless::testing::{RgbaImage, diff};
use frameless::variant::{Hole, HoleMode, TemporalFilter};
use frameless::{Compositor, Settings, Size, Variant};

#[path = "common/cli.rs"]
#[allow(dead_code, reason = "shared by the examples, each uses a part")]
mod cli;

#[path = "common/egui_scene.rs"]
#[allow(
    dead_code,
    reason = "shared by the examples and tests, each uses a part"
)]
mod egui_scene;
#[path = "common/svg.rs"]
#[allow(
    dead_code,
    reason = "shared by the examples and tests, each uses a part"
)]
mod svg;
use svg::SvgScene;

/// Render a scene through practically frameless rendering, one PNG per tick.
#[derive(Parser, Debug)]
#[command(
    long_about = None,
    after_help = "Exit status: 0 on success, 2 for a usage error (a bad or unknown value, a flag \
                  that does not apply to the scene), 1 when rendering or writing fails."
)]
struct Cli {
    /// Built-in scene: still, drag, spin, fade, layers, egui-demo, egui-gallery or egui-drag.
    #[arg(long, conflicts_with = "svg")]
    scene: Option<String>,
    /// Render an SVG file instead of a built-in scene (size defaults to the SVG's own).
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Display size, WIDTHxHEIGHT. Default: the SVG's own, 1280x720 for the egui scenes,
    /// 480x270 for the others.
    #[arg(long, value_parser = cli::parse_size)]
    size: Option<Size>,
    /// Grid size n: each tick renders 1/n^2 of the pixels (1 = full redraw), or auto: the
    /// grid that keeps to the budget (needs --budget-ms or --budget-pixels).
    #[arg(long, default_value = "2", value_parser = cli::parse_grid_arg)]
    grid: cli::GridArg,
    #[command(flatten)]
    budget: cli::BudgetArgs,
    /// Number of ticks to render.
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    ticks: u32,
    /// Output folder for tick-NNNN.png (and reference-NNNN.png).
    #[arg(long, default_value = "out/render")]
    out: PathBuf,
    /// Also write the full-resolution render of the same scene at the same tick time.
    #[arg(long)]
    reference: bool,
    /// Motion in pixels per tick, DX,DY (moves an SVG; sets the drag scene's speed; no other
    /// scene takes it).
    #[arg(long, value_parser = parse_velocity, allow_hyphen_values = true)]
    velocity: Option<(f32, f32)>,
    /// The size of the window that the drag scene drags, WIDTHxHEIGHT (drag only).
    #[arg(long, value_parser = cli::parse_size)]
    window: Option<Size>,
    /// Draw without anti-aliasing (tiny-skia scenes and SVG; egui scenes refuse it).
    #[arg(long)]
    no_aa: bool,
    /// Seed for the scenes' pseudo-random detail (still, layers). Default: 1.
    #[arg(long)]
    seed: Option<u64>,
    /// Also write the tick sequence as an animated GIF.
    #[arg(long)]
    gif: Option<PathBuf>,
    /// Track damage: paint only what changed, and refine still regions to exactly what full
    /// redraw shows. `reported` (the default): what the scene reports; `auto`: found by
    /// comparing each tick's drawing calls with the last (the scene's reports ignored; an SVG
    /// is one call, keyed by its document and position).
    #[arg(long, value_enum, num_args = 0..=1, default_missing_value = "reported")]
    damage: Option<DamageSource>,
    /// With --damage: do not refine (the paper's plain method on the damaged tiles).
    #[arg(long, requires = "damage")]
    no_refine: bool,
    /// The paper's variant: regular grid, locally randomized grid (uses --seed),
    /// semi-transparent grid (uses --filter) or centroid bleeding hole (uses --hole, --seed).
    #[arg(long, value_enum, default_value = "regular")]
    variant: VariantName,
    /// The semi-transparent grid's temporal filter (--variant semi only). Default: ramp.
    #[arg(long, value_enum)]
    filter: Option<FilterName>,
    /// The bleeding hole's centre and radius in display pixels, X,Y,R (--variant hole only).
    /// Default: the display's centre, a quarter of its smaller side.
    #[arg(long, value_parser = parse_hole)]
    hole: Option<(f32, f32, f32)>,
    /// Inside the hole: paper (each sample writes its block) or crisp (full resolution).
    #[arg(long, value_enum)]
    hole_mode: Option<HoleModeName>,
    /// Write one CSV row per tick: tick,painted_pixels,resolved_pixels,paint_calls,
    /// presented_pixels,refined (presented: into a window buffer one present old).
    #[arg(long)]
    stats: Option<PathBuf>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum DamageSource {
    Reported,
    Auto,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum VariantName {
    Regular,
    Random,
    Semi,
    Hole,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum FilterName {
    Box,
    Ramp,
    Gentle,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum HoleModeName {
    Paper,
    Crisp,
}

fn parse_hole(s: &str) -> Result<(f32, f32, f32), String> {
    let parts: Vec<&str> = s.split(',').collect();
    let [x, y, r] = parts[..] else {
        return Err(format!("'{s}' is not X,Y,R"));
    };
    let parse = |v: &str| match v.trim().parse::<f32>() {
        Ok(f) if f.is_finite() && f.abs() <= 1e6 => Ok(f),
        _ => Err(format!(
            "'{v}' is not a finite number of at most 1e6 pixels"
        )),
    };
    let (x, y, r) = (parse(x)?, parse(y)?, parse(r)?);
    if r < 0.0 {
        return Err(format!("the radius {r} is negative"));
    }
    Ok((x, y, r))
}

/// The variant the flags ask for, or a usage error for a flag that does not apply to it.
fn variant(cli: &Cli, size: Size) -> Result<Variant, String> {
    let refuse = |flag: &str, taker: &str| Err(format!("{flag} applies to --variant {taker} only"));
    if cli.filter.is_some() && cli.variant != VariantName::Semi {
        return refuse("--filter", "semi");
    }
    if (cli.hole.is_some() || cli.hole_mode.is_some()) && cli.variant != VariantName::Hole {
        return refuse("--hole and --hole-mode", "hole");
    }
    let seed = cli.seed.unwrap_or(1);
    Ok(match cli.variant {
        VariantName::Regular => Variant::Regular,
        VariantName::Random => Variant::Random { seed },
        VariantName::Semi => Variant::Semi {
            filter: match cli.filter.unwrap_or(FilterName::Ramp) {
                FilterName::Box => TemporalFilter::Box,
                FilterName::Ramp => TemporalFilter::Ramp,
                FilterName::Gentle => TemporalFilter::Gentle,
            },
        },
        VariantName::Hole => {
            let (w, h) = (size.width() as f32, size.height() as f32);
            let (x, y, r) = cli.hole.unwrap_or((w / 2.0, h / 2.0, w.min(h) / 4.0));
            Variant::Hole(Hole {
                centre: (x, y),
                radius: r,
                mode: match cli.hole_mode.unwrap_or(HoleModeName::Paper) {
                    HoleModeName::Paper => HoleMode::Paper,
                    HoleModeName::Crisp => HoleMode::Crisp,
                },
                seed,
            })
        }
    })
}

fn parse_velocity(s: &str) -> Result<(f32, f32), String> {
    let (x, y) = s
        .split_once(',')
        .ok_or_else(|| format!("'{s}' is not DX,DY"))?;
    let parse = |v: &str| match v.trim().parse::<f32>() {
        Ok(f) if f.is_finite() && f.abs() <= 1e6 => Ok(f),
        _ => Err(format!(
            "'{v}' is not a finite number of at most 1e6 pixels per tick"
        )),
    };
    Ok((parse(x)?, parse(y)?))
}

/// Why the renderer stopped: a usage error (exit 2) or a failure while rendering (exit 1).
enum Failure {
    Usage(String),
    Run(String),
}

/// The egui scenes' default: a desktop size, where egui lays its demo out as on a desktop
/// (below about 550 points wide it switches to its narrow phone layout).
const EGUI_DEFAULT_SIZE: (u32, u32) = (1280, 720);
/// The tiny-skia scenes' default.
const DEFAULT_SIZE: (u32, u32) = (480, 270);

fn run(cli: Cli) -> Result<(), Failure> {
    let usage = Failure::Usage;
    let variant_takes_seed = matches!(cli.variant, VariantName::Random | VariantName::Hole);
    let (mut scene, size): (Box<dyn Scene>, Size) = match &cli.svg {
        Some(path) => {
            if (cli.seed.is_some() && !variant_takes_seed) || cli.window.is_some() {
                return Err(usage(
                    "--seed (but with --variant random or hole) and --window do not apply to --svg"
                        .into(),
                ));
            }
            let svg = SvgScene::load(path, cli.velocity.unwrap_or((0.0, 0.0)), !cli.no_aa)
                .map_err(usage)?;
            let size = match cli.size {
                Some(s) => s,
                None => svg.size().map_err(usage)?,
            };
            (Box::new(svg), size)
        }
        None => {
            let name = cli.scene.as_deref().unwrap_or("still");
            egui_scene::refuse_ignored_flags(
                name,
                &[
                    ("--no-aa", cli.no_aa),
                    ("--velocity", cli.velocity.is_some()),
                    ("--window", cli.window.is_some()),
                    ("--seed", cli.seed.is_some() && !variant_takes_seed),
                ],
            )
            .map_err(usage)?;
            let options = SceneOptions {
                anti_alias: !cli.no_aa,
                velocity: cli.velocity,
                window: cli.window.map(|s| (s.width() as f32, s.height() as f32)),
                seed: cli.seed.unwrap_or(1),
            };
            let default = if egui_scene::EguiUi::by_name(name).is_some() {
                EGUI_DEFAULT_SIZE
            } else {
                DEFAULT_SIZE
            };
            let size = cli
                .size
                .unwrap_or(Size::new(default.0, default.1).expect("valid"));
            (egui_scene::by_name(name, options).map_err(usage)?, size)
        }
    };
    // A GIF keeps every frame until it is written: refuse what would not fit in memory.
    const GIF_BYTES: u64 = 2 << 30;
    let gif_bytes = u64::from(cli.ticks) * size.area() as u64 * 4;
    if cli.gif.is_some() && gif_bytes > GIF_BYTES {
        return Err(usage(format!(
            "--gif would hold {} MiB of frames ({} ticks of {}x{}); at most {} MiB: use fewer --ticks or a smaller --size",
            gif_bytes >> 20,
            cli.ticks,
            size.width(),
            size.height(),
            GIF_BYTES >> 20
        )));
    }
    let too_large = |side: u32| side > u32::from(u16::MAX);
    if cli.gif.is_some() && (too_large(size.width()) || too_large(size.height())) {
        return Err(usage(format!(
            "--gif cannot hold {}x{}: a GIF is at most 65535 pixels a side",
            size.width(),
            size.height()
        )));
    }
    if cli.damage == Some(DamageSource::Auto) && scene.record(size, 0.0).is_none() {
        return Err(usage(
            "--damage auto compares drawing calls, and this scene draws none a recording holds \
             (the egui scenes find their own damage: use --damage)"
                .into(),
        ));
    }
    let variant = variant(&cli, size).map_err(usage)?;
    let settings = Settings::default()
        .with_variant(variant)
        .with_background(scene.background())
        .with_damage_tracking(cli.damage.is_some())
        .with_refinement(!cli.no_refine);
    let settings = cli.budget.apply(settings, cli.grid).map_err(usage)?;

    // Every output is checked before the first tick: a bad path fails now, not after
    // thousands of PNGs.
    let outputs = Outputs::prepare(&cli.out, cli.gif.as_deref()).map_err(Failure::Run)?;
    let mut stats = match &cli.stats {
        Some(path) => {
            let file = std::fs::File::create(path)
                .map_err(|e| Failure::Run(format!("cannot write {}: {e}", path.display())))?;
            let mut w = std::io::BufWriter::new(file);
            writeln!(
                w,
                "tick,painted_pixels,resolved_pixels,paint_calls,presented_pixels,refined"
            )
            .map_err(|e| Failure::Run(e.to_string()))?;
            Some((w, vec![0u32; size.area()]))
        }
        None => None,
    };
    let mut compositor = Compositor::new(size, settings);
    let mut frames = Vec::new();
    for k in 0..cli.ticks {
        let report = if cli.damage == Some(DamageSource::Auto) {
            scenes::tick_auto(&mut compositor, scene.as_mut())
        } else {
            scenes::tick(&mut compositor, scene.as_mut())
        };
        if let Some((w, buffer)) = &mut stats {
            let age = if k == 0 { 0 } else { 1 };
            let presented = compositor
                .present_into(buffer, age)
                .map_err(|e| Failure::Run(e.to_string()))?;
            writeln!(
                w,
                "{},{},{},{},{},{}",
                report.tick,
                report.painted_pixels,
                report.resolved_pixels,
                report.paint_calls,
                presented.pixels_written,
                u8::from(report.refined)
            )
            .map_err(|e| Failure::Run(e.to_string()))?;
        }
        let image = RgbaImage::from_display(compositor.display());
        save(&image, &cli.out.join(format!("tick-{k:04}.png")))?;
        if cli.reference {
            let full = scenes::reference(scene.as_mut(), size, settings, report.tick as f64);
            let full = RgbaImage::from_display(&full);
            save(&full, &cli.out.join(format!("reference-{k:04}.png")))?;
            let c = diff::compare(&image, &full).map_err(|e| Failure::Run(e.to_string()))?;
            println!(
                "tick {k}: phase {} against full redraw: {c}",
                report.phase.index()
            );
        }
        if outputs.gif.is_some() {
            frames.push(image);
        }
    }
    if let Some((path, file)) = outputs.gif {
        write_gif(&path, file, &frames).map_err(Failure::Run)?;
    }
    println!(
        "wrote {} tick{} of {}x{} at n = {}{} to {}",
        cli.ticks,
        if cli.ticks == 1 { "" } else { "s" },
        size.width(),
        size.height(),
        compositor.settings().grid().n(),
        match settings.budget() {
            Some(b) => format!(" (auto: {}) with a budget of {b}", settings.auto_grid()),
            None => String::new(),
        },
        cli.out.display()
    );
    if outputs.removed > 0 {
        println!(
            "removed {} PNGs of an earlier run from {}",
            outputs.removed,
            cli.out.display()
        );
    }
    Ok(())
}

/// The output folder, emptied of an earlier run's ticks, and the GIF file, created.
struct Outputs {
    gif: Option<(PathBuf, std::fs::File)>,
    removed: usize,
}

impl Outputs {
    fn prepare(out: &std::path::Path, gif: Option<&std::path::Path>) -> Result<Outputs, String> {
        std::fs::create_dir_all(out)
            .map_err(|e| format!("cannot create {}: {e}", out.display()))?;
        // An earlier run's tick-*/reference-* files would mix with this run's: remove them
        // (only those, so a folder shared with other files keeps them).
        let mut removed = 0;
        let entries =
            std::fs::read_dir(out).map_err(|e| format!("cannot read {}: {e}", out.display()))?;
        for entry in entries.flatten() {
            let name = entry.file_name();
            let name = name.to_string_lossy();
            let ours = (name.starts_with("tick-") || name.starts_with("reference-"))
                && name.ends_with(".png");
            if ours {
                std::fs::remove_file(entry.path())
                    .map_err(|e| format!("cannot remove {}: {e}", entry.path().display()))?;
                removed += 1;
            }
        }
        let gif = match gif {
            Some(path) => {
                let file = std::fs::File::create(path)
                    .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
                Some((path.to_path_buf(), file))
            }
            None => None,
        };
        Ok(Outputs { gif, removed })
    }
}

fn save(image: &RgbaImage, path: &std::path::Path) -> Result<(), Failure> {
    image
        .save_png(path)
        .map_err(|e| Failure::Run(format!("cannot write {}: {e}", path.display())))
}

fn write_gif(
    path: &std::path::Path,
    file: std::fs::File,
    frames: &[RgbaImage],
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", path.display());
    let first = frames.first().ok_or("no frames")?;
    let (w, h) = (first.size().width(), first.size().height());
    let (w, h) = (
        u16::try_from(w).map_err(|_| "too wide for a GIF")?,
        u16::try_from(h).map_err(|_| "too tall for a GIF")?,
    );
    let mut encoder =
        gif::Encoder::new(std::io::BufWriter::new(file), w, h, &[]).map_err(|e| err(&e))?;
    encoder
        .set_repeat(gif::Repeat::Infinite)
        .map_err(|e| err(&e))?;
    for image in frames {
        let mut rgba = image.data().to_vec();
        let mut frame = gif::Frame::from_rgba_speed(w, h, &mut rgba, 10);
        frame.delay = 8; // hundredths of a second
        encoder.write_frame(&frame).map_err(|e| err(&e))?;
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = match cli::parse::<Cli>() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Usage(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
        Err(Failure::Run(message)) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}
