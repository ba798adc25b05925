//! Paint adapters: how existing painters draw into a [`PhaseTarget`](crate::PhaseTarget).

#[cfg(feature = "tiny-skia")]
pub(crate) mod guard;
#[cfg(feature = "tiny-skia")]
pub(crate) mod tiny_skia;
