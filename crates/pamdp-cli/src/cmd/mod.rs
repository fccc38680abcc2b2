//! One module per subcommand: parse, call the libraries, print.

pub mod bench_env;
pub mod check_config;
pub mod demo;
pub mod env_args;
pub mod merge;
pub mod plot;
pub mod presets;
pub mod progress;
pub mod render;
pub mod replay;
pub mod reproduce;
pub mod run;
pub mod train;
