//! Parquet output: the timeseries of a run (all columns `f64`, the same columns as timeseries.csv)
//! and the one-row-per-run table of a sweep (integers, numbers that may be missing, text).
//!
//! Written with the `parquet` crate's column writers, without Arrow: the data are flat columns of
//! primitive values, so Arrow's arrays would only add a copy and a large dependency. Files are
//! plain Parquet 1.0 data pages, PLAIN encoding for numbers (bit-exact, NaN payloads included),
//! snappy compression; pandas, pyarrow, polars, DuckDB and MATLAB's `parquetread` read them.
//!
//! Like every output of the tool, a file appears whole or not at all (see [`AtomicFile`]).

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{anyhow, bail, ensure, Context, Result};
use parquet::basic::{Compression, LogicalType, Repetition, Type as PhysicalType};
use parquet::column::reader::{get_typed_column_reader, ColumnReader};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::{WriterProperties, WriterVersion};
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::{ColumnPath, Type};

use crate::output::AtomicFile;

/// Rows buffered per column before they are written out as one row group: 64 Ki rows of the
/// m113's 48 timeseries columns hold 25 MB, and a reader needs no more than one row group in
/// memory at a time.
pub const ROW_GROUP_ROWS: usize = 1 << 16;

/// Streams rows of `f64` into a Parquet file, one REQUIRED DOUBLE column per name: the Parquet
/// counterpart of the CSV `TimeseriesWriter` of `trackride run`, with the same calls. Rows are
/// kept column by column and written as a row group every [`ROW_GROUP_ROWS`] rows. Values are
/// stored as they are (contact columns hold 0.0 and 1.0, exactly what the CSV prints as 0/1).
pub struct ParquetTimeseriesWriter {
    path: PathBuf,
    writer: SerializedFileWriter<AtomicFile>,
    /// One buffer per column, each with room for [`ROW_GROUP_ROWS`] values.
    buffers: Vec<Vec<f64>>,
}

impl ParquetTimeseriesWriter {
    /// Starts the file (in a temporary beside `path`, renamed into place by [`Self::commit`]).
    pub fn create(path: &Path, columns: &[String]) -> Result<Self> {
        let fields = columns.iter().map(|name| (name.as_str(), Kind::F64));
        let writer = start_file(path, fields)?;
        let buffers = columns.iter().map(|_| Vec::with_capacity(ROW_GROUP_ROWS)).collect();
        Ok(Self { path: path.to_path_buf(), writer, buffers })
    }

    /// Appends one row: one value per column, in the columns' order.
    pub fn write_row(&mut self, row: &[f64]) -> Result<()> {
        ensure!(
            row.len() == self.buffers.len(),
            "writing '{}': a row of {} values for {} columns",
            self.path.display(),
            row.len(),
            self.buffers.len()
        );
        for (buffer, &value) in self.buffers.iter_mut().zip(row) {
            buffer.push(value);
        }
        if self.buffers[0].len() == ROW_GROUP_ROWS {
            self.flush_row_group()?;
        }
        Ok(())
    }

    /// Writes the buffered rows and the footer, and moves the file into place.
    pub fn commit(mut self) -> Result<()> {
        self.flush_row_group()?;
        let context = || format!("writing '{}'", self.path.display());
        let file = self.writer.into_inner().with_context(context)?;
        file.commit()
    }

    fn flush_row_group(&mut self) -> Result<()> {
        if self.buffers[0].is_empty() {
            return Ok(());
        }
        let path = &self.path;
        let context = || format!("writing '{}'", path.display());
        let mut group = self.writer.next_row_group().with_context(context)?;
        for buffer in &mut self.buffers {
            let mut column = group.next_column().with_context(context)?.ok_or_else(|| {
                anyhow!("writing '{}': the schema has fewer columns than the rows", path.display())
            })?;
            column.typed::<DoubleType>().write_batch(buffer, None, None).with_context(context)?;
            column.close().with_context(context)?;
            buffer.clear();
        }
        group.close().with_context(context)?;
        Ok(())
    }
}

/// The values of one column of a [`write_table`] table; `None` is a null.
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnData {
    /// REQUIRED DOUBLE.
    F64(Vec<f64>),
    /// OPTIONAL DOUBLE: for example a summary figure of a run that failed.
    OptF64(Vec<Option<f64>>),
    /// REQUIRED INT64: for example the run index.
    I64(Vec<i64>),
    /// OPTIONAL BYTE_ARRAY annotated as UTF-8 text: for example an error message, or a key whose
    /// values are names.
    Str(Vec<Option<String>>),
}

impl ColumnData {
    /// Number of rows.
    pub fn len(&self) -> usize {
        match self {
            ColumnData::F64(v) => v.len(),
            ColumnData::OptF64(v) => v.len(),
            ColumnData::I64(v) => v.len(),
            ColumnData::Str(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn kind(&self) -> Kind {
        match self {
            ColumnData::F64(_) => Kind::F64,
            ColumnData::OptF64(_) => Kind::OptF64,
            ColumnData::I64(_) => Kind::I64,
            ColumnData::Str(_) => Kind::Str,
        }
    }
}

/// A named column of a table.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: String,
    pub data: ColumnData,
}

impl Column {
    pub fn new(name: impl Into<String>, data: ColumnData) -> Self {
        Self { name: name.into(), data }
    }
}

/// Writes a whole table to `path` atomically: the columns in order, all of the same length, in
/// row groups of at most [`ROW_GROUP_ROWS`] rows (none for a table with no rows).
pub fn write_table(path: &Path, columns: &[Column]) -> Result<()> {
    let rows = columns.first().map_or(0, |c| c.data.len());
    if let Some(c) = columns.iter().find(|c| c.data.len() != rows) {
        bail!(
            "writing '{}': column '{}' has {} rows, column '{}' has {rows}",
            path.display(),
            c.name,
            c.data.len(),
            columns[0].name
        );
    }
    let context = || format!("writing '{}'", path.display());
    let mut writer = start_file(path, columns.iter().map(|c| (c.name.as_str(), c.data.kind())))?;
    // Reused across row groups: the definition levels and values of one chunk of a column.
    let mut levels: Vec<i16> = Vec::new();
    let mut numbers: Vec<f64> = Vec::new();
    let mut texts: Vec<ByteArray> = Vec::new();
    let mut start = 0;
    while start < rows {
        let end = (start + ROW_GROUP_ROWS).min(rows);
        let mut group = writer.next_row_group().with_context(context)?;
        for c in columns {
            let mut column = group
                .next_column()
                .with_context(context)?
                .ok_or_else(|| anyhow!("writing '{}': the schema is short of columns", path.display()))?;
            let written = match &c.data {
                ColumnData::F64(v) => {
                    column.typed::<DoubleType>().write_batch(&v[start..end], None, None).map(drop)
                }
                ColumnData::I64(v) => {
                    column.typed::<Int64Type>().write_batch(&v[start..end], None, None).map(drop)
                }
                ColumnData::OptF64(v) => {
                    levels.clear();
                    numbers.clear();
                    for x in &v[start..end] {
                        levels.push(i16::from(x.is_some()));
                        numbers.extend(x);
                    }
                    column.typed::<DoubleType>().write_batch(&numbers, Some(&levels), None).map(drop)
                }
                ColumnData::Str(v) => {
                    levels.clear();
                    texts.clear();
                    for x in &v[start..end] {
                        levels.push(i16::from(x.is_some()));
                        texts.extend(x.as_deref().map(ByteArray::from));
                    }
                    column.typed::<ByteArrayType>().write_batch(&texts, Some(&levels), None).map(drop)
                }
            };
            written.with_context(|| format!("writing column '{}' of '{}'", c.name, path.display()))?;
            column.close().with_context(context)?;
        }
        group.close().with_context(context)?;
        start = end;
    }
    writer.into_inner().with_context(context)?.commit()
}

/// Reads back a file of [`write_table`] or [`ParquetTimeseriesWriter`]: every column by name, in
/// the file's order, with its values over all row groups. Columns of other shapes (nested, or
/// types this tool does not write) are refused with an error naming the column.
pub fn read_table(path: &Path) -> Result<Vec<(String, ColumnData)>> {
    let context = || format!("reading '{}'", path.display());
    let file = File::open(path).with_context(context)?;
    let reader = SerializedFileReader::new(file).with_context(context)?;
    let schema = reader.metadata().file_metadata().schema_descr_ptr();
    // The row count comes from the file: bounded, so a damaged footer cannot ask for terabytes.
    let capacity = (reader.metadata().file_metadata().num_rows().max(0) as usize).min(1 << 20);
    let mut out = Vec::with_capacity(schema.num_columns());
    for descr in schema.columns() {
        let optional = descr.max_def_level() > 0;
        let kind = match (descr.physical_type(), optional) {
            _ if descr.max_rep_level() > 0 || descr.path().parts().len() != 1 => None,
            (PhysicalType::DOUBLE, false) => Some(Kind::F64),
            (PhysicalType::DOUBLE, true) => Some(Kind::OptF64),
            (PhysicalType::INT64, false) => Some(Kind::I64),
            (PhysicalType::BYTE_ARRAY, _) => Some(Kind::Str),
            _ => None,
        };
        let Some(kind) = kind else {
            bail!(
                "reading '{}': column '{}' is {}{}, not one of the column types trackride writes",
                path.display(),
                descr.path().string(),
                if optional { "optional " } else { "" },
                descr.physical_type()
            );
        };
        out.push((descr.name().to_string(), kind.empty(capacity)));
    }
    // Reused across column chunks.
    let mut levels: Vec<i16> = Vec::new();
    let mut numbers: Vec<f64> = Vec::new();
    let mut texts: Vec<ByteArray> = Vec::new();
    let mut before = 0;
    for g in 0..reader.num_row_groups() {
        let group = reader.get_row_group(g).with_context(context)?;
        let rows = group.metadata().num_rows().max(0) as usize;
        for (i, (name, data)) in out.iter_mut().enumerate() {
            let column_context = || format!("reading column '{name}' of '{}'", path.display());
            let column = group.get_column_reader(i).with_context(column_context)?;
            // With a maximum definition level of 0 (REQUIRED) the reader leaves `levels` empty.
            levels.clear();
            let records = match data {
                ColumnData::F64(v) => read_column::<DoubleType>(column, rows, &mut levels, v),
                ColumnData::I64(v) => read_column::<Int64Type>(column, rows, &mut levels, v),
                ColumnData::OptF64(v) => {
                    numbers.clear();
                    let records = read_column::<DoubleType>(column, rows, &mut levels, &mut numbers);
                    let mut values = numbers.iter().copied();
                    v.extend(levels.iter().map(|&l| if l > 0 { values.next() } else { None }));
                    records
                }
                ColumnData::Str(v) => {
                    texts.clear();
                    let records = read_column::<ByteArrayType>(column, rows, &mut levels, &mut texts);
                    let mut values = texts.iter().map(|b| b.as_utf8().map(str::to_string));
                    if levels.is_empty() {
                        for text in values {
                            v.push(Some(text.with_context(column_context)?));
                        }
                    } else {
                        for &l in &levels {
                            let text = if l > 0 { values.next().transpose() } else { Ok(None) };
                            v.push(text.with_context(column_context)?);
                        }
                    }
                    records
                }
            }
            .with_context(column_context)?;
            ensure!(
                records == rows && data.len() == before + rows,
                "reading column '{name}' of '{}': {records} rows in a row group of {rows}",
                path.display()
            );
        }
        before += rows;
    }
    Ok(out)
}

/// Reads the `rows` records of one column chunk, appending its values and (for an OPTIONAL column)
/// its definition levels to the buffers; returns the number of records read.
fn read_column<T: parquet::data_type::DataType>(
    column: ColumnReader,
    rows: usize,
    levels: &mut Vec<i16>,
    values: &mut Vec<T::T>,
) -> Result<usize> {
    let mut reader = get_typed_column_reader::<T>(column);
    let (records, _, _) = reader.read_records(rows, Some(levels), None, values)?;
    Ok(records)
}

/// Column types this module writes and reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    F64,
    OptF64,
    I64,
    Str,
}

impl Kind {
    fn empty(self, capacity: usize) -> ColumnData {
        match self {
            Kind::F64 => ColumnData::F64(Vec::with_capacity(capacity)),
            Kind::OptF64 => ColumnData::OptF64(Vec::with_capacity(capacity)),
            Kind::I64 => ColumnData::I64(Vec::with_capacity(capacity)),
            Kind::Str => ColumnData::Str(Vec::with_capacity(capacity)),
        }
    }

    fn field(self, name: &str) -> parquet::errors::Result<Type> {
        let (physical, repetition, logical) = match self {
            Kind::F64 => (PhysicalType::DOUBLE, Repetition::REQUIRED, None),
            Kind::OptF64 => (PhysicalType::DOUBLE, Repetition::OPTIONAL, None),
            Kind::I64 => (PhysicalType::INT64, Repetition::REQUIRED, None),
            Kind::Str => (PhysicalType::BYTE_ARRAY, Repetition::OPTIONAL, Some(LogicalType::String)),
        };
        Type::primitive_type_builder(name, physical)
            .with_repetition(repetition)
            .with_logical_type(logical)
            .build()
    }
}

/// Opens the temporary file for `path` and writes the Parquet header for the given columns.
/// Column names must be unique and not empty (readers find columns by name).
fn start_file<'a>(
    path: &Path,
    fields: impl Iterator<Item = (&'a str, Kind)>,
) -> Result<SerializedFileWriter<AtomicFile>> {
    let context = || format!("writing '{}'", path.display());
    // Text columns (key names, error messages) repeat, so a dictionary pays; numbers mostly do not,
    // and PLAIN keeps them bit for bit without a dictionary's hashing per value.
    let mut properties = WriterProperties::builder()
        .set_writer_version(WriterVersion::PARQUET_1_0)
        .set_compression(Compression::SNAPPY)
        .set_dictionary_enabled(false);
    let mut schema_fields = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for (name, kind) in fields {
        ensure!(!name.is_empty(), "writing '{}': a column without a name", path.display());
        ensure!(seen.insert(name), "writing '{}': two columns named '{name}'", path.display());
        if kind == Kind::Str {
            properties = properties.set_column_dictionary_enabled(ColumnPath::from(name), true);
        }
        schema_fields.push(Arc::new(kind.field(name).with_context(context)?));
    }
    ensure!(!schema_fields.is_empty(), "writing '{}': a table without columns", path.display());
    let schema =
        Type::group_type_builder("schema").with_fields(schema_fields).build().with_context(context)?;
    let file = AtomicFile::create(path)?;
    SerializedFileWriter::new(file, Arc::new(schema), Arc::new(properties.build())).with_context(context)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(names: &[&str]) -> Vec<String> {
        names.iter().map(|n| n.to_string()).collect()
    }

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    fn f64_column(data: &ColumnData) -> &[f64] {
        match data {
            ColumnData::F64(v) => v,
            other => panic!("expected an F64 column, got {other:?}"),
        }
    }

    /// Values whose bits a lossy path would change: signed zero, subnormals, extremes, infinities
    /// and NaNs with payloads and either sign.
    fn awkward_values() -> Vec<f64> {
        vec![
            0.0,
            -0.0,
            f64::from_bits(1),
            f64::MIN_POSITIVE / 3.0,
            -f64::MIN_POSITIVE / 7.0,
            f64::MIN_POSITIVE,
            1e308,
            -1e308,
            f64::MAX,
            f64::MIN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::from_bits(0x7ff8_0000_dead_beef),
            f64::from_bits(0xfff0_0000_0000_0001),
            1.0 / 3.0,
            9.81,
            -2.5e-7,
        ]
    }

    #[test]
    fn timeseries_round_trips_every_bit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("timeseries.parquet");
        let values = awkward_values();
        let columns = names(&["t", "x", "comfort.axes.z"]);
        let mut writer = ParquetTimeseriesWriter::create(&path, &columns).unwrap();
        for (i, &v) in values.iter().enumerate() {
            writer.write_row(&[i as f64, v, -v]).unwrap();
        }
        writer.commit().unwrap();

        let table = read_table(&path).unwrap();
        let read: Vec<&str> = table.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(read, ["t", "x", "comfort.axes.z"]);
        assert_eq!(bits(f64_column(&table[1].1)), bits(&values));
        let negated: Vec<f64> = values.iter().map(|v| -v).collect();
        assert_eq!(bits(f64_column(&table[2].1)), bits(&negated));
        assert_eq!(f64_column(&table[0].1), &(0..values.len()).map(|i| i as f64).collect::<Vec<_>>());
    }

    #[test]
    fn table_round_trips_every_bit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("results.parquet");
        let values = awkward_values();
        let optional: Vec<Option<f64>> = values.iter().map(|&v| Some(v)).collect();
        write_table(
            &path,
            &[
                Column::new("a", ColumnData::F64(values.clone())),
                Column::new("b", ColumnData::OptF64(optional)),
            ],
        )
        .unwrap();
        let table = read_table(&path).unwrap();
        assert_eq!(bits(f64_column(&table[0].1)), bits(&values));
        let ColumnData::OptF64(b) = &table[1].1 else { panic!("{:?}", table[1].1) };
        assert_eq!(bits(&b.iter().map(|x| x.unwrap()).collect::<Vec<_>>()), bits(&values));
    }

    #[test]
    fn long_timeseries_spans_several_row_groups() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("timeseries.parquet");
        let rows = 150_000;
        let mut writer = ParquetTimeseriesWriter::create(&path, &names(&["t", "y", "contact"])).unwrap();
        for i in 0..rows {
            let t = i as f64 * 1e-3;
            writer.write_row(&[t, (t * 7.0).sin(), f64::from(i % 3 == 0)]).unwrap();
        }
        writer.commit().unwrap();

        let reader = SerializedFileReader::new(File::open(&path).unwrap()).unwrap();
        let groups: Vec<i64> = reader.metadata().row_groups().iter().map(|g| g.num_rows()).collect();
        assert_eq!(groups, [65_536, 65_536, 18_928]);
        let chunk = reader.metadata().row_group(0).column(1);
        assert_eq!(chunk.compression(), Compression::SNAPPY);

        let table = read_table(&path).unwrap();
        for (j, (_, data)) in table.iter().enumerate() {
            let v = f64_column(data);
            assert_eq!(v.len(), rows);
            for (i, &x) in v.iter().enumerate() {
                let t = i as f64 * 1e-3;
                let expected = [t, (t * 7.0).sin(), f64::from(i % 3 == 0)][j];
                assert_eq!(x.to_bits(), expected.to_bits(), "row {i} column {j}");
            }
        }
    }

    #[test]
    fn sweep_table_keeps_nulls_integers_and_text() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("results.parquet");
        // More rows than a row group, so that nulls and text are split across groups too.
        let rows = ROW_GROUP_ROWS + 5;
        let run: Vec<i64> = (0..rows as i64).map(|i| i - 3).chain([i64::MIN, i64::MAX]).collect();
        let rows = run.len();
        let speed: Vec<f64> = (0..rows).map(|i| 10.0 + (i % 3) as f64 * 10.0).collect();
        let terrain: Vec<Option<String>> = (0..rows)
            .map(|i| match i % 4 {
                0 => Some("gravel".to_string()),
                1 => Some("Geländestrecke – ½ Zoll, 越野 🚜".to_string()),
                2 => Some(String::new()),
                _ => None,
            })
            .collect();
        let power: Vec<Option<f64>> =
            (0..rows).map(|i| if i % 5 == 4 { None } else { Some(i as f64 * 0.25 - 1.0) }).collect();
        let error: Vec<Option<String>> =
            (0..rows).map(|i| (i % 5 == 4).then(|| format!("run {i}: diverged at t = 1.5 s"))).collect();
        let columns = vec![
            Column::new("run", ColumnData::I64(run)),
            Column::new("motion.speed_kmh", ColumnData::F64(speed)),
            Column::new("terrain.kind", ColumnData::Str(terrain)),
            Column::new("comfort.absorbed_power_w", ColumnData::OptF64(power)),
            Column::new("error", ColumnData::Str(error)),
        ];
        write_table(&path, &columns).unwrap();
        let table = read_table(&path).unwrap();
        let back: Vec<Column> = table.into_iter().map(|(name, data)| Column { name, data }).collect();
        assert_eq!(back, columns);
    }

    #[test]
    fn empty_tables_keep_their_columns() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("results.parquet");
        let columns = vec![
            Column::new("run", ColumnData::I64(vec![])),
            Column::new("seed", ColumnData::F64(vec![])),
            Column::new("comfort.vdv", ColumnData::OptF64(vec![])),
            Column::new("error", ColumnData::Str(vec![])),
        ];
        write_table(&path, &columns).unwrap();
        let back: Vec<Column> =
            read_table(&path).unwrap().into_iter().map(|(name, data)| Column { name, data }).collect();
        assert_eq!(back, columns);

        let path = dir.path().join("timeseries.parquet");
        ParquetTimeseriesWriter::create(&path, &names(&["t", "s"])).unwrap().commit().unwrap();
        let table = read_table(&path).unwrap();
        assert_eq!(
            table,
            [("t".to_string(), ColumnData::F64(vec![])), ("s".to_string(), ColumnData::F64(vec![]))]
        );
    }

    fn folder_entries(dir: &Path) -> Vec<String> {
        let mut entries: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        entries.sort();
        entries
    }

    #[test]
    fn dropped_writer_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("timeseries.parquet");
        let mut writer = ParquetTimeseriesWriter::create(&path, &names(&["t"])).unwrap();
        for i in 0..(ROW_GROUP_ROWS + 10) {
            writer.write_row(&[i as f64]).unwrap();
        }
        assert!(!path.exists(), "the file appears only on commit");
        drop(writer);
        assert!(folder_entries(dir.path()).is_empty(), "{:?}", folder_entries(dir.path()));
    }

    #[test]
    fn existing_file_is_replaced_only_on_commit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("timeseries.parquet");
        std::fs::write(&path, b"an earlier run").unwrap();

        let mut writer = ParquetTimeseriesWriter::create(&path, &names(&["t"])).unwrap();
        writer.write_row(&[1.0]).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"an earlier run");
        drop(writer);
        assert_eq!(std::fs::read(&path).unwrap(), b"an earlier run");
        assert_eq!(folder_entries(dir.path()), ["timeseries.parquet"]);

        let mut writer = ParquetTimeseriesWriter::create(&path, &names(&["t"])).unwrap();
        writer.write_row(&[2.0]).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"an earlier run");
        writer.commit().unwrap();
        assert_eq!(read_table(&path).unwrap(), [("t".to_string(), ColumnData::F64(vec![2.0]))]);
        assert_eq!(folder_entries(dir.path()), ["timeseries.parquet"]);
    }

    #[test]
    fn refused_tables_write_nothing_and_name_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("results.parquet");
        let cases = [
            vec![
                Column::new("run", ColumnData::I64(vec![0, 1])),
                Column::new("x", ColumnData::F64(vec![1.0])),
            ],
            vec![Column::new("x", ColumnData::F64(vec![1.0])), Column::new("x", ColumnData::F64(vec![2.0]))],
            vec![Column::new("", ColumnData::F64(vec![1.0]))],
            vec![],
        ];
        for columns in cases {
            let err = format!("{:#}", write_table(&path, &columns).unwrap_err());
            assert!(err.contains("results.parquet"), "{err}");
        }
        assert!(folder_entries(dir.path()).is_empty());

        let ts = dir.path().join("timeseries.parquet");
        let mut writer = ParquetTimeseriesWriter::create(&ts, &names(&["t", "s"])).unwrap();
        let err = format!("{:#}", writer.write_row(&[1.0]).unwrap_err());
        assert!(err.contains("timeseries.parquet") && err.contains("1 values for 2 columns"), "{err}");
    }

    #[test]
    fn reading_something_else_names_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("results.parquet");
        std::fs::write(&path, "run,error\n0,\n").unwrap();
        let err = format!("{:#}", read_table(&path).unwrap_err());
        assert!(err.starts_with(&format!("reading '{}'", path.display())), "{err}");
        let missing = dir.path().join("missing.parquet");
        let err = format!("{:#}", read_table(&missing).unwrap_err());
        assert!(err.contains("missing.parquet"), "{err}");
    }
}
