//! The command line's parser of the library's enumerations chosen by name ([`Choice`]): the
//! library lists each enumeration's variants once, with names and help, and needs no
//! command-line crate.

use ftauv::base::choice::Choice;

/// The parser and the possible values (with their help) of a library enumeration chosen by name
/// ([`Choice`]): `#[arg(long, value_parser = choice::<PlantKind>())]`. The values, their order,
/// their help and the error for a value not among them are clap's own (a `PossibleValuesParser`).
#[derive(Clone)]
pub(crate) struct ChoiceParser<T>(std::marker::PhantomData<T>);

/// The [`ChoiceParser`] of `T`.
pub(crate) fn choice<T: Choice>() -> ChoiceParser<T> {
    ChoiceParser(std::marker::PhantomData)
}

impl<T: Choice> ChoiceParser<T> {
    fn values() -> impl Iterator<Item = clap::builder::PossibleValue> {
        T::CHOICES.iter().map(|(_, name, help)| clap::builder::PossibleValue::new(*name).help(*help))
    }
}

impl<T: Choice> clap::builder::TypedValueParser for ChoiceParser<T> {
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<T, clap::Error> {
        let name = clap::builder::PossibleValuesParser::new(Self::values()).parse_ref(cmd, arg, value)?;
        // the possible values are the CHOICES' names, so a name that passed is one of them
        T::from_name(&name).ok_or_else(|| clap::Error::new(clap::error::ErrorKind::InvalidValue).with_cmd(cmd))
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = clap::builder::PossibleValue> + '_>> {
        Some(Box::new(Self::values()))
    }
}
