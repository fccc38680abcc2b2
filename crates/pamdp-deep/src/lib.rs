//! The neural parameterized-action baselines (P-DQN, MP-DQN, SP-DQN, PA-DDPG).

pub mod error;
pub mod explore;
pub mod learner;
mod multipass;
pub mod nets;
pub mod paddpg;
pub mod pdqn;
pub mod preset;
pub mod replay;
pub mod wrappers;
