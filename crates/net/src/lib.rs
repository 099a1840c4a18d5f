//! spinal-net
