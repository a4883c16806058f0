//! The material core: the transcription's knot continuity, the material file errors, the force
//! law's properties and the independent transliteration of the listings.

mod continuity;
mod factor_terms;
mod layers;
mod material_errors;
mod properties;
mod transliteration;
