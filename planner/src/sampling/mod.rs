//! Sampling-based planners over the planning space: RRT-Connect, an asymptotically optimal RRT*, and a lazy PRM.
