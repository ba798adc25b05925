//! The egui backend: the rasterizer's golden images and exact convergence, meshes in every
//! index order, egui_kittest snapshots, and egui apps run offscreen. One test binary, a module
//! per topic; `UPDATE_SNAPSHOTS=1` regenerates `tests/snapshots/`.

#[path = "../common/support.rs"]
#[allow(dead_code, reason = "shared by the tests, each uses a part")]
mod support;

#[cfg(all(feature = "scenes", feature = "egui"))]
#[path = "../../examples/common/egui_scene.rs"]
#[allow(
    dead_code,
    reason = "shared by the examples and tests, each uses a part"
)]
mod egui_scene;

mod changed;
mod golden;
mod index_order;
mod kittest;
mod moved;
mod offscreen;
