//! Driving a window from outside, as a person and a window manager would (`#[path]`-included
//! by `window_cost` and the window tests): find a process's window, move and press the pointer
//! through the XTEST extension, see when its pixels change (the DAMAGE extension), close the
//! window with `WM_DELETE_WINDOW`, and read a process's CPU time.

use std::time::{Duration, Instant};

use x11rb::connection::Connection;
use x11rb::protocol::Event;
use x11rb::protocol::damage::{ConnectionExt as _, ReportLevel};
use x11rb::protocol::xproto::{
    AtomEnum, ClientMessageEvent, ConnectionExt as _, EventMask, Window,
};
use x11rb::protocol::xtest::ConnectionExt as _;
use x11rb::rust_connection::RustConnection;

/// A window of a process, and whether it is viewable.
type Seen = (Window, bool);

/// A connection to the X server of `DISPLAY`, with XTEST.
pub struct X11 {
    conn: RustConnection,
    root: Window,
}

impl X11 {
    /// Connects to `DISPLAY` and checks that XTEST is there.
    pub fn connect() -> Result<X11, String> {
        let (conn, screen) = x11rb::connect(None)
            .map_err(|e| format!("cannot connect to the X server (run under xvfb-run -a): {e}"))?;
        let root = conn.setup().roots[screen].root;
        conn.xtest_get_version(2, 2)
            .map_err(|e| e.to_string())?
            .reply()
            .map_err(|e| format!("the X server has no XTEST extension: {e}"))?;
        Ok(X11 { conn, root })
    }

    fn atom(&self, name: &[u8]) -> Result<u32, String> {
        Ok(self
            .conn
            .intern_atom(false, name)
            .map_err(|e| e.to_string())?
            .reply()
            .map_err(|e| e.to_string())?
            .atom)
    }

    /// The top-level window of process `pid` (by its `_NET_WM_PID`), waiting up to `timeout`
    /// for it to be mapped (`None` if `still_running` says the process ended first), with the
    /// process's windows as last seen (viewable or not), for a message when none was mapped.
    fn wait_for_window(
        &self,
        pid: u32,
        timeout: Duration,
        mut still_running: impl FnMut() -> bool,
    ) -> Result<(Option<Window>, Vec<Seen>), String> {
        let deadline = Instant::now() + timeout;
        let mut seen = Vec::new();
        while Instant::now() < deadline && still_running() {
            seen = self.windows_of(pid)?;
            if let Some(&(w, _)) = seen.iter().find(|(_, mapped)| *mapped) {
                return Ok((Some(w), seen));
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        Ok((None, seen))
    }

    /// Every window of the tree under the root whose `_NET_WM_PID` is `pid`, at any depth (a
    /// window manager puts each top-level window into a frame of its own, and may nest it
    /// deeper), and whether it is viewable.
    fn windows_of(&self, pid: u32) -> Result<Vec<Seen>, String> {
        let net_wm_pid = self.atom(b"_NET_WM_PID")?;
        let (mut found, mut todo) = (Vec::new(), vec![self.root]);
        while let Some(parent) = todo.pop() {
            // A window destroyed meanwhile has no tree: skipped.
            let Ok(Ok(tree)) = self.conn.query_tree(parent).map(|c| c.reply()) else {
                continue;
            };
            todo.extend(&tree.children);
            for &w in &tree.children {
                let Ok(Ok(prop)) = self
                    .conn
                    .get_property(false, w, net_wm_pid, AtomEnum::CARDINAL, 0, 1)
                    .map(|c| c.reply())
                else {
                    continue;
                };
                if prop.value32().and_then(|mut v| v.next()) != Some(pid) {
                    continue;
                }
                let mapped = self
                    .conn
                    .get_window_attributes(w)
                    .ok()
                    .and_then(|c| c.reply().ok())
                    .is_some_and(|a| a.map_state == x11rb::protocol::xproto::MapState::VIEWABLE);
                found.push((w, mapped));
            }
        }
        Ok(found)
    }

    /// Starts `program` with `args` and `envs` (stdout and stderr piped) and waits up to 30 s
    /// for its window: the process and the window, or why not (with what it printed).
    pub fn start(
        &self,
        program: &std::path::Path,
        args: &[&str],
        envs: &[(&str, &str)],
    ) -> Result<(std::process::Child, Window), String> {
        let mut child = std::process::Command::new(program)
            .args(args)
            .envs(envs.iter().copied())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start {}: {e}", program.display()))?;
        let (window, seen) = self.wait_for_window(child.id(), Duration::from_secs(30), || {
            child.try_wait().ok().flatten().is_none()
        })?;
        match window {
            Some(w) => Ok((child, w)),
            None => {
                child.kill().ok();
                let out = child.wait_with_output().map_err(|e| e.to_string())?;
                Err(format!(
                    "{}'s window did not appear (its windows when last looked for, viewable \
                     or not: {seen:?}; it exited with {}): {}",
                    program.display(),
                    out.status,
                    String::from_utf8_lossy(&out.stderr).trim()
                ))
            }
        }
    }

    /// Where `window`'s top-left corner is on the screen.
    pub fn origin(&self, window: Window) -> Result<(i16, i16), String> {
        let at = self
            .conn
            .translate_coordinates(window, self.root, 0, 0)
            .map_err(|e| e.to_string())?
            .reply()
            .map_err(|e| e.to_string())?;
        Ok((at.dst_x, at.dst_y))
    }

    /// Moves the pointer to `(x, y)` on the screen.
    pub fn move_to(&self, x: i16, y: i16) -> Result<(), String> {
        const MOTION: u8 = 6;
        self.fake(MOTION, 0, x, y)
    }

    /// Presses (`down`) or releases the left pointer button.
    pub fn button(&self, down: bool) -> Result<(), String> {
        const PRESS: u8 = 4;
        const RELEASE: u8 = 5;
        self.fake(if down { PRESS } else { RELEASE }, 1, 0, 0)
    }

    fn fake(&self, kind: u8, detail: u8, x: i16, y: i16) -> Result<(), String> {
        self.conn
            .xtest_fake_input(kind, detail, 0, self.root, x, y, 0)
            .map_err(|e| e.to_string())?;
        self.conn.flush().map_err(|e| e.to_string())
    }

    /// Drags with the left button from `start` round a circle of `radius` pixels below it
    /// (one turn every two seconds) for `length`, at `rate` pointer events a second, each
    /// sent on its own schedule. Returns how many motion events were sent.
    pub fn drag_circle(
        &self,
        start: (i16, i16),
        radius: f32,
        length: Duration,
        rate: f64,
    ) -> Result<u64, String> {
        self.move_to(start.0, start.1)?;
        std::thread::sleep(Duration::from_millis(100));
        self.button(true)?;
        let began = Instant::now();
        let events = (length.as_secs_f64() * rate).round() as u64;
        for k in 1..=events {
            let at = began + Duration::from_secs_f64(k as f64 / rate);
            if let Some(wait) = at.checked_duration_since(Instant::now()) {
                std::thread::sleep(wait);
            }
            let angle = (k as f64 / rate) * std::f64::consts::PI;
            let (sin, cos) = angle.sin_cos();
            let x = f64::from(start.0) + f64::from(radius) * sin;
            let y = f64::from(start.1) + f64::from(radius) * (1.0 - cos);
            self.move_to(x.round() as i16, y.round() as i16)?;
        }
        self.button(false)?;
        Ok(events)
    }

    /// Input latency seen from outside, the same for every app: `count` drags of `step`
    /// pixels with the left button held from `start` (right and back in turn), `gap` apart so
    /// that the app has shown each before the next, and for each the time from sending the
    /// pointer move to the X server's first report that `window`'s pixels changed (DAMAGE).
    /// A move after which nothing changed within `gap` counts as `gap`.
    pub fn move_latency(
        &self,
        window: Window,
        start: (i16, i16),
        step: i16,
        count: usize,
        gap: Duration,
    ) -> Result<Vec<Duration>, String> {
        let e = |e: &dyn std::fmt::Display| e.to_string();
        self.conn
            .damage_query_version(1, 1)
            .map_err(|x| e(&x))?
            .reply()
            .map_err(|x| format!("the X server has no DAMAGE extension: {x}"))?;
        let damage = self.conn.generate_id().map_err(|x| e(&x))?;
        self.conn
            .damage_create(damage, window, ReportLevel::NON_EMPTY)
            .map_err(|x| e(&x))?;
        // Forgets what changed so far: the next report is about what follows.
        let forget = || -> Result<(), String> {
            self.conn
                .damage_subtract(damage, x11rb::NONE, x11rb::NONE)
                .map_err(|x| e(&x))?;
            self.conn
                .get_input_focus()
                .map_err(|x| e(&x))?
                .reply()
                .map_err(|x| e(&x))?;
            while self.conn.poll_for_event().map_err(|x| e(&x))?.is_some() {}
            Ok(())
        };
        self.move_to(start.0, start.1)?;
        std::thread::sleep(gap);
        self.button(true)?;
        std::thread::sleep(gap);
        // A window that changes with no input (an animation) hides which change a move made.
        forget()?;
        std::thread::sleep(gap);
        let mut changed = false;
        while let Some(event) = self.conn.poll_for_event().map_err(|x| e(&x))? {
            changed |= matches!(event, Event::DamageNotify(n) if n.damage == damage);
        }
        if changed {
            self.button(false)?;
            self.conn.damage_destroy(damage).map_err(|x| e(&x))?;
            self.conn.flush().map_err(|x| e(&x))?;
            return Err(
                "its pixels change with no input, so a move's change cannot be told".into(),
            );
        }
        let mut samples = Vec::with_capacity(count);
        for k in 0..count {
            forget()?;
            let x = if k % 2 == 0 { start.0 + step } else { start.0 };
            let sent = Instant::now();
            self.move_to(x, start.1)?;
            let mut seen = None;
            while seen.is_none() && sent.elapsed() < gap {
                match self.conn.poll_for_event().map_err(|x| e(&x))? {
                    Some(Event::DamageNotify(n)) if n.damage == damage => {
                        seen = Some(sent.elapsed())
                    }
                    Some(_) => {}
                    None => std::thread::sleep(Duration::from_micros(200)),
                }
            }
            samples.push(seen.unwrap_or(gap));
            if let Some(rest) = gap.checked_sub(sent.elapsed()) {
                std::thread::sleep(rest);
            }
        }
        self.button(false)?;
        self.conn.damage_destroy(damage).map_err(|x| e(&x))?;
        self.conn.flush().map_err(|x| e(&x))?;
        Ok(samples)
    }

    /// Asks `window` to close as a window manager's close button does: a `WM_DELETE_WINDOW`
    /// client message, taken by the server before this returns.
    pub fn close(&self, window: Window) -> Result<(), String> {
        let (protocols, delete) = (self.atom(b"WM_PROTOCOLS")?, self.atom(b"WM_DELETE_WINDOW")?);
        let event = ClientMessageEvent::new(32, window, protocols, [delete, 0, 0, 0, 0]);
        self.conn
            .send_event(false, window, EventMask::NO_EVENT, event)
            .map_err(|e| e.to_string())?
            .check()
            .map_err(|e| format!("the X server refused the close message: {e}"))
    }
}

/// Process `pid`'s CPU time so far (user and system, all threads), from `/proc`.
pub fn cpu_time(pid: u32) -> Option<Duration> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The command name (field 2) may hold spaces; the fields after its ')' are plain.
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    // utime and stime are fields 14 and 15 of the whole line, 12 and 13 after the name.
    let ticks: u64 = fields.get(11)?.parse::<u64>().ok()? + fields.get(12)?.parse::<u64>().ok()?;
    Some(Duration::from_secs_f64(
        ticks as f64 / clock_ticks_per_second(),
    ))
}

/// The kernel's clock ticks per second for `/proc` times (`getconf CLK_TCK`; 100 on Linux
/// wherever it is not said).
fn clock_ticks_per_second() -> f64 {
    static TICKS: std::sync::OnceLock<f64> = std::sync::OnceLock::new();
    *TICKS.get_or_init(|| {
        std::process::Command::new("getconf")
            .arg("CLK_TCK")
            .output()
            .ok()
            .and_then(|o| String::from_utf8(o.stdout).ok())
            .and_then(|s| s.trim().parse().ok())
            .filter(|&t: &f64| t > 0.0)
            .unwrap_or(100.0)
    })
}

/// The process id of the X server of `DISPLAY` (`Xvfb :99`, `Xorg :0`): a process whose
/// command line names the display, for its CPU time.
pub fn x_server_pid() -> Option<u32> {
    let display = std::env::var("DISPLAY").ok()?;
    let number = display.rsplit_once(':')?.1.split('.').next()?.to_string();
    let wanted = format!(":{number}");
    std::fs::read_dir("/proc")
        .ok()?
        .flatten()
        .find_map(|entry| {
            let pid: u32 = entry.file_name().to_str()?.parse().ok()?;
            let cmdline = std::fs::read(entry.path().join("cmdline")).ok()?;
            let mut args = cmdline.split(|&b| b == 0).map(String::from_utf8_lossy);
            let program = args.next()?;
            let server = ["Xvfb", "Xorg", "X", "Xwayland"]
                .iter()
                .any(|name| program.rsplit('/').next() == Some(name));
            (server && args.any(|a| a == wanted)).then_some(pid)
        })
}
