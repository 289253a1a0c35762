//! vehicle files
