//! The window examples under Wayland: each test starts Weston's headless backend (pixman
//! renderer) on a socket of its own, runs an example there with no X display, and stops it.
//! Without Weston installed the tests are skipped, except in CI, which installs it.
#![cfg(all(feature = "window", feature = "tiny-skia"))]

use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

#[path = "common/support.rs"]
#[allow(dead_code, reason = "shared by the tests, each uses a part")]
mod support;

/// A headless Weston, stopped when dropped.
struct Weston {
    child: Child,
    runtime: std::path::PathBuf,
    socket: String,
}

impl Weston {
    /// Starts Weston for test `name`; `None` (skipped) where it is not installed outside CI.
    fn start(name: &str) -> Option<Weston> {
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
                "--width=1280",
                "--height=900",
                &format!("--socket={socket}"),
            ])
            .env("XDG_RUNTIME_DIR", &runtime)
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

    /// Runs example `name` on this compositor (no X display); its exit status and stdout.
    fn run(&self, name: &str, args: &[&str]) -> (std::process::ExitStatus, String, String) {
        let out = Command::new(support::example(name))
            .args(args)
            .env("XDG_RUNTIME_DIR", &self.runtime)
            .env("WAYLAND_DISPLAY", &self.socket)
            .env_remove("DISPLAY")
            .output()
            .unwrap();
        (
            out.status,
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    }
}

impl Drop for Weston {
    fn drop(&mut self) {
        self.child.kill().ok();
        self.child.wait().ok();
    }
}

#[test]
fn the_egui_demo_exits_cleanly_under_wayland() {
    let Some(weston) = Weston::start("demo") else {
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

#[test]
fn the_shell_exits_cleanly_and_idles_under_wayland() {
    let Some(weston) = Weston::start("shell") else {
        return;
    };
    let (status, stdout, stderr) = weston.run("shell", &["--paused", "--seconds", "2"]);
    assert!(status.success(), "{status}: {stderr}");
    // "last tick at S s": it converged, then nothing ran.
    let last: f64 = stdout
        .split("last tick at ")
        .nth(1)
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no last tick in {stdout}"));
    assert!(
        last < 1.5,
        "the paused shell still ticked at {last} s: {stdout}"
    );
}
