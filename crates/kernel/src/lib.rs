//! spinal-kernel
