//! Scene files: the YAML format, its loader and the parametric head model.
