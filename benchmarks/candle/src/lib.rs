//! The comparison is `benches/candle.rs`; this package has no library of its own.
