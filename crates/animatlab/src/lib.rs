//! spinal-animatlab
