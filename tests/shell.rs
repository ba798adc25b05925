//! The demo shell in a real window under Xvfb: a window dragged by its title bar with
//! synthetic pointer input (xdotool), the X server's screen grabbed and compared with what
//! the shell presented, then the window closed from outside.
#![cfg(all(feature = "window", feature = "tiny-skia"))]

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[path = "common/support.rs"]
#[allow(dead_code, reason = "shared by the tests, each uses a part")]
mod support;

#[path = "../examples/common/x11_drive.rs"]
#[allow(dead_code, reason = "shared with window_cost, each uses a part")]
mod x11_drive;

fn xdotool(args: &[&str]) -> String {
    let out = Command::new("xdotool")
        .args(args)
        .output()
        .expect("xdotool (CI installs it)");
    String::from_utf8_lossy(&out.stdout).trim().to_string()
}

/// Starts the shell with `args` and waits for its window: the process and the window's id.
/// A second start is allowed after a 30 s wait (seen once in four CI runs, cause unknown).
fn start_shell(args: &[&str]) -> (std::process::Child, String) {
    let start = || {
        Command::new(support::example("shell"))
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    // Once in four CI runs the window did not appear within 30 s (not reproduced since; the
    // cause is not known). A second start is allowed, and the first one's state is reported.
    let mut found = None;
    for attempt in 1..=2 {
        let mut shell = start();
        let deadline = Instant::now() + Duration::from_secs(30);
        let window = loop {
            let pid = shell.id().to_string();
            let id = xdotool(&["search", "--pid", &pid, "--name", "^frameless shell$"]);
            if !id.is_empty() {
                break Some(id);
            }
            if let Some(status) = shell.try_wait().unwrap() {
                let mut stderr = String::new();
                if let Some(mut pipe) = shell.stderr.take() {
                    std::io::Read::read_to_string(&mut pipe, &mut stderr).ok();
                }
                // Xvfb resets when its last client leaves (the shell before this one): a
                // connection in that moment is refused. Once, it is worth a second start.
                if attempt == 1 && stderr.contains("no display") {
                    eprintln!("attempt 1: the X server refused the shell ({stderr}); again");
                    std::thread::sleep(Duration::from_secs(1));
                    break None;
                }
                panic!("the shell exited ({status}) before its window appeared: {stderr}");
            }
            if Instant::now() >= deadline {
                break None;
            }
            std::thread::sleep(Duration::from_millis(100));
        };
        match window {
            Some(id) => {
                found = Some((shell, id));
                break;
            }
            None => {
                eprintln!("attempt {attempt}: the shell's window did not appear");
                shell.kill().ok();
                shell.wait().ok();
            }
        }
    }
    found.expect("the shell's window never appeared, twice")
}

/// Closes the shell as a window manager does, waits for it to exit, and checks that it
/// exited cleanly (status 0, no panic). A close that is not acted upon in 15 s is sent once
/// more (as a user clicks twice; seen once in CI, not reproduced); a shell still running 15 s
/// later is killed and the test fails, rather than hanging CI.
fn close_and_wait(mut shell: std::process::Child, window: &str) {
    for attempt in 1..=2 {
        let window: u32 = window.parse().expect("xdotool prints a decimal window id");
        // No window manager runs under Xvfb: the message its close button sends.
        x11_drive::X11::connect()
            .and_then(|x| x.close(window))
            .expect("the X server took the close message");
        let deadline = Instant::now() + Duration::from_secs(15);
        while Instant::now() < deadline {
            if shell.try_wait().unwrap().is_some() {
                let out = shell.wait_with_output().unwrap();
                let stderr = String::from_utf8_lossy(&out.stderr);
                assert!(out.status.success(), "{stderr}");
                assert!(!stderr.contains("panicked"), "{stderr}");
                return;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        eprintln!(
            "attempt {attempt}: the shell did not close within 15 s of WM_DELETE_WINDOW; its \
             threads: {}",
            threads(shell.id())
        );
    }
    let threads = threads(shell.id());
    shell.kill().ok();
    let out = shell.wait_with_output().unwrap();
    panic!(
        "the shell ignored two window-manager closes; its threads: {threads}; its stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Where each thread of process `pid` is: its name, state and the kernel function it sleeps
/// in (`/proc`), so that a close not acted upon says whether the shell was waiting for events
/// (`do_epoll_wait`, where winit waits: the close never woke it) or stuck (a lock's `futex_wait`, a
/// write to a full pipe).
fn threads(pid: u32) -> String {
    let Ok(tasks) = std::fs::read_dir(format!("/proc/{pid}/task")) else {
        return "gone".into();
    };
    let read = |task: &std::path::Path, file: &str| {
        std::fs::read_to_string(task.join(file)).unwrap_or_default()
    };
    tasks
        .filter_map(Result::ok)
        .map(|task| {
            let task = task.path();
            let stat = read(&task, "stat");
            // The state is the field after the parenthesized name.
            let state = stat.rsplit(") ").next().unwrap_or("?").chars().next();
            format!(
                "{} {} in {}",
                read(&task, "comm").trim(),
                state.unwrap_or('?'),
                read(&task, "wchan").trim()
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// What the shell says on stdout once its script is done (a thread reads it): under load a
/// script takes longer than its ticks at 60 Hz (once, with both cores busy, the screen was
/// grabbed mid-script after a fixed wait).
fn script_done(shell: &mut std::process::Child) -> std::sync::mpsc::Receiver<String> {
    let stdout = std::io::BufReader::new(shell.stdout.take().unwrap());
    let (tx, done) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        use std::io::BufRead as _;
        for line in stdout.lines().map_while(Result::ok) {
            if line.starts_with("script done") {
                tx.send(line).ok();
            }
        }
    });
    done
}

/// Waits until the script is done, then 2 s more for the display to settle and refine.
fn wait_for(done: &std::sync::mpsc::Receiver<String>) {
    done.recv_timeout(Duration::from_secs(90))
        .expect("the shell's script did not end within 90 s");
    std::thread::sleep(Duration::from_secs(2));
}

/// For a test that opens shells: `None` without a display (outside CI), else the lock that
/// keeps it the only one running and a fresh folder for its files.
fn window_test(name: &str) -> Option<(std::sync::MutexGuard<'static, ()>, std::path::PathBuf)> {
    if !support::has_display() {
        return None;
    }
    let one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = std::env::temp_dir().join(format!("frameless-shell-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    Some((one, dir))
}

/// The tests share one X server and its pointer: one shell at a time.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

#[test]
fn the_shell_drags_a_window_shows_on_screen_what_it_presented_and_closes_cleanly() {
    let Some((_one, dir)) = window_test("drag") else {
        return;
    };
    let presented = dir.join("presented.png");
    let screen = dir.join("screen.png");
    // Paused: once the drag is over, nothing moves, so the screen can be grabbed still.
    let (shell, window) = start_shell(&["--paused", "--screenshot", presented.to_str().unwrap()]);
    std::thread::sleep(Duration::from_millis(800));
    // Drag the Notes window (title bar at y 70..96) by 200, 100, in small steps.
    xdotool(&["mousemove", "150", "80"]);
    xdotool(&["mousedown", "1"]);
    for k in 1..=20 {
        xdotool(&[
            "mousemove",
            &format!("{}", 150 + 10 * k),
            &format!("{}", 80 + 5 * k),
        ]);
        std::thread::sleep(Duration::from_millis(30));
    }
    xdotool(&["mouseup", "1"]);
    // Move the pointer off the desktop windows and let the display converge and refine.
    xdotool(&["mousemove", "1000", "700"]);
    std::thread::sleep(Duration::from_millis(1500));
    support::grab_screen(&screen, (0, 0), 1100, 720);
    close_and_wait(shell, &window);
    let presented = frameless::testing::RgbaImage::load_png(&presented).unwrap();
    let screen = frameless::testing::RgbaImage::load_png(&screen).unwrap();
    // The X server shows exactly what the shell presented (buffer-age presents included).
    let c = frameless::testing::diff::compare(&presented, &screen).unwrap();
    assert_eq!(
        c.differing_pixels, 0,
        "screen and presented display differ: {c}"
    );
    // The Notes window moved: its blue title bar is at the new place, not the old.
    let blue = |x, y| presented.pixel(x, y).map(|p| p[2] > 150 && p[0] < 100);
    assert_eq!(
        blue(360, 180),
        Some(true),
        "the title bar is not where it was dragged to"
    );
    assert_eq!(
        blue(100, 80),
        Some(false),
        "the title bar is still at its old place"
    );
}

#[test]
fn the_shell_survives_resizing_unmapping_and_rapid_switching_while_dragging() {
    let Some((_one, dir)) = window_test("rough") else {
        return;
    };
    // A drag of the Notes window through 300 ticks with a key every 3 ticks: every grid,
    // variant, filter, exact or scattered egui, refinement, crisp and split switch, over and
    // over; then pause.
    let mut script = String::from("2 move 150 82\n3 down\n");
    let keys = [
        'v', '3', 'f', 's', 'h', '1', 'r', 'c', 'v', 'x', '4', 'd', 's', 'v', '2', 'x', 'r', 'c',
        'd',
    ];
    for t in 4..300u32 {
        let x = 150.0 + 200.0 * (t as f32 / 40.0).sin();
        let y = 82.0 + 90.0 * (t as f32 / 55.0).sin().abs();
        script.push_str(&format!("{t} move {x:.1} {y:.1}\n"));
        if t % 3 == 0 {
            script.push_str(&format!(
                "{t} key {}\n",
                keys[(t as usize / 3) % keys.len()]
            ));
        }
    }
    // It ends with damage tracking on (D toggles it), so that the display settles and the
    // screen can be compared with what was presented.
    let toggles = script.lines().filter(|l| l.ends_with("key d")).count();
    if toggles % 2 == 1 {
        script.push_str("300 key d\n");
    }
    script.push_str("300 up\n301 key p\n");
    let script_path = dir.join("rough.script");
    std::fs::write(&script_path, script).unwrap();
    let presented = dir.join("presented.png");
    let screen = dir.join("screen.png");
    let (mut shell, window) = start_shell(&[
        "--script",
        script_path.to_str().unwrap(),
        "--screenshot",
        presented.to_str().unwrap(),
    ]);
    let done = script_done(&mut shell);
    // Meanwhile: resized smaller and larger, unmapped (minimized) and mapped again.
    for step in [
        &["windowsize", &window, "700", "420"][..],
        &["windowunmap", &window][..],
        &["windowmap", &window][..],
        &["windowsize", &window, "1240", "780"][..],
        &["windowsize", &window, "300", "200"][..],
        &["windowunmap", &window][..],
        &["windowmap", &window][..],
        &["windowsize", &window, "1000", "640"][..],
    ] {
        xdotool(step);
        std::thread::sleep(Duration::from_millis(250));
    }
    // Until the script has paused the animations (its last event), then the display has
    // settled.
    wait_for(&done);
    support::grab_screen(&screen, (0, 0), 1000, 640);
    close_and_wait(shell, &window);
    let presented = frameless::testing::RgbaImage::load_png(&presented).unwrap();
    let s = presented.size();
    assert_eq!((s.width(), s.height()), (1000, 640));
    let screen = frameless::testing::RgbaImage::load_png(&screen).unwrap();
    let c = frameless::testing::diff::compare(&presented, &screen).unwrap();
    assert_eq!(
        c.differing_pixels, 0,
        "screen and presented display differ: {c}"
    );
    // No garbage: the wallpaper's gradient at the left edge, the panel at the right.
    let px = |x, y| presented.pixel(x, y).unwrap();
    for y in [100, 300, 500] {
        let [r, g, b, _] = px(4, y);
        assert!(
            b > r && b > g && b > 40,
            "wallpaper at (4,{y}) is {:?}",
            px(4, y)
        );
    }
}

#[test]
fn a_bad_script_is_refused_with_the_line_that_is_wrong() {
    // Refused before any window opens: no display needed.
    let dir = std::env::temp_dir().join(format!("frameless-shell-script-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (text, says) in [
        (
            "5 move 1 2\n3 down\n",
            "script line 2: ticks must not go back",
        ),
        ("# fine\n5 jump 1 2\n", "script line 2: expected 'move X Y'"),
        ("5 move nan 2\n", "move needs two finite coordinates"),
        ("5 key z\n", "key must be one of"),
        ("five up\n", "the first word must be a tick number"),
    ] {
        let path = dir.join("bad.script");
        std::fs::write(&path, text).unwrap();
        let out = Command::new(support::example("shell"))
            .args(["--script", path.to_str().unwrap()])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{text:?}: {stderr}");
        assert!(stderr.contains(says), "{text:?}: {stderr}");
    }
    let out = Command::new(support::example("shell"))
        .args(["--script", dir.join("missing.script").to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read script"));
}

#[test]
fn the_screen_shows_what_the_headless_render_of_the_same_input_shows() {
    let Some((_one, dir)) = window_test("same") else {
        return;
    };
    // The Photos window dragged and raised, at grid 3 with the randomized grid, then still.
    let mut script = String::from("1 key 3\n1 key v\n2 move 400 212\n3 down\n");
    for t in 4..160u32 {
        let x = 400.0 - 1.5 * t as f32;
        let y = 212.0 + 0.8 * t as f32;
        script.push_str(&format!("{t} move {x:.1} {y:.1}\n"));
    }
    script.push_str("160 up\n");
    let script_path = dir.join("same.script");
    std::fs::write(&script_path, script).unwrap();
    let screen = dir.join("screen.png");
    let headless = dir.join("headless.png");
    // The X pointer away from the window: no egui widget is hovered in either.
    xdotool(&["mousemove", "1270", "1010"]);
    let (mut shell, window) = start_shell(&["--paused", "--script", script_path.to_str().unwrap()]);
    // Until the script is done and the display has settled and refined.
    wait_for(&script_done(&mut shell));
    support::grab_screen(&screen, (0, 0), 1100, 720);
    close_and_wait(shell, &window);
    let run = Command::new(support::example("shell"))
        .args(["--headless", "--paused", "--script"])
        .arg(&script_path)
        .arg("--screenshot")
        .arg(&headless)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let screen = frameless::testing::RgbaImage::load_png(&screen).unwrap();
    let headless = frameless::testing::RgbaImage::load_png(&headless).unwrap();
    // The desktop, left of the control panel (whose live timings differ run to run).
    let mut differing = 0;
    for y in 0..720 {
        for x in 0..840 {
            differing += usize::from(screen.pixel(x, y) != headless.pixel(x, y));
        }
    }
    assert_eq!(differing, 0, "the screen and the headless render differ");
    // And the drag happened: Photos' title bar (red) where the script left it.
    let [r, g, b, _] = headless.pixel(200, 336).unwrap();
    assert!(
        r > 150 && g < 120 && b < 100,
        "({r},{g},{b}) is not Photos' title bar"
    );
}

#[test]
fn scripted_clicks_reach_eguis_widgets_as_real_ones_do() {
    // Headless: no display needed. A click on the panel's grid "4" button (an egui widget,
    // at (995, 36) of the 1100x720 shell) against the key that does the same, and against the
    // same pointer path with no click.
    let dir = std::env::temp_dir().join(format!("frameless-shell-click-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let render = |name: &str, script: &str| {
        let path = dir.join(format!("{name}.script"));
        std::fs::write(&path, script).unwrap();
        let png = dir.join(format!("{name}.png"));
        let run = Command::new(support::example("shell"))
            .args(["--headless", "--paused", "--ticks", "60", "--script"])
            .arg(&path)
            .arg("--screenshot")
            .arg(&png)
            .output()
            .unwrap();
        assert!(
            run.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        frameless::testing::RgbaImage::load_png(&png).unwrap()
    };
    let path = "5 move 995 36\n";
    let away = "9 move 600 700\n";
    let clicked = render("clicked", &format!("{path}6 down\n7 up\n{away}"));
    let keyed = render("keyed", &format!("{path}7 key 4\n{away}"));
    let neither = render("neither", &format!("{path}{away}"));
    // The panel's grid row, whose highlighted button is the grid in force.
    let row = |image: &frameless::testing::RgbaImage| -> Vec<[u8; 4]> {
        (24..48)
            .flat_map(|y| (880..1060).map(move |x| (x, y)))
            .map(|(x, y)| image.pixel(x, y).unwrap())
            .collect()
    };
    assert!(
        row(&clicked) == row(&keyed),
        "the click did not switch the grid to 4"
    );
    assert!(
        row(&clicked) != row(&neither),
        "the grid row does not show the grid"
    );
}
