//! Command-line interface (rendering for people and pipelines).
