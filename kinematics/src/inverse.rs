//! Inverse kinematics: tool or tip position targets, optionally with an axis cone.
