//! The window layer under Wayland: each test starts Weston's headless backend (pixman
//! renderer, `--debug` so that `weston-screenshooter` may grab its screen) on a socket of its
//! own, runs a window there with no X display, and stops it. The screen must show exactly
//! what the runner presented, at scale 1 and 2; the window resizes and closes when its app
//! asks, idles, and exits with status 0. Without Weston installed the tests are skipped,
//! except in CI, which installs it.
#![cfg(all(feature = "window", feature = "tiny-skia"))]

use std::io::BufRead;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use frameless::testing::RgbaImage;
use frameless::window::{RunReport, TickTimes, UiApp, WindowApp, WindowOptions, run_offscreen};
use frameless::{Grid, TickReport};

#[path = "common/support.rs"]
#[allow(dead_code, reason = "shared by the tests, each uses a part")]
mod support;

#[path = "common/wayland.rs"]
mod shared;
use shared::{check_demo, find, last_tick, out_dir};

/// A headless Weston, stopped when dropped.
struct Weston {
    child: Child,
    runtime: PathBuf,
    socket: String,
}

impl Weston {
    /// Starts Weston for test `name` at output scale `scale`; `None` (skipped) where it is
    /// not installed outside CI.
    fn start(name: &str, scale: u32) -> Option<Weston> {
        let runtime = std::env::temp_dir().join(format!("frameless-wayland-{name}"));
        std::fs::create_dir_all(&runtime).unwrap();
        std::fs::set_permissions(
            &runtime,
            std::os::unix::fs::PermissionsExt::from_mode(0o700),
        )
        .unwrap();
        let socket = format!("frameless-{name}");
        let _ = std::fs::remove_file(runtime.join(&socket));
        let child = Command::new("weston")
            .args([
                "--backend=headless-backend.so",
                "--use-pixman",
                "--debug",
                "--width=1280",
                "--height=900",
                &format!("--scale={scale}"),
                &format!("--socket={socket}"),
            ])
            .env("XDG_RUNTIME_DIR", &runtime)
            .arg(format!("--log={}", runtime.join("weston.log").display()))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn();
        let child = match child {
            Ok(child) => child,
            Err(e) => {
                assert!(
                    std::env::var_os("CI").is_none(),
                    "CI must install weston: {e}"
                );
                eprintln!("skipped: no weston ({e})");
                return None;
            }
        };
        let weston = Weston {
            child,
            runtime,
            socket,
        };
        let deadline = Instant::now() + Duration::from_secs(20);
        while !weston.runtime.join(&weston.socket).exists() {
            assert!(Instant::now() < deadline, "weston did not open its socket");
            std::thread::sleep(Duration::from_millis(50));
        }
        Some(weston)
    }

    /// `program` set up to run on this compositor, with no X display.
    fn command(&self, program: impl AsRef<std::ffi::OsStr>) -> Command {
        shared::client(program, &self.runtime, &self.socket)
    }

    /// Runs example `name` to its end; its exit status, stdout and stderr.
    fn run(&self, name: &str, args: &[&str]) -> (std::process::ExitStatus, String, String) {
        let out = self
            .command(support::example(name))
            .args(args)
            .output()
            .unwrap();
        (
            out.status,
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    }

    /// Runs window example `name` with `args`, which must close it after 3 s; grabs the
    /// screen at 2 s, once it is idle and faded in. The screen, what the example presented
    /// last (its `--screenshot`, into `dir`) and its report, once it exited with status 0.
    fn show(&mut self, name: &str, args: &[&str], dir: &Path) -> (RgbaImage, RgbaImage, String) {
        let presented = dir.join("presented.png");
        let app = self
            .command(support::example(name))
            .args(args)
            .arg("--screenshot")
            .arg(&presented)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(2000));
        let screen = self.screenshot();
        screen.save_png(dir.join("screen.png")).unwrap();
        let out = app.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let presented = RgbaImage::load_png(&presented).unwrap();
        (
            screen,
            presented,
            String::from_utf8_lossy(&out.stdout).into_owned(),
        )
    }

    /// Runs this binary's ignored test `app` on this compositor (a process of its own: the
    /// window system is chosen per process), which saves its last display as
    /// `presented.png` in `dir` (told by `FRAMELESS_WAYLAND_OUT`); once it prints a line
    /// starting with `says`, waits `settle` and grabs the screen (also saved into `dir`).
    /// The screen and the lines the app printed after that one, once it exited with status 0.
    fn run_app_test(
        &mut self,
        app: &str,
        dir: &Path,
        says: &str,
        settle: Duration,
    ) -> (RgbaImage, Vec<String>) {
        let mut child = self
            .command(std::env::current_exe().unwrap())
            .args(["--exact", app, "--ignored", "--nocapture"])
            .env("FRAMELESS_WAYLAND_OUT", dir.join("presented.png"))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut lines = std::io::BufReader::new(child.stdout.take().unwrap()).lines();
        let said = lines
            .by_ref()
            .map_while(Result::ok)
            .find(|l| l.starts_with(says));
        assert!(said.is_some(), "{app} never said '{says}'");
        std::thread::sleep(settle);
        let screen = self.screenshot();
        screen.save_png(dir.join("screen.png")).unwrap();
        let rest: Vec<String> = lines.map_while(Result::ok).collect();
        let out = child.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "{app}: {}\n{}",
            rest.join("\n"),
            String::from_utf8_lossy(&out.stderr)
        );
        (screen, rest)
    }

    /// Whether Weston still runs, or how it ended, for a failure's message.
    fn state(&mut self) -> String {
        match self.child.try_wait() {
            Ok(None) => "weston still runs".into(),
            Ok(Some(status)) => format!(
                "weston ended: {status} (its log: {})",
                self.runtime.join("weston.log").display()
            ),
            Err(e) => format!("weston's state is unknown: {e}"),
        }
    }

    /// The compositor's whole screen, as `weston-screenshooter` grabs it.
    fn screenshot(&mut self) -> RgbaImage {
        let dir = self.runtime.join("shots");
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let status = self
            .command("weston-screenshooter")
            .current_dir(&dir)
            .status()
            .expect("weston-screenshooter (Debian's weston package has it)");
        assert!(
            status.success(),
            "weston-screenshooter: {status}; {}",
            self.state()
        );
        let shot = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.extension().is_some_and(|e| e == "png"))
            .expect("weston-screenshooter wrote no PNG");
        RgbaImage::load_png(shot).unwrap()
    }
}

impl Drop for Weston {
    fn drop(&mut self) {
        self.child.kill().ok();
        self.child.wait().ok();
    }
}

#[test]
fn the_egui_demo_shows_what_it_presents_under_wayland_at_scale_1_and_2() {
    const POINTS: (u32, u32) = (500, 350);
    for scale in [1u32, 2] {
        let Some(mut weston) = Weston::start(&format!("demo-{scale}"), scale) else {
            return;
        };
        let size = format!("{}x{}", POINTS.0, POINTS.1);
        let mut args = vec!["--size", &size, "--grid", "2", "--seconds", "3"];
        // At scale 2 the window opens at scale 1 and then enters the output: winit redraws
        // its decorations for the new scale, and their drawing grows the shared-memory pool
        // that holds the old ones. Weston 10's pixman renderer keeps reading the old ones at
        // the pool's old address, which the growth unmapped, and crashes (a segfault in
        // `pixman_image_composite32`, seen with gdb, in about 1 run in 12). Our own buffers
        // are only resized once Weston has released them.
        if scale != 1 {
            args.push("--no-decorations");
        }
        let (screen, presented, stdout) =
            weston.show("egui_demo", &args, &out_dir(&format!("demo-{scale}")));
        // Converged and idle long before the screen was grabbed (the last tick comes at
        // about 0.1 s).
        assert!(
            last_tick(&stdout) < 1.5,
            "scale {scale}: not idle: {stdout}"
        );
        check_demo(
            &format!("Weston at scale {scale}"),
            (&stdout, &screen, &presented),
            POINTS,
            scale,
        );
    }
}

#[test]
fn the_shell_shows_what_it_presents_and_idles_under_wayland() {
    let Some(mut weston) = Weston::start("shell", 1) else {
        return;
    };
    let (screen, presented, stdout) =
        weston.show("shell", &["--paused", "--seconds", "3"], &out_dir("shell"));
    // It converged, then nothing ran.
    let last = last_tick(&stdout);
    assert!(last < 1.5, "the paused shell still ticked at {last} s");
    let found = find(&screen, &presented);
    assert!(
        found.is_some_and(|(_, differing)| differing == 0),
        "the screen does not show what the shell presented: {found:?}"
    );
}

#[test]
fn the_egui_demo_exits_cleanly_under_wayland() {
    let Some(weston) = Weston::start("exit", 1) else {
        return;
    };
    // Three times: the crash at exit (smithay-clipboard's thread destroying its Wayland
    // objects after the connection had closed) came at every exit.
    for _ in 0..3 {
        let (status, stdout, stderr) =
            weston.run("egui_demo", &["--grid", "2", "--exit-after-ticks", "20"]);
        assert!(status.success(), "{status}: {stderr}");
        assert!(stdout.starts_with("20 ticks"), "{stdout}");
    }
}

/// The size the app of [`resizing_app_under_wayland`] asks for, in points.
const RESIZED: (f32, f32) = (420.0, 300.0);

/// The UI of the resizing app: the same at any size, so that `run_offscreen` can repeat it.
fn resizing_ui(ui: &mut egui::Ui) {
    ui.heading("frameless under Wayland");
    ui.label("This window asked for its own size, and will close itself.");
}

#[test]
fn a_window_resizes_and_closes_when_its_app_asks_under_wayland() {
    let Some(mut weston) = Weston::start("resize", 1) else {
        return;
    };
    let dir = out_dir("resize");
    // The screen is grabbed once the new size has settled and Weston's desktop shell has
    // faded the new window in (grabbed at 0.7 s after the resize, its text was still one
    // level darker than presented).
    let (screen, _) = weston.run_app_test(
        "resizing_app_under_wayland",
        &dir,
        "resized",
        Duration::from_millis(1500),
    );
    let presented = RgbaImage::load_png(dir.join("presented.png")).unwrap();
    assert_eq!(
        (presented.size().width(), presented.size().height()),
        (RESIZED.0 as u32, RESIZED.1 as u32)
    );
    let found = find(&screen, &presented);
    assert!(
        found.is_some_and(|(_, differing)| differing == 0),
        "the screen does not show the resized window: {found:?}"
    );
    let options = WindowOptions {
        size: (f64::from(RESIZED.0), f64::from(RESIZED.1)),
        grid: Grid::new(2).unwrap(),
        ..WindowOptions::default()
    };
    let offscreen = run_offscreen(&options, UiApp(resizing_ui), 10_000).unwrap();
    assert!(
        RgbaImage::from_display(&offscreen.display.unwrap()) == presented,
        "the resized window is not what run_offscreen renders at that size"
    );
}

/// The app that [`a_window_resizes_and_closes_when_its_app_asks_under_wayland`] runs in a
/// process of its own on its Weston (the window system is chosen per process): it asks for
/// [`RESIZED`] in its first frame, says so once egui's screen has that size, keeps still 2.5 s
/// (no tick may run after the first half second), and sends `ViewportCommand::Close`.
#[test]
#[ignore = "run by a_window_resizes_and_closes_when_its_app_asks_under_wayland on its Weston"]
fn resizing_app_under_wayland() {
    let out = std::env::var_os("FRAMELESS_WAYLAND_OUT")
        .expect("run by a_window_resizes_and_closes_when_its_app_asks_under_wayland");
    struct Resizing {
        resized_at: Option<Instant>,
        /// Ticks that ran more than half a second after the new size came.
        late_ticks: u32,
    }
    impl WindowApp for Resizing {
        fn ui(&mut self, ui: &mut egui::Ui) {
            let ctx = ui.ctx().clone();
            let size = ctx.content_rect().size();
            match self.resized_at {
                None if size == egui::vec2(RESIZED.0, RESIZED.1) => {
                    println!("resized to {size:?}");
                    self.resized_at = Some(Instant::now());
                    ctx.request_repaint_after(Duration::from_millis(2500));
                }
                None => ctx.send_viewport_cmd(egui::ViewportCommand::InnerSize(egui::vec2(
                    RESIZED.0, RESIZED.1,
                ))),
                Some(at) => match Duration::from_millis(2500).checked_sub(at.elapsed()) {
                    Some(left) if !left.is_zero() => ctx.request_repaint_after(left),
                    _ => ctx.send_viewport_cmd(egui::ViewportCommand::Close),
                },
            }
            resizing_ui(ui);
        }
        fn ticked(&mut self, _: &TickReport, _: &TickTimes) {
            if self
                .resized_at
                .is_some_and(|at| at.elapsed() > Duration::from_millis(500))
            {
                self.late_ticks += 1;
            }
        }
    }
    let options = WindowOptions {
        size: (640.0, 480.0),
        grid: Grid::new(2).unwrap(),
        exit_after: Some(Duration::from_secs(20)),
        ..WindowOptions::default()
    };
    let mut app = Resizing {
        resized_at: None,
        late_ticks: 0,
    };
    let report: RunReport = frameless::window::run(options, &mut app).unwrap();
    assert!(app.resized_at.is_some(), "never resized");
    assert!(
        app.resized_at.unwrap().elapsed() < Duration::from_secs(10),
        "closed by the time limit, not by the app"
    );
    assert_eq!(app.late_ticks, 0, "ticks ran while the window was still");
    let display = report.display.unwrap();
    RgbaImage::from_display(&display).save_png(out).unwrap();
}

#[test]
fn a_minimized_window_runs_no_tick_under_wayland() {
    let Some(mut weston) = Weston::start("minimize", 1) else {
        return;
    };
    let dir = out_dir("minimize");
    let (screen, said) = weston.run_app_test(
        "minimizing_app_under_wayland",
        &dir,
        "minimized",
        Duration::from_millis(1000),
    );
    println!("{}", said.join("\n"));
    // What it showed last, before it was minimized, is no longer on the screen.
    let presented = RgbaImage::load_png(dir.join("presented.png")).unwrap();
    assert!(
        find(&screen, &presented).is_none_or(|(_, differing)| differing > 0),
        "the minimized window is still on the screen"
    );
}

/// The app that [`a_minimized_window_runs_no_tick_under_wayland`] runs on its Weston: it
/// animates (a new frame every tick), minimizes itself after 1 s (`ViewportCommand::Minimized`)
/// and ends by its time limit, 4 s; no tick may run from 0.3 s after the minimizing on (the
/// compositor sends no frame callback to a window it does not show).
#[test]
#[ignore = "run by a_minimized_window_runs_no_tick_under_wayland on its Weston"]
fn minimizing_app_under_wayland() {
    let out = std::env::var_os("FRAMELESS_WAYLAND_OUT")
        .expect("run by a_minimized_window_runs_no_tick_under_wayland");
    #[derive(Default)]
    struct Minimizing {
        started: Option<Instant>,
        minimized_at: Option<Instant>,
        /// Ticks before the minimizing, and from 0.3 s after it on.
        shown_ticks: u32,
        hidden_ticks: u32,
    }
    impl WindowApp for Minimizing {
        fn ui(&mut self, ui: &mut egui::Ui) {
            let ctx = ui.ctx().clone();
            let started = *self.started.get_or_insert_with(Instant::now);
            if self.minimized_at.is_none() && started.elapsed() > Duration::from_secs(1) {
                ctx.send_viewport_cmd(egui::ViewportCommand::Minimized(true));
                self.minimized_at = Some(Instant::now());
                println!("minimized");
            }
            ui.heading(format!("{:.2} s", started.elapsed().as_secs_f64()));
            ctx.request_repaint();
        }
        fn ticked(&mut self, _: &TickReport, _: &TickTimes) {
            match self.minimized_at {
                None => self.shown_ticks += 1,
                Some(at) if at.elapsed() > Duration::from_millis(300) => self.hidden_ticks += 1,
                Some(_) => {}
            }
        }
    }
    let options = WindowOptions {
        size: (400.0, 200.0),
        grid: Grid::new(2).unwrap(),
        exit_after: Some(Duration::from_secs(4)),
        ..WindowOptions::default()
    };
    let mut app = Minimizing::default();
    let report: RunReport = frameless::window::run(options, &mut app).unwrap();
    println!(
        "{} ticks shown, {} minimized",
        app.shown_ticks, app.hidden_ticks
    );
    assert!(app.minimized_at.is_some(), "never minimized");
    assert!(
        app.shown_ticks > 20,
        "only {} ticks in the first second",
        app.shown_ticks
    );
    assert_eq!(
        app.hidden_ticks, 0,
        "ticks ran while the window was minimized"
    );
    RgbaImage::from_display(&report.display.unwrap())
        .save_png(out)
        .unwrap();
}
