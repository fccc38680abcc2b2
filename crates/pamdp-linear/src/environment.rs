//! Which environment a learner trains on: domain, variant and episode cap, as data.

use pamdp_core::Env;
use pamdp_domains::goal::{GoalEnv, GoalParams};
use pamdp_domains::platform::{PlatformEnv, PlatformParams};
use pamdp_domains::{Domain, Variant};
use serde::{Deserialize, Serialize};

use crate::error::ParamError;

/// A domain in one variant, with its episode cap.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvSpec {
    /// The domain.
    pub domain: Domain,
    /// The reference it follows: `original` for the ORIG presets, `gym-port` for MPDQN's.
    pub variant: Variant,
    /// Platform only: the decision limit after which an episode is truncated (`algorithms.md`
    /// §9.2: the gym port's 200; the original code has none — §11.16 — and its presets set a
    /// 10 000-decision guard; absent: no limit).
    /// Goal's episodes end at its own built-in 100th decision, so it must be absent there.
    #[serde(default)]
    pub max_steps: Option<u32>,
}

impl EnvSpec {
    /// Checks the fields.
    pub fn validate(&self) -> Result<(), ParamError> {
        match (self.domain, self.max_steps) {
            (Domain::Goal, Some(_)) => Err(ParamError::new(
                "env.max_steps",
                "Goal episodes end at the domain's own 100th decision; leave max_steps out",
            )),
            (Domain::Platform, Some(0)) => Err(ParamError::new("env.max_steps", "must be at least 1")),
            _ => Ok(()),
        }
    }

    /// A fresh environment with live noise seeded by `seed` (also used by the first
    /// `reset(None)`).
    pub fn build(&self, seed: u64) -> Box<dyn Env + Send + Sync> {
        match self.domain {
            Domain::Goal => Box::new(GoalEnv::from_seed(GoalParams::for_variant(self.variant), seed)),
            Domain::Platform => {
                let params = PlatformParams { variant: self.variant, max_steps: self.max_steps };
                Box::new(PlatformEnv::from_seed(params, seed))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_platform_cap_is_applied_and_goal_refuses_one() {
        let spec = EnvSpec { domain: Domain::Platform, variant: Variant::GymPort, max_steps: Some(7) };
        spec.validate().unwrap();
        assert_eq!(spec.build(1).max_episode_steps(), Some(7));
        let goal = EnvSpec { domain: Domain::Goal, variant: Variant::Original, max_steps: Some(7) };
        assert_eq!(goal.validate().unwrap_err().field, "env.max_steps");
    }
}
