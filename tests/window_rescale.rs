//! A running window whose scale factor changes, under Xvfb: the test is the X server's
//! XSETTINGS manager (as a desktop's settings daemon is) and changes `Xft/DPI` from 96 to
//! 144 while egui's demo runs, then rests the pointer on the window. winit rereads it and
//! sends `ScaleFactorChanged` and the resize; the window must then be 1.5 times its logical
//! size in pixels, the X server's screen must show exactly what the runner presented last,
//! and that must be exactly `run_offscreen` at 1.5 pixels per point with the pointer where
//! 1.5 pixels a point puts it (over a demo's name, which it highlights; put elsewhere, the
//! images differ). A process of its own: no other window may overlap it, and no other
//! window test may see these settings.
//!
//! winit 0.30.13 sends `ScaleFactorChanged { scale_factor: 1.5 }` and resizes the window,
//! but `Window::scale_factor()` keeps answering 1.0 there (the XSETTINGS path does not
//! update the window's monitor), and egui-winit takes each frame's pixels per point from it.
//! Without the runner's correction (`ScaleFollower`) egui laid out 900x600 points at one
//! pixel a point, and this test failed, under openbox as well as with no window manager.
#![cfg(all(feature = "window", feature = "tiny-skia"))]

use std::time::Duration;

use frameless::Grid;
use frameless::testing::RgbaImage;
use frameless::window::{WindowApp, WindowOptions, run_offscreen};
use x11rb::connection::Connection;
use x11rb::protocol::xproto::{ConnectionExt, CreateWindowAux, PropMode, WindowClass};
use x11rb::rust_connection::RustConnection;
use x11rb::wrapper::ConnectionExt as _;

#[path = "common/support.rs"]
#[allow(dead_code, reason = "shared by the tests, each uses a part")]
mod support;

#[path = "../examples/common/x11_drive.rs"]
#[allow(dead_code, reason = "shared with window_cost, each uses a part")]
mod x11_drive;

/// The logical size: at scale 1.5 it still fits xvfb-run's default 1280x1024 screen.
const POINTS: (u32, u32) = (600, 400);

/// An XSETTINGS manager holding one setting, `Xft/DPI`: the owner of screen 0's settings
/// selection, with the settings in its `_XSETTINGS_SETTINGS` property. Gone with its
/// connection.
struct XSettings {
    conn: RustConnection,
    window: u32,
    property: u32,
    serial: u32,
}

impl XSettings {
    /// Takes screen 0's settings selection with `Xft/DPI` at `dpi`.
    fn own(dpi: u32) -> XSettings {
        let (conn, screen) = x11rb::connect(None).expect("an X server (xvfb-run)");
        let root = conn.setup().roots[screen].root;
        let window = conn.generate_id().unwrap();
        let aux = CreateWindowAux::new();
        conn.create_window(
            0,
            window,
            root,
            0,
            0,
            1,
            1,
            0,
            WindowClass::INPUT_ONLY,
            0,
            &aux,
        )
        .unwrap();
        let atom = |name: &str| {
            conn.intern_atom(false, name.as_bytes())
                .unwrap()
                .reply()
                .unwrap()
                .atom
        };
        let (selection, property) = (atom("_XSETTINGS_S0"), atom("_XSETTINGS_SETTINGS"));
        let mut settings = XSettings {
            conn,
            window,
            property,
            serial: 0,
        };
        settings.set_dpi(dpi);
        settings
            .conn
            .set_selection_owner(window, selection, x11rb::CURRENT_TIME)
            .unwrap();
        let owner = settings
            .conn
            .get_selection_owner(selection)
            .unwrap()
            .reply()
            .unwrap()
            .owner;
        assert_eq!(owner, window, "another XSETTINGS manager runs");
        settings
    }

    /// Sets `Xft/DPI` to `dpi` (the XSETTINGS format: a little-endian header with a
    /// serial and the count, then the integer setting, its value in 1024ths of a dot per
    /// inch).
    fn set_dpi(&mut self, dpi: u32) {
        self.serial += 1;
        let name = b"Xft/DPI";
        let mut data = vec![b'l', 0, 0, 0];
        data.extend(self.serial.to_le_bytes());
        data.extend(1u32.to_le_bytes());
        data.extend([0u8, 0]); // an integer, then a byte of padding
        data.extend((name.len() as u16).to_le_bytes());
        data.extend(name);
        data.resize(data.len().next_multiple_of(4), 0);
        data.extend(self.serial.to_le_bytes()); // when it last changed
        data.extend((dpi as i32 * 1024).to_le_bytes());
        self.conn
            .change_property8(
                PropMode::REPLACE,
                self.window,
                self.property,
                self.property,
                &data,
            )
            .unwrap();
        self.conn.flush().unwrap();
    }
}

/// Where the pointer rests in the window after the change, in physical pixels: over the
/// demo list's "Code Editor", which it highlights.
const POINTER: (i16, i16) = (780, 233);

/// An egui UI with the pointer resting at `pointer` points from its first frame, as
/// `run_offscreen` takes it.
struct Ui<F> {
    ui: F,
    pointer: Option<egui::Pos2>,
}

impl<F: FnMut(&mut egui::Ui)> WindowApp for Ui<F> {
    fn ui(&mut self, ui: &mut egui::Ui) {
        (self.ui)(ui)
    }

    fn raw_input(&mut self, input: &mut egui::RawInput) {
        if let Some(at) = self.pointer.take() {
            input.events.push(egui::Event::PointerMoved(at));
        }
    }
}

#[test]
fn a_running_window_follows_a_change_of_its_scale_factor() {
    if !support::has_display() {
        return;
    }
    // With no window manager, then under openbox (which reparents the window into a frame
    // and answers its resize with a synthetic ConfigureNotify, a path of winit's of its own).
    follows_a_change_of_scale("no window manager");
    let Some(wm) = WindowManager::start() else {
        return;
    };
    follows_a_change_of_scale("openbox");
    drop(wm);
}

/// openbox on the test's X server, stopped when dropped.
struct WindowManager(std::process::Child);

impl WindowManager {
    /// Starts openbox and waits until it manages the screen (it has set
    /// `_NET_SUPPORTING_WM_CHECK` on the root window) and a window mapped then: `None`
    /// (skipped) where it is not installed outside CI.
    ///
    /// openbox sometimes sets that property and then never manages a window mapped soon
    /// after: the egui demo's window stayed unmapped at the root with no WM_STATE, in about
    /// one run in four of this test (with the last release's demo as with this one), while
    /// openbox sat idle. So a probe window is mapped after each start, and openbox is started
    /// again if it has not managed the probe within 3 s: here the first start's probe was
    /// lost in nine runs of ten, and a second start's never.
    fn start() -> Option<WindowManager> {
        let (conn, screen) = x11rb::connect(None).expect("an X server (xvfb-run)");
        let root = conn.setup().roots[screen].root;
        let atom = |name: &[u8]| conn.intern_atom(false, name).unwrap().reply().unwrap().atom;
        let (check, wm_state) = (atom(b"_NET_SUPPORTING_WM_CHECK"), atom(b"WM_STATE"));
        let has = |window, property| {
            let any = x11rb::protocol::xproto::AtomEnum::ANY;
            let reply = conn.get_property(false, window, property, any, 0, 1);
            reply.unwrap().reply().unwrap().value_len > 0
        };
        let wait = |what: &dyn Fn() -> bool, within: Duration| {
            let deadline = std::time::Instant::now() + within;
            while !what() {
                if std::time::Instant::now() >= deadline {
                    return false;
                }
                std::thread::sleep(Duration::from_millis(50));
            }
            true
        };
        for _attempt in 0..5 {
            let mut wm = match std::process::Command::new("openbox")
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::null())
                .spawn()
            {
                Ok(child) => WindowManager(child),
                Err(e) => {
                    assert!(
                        std::env::var_os("CI").is_none(),
                        "CI must install openbox: {e}"
                    );
                    eprintln!("skipped under a window manager: no openbox ({e})");
                    return None;
                }
            };
            assert!(
                wait(&|| has(root, check), Duration::from_secs(20)),
                "openbox did not start managing"
            );
            let probe = conn.generate_id().unwrap();
            conn.create_window(
                x11rb::COPY_DEPTH_FROM_PARENT,
                probe,
                root,
                0,
                0,
                16,
                16,
                0,
                WindowClass::INPUT_OUTPUT,
                x11rb::COPY_FROM_PARENT,
                &CreateWindowAux::new(),
            )
            .unwrap();
            conn.map_window(probe).unwrap();
            conn.flush().unwrap();
            let managed = wait(&|| has(probe, wm_state), Duration::from_secs(3));
            conn.destroy_window(probe).unwrap();
            conn.flush().unwrap();
            if managed {
                return Some(wm);
            }
            eprintln!("openbox managed no window: started again");
            wm.0.kill().ok();
            wm.0.wait().ok();
            // Wait until the old one's property is gone, so that the next start is checked.
            std::thread::sleep(Duration::from_millis(200));
        }
        panic!("openbox managed no window in five starts");
    }
}

impl Drop for WindowManager {
    fn drop(&mut self) {
        self.0.kill().ok();
        self.0.wait().ok();
    }
}

/// The test, under whatever manages the X server's windows (`wm`, for the messages).
fn follows_a_change_of_scale(wm: &str) {
    let x11 = x11_drive::X11::connect().unwrap();
    // The pointer away from the window, so that nothing is hovered.
    x11.move_to(1279, 1023).unwrap();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target/rescale")
        .join(wm.replace(' ', "-"));
    std::fs::create_dir_all(&dir).unwrap();
    let mut settings = XSettings::own(96);
    let presented = dir.join("presented.png");
    let size = format!("{}x{}", POINTS.0, POINTS.1);
    let (app, window) = x11
        .start(
            &support::example("egui_demo"),
            &[
                "--size",
                &size,
                "--grid",
                "2",
                "--seconds",
                "6",
                "--screenshot",
                presented.to_str().unwrap(),
            ],
            &[],
        )
        .unwrap();
    // Settled at scale 1 (the last tick comes at about 0.3 s), then 1.5, then the pointer
    // comes to rest over the window: egui must see it where 1.5 pixels a point puts it.
    std::thread::sleep(Duration::from_millis(1500));
    settings.set_dpi(144);
    std::thread::sleep(Duration::from_millis(2000));
    let (w, h) = (POINTS.0 * 3 / 2, POINTS.1 * 3 / 2);
    let origin = x11.origin(window).unwrap();
    x11.move_to(origin.0 + POINTER.0, origin.1 + POINTER.1)
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    let screen_png = dir.join("screen.png");
    support::grab_screen(&screen_png, origin, w, h);
    let out = app.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{wm}: {stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let presented = RgbaImage::load_png(&presented).unwrap();
    assert_eq!(
        (presented.size().width(), presented.size().height()),
        (w, h),
        "{wm}: the display is not the window's physical size at the new scale: {stdout}"
    );
    let screen = RgbaImage::load_png(&screen_png).unwrap();
    let off = presented
        .data()
        .chunks(4)
        .zip(screen.data().chunks(4))
        .filter(|(p, q)| p[..3] != q[..3])
        .count();
    assert_eq!(
        off, 0,
        "{wm}: {off} screen pixels differ from the presented"
    );
    let mut demo = egui_demo_lib::DemoWindows::default();
    let options = WindowOptions {
        size: (f64::from(POINTS.0), f64::from(POINTS.1)),
        grid: Grid::new(2).unwrap(),
        pixels_per_point: Some(1.5),
        ..WindowOptions::default()
    };
    // The pointer as egui-winit converts it: physical pixels over pixels per point.
    let pointer = egui::pos2(f32::from(POINTER.0) / 1.5, f32::from(POINTER.1) / 1.5);
    let app = Ui {
        ui: |ui: &mut egui::Ui| demo.ui(ui),
        pointer: Some(pointer),
    };
    let report = run_offscreen(&options, app, 10_000);
    let offscreen = RgbaImage::from_display(&report.unwrap().display.unwrap());
    offscreen.save_png(dir.join("offscreen.png")).unwrap();
    assert!(
        offscreen == presented,
        "{wm}: the rescaled window is not what run_offscreen renders at 1.5 pixels per point"
    );
}
