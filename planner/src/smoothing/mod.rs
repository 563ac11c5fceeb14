//! Path post-processing: bounded shortcutting and QP smoothing inside certified-free convex regions.
