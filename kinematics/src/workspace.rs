//! Workspace analysis: exact reachable bounds of the tip and cable-length ranges.
