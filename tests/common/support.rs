//! What several test binaries share (`#[path]`-included): finding the examples cargo built
//! beside them, and deciding whether a window test can run.

/// The example binary `name`, built by `cargo test` beside the test binaries. (`cargo test
/// --test X` alone does not rebuild examples: after changing one, run the whole suite.)
pub fn example(name: &str) -> std::path::PathBuf {
    let mut p = std::env::current_exe().unwrap();
    p.pop();
    if p.ends_with("deps") {
        p.pop();
    }
    p.join("examples")
        .join(format!("{name}{}", std::env::consts::EXE_SUFFIX))
}

/// False, with a note, when there is no X display to open a window on; in CI that is a
/// failure, since CI must run the window tests under `xvfb-run`.
pub fn has_display() -> bool {
    if std::env::var_os("DISPLAY").is_some() {
        return true;
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "CI must run this test under xvfb-run"
    );
    eprintln!("skipped: no display; run under `xvfb-run -a`");
    false
}

/// Grabs the `w` x `h` part of the X server's screen (what is really shown) at `(x, y)` into
/// `path`, with ImageMagick's `import`.
pub fn grab_screen(path: &std::path::Path, (x, y): (i16, i16), w: u32, h: u32) {
    let grab = std::process::Command::new("import")
        .args([
            "-window",
            "root",
            "-crop",
            &format!("{w}x{h}+{x}+{y}"),
            "+repage",
            path.to_str().unwrap(),
        ])
        .status()
        .expect("ImageMagick's import (CI installs it)");
    assert!(grab.success());
}

/// SplitMix64: a small, well-mixed generator for reproducible random cases.
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next 64 random bits.
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A number below `n` (0 for `n = 0`).
    pub fn below(&mut self, n: u32) -> u32 {
        (self.next() % u64::from(n.max(1))) as u32
    }
}

/// Knuth's 64-bit linear congruential generator, for reproducible random meshes.
pub struct Lcg(pub u64);

impl Lcg {
    /// A number in `0.0..1.0` from the state's top 31 bits.
    pub fn unit(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 33) as f32 / (1u64 << 31) as f32
    }
}

/// True under `FRAMELESS_LONG=1`: long cases then run ten times longer (or larger).
pub fn long() -> bool {
    std::env::var_os("FRAMELESS_LONG").is_some()
}

/// How many of two displays' `0x00RRGGBB` pixels differ (displays of one size).
pub fn differing(a: &[u32], b: &[u32]) -> usize {
    assert_eq!(a.len(), b.len(), "displays of different sizes");
    a.iter().zip(b).filter(|(x, y)| x != y).count()
}
