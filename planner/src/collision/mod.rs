//! The collision model: robot body envelope, attached swab, queries and the certified motion check.
