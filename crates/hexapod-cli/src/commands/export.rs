//! `hexapod export mjcf MODEL [--out FILE]`: the model as MuJoCo's MJCF.

use anyhow::{Context, Result};

use crate::args::ExportArgs;
use crate::Outcome;

/// Run `export mjcf`.
pub fn mjcf(args: &ExportArgs) -> Result<Outcome> {
    let model = super::load(&args.model)?;
    let xml = hexapod_core::export::mjcf::mjcf(&model)?;
    match &args.out {
        Some(path) => {
            hexapod_report::write_file(path, xml.as_bytes())
                .with_context(|| format!("cannot write '{}'", path.display()))?;
        }
        None => crate::output::line(xml.trim_end())?,
    }
    Ok(Outcome::Success)
}
