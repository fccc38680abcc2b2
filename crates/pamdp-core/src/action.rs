//! A parameterized action `(a, x)`: a discrete action and the parameters of that action only.

/// A parameterized action `(a, x)`, with `a` the discrete action and `x ∈ X_a` its parameters.
///
/// As in the paper, only the chosen action's parameters are carried (the other actions'
/// parameters do not exist, unlike the gym ports' tuple-of-all-parameters actions). Reuse one
/// value across steps (`params.clear()` / [`ParamAction::set`]) to keep stepping allocation-free.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ParamAction {
    /// The discrete action `a`, an index into the action space.
    pub index: usize,
    /// The continuous parameters `x` of action `a`, of length `dim X_a`.
    pub params: Vec<f64>,
}

impl ParamAction {
    /// The action `(index, params)`.
    pub fn new(index: usize, params: impl Into<Vec<f64>>) -> Self {
        Self { index, params: params.into() }
    }

    /// Overwrites this action with `(index, params)`, reusing the parameter buffer.
    pub fn set(&mut self, index: usize, params: &[f64]) {
        self.index = index;
        self.params.clear();
        self.params.extend_from_slice(params);
    }
}
