//! lucerna
#![allow(missing_docs)]
pub mod backend;
pub mod error;
pub use error::{Error, Result};
