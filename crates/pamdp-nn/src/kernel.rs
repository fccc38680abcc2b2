//! The kernel path: which instructions the products run on, chosen explicitly and recorded.
//!
//! Every product of this crate accumulates in a fixed order with fused multiply-adds
//! (`f32::mul_add`, one rounding per step, IEEE 754 `fusedMultiplyAdd`), so its bits are fixed by
//! the shapes alone. The path only decides how fast that is computed:
//!
//! * [`KernelPath::Avx512`]: the loops compiled with AVX-512 (F, BW, CD, DQ, VL: x86-64-v4, Intel
//!   since Skylake-SP, AMD since Zen 4), sixteen lanes per instruction;
//! * [`KernelPath::Avx2Fma`]: the loops compiled with AVX2 and FMA enabled (x86-64 CPUs since
//!   2013–2015), eight lanes per instruction and hardware fused multiply-adds;
//! * [`KernelPath::Portable`]: the loops compiled for the build's baseline target. On AArch64 that
//!   is fast (every AArch64 core has NEON and FMA); on an x86-64 baseline build each fused
//!   multiply-add is the C library's exact software `fmaf`, correct but many times slower.
//!
//! Both paths give identical bits on every CPU (tested): the path is recorded with results for
//! information, never needed to reproduce them.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The instruction path of the products, as chosen by the user or [`KernelPath::best`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum KernelPath {
    /// AVX-512, x86-64-v4 (x86-64 only).
    #[serde(rename = "avx512")]
    Avx512,
    /// AVX2 with FMA (x86-64 only).
    #[serde(rename = "avx2-fma")]
    Avx2Fma,
    /// The build's baseline instructions.
    #[serde(rename = "portable")]
    Portable,
}

impl KernelPath {
    /// Every path, the preferred first.
    pub const ALL: [KernelPath; 3] = [KernelPath::Avx512, KernelPath::Avx2Fma, KernelPath::Portable];

    /// The path's name: `avx512`, `avx2-fma` or `portable`.
    pub fn as_str(self) -> &'static str {
        match self {
            KernelPath::Avx512 => "avx512",
            KernelPath::Avx2Fma => "avx2-fma",
            KernelPath::Portable => "portable",
        }
    }

    /// Whether this CPU can run the path.
    pub fn is_available(self) -> bool {
        Token::of(self).is_some()
    }

    /// The fastest path this CPU runs: the first of [`KernelPath::ALL`] it can run.
    pub fn best() -> KernelPath {
        KernelPath::ALL.into_iter().find(|p| p.is_available()).unwrap_or(KernelPath::Portable)
    }
}

impl fmt::Display for KernelPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A kernel path that is unknown or that this CPU cannot run.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum KernelError {
    /// The name is not a path.
    #[error("unknown kernel path '{0}': expected avx512, avx2-fma or portable")]
    Unknown(String),
    /// The CPU lacks the path's instructions.
    #[error("this CPU cannot run the {0} kernel path (use portable)")]
    Unavailable(KernelPath),
}

impl FromStr for KernelPath {
    type Err = KernelError;
    fn from_str(name: &str) -> Result<Self, KernelError> {
        KernelPath::ALL.into_iter().find(|p| p.as_str() == name).ok_or_else(|| KernelError::Unknown(name.to_owned()))
    }
}

/// The instruction set a path runs on, once checked on this CPU.
#[derive(Debug, Clone, Copy)]
enum Token {
    #[cfg(target_arch = "x86_64")]
    Avx512(pulp::x86::V4),
    #[cfg(target_arch = "x86_64")]
    Avx2(pulp::x86::V3),
    Portable,
}

impl Token {
    fn of(path: KernelPath) -> Option<Token> {
        match path {
            #[cfg(target_arch = "x86_64")]
            KernelPath::Avx512 => pulp::x86::V4::try_new().map(Token::Avx512),
            #[cfg(target_arch = "x86_64")]
            KernelPath::Avx2Fma => pulp::x86::V3::try_new().map(Token::Avx2),
            #[cfg(not(target_arch = "x86_64"))]
            KernelPath::Avx512 | KernelPath::Avx2Fma => None,
            KernelPath::Portable => Some(Token::Portable),
        }
    }
}

/// A checked kernel path, ready to run loops: a copyable token.
#[derive(Debug, Clone, Copy)]
pub struct Kernel {
    path: KernelPath,
    token: Token,
}

impl Kernel {
    /// The kernel for `path`; fails if this CPU cannot run it.
    pub fn new(path: KernelPath) -> Result<Kernel, KernelError> {
        Token::of(path).map(|token| Kernel { path, token }).ok_or(KernelError::Unavailable(path))
    }

    /// A kernel for every path this CPU runs, in the order of [`KernelPath::ALL`].
    pub fn available() -> impl Iterator<Item = Kernel> {
        KernelPath::ALL.into_iter().filter_map(|p| Kernel::new(p).ok())
    }

    /// The kernel of [`KernelPath::best`].
    pub fn best() -> Kernel {
        Kernel::new(KernelPath::best()).unwrap_or(Kernel { path: KernelPath::Portable, token: Token::Portable })
    }

    /// The path this kernel runs.
    pub fn path(&self) -> KernelPath {
        self.path
    }

    /// Runs `f` with the path's instructions enabled. `f` and everything it calls must be inlined
    /// (the helpers of [`crate::ops`] are) for the instructions to apply; the result never depends
    /// on whether they were.
    #[inline(always)]
    pub fn run<R>(&self, f: impl FnOnce() -> R) -> R {
        match self.token {
            #[cfg(target_arch = "x86_64")]
            Token::Avx512(token) => token.vectorize(f),
            #[cfg(target_arch = "x86_64")]
            Token::Avx2(token) => token.vectorize(f),
            Token::Portable => f(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_parse_from_their_names() {
        for p in KernelPath::ALL {
            assert_eq!(p.as_str().parse::<KernelPath>(), Ok(p));
        }
        assert_eq!("avx-512".parse::<KernelPath>(), Err(KernelError::Unknown("avx-512".into())));
    }

    #[test]
    fn the_portable_path_always_runs_and_best_is_available() {
        assert_eq!(Kernel::new(KernelPath::Portable).unwrap().path(), KernelPath::Portable);
        assert!(KernelPath::best().is_available());
        assert_eq!(Kernel::best().path(), KernelPath::best());
        assert_eq!(Kernel::best().run(|| 2 + 2), 4);
    }
}
