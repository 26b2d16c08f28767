//! Schemes by name: the registry every run looks its scheme up in, and the one type that names a
//! scheme ([`SchemeName`]) everywhere: runs, studies, sweeps and Python.
//!
//! A scheme is registered with one call, [`register`], naming it and giving the constructor
//! that builds it from the scenario (its gains) and the nominal vehicle; it is then run by name
//! like the built-in ones (`RunSpec::new(plant, "my-scheme", scenario)`). The built-in schemes
//! ([`crate::sim::builtins`]) are registered on first use.

use std::sync::{Arc, OnceLock, RwLock};

use crate::gnc::scheme::{Scheme, UnknownScheme};
use crate::model::vehicle::VehicleParams;
use crate::sim::scenario::Scenario;
pub use crate::sim::scheme_name::SchemeName;
use crate::sim::scheme_def::{SchemeDef, def, def_with_gains};

/// Register `make` as the scheme `name`, with gains of its own: `parse` reads and validates the
/// scenario's `[scheme.custom.NAME]` table (`None` when absent: it may supply defaults or refuse),
/// and `make` builds the scheme from them. The check runs when a run is specified, so a bad table
/// is a usage error before anything runs.
pub fn register_with_gains<G, S, P, F>(name: &str, about: &str, parse: P, make: F) -> Result<(), RegistryError>
where
    G: 'static,
    S: Scheme + 'static,
    P: Fn(Option<&toml::Table>) -> Result<G, String> + Send + Sync + 'static,
    F: Fn(&G, &Scenario, &VehicleParams) -> S + Send + Sync + 'static,
{
    insert(name, Arc::new(def_with_gains(name, about, parse, make)))
}

/// A registration that cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RegistryError {
    /// The name is taken.
    #[error("a scheme named `{0}` is already registered")]
    Taken(String),
    /// The name cannot name a directory or a CLI value.
    #[error("scheme name `{0}` must be 1 to 64 ASCII lowercase letters, digits or '-', starting with a letter")]
    BadName(String),
}

type Registry = RwLock<Vec<Arc<dyn SchemeDef>>>;

fn registry() -> &'static Registry {
    static REGISTRY: OnceLock<Registry> = OnceLock::new();
    REGISTRY.get_or_init(|| RwLock::new(crate::sim::builtins::all()))
}

/// Register `make` as the scheme `name` (lowercase letters, digits, `-`).
pub fn register<S, F>(name: &str, about: &str, make: F) -> Result<(), RegistryError>
where
    S: Scheme + 'static,
    F: Fn(&Scenario, &VehicleParams) -> S + Send + Sync + 'static,
{
    insert(name, Arc::new(def(name, about, make)))
}

fn insert(name: &str, d: Arc<dyn SchemeDef>) -> Result<(), RegistryError> {
    let ok = !name.is_empty()
        && name.len() <= 64
        && name.starts_with(|c: char| c.is_ascii_lowercase())
        && name.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-');
    if !ok {
        return Err(RegistryError::BadName(crate::io::input::shown(name)));
    }
    let mut r = registry().write().unwrap_or_else(|e| e.into_inner());
    if r.iter().any(|x| x.name() == name) {
        return Err(RegistryError::Taken(name.into()));
    }
    r.push(d);
    Ok(())
}

/// The scheme registered as `name`.
pub fn find(name: &str) -> Result<Arc<dyn SchemeDef>, UnknownScheme> {
    let r = registry().read().unwrap_or_else(|e| e.into_inner());
    r.iter().find(|d| d.name() == name).cloned().ok_or_else(|| UnknownScheme { name: name.into(), registered: r.iter().map(|d| d.name().to_string()).collect() })
}

/// Every registered name, in registration order (the built-ins first).
pub fn names() -> Vec<String> {
    registry().read().unwrap_or_else(|e| e.into_inner()).iter().map(|d| d.name().to_string()).collect()
}

impl SchemeName {
    /// A registered scheme's name.
    pub fn new(name: &str) -> Result<Self, UnknownScheme> {
        find(name).map(|_| SchemeName::owned(name))
    }
}

impl std::str::FromStr for SchemeName {
    type Err = UnknownScheme;
    fn from_str(s: &str) -> Result<Self, UnknownScheme> {
        SchemeName::new(s)
    }
}
