//! Measured data: the campaign format (`madlot-campaign/1`, documented in `docs/campaign-format.md`).
//!
//! A campaign is a folder with `campaign.json` and one CSV trace per test. [`Campaign::load`] reads
//! and checks it, converting every quantity to the core's British units (s, lbf, ft, slug, in,
//! degF); [`Campaign::write`] writes one back in those units, every float in a form that reads back
//! to the same bits. [`CampaignFile`] is the serde shape of `campaign.json` itself.
//!
//! Every error of a campaign names the file, the line and the field ([`CampaignError`]).

mod error;
mod file;
mod load;
mod loaded;
mod locate;
pub mod table2;
mod table2_campaign;
mod trace;
mod units;
mod write;

pub use error::{CampaignError, ErrorKind};
pub use file::{CampaignFile, TestEntry, Units};
pub use loaded::{Campaign, Kind, Launch, LoadTrace, Peaks, StrainTrace, Test, TestData};
pub use table2_campaign::{table2_campaign, table2_condition};

/// The format tag of every campaign file.
pub const CAMPAIGN_FORMAT: &str = "madlot-campaign/1";
/// The name of the description file inside a campaign folder.
pub const CAMPAIGN_FILE: &str = "campaign.json";
