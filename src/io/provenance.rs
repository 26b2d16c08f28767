//! What produced an output: toolkit version, git commit (recorded at build time, `-dirty` when
//! the tree had uncommitted changes), the SHA-256 of the complete run configuration (scenario,
//! plant, scheme, model parameters), and the random seed, if any.

use serde::Serialize;
use sha2::{Digest, Sha256};

/// Provenance block of `summary.json` and reports.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Provenance {
    /// Crate version.
    pub version: &'static str,
    /// Git commit at build time.
    pub git: &'static str,
    /// SHA-256 (hex) of the canonical JSON of the configuration.
    pub config_sha256: String,
    /// Seed of the uncertainty draw, if random.
    pub seed: Option<u64>,
    /// The command line that produced the output.
    pub command: String,
}

/// Git description baked in by `build.rs`.
pub const GIT: &str = env!("FTAUV_GIT");

impl Provenance {
    /// The line a markdown report ends with: ``ftauv V (git G), config H, command `C`.``
    pub fn footer(&self) -> String {
        format!("ftauv {} (git {}), config {}, command `{}`.", self.version, self.git, self.config_sha256, self.command)
    }

    /// For a configuration value (serialised to JSON, then hashed).
    pub fn new<T: Serialize>(config: &T, seed: Option<u64>) -> Self {
        let json = serde_json::to_vec(config).expect("configurations serialise");
        Provenance {
            version: env!("CARGO_PKG_VERSION"),
            git: GIT,
            config_sha256: sha256_hex(&json),
            seed,
            command: command_line(),
        }
    }
}

/// The command line of this process, as one string.
pub fn command_line() -> String {
    std::env::args_os().map(|a| a.to_string_lossy().into_owned()).collect::<Vec<_>>().join(" ")
}

/// Hex SHA-256 of bytes.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}
