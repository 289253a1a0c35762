//! The claims ledger (placeholder, filled by issue 5).
pub mod figures;
