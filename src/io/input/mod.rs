//! Reading what a user hands the toolkit, defensively: files with a size cap and a type check
//! ([`files`]), the files an MJCF model names (`mjcf_files`), TOML documents whose errors name the field (`toml_doc`), fixed-length arrays
//! that reject extra elements ([`arrays`]), and values echoed into error messages cut to a
//! readable length ([`echo`]).

pub mod arrays;
pub mod echo;
pub mod files;
pub(crate) mod mjcf_files;
pub(crate) mod toml_doc;

pub use echo::{num, shown};
pub use files::{InputError, MAX_CSV_BYTES, MAX_CSV_LINE, MAX_MODEL_BYTES, MAX_TOML_BYTES, check_file, read_capped};
pub use toml_doc::TomlError;
pub(crate) use toml_doc::parse_toml;
