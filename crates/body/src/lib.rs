//! spinal-body
