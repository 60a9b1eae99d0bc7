//! `hexapod export mjcf MODEL [--out FILE]`: the model as MuJoCo's MJCF.

use anyhow::Result;

use crate::args::ExportArgs;
use crate::Outcome;

/// Run `export mjcf`.
pub fn mjcf(args: &ExportArgs) -> Result<Outcome> {
    let model = super::load(&args.model)?;
    let xml = hexapod_core::export::mjcf::mjcf(&model)?;
    match &args.out {
        Some(path) => {
            // the error names the file
            hexapod_report::write_file(path, xml.as_bytes())?;
        }
        None => crate::output::line(xml.trim_end())?,
    }
    Ok(Outcome::Success)
}
