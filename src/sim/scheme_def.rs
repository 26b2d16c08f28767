//! A registry entry: a scheme's name, a line about it, and how to build it from a scenario (its
//! gains) and the nominal vehicle. Entries build schemes; the runner runs them
//! ([`crate::sim::runner::Runnable`]); the table of entries is [`crate::sim::registry`].

use crate::gnc::scheme::{Scheme, SchemeGainsError};
use crate::model::vehicle::VehicleParams;
use crate::sim::runner::Runnable;
use crate::sim::scenario::Scenario;

/// A registered scheme: its name, a one-line description, and how to run it.
pub trait SchemeDef: Send + Sync {
    /// The name runs and outputs use (`ft-output`, ...).
    fn name(&self) -> &str;
    /// One line for listings.
    fn about(&self) -> &str;
    /// Build the scheme from `scenario` (its gains) and the nominal vehicle; the runner runs it
    /// ([`Runnable`]). A gains table it cannot use is an error.
    fn build(&self, scenario: &Scenario, nominal: &VehicleParams) -> Result<Box<dyn Runnable>, SchemeGainsError>;
    /// Whether it reads a `[scheme.custom.NAME]` table of its own.
    fn reads_table(&self) -> bool {
        false
    }
    /// Parse and validate its gains in `scenario` (before anything runs).
    fn check(&self, _scenario: &Scenario) -> Result<(), SchemeGainsError> {
        Ok(())
    }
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

    fn build(&self, scenario: &Scenario, nominal: &VehicleParams) -> Result<Box<dyn Runnable>, SchemeGainsError> {
        let g = self.gains(scenario)?;
        Ok(Box::new((self.make)(&g, scenario, nominal)))
    }
}

impl<G, P, F> DefWithGains<P, F>
where
    P: Fn(Option<&toml::Table>) -> Result<G, String>,
{
    fn gains(&self, scenario: &Scenario) -> Result<G, SchemeGainsError> {
        (self.parse)(scenario.scheme.custom.get(&self.name))
            .map_err(|message| SchemeGainsError { scheme: self.name.clone(), message: crate::io::input::shown(&message) })
    }
}

/// An entry with gains of its own: `parse` reads and validates the scenario's
/// `[scheme.custom.NAME]` table (`None` when absent), `make` builds the scheme from them.
pub(crate) fn def_with_gains<G, S, P, F>(name: &str, about: &str, parse: P, make: F) -> impl SchemeDef + 'static
where
    G: 'static,
    S: Scheme + 'static,
    P: Fn(Option<&toml::Table>) -> Result<G, String> + Send + Sync + 'static,
    F: Fn(&G, &Scenario, &VehicleParams) -> S + Send + Sync + 'static,
{
    DefWithGains { name: name.into(), about: about.into(), parse, make }
}

/// An entry without a gains table of its own.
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

    fn build(&self, scenario: &Scenario, nominal: &VehicleParams) -> Result<Box<dyn Runnable>, SchemeGainsError> {
        Ok(Box::new((self.make)(scenario, nominal)))
    }
}

/// An entry that builds its scheme with `make` (the built-in list and [`crate::sim::registry::register`]).
pub fn def<S, F>(name: &str, about: &str, make: F) -> impl SchemeDef + 'static
where
    S: Scheme + 'static,
    F: Fn(&Scenario, &VehicleParams) -> S + Send + Sync + 'static,
{
    Def { name: name.into(), about: about.into(), make }
}

