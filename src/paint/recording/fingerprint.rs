//! Fingerprints of drawing calls: 64 bits that stand for everything deciding a call's pixels.

use tiny_skia::{Color, Paint, Path, Shader, Transform};

/// A 64-bit fingerprint of a call's arguments: a multiply-rotate hash over 64-bit words with
/// a final avalanche. Each step is a bijection of the running state for a fixed word, so two
/// inputs of the same length that differ in a single word never collide.
pub(super) struct Fingerprint(u64);

impl Fingerprint {
    const K: u64 = 0x9e37_79b9_7f4a_7c15;

    pub(super) fn new(kind: u64) -> Fingerprint {
        Fingerprint(kind.wrapping_mul(Fingerprint::K))
    }

    pub(super) fn word(&mut self, w: u64) {
        self.0 = (self.0.rotate_left(23) ^ w).wrapping_mul(Fingerprint::K);
    }

    pub(super) fn floats(&mut self, values: &[f32]) {
        self.word(values.len() as u64);
        for pair in values.chunks(2) {
            let hi = u64::from(pair[0].to_bits()) << 32;
            self.word(hi | pair.get(1).map_or(0, |v| u64::from(v.to_bits())));
        }
    }

    pub(super) fn bytes(&mut self, bytes: &[u8]) {
        self.word(bytes.len() as u64);
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            self.word(u64::from_le_bytes(c.try_into().expect("8 bytes")));
        }
        let mut last = [0u8; 8];
        last[..chunks.remainder().len()].copy_from_slice(chunks.remainder());
        self.word(u64::from_le_bytes(last));
    }

    pub(super) fn color(&mut self, c: Color) {
        self.floats(&[c.red(), c.green(), c.blue(), c.alpha()]);
    }

    pub(super) fn transform(&mut self, ts: Transform) {
        self.floats(&[ts.sx, ts.ky, ts.kx, ts.sy, ts.tx, ts.ty]);
    }

    /// Mixes in the paint; false when its pixels cannot be seen (a pattern's pixmap).
    pub(super) fn paint(&mut self, paint: &Paint) -> bool {
        self.word(paint.blend_mode as u64);
        self.word(u64::from(paint.anti_alias) | u64::from(paint.force_hq_pipeline) << 1);
        self.word(paint.colorspace as u64);
        match &paint.shader {
            Shader::SolidColor(c) => {
                self.color(*c);
                true
            }
            // Gradients keep their stops private; their `Debug` prints every field, and
            // Rust prints floats so that they read back exactly.
            Shader::Pattern(_) => false,
            other => {
                self.debug(other);
                true
            }
        }
    }

    /// Mixes in a value's `Debug` text, for tiny-skia types whose fields are private.
    pub(super) fn debug(&mut self, value: &dyn std::fmt::Debug) {
        use std::fmt::Write;
        struct Words<'a>(&'a mut Fingerprint);
        impl Write for Words<'_> {
            fn write_str(&mut self, s: &str) -> std::fmt::Result {
                self.0.bytes(s.as_bytes());
                Ok(())
            }
        }
        let _ = write!(Words(self), "{value:?}");
    }

    pub(super) fn finish(&self) -> u64 {
        // A final avalanche (SplitMix64's), so that nearby states spread over all bits.
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

/// A path's points and verbs as one word, a [`Fingerprint`] of them alone: what a call's
/// fingerprint mixes in for its path, worked out once for a [`SharedPath`](super::SharedPath).
pub(super) fn path_key(path: &Path) -> u64 {
    let mut f = Fingerprint::new(8);
    f.word(path.len() as u64);
    for p in path.points() {
        f.word(u64::from(p.x.to_bits()) << 32 | u64::from(p.y.to_bits()));
    }
    let verbs = path.verbs();
    f.word(verbs.len() as u64);
    for chunk in verbs.chunks(16) {
        let packed = chunk
            .iter()
            .fold(0u64, |acc, v| (acc << 4) | *v as u64 & 0xf);
        f.word(packed);
    }
    f.finish()
}
