//! The material core: the transcription's knot continuity, the material file errors, the force
//! law's properties and the independent transliteration of the listings; and the parachute's
//! equations of motion against the drop test and ideal springs.

mod continuity;
mod factor_terms;
mod first_stage;
mod fortran_build;
mod layers;
mod material_errors;
mod material_files;
mod modes;
mod parachute;
mod properties;
mod scale;
mod transliteration;
