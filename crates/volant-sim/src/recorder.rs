//! A recorder of named, unit-tagged channels sampled at the same instants, and its writers:
//! CSV (default), Parquet (cargo feature `parquet`, Snappy) and per-channel statistics.
//!
//! Every file is written through [`crate::output::atomic_write`], so an interrupted run
//! never leaves a truncated file that looks whole.

use crate::output::{OutputError, atomic_write};
use crate::system::Channel;
use serde::Serialize;
use std::io::Write;
use std::path::Path;

/// The label of the time column.
pub const TIME_LABEL: &str = "time_s";

/// Samples of a set of channels at common instants, stored row by row.
#[derive(Debug, Clone)]
pub struct Recorder {
    channels: Vec<Channel>,
    times: Vec<f64>,
    values: Vec<f64>,
}

/// Minimum, maximum and final value of one channel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChannelStats {
    /// Smallest sample.
    pub min: f64,
    /// Largest sample.
    pub max: f64,
    /// Last sample.
    pub last: f64,
}

impl Recorder {
    /// An empty recorder for `channels`.
    pub fn new(channels: &[Channel]) -> Self {
        Self {
            channels: channels.to_vec(),
            times: Vec::new(),
            values: Vec::new(),
        }
    }

    /// Reserves room for `rows` more samples, so recording allocates nothing in the loop.
    pub fn reserve(&mut self, rows: usize) {
        self.times.reserve(rows);
        self.values.reserve(rows * self.channels.len());
    }

    /// Appends one sample row. `row` holds one value per channel.
    pub fn push(&mut self, t: f64, row: &[f64]) {
        debug_assert_eq!(row.len(), self.channels.len());
        self.times.push(t);
        self.values.extend_from_slice(row);
    }

    /// The channels.
    pub fn channels(&self) -> &[Channel] {
        &self.channels
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The sample times, s.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Index of the channel whose label (`name_unit`) or name is `key`.
    pub fn index_of(&self, key: &str) -> Option<usize> {
        self.channels
            .iter()
            .position(|c| c.label() == key)
            .or_else(|| self.channels.iter().position(|c| c.name == key))
    }

    /// The samples of channel `i`.
    pub fn column(&self, i: usize) -> impl Iterator<Item = f64> + '_ {
        let n = self.channels.len();
        self.values.iter().skip(i).step_by(n.max(1)).copied()
    }

    /// The sample row `r`.
    pub fn row(&self, r: usize) -> &[f64] {
        let n = self.channels.len();
        &self.values[r * n..(r + 1) * n]
    }

    /// Minimum, maximum and final value of channel `i` (None when empty).
    pub fn stats(&self, i: usize) -> Option<ChannelStats> {
        let last = self.column(i).last()?;
        let (min, max) = self
            .column(i)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        Some(ChannelStats { min, max, last })
    }

    /// Writes a CSV file: a header of `time_s` and the channel labels, one row per sample,
    /// numbers in shortest round-trip form.
    pub fn write_csv(&self, path: &Path) -> Result<(), OutputError> {
        atomic_write(path, |w| {
            let mut csv = csv::Writer::from_writer(w);
            let mut header = vec![TIME_LABEL.to_string()];
            header.extend(self.channels.iter().map(Channel::label));
            csv.write_record(&header)?;
            for r in 0..self.len() {
                csv.write_field(self.times[r].to_string())?;
                for v in self.row(r) {
                    csv.write_field(v.to_string())?;
                }
                csv.write_record(None::<&[u8]>)?;
            }
            csv.flush()?;
            Ok(())
        })
    }

    /// Writes a Parquet file (Snappy compression), one `f64` column per channel.
    #[cfg(feature = "parquet")]
    pub fn write_parquet(&self, path: &Path) -> Result<(), OutputError> {
        use arrow_array::{ArrayRef, Float64Array};
        use arrow_schema::{DataType, Field};
        use std::sync::Arc;

        let mut fields = vec![Field::new(TIME_LABEL, DataType::Float64, false)];
        let mut columns: Vec<ArrayRef> = vec![Arc::new(Float64Array::from(self.times.clone()))];
        for (i, c) in self.channels.iter().enumerate() {
            fields.push(Field::new(c.label(), DataType::Float64, false));
            columns.push(Arc::new(Float64Array::from(
                self.column(i).collect::<Vec<_>>(),
            )));
        }
        write_parquet(path, fields, columns)
    }
}

/// Writes `columns` under `fields` as one Parquet file (Snappy), atomically: the shared
/// writer of the time series and of the traffic tracks.
#[cfg(feature = "parquet")]
pub fn write_parquet(
    path: &Path,
    fields: Vec<arrow_schema::Field>,
    columns: Vec<arrow_array::ArrayRef>,
) -> Result<(), OutputError> {
    use arrow_array::RecordBatch;
    use arrow_schema::Schema;
    use parquet::arrow::ArrowWriter;
    use parquet::basic::Compression;
    use parquet::file::properties::WriterProperties;
    use std::sync::Arc;

    let schema = Arc::new(Schema::new(fields));
    let batch = RecordBatch::try_new(schema.clone(), columns)
        .map_err(|e| OutputError::Format(e.to_string()))?;
    atomic_write(path, |w| {
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .build();
        let mut writer =
            ArrowWriter::try_new(w, schema, Some(props)).map_err(std::io::Error::other)?;
        writer.write(&batch).map_err(std::io::Error::other)?;
        writer.close().map_err(std::io::Error::other)?;
        Ok(())
    })
}

impl From<csv::Error> for OutputError {
    fn from(e: csv::Error) -> Self {
        OutputError::Format(e.to_string())
    }
}

/// Writes `value` as pretty JSON to `path` atomically.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), OutputError> {
    atomic_write(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value).map_err(std::io::Error::other)?;
        w.write_all(b"\n")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Recorder {
        let mut r = Recorder::new(&[Channel::new("altitude", "m"), Channel::new("mach", "")]);
        r.push(0.0, &[10.0, 0.5]);
        r.push(0.1, &[12.5, 0.25]);
        r.push(0.2, &[11.0, 0.75]);
        r
    }

    #[test]
    fn columns_and_stats() {
        let r = sample();
        assert_eq!(r.len(), 3);
        assert_eq!(r.column(1).collect::<Vec<_>>(), vec![0.5, 0.25, 0.75]);
        assert_eq!(r.index_of("altitude_m"), Some(0));
        assert_eq!(r.index_of("altitude"), Some(0));
        assert_eq!(r.index_of("mach"), Some(1));
        let s = r.stats(0).unwrap();
        assert_eq!((s.min, s.max, s.last), (10.0, 12.5, 11.0));
    }

    #[test]
    fn csv_has_labelled_header_and_round_trip_numbers() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        sample().write_csv(&path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("time_s,altitude_m,mach"));
        assert_eq!(lines.next(), Some("0,10,0.5"));
        assert_eq!(lines.next(), Some("0.1,12.5,0.25"));
        // No temporary file is left behind.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[cfg(feature = "parquet")]
    #[test]
    fn parquet_round_trip() {
        use parquet::file::reader::{FileReader, SerializedFileReader};
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.parquet");
        sample().write_parquet(&path).unwrap();
        let reader = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).unwrap();
        let meta = reader.metadata();
        assert_eq!(meta.file_metadata().num_rows(), 3);
        let schema = meta.file_metadata().schema_descr();
        assert_eq!(schema.column(1).name(), "altitude_m");
        let col = meta.row_group(0).column(1);
        assert_eq!(col.compression(), parquet::basic::Compression::SNAPPY);
    }
}
