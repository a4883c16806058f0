//! The lab: the command line, Table 2 and the campaign format.

mod campaign;
mod campaign_files;
mod cli;
mod table2;
mod units;
