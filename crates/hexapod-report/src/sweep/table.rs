//! The sweep's table as Parquet: a row per draw and controller, a column per
//! drawn parameter (named by its key path) and per figure, and how the run
//! ended. `polars.read_parquet` and `pandas.read_parquet` (with pyarrow)
//! read it as it is.

use std::path::Path;
use std::sync::Arc;

use hexapod_sim::sweep::{Draw, Row, FIGURES};
use parquet::basic::{LogicalType, Repetition, Type as Physical};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use super::SweepInfo;
use crate::ReportError;

fn column(name: &str, physical: Physical, required: bool, text: bool) -> Arc<Type> {
    let mut b = Type::primitive_type_builder(name, physical).with_repetition(if required {
        Repetition::REQUIRED
    } else {
        Repetition::OPTIONAL
    });
    if text {
        b = b.with_logical_type(Some(LogicalType::String));
    }
    Arc::new(b.build().expect("a plain column builds"))
}

/// A column's values, `None` where an optional one has none.
enum Column<'a> {
    Int(Vec<i64>),
    Double(Vec<Option<f64>>),
    Text(Vec<Option<&'a str>>),
}

/// Write the rows of `draws` (in draw order, controllers in the scenario's
/// order) to `path`.
pub fn write_table(path: &Path, info: &SweepInfo, draws: &[Draw]) -> Result<(), ReportError> {
    let err = |e: parquet::errors::ParquetError| ReportError::Sweep {
        path: path.to_path_buf(),
        message: format!("cannot write the table: {e}"),
    };
    let rows: Vec<&Row> = draws.iter().flat_map(|d| &d.rows).collect();
    let mut fields = vec![
        column("draw", Physical::INT64, true, false),
        column("seed", Physical::INT64, true, false),
        column("controller", Physical::BYTE_ARRAY, true, true),
    ];
    for (p, _) in &info.parameters {
        fields.push(column(p, Physical::DOUBLE, true, false));
    }
    for f in FIGURES {
        fields.push(column(f, Physical::DOUBLE, false, false));
    }
    fields.push(column("stop_kind", Physical::BYTE_ARRAY, false, true));
    fields.push(column("stopped", Physical::BYTE_ARRAY, false, true));
    fields.push(column("stopped_at_s", Physical::DOUBLE, false, false));
    let schema = Arc::new(
        Type::group_type_builder("sweep")
            .with_fields(fields)
            .build()
            .expect("the schema builds"),
    );

    let mut bytes = Vec::new();
    {
        let mut writer =
            SerializedFileWriter::new(&mut bytes, schema, Default::default()).map_err(err)?;
        let mut group = writer.next_row_group().map_err(err)?;
        // the columns in the schema's order, each written whole; an
        // optional one as its present values and a level per row
        let mut put = |values: Column| -> Result<(), ReportError> {
            let mut c = group
                .next_column()
                .map_err(err)?
                .expect("a column per field");
            match values {
                Column::Int(v) => c.typed::<Int64Type>().write_batch(&v, None, None),
                Column::Double(v) => {
                    let w = c.typed::<DoubleType>();
                    // a required column takes no levels
                    let levels: Vec<i16> = v.iter().map(|x| x.is_some() as i16).collect();
                    let levels = (w.get_descriptor().max_def_level() > 0).then_some(&levels[..]);
                    let present: Vec<f64> = v.iter().flatten().copied().collect();
                    w.write_batch(&present, levels, None)
                }
                Column::Text(v) => {
                    let w = c.typed::<ByteArrayType>();
                    let levels: Vec<i16> = v.iter().map(|x| x.is_some() as i16).collect();
                    let levels = (w.get_descriptor().max_def_level() > 0).then_some(&levels[..]);
                    let present: Vec<ByteArray> =
                        v.iter().flatten().map(|s| ByteArray::from(*s)).collect();
                    w.write_batch(&present, levels, None)
                }
            }
            .map_err(err)?;
            c.close().map_err(err)
        };
        put(Column::Int(rows.iter().map(|r| r.draw as i64).collect()))?;
        put(Column::Int(rows.iter().map(|r| r.seed as i64).collect()))?;
        put(Column::Text(
            rows.iter().map(|r| Some(r.controller.as_str())).collect(),
        ))?;
        for k in 0..info.parameters.len() {
            put(Column::Double(
                rows.iter().map(|r| Some(r.values[k])).collect(),
            ))?;
        }
        for k in 0..FIGURES.len() {
            put(Column::Double(rows.iter().map(|r| r.figures[k]).collect()))?;
        }
        put(Column::Text(
            rows.iter().map(|r| r.stop_kind.as_deref()).collect(),
        ))?;
        put(Column::Text(
            rows.iter().map(|r| r.stopped.as_deref()).collect(),
        ))?;
        put(Column::Double(
            rows.iter().map(|r| r.stopped_at_s).collect(),
        ))?;
        group.close().map_err(err)?;
        writer.close().map_err(err)?;
    }
    crate::write_file(path, &bytes)
}
