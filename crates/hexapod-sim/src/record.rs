//! Where samples go. The loop never collects results itself: it hands every
//! row to a [`Sink`]. [`CsvSink`] writes and flushes as it goes, so a run that
//! stops early leaves the rows it had; [`MemorySink`] keeps them for plots,
//! reports and tests.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A receiver of rows of named columns.
pub trait Sink {
    /// Called once before the first row with the column names.
    fn begin(&mut self, columns: &[String]) -> io::Result<()>;
    /// One row, in the order of the columns.
    fn record(&mut self, row: &[f64]) -> io::Result<()>;
    /// Called once after the last row, also when the run stopped early.
    fn finish(&mut self) -> io::Result<()>;
}

/// Rows written as CSV, flushed every 100 rows and at the end.
pub struct CsvSink {
    path: PathBuf,
    out: BufWriter<File>,
    rows: usize,
}

impl CsvSink {
    /// Create (or truncate) the file at `path`, or write into the named
    /// pipe there; a link, folder or device there is refused untouched
    /// (`hexapod_core::output`).
    pub fn create(path: impl AsRef<Path>) -> io::Result<Self> {
        let path = path.as_ref().to_path_buf();
        let out = BufWriter::new(hexapod_core::output::open_streaming(&path)?);
        Ok(Self { path, out, rows: 0 })
    }

    /// The file written.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Sink for CsvSink {
    fn begin(&mut self, columns: &[String]) -> io::Result<()> {
        writeln!(self.out, "{}", columns.join(","))?;
        self.out.flush()
    }

    fn record(&mut self, row: &[f64]) -> io::Result<()> {
        for (i, x) in row.iter().enumerate() {
            if i > 0 {
                self.out.write_all(b",")?;
            }
            write!(self.out, "{x}")?;
        }
        self.out.write_all(b"\n")?;
        self.rows += 1;
        if self.rows % 100 == 0 {
            self.out.flush()?;
        }
        Ok(())
    }

    fn finish(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

/// Rows kept in memory, column-major access by name.
#[derive(Debug, Clone, Default)]
pub struct MemorySink {
    columns: Vec<String>,
    data: Vec<f64>,
    capacity_rows: usize,
}

impl MemorySink {
    /// A sink that reserves room for `rows` rows when it learns the columns, so
    /// that recording them allocates nothing.
    pub fn with_capacity(rows: usize) -> Self {
        Self {
            capacity_rows: rows,
            ..Self::default()
        }
    }

    /// The column names.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Number of rows recorded.
    pub fn rows(&self) -> usize {
        if self.columns.is_empty() {
            0
        } else {
            self.data.len() / self.columns.len()
        }
    }

    /// The column names and every value, row after row.
    pub fn into_parts(self) -> (Vec<String>, Vec<f64>) {
        (self.columns, self.data)
    }

    /// Row `r`.
    pub fn row(&self, r: usize) -> &[f64] {
        let n = self.columns.len();
        &self.data[r * n..(r + 1) * n]
    }

    /// The values of the named column, or `None` if there is no such column.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let c = self.columns.iter().position(|n| n == name)?;
        let n = self.columns.len();
        Some(self.data.iter().skip(c).step_by(n).copied().collect())
    }

    /// The values of joint column `c` of leg `leg` (1-based), whatever the
    /// unit of the legs' coordinate its name carries, or `None`.
    pub fn joint(&self, c: hexapod_core::JointColumn, leg: usize) -> Option<Vec<f64>> {
        let stem = c.stem(leg);
        let k = self.columns.iter().position(|n| n.starts_with(&stem))?;
        let n = self.columns.len();
        Some(self.data.iter().skip(k).step_by(n).copied().collect())
    }
}

impl Sink for MemorySink {
    fn begin(&mut self, columns: &[String]) -> io::Result<()> {
        self.columns = columns.to_vec();
        self.data.clear();
        self.data.reserve(self.capacity_rows * columns.len());
        Ok(())
    }

    fn record(&mut self, row: &[f64]) -> io::Result<()> {
        self.data.extend_from_slice(row);
        Ok(())
    }

    fn finish(&mut self) -> io::Result<()> {
        Ok(())
    }
}

/// Both sinks get every row.
pub struct Tee<'a> {
    /// First receiver.
    pub a: &'a mut dyn Sink,
    /// Second receiver.
    pub b: &'a mut dyn Sink,
}

impl Sink for Tee<'_> {
    fn begin(&mut self, columns: &[String]) -> io::Result<()> {
        self.a.begin(columns)?;
        self.b.begin(columns)
    }
    fn record(&mut self, row: &[f64]) -> io::Result<()> {
        self.a.record(row)?;
        self.b.record(row)
    }
    fn finish(&mut self) -> io::Result<()> {
        let a = self.a.finish();
        let b = self.b.finish();
        a.and(b)
    }
}
