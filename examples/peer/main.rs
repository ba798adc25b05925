//! frameless against the peer a user would pick instead: egui_software_backend 0.0.3, a CPU
//! renderer for egui. It needs egui 0.34, so the frames are made by egui 0.34 (and its demo)
//! and converted, mesh for mesh, to epaint 0.37 for frameless; both renderers then draw the
//! same triangles, timed in one process in alternating blocks.
//!
//! Two measurements, both at 1920x1080 by default:
//! - index orders: the demo's still frame with every triangle's indices as egui 0.34 emits
//!   them, rotated, flipped and in epaint 0.37's fan order: the peer's direct renderer
//!   (caching off) against frameless's full-resolution renderer, for a new frame (every mesh
//!   prepared), for the same frame again (every mesh reused), and for the paint alone;
//! - drag: 240 frames of the demo with the Widget Gallery dragged round a circle: the peer's
//!   tile cache and direct renderer against frameless at full resolution and at n = 2 and 4
//!   with egui damage.
//!
//! - threads: 1 thread against 2 (rayon pools): the settled demo's new frame at full
//!   resolution and as an n = 2 tick, and the dragged demo with damage, for frameless
//!   (`parallel` feature) and for the peer (its `rayon` feature).
//!
//! cargo run --release --all-features --example peer
//! cargo run --release --all-features --example peer -- --only drag
//! cargo run --release --all-features --example peer -- --only threads --size 3840x2160

use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, ValueEnum};
use egui_software_backend::{BufferMutRef, ColorFieldOrder, EguiSoftwareRender};
use epaint::textures::{TextureFilter, TextureOptions, TexturesDelta};
use frameless::{Compositor, EguiRasterizer, Grid, Settings, Size};

#[path = "../common/cli.rs"]
#[allow(dead_code, reason = "shared by the examples, each uses a part")]
mod cli;

mod threads;

use threads::threads;

/// Time frameless against egui_software_backend on the same egui frames.
#[derive(Parser, Debug)]
#[command(long_about = None)]
struct Cli {
    /// Display size, WIDTHxHEIGHT.
    #[arg(long, default_value = "1920x1080", value_parser = cli::parse_size)]
    size: Size,
    /// Rounds of alternating blocks of ten frames (index orders).
    #[arg(long, default_value_t = 15, value_parser = clap::value_parser!(u32).range(1..=1000))]
    rounds: u32,
    /// Frames of the drag.
    #[arg(long, default_value_t = 240, value_parser = clap::value_parser!(u32).range(20..=100_000))]
    frames: u32,
    /// Run one measurement only.
    #[arg(long)]
    only: Option<Measurement>,
    /// The still frame the index orders are measured on: the demo once its windows have
    /// faded in, or its 4th frame, with the windows still fading in (translucent).
    #[arg(long, value_enum, default_value_t = Still::Settled)]
    still: Still,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Still {
    Settled,
    FadingIn,
}

/// Frames of egui's demo before it is settled: its windows have faded in.
const SETTLE: usize = 8;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Measurement {
    Orders,
    Drag,
    Threads,
}

fn main() -> ExitCode {
    cli::main(|cli: &Cli| {
        if cli.only.is_none() || cli.only == Some(Measurement::Orders) {
            index_orders(cli)?;
        }
        if cli.only.is_none() || cli.only == Some(Measurement::Drag) {
            drag(cli)?;
        }
        if cli.only.is_none() || cli.only == Some(Measurement::Threads) {
            threads(cli)?;
        }
        Ok(())
    })
}

/// One egui 0.34 frame, as both renderers take it.
struct Frame {
    primitives: Vec<egui034::ClippedPrimitive>,
    textures: egui034::TexturesDelta,
    /// The same, in epaint 0.37's types.
    primitives37: Vec<epaint::ClippedPrimitive>,
    textures37: TexturesDelta,
}

impl Frame {
    fn new(primitives: Vec<egui034::ClippedPrimitive>, textures: egui034::TexturesDelta) -> Self {
        Frame {
            primitives37: convert_primitives(&primitives),
            textures37: convert_textures(&textures),
            primitives,
            textures,
        }
    }
}

/// egui 0.34's demo windows at `size`, run `settle + count` times, a 60th of a second apart:
/// the first passes settle the windows (egui sizes them before showing them, then fades them
/// in over a twelfth of a second), and in the rest, if `drag`, the pointer drags the Widget
/// Gallery round a circle, letting go and grabbing again every 120 frames. The last `count`
/// frames are kept, each with the texture changes since the one before (the first, all of
/// them).
fn demo_frames(size: Size, settle: usize, count: usize, drag: bool) -> Vec<Frame> {
    let ctx = egui034::Context::default();
    let mut demo = egui_demo_lib034::DemoWindows::default();
    let (w, h) = (size.width() as f32, size.height() as f32);
    let screen = egui034::Rect::from_min_size(egui034::Pos2::ZERO, egui034::vec2(w, h));
    let mut frames = Vec::new();
    let mut pending = egui034::TexturesDelta::default();
    let (mut grab, mut down) = (None, false);
    for pass in 0..settle + count {
        let mut events = Vec::new();
        if drag && pass >= settle {
            let phase = ((pass - settle) % 120) as f32;
            let g = *grab.get_or_insert_with(|| {
                let id = egui034::Id::new("Widget Gallery");
                ctx.memory(|m| m.area_rect(id))
                    .map_or(egui034::pos2(w * 0.5, 60.0), |r| {
                        egui034::pos2(r.center().x, r.min.y + 12.0)
                    })
            });
            let angle = phase / 120.0 * std::f32::consts::TAU;
            let radius = (w.min(h) * 0.18).min(200.0);
            let at = g + egui034::vec2(radius * angle.sin(), radius * (1.0 - angle.cos()) * 0.6);
            events.push(egui034::Event::PointerMoved(at));
            if (phase < 110.0) != down {
                down = !down;
                events.push(egui034::Event::PointerButton {
                    pos: at,
                    button: egui034::PointerButton::Primary,
                    pressed: down,
                    modifiers: egui034::Modifiers::NONE,
                });
            }
        }
        let input = egui034::RawInput {
            screen_rect: Some(screen),
            time: Some(pass as f64 / 60.0),
            events,
            ..Default::default()
        };
        let output = ctx.run_ui(input, |ui| demo.ui(ui));
        pending.append(output.textures_delta);
        if pass >= settle {
            let primitives = ctx.tessellate(output.shapes, output.pixels_per_point);
            frames.push(Frame::new(primitives, std::mem::take(&mut pending)));
        }
    }
    frames
}

fn convert_id(id: egui034::TextureId) -> epaint::TextureId {
    match id {
        egui034::TextureId::Managed(k) => epaint::TextureId::Managed(k),
        egui034::TextureId::User(k) => epaint::TextureId::User(k),
    }
}

fn convert_colour(c: egui034::Color32) -> epaint::Color32 {
    epaint::Color32::from_rgba_premultiplied(c.r(), c.g(), c.b(), c.a())
}

/// The same meshes in epaint 0.37's types: the same vertices and indices, in the same order.
fn convert_primitives(primitives: &[egui034::ClippedPrimitive]) -> Vec<epaint::ClippedPrimitive> {
    let pos = |p: egui034::Pos2| epaint::pos2(p.x, p.y);
    primitives
        .iter()
        .filter_map(|p| {
            let egui034::epaint::Primitive::Mesh(m) = &p.primitive else {
                return None;
            };
            let vertices = m.vertices.iter().map(|v| epaint::Vertex {
                pos: pos(v.pos),
                uv: pos(v.uv),
                color: convert_colour(v.color),
            });
            let mesh = epaint::Mesh {
                indices: m.indices.clone(),
                vertices: vertices.collect(),
                texture_id: convert_id(m.texture_id),
            };
            Some(epaint::ClippedPrimitive {
                clip_rect: epaint::Rect::from_min_max(pos(p.clip_rect.min), pos(p.clip_rect.max)),
                primitive: epaint::Primitive::Mesh(mesh),
            })
        })
        .collect()
}

fn convert_textures(delta: &egui034::TexturesDelta) -> TexturesDelta {
    let filter = |f: egui034::TextureFilter| match f {
        egui034::TextureFilter::Nearest => TextureFilter::Nearest,
        egui034::TextureFilter::Linear => TextureFilter::Linear,
    };
    let mut out = TexturesDelta::default();
    for (id, d) in &delta.set {
        let egui034::ImageData::Color(image) = &d.image;
        let pixels = image.pixels.iter().copied().map(convert_colour).collect();
        let image = epaint::ImageData::Color(std::sync::Arc::new(epaint::ColorImage::new(
            image.size, pixels,
        )));
        let options = TextureOptions {
            magnification: filter(d.options.magnification),
            minification: filter(d.options.minification),
            ..Default::default()
        };
        let converted = match d.pos {
            Some(pos) => epaint::ImageDelta::partial(pos, image, options),
            None => epaint::ImageDelta::full(image, options),
        };
        out.set.entry(convert_id(*id)).or_default().push(converted);
    }
    out.free = delta.free.iter().copied().map(convert_id).collect();
    out
}

/// How a triangle's three indices are rewritten.
type Reorder = fn([u32; 3]) -> [u32; 3];

/// The same triangles with each one's indices rewritten by `f`.
fn reordered(
    primitives: &[egui034::ClippedPrimitive],
    f: Reorder,
) -> Vec<egui034::ClippedPrimitive> {
    let mut out = primitives.to_vec();
    for p in &mut out {
        if let egui034::epaint::Primitive::Mesh(m) = &mut p.primitive {
            for t in m.indices.chunks_exact_mut(3) {
                t.copy_from_slice(&f([t[0], t[1], t[2]]));
            }
        }
    }
    out
}

/// The peer's buffer and renderer, and its clear: `memset`, as fast a clear as frameless's.
struct Peer {
    renderer: EguiSoftwareRender,
    buffer: Vec<[u8; 4]>,
    size: Size,
}

impl Peer {
    fn new(size: Size, caching: bool) -> Peer {
        Peer {
            renderer: EguiSoftwareRender::new(ColorFieldOrder::Bgra).with_caching(caching),
            buffer: vec![[0; 4]; size.area()],
            size,
        }
    }

    fn render(
        &mut self,
        primitives: &[egui034::ClippedPrimitive],
        textures: &egui034::TexturesDelta,
    ) {
        let (w, h) = (self.size.width() as usize, self.size.height() as usize);
        self.buffer.fill([0; 4]);
        let mut target = BufferMutRef::new(&mut self.buffer, w, h);
        self.renderer.render(&mut target, primitives, textures, 1.0);
        black_box(self.buffer[self.buffer.len() / 2]);
    }
}

/// frameless's full-resolution renderer into `0x00RRGGBB` words, cleared first.
fn full_redraw(
    r: &mut EguiRasterizer,
    words: &mut [u32],
    size: Size,
    frame: &[epaint::ClippedPrimitive],
) {
    r.set_frame(frame, 1.0);
    words.fill(0);
    r.paint_frame_xrgb(words, size)
        .expect("a buffer of the display's size");
    black_box(words[words.len() / 2]);
}

/// One frame of the dragged demo through frameless with damage: the frame's textures and
/// triangles, the damage egui's rasterizer finds, a tick, and a present into `shown`.
fn dragged_frame(
    r: &mut EguiRasterizer,
    c: &mut Compositor,
    shown: &mut [u32],
    f: &Frame,
    size: Size,
) -> Result<(), String> {
    r.update_textures(f.textures37.clone());
    r.set_frame(&f.primitives37, 1.0);
    for rect in r.frame_damage(size) {
        c.damage(*rect);
    }
    c.tick_with(r);
    c.present_into(shown, 1).map_err(|e| e.to_string())?;
    black_box(shown[shown.len() / 2]);
    Ok(())
}

fn index_orders(cli: &Cli) -> Result<(), String> {
    let size = cli.size;
    let (settle, what) = match cli.still {
        Still::Settled => (SETTLE, "still"),
        Still::FadingIn => (3, "its 4th frame, the windows fading in"),
    };
    let still = demo_frames(size, settle, 1, false)
        .pop()
        .expect("one frame");
    let triangles: usize = still
        .primitives37
        .iter()
        .map(|p| match &p.primitive {
            epaint::Primitive::Mesh(m) => m.indices.len() / 3,
            epaint::Primitive::Callback(_) => 0,
        })
        .sum();
    println!(
        "egui 0.34's demo at {}x{}, {what}: {} meshes, {triangles} triangles; medians of {} frames each",
        size.width(),
        size.height(),
        still.primitives37.len(),
        cli.rounds * 10
    );
    let orders: [(&str, Reorder); 4] = [
        ("natural (epaint 0.34)", |t| t),
        ("each triangle's indices rotated", |[a, b, c]| [b, c, a]),
        ("winding flipped", |[a, b, c]| [a, c, b]),
        ("epaint 0.37's fan order", |[a, b, c]| [b, a, c]),
    ];
    let frames: Vec<_> = orders
        .iter()
        .map(|&(_, f)| {
            let p = reordered(&still.primitives, f);
            (convert_primitives(&p), p)
        })
        .collect();
    let mut peer = Peer::new(size, false);
    peer.render(&frames[0].1, &still.textures);
    let none = egui034::TexturesDelta::default();
    // A new frame every time (every mesh prepared), and the same frame again (reused).
    let (mut fresh, mut reusing) = (EguiRasterizer::new(), EguiRasterizer::new());
    fresh.set_reuse(false);
    fresh.update_textures(still.textures37.clone());
    reusing.update_textures(still.textures37.clone());
    let mut words = vec![0u32; size.area()];
    // Per order: peer, new frame, paint of the new frame alone, same frame again.
    let mut times = vec![[const { Vec::new() }; 4]; orders.len()];
    const BLOCK: usize = 10;
    const WARM_UP: usize = 2;
    for _ in 0..cli.rounds {
        for (k, (frame37, frame)) in frames.iter().enumerate() {
            for i in 0..WARM_UP + BLOCK {
                let start = Instant::now();
                peer.render(frame, &none);
                if i >= WARM_UP {
                    times[k][0].push(start.elapsed());
                }
            }
            for i in 0..WARM_UP + BLOCK {
                let start = Instant::now();
                fresh.set_frame(frame37, 1.0);
                let prepared = Instant::now();
                words.fill(0);
                fresh
                    .paint_frame_xrgb(&mut words, size)
                    .expect("a buffer of the display's size");
                black_box(words[words.len() / 2]);
                if i >= WARM_UP {
                    times[k][1].push(start.elapsed());
                    times[k][2].push(prepared.elapsed());
                }
            }
            for i in 0..WARM_UP + BLOCK {
                let start = Instant::now();
                full_redraw(&mut reusing, &mut words, size, frame37);
                if i >= WARM_UP {
                    times[k][3].push(start.elapsed());
                }
            }
        }
    }
    println!(
        "| order | egui_software_backend direct, ms | frameless, a new frame (`set_frame` + clear + paint), ms | / peer | the same frame again, ms | / peer | clear + paint alone, ms | / peer |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for ((name, _), t) in orders.iter().zip(&times) {
        let [p, new, paint, again] = t.each_ref().map(|t| cli::median_ms(t));
        println!(
            "| {name} | {p:.2} | {new:.2} | {:.2}x | {again:.2} | {:.2}x | {paint:.2} | {:.2}x |",
            new / p,
            again / p,
            paint / p
        );
    }
    // Every order draws the same image; and the two renderers agree but for their rules.
    let images: Vec<Vec<u32>> = frames
        .iter()
        .map(|(frame37, _)| {
            full_redraw(&mut fresh, &mut words, size, frame37);
            words.clone()
        })
        .collect();
    let same = images.iter().all(|i| i == &images[0]);
    println!("frameless's images identical in every order: {same}");
    peer.render(&frames[0].1, &none);
    let far = peer
        .buffer
        .iter()
        .zip(&images[0])
        .filter(|&(&[b, g, r, _], &word)| {
            let [_, r2, g2, b2] = word.to_be_bytes();
            [(r, r2), (g, g2), (b, b2)]
                .iter()
                .any(|&(x, y)| x.abs_diff(y) > 8)
        })
        .count();
    println!(
        "pixels where the two renderers differ by more than 8 levels: {far} of {}",
        size.area()
    );
    if !same {
        return Err("the index order changed frameless's image".into());
    }
    Ok(())
}

fn drag(cli: &Cli) -> Result<(), String> {
    let size = cli.size;
    let frames = demo_frames(size, SETTLE, cli.frames as usize, true);
    let names = [
        "egui_software_backend 0.0.3, tile cache (its default)",
        "egui_software_backend 0.0.3, direct",
        "frameless full resolution (`set_frame` + `paint_frame_xrgb`)",
        "frameless full resolution, every mesh prepared anew (`set_reuse(false)`)",
        "frameless n = 2 + damage (`set_frame`, damage, tick, present)",
        "frameless n = 4 + damage",
    ];
    let mut cached = Peer::new(size, true);
    let mut direct = Peer::new(size, false);
    let (mut full, mut fresh) = (EguiRasterizer::new(), EguiRasterizer::new());
    fresh.set_reuse(false);
    let mut words = vec![0u32; size.area()];
    let settings = |n| {
        Settings::new(Grid::new(n).expect("2 and 4 are grids"))
            .with_background([0, 0, 0, 255])
            .with_damage_tracking(true)
    };
    let mut phased = [2, 4].map(|n| {
        (
            EguiRasterizer::new(),
            Compositor::new(size, settings(n)),
            vec![0u32; size.area()],
        )
    });
    let mut times = vec![Vec::new(); names.len()];
    // The first frames carry the texture uploads: not timed.
    const SKIP: usize = 8;
    const BLOCK: usize = 10;
    for start in (0..frames.len()).step_by(BLOCK) {
        for (m, t) in times.iter_mut().enumerate() {
            for (i, f) in frames.iter().enumerate().skip(start).take(BLOCK) {
                let began = Instant::now();
                match m {
                    0 => cached.render(&f.primitives, &f.textures),
                    1 => direct.render(&f.primitives, &f.textures),
                    2 | 3 => {
                        let r = if m == 2 { &mut full } else { &mut fresh };
                        r.update_textures(f.textures37.clone());
                        full_redraw(r, &mut words, size, &f.primitives37);
                    }
                    _ => {
                        let (r, c, shown) = &mut phased[m - 4];
                        dragged_frame(r, c, shown, f, size)?;
                    }
                }
                if i >= SKIP {
                    t.push(began.elapsed());
                }
            }
        }
    }
    println!(
        "egui 0.34's demo at {}x{} with the Widget Gallery dragged, {} frames each (the first {SKIP} not timed):",
        size.width(),
        size.height(),
        frames.len()
    );
    println!("| renderer | ms a frame (median) | worst | against the peer's direct renderer |");
    println!("|---|---|---|---|");
    let direct_ms = cli::median_ms(&times[1]);
    for (name, t) in names.iter().zip(&times) {
        let worst = t.iter().max().map_or(0.0, |d| d.as_secs_f64() * 1e3);
        let ms = cli::median_ms(t);
        println!("| {name} | {ms:.2} | {worst:.2} | {:.2}x |", ms / direct_ms);
    }
    Ok(())
}
