//! Parameter search: CMA-ES ([`cmaes`]) over a network's `tune()` parameters, scored by
//! the staged walking cost ([`cost`]).

pub mod cmaes;
pub mod cost;
