//! The compositor's own tests: a 1 x 1 grid's direct path against the phase image's.

use super::*;

/// Paints lit pixels straight into `0x00RRGGBB` words, and into a phase image only for a
/// tick that fills whole blocks (which the direct path leaves to the phase image).
struct Words<F> {
    colour: [u8; 4],
    lit: F,
    /// Phase images painted.
    phase_images: u32,
}

impl<F: Fn(usize, usize) -> bool> Words<F> {
    fn new(colour: [u8; 4], lit: F) -> Self {
        Words {
            colour,
            lit,
            phase_images: 0,
        }
    }
}

impl<F: Fn(usize, usize) -> bool> PhasePainter for Words<F> {
    fn paint(&mut self, t: &mut PhaseTarget) {
        self.phase_images += 1;
        paint_lit(t, self.colour, &self.lit);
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
        grid: Grid,
        phase: crate::Phase,
        region: crate::PixelRect,
        background: [u8; 4],
    ) {
        assert_eq!(pixels.len(), size.area());
        let width = size.width() as usize;
        let n = grid.n() as usize;
        for (i, px) in pixels.iter_mut().enumerate() {
            let (x, y) = (i % width, i / width);
            let inside = (region.x0..region.x1).contains(&(x as u32))
                && (region.y0..region.y1).contains(&(y as u32));
            let sampled = x % n == phase.dx() as usize && y % n == phase.dy() as usize;
            if !inside || !sampled {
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

/// Paints `colour` into the phase pixels of `t` whose display pixel is lit.
fn paint_lit(t: &mut PhaseTarget, colour: [u8; 4], lit: &impl Fn(usize, usize) -> bool) {
    let pw = t.size().width();
    for py in 0..t.size().height() {
        for px in 0..pw {
            let (x, y) = t.sample_position(px, py);
            if lit(x as usize, y as usize) {
                let i = 4 * (py * pw + px) as usize;
                t.data_mut()[i..i + 4].copy_from_slice(&colour);
            }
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
        let report = direct.tick_with(&mut Words::new(colour, lit));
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
        let report = direct.tick_with(&mut Words::new(colour, lit));
        assert_eq!(through_target.display(), direct.display(), "round {round}");
        if round > 0 {
            // Only the damaged tile was painted: a lit pixel beyond it keeps round 0's colour.
            assert_eq!(report.painted_pixels, u64::from(crate::TILE_SIDE).pow(2));
            assert_eq!(direct.display().pixel(3, 0), Some(0x00c8_0007));
            assert_eq!(direct.display().pixel(72, 12), Some(rgba_to_xrgb(colour)));
        }
    }
}

#[test]
fn on_the_regular_grid_phases_and_crisp_tiles_are_painted_straight_into_the_display_as_the_phase_image_shows_them()
 {
    let size = Size::new(151, 127).unwrap();
    let lit = |x: usize, y: usize| (x + 2 * y).is_multiple_of(3);
    for n in 2..=4 {
        let settings = Settings::new(Grid::new(n).unwrap())
            .with_background([10, 20, 30, 255])
            .with_damage_tracking(true);
        let mut through_target = Compositor::new(size, settings);
        let mut direct = Compositor::new(size, settings);
        for c in [&mut through_target, &mut direct] {
            c.set_crisp(&[crate::PixelRect::from_xywh(100, 70, 30, 30)]);
        }
        let mut buffer = vec![0; size.area()];
        for tick in 0..40u8 {
            let colour = [200, tick.wrapping_mul(40), 7, 255];
            for c in [&mut through_target, &mut direct] {
                match tick % 9 {
                    0 => c.damage_all(),
                    3 => c.damage(crate::PixelRect::from_xywh(50, 10, 80, 100)),
                    _ => {}
                }
            }
            through_target.tick(|t| paint_lit(t, colour, &lit));
            let mut words = Words::new(colour, lit);
            let report = direct.tick_with(&mut words);
            assert_eq!(
                through_target.display(),
                direct.display(),
                "n = {n}, tick {tick}"
            );
            // The crisp tiles a damage reaches are painted at full resolution, and counted so.
            assert!(report.full_resolution_pixels <= report.painted_pixels);
            if tick % 9 == 3 {
                assert!(
                    report.full_resolution_pixels >= 30 * 30,
                    "n = {n}, tick {tick}"
                );
            }
            // Only the first tick fills whole blocks, through a phase image.
            let filled = usize::from(tick == 0);
            assert_eq!(words.phase_images as usize, filled, "n = {n}, tick {tick}");
            assert!(
                tick == 0 || report.resolved_pixels == 0,
                "n = {n}, tick {tick}"
            );
            // A buffer one present behind is brought up to date by the changes recorded.
            direct
                .present_into(&mut buffer, u8::from(tick > 0))
                .unwrap();
            assert!(
                buffer == direct.display().window_words(),
                "n = {n}, tick {tick}"
            );
        }
    }
}
