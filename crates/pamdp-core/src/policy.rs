//! Policies: what chooses a parameterized action `(a, x)` for an observation.
//!
//! Every algorithm family gives its policy through [`Policy`], so evaluation
//! ([`crate::evaluate_greedy`]), rendering and prediction work the same for all of them.

use crate::action::ParamAction;
use crate::env::Env;
use crate::error::{EnvMismatch, ObservationError};
use crate::seed::Rng;

/// How a policy chooses.
#[derive(Debug)]
pub enum ActMode<'a> {
    /// The policy's greedy action: the evaluation protocol (for the linear family τ = 0 and the
    /// mean parameters, Σ = 0). Draws nothing.
    Greedy,
    /// A draw from the policy's own action distribution, from the given generator (for the
    /// linear family the softmax at τ = 1 and the Gaussian parameters).
    Sampled(&'a mut Rng),
}

/// Something that acts on observations.
pub trait Policy {
    /// The number of leading observation values the policy reads (observations may be longer).
    fn observation_dim(&self) -> usize;

    /// The number of discrete actions.
    fn num_actions(&self) -> usize;

    /// The parameter dimension of discrete action `a` (< [`Policy::num_actions`]).
    fn param_dim(&self, a: usize) -> usize;

    /// Writes the action for `obs` into `action`, reusing its parameter buffer (acting allocates
    /// nothing). Fails, changing nothing the policy learns from, if `obs` is shorter than
    /// [`Policy::observation_dim`] or a value it reads is not finite.
    fn act(&mut self, obs: &[f64], mode: ActMode<'_>, action: &mut ParamAction) -> Result<(), ObservationError>;

    /// Checks that the policy can act in `env`: the same number of actions with the same parameter
    /// dimensions, and observations at least [`Policy::observation_dim`] long.
    fn check_env(&self, env: &dyn Env) -> Result<(), EnvMismatch> {
        let space = env.action_space();
        let mismatch = |message: String| EnvMismatch { env: env.name(), message };
        if space.num_actions() != self.num_actions() {
            return Err(mismatch(format!(
                "the policy has {} actions, the environment {}",
                self.num_actions(),
                space.num_actions()
            )));
        }
        for a in 0..self.num_actions() {
            let (dim, env_dim) = (self.param_dim(a), space.params(a).map_or(0, |b| b.dim()));
            if env_dim != dim {
                return Err(mismatch(format!(
                    "action {a} has {dim} parameters in the policy, {env_dim} in the environment"
                )));
            }
        }
        let (got, need) = (env.observation_space().dim(), self.observation_dim());
        if got < need {
            return Err(mismatch(format!("its observations have {got} values, the policy reads {need}")));
        }
        Ok(())
    }
}

/// Checks that `obs` holds at least `need` values and that those are finite.
pub fn check_observation(obs: &[f64], need: usize) -> Result<(), ObservationError> {
    if obs.len() < need {
        return Err(ObservationError::Length { got: obs.len(), need });
    }
    match obs[..need].iter().position(|v| !v.is_finite()) {
        Some(index) => Err(ObservationError::NonFinite { index, value: obs[index] }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn observations_are_checked_for_length_and_finiteness() {
        assert_eq!(check_observation(&[1.0, 2.0], 2), Ok(()));
        assert_eq!(check_observation(&[1.0, 2.0, f64::NAN], 2), Ok(()), "values beyond `need` are not read");
        assert_eq!(check_observation(&[1.0], 2), Err(ObservationError::Length { got: 1, need: 2 }));
        let err = check_observation(&[1.0, f64::INFINITY], 2).unwrap_err();
        assert_eq!(err.to_string(), "observation value 1 is inf; observations must be finite");
    }
}
