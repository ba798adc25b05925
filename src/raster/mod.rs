//! Strided scan conversion: triangles and axis-aligned quads evaluated only at one phase's
//! sample positions, with exact integer edge functions so every grid converges bit-exactly.
//!
//! Vertices are snapped to 1/256 of a display pixel. Edge functions are then exact `i64`
//! values, and a pixel centre's edge values are the same whether the scan visits every pixel
//! (`n = 1`) or every n-th (a phase): the strided method of paper section 4.2, exact for any
//! sample pattern. The fill rule is top-left: a centre on an edge belongs to the triangle only
//! if the edge is a top or left edge, so triangles sharing an edge cover each pixel once.
//!
//! It is the crate's general implementation of the paper's strided method (section 4.2) and
//! knows nothing of egui: the egui rasterizer feeds it epaint's meshes.

use crate::grid::Lattice;

mod fixed;
mod permuted;
mod pixels;
mod polygon;
mod quad;
mod strided;
#[cfg(test)]
mod test_support;
mod triangle;

pub(crate) use fixed::*;
pub(crate) use permuted::*;
pub(crate) use pixels::*;
pub(crate) use polygon::*;
pub(crate) use quad::*;
pub(crate) use strided::*;
pub(crate) use triangle::*;
