//! The compositor's own tests: a 1 x 1 grid's direct path against the phase image's.

use super::*;

/// Paints lit pixels straight into `0x00RRGGBB` words only: it has no phase-image path.
struct Words<F> {
    colour: [u8; 4],
    lit: F,
}

impl<F: Fn(usize, usize) -> bool> PhasePainter for Words<F> {
    fn paint(&mut self, _: &mut PhaseTarget) {
        panic!("a 1 x 1 grid paints straight into the display");
    }
    fn capabilities(&self) -> crate::Capabilities {
        let mut caps = crate::Capabilities::NONE;
        caps.paints_xrgb = true;
        caps
    }
    fn paint_xrgb(
        &mut self,
        pixels: &mut [u32],
        size: Size,
        region: crate::PixelRect,
        background: [u8; 4],
    ) {
        assert_eq!(pixels.len(), size.area());
        let width = size.width() as usize;
        for (i, px) in pixels.iter_mut().enumerate() {
            let (x, y) = (i % width, i / width);
            let inside = (region.x0..region.x1).contains(&(x as u32))
                && (region.y0..region.y1).contains(&(y as u32));
            if !inside {
                continue;
            }
            *px = rgba_to_xrgb(if (self.lit)(x, y) {
                self.colour
            } else {
                background
            });
        }
    }
}

#[test]
fn a_full_resolution_tick_shows_what_a_one_by_one_tick_shows() {
    let size = Size::new(7, 5).unwrap();
    let settings = Settings::new(Grid::new(1).unwrap()).with_background([10, 20, 30, 255]);
    // The same picture painted as RGBA bytes into the phase image, and as words.
    let lit = |x: usize, y: usize| (x + 2 * y).is_multiple_of(3);
    let mut through_target = Compositor::new(size, settings);
    let mut direct = Compositor::new(size, settings);
    for round in 0..3u8 {
        let colour = [200, round * 40, 7, 255];
        through_target.tick(|t| {
            for (i, px) in t.data_mut().chunks_exact_mut(4).enumerate() {
                if lit(i % 7, i / 7) {
                    px.copy_from_slice(&colour);
                }
            }
        });
        let report = direct.tick_with(&mut Words { colour, lit });
        assert_eq!(report.tick, u64::from(round));
        assert_eq!(through_target.display(), direct.display(), "round {round}");
        // Not lit: the background, cleared every tick.
        assert_eq!(direct.display().pixel(1, 0), Some(0x000a_141e));
        // A buffer one present behind gets the whole display.
        let mut buffer = vec![0; size.area()];
        let stats = direct.present_into(&mut buffer, 1).unwrap();
        assert_eq!(stats.pixels_written, size.area(), "round {round}");
        assert_eq!(buffer, direct.display().window_words());
    }
}

#[test]
fn at_n_1_the_damaged_tiles_are_painted_straight_into_the_display_as_the_phase_image_shows_them() {
    let size = Size::new(150, 130).unwrap();
    let settings = Settings::new(Grid::FULL)
        .with_background([10, 20, 30, 255])
        .with_damage_tracking(true);
    let lit = |x: usize, y: usize| (x + 2 * y).is_multiple_of(3);
    let mut through_target = Compositor::new(size, settings);
    let mut direct = Compositor::new(size, settings);
    let damaged = crate::PixelRect::from_xywh(70, 10, 20, 20);
    for round in 0..4u8 {
        let colour = [200, round * 40, 7, 255];
        // Everything at first, then one damaged tile a tick.
        for c in [&mut through_target, &mut direct] {
            match round {
                0 => c.damage_all(),
                _ => c.damage(damaged),
            }
        }
        through_target.tick(|t| {
            for (i, px) in t.data_mut().chunks_exact_mut(4).enumerate() {
                if lit(i % 150, i / 150) {
                    px.copy_from_slice(&colour);
                }
            }
        });
        let report = direct.tick_with(&mut Words { colour, lit });
        assert_eq!(through_target.display(), direct.display(), "round {round}");
        if round > 0 {
            // Only the damaged tile was painted: a lit pixel beyond it keeps round 0's colour.
            assert_eq!(report.painted_pixels, u64::from(crate::TILE_SIDE).pow(2));
            assert_eq!(direct.display().pixel(3, 0), Some(0x00c8_0007));
            assert_eq!(direct.display().pixel(72, 12), Some(rgba_to_xrgb(colour)));
        }
    }
}
