//! Damage: what changed on the display since the last tick, as a scene, a window app or any
//! caller reports it to [`Compositor::add_damage`](crate::Compositor::add_damage).

use crate::geometry::PixelRect;

/// What changed on the display since the last tick.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Damage {
    /// Anything may have changed: the whole display is repainted.
    All,
    /// Only the pixels of these rectangles changed; with none, nothing did.
    Rects(Vec<PixelRect>),
}

impl Damage {
    /// Nothing changed.
    pub fn none() -> Damage {
        Damage::Rects(Vec::new())
    }

    /// True when nothing changed.
    pub fn is_none(&self) -> bool {
        matches!(self, Damage::Rects(rects) if rects.is_empty())
    }
}

/// `None` is unknown damage, [`Damage::All`]; `Some(rects)` is [`Damage::Rects`].
impl From<Option<Vec<PixelRect>>> for Damage {
    fn from(rects: Option<Vec<PixelRect>>) -> Damage {
        rects.map_or(Damage::All, Damage::Rects)
    }
}

impl From<Vec<PixelRect>> for Damage {
    fn from(rects: Vec<PixelRect>) -> Damage {
        Damage::Rects(rects)
    }
}
