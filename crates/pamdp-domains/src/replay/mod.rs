//! Golden-trajectory replay: read episodes in the golden format (`docs/domains.md` §4.2–§4.4),
//! replay each one from its `initial_state` with its parameters and its recorded (or zero) noise
//! (§4.6), and compare the result with what the reference recorded (§4.8).
//!
//! ```
//! use pamdp_core::Tolerance;
//! use pamdp_domains::replay::{compare, parse_episode, replay};
//!
//! let line = r#"{"domain":"platform","variant":"gym-port","noise_mode":"zero",
//!   "initial_state":{"state":[0,40,0,0,230,-30,730,-30]},
//!   "steps":[{"action":0,"params_in":[30],"frames":20,"reward":0.06520289855072464}]}"#;
//! let golden = parse_episode(&line.replace('\n', ""), 1).unwrap();
//! let replayed = replay(&golden);
//! assert!(replayed.error.is_none());
//! assert_eq!(compare(&replayed.episode, &golden, Tolerance::default()), Ok(()));
//! ```

mod check;
mod compare;
mod format;
mod hybrid;
mod hybrid_check;
mod run;

pub use check::{Failure, GoldenCheck, Tally};
pub use compare::{Mismatch, compare};
pub use format::{FormatError, GoldenEpisode, GoldenStep, InitialState, NoiseMode, parse_episode};
pub use hybrid::{
    HybridEpisode, HybridReplay, HybridReplayError, HybridStep, recorded_action, recorded_start, replay_hybrid,
    spec_of, step_draws,
};
pub use hybrid_check::{compare_hybrid, numbers_match};
pub use run::{Replay, ReplayError, ReplayedEpisode, ReplayedStep, replay};
