//! Parameter search: CMA-ES ([`cmaes`]) over a network's `tune()` parameters, scored by
//! the staged walking cost ([`cost`]), with a per-generation curriculum and perturbation
//! ([`schedule`]).

pub mod cmaes;
pub mod cost;
pub mod schedule;
