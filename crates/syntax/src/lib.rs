//! spinal-syntax
