//! The Fourier basis φ of the Q-function (Konidaris, Osentoski & Thomas 2011; `docs/algorithms.md`
//! §3). Bare § in this file are sections of `docs/algorithms.md`.
//!
//! Each input variable is normalised, `s̃_i = (s_i − low_i) / range_i` (not clipped), and each
//! feature is `φ_j(s) = cos(π j·s̃)` for an integer coefficient vector `j`. Only the `used`
//! variables get non-zero entries, each in `0..=order`; a coupled basis keeps the vectors with at
//! most `max_nonzero` non-zero entries. The all-zero vector comes first and gives the constant
//! feature 1.
//!
//! [`FourierBasis::eval`] tabulates `cos(π j s̃_i)` and `sin(π j s̃_i)` once per used variable and
//! combines them with the angle-addition identity: in lexicographic order every feature's vector
//! is an earlier feature's vector (its *parent*) plus one more non-zero entry, so
//! `e^{iπ j·s̃}` is the parent's value times one tabulated `e^{iπ j_u s̃_u}`, one complex product
//! per feature. A basis of n features thus costs `|used|·order` sine-cosine pairs instead of n
//! cosines. Siblings (one parent, consecutive table entries) are computed together, one
//! vectorisable pass per run, with each feature's arithmetic unchanged.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use pamdp_core::ParamError;

/// The largest number of features a [`FourierSpec`] may define.
pub const MAX_FEATURES: usize = 1_000_000;

/// Order in which coefficient vectors are enumerated.
///
/// Both orders are the lexicographic order of the vectors over the input variables (the first
/// variable most significant, `j` ascending): ORIG's depth-first generator, which emits a vector
/// as soon as it holds `max_nonzero` non-zeros, prunes only subtrees whose single remaining
/// completion is all zeros, so it visits the admissible vectors in the same order as MPDQN's
/// `itertools.product`. The variant records which reference a definition follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Enumeration {
    /// ORIG's depth-first generator over variables `0..n`, `j = 0..=order` at each (§3,
    /// enumeration order).
    DepthFirst,
    /// MPDQN's `itertools.product` over the used variables (§3, enumeration order).
    Lexicographic,
}

/// Per-feature learning-rate divisor ν (§3.3); ν = 1 for the constant feature in
/// all forms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NuForm {
    /// `ν = ‖π j‖` in f64, the norm of the π-multiplied vector (ORIG, MPDQN Goal).
    PiNorm,
    /// `ν = ‖j‖` in f64.
    Norm,
    /// `ν = ‖j‖` computed in f32, as MPDQN Platform does with its float32 coefficients.
    NormF32,
}

/// A Fourier basis definition (data; lives in presets).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FourierSpec {
    /// One per input variable: `s̃_i = (s_i − low_i) / range_i` (not clipped).
    pub low: Vec<f64>,
    /// One per input variable, non-zero and finite.
    pub range: Vec<f64>,
    /// The input variables that get non-zero coefficients (strictly increasing); the others
    /// always have coefficient 0.
    pub used: Vec<usize>,
    /// Each used variable's coefficient `j ∈ 0..=order` (order ≥ 1).
    pub order: u32,
    /// `Some(k)`: at most k non-zero entries per vector ("coupled"); `None`: the full tensor
    /// product.
    pub max_nonzero: Option<u32>,
    /// Order of the features.
    pub enumeration: Enumeration,
    /// Form of the learning-rate divisor ν.
    pub nu: NuForm,
}

impl FourierSpec {
    /// Checks the definition: matching non-empty `low`/`range`, finite `low`, finite non-zero
    /// `range`, `used` strictly increasing and inside the input, `order ≥ 1`, `max_nonzero ≥ 1`
    /// and at most [`MAX_FEATURES`] features.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.validate_bounds()?;
        self.validate_used()?;
        if self.order == 0 {
            return Err(ParamError::new("fourier.order", "must be at least 1"));
        }
        if self.max_nonzero == Some(0) {
            return Err(ParamError::new("fourier.max_nonzero", "must be at least 1 (or absent for the full basis)"));
        }
        match self.feature_count() {
            Some(n) if n <= MAX_FEATURES as u128 => Ok(()),
            _ => {
                Err(ParamError::new("fourier.order", format!("the basis would have more than {MAX_FEATURES} features")))
            }
        }
    }

    fn validate_bounds(&self) -> Result<(), ParamError> {
        if self.low.is_empty() {
            return Err(ParamError::new("fourier.low", "needs at least one input variable"));
        }
        if self.range.len() != self.low.len() {
            return Err(ParamError::new(
                "fourier.range",
                format!("has {} entries but `low` has {}", self.range.len(), self.low.len()),
            ));
        }
        if let Some(i) = self.low.iter().position(|l| !l.is_finite()) {
            return Err(ParamError::new("fourier.low", format!("entry {i} is not finite")));
        }
        if let Some(i) = self.range.iter().position(|r| !r.is_finite() || *r == 0.0) {
            return Err(ParamError::new("fourier.range", format!("entry {i} must be finite and non-zero")));
        }
        Ok(())
    }

    fn validate_used(&self) -> Result<(), ParamError> {
        if self.used.is_empty() {
            return Err(ParamError::new("fourier.used", "needs at least one variable"));
        }
        if self.used.windows(2).any(|w| w[0] >= w[1]) {
            return Err(ParamError::new("fourier.used", "must be strictly increasing"));
        }
        match self.used.last() {
            Some(&v) if v >= self.low.len() => Err(ParamError::new(
                "fourier.used",
                format!("variable {v} is outside the {} input variables", self.low.len()),
            )),
            _ => Ok(()),
        }
    }

    /// `Σ_{m ≤ k} C(d, m)·order^m` for d used variables, `None` on overflow.
    fn feature_count(&self) -> Option<u128> {
        let d = self.used.len() as u128;
        let k = self.nonzero_limit() as u128;
        let order = u128::from(self.order);
        let (mut total, mut binomial, mut power) = (1u128, 1u128, 1u128);
        for m in 1..=k {
            binomial = binomial.checked_mul(d - m + 1)? / m;
            power = power.checked_mul(order)?;
            total = total.checked_add(binomial.checked_mul(power)?)?;
        }
        Some(total)
    }

    /// The effective limit on non-zero entries: `max_nonzero` capped at the number of used
    /// variables.
    fn nonzero_limit(&self) -> usize {
        let d = self.used.len();
        self.max_nonzero.map_or(d, |k| d.min(k as usize))
    }
}

/// A validated Fourier basis with its coefficient vectors, ν and evaluation scratch.
#[derive(Debug, Clone)]
pub struct FourierBasis {
    spec: FourierSpec,
    /// Feature i ≥ 1 is feature `parent[i]`'s vector plus the non-zero `last[i]`, its last one;
    /// `parent[0]` is unused.
    parent: Vec<u32>,
    /// The last non-zero entry `j` of used slot `u` of feature i, as the table index
    /// `u·order + j − 1`; `last[0]` is unused.
    last: Vec<u32>,
    /// The features 1.. cut into runs of siblings: consecutive features with one parent whose
    /// last entries are consecutive table indices, so that a run is one contiguous pass.
    runs: Vec<Run>,
    nu: Vec<f64>,
    /// Scratch: `sin(π j·s̃)` per feature (the imaginary parts; φ holds the real parts).
    sin_phi: Vec<f64>,
    /// Scratch: `cos(π j s̃_u)` at the table index of `(u, j)`.
    cos_table: Vec<f64>,
    /// Scratch: `sin(π j s̃_u)` at the table index of `(u, j)`.
    sin_table: Vec<f64>,
}

impl FourierBasis {
    /// Validates `spec` and enumerates its coefficient vectors.
    pub fn new(spec: FourierSpec) -> Result<Self, ParamError> {
        spec.validate()?;
        let (parent, last) = enumerate(&spec);
        let table_len = spec.used.len() * spec.order as usize;
        let mut basis = Self {
            spec,
            sin_phi: vec![0.0; parent.len()],
            runs: sibling_runs(&parent, &last),
            parent,
            last,
            nu: Vec::new(),
            cos_table: vec![0.0; table_len],
            sin_table: vec![0.0; table_len],
        };
        basis.nu = (0..basis.len()).map(|i| basis.compute_nu(i)).collect();
        Ok(basis)
    }

    /// The definition this basis was built from.
    pub fn spec(&self) -> &FourierSpec {
        &self.spec
    }

    /// The number of features n = |φ|.
    pub fn len(&self) -> usize {
        self.parent.len()
    }

    /// Always false: a basis holds at least the constant feature.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The number of input variables; evaluation reads `s[..input_dim]`.
    pub fn input_dim(&self) -> usize {
        self.spec.low.len()
    }

    /// Feature i's integer coefficient vector j over all input variables.
    pub fn coefficient(&self, i: usize) -> Vec<u32> {
        let mut j = vec![0; self.input_dim()];
        for t in self.terms(i) {
            let (slot, value) = self.split(t);
            j[self.spec.used[slot]] = value;
        }
        j
    }

    /// The per-feature learning-rate divisors ν (§3.3), in feature order.
    pub fn nu(&self) -> &[f64] {
        &self.nu
    }

    /// The normalised input `s̃_i = (s_i − low_i) / range_i` of every input variable.
    ///
    /// Panics if `s` or `out` is shorter than `input_dim`.
    pub fn normalise(&self, s: &[f64], out: &mut [f64]) {
        for (i, o) in out[..self.input_dim()].iter_mut().enumerate() {
            *o = self.scaled(s, i);
        }
    }

    /// Fast φ(s): per used variable a table of `cos(π j s̃_i)`, `sin(π j s̃_i)`, j = 1..=order,
    /// and per feature the angle-addition identity `cos(α + β) = cos α cos β − sin α sin β` (with
    /// its sine companion) applied to its parent's angle α and its last entry's angle β: for ≤ 2
    /// non-zeros that is the identity on two tabulated angles, in general a product of complex
    /// numbers.
    ///
    /// Siblings (one parent, consecutive last entries) are computed in one pass over a
    /// contiguous stretch of the tables, which vectorises; each feature's arithmetic is the same
    /// as feature by feature.
    ///
    /// Allocates nothing. Panics only if `s.len() < input_dim` or `out.len() != len()`.
    pub fn eval(&mut self, s: &[f64], out: &mut [f64]) {
        self.check_lengths(s, out);
        self.fill_tables(s);
        let sin_phi = &mut self.sin_phi[..];
        let (cos_table, sin_table) = (&self.cos_table[..], &self.sin_table[..]);
        (out[0], sin_phi[0]) = (1.0, 0.0);
        rotate_runs(&self.runs, cos_table, sin_table, out, sin_phi);
    }

    /// The textbook `cos(Σ_i (π j_i) s̃_i)` per feature (reference for tests; ORIG's form).
    ///
    /// Allocates nothing. Panics only if `s.len() < input_dim` or `out.len() != len()`.
    pub fn eval_direct(&self, s: &[f64], out: &mut [f64]) {
        self.check_lengths(s, out);
        for (i, o) in out.iter_mut().enumerate() {
            let angle = self.terms(i).fold(0.0, |acc, t| {
                let (slot, j) = self.split(t);
                acc + PI * f64::from(j) * self.scaled(s, self.spec.used[slot])
            });
            *o = libm::cos(angle);
        }
    }

    fn check_lengths(&self, s: &[f64], out: &[f64]) {
        assert!(s.len() >= self.input_dim(), "state of length {} < input_dim {}", s.len(), self.input_dim());
        assert_eq!(out.len(), self.len(), "feature buffer length");
    }

    fn fill_tables(&mut self, s: &[f64]) {
        let order = self.spec.order as usize;
        for (slot, &var) in self.spec.used.iter().enumerate() {
            let x = self.scaled(s, var);
            let range = slot * order..(slot + 1) * order;
            let cells = self.cos_table[range.clone()].iter_mut().zip(&mut self.sin_table[range]);
            for (j, (c, sn)) in (1..).zip(cells) {
                (*sn, *c) = libm::sincos(PI * f64::from(j) * x);
            }
        }
    }

    fn scaled(&self, s: &[f64], var: usize) -> f64 {
        (s[var] - self.spec.low[var]) / self.spec.range[var]
    }

    /// Feature i's non-zero entries as table indices, last first.
    fn terms(&self, mut i: usize) -> impl Iterator<Item = u32> + '_ {
        std::iter::from_fn(move || {
            (i != 0).then(|| {
                let t = self.last[i];
                i = self.parent[i] as usize;
                t
            })
        })
    }

    /// A table index as (used slot, j).
    fn split(&self, t: u32) -> (usize, u32) {
        (t as usize / self.spec.order as usize, t % self.spec.order + 1)
    }

    fn compute_nu(&self, i: usize) -> f64 {
        if i == 0 {
            return 1.0;
        }
        let js = self.terms(i).map(|t| self.split(t).1);
        match self.spec.nu {
            NuForm::PiNorm => js.map(|j| square(PI * f64::from(j))).sum::<f64>().sqrt(),
            NuForm::Norm => js.map(|j| square(f64::from(j))).sum::<f64>().sqrt(),
            NuForm::NormF32 => f64::from(js.map(|j| (j as f32) * (j as f32)).sum::<f32>().sqrt()),
        }
    }
}

fn square(x: f64) -> f64 {
    x * x
}

/// φ and its sine companion for every run of siblings, in run order (each run's parent comes
/// earlier). Compiled also for AVX2 and AVX-512 and chosen at run time: the operations are
/// elementwise and never fused, so every clone gives the same bits.
#[multiversion::multiversion(targets("x86_64+avx512f", "x86_64+avx2"))]
fn rotate_runs(runs: &[Run], cos_table: &[f64], sin_table: &[f64], out: &mut [f64], sin_phi: &mut [f64]) {
    for run in runs {
        let (p, first, t, len) = (run.parent as usize, run.first as usize, run.table as usize, run.len as usize);
        let parent = (out[p], sin_phi[p]);
        let (c, sn) = (&cos_table[t..t + len], &sin_table[t..t + len]);
        let (o, si) = (&mut out[first..first + len], &mut sin_phi[first..first + len]);
        // The usual lengths (a whole table of order 1–8) with the length known to the compiler,
        // which unrolls them (11 % fewer instructions in a Goal Q-PAMDP run than one loop).
        match len {
            1 => rotate_fixed::<1>(parent, c, sn, o, si),
            2 => rotate_fixed::<2>(parent, c, sn, o, si),
            3 => rotate_fixed::<3>(parent, c, sn, o, si),
            4 => rotate_fixed::<4>(parent, c, sn, o, si),
            5 => rotate_fixed::<5>(parent, c, sn, o, si),
            6 => rotate_fixed::<6>(parent, c, sn, o, si),
            7 => rotate_fixed::<7>(parent, c, sn, o, si),
            8 => rotate_fixed::<8>(parent, c, sn, o, si),
            _ => rotate(parent, c, sn, o, si),
        }
    }
}

/// `e^{iα}·e^{iβ_k}` for the parent's `(cos α, sin α)` and the tabulated `(cos β_k, sin β_k)`:
/// `o_k = cos α cos β_k − sin α sin β_k`, `si_k = cos α sin β_k + sin α cos β_k`.
#[inline(always)]
fn rotate((re, im): (f64, f64), c: &[f64], sn: &[f64], o: &mut [f64], si: &mut [f64]) {
    for k in 0..o.len() {
        o[k] = re * c[k] - im * sn[k];
        si[k] = re * sn[k] + im * c[k];
    }
}

/// [`rotate`] with the run's length `L` known to the compiler.
#[inline(always)]
fn rotate_fixed<const L: usize>(parent: (f64, f64), c: &[f64], sn: &[f64], o: &mut [f64], si: &mut [f64]) {
    let fixed = "a run's tables and features have its length";
    let (c, sn): (&[f64; L], &[f64; L]) = (c.try_into().expect(fixed), sn.try_into().expect(fixed));
    let (o, si): (&mut [f64; L], &mut [f64; L]) = (o.try_into().expect(fixed), si.try_into().expect(fixed));
    rotate(parent, c, sn, o, si);
}

/// A stretch of sibling features `first..first + len`: each is feature `parent`'s vector plus
/// the table entry `table + k` for the k-th of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Run {
    parent: u32,
    first: u32,
    table: u32,
    len: u32,
}

/// The features 1.. as maximal runs of siblings (see [`Run`]).
fn sibling_runs(parent: &[u32], last: &[u32]) -> Vec<Run> {
    let mut runs: Vec<Run> = Vec::new();
    for i in 1..parent.len() as u32 {
        let (p, t) = (parent[i as usize], last[i as usize]);
        match runs.last_mut() {
            Some(run) if run.parent == p && run.first + run.len == i && run.table + run.len == t => run.len += 1,
            _ => runs.push(Run { parent: p, first: i, table: t, len: 1 }),
        }
    }
    runs
}

/// The coefficient vectors of a valid spec in lexicographic order, as `(parent, last)` (see
/// [`FourierBasis`]).
fn enumerate(spec: &FourierSpec) -> (Vec<u32>, Vec<u32>) {
    let (d, order, limit) = (spec.used.len(), spec.order, spec.nonzero_limit());
    let (mut parent, mut last) = (Vec::new(), Vec::new());
    let mut current: Vec<(usize, u32)> = Vec::with_capacity(limit);
    // prefix[m] is the feature index of the vector current[..m].
    let mut prefix: Vec<u32> = Vec::with_capacity(limit + 1);
    loop {
        let index = parent.len() as u32;
        let m = current.len();
        match current.last() {
            None => (parent.push(0), last.push(0)),
            Some(&(slot, j)) => (parent.push(prefix[m - 1]), last.push(slot as u32 * order + j - 1)),
        };
        prefix.truncate(m);
        prefix.push(index);
        if !advance(&mut current, d, order, limit) {
            return (parent, last);
        }
    }
}

/// Steps the sparse vector `current` (its `(slot, j)` non-zeros, slots increasing) to its
/// lexicographic successor among the vectors over `d` slots with entries in `0..=order` and at
/// most `limit` non-zeros; false when it is the last.
fn advance(current: &mut Vec<(usize, u32)>, d: usize, order: u32, limit: usize) -> bool {
    if current.len() < limit && current.last().is_none_or(|&(slot, _)| slot + 1 < d) {
        current.push((d - 1, 1));
        return true;
    }
    while let Some((slot, j)) = current.pop() {
        if j < order {
            current.push((slot, j + 1));
            return true;
        }
        let first_free = current.last().map_or(0, |&(s, _)| s + 1);
        if slot > first_free {
            current.push((slot - 1, 1));
            return true;
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(max_nonzero: Option<u32>, enumeration: Enumeration) -> FourierSpec {
        FourierSpec {
            low: vec![-1.0, 0.0],
            range: vec![4.0, 2.0],
            used: vec![0, 1],
            order: 2,
            max_nonzero,
            enumeration,
            nu: NuForm::Norm,
        }
    }

    fn coefficients(basis: &FourierBasis) -> Vec<Vec<u32>> {
        (0..basis.len()).map(|i| basis.coefficient(i)).collect()
    }

    fn assert_close(got: &[f64], want: &[f64], tol: f64) {
        assert_eq!(got.len(), want.len());
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            assert!((g - w).abs() <= tol, "entry {i}: {g} vs {w}");
        }
    }

    /// s = (0, 1.5) scales to s̃ = (0.25, 0.75): πs̃ = (π/4, 3π/4).
    const S: [f64; 2] = [0.0, 1.5];

    fn tiny_expected(max_nonzero: Option<u32>) -> (Vec<Vec<u32>>, Vec<f64>) {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        // cos(π(j0/4 + 3 j1/4)) for every (j0, j1) in lexicographic order.
        let all = [
            ([0, 0], 1.0),
            ([0, 1], -h),
            ([0, 2], 0.0),
            ([1, 0], h),
            ([1, 1], -1.0),
            ([1, 2], h),
            ([2, 0], 0.0),
            ([2, 1], -h),
            ([2, 2], 1.0),
        ];
        let limit = max_nonzero.map_or(2, |k| k as usize);
        all.iter().filter(|(j, _)| j.iter().filter(|&&x| x > 0).count() <= limit).map(|(j, v)| (j.to_vec(), *v)).unzip()
    }

    /// φ feature by feature from its parent, the order of the identity before sibling runs.
    fn eval_by_feature(basis: &mut FourierBasis, s: &[f64]) -> Vec<f64> {
        basis.fill_tables(s);
        let n = basis.len();
        let (mut phi, mut sin_phi) = (vec![1.0; n], vec![0.0; n]);
        for i in 1..n {
            let (p, t) = (basis.parent[i] as usize, basis.last[i] as usize);
            let (c, sn) = (basis.cos_table[t], basis.sin_table[t]);
            phi[i] = phi[p] * c - sin_phi[p] * sn;
            sin_phi[i] = phi[p] * sn + sin_phi[p] * c;
        }
        phi
    }

    #[test]
    fn sibling_runs_keep_the_bits_of_the_feature_by_feature_identity() {
        // Shapes of the presets (Goal: 14 variables, order 6, two non-zeros; Platform: 4, order
        // 5, full) and a deep coupled one; states inside and outside the bounds.
        let shapes = [(14, 6, Some(2)), (4, 5, None), (5, 3, Some(3)), (1, 7, None)];
        for (d, order, max_nonzero) in shapes {
            let spec = FourierSpec {
                low: vec![-1.0; d],
                range: vec![2.0; d],
                used: (0..d).collect(),
                order,
                max_nonzero,
                enumeration: Enumeration::Lexicographic,
                nu: NuForm::Norm,
            };
            let mut basis = FourierBasis::new(spec).unwrap();
            assert!(basis.runs.len() < basis.len(), "siblings are grouped");
            let mut phi = vec![f64::NAN; basis.len()];
            for k in 0..200 {
                let s: Vec<f64> = (0..d).map(|i| ((k * 7 + i * 13) as f64 * 0.618).sin() * 1.3).collect();
                basis.eval(&s, &mut phi);
                let want = eval_by_feature(&mut basis, &s);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&phi), bits(&want), "d = {d}, order = {order}, state {k}");
            }
        }
    }

    #[test]
    fn tiny_basis_hand_computed() {
        for enumeration in [Enumeration::DepthFirst, Enumeration::Lexicographic] {
            for max_nonzero in [Some(1), Some(2), None] {
                let mut basis = FourierBasis::new(spec(max_nonzero, enumeration)).unwrap();
                let (want_j, want_phi) = tiny_expected(max_nonzero);
                assert_eq!(coefficients(&basis), want_j, "{max_nonzero:?} {enumeration:?}");
                let mut phi = vec![f64::NAN; basis.len()];
                basis.eval(&S, &mut phi);
                assert_close(&phi, &want_phi, 1e-15);
                basis.eval_direct(&S, &mut phi);
                assert_close(&phi, &want_phi, 1e-15);
            }
        }
    }

    #[test]
    fn coupled_sizes_and_explicit_order() {
        let basis = FourierBasis::new(spec(Some(1), Enumeration::DepthFirst)).unwrap();
        assert_eq!(coefficients(&basis), vec![vec![0, 0], vec![0, 1], vec![0, 2], vec![1, 0], vec![2, 0]]);
        assert_eq!(FourierBasis::new(spec(Some(2), Enumeration::DepthFirst)).unwrap().len(), 9);
        assert_eq!(FourierBasis::new(spec(Some(5), Enumeration::DepthFirst)).unwrap().len(), 9);
    }

    #[test]
    fn unused_variables_stay_zero() {
        let spec = FourierSpec {
            low: vec![0.0; 3],
            range: vec![1.0; 3],
            used: vec![1],
            ..spec(None, Enumeration::DepthFirst)
        };
        let mut basis = FourierBasis::new(spec).unwrap();
        assert_eq!(coefficients(&basis), vec![vec![0, 0, 0], vec![0, 1, 0], vec![0, 2, 0]]);
        let mut phi = [0.0; 3];
        basis.eval(&[7.0, 0.5, f64::NAN], &mut phi);
        assert_close(&phi, &[1.0, 0.0, -1.0], 1e-15);
    }

    /// Brute force: all vectors of {0..=order}^d with ≤ k non-zeros, in lexicographic order.
    fn brute_force(d: usize, order: u32, k: usize) -> Vec<Vec<u32>> {
        let mut out = Vec::new();
        let mut v = vec![0u32; d];
        loop {
            if v.iter().filter(|&&x| x > 0).count() <= k {
                out.push(v.clone());
            }
            let Some(p) = (0..d).rev().find(|&p| v[p] < order) else { return out };
            v[p] += 1;
            v[p + 1..].fill(0);
        }
    }

    #[test]
    fn enumeration_is_lexicographic_filter() {
        for (d, order, k) in [(1, 3, 1), (3, 2, 1), (3, 2, 2), (4, 3, 2), (4, 2, 3), (5, 1, 5), (3, 3, 3)] {
            let spec = FourierSpec {
                low: vec![0.0; d],
                range: vec![1.0; d],
                used: (0..d).collect(),
                order,
                max_nonzero: Some(k as u32),
                enumeration: Enumeration::DepthFirst,
                nu: NuForm::Norm,
            };
            let basis = FourierBasis::new(spec).unwrap();
            assert_eq!(coefficients(&basis), brute_force(d, order, k), "d {d} order {order} k {k}");
        }
    }

    #[test]
    fn nu_forms() {
        let mut s = spec(None, Enumeration::Lexicographic);
        let norms = [1.0, 1.0, 2.0, 1.0, 2f64.sqrt(), 5f64.sqrt(), 2.0, 5f64.sqrt(), 8f64.sqrt()];
        assert_eq!(FourierBasis::new(s.clone()).unwrap().nu(), norms);
        s.nu = NuForm::PiNorm;
        let nu = FourierBasis::new(s.clone()).unwrap().nu().to_vec();
        assert_eq!(nu[0], 1.0);
        assert_close(&nu[1..], &norms[1..].iter().map(|n| PI * n).collect::<Vec<_>>(), 1e-14);
        assert_eq!(nu[4], (2.0 * PI * PI).sqrt());
        s.nu = NuForm::NormF32;
        let nu = FourierBasis::new(s).unwrap().nu().to_vec();
        assert_eq!(nu[4], 1.4142135381698608);
        assert_eq!(nu[0], 1.0);
        assert_eq!(nu[2], 2.0);
    }

    #[test]
    fn normalise_is_not_clipped() {
        let basis = FourierBasis::new(spec(None, Enumeration::DepthFirst)).unwrap();
        let mut out = [0.0; 2];
        basis.normalise(&[7.0, -1.0], &mut out);
        assert_eq!(out, [2.0, -0.5]);
    }

    fn field_of(change: impl FnOnce(&mut FourierSpec)) -> String {
        let mut s = spec(Some(2), Enumeration::DepthFirst);
        change(&mut s);
        FourierBasis::new(s).unwrap_err().field
    }

    #[test]
    fn invalid_specs_name_their_field() {
        assert_eq!(field_of(|s| s.low.clear()), "fourier.low");
        assert_eq!(field_of(|s| s.low[1] = f64::INFINITY), "fourier.low");
        assert_eq!(field_of(|s| s.range.push(1.0)), "fourier.range");
        assert_eq!(field_of(|s| s.range[0] = 0.0), "fourier.range");
        assert_eq!(field_of(|s| s.range[1] = f64::NAN), "fourier.range");
        assert_eq!(field_of(|s| s.used.clear()), "fourier.used");
        assert_eq!(field_of(|s| s.used = vec![1, 0]), "fourier.used");
        assert_eq!(field_of(|s| s.used = vec![1, 1]), "fourier.used");
        assert_eq!(field_of(|s| s.used = vec![0, 2]), "fourier.used");
        assert_eq!(field_of(|s| s.order = 0), "fourier.order");
        assert_eq!(field_of(|s| s.max_nonzero = Some(0)), "fourier.max_nonzero");
        let huge = |s: &mut FourierSpec| {
            *s = FourierSpec { low: vec![0.0; 40], range: vec![1.0; 40], used: (0..40).collect(), ..s.clone() };
            s.max_nonzero = None;
        };
        assert_eq!(field_of(huge), "fourier.order");
        assert_eq!(field_of(|s| s.order = u32::MAX), "fourier.order");
    }

    #[test]
    fn size_limit_is_inclusive() {
        // 1 + 999_999 features with one used variable of order 999_999.
        let s = FourierSpec { used: vec![0], order: 999_999, ..spec(Some(1), Enumeration::DepthFirst) };
        assert_eq!(FourierBasis::new(s.clone()).unwrap().len(), MAX_FEATURES);
        assert!(FourierBasis::new(FourierSpec { order: 1_000_000, ..s }).is_err());
    }

    #[test]
    fn serde_names_are_kebab_case() {
        let text = serde_json::to_string(&FourierSpec { nu: NuForm::NormF32, ..spec(None, Enumeration::DepthFirst) });
        assert!(text.unwrap().contains(r#""max_nonzero":null,"enumeration":"depth-first","nu":"norm-f32""#));
        let nus: Vec<NuForm> = serde_json::from_str(r#"["pi-norm", "norm", "norm-f32"]"#).unwrap();
        assert_eq!(nus, [NuForm::PiNorm, NuForm::Norm, NuForm::NormF32]);
        let e: Enumeration = serde_json::from_str(r#""lexicographic""#).unwrap();
        assert_eq!(e, Enumeration::Lexicographic);
        let unknown = r#"{"low":[0],"range":[1],"used":[0],"order":1,"max_nonzero":1,"enumeration":"depth-first","nu":"norm","x":1}"#;
        assert!(serde_json::from_str::<FourierSpec>(unknown).is_err());
    }
}
