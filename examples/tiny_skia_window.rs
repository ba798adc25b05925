//! tiny-skia content through frameless in your own winit 0.30 + softbuffer 0.4 loop: a circle
//! slides for a second, stops and sharpens, and the loop stops asking for redraws once the
//! compositor is settled. `cargo run --release --example tiny_skia_window`
use std::num::NonZeroU32;
use std::rc::Rc;

use frameless::tiny_skia::{FillRule, Paint, PathBuilder, Transform};
use frameless::{Compositor, Grid, Recording, Settings, Size};
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Window, WindowId};

type Surface = softbuffer::Surface<Rc<Window>, Rc<Window>>;

struct App {
    compositor: Compositor, // its display is in physical pixels: the window's inner size
    window: Option<(Rc<Window>, softbuffer::Context<Rc<Window>>, Surface)>,
    ticks: u64,
}

/// Tick `tick`'s drawing: frameless compares it with the last one and repaints what changed.
fn scene(tick: u64) -> Recording<'static> {
    let x = 80.0 + 4.0 * tick.min(60) as f32;
    let mut paint = Paint::default();
    paint.set_color_rgba8(230, 120, 60, 255);
    let mut recording = Recording::new();
    if let Some(circle) = PathBuilder::from_circle(x, 150.0, 50.0) {
        recording.fill_path(&circle, &paint, FillRule::Winding, Transform::identity());
    }
    recording
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        let attributes = Window::default_attributes().with_title("frameless + tiny-skia");
        let window = Rc::new(event_loop.create_window(attributes).expect("a window"));
        let context = softbuffer::Context::new(window.clone()).expect("a display");
        let mut surface = Surface::new(&context, window.clone()).expect("a surface");
        // softbuffer's buffer is empty until the surface is sized: size it before presenting.
        let size = window.inner_size();
        resize(&mut surface, &mut self.compositor, size.width, size.height);
        window.request_redraw();
        self.window = Some((window, context, surface));
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let Some((window, _, surface)) = &mut self.window else {
            return;
        };
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                resize(surface, &mut self.compositor, size.width, size.height);
                window.request_redraw();
            }
            WindowEvent::RedrawRequested => {
                let recording = scene(self.ticks);
                self.compositor.tick_recording(&recording);
                self.ticks += 1;
                let mut buffer = surface.buffer_mut().expect("a buffer");
                let age = buffer.age();
                // Writes only what the buffer lacks (it holds the frame of `age` presents ago).
                if self.compositor.present_into(&mut buffer, age).is_ok() {
                    buffer.present().expect("presented");
                }
                // Still and refined: nothing left to show, so no more redraws until something
                // changes. (A real app also paces its ticks to the monitor's refresh.)
                if !self.compositor.is_settled() {
                    window.request_redraw();
                }
            }
            _ => {}
        }
    }
}

/// The surface and the compositor follow the window's physical size (0 when minimized).
fn resize(surface: &mut Surface, compositor: &mut Compositor, w: u32, h: u32) {
    if let (Some(nw), Some(nh), Ok(size)) =
        (NonZeroU32::new(w), NonZeroU32::new(h), Size::new(w, h))
    {
        surface.resize(nw, nh).expect("resized");
        compositor.resize(size);
    }
}

fn main() {
    let settings = Settings::new(Grid::N2).with_damage_tracking(true);
    let compositor = Compositor::new(Size::new(640, 300).expect("a size"), settings);
    let mut app = App {
        compositor,
        window: None,
        ticks: 0,
    };
    let event_loop = EventLoop::new().expect("an event loop");
    event_loop.run_app(&mut app).expect("ran");
    let settled = app.compositor.is_settled();
    println!("{} ticks, settled: {settled}", app.ticks);
}
