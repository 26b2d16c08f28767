//! The lowest layer: the algebra and numerics everything else is written in.

pub mod choice;
pub mod math;
pub mod power;
pub mod real;
pub mod simd;
pub mod rng;
pub mod state;
pub mod wrench;
pub mod frames;
pub mod integrate;
