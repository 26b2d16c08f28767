//! Schemes by name: the registry every run looks its scheme up in.
//!
//! A scheme is registered with one call, [`register`], naming it and giving the constructor
//! that builds it from the scenario (its gains) and the nominal vehicle; it is then run by name
//! like the built-in ones (`RunSpec::new(plant, "my-scheme", scenario)`). The built-in schemes
//! ([`super::SchemeKind`]) are registered on first use. The closed loop is monomorphised for each
//! registered scheme, so a run by name costs one dynamic call per run, not per step.

use std::sync::{Arc, OnceLock, RwLock};

use serde::{Serialize, Serializer};

use crate::experiment::RunSpec;
use crate::plant::Plant;
use crate::runner::{LoopConfig, Recorder, RunError, run_loop_into};
use crate::scenario::Scenario;
use crate::vehicle::VehicleParams;

use super::{Scheme, SchemeKind};

/// A registered scheme: its name, a one-line description, and how to run it.
pub trait SchemeDef: Send + Sync {
    /// The name runs and outputs use (`ft-output`, ...).
    fn name(&self) -> &str;
    /// One line for listings.
    fn about(&self) -> &str;
    /// Build the scheme for `spec` (its scenario's gains, its nominal vehicle) and run the closed
    /// loop on `plant`, handing every record to `rec` (a [`crate::log::Log`], or the online
    /// metrics of a sweep), up to a failure too.
    fn run(&self, plant: &mut dyn Plant, spec: &RunSpec, cfg: &LoopConfig, rec: &mut dyn Recorder) -> Result<(), RunError>;
    /// Whether it reads a `[scheme.custom.NAME]` table of its own.
    fn reads_table(&self) -> bool {
        false
    }
    /// Parse and validate its gains in `scenario` (before anything runs).
    fn check(&self, _scenario: &Scenario) -> Result<(), SchemeGainsError> {
        Ok(())
    }
}

/// A scheme's own gains table that it cannot use.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("[scheme.custom.{scheme}]: {message}")]
pub struct SchemeGainsError {
    /// The scheme.
    pub scheme: String,
    /// What its parser said.
    pub message: String,
}

/// A scheme that parses a table of its own: `parse` gets `[scheme.custom.NAME]` (or `None` if the
/// scenario has none) and returns its gains or a message naming the field.
struct DefWithGains<P, F> {
    name: String,
    about: String,
    parse: P,
    make: F,
}

impl<G, S, P, F> SchemeDef for DefWithGains<P, F>
where
    S: Scheme + 'static,
    P: Fn(Option<&toml::Table>) -> Result<G, String> + Send + Sync,
    F: Fn(&G, &Scenario, &VehicleParams) -> S + Send + Sync,
{
    fn name(&self) -> &str {
        &self.name
    }

    fn about(&self) -> &str {
        &self.about
    }

    fn reads_table(&self) -> bool {
        true
    }

    fn check(&self, scenario: &Scenario) -> Result<(), SchemeGainsError> {
        self.gains(scenario).map(|_| ())
    }

    fn run(&self, plant: &mut dyn Plant, spec: &RunSpec, cfg: &LoopConfig, rec: &mut dyn Recorder) -> Result<(), RunError> {
        match self.gains(&spec.scenario) {
            Ok(g) => {
                let mut scheme = (self.make)(&g, &spec.scenario, &spec.nominal);
                run_loop_into(plant, &mut scheme, cfg, rec)
            }
            Err(e) => Err(RunError::SchemeGains(Box::new(e))),
        }
    }
}

impl<G, P, F> DefWithGains<P, F>
where
    P: Fn(Option<&toml::Table>) -> Result<G, String>,
{
    fn gains(&self, scenario: &Scenario) -> Result<G, SchemeGainsError> {
        (self.parse)(scenario.scheme.custom.get(&self.name))
            .map_err(|message| SchemeGainsError { scheme: self.name.clone(), message: crate::input::shown(&message) })
    }
}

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
    insert(name, Arc::new(DefWithGains { name: name.into(), about: about.into(), parse, make }))
}

struct Def<F> {
    name: String,
    about: String,
    make: F,
}

impl<S, F> SchemeDef for Def<F>
where
    S: Scheme + 'static,
    F: Fn(&Scenario, &VehicleParams) -> S + Send + Sync,
{
    fn name(&self) -> &str {
        &self.name
    }

    fn about(&self) -> &str {
        &self.about
    }

    fn run(&self, plant: &mut dyn Plant, spec: &RunSpec, cfg: &LoopConfig, rec: &mut dyn Recorder) -> Result<(), RunError> {
        let mut scheme = (self.make)(&spec.scenario, &spec.nominal);
        run_loop_into(plant, &mut scheme, cfg, rec)
    }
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

/// No scheme of that name.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unknown scheme `{}`; registered: {}", crate::input::shown(.0), names().join(", "))]
pub struct UnknownScheme(pub String);

type Registry = RwLock<Vec<Arc<dyn SchemeDef>>>;

fn registry() -> &'static Registry {
    static REGISTRY: OnceLock<Registry> = OnceLock::new();
    REGISTRY.get_or_init(|| RwLock::new(super::builtins()))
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
        return Err(RegistryError::BadName(crate::input::shown(name)));
    }
    let mut r = registry().write().unwrap_or_else(|e| e.into_inner());
    if r.iter().any(|x| x.name() == name) {
        return Err(RegistryError::Taken(name.into()));
    }
    r.push(d);
    Ok(())
}

/// A definition (for the built-in list and [`register`]).
pub(super) fn def<S, F>(name: &str, about: &str, make: F) -> impl SchemeDef + 'static
where
    S: Scheme + 'static,
    F: Fn(&Scenario, &VehicleParams) -> S + Send + Sync + 'static,
{
    Def { name: name.into(), about: about.into(), make }
}

/// The scheme registered as `name`.
pub fn find(name: &str) -> Result<Arc<dyn SchemeDef>, UnknownScheme> {
    let r = registry().read().unwrap_or_else(|e| e.into_inner());
    r.iter().find(|d| d.name() == name).cloned().ok_or_else(|| UnknownScheme(name.into()))
}

/// Every registered name, in registration order (the built-ins first).
pub fn names() -> Vec<String> {
    registry().read().unwrap_or_else(|e| e.into_inner()).iter().map(|d| d.name().to_string()).collect()
}

/// The name of a registered scheme (checked when made from text).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct SchemeName(String);

impl SchemeName {
    /// A registered scheme's name.
    pub fn new(name: &str) -> Result<Self, UnknownScheme> {
        find(name).map(|_| SchemeName(name.into()))
    }

    /// The name.
    pub fn name(&self) -> &str {
        &self.0
    }
}

impl From<SchemeKind> for SchemeName {
    fn from(k: SchemeKind) -> Self {
        SchemeName(k.name().into())
    }
}

impl From<&SchemeName> for SchemeName {
    fn from(n: &SchemeName) -> Self {
        n.clone()
    }
}

impl PartialEq<SchemeKind> for SchemeName {
    fn eq(&self, k: &SchemeKind) -> bool {
        self.0 == k.name()
    }
}

impl std::fmt::Display for SchemeName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// Serialised as its name (as `SchemeKind` was: configuration hashes are unchanged).
impl Serialize for SchemeName {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.0)
    }
}

impl std::str::FromStr for SchemeName {
    type Err = UnknownScheme;
    fn from_str(s: &str) -> Result<Self, UnknownScheme> {
        SchemeName::new(s)
    }
}
