//! The time series of a run as a file: gzip-compressed CSV, which pandas
//! (`pd.read_csv("timeseries.csv.gz")`) and polars (`pl.read_csv(...)`) read
//! directly, without a columnar library in hexapod or on the reader's side.
//! By default at the plots' resolution (a row every few ticks, values to eight
//! significant digits); every tick, losslessly, on request.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use flate2::write::GzEncoder;
use flate2::Compression;
use hexapod_sim::MemorySink;

use crate::ReportError;

/// The file name of a run's time series.
pub const FILE: &str = "timeseries.csv.gz";

/// Rows kept at the plots' resolution, at most.
pub const PLOT_ROWS: usize = 200;

/// How much of the run the file keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resolution {
    /// Every `k`-th tick so that at most [`PLOT_ROWS`] rows remain (and the
    /// last), eight significant digits: what the plots show, small enough to
    /// keep with the report.
    Plots,
    /// Every tick, every digit (shortest round-trip form).
    Full,
}

/// Write the rows of `sink` to `path` at `resolution`.
pub fn write(sink: &MemorySink, path: &Path, resolution: Resolution) -> Result<(), ReportError> {
    let io = |source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    };
    // written beside and renamed when whole (`output`)
    let target = crate::output::target(path).map_err(io)?;
    let written = (|| {
        let file = target.open()?;
        write_rows(
            sink,
            GzEncoder::new(BufWriter::new(file), Compression::default()),
            resolution,
        )
    })();
    match written {
        Ok(()) => target.commit().map_err(io),
        Err(e) => {
            target.abandon();
            Err(io(e))
        }
    }
}

/// The CSV of `sink`'s rows at `resolution`, gzipped into `out`.
fn write_rows(
    sink: &MemorySink,
    mut out: GzEncoder<BufWriter<File>>,
    resolution: Resolution,
) -> std::io::Result<()> {
    writeln!(out, "{}", sink.columns().join(","))?;
    let rows = sink.rows();
    let step = match resolution {
        Resolution::Full => 1,
        Resolution::Plots => rows.div_ceil(PLOT_ROWS).max(1),
    };
    let keep = (0..rows).filter(|r| r % step == 0 || r + 1 == rows);
    let mut line = String::new();
    for r in keep {
        line.clear();
        for (i, x) in sink.row(r).iter().enumerate() {
            if i > 0 {
                line.push(',');
            }
            // time exactly; the rest as asked
            if i == 0 || resolution == Resolution::Full {
                line.push_str(&format!("{x}"));
            } else {
                line.push_str(&format!("{x:.7e}"));
            }
        }
        line.push('\n');
        out.write_all(line.as_bytes())?;
    }
    out.finish()?.flush()
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexapod_sim::Sink;
    use std::io::Read;

    fn lines(path: &Path) -> Vec<String> {
        let mut text = String::new();
        flate2::read::GzDecoder::new(File::open(path).unwrap())
            .read_to_string(&mut text)
            .unwrap();
        text.lines().map(str::to_string).collect()
    }

    /// 2003 ticks: the plots' resolution keeps every eleventh and the last,
    /// the full one every tick with every digit.
    #[test]
    fn resolutions_keep_what_they_say() {
        let mut sink = MemorySink::with_capacity(2003);
        sink.begin(&["time_s".to_string(), "x_m".to_string()])
            .unwrap();
        for k in 0..2003 {
            let t = k as f64 * 1e-3;
            sink.record(&[t, (t * 7.0).sin() / 3.0]).unwrap();
        }
        let dir = std::env::temp_dir().join(format!("hexapod-ts-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(FILE);
        write(&sink, &path, Resolution::Plots).unwrap();
        let plots = lines(&path);
        assert_eq!(plots[0], "time_s,x_m");
        // a row every eleventh tick (2003/200 rounded up) and the last
        let kept = (0..2003).filter(|r| r % 11 == 0 || *r == 2002).count();
        assert_eq!(plots.len() - 1, kept);
        assert!(plots.last().unwrap().starts_with("2.002"));
        assert!(plots.len() - 1 <= PLOT_ROWS + 1);
        write(&sink, &path, Resolution::Full).unwrap();
        let full = lines(&path);
        assert_eq!(full.len() - 1, 2003);
        let x: f64 = full[700].split(',').nth(1).unwrap().parse().unwrap();
        assert_eq!(x, sink.row(699)[1]);
        std::fs::remove_dir_all(&dir).ok();
    }
}
