//! Allocation-free, `no_std` fuzzy inference: Mamdani and Sugeno systems generic over `f32` and
//! `f64`, with exact centroids and bisectors for piecewise-linear sets.
//!
//! ```
//! use braitenberg_fuzzy::{thesis, Scratch};
//! // Table 3-1 of Şirin (2005): six sonars -> steer angle [rad, CCW positive].
//! let system = thesis::obstacle_avoidance::<f64>().unwrap();
//! let mut scratch = Scratch::new(&system);
//! let mut steer = [0.0];
//! // An obstacle 1 m ahead-left (front_left sonar), everything else clear: turn right.
//! system.evaluate(&[10.0, 10.0, 1.0, 10.0, 10.0, 10.0], &mut scratch, &mut steer).unwrap();
//! assert!(steer[0] < -0.2);
//! ```
//!
//! # Shape of the crate
//! - A [`Definition`] holds variables ([`InputVariable`], [`OutputVariable`] with [`Term`]s of
//!   [`MembershipFunction`]s) and [`Rule`]s. Its lists are [`Seq`]s: borrowed slices (so a
//!   whole system can sit in `static`s on a microcontroller) or, with `alloc`, owned vectors.
//! - [`FuzzySystem::new`] checks a definition once (every error names the variable, term or
//!   rule) and computes its [`Requirements`].
//! - [`FuzzySystem::evaluate`] reads inputs and writes outputs using caller-owned scratch
//!   ([`FixedScratch`] on arrays, or `Scratch` with `alloc`): it never allocates or panics.
//! - With `alloc`, `SystemBuilder` builds systems by name and parses rule text such as
//!   `if front_left is near and not right is far then steer is hard_right with 0.5`.
//! - With `std`, the `formats` module reads and writes MATLAB `.fis`, fuzzylite `.fll` and IEC
//!   61131-7 `.fcl` files (`formats::load`, `formats::save`), mapping every construct exactly or
//!   refusing it by name.
//!
//! # Features
//! | feature | default | what it adds |
//! |---|---|---|
//! | `std` | yes | float maths from `std`, the `formats` module; implies `alloc` and `fs` |
//! | `fs` | via `std` | the `fs` module (bounded file reading, needs the `std` library); implies `alloc`, keeps the float backend (with `libm`: libm) |
//! | `alloc` | via `std` | owned systems, `SystemBuilder`, the rule parser, `Scratch` |
//! | `libm` | no | float maths from `libm` (the `no_std` backend; wins over `std` when both are on) |
//! | `serde` | no | `Serialize`/`Deserialize` on every definition type (needs `alloc`) |
#![cfg_attr(
    feature = "alloc",
    doc = "\nIn this build: [`Scratch`](crate::Scratch), [`SystemBuilder`](crate::SystemBuilder)."
)]
#![cfg_attr(
    feature = "std",
    doc = "\nIn this build: [`formats`](crate::formats) ([`formats::load`](crate::formats::load), [`formats::save`](crate::formats::save))."
)]
#![cfg_attr(
    feature = "fs",
    doc = "\nIn this build: [`fs`](crate::fs) ([`fs::read_text`], [`fs::read_bounded`])."
)]
#![no_std]
#![deny(missing_docs)]
#![warn(
    clippy::std_instead_of_core,
    clippy::std_instead_of_alloc,
    clippy::alloc_instead_of_core
)]
#![cfg_attr(test, allow(clippy::float_cmp))]
#![cfg_attr(docsrs, feature(doc_cfg))]

// `fs` needs the standard library for files, not for floats: the float backend is `std` or
// `libm` by those features alone (see `real`).
#[cfg(feature = "fs")]
extern crate std;

#[cfg(feature = "alloc")]
extern crate alloc;

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "braitenberg-fuzzy needs a float backend: enable the `std` feature (default) or, on no_std targets, `libm` (`fs` alone is none)"
);

mod batch;
#[cfg(feature = "alloc")]
mod builder;
mod defuzz;
mod error;
mod fast;
#[cfg(feature = "std")]
pub mod formats;
#[cfg(feature = "fs")]
pub mod fs;
mod membership;
mod operators;
#[cfg(feature = "alloc")]
mod parser;
mod real;
mod rule;
mod scratch;
mod seq;
#[cfg(feature = "serde")]
mod serde_text;
mod system;
pub mod thesis;
mod variable;

pub use batch::{BLOCK_ROWS, MIN_ROWS_PER_THREAD, RowError};
#[cfg(feature = "alloc")]
pub use builder::{OutputBuilder, SystemBuilder, VariableBuilder};
pub use defuzz::{Defuzzifier, Implied};
pub use error::{FuzzyError, Name};
pub use membership::MembershipFunction;
pub use operators::{Hedge, SNorm, TNorm};
#[cfg(feature = "alloc")]
pub use parser::{format_rule, parse_rule};
pub use real::Real;
pub use rule::{Consequent, Hedges, MAX_ANTECEDENT_DEPTH, Node, Rule};
#[cfg(feature = "alloc")]
pub use scratch::Scratch;
pub use scratch::{Buffers, BuffersRef, FixedScratch, OutputState, Requirements, ScratchSpace};
pub use seq::{Seq, Text};
#[cfg(feature = "serde")]
pub use serde_text::{DefinitionSpec, RuleSpec, RuleTextError};
pub use system::{DEFAULT_RESOLUTION, Definition, FuzzySystem, Operators};
pub use variable::{InputVariable, NoRuleFired, OutOfRange, OutputVariable, Term, Universe};
