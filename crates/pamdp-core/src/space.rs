//! Spaces: boxes of reals and the parameterized action space `A = ∪_a {(a, x) | x ∈ X_a}`.

use rand::{Rng, RngExt};

use crate::action::ParamAction;
use crate::error::{ActionError, SpaceError};

/// An axis-aligned box `{x ∈ ℝⁿ | low ≤ x ≤ high}`; bounds may be infinite, `n` may be 0.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxSpace {
    low: Vec<f64>,
    high: Vec<f64>,
}

impl BoxSpace {
    /// The box `[low, high]`; fails if the lengths differ, a bound is NaN or `low > high`.
    pub fn new(low: Vec<f64>, high: Vec<f64>) -> Result<Self, SpaceError> {
        if low.len() != high.len() {
            return Err(SpaceError::LengthMismatch { low: low.len(), high: high.len() });
        }
        for (index, (&lo, &hi)) in low.iter().zip(&high).enumerate() {
            if lo.is_nan() || hi.is_nan() || lo > hi {
                return Err(SpaceError::InvalidBound { index, low: lo, high: hi });
            }
        }
        Ok(Self { low, high })
    }

    /// The zero-dimensional box, the parameter space of an action without parameters.
    pub fn empty() -> Self {
        Self { low: Vec::new(), high: Vec::new() }
    }

    /// The number of dimensions.
    pub fn dim(&self) -> usize {
        self.low.len()
    }

    /// The lower bounds.
    pub fn low(&self) -> &[f64] {
        &self.low
    }

    /// The upper bounds.
    pub fn high(&self) -> &[f64] {
        &self.high
    }

    /// Whether every bound is finite (so the box can be sampled uniformly).
    pub fn is_bounded(&self) -> bool {
        self.first_unbounded().is_none()
    }

    fn first_unbounded(&self) -> Option<usize> {
        (0..self.dim()).find(|&i| !(self.low[i].is_finite() && self.high[i].is_finite()))
    }

    /// Whether `x` has the box's dimension and lies inside it (NaN lies nowhere).
    pub fn contains(&self, x: &[f64]) -> bool {
        x.len() == self.dim() && x.iter().zip(self.low.iter().zip(&self.high)).all(|(v, (lo, hi))| lo <= v && v <= hi)
    }

    /// Clips `x` into the box per component: `lo` if `v < lo`, `hi` if `v > hi`, else `v`.
    pub fn clip(&self, x: &mut [f64]) -> Result<(), SpaceError> {
        self.check_len(x.len())?;
        self.clip_unchecked(x);
        Ok(())
    }

    /// Writes a point drawn uniformly from the box into `out` (`low + (high - low)·U` per
    /// component); fails if `out` has the wrong length or the box is unbounded.
    pub fn sample_into<R: Rng + ?Sized>(&self, rng: &mut R, out: &mut [f64]) -> Result<(), SpaceError> {
        self.check_len(out.len())?;
        if let Some(index) = self.first_unbounded() {
            return Err(SpaceError::Unbounded { index });
        }
        self.sample_unchecked(rng, out);
        Ok(())
    }

    fn check_len(&self, got: usize) -> Result<(), SpaceError> {
        if got == self.dim() { Ok(()) } else { Err(SpaceError::WrongLength { expected: self.dim(), got }) }
    }

    fn clip_unchecked(&self, x: &mut [f64]) {
        for (v, (&lo, &hi)) in x.iter_mut().zip(self.low.iter().zip(&self.high)) {
            *v = v.clamp(lo, hi);
        }
    }

    fn sample_unchecked<R: Rng + ?Sized>(&self, rng: &mut R, out: &mut [f64]) {
        for (v, (&lo, &hi)) in out.iter_mut().zip(self.low.iter().zip(&self.high)) {
            let u: f64 = rng.random();
            *v = lo + (hi - lo) * u;
        }
    }
}

/// One discrete action of a [`ParamActionSpace`]: its name and its parameter box `X_a`.
#[derive(Debug, Clone, PartialEq)]
pub struct ActionSpec {
    /// A short name, e.g. `kick-to` or `hop`.
    pub name: String,
    /// The action's parameter box `X_a` (possibly zero-dimensional).
    pub params: BoxSpace,
}

/// A parameterized action space: `k` discrete actions, action `a` with its own bounded
/// parameter box `X_a`, so that `A = ∪_a {(a, x) | x ∈ X_a}`.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamActionSpace {
    actions: Vec<ActionSpec>,
    /// The largest parameter magnitude a step accepts (`None`: any finite value).
    param_limit: Option<f64>,
}

impl ParamActionSpace {
    /// A space of the given `(name, X_a)` actions; every box must be bounded.
    pub fn new<S: Into<String>>(actions: impl IntoIterator<Item = (S, BoxSpace)>) -> Result<Self, SpaceError> {
        let actions: Vec<ActionSpec> =
            actions.into_iter().map(|(name, params)| ActionSpec { name: name.into(), params }).collect();
        if actions.is_empty() {
            return Err(SpaceError::NoActions);
        }
        for (action, spec) in actions.iter().enumerate() {
            if let Some(index) = spec.params.first_unbounded() {
                return Err(SpaceError::UnboundedParams { action, name: spec.name.clone(), index });
            }
        }
        Ok(Self { actions, param_limit: None })
    }

    /// This space with steps refusing parameters beyond ±`limit` ([`ActionError::ParamTooLarge`]):
    /// for environments whose reference does not clip its parameters, so that a finite but
    /// huge one would overflow the state to infinity or NaN.
    pub fn with_param_limit(mut self, limit: f64) -> Self {
        self.param_limit = Some(limit);
        self
    }

    /// The largest parameter magnitude a step accepts, if there is a limit
    /// ([`ParamActionSpace::with_param_limit`]).
    pub fn param_limit(&self) -> Option<f64> {
        self.param_limit
    }

    /// The number `k` of discrete actions.
    pub fn num_actions(&self) -> usize {
        self.actions.len()
    }

    /// The actions, in index order.
    pub fn actions(&self) -> &[ActionSpec] {
        &self.actions
    }

    /// The parameter box `X_a` of action `a`, if it exists.
    pub fn params(&self, a: usize) -> Option<&BoxSpace> {
        self.actions.get(a).map(|spec| &spec.params)
    }

    /// The name of action `a`, if it exists.
    pub fn name(&self, a: usize) -> Option<&str> {
        self.actions.get(a).map(|spec| spec.name.as_str())
    }

    /// The largest parameter dimension over all actions.
    pub fn max_param_dim(&self) -> usize {
        self.actions.iter().map(|spec| spec.params.dim()).max().unwrap_or(0)
    }

    /// Checks that `action` is well-formed: a known index, the right number of parameters, and
    /// finite parameters (within the [`ParamActionSpace::param_limit`], if any). It need not lie
    /// inside the box (environments clip as their variant specifies).
    pub fn check(&self, action: &ParamAction) -> Result<&ActionSpec, ActionError> {
        let spec = self
            .actions
            .get(action.index)
            .ok_or(ActionError::UnknownAction { index: action.index, count: self.actions.len() })?;
        if action.params.len() != spec.params.dim() {
            return Err(ActionError::WrongParamCount {
                index: action.index,
                name: spec.name.clone(),
                expected: spec.params.dim(),
                got: action.params.len(),
            });
        }
        if let Some((param, &value)) = action.params.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(ActionError::NonFiniteParam { index: action.index, name: spec.name.clone(), param, value });
        }
        if let Some(limit) = self.param_limit
            && let Some((param, &value)) = action.params.iter().enumerate().find(|(_, v)| v.abs() > limit)
        {
            return Err(ActionError::ParamTooLarge {
                index: action.index,
                name: spec.name.clone(),
                param,
                value,
                limit,
            });
        }
        Ok(spec)
    }

    /// Whether `action` is well-formed and its parameters lie inside `X_a`.
    pub fn contains(&self, action: &ParamAction) -> bool {
        self.check(action).is_ok_and(|spec| spec.params.contains(&action.params))
    }

    /// Clips the parameters of a well-formed `action` into `X_a`.
    pub fn clip(&self, action: &mut ParamAction) -> Result<(), ActionError> {
        let spec = self.check(action)?;
        spec.params.clip_unchecked(&mut action.params);
        Ok(())
    }

    /// Draws a uniform discrete action and parameters uniform in its box into `out`,
    /// reusing `out`'s buffer.
    pub fn sample_into<R: Rng + ?Sized>(&self, rng: &mut R, out: &mut ParamAction) {
        let index = rng.random_range(0..self.actions.len());
        let params = &self.actions[index].params;
        out.index = index;
        out.params.resize(params.dim(), 0.0);
        params.sample_unchecked(rng, &mut out.params);
    }

    /// A uniform random action (see [`ParamActionSpace::sample_into`]).
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> ParamAction {
        let mut action = ParamAction::default();
        self.sample_into(rng, &mut action);
        action
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seed::rng_from_seed;

    fn space() -> ParamActionSpace {
        ParamActionSpace::new([
            ("move", BoxSpace::new(vec![0.0, -1.0], vec![10.0, 1.0]).unwrap()),
            ("wait", BoxSpace::empty()),
        ])
        .unwrap()
    }

    #[test]
    fn boxes_refuse_bad_bounds() {
        assert_eq!(BoxSpace::new(vec![0.0], vec![]), Err(SpaceError::LengthMismatch { low: 1, high: 0 }));
        assert!(matches!(BoxSpace::new(vec![2.0], vec![1.0]), Err(SpaceError::InvalidBound { index: 0, .. })));
        assert!(BoxSpace::new(vec![f64::NAN], vec![1.0]).is_err());
        let unbounded = BoxSpace::new(vec![f64::NEG_INFINITY], vec![f64::INFINITY]).unwrap();
        assert!(!unbounded.is_bounded() && unbounded.contains(&[1e300]));
        assert_eq!(unbounded.sample_into(&mut rng_from_seed(0), &mut [0.0]), Err(SpaceError::Unbounded { index: 0 }));
        let err = ParamActionSpace::new([("x", unbounded)]).unwrap_err();
        assert!(err.to_string().contains("action 0 (x) is unbounded"), "{err}");
        assert_eq!(ParamActionSpace::new(Vec::<(&str, BoxSpace)>::new()), Err(SpaceError::NoActions));
    }

    #[test]
    fn clipping_and_containment_are_per_component() {
        let b = BoxSpace::new(vec![0.0, -1.0], vec![10.0, 1.0]).unwrap();
        let mut x = [12.0, -3.0];
        b.clip(&mut x).unwrap();
        assert_eq!(x, [10.0, -1.0]);
        assert!(b.contains(&x) && !b.contains(&[10.5, 0.0]) && !b.contains(&[f64::NAN, 0.0]) && !b.contains(&[1.0]));
        assert_eq!(b.clip(&mut [1.0]), Err(SpaceError::WrongLength { expected: 2, got: 1 }));
    }

    #[test]
    fn samples_lie_in_the_chosen_actions_box() {
        let space = space();
        let mut rng = rng_from_seed(1);
        let mut counts = [0; 2];
        let mut action = ParamAction::default();
        for _ in 0..2000 {
            space.sample_into(&mut rng, &mut action);
            counts[action.index] += 1;
            assert!(space.contains(&action), "{action:?}");
            assert_eq!(action.params.len(), [2, 0][action.index]);
        }
        assert!(counts.iter().all(|&c| c > 900), "both actions are drawn about equally: {counts:?}");
    }

    #[test]
    fn malformed_actions_are_named() {
        let space = space();
        assert_eq!(
            space.check(&ParamAction::new(2, [])).unwrap_err().to_string(),
            "unknown action index 2: the action space has 2 actions (indices 0 to 1)"
        );
        assert_eq!(
            space.check(&ParamAction::new(1, [0.5])).unwrap_err().to_string(),
            "action 1 (wait) takes 0 parameter(s), but 1 were given"
        );
        assert_eq!(
            space.check(&ParamAction::new(0, [1.0, f64::NAN])).unwrap_err().to_string(),
            "parameter 1 of action 0 (move) is NaN: parameters must be finite"
        );
        let mut wild = ParamAction::new(0, [-5.0, 5.0]);
        assert!(!space.contains(&wild));
        space.clip(&mut wild).unwrap();
        assert_eq!(wild.params, [0.0, 1.0]);
        assert_eq!(space.max_param_dim(), 2);
        assert_eq!(space.name(1), Some("wait"));
    }
}
