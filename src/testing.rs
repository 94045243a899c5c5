//! Reference-image tests.
