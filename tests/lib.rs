//! Cross-crate and real-Radiance checks.
