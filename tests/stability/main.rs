//! Hard cases stay numerically stable, and bad input gets a clear error, never a panic: one
//! test binary, a module per kind of painter or input.
//!
//! Long cases are sized for CI. `FRAMELESS_LONG=1 cargo test --release --test stability` runs
//! them ten times longer (or larger, where that is what stresses them), and
//! `PROPTEST_CASES=2000` runs the property tests longer.

#[path = "../common/support.rs"]
#[allow(dead_code, reason = "shared by the tests, each uses a part")]
mod support;

#[cfg(feature = "scenes")]
#[path = "../../examples/common/svg.rs"]
#[allow(
    dead_code,
    reason = "shared by the examples and tests, each uses a part"
)]
mod svg;

mod bad_input;
mod egui_meshes;
mod props;
mod scenes;
mod svg_input;
