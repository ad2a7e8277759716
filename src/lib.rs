//! catcher — rotor-drop simulation for auxiliary (catcher) bearings of machines
//! on active magnetic bearings, and the design tools built on it.
//!
//! Layers, bottom up (dependencies point down):
//! - [`model`]: the physical parts — rotor elements, contact laws, auxiliary
//!   bearings, supports — data plus their equations;
//! - [`sim`]: state assembly and time integration; it drives components through
//!   one trait and knows no particular bearing;
//! - [`analysis`]: linear analyses of the rotor (modes, Campbell data);
//! - [`case`]: the TOML case file, its validation and the build of a model;
//! - [`study`]: study files, the parallel runner, the SQLite store, Pareto and maps;
//! - [`report`]: plots and exports drawn from results;
//! - [`service`]: `catcher serve`, the HTTP API and web page over the study layer.
//!
//! Equation numbers in doc comments refer to the dissertation in
//! `shared/seeds` (chapter II rotor–AB model unless stated otherwise).

pub mod analysis;
pub mod case;
pub mod fit;
pub mod life;
pub mod model;
pub mod optim;
pub mod report;
pub mod service;
pub mod sim;
pub mod study;
