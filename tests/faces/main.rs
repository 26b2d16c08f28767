//! The faces and the house rules: the command line, hostile inputs, output directories, HTML reports, rendering and the live view, the docs, the layers of the code, the builds CI shares.
//!
//! One test binary for the layer (each file a module, as it was a binary of its own): the crate
//! is linked once for them all.

mod cli;
mod hostile;
mod outputs;
mod html;
mod render;
mod view;
mod docs;
mod layers;
mod choices;
mod builds;
