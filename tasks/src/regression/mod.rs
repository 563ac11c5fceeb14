//! Regression scenes with expectations (stub: being built).
