//! spinal-kernel: the flat integration kernel.
//!
//! Input: a [`NetworkSpec`] (plain data, SI units, dense indices). Construction validates it
//! and refuses a bad one with a [`SpecError`] that names the entity and field.

mod error;
pub mod spec;

pub use error::{Divergence, Entity, Problem, SpecError};
pub use spec::{
    Accommodation, Ahp, CaCurrent, ElectricalSynSpec, GradedSynSpec, InputId, InputSpec,
    NetworkSpec, NeuronId, NeuronSpec, Noise, OutputId, OutputSpec, SpikingSynSpec, Stp, StpMode,
    SynClassId, SynClassSpec, SynKind, Transfer, VoltDep,
};
