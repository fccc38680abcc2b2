//! The options that name an environment: `--domain`, `--variant` and `--n-actuators`.

use anyhow::{Context, Result};
use pamdp_domains::{Domain, EnvSpec, HARD_MOVE_ACTUATORS, Variant};

/// An environment on the command line.
#[derive(Debug, Clone, clap::Args)]
pub struct EnvArgs {
    /// The domain: goal, platform, moving, sliding, hard-goal, catch-point or hard-move.
    #[arg(long)]
    pub domain: Domain,
    /// The variant of goal and platform: gym-port or original (the later domains have none).
    #[arg(long)]
    pub variant: Option<Variant>,
    /// Hard Move's number of actuators n (2ⁿ actions; default 4).
    #[arg(long, value_name = "N")]
    pub n_actuators: Option<u32>,
}

impl EnvArgs {
    /// The environment the options name, checked: a variant or a number of actuators where the
    /// domain has none is an error naming the option.
    pub fn spec(&self) -> Result<EnvSpec> {
        let mut spec = EnvSpec::new(self.domain, self.variant.unwrap_or_default());
        if self.domain == Domain::HardMove {
            spec.n_actuators = Some(self.n_actuators.unwrap_or(HARD_MOVE_ACTUATORS));
        } else {
            spec.n_actuators = self.n_actuators;
        }
        spec.validate().with_context(|| format!("the environment {}", self.domain))?;
        Ok(spec)
    }
}

/// Every built-in environment in its defaults, in listing order: the paper's two domains in
/// both variants, then the later domains (Hard Move with 4, 6, 8 and 10 actuators, HyAR's).
pub fn every_environment() -> Vec<EnvSpec> {
    let mut specs = Vec::new();
    for domain in Domain::PAPER {
        specs.extend(Variant::ALL.map(|variant| EnvSpec::new(domain, variant)));
    }
    for domain in Domain::ALL.into_iter().filter(|d| !d.has_variants()) {
        if domain == Domain::HardMove {
            specs.extend(
                [4, 6, 8, 10].map(|n| EnvSpec { n_actuators: Some(n), ..EnvSpec::new(domain, Variant::default()) }),
            );
        } else {
            specs.push(EnvSpec::new(domain, Variant::default()));
        }
    }
    specs
}

/// How a listing names the variant of `spec`: the variant of goal and platform, `n=N` for
/// Hard Move, `-` otherwise.
pub fn variant_label(spec: &EnvSpec) -> String {
    match (spec.domain.has_variants(), spec.n_actuators) {
        (true, _) => spec.variant.as_str().to_owned(),
        (false, Some(n)) => format!("n={n}"),
        (false, None) => "-".to_owned(),
    }
}
