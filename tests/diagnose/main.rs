//! `diagnose` on synthetic campaigns with hidden effects.

mod hidden_effects;
mod out_of_catalog;
mod step;
