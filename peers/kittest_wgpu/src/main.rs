//! Screenshot tests, shown against what their users run today: egui_kittest's own wgpu
//! renderer (on a machine without a GPU, Mesa's lavapipe) against frameless's
//! `kittest::Renderer`, on the same harnesses. For each demo and renderer: the time of a
//! snapshot test as one runs (a new harness and renderer, its egui frames, one render) and of
//! its render alone (medians of `--samples`, the two renderers alternating), and whether the
//! bytes repeat from snapshot to snapshot and at 1 and 2 threads (a hash of each image).
//!
//! cargo run --release --manifest-path peers/kittest_wgpu/Cargo.toml --target-dir target
//!
//! Across x86-64 levels: run it once more built with `RUSTFLAGS="-C target-cpu=x86-64-v3"`
//! and compare the hashes it prints.

use std::hash::{Hash, Hasher};
use std::time::{Duration, Instant};

use egui_kittest::Harness;

/// The demos, as the snapshot tests draw them.
const DEMOS: [&str; 2] = ["widget gallery", "demo windows"];

fn harness<'a>(demo: &str, wgpu: bool) -> Harness<'a> {
    let builder = Harness::builder().with_size(match demo {
        "widget gallery" => [640.0, 760.0],
        _ => [1280.0, 800.0],
    });
    let builder = if wgpu {
        builder.renderer(egui_kittest::wgpu::WgpuTestRenderer::default())
    } else {
        builder.renderer(frameless::kittest::Renderer::new())
    };
    match demo {
        "widget gallery" => {
            let mut gallery = egui_demo_lib::WidgetGallery::default();
            builder.build_ui(move |ui| {
                use egui_demo_lib::View as _;
                gallery.ui(ui);
            })
        }
        _ => {
            let mut demo = egui_demo_lib::DemoWindows::default();
            builder.build_ui(move |ui| demo.ui(ui))
        }
    }
}

/// A hash of an image's bytes.
fn hash(image: &[u8]) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    image.hash(&mut h);
    h.finish()
}

/// `samples` snapshot tests of `demo`, each as a test runs one: a new harness (with its
/// renderer), its egui frames, one render. Returns each test's time, each render's time (the
/// first render of a harness: the renderer's setup included) and each image's hash.
#[allow(clippy::type_complexity)]
fn snapshots(
    demo: &str,
    wgpu: bool,
    samples: usize,
) -> Result<(Vec<Duration>, Vec<Duration>, Vec<u64>), String> {
    let (mut tests, mut renders, mut hashes) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..samples {
        let start = Instant::now();
        let mut h = harness(demo, wgpu);
        h.run();
        let rendering = Instant::now();
        let image = h.render()?;
        renders.push(rendering.elapsed());
        tests.push(start.elapsed());
        hashes.push(hash(image.as_raw()));
    }
    Ok((tests, renders, hashes))
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn in_pool<T: Send>(threads: usize, work: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool")
        .install(work)
}

fn main() -> std::process::ExitCode {
    let samples = std::env::args()
        .skip_while(|a| a != "--samples")
        .nth(1)
        .map_or(Ok(15), |s| s.parse::<usize>())
        .ok()
        .filter(|&s| s > 0 && s <= 1000);
    let Some(samples) = samples else {
        eprintln!("error: --samples takes a number of snapshots from 1 to 1000");
        return std::process::ExitCode::FAILURE;
    };
    println!(
        "| demo | renderer | a snapshot test (harness, frames, render), median of {samples} | its render | bytes repeat | image hash |"
    );
    println!("|---|---|---|---|---|---|");
    for demo in DEMOS {
        for threads in [2, 1] {
            // Alternating, so that a slow minute falls on both.
            let mut runs = [
                (false, Vec::new(), Vec::new(), Vec::new()),
                (true, Vec::new(), Vec::new(), Vec::new()),
            ];
            for _ in 0..3 {
                for (wgpu, tests, renders, hashes) in &mut runs {
                    match in_pool(threads, || snapshots(demo, *wgpu, samples.div_ceil(3))) {
                        Ok((t, r, h)) => {
                            tests.extend(t);
                            renders.extend(r);
                            hashes.extend(h);
                        }
                        Err(e) => {
                            eprintln!(
                                "error: {demo}, {}: {e}",
                                if *wgpu { "wgpu" } else { "frameless" }
                            );
                            return std::process::ExitCode::FAILURE;
                        }
                    }
                }
            }
            for (wgpu, tests, renders, hashes) in runs {
                let name = if wgpu {
                    "egui_kittest's wgpu renderer (lavapipe)"
                } else {
                    "frameless::kittest::Renderer"
                };
                let repeat = hashes.windows(2).all(|w| w[0] == w[1]);
                println!(
                    "| {demo} | {name}, {threads} thread{} | {:.1} ms | {:.1} ms | {} | {:016x} |",
                    if threads == 1 { "" } else { "s" },
                    median(tests).as_secs_f64() * 1e3,
                    median(renders).as_secs_f64() * 1e3,
                    if repeat { "yes" } else { "no" },
                    hashes[0]
                );
            }
        }
    }
    std::process::ExitCode::SUCCESS
}
