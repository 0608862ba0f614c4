//! SVG plotting for the report.
//!
//! This module knows no physics: it takes plain data (series of points, labels, ranges) and
//! returns SVG documents as strings. It is built on `plotters` with only its SVG backend, so no
//! font library is involved: text is written as SVG `<text>` elements and rendered by whatever
//! views the SVG (layout uses a fixed average glyph-width estimate).
//!
//! Four kinds of figure are provided:
//!
//! * [`xy_plot`]: scatter/line chart of several series with a legend, optionally log–log;
//! * [`complex_plane`]: eigenvalues in the complex plane, with zero axes and symmetric ranges;
//! * [`root_locus`]: points coloured by a parameter (viridis) with a colour bar, plus overlays;
//! * [`stacked`]: panels one above the other sharing the x axis, with text notes and one
//!   legend (Campbell diagrams, mode shapes).
//!
//! All output is deterministic: identical inputs give byte-identical SVG. Non-finite points are
//! skipped, empty inputs still give a valid (empty) figure.
//!
//! One module per figure kind (`xy`, `complex`, `locus`) on shared helpers: `style`
//! (colours, [`PlotStyle`]), `data` (series, axes), `axis` (ticks, ranges), `frame`
//! (layout, chart, title), `draw` (markers, lines, legend), `text` and `render`.

mod annotate;
mod axis;
mod complex;
mod data;
mod draw;
mod frame;
mod locus;
mod panels;
mod render;
mod style;
#[cfg(test)]
mod tests;
mod text;
mod xy;

pub use complex::{complex_plane, IM_LABEL, RE_LABEL};
pub use data::{Axes, Mark, Marker, Note, Series, TopAxis};
pub use locus::{root_locus, root_locus_with_notes};
pub use panels::{stacked, Note as PanelNote, Panel};
pub use render::PlotError;
pub use style::{
    computed_series, reference_series, viridis, Aspect, LegendPosition, PlotStyle, Rgb,
    COMPUTED_RADIUS, OKABE_ITO, REFERENCE_RADIUS, REPORT_FONT,
};
pub use xy::xy_plot;

use annotate::*;
use axis::*;
use complex::{complex_ranges, extents};
use draw::*;
use frame::*;
use render::*;
use style::*;
use text::*;

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
