//! beadpath-core: obstacle-avoiding toolpaths for robotic additive manufacturing.
//!
//! Pure Rust, no Python: geometry and exact clearance ([`geometry`], [`mod@env`]), the
//! planner trait and registry ([`planning`]), the planners ([`planners`]), toolpaths
//! ([`path`]), smoothing after any planner ([`smooth`]), the structural metrics
//! ([`metrics`]) and leg-by-leg structure planning ([`structure`]); a prepared site
//! changed by obstacle insertions and removals ([`site`]); the points a machine is
//! given ([`discretize`]), where beads meet ([`crossing`]) and the printed bead as an
//! obstacle ([`beads`]); a print program's moves ([`program_moves`]), their timing
//! ([`timing`], [`program_timing`], [`arc_chords`]) and G-code lines ([`gcode_lines`]);
//! seeded test scenes for tests, benches and examples ([`fixtures`]).
// `unsafe` is denied everywhere but in the one prefetch hint (`prefetch.rs`).
#![deny(unsafe_code)]
#![deny(missing_docs)]

pub mod arc_chords;
mod around;
pub mod beads;
pub mod crossing;
pub mod discretize;
pub mod env;
pub mod error;
mod first_touch;
pub mod fixtures;
pub mod gcode_lines;
pub mod geometry;
pub mod krl_lines;
pub mod metrics;
pub mod path;
pub mod planners;
pub mod planning;
mod prefetch;
pub mod print;
pub mod program_build;
pub mod program_moves;
pub mod program_process;
pub mod program_timing;
pub mod py_norm;
pub mod robot_targets;
pub mod sensing;
pub mod site;
pub mod smooth;
pub mod structure;
pub mod timing;

pub use error::{Error, Result};
