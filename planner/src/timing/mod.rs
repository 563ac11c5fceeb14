//! Time scaling: timestamps that respect cable, stage and swab-tip speed and acceleration limits.
