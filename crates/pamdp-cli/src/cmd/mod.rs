//! One module per subcommand: parse, call the libraries, print.

pub mod bench_env;
pub mod demo;
pub mod presets;
pub mod replay;
pub mod train;
