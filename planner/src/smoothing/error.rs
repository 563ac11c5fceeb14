//! Errors of path post-processing.

use thiserror::Error;

use super::qp::QpError;

/// Why a path could not be post-processed. A QP that fails is not an error of the pipeline (it
/// falls back to the shortcut path); these are problems with the input or the settings.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SmoothingError {
    #[error("the path has no configurations")]
    EmptyPath,
    #[error("configuration {index} has {got} coordinates, the space has {expected}")]
    Dimension { index: usize, expected: usize, got: usize },
    #[error("configuration {index} has a non-finite coordinate")]
    NonFinite { index: usize },
    #[error("configuration {index} is outside the space's bounds")]
    OutOfBounds { index: usize },
    #[error("input segment {index} (configuration {index} to {}) fails the motion check", index + 1)]
    InvalidSegment { index: usize },
    #[error("bad planning space: {0}")]
    BadSpace(String),
    #[error("bad smoothing settings: {0}")]
    BadSettings(String),
    #[error(transparent)]
    Qp(#[from] QpError),
}
