//! Numerics for linear systems (placeholder, filled by issue 3).
