//! The window layer under a second Wayland compositor, sway (wlroots; its headless backend and
//! pixman renderer), which does what headless Weston cannot: it resizes, hides and closes a
//! window on its own (`swaymsg`), as a user's clicks would, rescales a live output, and
//! `grim` grabs its screen. The screen must show exactly what the runner presented; the
//! compositor's close request ends the run with status 0; a hidden window runs no tick. Without sway installed the tests are
//! skipped, except in CI, which installs it.
#![cfg(all(feature = "window", feature = "tiny-skia"))]

use std::os::unix::fs::MetadataExt as _;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use frameless::testing::RgbaImage;

#[path = "common/support.rs"]
#[allow(dead_code, reason = "shared by the tests, each uses a part")]
mod support;

#[path = "common/wayland.rs"]
mod shared;
use shared::{check_demo, find, last_tick, offscreen_demo, out_dir};

/// The criteria that pick our window out of sway's tree (every example's title starts so).
const OURS: &str = "[title=\"^frameless\"]";

/// A headless sway, stopped when dropped.
struct Sway {
    child: Child,
    runtime: PathBuf,
    /// The Wayland socket's name in `runtime`.
    socket: String,
    /// sway's IPC socket, for `swaymsg`.
    ipc: PathBuf,
}

impl Sway {
    /// Starts sway for test `name` with a 1280x800 output at `scale`; new windows float at the
    /// size they ask for, with no border. `None` (skipped) where sway is not installed outside
    /// CI.
    fn start(name: &str, scale: u32) -> Option<Sway> {
        if let Err(e) = Command::new("sway").arg("--version").output() {
            assert!(
                std::env::var_os("CI").is_none(),
                "CI must install sway: {e}"
            );
            eprintln!("skipped: no sway ({e})");
            return None;
        }
        let runtime = std::env::temp_dir().join(format!("frameless-sway-{name}"));
        let _ = std::fs::remove_dir_all(&runtime);
        std::fs::create_dir_all(&runtime).unwrap();
        std::fs::set_permissions(
            &runtime,
            std::os::unix::fs::PermissionsExt::from_mode(0o700),
        )
        .unwrap();
        let config = runtime.join("config");
        std::fs::write(
            &config,
            format!(
                "output HEADLESS-1 resolution 1280x800 scale {scale}\n\
                 default_border none\n\
                 default_floating_border none\n\
                 for_window {OURS} floating enable\n"
            ),
        )
        .unwrap();
        // sway refuses to run as root (it could not drop the rights again), and CI runs as
        // root: there it runs as `nobody`, in a runtime directory of that user's. Our clients
        // (root) may still connect to its sockets.
        let mut command = if std::fs::metadata(&runtime).unwrap().uid() == 0 {
            std::os::unix::fs::chown(&runtime, Some(65534), Some(65534)).unwrap();
            let mut c = Command::new("setpriv");
            c.args(["--reuid=65534", "--regid=65534", "--clear-groups", "sway"]);
            c
        } else {
            Command::new("sway")
        };
        let child = command
            .arg("--config")
            .arg(&config)
            .env("XDG_RUNTIME_DIR", &runtime)
            .env("WLR_BACKENDS", "headless")
            .env("WLR_RENDERER", "pixman")
            .env("WLR_LIBINPUT_NO_DEVICES", "1")
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .stdout(Stdio::null())
            .stderr(
                std::fs::File::create(std::env::temp_dir().join(format!("sway-{name}.log")))
                    .unwrap(),
            )
            .spawn()
            .expect("sway starts");
        let mut sway = Sway {
            child,
            runtime,
            socket: String::new(),
            ipc: PathBuf::new(),
        };
        // wlroots names its socket wayland-N, and sway its IPC socket after its pid.
        let deadline = Instant::now() + Duration::from_secs(20);
        while sway.socket.is_empty() || sway.ipc.as_os_str().is_empty() {
            assert!(
                sway.child.try_wait().unwrap().is_none(),
                "sway ended at its start (its log: {})",
                std::env::temp_dir()
                    .join(format!("sway-{name}.log"))
                    .display()
            );
            assert!(Instant::now() < deadline, "sway did not open its sockets");
            std::thread::sleep(Duration::from_millis(50));
            for entry in std::fs::read_dir(&sway.runtime).unwrap() {
                let path = entry.unwrap().path();
                let file = path.file_name().unwrap().to_string_lossy().into_owned();
                if file.starts_with("wayland-") && !file.ends_with(".lock") {
                    sway.socket = file;
                } else if file.starts_with("sway-ipc.") {
                    sway.ipc = path;
                }
            }
        }
        Some(sway)
    }

    /// `program` set up to run on this compositor, with no X display.
    fn command(&self, program: impl AsRef<std::ffi::OsStr>) -> Command {
        shared::client(program, &self.runtime, &self.socket)
    }

    /// Whether sway carried out `command` (sway's command language) on our window.
    fn tell(&self, command: &str) -> bool {
        self.message(&format!("{OURS} {command}"))
    }

    /// Whether sway carried out `command` (sway's command language).
    fn message(&self, command: &str) -> bool {
        let out = Command::new("swaymsg")
            .arg("--socket")
            .arg(&self.ipc)
            .arg(command)
            .output()
            .expect("swaymsg (in Debian's sway package)");
        out.status.success() && String::from_utf8_lossy(&out.stdout).contains("\"success\": true")
    }

    /// Waits until our window is in sway's tree (a command on it succeeds).
    fn wait_for_window(&self, app: &mut Child) {
        let deadline = Instant::now() + Duration::from_secs(20);
        while !self.tell("mark --add ours") {
            assert!(
                app.try_wait().unwrap().is_none(),
                "the app ended before its window appeared"
            );
            assert!(Instant::now() < deadline, "the window never appeared");
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// egui's demo (`egui_demo` with `args`) started on this compositor, saving its last
    /// display as `presented` when it closes.
    fn demo(&self, args: &[&str], presented: &std::path::Path) -> Child {
        self.command(support::example("egui_demo"))
            .args(args)
            .arg("--screenshot")
            .arg(presented)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    }

    /// Starts egui's demo with `args`, waits for its window and then `settle`, and grabs the
    /// screen into `dir`: the screen, where the demo will save its last display, and the
    /// still running demo.
    fn show(
        &self,
        args: &[&str],
        dir: &std::path::Path,
        settle: Duration,
    ) -> (RgbaImage, PathBuf, Child) {
        let presented = dir.join("presented.png");
        let mut app = self.demo(args, &presented);
        self.wait_for_window(&mut app);
        std::thread::sleep(settle);
        (self.screenshot(dir.join("screen.png")), presented, app)
    }

    /// One output of the compositor (`name`), as `grim` grabs it.
    fn screenshot_of(&self, name: &str, path: PathBuf) -> RgbaImage {
        let status = self
            .command("grim")
            .args(["-o", name])
            .arg(&path)
            .status()
            .expect("grim (CI installs it)");
        assert!(status.success(), "grim: {status}");
        RgbaImage::load_png(path).unwrap()
    }

    /// The compositor's whole output, as `grim` grabs it.
    fn screenshot(&self, path: PathBuf) -> RgbaImage {
        let status = self
            .command("grim")
            .arg(&path)
            .status()
            .expect("grim (CI installs it)");
        assert!(status.success(), "grim: {status}");
        RgbaImage::load_png(path).unwrap()
    }
}

impl Drop for Sway {
    fn drop(&mut self) {
        self.child.kill().ok();
        self.child.wait().ok();
    }
}

/// The CPU time process `pid` has used so far, user and system (`/proc/PID/stat`, in clock
/// ticks of 1/100 s, Linux's `USER_HZ`).
fn cpu_seconds(pid: u32) -> f64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).expect("the process runs");
    // The fields after the parenthesized name: utime and stime are the 12th and 13th.
    let fields: Vec<&str> = stat.rsplit(") ").next().unwrap().split(' ').collect();
    let ticks: u64 = fields[11].parse::<u64>().unwrap() + fields[12].parse::<u64>().unwrap();
    ticks as f64 / 100.0
}

/// Waits at most `limit` for `app` to end; its output, or a failure that says it did not.
fn ended_within(mut app: Child, limit: Duration, what: &str) -> std::process::Output {
    let deadline = Instant::now() + limit;
    while app.try_wait().unwrap().is_none() {
        if Instant::now() >= deadline {
            app.kill().ok();
            let out = app.wait_with_output().unwrap();
            panic!(
                "{what}: still running {limit:?} later: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    app.wait_with_output().unwrap()
}

#[test]
fn the_compositor_resizes_hides_shows_and_closes_the_egui_demo_under_sway() {
    const RESIZED: (u32, u32) = (700, 500);
    let Some(sway) = Sway::start("demo", 1) else {
        return;
    };
    let dir = out_dir("sway-demo");
    let presented = dir.join("presented.png");
    // A time limit far beyond the test's few seconds: a close that is not acted upon ends
    // the run only then, and the test fails on the time it took.
    let mut app = sway.demo(
        &["--size", "800x600", "--grid", "2", "--seconds", "60"],
        &presented,
    );
    sway.wait_for_window(&mut app);
    let opened = Instant::now();
    std::thread::sleep(Duration::from_millis(1000));
    assert!(
        sway.tell(&format!("resize set {} {}", RESIZED.0, RESIZED.1)),
        "sway did not resize the window"
    );
    std::thread::sleep(Duration::from_millis(1500));
    let resized = sway.screenshot(dir.join("resized.png"));
    // Hidden (sway's scratchpad is its minimize) and shown again.
    assert!(sway.tell("move scratchpad"), "sway did not hide the window");
    std::thread::sleep(Duration::from_millis(1000));
    let hidden = sway.screenshot(dir.join("hidden.png"));
    assert!(sway.tell("scratchpad show"), "sway did not show the window");
    std::thread::sleep(Duration::from_millis(1000));
    let shown = sway.screenshot(dir.join("shown.png"));
    // The compositor's close request (xdg_toplevel.close), as its close button sends it.
    assert!(sway.tell("kill"), "sway did not send the close request");
    let out = ended_within(app, Duration::from_secs(10), "the closed egui demo");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        opened.elapsed() < Duration::from_secs(30),
        "ended by its time limit, not by the close request: {stdout}"
    );
    let presented = RgbaImage::load_png(&presented).unwrap();
    assert_eq!(
        (presented.size().width(), presented.size().height()),
        RESIZED,
        "the display did not follow the compositor's size"
    );
    for (what, screen) in [("resized", &resized), ("shown again", &shown)] {
        let found = find(screen, &presented);
        assert!(
            found.is_some_and(|(_, differing)| differing == 0),
            "{what}: the screen does not show what was presented: {found:?}"
        );
    }
    assert!(
        find(&hidden, &presented).is_none_or(|(_, differing)| differing > 0),
        "the hidden window is still on the screen"
    );
    // Still since soon after the resize: no tick while it was hidden and shown again.
    let last = last_tick(&stdout);
    assert!(last < 3.5, "the still demo ticked at {last} s: {stdout}");
    assert!(
        offscreen_demo(RESIZED, 1) == presented,
        "the window the compositor resized is not what run_offscreen renders at that size"
    );
}

#[test]
fn a_hidden_window_runs_no_tick_under_sway() {
    let Some(sway) = Sway::start("hidden", 1) else {
        return;
    };
    // The shell animates: it ticks at the display's rate while it is shown.
    let app = || {
        let mut app = sway
            .command(support::example("shell"))
            .args(["--seconds", "5"])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        sway.wait_for_window(&mut app);
        app
    };
    let ticks = |out: &std::process::Output| -> u64 {
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{stdout}");
        stdout
            .split(" ticks,")
            .next()
            .and_then(|t| t.trim().parse().ok())
            .unwrap_or_else(|| panic!("no ticks in {stdout}"))
    };
    let shown = ticks(&ended_within(app(), Duration::from_secs(20), "the shell"));
    // Shown 1 s, hidden 3 s, shown again.
    let hiding = app();
    std::thread::sleep(Duration::from_millis(1000));
    assert!(sway.tell("move scratchpad"), "sway did not hide the window");
    // The CPU time it takes while hidden, from 0.5 s after the hiding to 3 s.
    std::thread::sleep(Duration::from_millis(500));
    let before = cpu_seconds(hiding.id());
    std::thread::sleep(Duration::from_millis(2500));
    let hidden_cpu = cpu_seconds(hiding.id()) - before;
    assert!(sway.tell("scratchpad show"), "sway did not show the window");
    let out = ended_within(hiding, Duration::from_secs(20), "the hidden shell");
    let hidden = ticks(&out);
    let last = last_tick(&String::from_utf8_lossy(&out.stdout));
    println!(
        "shown 5 s: {shown} ticks; hidden 3 s of 5: {hidden} ticks, the last at {last} s, \
         {hidden_cpu:.2} s of CPU in 2.5 s hidden"
    );
    assert!(
        hidden_cpu < 0.1,
        "the hidden shell took {hidden_cpu:.2} s of CPU in 2.5 s"
    );
    // Shown all the time it ticks about 5 s x 60 Hz; hidden for 3 of those seconds, about
    // 2 s x 60 Hz, and again at the end.
    assert!(
        shown > 200,
        "the shown shell ticked only {shown} times in 5 s"
    );
    assert!(
        hidden * 10 < shown * 6,
        "hidden for 3 s of 5, the shell ticked {hidden} times (shown all along: {shown})"
    );
    assert!(
        last > 4.5,
        "the shell did not tick again once shown: last tick at {last} s"
    );
}

#[test]
fn the_egui_demo_shows_what_it_presents_under_sway_at_scale_2() {
    const POINTS: (u32, u32) = (500, 350);
    let Some(sway) = Sway::start("scale-2", 2) else {
        return;
    };
    let (screen, presented, app) = sway.show(
        &["--size", "500x350", "--grid", "2", "--seconds", "3"],
        &out_dir("sway-scale-2"),
        Duration::from_millis(1500),
    );
    let out = ended_within(app, Duration::from_secs(10), "the egui demo");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    let presented = RgbaImage::load_png(&presented).unwrap();
    check_demo("sway at scale 2", (&stdout, &screen, &presented), POINTS, 2);
}

/// egui's demo, 500x350 points, shown on sway's output `first` at scale 1; then `change`
/// brings it to scale 2, where it is seen on output `then`. The screen must show the demo as
/// `run_offscreen` renders it at one pixel a point before, and at two after (`check_demo`).
fn follows_scale_2(sway: &Sway, what: &str, (first, then): (&str, &str), change: impl FnOnce()) {
    const POINTS: (u32, u32) = (500, 350);
    let dir = out_dir(&format!("sway-{what}"));
    let presented = dir.join("presented.png");
    let mut app = sway.demo(
        &["--size", "500x350", "--grid", "2", "--seconds", "5"],
        &presented,
    );
    sway.wait_for_window(&mut app);
    std::thread::sleep(Duration::from_millis(1500));
    let before = sway.screenshot_of(first, dir.join("before.png"));
    change();
    std::thread::sleep(Duration::from_millis(2000));
    let screen = sway.screenshot_of(then, dir.join("screen.png"));
    let out = ended_within(app, Duration::from_secs(10), "the egui demo");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    let found = find(&before, &offscreen_demo(POINTS, 1));
    assert!(
        found.is_some_and(|(_, differing)| differing == 0),
        "{what}: at scale 1 the screen does not show the demo at one pixel a point: {found:?}"
    );
    let presented = RgbaImage::load_png(&presented).unwrap();
    check_demo(what, (&stdout, &screen, &presented), POINTS, 2);
}

#[test]
fn the_egui_demo_follows_its_output_from_scale_1_to_2_under_sway() {
    let Some(sway) = Sway::start("rescale", 1) else {
        return;
    };
    follows_scale_2(&sway, "rescale", ("HEADLESS-1", "HEADLESS-1"), || {
        // The output's scale changes under the running window, as a user's display settings
        // do.
        assert!(
            sway.message("output HEADLESS-1 scale 2"),
            "sway did not change the output's scale"
        );
        // sway keeps the window's place in points, which at scale 2 lies partly past the
        // output (640x400 points now): moved to its corner to be seen whole.
        assert!(
            sway.tell("move position 0 0"),
            "sway did not move the window"
        );
    });
}

#[test]
fn the_egui_demo_moved_to_an_output_at_scale_2_follows_it_under_sway() {
    let Some(sway) = Sway::start("move-output", 1) else {
        return;
    };
    // A second output, at scale 2, right of the first (sway places the first anew when one
    // is added: both are placed here).
    assert!(sway.message("create_output"), "sway made no second output");
    assert!(
        sway.message("output HEADLESS-2 resolution 1280x800 position 1280 0 scale 2")
            && sway.message("output HEADLESS-1 position 0 0"),
        "sway did not set up the outputs"
    );
    follows_scale_2(&sway, "move-output", ("HEADLESS-1", "HEADLESS-2"), || {
        assert!(
            sway.tell("move container to output HEADLESS-2"),
            "sway did not move the window"
        );
        // At the new output's corner (a floating window's place is relative to its output).
        assert!(
            sway.tell("move position 0 0"),
            "sway did not place the window"
        );
    });
}
