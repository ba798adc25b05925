//! Textures: egui's images as the rasterizer keeps them (taken from egui's texture deltas),
//! sampled nearest or bilinear.

use super::*;

/// A texture as the rasterizer keeps it: premultiplied sRGBA texels and egui's options.
#[derive(Clone, Debug)]
pub(super) struct Texture {
    pub(super) width: usize,
    pub(super) height: usize,
    pub(super) texels: Vec<[u8; 4]>,
    pub(super) options: TextureOptions,
    /// Some texel has a channel above alpha (an additive texel).
    pub(super) additive: bool,
}

impl Texture {
    #[inline(always)]
    fn wrap(&self, i: i64, size: usize) -> usize {
        let s = size as i64;
        let i = match self.options.wrap_mode {
            TextureWrapMode::Repeat => i.rem_euclid(s),
            TextureWrapMode::MirroredRepeat => {
                let m = i.rem_euclid(2 * s);
                if m >= s { 2 * s - 1 - m } else { m }
            }
            _ => i.clamp(0, s - 1),
        };
        i as usize
    }

    #[inline(always)]
    fn texel(&self, x: i64, y: i64) -> [u8; 4] {
        self.texels[self.wrap(y, self.height) * self.width + self.wrap(x, self.width)]
    }

    /// Samples at normalized `(u, v)` with `filter`; bilinear weights in 1/256 steps, so the
    /// result is a pure function of `(u, v)`.
    #[inline(always)]
    pub(super) fn sample(&self, u: f32, v: f32, filter: TextureFilter) -> [u8; 4] {
        let tx = u * self.width as f32;
        let ty = v * self.height as f32;
        // Out-of-range coordinates (egui never sends them) sample nothing rather than wrap
        // through an overflowing integer conversion.
        if !(tx.abs() < 1e9 && ty.abs() < 1e9) {
            return [0; 4];
        }
        match filter {
            TextureFilter::Nearest => self.texel(mesh::floor(tx), mesh::floor(ty)),
            TextureFilter::Linear => {
                let (fx, fy) = (tx - 0.5, ty - 0.5);
                let (x0, y0) = (mesh::floor(fx), mesh::floor(fy));
                let wx = ((fx - x0 as f32) * 256.0) as u32;
                let wy = ((fy - y0 as f32) * 256.0) as u32;
                let t = [
                    self.texel(x0, y0),
                    self.texel(x0 + 1, y0),
                    self.texel(x0, y0 + 1),
                    self.texel(x0 + 1, y0 + 1),
                ];
                let w = [
                    (256 - wx) * (256 - wy),
                    wx * (256 - wy),
                    (256 - wx) * wy,
                    wx * wy,
                ];
                let mut out = [0u8; 4];
                for (c, o) in out.iter_mut().enumerate() {
                    let sum: u32 = (0..4).map(|k| u32::from(t[k][c]) * w[k]).sum();
                    *o = ((sum + 32768) >> 16) as u8;
                }
                out
            }
        }
    }
}

impl EguiRasterizer {
    /// Takes one egui frame's texture changes. Call once per egui frame, before painting that
    /// frame's primitives.
    ///
    /// frameless paints a frame's primitives over several ticks (until the next egui frame), so
    /// the textures this delta frees are kept until the *next* call, when the primitives that
    /// may still use them have been replaced. The delta is consumed (egui 0.37 asserts that
    /// no delta is dropped unapplied).
    pub fn update_textures(&mut self, mut delta: TexturesDelta) {
        for id in std::mem::take(&mut self.pending_free) {
            self.textures.remove(&id);
            *self.versions.entry(id).or_default() += 1;
        }
        for (id, deltas) in &delta.set {
            *self.versions.entry(*id).or_default() += 1;
            for d in deltas {
                let ImageData::Color(image) = &d.image;
                let [w, h] = image.size;
                let texels: Vec<[u8; 4]> = image.pixels.iter().map(|c| c.to_array()).collect();
                if texels.len() != w * h || w == 0 || h == 0 {
                    self.warn(&format!(
                        "texture {id:?} has {} texels for {w}x{h}; skipped",
                        texels.len()
                    ));
                    continue;
                }
                match d.pos {
                    None => {
                        self.textures.insert(
                            *id,
                            Texture {
                                width: w,
                                height: h,
                                additive: !texels.iter().all(|&t| mesh::is_premultiplied(t)),
                                texels,
                                options: d.options,
                            },
                        );
                    }
                    Some([x, y]) => self.patch(*id, [x, y], [w, h], &texels, d.options),
                }
            }
        }
        self.pending_free.extend(delta.free.iter().copied());
        delta.clear();
    }

    fn patch(
        &mut self,
        id: TextureId,
        [x, y]: [usize; 2],
        [w, h]: [usize; 2],
        texels: &[[u8; 4]],
        options: TextureOptions,
    ) {
        let Some(tex) = self.textures.get_mut(&id) else {
            self.warn(&format!("patch for unknown texture {id:?}; skipped"));
            return;
        };
        if x.checked_add(w).is_none_or(|r| r > tex.width)
            || y.checked_add(h).is_none_or(|b| b > tex.height)
        {
            let (tw, th) = (tex.width, tex.height);
            self.warn(&format!(
                "patch {w}x{h} at ({x},{y}) lies outside texture {id:?} of {tw}x{th}; skipped"
            ));
            return;
        }
        tex.options = options;
        tex.additive |= !texels.iter().all(|&t| mesh::is_premultiplied(t));
        for (row, src) in texels.chunks_exact(w).enumerate() {
            let at = (y + row) * tex.width + x;
            tex.texels[at..at + w].copy_from_slice(src);
        }
    }
}
