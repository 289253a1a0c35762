//! Rail vehicle dynamics (placeholder, filled by issue 4).
pub mod units;
pub mod vehicle;
