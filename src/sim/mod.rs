//! State assembly and time integration of rotor drops. Nothing here knows a
//! particular bearing: components come in through
//! [`crate::model::component::Component`].

mod ark_tableau;
mod dopri5;
mod drop_run;
mod drop_system;
mod history_table;
mod imex_ark;
mod low_rank;
mod ode;
mod onset;
mod rk4;
mod rosenbrock;
mod slip_settle;
mod stage_sum;
mod step_control;
mod step_peak;
mod stick_projection;
mod summary;
#[cfg(test)]
mod test_systems;
mod whirl;

pub use ark_tableau::{ARK436, ARS443, ArkTableau};
pub use dopri5::Dopri5;
pub use drop_run::{BearingSnapshot, DropResult, HistoryRecord, Integrator, SolverSettings, WHIRL_WINDOW, run_drop, simulate_drop};
pub use drop_system::{DropModel, DropSystem};
pub use history_table::history_table;
pub use imex_ark::ImexArk;
pub use low_rank::{LowRankJacobian, ShiftedSolve};
pub use crate::model::modal_basis::ModalBasis;
pub use ode::{Control, IntegrationError, IntegrationStats, OdeSystem, Step, StepObserver};
pub use rk4::Rk4;
pub use rosenbrock::{ROS2, ROS34PW2, RosenbrockTableau, RosenbrockW};
pub use step_control::PiController;
pub use summary::{AmbSummary, BearingSummary, DropStatus, DropSummary};
pub use whirl::{BackwardWhirlDetector, whirl_rate};
