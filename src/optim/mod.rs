//! Optimisation over the unit box, independent of what is being optimised:
//! Gaussian-process surrogates, the Bayesian optimiser (an argmin `Solver`),
//! random search, argmin's Nelder–Mead and particle swarm, hypervolume, and
//! the standard test functions.
//!
//! Pipeline: [`driver::optimize`] wraps the problem in [`budget`] (unit box,
//! budget, trace) and runs the method through argmin's `Executor`; the
//! [`bayes`] solver fits [`gp`] surrogates ([`kernel`]) and maximises the
//! [`acquisition`] built on [`normal`].

pub mod acquisition;
pub mod bayes;
pub mod benchmark;
pub mod budget;
pub mod cokriging;
pub mod driver;
pub mod evaluation;
pub mod gp;
pub mod hypervolume;
pub mod kernel;
pub mod normal;
pub mod random_search;
pub mod space;
pub mod test_functions;
pub mod unit_box;

pub use driver::{Method, OptimizeError, Progress, Settings, optimize};
pub use evaluation::{Evaluation, Record, Trace};
pub use test_functions::TestFunction;
