//! 1 thread against 2: frameless's `parallel` feature and the peer's `rayon` feature on the
//! same egui frames, in rayon pools of one and two threads.

use super::*;

/// What `threads` times, in the order of its table.
const THREAD_ROWS: [&str; 10] = [
    "this machine: an arithmetic loop, the same work split over the threads",
    "this machine: frameless's full-resolution paint, one whole copy per thread (the paint's ceiling)",
    "this machine: frameless's new frame (`set_frame` + paint over the background), one whole copy per thread (the frame's ceiling)",
    "egui_software_backend 0.0.3, tile cache + rayon (its default), a new frame",
    "egui_software_backend 0.0.3, direct, a new frame",
    "frameless full resolution, a new frame (`set_frame` + a full-redraw tick: paint over the background)",
    "frameless full resolution, paint alone (the clear before it not timed)",
    "frameless `set_frame` alone (the meshes prepared for drawing, nothing drawn)",
    "frameless n = 2, a new frame (`set_frame` + a tick of everything)",
    "frameless n = 2 + damage, the dragged demo (a frame)",
];

/// The same triangles one pixel to the right: every primitive is new to a cache keyed by
/// content.
fn shifted(primitives: &[egui034::ClippedPrimitive]) -> Vec<egui034::ClippedPrimitive> {
    let mut out = primitives.to_vec();
    for p in &mut out {
        if let egui034::epaint::Primitive::Mesh(m) = &mut p.primitive {
            for v in &mut m.vertices {
                v.pos.x += 1.0;
            }
        }
    }
    out
}

/// Arithmetic with no memory traffic: what the machine's threads can do at best.
fn arithmetic(steps: u64) -> u64 {
    let mut x = 1u64;
    for i in 0..steps {
        x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(i);
    }
    black_box(x)
}

pub(super) fn threads(cli: &Cli) -> Result<(), String> {
    let size = cli.size;
    let still = demo_frames(size, SETTLE, 1, false)
        .pop()
        .expect("one frame");
    // Two versions of the frame, a pixel apart, drawn in turn: the peer's tile cache
    // renders every primitive anew each time.
    let versions = [still.primitives.clone(), shifted(&still.primitives)];
    let drag = demo_frames(size, SETTLE, 48, true);
    let pools: Vec<rayon::ThreadPool> = [1, 2]
        .iter()
        .map(|&k| rayon::ThreadPoolBuilder::new().num_threads(k).build())
        .collect::<Result<_, _>>()
        .map_err(|e| e.to_string())?;
    // Renderers for each pool, so that nothing is shared between the thread counts in a round
    // (the pools swap them every round, below).
    struct State {
        cached: Peer,
        peer: Peer,
        fresh: EguiRasterizer,
        full: Compositor,
        phased: (EguiRasterizer, Compositor),
        dragged: (EguiRasterizer, Compositor, Vec<u32>),
        words: Vec<u32>,
    }
    let settings = Settings::new(Grid::N2).with_background([0, 0, 0, 255]);
    let mut states: Vec<State> = pools
        .iter()
        .map(|_| {
            let mut s = State {
                cached: Peer::new(size, true),
                peer: Peer::new(size, false),
                fresh: EguiRasterizer::new(),
                full: Compositor::new(
                    size,
                    Settings::new(Grid::FULL).with_background([0, 0, 0, 255]),
                ),
                phased: (EguiRasterizer::new(), Compositor::new(size, settings)),
                dragged: (
                    EguiRasterizer::new(),
                    Compositor::new(size, settings.with_damage_tracking(true)),
                    vec![0u32; size.area()],
                ),
                words: vec![0u32; size.area()],
            };
            s.peer.render(&still.primitives, &still.textures);
            s.cached.render(&still.primitives, &still.textures);
            s.fresh.set_reuse(false);
            s.fresh.update_textures(still.textures37.clone());
            s.phased.0.set_reuse(false);
            s.phased.0.update_textures(still.textures37.clone());
            s
        })
        .collect();
    // The ceiling for splitting a paint, or a new frame: whole copies of it at once, each on
    // a thread of its own (a pool of one), with nothing shared. Their throughput against one
    // copy alone is what the machine allows for this work.
    let alone: Vec<rayon::ThreadPool> = (0..2)
        .map(|_| rayon::ThreadPoolBuilder::new().num_threads(1).build())
        .collect::<Result<_, _>>()
        .map_err(|e| e.to_string())?;
    let mut copies: Vec<(EguiRasterizer, Vec<u32>)> = (0..2)
        .map(|_| {
            let mut r = EguiRasterizer::new();
            r.set_reuse(false);
            r.update_textures(still.textures37.clone());
            r.set_frame(&still.primitives37, 1.0);
            (r, vec![0u32; size.area()])
        })
        .collect();
    let none = egui034::TexturesDelta::default();
    // The drag's first frame carries the texture uploads: shown once, untimed.
    for (pool, s) in pools.iter().zip(&mut states) {
        let (r, c, _) = &mut s.dragged;
        pool.install(|| {
            r.update_textures(drag[0].textures37.clone());
            r.set_frame(&drag[0].primitives37, 1.0);
            c.tick_with(r);
        });
    }
    // times[row][pool]
    let mut times = vec![vec![Vec::new(); pools.len()]; THREAD_ROWS.len()];
    const BLOCK: usize = 8;
    for round in 0..cli.rounds as usize {
        // Each round the pools swap their states: on a virtual machine how fast memory is can
        // depend on where an allocation lands (here, passes over buffers of the display's
        // size were steadily faster for some buffers than for others in one process), and a
        // pool that kept its own buffers all run long measured their placement as much as
        // its threads.
        let count = states.len();
        for (k, pool) in pools.iter().enumerate() {
            let s = &mut states[(k + round) % count];
            pool.install(|| -> Result<(), String> {
                for i in 0..BLOCK {
                    let t = Instant::now();
                    let chunks = rayon::current_num_threads() as u64;
                    rayon::scope(|scope| {
                        for _ in 0..chunks {
                            scope.spawn(|_| {
                                arithmetic(20_000_000 / chunks);
                            });
                        }
                    });
                    times[0][k].push(t.elapsed());
                    // One copy alone, or one per thread at once: the time per copy.
                    let at_once = rayon::current_num_threads();
                    let t = Instant::now();
                    std::thread::scope(|scope| {
                        for ((r, words), pool) in copies.iter_mut().zip(&alone).take(at_once) {
                            scope.spawn(move || {
                                pool.install(|| r.paint_frame_xrgb(words, size))
                                    .expect("the buffer has the display's size");
                                black_box(words[words.len() / 2]);
                            });
                        }
                    });
                    times[1][k].push(t.elapsed() / at_once as u32);
                    let t = Instant::now();
                    let primitives = &still.primitives37;
                    std::thread::scope(|scope| {
                        for ((r, words), pool) in copies.iter_mut().zip(&alone).take(at_once) {
                            scope.spawn(move || {
                                pool.install(|| {
                                    r.set_frame(primitives, 1.0);
                                    r.paint_frame_xrgb_over(words, size, [0, 0, 0, 255])
                                })
                                .expect("the buffer has the display's size");
                                black_box(words[words.len() / 2]);
                            });
                        }
                    });
                    times[2][k].push(t.elapsed() / at_once as u32);
                    let t = Instant::now();
                    s.cached.render(&versions[i % 2], &none);
                    times[3][k].push(t.elapsed());
                    let t = Instant::now();
                    s.peer.render(&still.primitives, &none);
                    times[4][k].push(t.elapsed());
                    let t = Instant::now();
                    s.fresh.set_frame(&still.primitives37, 1.0);
                    s.full.damage_all();
                    s.full.tick_with(&mut s.fresh);
                    black_box(s.full.display().pixels()[0]);
                    times[5][k].push(t.elapsed());
                    s.words.fill(0);
                    let t = Instant::now();
                    s.fresh
                        .paint_frame_xrgb(&mut s.words, size)
                        .map_err(|e| e.to_string())?;
                    black_box(s.words[s.words.len() / 2]);
                    times[6][k].push(t.elapsed());
                    let t = Instant::now();
                    s.fresh.set_frame(&still.primitives37, 1.0);
                    times[7][k].push(t.elapsed());
                    let t = Instant::now();
                    let (r, c) = &mut s.phased;
                    r.set_frame(&still.primitives37, 1.0);
                    c.tick_with(r);
                    black_box(c.display().pixels()[0]);
                    times[8][k].push(t.elapsed());
                }
                // The drag goes on where the last round left it, BLOCK frames a round.
                let (r, c, shown) = &mut s.dragged;
                for i in 0..BLOCK {
                    let f = &drag[1 + (round * BLOCK + i) % (drag.len() - 1)];
                    let t = Instant::now();
                    dragged_frame(r, c, shown, f, size)?;
                    times[9][k].push(t.elapsed());
                }
                Ok(())
            })?;
        }
    }
    // The same bytes at both thread counts.
    let same = states[0].words == states[1].words
        && states[0].full.display() == states[1].full.display()
        && states[0].phased.1.display() == states[1].phased.1.display()
        && states[0].dragged.1.display() == states[1].dragged.1.display();
    println!(
        "egui 0.34's demo at {}x{}, 1 thread against 2 (rayon pools), medians of {} frames each:",
        size.width(),
        size.height(),
        cli.rounds as usize * BLOCK
    );
    println!(
        "| | 1 thread, ms | 2 threads, ms | speed-up | serial share (Amdahl) | predicted on 4 / 8 / 16 cores |"
    );
    println!("|---|---|---|---|---|---|");
    let mut medians = Vec::new();
    for (name, t) in THREAD_ROWS.iter().zip(&times) {
        let (one, two) = (cli::median_ms(&t[0]), cli::median_ms(&t[1]));
        medians.push((one, two));
        let speed_up = one / two;
        // 1 / S2 = s + (1 - s) / 2, so s = 2 / S2 - 1.
        let serial = (2.0 / speed_up - 1.0).clamp(0.0, 1.0);
        let predict = |p: f64| 1.0 / (serial + (1.0 - serial) / p);
        println!(
            "| {name} | {one:.2} | {two:.2} | {speed_up:.2}x | {:.0}% | {:.1}x / {:.1}x / {:.1}x |",
            serial * 100.0,
            predict(4.0),
            predict(8.0),
            predict(16.0)
        );
    }
    let speed_up = |row: usize| medians[row].0 / medians[row].1;
    println!(
        "frameless's new frame split over 2 threads gains {:.2}x, whole copies of it at once {:.2}x (what the machine allows): {:.2} of it",
        speed_up(5),
        speed_up(2),
        speed_up(5) / speed_up(2)
    );
    println!(
        "frameless's new frame against the peer's with rayon, at 2 threads: {:.2}x (against its direct renderer: {:.2}x); identical bytes at 1 and 2 threads: {same}",
        medians[5].1 / medians[3].1,
        medians[5].1 / medians[4].1
    );
    if !same {
        return Err("frameless's output changed with the thread count".into());
    }
    Ok(())
}
