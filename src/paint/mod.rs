//! Paint adapters: how existing painters draw into a [`PhaseTarget`](crate::PhaseTarget).

#[cfg(feature = "egui")]
pub(crate) mod egui;
#[cfg(feature = "tiny-skia")]
pub(crate) mod guard;
#[cfg(feature = "egui")]
pub(crate) mod mesh;
#[cfg(feature = "tiny-skia")]
pub(crate) mod tiny_skia;
