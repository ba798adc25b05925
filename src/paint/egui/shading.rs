//! Shading: a covered sample's colour from its texture and vertex colours.

use super::*;

/// Shades a triangle; `ADDITIVE` when its colours may have a channel above alpha.
pub(super) struct Fragment<'t, const ADDITIVE: bool> {
    pub(super) texture: &'t Texture,
    pub(super) s: &'t TriangleShading,
}

impl<const ADDITIVE: bool> Shade for Fragment<'_, ADDITIVE> {
    const ADDITIVE: bool = ADDITIVE;

    fn flat(&self) -> Option<[u8; 4]> {
        self.s.flat
    }

    #[inline(always)]
    fn shade(&self, w: [f32; 3], px: i64, py: i64) -> [u8; 4] {
        let s = self.s;
        if let Some(planes) = &s.plane {
            let dy = py as f32 + 0.5 - planes.origin[1];
            return plain_unless::<ADDITIVE>(planes.colour_at(px, dy));
        }
        let t = match s.texel {
            Some(t) => t,
            None => {
                let u = w[0] * s.uv[0][0] + w[1] * s.uv[1][0] + w[2] * s.uv[2][0];
                let v = w[0] * s.uv[0][1] + w[1] * s.uv[1][1] + w[2] * s.uv[2][1];
                self.texture.sample(u, v, s.filter)
            }
        };
        let colour = std::array::from_fn(|c| {
            to_level(w[0] * s.colour[0][c] + w[1] * s.colour[1][c] + w[2] * s.colour[2][c])
        });
        plain_unless::<ADDITIVE>(times_texel(colour, t))
    }

    /// Colour planes (a gradient over one texel: egui's feathering and shadows) are a
    /// function of the pixel alone: no weights, no texture.
    #[inline(always)]
    fn blend_row<P: Pixels + ?Sized>(
        &self,
        dst: &mut P,
        run: std::ops::Range<usize>,
        px0: i64,
        n: i64,
        py: i64,
    ) -> bool {
        let Some(planes) = &self.s.plane else {
            return false;
        };
        let dy = py as f32 + 0.5 - planes.origin[1];
        let mut px = px0;
        for i in run {
            let colour = plain_unless::<ADDITIVE>(planes.colour_at(px, dy));
            if ADDITIVE {
                dst.blend_any(i, colour);
            } else {
                dst.blend(i, colour);
            }
            px += n;
        }
        true
    }
}

impl Planes {
    /// The colour at display pixel `px` of the row `dy` below the origin (`py + 0.5 -
    /// origin[1]`), every channel clamped and rounded to a level.
    #[inline(always)]
    pub(super) fn colour_at(&self, px: i64, dy: f32) -> [u8; 4] {
        let dx = px as f32 + 0.5 - self.origin[0];
        std::array::from_fn(|k| {
            let v = self.at_origin[k] + self.along_x[k] * dx + self.along_y[k] * dy;
            mesh::level_of(v.clamp(0.0, 255.0))
        })
    }
}

/// `colour`, made plain premultiplied unless the shader is additive: interpolation rounds
/// each channel on its own and can put one a level above alpha.
#[inline(always)]
pub(super) fn plain_unless<const ADDITIVE: bool>(colour: [u8; 4]) -> [u8; 4] {
    if ADDITIVE {
        colour
    } else {
        mesh::premultiplied(colour)
    }
}

/// Shades an axis-aligned quad; `ADDITIVE` when its colours may have a channel above alpha.
pub(super) struct QuadFragment<'t, const ADDITIVE: bool> {
    pub(super) texture: &'t Texture,
    pub(super) s: &'t QuadShading,
}

impl<const ADDITIVE: bool> Shade for QuadFragment<'_, ADDITIVE> {
    const ADDITIVE: bool = ADDITIVE;

    fn flat(&self) -> Option<[u8; 4]> {
        self.s.flat
    }

    /// Glyphs: texels one to one, one colour. Most of a glyph's box is empty, and its texels
    /// are read straight from the row without filtering.
    #[inline(always)]
    fn blend_row<P: Pixels + ?Sized>(
        &self,
        dst: &mut P,
        run: std::ops::Range<usize>,
        px0: i64,
        n: i64,
        py: i64,
    ) -> bool {
        let (Some((ox, oy)), Some(colour)) = (self.s.aligned, self.s.uniform) else {
            return false;
        };
        let tex = self.texture;
        let start = (py + oy) as usize * tex.width + (px0 + ox) as usize;
        let texels = tex.texels[start..].iter().step_by(n as usize);
        for (i, &t) in run.zip(texels) {
            // (As one word: an array comparison here compiled to four.)
            if u32::from_ne_bytes(t) != 0 {
                // Plain premultiplied colour times plain texel stays plain.
                if ADDITIVE {
                    dst.blend_any(i, times_texel(colour, t));
                } else {
                    dst.blend(i, times_texel(colour, t));
                }
            }
        }
        true
    }

    #[inline(always)]
    fn shade(&self, w: [f32; 3], px: i64, py: i64) -> [u8; 4] {
        let s = self.s;
        let t = if let Some((ox, oy)) = s.aligned {
            self.texture.texels[(py + oy) as usize * self.texture.width + (px + ox) as usize]
        } else {
            let u = s.u[0] + (s.u[1] - s.u[0]) * w[0];
            let v = s.v[0] + (s.v[1] - s.v[0]) * w[1];
            self.texture.sample(u, v, s.filter)
        };
        if let Some(colour) = s.uniform {
            // A plain colour times a plain texel (bilinear sampling keeps texels plain).
            return times_texel(colour, t);
        }
        let f = w[s.axis];
        let colour = std::array::from_fn(|c| {
            to_level(s.colour[0][c] + (s.colour[1][c] - s.colour[0][c]) * f)
        });
        plain_unless::<ADDITIVE>(times_texel(colour, t))
    }
}
