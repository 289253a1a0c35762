//! Exact algebra (being written).
