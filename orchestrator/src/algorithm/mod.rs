//! The algorithm role: connections and stepping at fixed communication steps.
//!
//! Time is the integer count `n` of base steps `h` from `t0`; the f64 time given to a slave is
//! `t0 + n·h`, computed at the call (no accumulated `t += h`).
//!
//! # When inputs are set, relative to `do_step` (the lag convention)
//!
//! Outputs are read from a slave only right after its own `do_step` (and during
//! initialization). The *exchange buffer* holds the latest outputs read.
//!
//! * **Jacobi** (libcosim's `fixed_step_algorithm`): for macro step `n → n+1`, every due slave
//!   first gets its inputs from the exchange buffer — i.e. outputs at `t_n` — then all due
//!   slaves step, then all their outputs are read into the buffer. A fed-through output
//!   therefore lags one macro step: in a chain `A → B` with `y_B = u_B + 1`, the value recorded
//!   for `y_B` at `t_{n+1}` is `y_A(t_n) + 1`.
//! * **Gauss–Seidel**: slaves step one after another in the order from [`graph`]; each one,
//!   just before its `do_step`, gets its inputs from the buffer, which already holds the
//!   `t_{n+1}` outputs of the slaves stepped before it in this macro step. In the chain above,
//!   `y_B(t_{n+1}) = y_A(t_{n+1}) + 1` (no lag); only connections against the order (cycles)
//!   lag one step.
//! * **Multi-rate**: a slave with decimation `d` steps when `n % d == 0`, from `t_n` with
//!   `h·d`, with the inputs the buffer holds at that point. Its outputs (values at `t_{n+d}`)
//!   are read into the buffer only in the base step that ends at `t_{n+d}` (`(n+1) % d == 0`:
//!   at its place in the order for Gauss–Seidel, with the others after the step for Jacobi),
//!   so no slave and no recorded row sees a value before its time; in between, the buffer
//!   holds the outputs of its previous step (zero-order hold). This is libcosim's
//!   `fixed_step_algorithm` convention (it transfers a decimated simulator's outputs when
//!   `step_counter % d == 0` after the step) where one end of a connection has `d = 1` or
//!   both have the same `d`; between two different decimations libcosim transfers only every
//!   `lcm(d_from, d_to)` steps, the master at each step of the receiver. A strongly coupled
//!   group (below) publishes
//!   when it steps; give its members decimation 1 (the mechanical loop of the salvage system).
//! * **Strong coupling** (coupled groups = strongly connected components of the connection
//!   graph, when enabled): every member's FMU state is saved at `t_n`; the group is stepped in
//!   Gauss–Seidel order, then the inputs each member received from other members are compared
//!   with what the group's outputs now give under the hold rule ([`CouplingHold`]: by default
//!   the step average `(y(t_n) + y(t_{n+1}))/2`, or `y(t_{n+1})`). If every such value agrees within
//!   `abs_tol + rel_tol·|value|` (defaults 1e-9 + 1e-9) the step is accepted; otherwise the
//!   members are restored to `t_n` and the step is repeated with the new values (optionally
//!   under-relaxed), at most `max_iterations` times (default 20), after which the error names
//!   the connection with the largest residual. The converged step is implicit in the coupling
//!   values, which is what stiff loops such as SAHC–sling–wreck need (the end-value hold
//!   alone would inject energy into them, see [`CouplingHold::End`]). All members of a group
//!   must have the same decimation.

mod config;
mod connection;
mod error;
mod exchange;
mod fixed_step;
mod fmu_turn;
mod gauss_seidel;
pub mod graph;
mod jacobi;
mod plan;
mod stats;
mod strong;

pub use config::{AlgorithmConfig, AlgorithmKind, CouplingHold, StrongCoupling};
pub use connection::{find_variable, is_readable_output, ResolvedConnection};
pub use error::{AlgorithmError, Termination};
pub use exchange::{Exchange, Location};
pub use fixed_step::FixedStepAlgorithm;
pub use stats::{StepStats, StepTiming};
