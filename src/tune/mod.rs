//! Parameter search: CMA-ES ([`cmaes`]) over a network's `tune()` parameters.

pub mod cmaes;
