//! Which reference implementation a domain reproduces, and the names of the domains.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The reference implementation a domain follows (`docs/domains.md` §3).
///
/// The two agree on the dynamics; they differ in parameter handling, the Platform observation
/// and, for Goal, the initial ball offset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum Variant {
    /// The gym ports `cycraig/gym-goal` and `cycraig/gym-platform`, used by later work
    /// (MP-DQN): parameters clipped to the action space. The default.
    #[default]
    #[serde(rename = "gym-port")]
    GymPort,
    /// The paper author's code `WarwickMasson/aaai-goal` and `aaai-platformer`, with which the
    /// paper's experiments were run.
    #[serde(rename = "original")]
    Original,
}

impl Variant {
    /// Both variants, the default first.
    pub const ALL: [Variant; 2] = [Variant::GymPort, Variant::Original];

    /// The variant's name as written in the golden files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Variant::GymPort => "gym-port",
            Variant::Original => "original",
        }
    }
}

impl fmt::Display for Variant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A domain or variant name that is not known.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown {what} '{name}': expected one of {expected}")]
pub struct UnknownName {
    /// `domain` or `variant`.
    pub what: &'static str,
    /// The name that was given.
    pub name: String,
    /// The accepted names.
    pub expected: &'static str,
}

impl FromStr for Variant {
    type Err = UnknownName;
    fn from_str(name: &str) -> Result<Self, UnknownName> {
        Variant::ALL.into_iter().find(|v| v.as_str() == name).ok_or_else(|| UnknownName {
            what: "variant",
            name: name.to_owned(),
            expected: "gym-port, original",
        })
    }
}

/// The benchmark domains.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Domain {
    /// Robot Soccer Goal (`docs/domains.md` §1).
    Goal,
    /// Platform (`docs/domains.md` §2).
    Platform,
    /// gym-hybrid's `Moving-v0` (`docs/hybrid-domains.md` §1).
    Moving,
    /// gym-hybrid's `Sliding-v0` (`docs/hybrid-domains.md` §1).
    Sliding,
    /// HyAR's Hard Goal (`docs/hybrid-domains.md` §2).
    HardGoal,
    /// HyAR's Catch Point (`docs/hybrid-domains.md` §3).
    CatchPoint,
    /// HyAR's Hard Move with n actuators (`docs/hybrid-domains.md` §3).
    HardMove,
}

impl Domain {
    /// Every domain, the paper's two first.
    pub const ALL: [Domain; 7] = [
        Domain::Goal,
        Domain::Platform,
        Domain::Moving,
        Domain::Sliding,
        Domain::HardGoal,
        Domain::CatchPoint,
        Domain::HardMove,
    ];

    /// The two domains of the Q-PAMDP paper (Masson, Ranchod & Konidaris 2016), which have a
    /// [`Variant`] each.
    pub const PAPER: [Domain; 2] = [Domain::Goal, Domain::Platform];

    /// The domain's name as written in the golden files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Domain::Goal => "goal",
            Domain::Platform => "platform",
            Domain::Moving => "moving",
            Domain::Sliding => "sliding",
            Domain::HardGoal => "hard-goal",
            Domain::CatchPoint => "catch-point",
            Domain::HardMove => "hard-move",
        }
    }

    /// The domain's name in titles and reports: `Goal`, `Platform`, `Moving`, `Sliding`,
    /// `Hard Goal`, `Catch Point`, `Hard Move`.
    pub fn title(self) -> &'static str {
        match self {
            Domain::Goal => "Goal",
            Domain::Platform => "Platform",
            Domain::Moving => "Moving",
            Domain::Sliding => "Sliding",
            Domain::HardGoal => "Hard Goal",
            Domain::CatchPoint => "Catch Point",
            Domain::HardMove => "Hard Move",
        }
    }

    /// Whether the domain is one of the paper's, with two reference variants.
    pub fn has_variants(self) -> bool {
        Domain::PAPER.contains(&self)
    }
}

impl fmt::Display for Domain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Domain {
    type Err = UnknownName;
    fn from_str(name: &str) -> Result<Self, UnknownName> {
        Domain::ALL.into_iter().find(|d| d.as_str() == name).ok_or_else(|| UnknownName {
            what: "domain",
            name: name.to_owned(),
            expected: "goal, platform, moving, sliding, hard-goal, catch-point, hard-move",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for v in Variant::ALL {
            assert_eq!(v.as_str().parse::<Variant>(), Ok(v));
            assert_eq!(serde_json::to_string(&v).unwrap(), format!("\"{v}\""));
        }
        for d in Domain::ALL {
            assert_eq!(d.as_str().parse::<Domain>(), Ok(d));
            assert_eq!(serde_json::to_string(&d).unwrap(), format!("\"{d}\""));
        }
    }

    #[test]
    fn unknown_names_are_named_in_the_error() {
        let err = "soccer".parse::<Domain>().unwrap_err();
        assert_eq!(
            err.to_string(),
            "unknown domain 'soccer': expected one of goal, platform, moving, sliding, hard-goal, catch-point, hard-move"
        );
        let err = "gym".parse::<Variant>().unwrap_err();
        assert_eq!(err.to_string(), "unknown variant 'gym': expected one of gym-port, original");
    }
}
