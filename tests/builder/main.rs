//! `madlot build-material`: round trips from synthetic campaigns of known materials (the three
//! built in and one made up), the real Table 2 peaks, and the errors of data that cannot be
//! fitted. Each round trip builds without reading the material it came from: it is used only
//! to synthesize the campaign and, afterwards, to judge the result.

mod loads;
mod refusals;
mod round_trip;
mod stages;
