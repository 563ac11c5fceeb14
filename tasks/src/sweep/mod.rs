//! Patient-variation sweeps (stub: being built).
