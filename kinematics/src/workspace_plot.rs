//! Workspace plots (SVG).
