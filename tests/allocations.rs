//! A warm tick allocates nothing: a counting global allocator counts the allocations made
//! while frameless prepares an egui frame, finds its damage, ticks and presents (egui's own
//! layout and tessellation, the app's part, are not counted), for a drag of egui's demo, and
//! while it ticks and presents a tiny-skia recording whose damage it finds itself (the drag
//! scene, and the demo shell's desktop animating, drawn by the shell's own module), at one
//! thread and at two.
//!
//! One test function: the counter is global, and tests running side by side would count
//! each other. `ALLOCATIONS_BACKTRACE=1` prints where the first counted allocations were made.
#![cfg(all(feature = "egui", feature = "scenes", feature = "tiny-skia"))]
#![allow(unsafe_code, reason = "a global allocator is an unsafe trait")]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use frameless::testing::scenes;

// The demo shell's desktop (wallpaper, windows, dock, terminal and text), as the shell draws
// it each tick.
#[path = "../examples/shell/desktop.rs"]
#[allow(
    dead_code,
    reason = "the shell's module, of which the test uses the drawing"
)]
mod desktop;
#[path = "../examples/shell/text.rs"]
#[allow(
    dead_code,
    reason = "the shell's module, of which the test uses the drawing"
)]
mod text;
use frameless::{Compositor, EguiRasterizer, Grid, Settings, Size};

/// Counts allocations (and growing reallocations) while [`COUNTING`] is on.
struct Counting;

static COUNTING: AtomicBool = AtomicBool::new(false);
static COUNT: AtomicUsize = AtomicUsize::new(0);
static BACKTRACES: AtomicUsize = AtomicUsize::new(0);
static SITES_WANTED: AtomicBool = AtomicBool::new(false);
/// With `ALLOCATIONS_BACKTRACE`: the counted allocations by where frameless made them.
static SITES: std::sync::Mutex<Option<std::collections::BTreeMap<String, usize>>> =
    std::sync::Mutex::new(None);

/// Allocations made inside the painter (tiny-skia drawing a recording), counted apart.
static PAINTER_COUNT: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// This thread is inside the allocator's own bookkeeping (a backtrace allocates).
    static INSIDE: Cell<bool> = const { Cell::new(false) };
    /// This thread is inside the painter: its allocations are the painter's.
    static IN_PAINTER: Cell<bool> = const { Cell::new(false) };
}

fn counted() {
    if !COUNTING.load(Ordering::Relaxed) || INSIDE.with(Cell::get) {
        return;
    }
    if IN_PAINTER.with(Cell::get) {
        PAINTER_COUNT.fetch_add(1, Ordering::Relaxed);
        return;
    }
    COUNT.fetch_add(1, Ordering::Relaxed);
    if BACKTRACES.load(Ordering::Relaxed) > 0 && SITES_WANTED.load(Ordering::Relaxed) {
        INSIDE.with(|i| i.set(true));
        let trace = std::backtrace::Backtrace::force_capture().to_string();
        let site: Vec<&str> = trace
            .lines()
            .filter(|l| l.contains("frameless::") && !l.contains("allocations::"))
            .take(3)
            .map(str::trim)
            .collect();
        *SITES
            .lock()
            .unwrap()
            .get_or_insert_with(Default::default)
            .entry(site.join(" < "))
            .or_default() += 1;
        INSIDE.with(|i| i.set(false));
    }
}

// SAFETY: every call is passed on to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        counted();
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        counted();
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if new_size > layout.size() {
            counted();
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Frames before this one warm up: egui places its windows, and the scratch grows to what
/// the largest region of the drag needs (one turn of each drag's circle: 63 frames of egui's,
/// 120 ticks of the recorded one).
const WARM: u32 = 130;
/// Frames run in all.
const FRAMES: u32 = 200;

/// The allocations `work` makes; where they are made is recorded (with
/// `ALLOCATIONS_BACKTRACE`) once `warm`.
fn allocations_in<T>(warm: bool, work: impl FnOnce() -> T) -> (usize, T) {
    SITES_WANTED.store(warm, Ordering::SeqCst);
    COUNT.store(0, Ordering::SeqCst);
    COUNTING.store(true, Ordering::SeqCst);
    let out = work();
    COUNTING.store(false, Ordering::SeqCst);
    (COUNT.load(Ordering::SeqCst), out)
}

/// egui's demo with its Widget Gallery dragged round a circle: the allocations frameless made
/// in each frame (prepare, damage, tick, present).
fn egui_drag(size: Size, settings: Settings, frames: u32) -> Vec<usize> {
    let ctx = egui::Context::default();
    let mut demo = egui_demo_lib::DemoWindows::default();
    let mut rasterizer = EguiRasterizer::new();
    let mut compositor = Compositor::new(size, settings);
    let mut buffer = vec![0u32; size.area()];
    let screen = egui::Rect::from_min_size(
        egui::Pos2::ZERO,
        egui::vec2(size.width() as f32, size.height() as f32),
    );
    let mut grab = None;
    let (mut counts, mut moved) = (Vec::new(), Vec::new());
    for frame in 0..frames {
        // The gallery's title bar once the windows are placed, then round a circle.
        let mut events = Vec::new();
        if frame >= 8 {
            let at = *grab.get_or_insert_with(|| {
                use egui_demo_lib::Demo as _;
                let id = egui::Id::unique(egui_demo_lib::WidgetGallery::default().name());
                ctx.memory(|m| m.area_rect(id))
                    .map_or(egui::pos2(640.0, 60.0), |r| {
                        egui::pos2(r.center().x, r.min.y + 12.0)
                    })
            });
            let angle = (frame - 8) as f32 * 0.1;
            let pos = at + egui::vec2(80.0 * angle.sin(), 50.0 * (1.0 - angle.cos()));
            events.push(egui::Event::PointerMoved(pos));
            if frame == 8 {
                events.push(egui::Event::PointerButton {
                    pos,
                    button: egui::PointerButton::Primary,
                    pressed: true,
                    modifiers: egui::Modifiers::NONE,
                });
            }
        }
        let input = egui::RawInput {
            screen_rect: Some(screen),
            time: Some(f64::from(frame) / 60.0 + if frame < 8 { 0.0 } else { 2.0 }),
            events,
            ..Default::default()
        };
        let output = ctx.run_ui(input, |ui| demo.ui(ui));
        let primitives = ctx.tessellate(output.shapes, output.pixels_per_point);
        let delta = output.textures_delta;
        let (count, ()) = allocations_in(frame >= WARM, || {
            rasterizer.update_textures(delta);
            rasterizer.set_frame(&primitives, output.pixels_per_point);
            for rect in rasterizer.frame_damage(size) {
                compositor.damage(*rect);
            }
            if !compositor.is_settled() {
                compositor.tick_with(&mut rasterizer);
            }
            compositor.present_into(&mut buffer, 1).unwrap();
        });
        // The gallery is dragged: its meshes come moved (and are kept).
        moved.push(rasterizer.frame_stats().meshes_moved);
        counts.push(count);
    }
    let dragged = moved[WARM as usize..].iter().filter(|&&m| m > 0).count();
    assert!(
        dragged * 10 >= (FRAMES - WARM) as usize * 9,
        "the drag moved meshes in only {dragged} warm frames"
    );
    counts
}

/// `work` as the painter: its allocations are counted apart.
fn as_painter<T>(work: impl FnOnce() -> T) -> T {
    IN_PAINTER.with(|p| p.set(true));
    let out = work();
    IN_PAINTER.with(|p| p.set(false));
    out
}

/// The drag scene recorded each tick (not counted), its damage found by frameless, ticked and
/// presented: the allocations frameless made each tick, and those tiny-skia made drawing
/// (tiny-skia 0.12 allocates in every `fill_path`, and the canvas maps each path to the
/// display in a new one).
fn recorded_drag(size: Size, settings: Settings, ticks: u32) -> Vec<(usize, usize)> {
    let mut scene = scenes::builtin("drag", scenes::SceneOptions::default()).unwrap();
    let mut compositor = Compositor::new(size, settings.with_background(scene.background()));
    let mut buffer = vec![0u32; size.area()];
    (0..ticks)
        .map(|tick| {
            let recording = scene.record(size, f64::from(tick)).expect("drag records");
            PAINTER_COUNT.store(0, Ordering::SeqCst);
            let (count, ()) = allocations_in(tick >= WARM, || {
                compositor.damage_recording(&recording);
                if !compositor.is_settled() {
                    compositor.tick_shared(|target| {
                        as_painter(|| recording.play(&mut target.canvas()));
                    });
                }
                compositor.present_into(&mut buffer, 1).unwrap();
            });
            (count, PAINTER_COUNT.load(Ordering::SeqCst))
        })
        .collect()
}

/// The shell's desktop animating (its dock, terminal and progress bar; nothing dragged),
/// recorded each tick at 60 Hz as the shell records it (not counted), its damage found by
/// frameless, ticked and presented: what frameless allocated each tick, and the painter.
fn shell_animating(size: Size, settings: Settings, ticks: u32) -> Vec<(usize, usize)> {
    let mut desk = desktop::Desktop::new();
    let mut compositor = Compositor::new(size, settings);
    let mut buffer = vec![0u32; size.area()];
    let mut painting = 0;
    let counts = (0..ticks)
        .map(|tick| {
            let recording = desk.record(size, tick as f32 / 60.0);
            PAINTER_COUNT.store(0, Ordering::SeqCst);
            let (count, painted) = allocations_in(tick >= WARM, || {
                compositor.damage_recording(&recording);
                let painted = !compositor.is_settled();
                if painted {
                    compositor.tick_shared(|target| {
                        as_painter(|| recording.play(&mut target.canvas()));
                    });
                }
                compositor.present_into(&mut buffer, 1).unwrap();
                painted
            });
            painting += u32::from(tick >= WARM && painted);
            (count, PAINTER_COUNT.load(Ordering::SeqCst))
        })
        .collect();
    // It animates: the warm ticks paint.
    assert!(
        painting * 2 >= ticks - WARM,
        "the shell painted in only {painting} warm ticks"
    );
    counts
}

fn in_pool<T: Send>(threads: usize, work: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(work)
}

#[test]
fn a_warm_tick_allocates_nothing() {
    if std::env::var_os("ALLOCATIONS_BACKTRACE").is_some() {
        BACKTRACES.store(8, Ordering::Relaxed);
    }
    let size = Size::new(1280, 800).unwrap();
    let mut failures = Vec::new();
    for threads in [1, 2] {
        for n in [1, 2, 4] {
            let settings = Settings::new(Grid::new(n).unwrap()).with_damage_tracking(true);
            // Warm: the first frames make the scratch (and egui places its windows).
            let egui = in_pool(threads, || egui_drag(size, settings, FRAMES));
            let warm = &egui[WARM as usize..];
            if warm.iter().any(|&c| c > 0) {
                failures.push(format!("egui drag, n = {n}, {threads} threads: {warm:?}"));
            }
            let drag = in_pool(threads, || recorded_drag(size, settings, FRAMES));
            let warm = &drag[WARM as usize..];
            if warm.iter().any(|&(c, _)| c > 0) {
                failures.push(format!(
                    "recorded drag, n = {n}, {threads} threads: {warm:?}"
                ));
            }
            let shell = in_pool(threads, || shell_animating(size, settings, FRAMES));
            let warm_shell = &shell[WARM as usize..];
            if warm_shell.iter().any(|&(c, _)| c > 0) {
                failures.push(format!(
                    "shell animating, n = {n}, {threads} threads: {warm_shell:?}"
                ));
            }
            let mut painter: Vec<usize> = warm.iter().map(|&(_, p)| p).collect();
            painter.sort_unstable();
            eprintln!(
                "recorded drag, n = {n}, {threads} threads: tiny-skia's allocations a tick, \
                 median {}",
                painter[painter.len() / 2]
            );
        }
    }
    if let Some(sites) = SITES.lock().unwrap().take() {
        for (site, count) in sites {
            eprintln!("{count:8} {site}");
        }
    }
    assert!(
        failures.is_empty(),
        "allocations per warm tick:\n{}",
        failures.join("\n")
    );
}
