//! Colours, all safe for the common colour-vision deficiencies: Paul Tol's "muted" scheme for
//! the eight cables, Okabe & Ito's for the other panels' series. Events are black and step
//! lines grey, neither used by any series; every second series is dashed as well, so that
//! series running together stay told apart.

/// Paul Tol's muted scheme, less its pale grey: indigo, cyan, teal, green, olive, sand, rose,
/// wine.
pub const CABLES: [&str; 8] = ["#332288", "#88CCEE", "#44AA99", "#117733", "#999933", "#DDCC77", "#CC6677", "#882255"];
/// Okabe & Ito: blue, orange, bluish green, reddish purple.
pub const SERIES: [&str; 4] = ["#0072B2", "#E69F00", "#009E73", "#CC79A7"];
/// Okabe & Ito's vermillion: the margin and the stage's travel limits (reference lines).
pub const LIMIT: &str = "#D55E00";
/// Okabe & Ito's yellow, as a translucent fill: the mouth zone.
pub const ZONE: &str = "#F0E442";
pub const EVENT: &str = "#000000";
pub const STEP: &str = "#777777";
pub const STEP_TEXT: &str = "#444444";
pub const GRID: &str = "#E4E4E4";
/// The steps' blocks, alternating.
pub const STRIP: [&str; 2] = ["#EEEEEE", "#DADADA"];
pub const FRAME: &str = "#444444";
pub const TEXT: &str = "#222222";
/// The dash pattern of every second series (c2, c4, ..., alpha2, alpha4): the two cables of
/// a pair run close together, sections 2 and 4 rest at 0 together.
pub const DASH: &str = "6 3";
