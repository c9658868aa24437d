//! Test areas (see each module's doc comment).

mod common;
mod errors;
mod exactness;
mod membership;
mod parser;
mod pinned;
mod properties;
#[cfg(feature = "serde")]
mod serde;
mod sugeno;
mod thesis;
