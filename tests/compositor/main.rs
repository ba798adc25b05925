//! The compositor through the public API: convergence, damage and refinement (also found
//! automatically for tiny-skia content), the paper's variants, and the same bytes at every
//! thread count. One test binary, a module per topic.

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

#[cfg(feature = "scenes")]
#[path = "../../examples/common/svg.rs"]
#[allow(
    dead_code,
    reason = "shared by the examples and tests, each uses a part"
)]
mod svg;

mod auto_damage;
mod budget;
mod convergence;
mod damage;
mod threads;
mod variants;
