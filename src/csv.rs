//! CSV tables and streamed CSV rows.
//!
//! Plain CSV that default readers open (`pandas.read_csv(path)`, `csv.DictReader`): comma
//! separated, the header row of column names first, then one row per record. The provenance
//! (model, software, parameters, grid) is not repeated here: it is the stamp of the JSON file
//! written beside every CSV (map.json, sweep.json, modes.json, simulate.json, ensemble.json).
//! Numbers are written in Rust's shortest round-trip form; a missing or
//! undefined value (e.g. the frequency where no operating point was found) is an empty field,
//! never `NaN`.

use std::io::{self, Write};

use squeal_analysis::{Message, RowSink};

use crate::error::{CliError, Names};

/// One CSV cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A number; non-finite values are written as an empty field.
    Num(f64),
    /// An integer count or index.
    Int(i64),
    /// Text, quoted if it contains `,`, `"` or a line break.
    Text(String),
    /// An empty field (value undefined).
    Empty,
}

impl From<f64> for Cell {
    fn from(v: f64) -> Cell {
        Cell::Num(v)
    }
}
impl From<usize> for Cell {
    fn from(v: usize) -> Cell {
        Cell::Int(v as i64)
    }
}
impl From<i64> for Cell {
    fn from(v: i64) -> Cell {
        Cell::Int(v)
    }
}
impl From<bool> for Cell {
    fn from(v: bool) -> Cell {
        Cell::Int(v as i64)
    }
}
impl From<&str> for Cell {
    fn from(v: &str) -> Cell {
        Cell::Text(v.to_string())
    }
}
impl From<Option<f64>> for Cell {
    fn from(v: Option<f64>) -> Cell {
        v.map_or(Cell::Empty, Cell::Num)
    }
}

/// Format a number for CSV: shortest round-trip decimal, exponent form for very large or small
/// magnitudes; empty for NaN/±inf.
pub fn format_number(v: f64) -> String {
    if v.is_finite() {
        squeal_analysis::ser::number_text(v)
    } else {
        String::new()
    }
}

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) || s.starts_with('#') {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A table to be written as CSV.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CsvTable {
    pub header: Vec<String>,
    pub rows: Vec<Vec<Cell>>,
}

impl CsvTable {
    pub fn new<S: Into<String>>(header: impl IntoIterator<Item = S>) -> CsvTable {
        CsvTable {
            header: header.into_iter().map(Into::into).collect(),
            rows: Vec::new(),
        }
    }

    /// Append a row; it must have one cell per header column.
    pub fn push(&mut self, row: Vec<Cell>) -> Result<(), CliError> {
        if row.len() != self.header.len() {
            return Err(CliError::output(format!(
                "CSV row {} has {} fields, the header has {}",
                self.rows.len() + 1,
                row.len(),
                self.header.len()
            )));
        }
        self.rows.push(row);
        Ok(())
    }

    /// Write the header and all rows.
    pub fn write_to(&self, w: &mut impl Write) -> io::Result<()> {
        let header: Vec<String> = self.header.iter().map(|h| quote(h)).collect();
        writeln!(w, "{}", header.join(","))?;
        for row in &self.rows {
            let cells: Vec<String> = row
                .iter()
                .map(|c| match c {
                    Cell::Num(v) => format_number(*v),
                    Cell::Int(i) => i.to_string(),
                    Cell::Text(t) => quote(t),
                    Cell::Empty => String::new(),
                })
                .collect();
            writeln!(w, "{}", cells.join(","))?;
        }
        Ok(())
    }

    /// The CSV text (header, rows).
    pub fn to_text(&self) -> String {
        let mut buf = Vec::new();
        self.write_to(&mut buf)
            .expect("writing to a Vec cannot fail");
        String::from_utf8(buf).expect("CSV text is UTF-8")
    }
}

/// Streams time-history rows as CSV (header `t,<columns>`, one line per row) to a writer, in
/// the format of [`CsvTable`]. `what` names the file in messages.
pub struct CsvSink<W: Write> {
    w: W,
    what: String,
    line: String,
    /// Print warnings to stderr as `warning: …` when they arrive.
    pub echo_warnings: bool,
}

impl<W: Write> CsvSink<W> {
    pub fn new(w: W, what: impl Into<String>) -> Self {
        CsvSink {
            w,
            what: what.into(),
            line: String::new(),
            echo_warnings: false,
        }
    }
    fn err(&self, e: io::Error) -> squeal_analysis::Error {
        squeal_analysis::Error::Output(format!("cannot write `{}`: {e}", self.what).into())
    }
}

impl<W: Write> RowSink for CsvSink<W> {
    fn begin(&mut self, columns: &[(String, String)]) -> squeal_analysis::Result<()> {
        let mut head = String::from("t");
        for (name, _) in columns {
            head.push(',');
            head.push_str(name);
        }
        head.push('\n');
        self.w.write_all(head.as_bytes()).map_err(|e| self.err(e))
    }
    fn row(&mut self, t: f64, values: &[f64]) -> squeal_analysis::Result<()> {
        self.line.clear();
        self.line.push_str(&format_number(t));
        for v in values {
            self.line.push(',');
            self.line.push_str(&format_number(*v));
        }
        self.line.push('\n');
        let r = self.w.write_all(self.line.as_bytes());
        r.map_err(|e| self.err(e))
    }
    fn finish(&mut self) -> squeal_analysis::Result<()> {
        self.w.flush().map_err(|e| self.err(e))
    }
    fn warn(&mut self, message: &Message) {
        if self.echo_warnings {
            eprintln!("warning: {}", Names::default().message(message));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression: `#` provenance lines made pandas.read_csv and csv.DictReader take the comment
    /// for the header.
    #[test]
    fn csv_is_plain_header_first_then_rows() {
        let mut t = CsvTable::new(["P_net", "max_real", "n", "note"]);
        t.push(vec![
            100.0.into(),
            f64::NAN.into(),
            2usize.into(),
            "a,b".into(),
        ])
        .unwrap();
        t.push(vec![1e-7.into(), (-3.5).into(), Cell::Empty, "x".into()])
            .unwrap();
        assert!(t.push(vec![1.0.into()]).is_err());
        let text = t.to_text();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "P_net,max_real,n,note");
        assert_eq!(lines[1], "100,,2,\"a,b\"");
        assert_eq!(lines[2], "1e-7,-3.5,,x");
        assert_eq!(lines.len(), 3);
    }

    #[test]
    fn numbers_round_trip() {
        for v in [0.1, 1.0 / 3.0, 12345.678, 6.02e23, -1.5e-9, 2999.9999999] {
            assert_eq!(format_number(v).parse::<f64>().unwrap(), v);
        }
        assert_eq!(format_number(f64::INFINITY), "");
    }

    #[test]
    fn csv_sink_streams_the_header_and_rows() {
        let mut buf = Vec::new();
        {
            let mut sink = CsvSink::new(&mut buf, "x.csv");
            sink.begin(&[("q".into(), "in".into()), ("F".into(), "lb".into())])
                .unwrap();
            sink.row(0.0, &[1.5, -2e-7]).unwrap();
            sink.row(1e-5, &[f64::NAN, 3.0]).unwrap();
            sink.finish().unwrap();
        }
        let text = String::from_utf8(buf).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines, ["t,q,F", "0,1.5,-2e-7", "1e-5,,3"]);
    }
}
