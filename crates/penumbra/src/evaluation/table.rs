//! The tables of Sec. VII (Tables III-VIII) as Markdown and CSV, ours with
//! the paper's values beside them: one writer for every table, so that
//! every table reads and parses the same way.

/// How a column's numbers are written in Markdown (CSV keeps full precision).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// An integer count (`n_f`, runs).
    Count,
    /// Fixed point with this many decimals (mean counts, percentages, seconds).
    Fixed(usize),
    /// Scientific notation, 2 decimals (`eps_os`, which spans decades).
    Scientific,
}

impl Format {
    fn write(self, x: f64) -> String {
        match self {
            Format::Count => format!("{x:.0}"),
            Format::Fixed(d) => format!("{x:.d$}"),
            Format::Scientific => format!("{x:.2e}"),
        }
    }
}

/// A column: its name (as in the paper), its format, and whether the
/// paper gives it (then the paper's value follows ours in parentheses).
#[derive(Clone, Copy, Debug)]
pub struct Column {
    /// The header, e.g. `eps_os`.
    pub name: &'static str,
    /// How its values are written.
    pub format: Format,
    /// How the paper's value is written, if the paper has the column.
    pub paper: Option<Format>,
}

impl Column {
    /// A column the paper also has.
    pub const fn paper(name: &'static str, format: Format, paper: Format) -> Column {
        Column {
            name,
            format,
            paper: Some(paper),
        }
    }
    /// A column of ours only.
    pub const fn ours(name: &'static str, format: Format) -> Column {
        Column {
            name,
            format,
            paper: None,
        }
    }
}

/// One row: a label and one value per column; the paper's values, one per
/// column the paper has (in column order), where it has the row.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Row {
    /// The row's label (the paper's scene name).
    pub label: String,
    /// Our values, one per column.
    pub values: Vec<f64>,
    /// The paper's values, one per column that has [`Column::paper`].
    pub paper: Option<Vec<f64>>,
}

/// A table with its title and caption.
#[derive(Clone, Debug)]
pub struct Table {
    /// e.g. `Table IV: mesh reduction, area-tol 0.01`.
    pub title: String,
    /// What the columns mean and how they were measured.
    pub caption: String,
    /// The columns after the label.
    pub columns: Vec<Column>,
    /// The rows.
    pub rows: Vec<Row>,
}

impl Table {
    /// The table as Markdown: a title, the caption, and a table whose cells
    /// read `ours (paper)` where the paper has the value.
    ///
    /// ```
    /// use penumbra::evaluation::table::{Column, Format, Row, Table};
    /// let t = Table {
    ///     title: "Table X".into(),
    ///     caption: "Two columns.".into(),
    ///     columns: vec![
    ///         Column::ours("runs", Format::Count),
    ///         Column::paper("eps_is", Format::Fixed(3), Format::Fixed(3)),
    ///     ],
    ///     rows: vec![Row { label: "Simple Desk".into(), values: vec![9.0, 0.3324], paper: Some(vec![0.461]) }],
    /// };
    /// assert!(t.markdown().contains("| Simple Desk | 9 | 0.332 (0.461) |"));
    /// assert_eq!(t.csv().lines().nth(1), Some("Simple Desk,9,0.3324,0.461"));
    /// ```
    pub fn markdown(&self) -> String {
        let mut md = format!("# {}\n\n{}\n\n| Scene |", self.title, self.caption);
        for c in &self.columns {
            md.push_str(&format!(" {} |", c.name));
        }
        md.push_str(&format!("\n|---|{}\n", "---|".repeat(self.columns.len())));
        for r in &self.rows {
            md.push_str(&format!("| {} |", r.label));
            let mut paper = r.paper.iter().flatten();
            for (c, v) in self.columns.iter().zip(&r.values) {
                let ours = c.format.write(*v);
                let theirs = c.paper.and_then(|f| paper.next().map(|p| f.write(*p)));
                match theirs {
                    Some(p) => md.push_str(&format!(" {ours} ({p}) |")),
                    None => md.push_str(&format!(" {ours} |")),
                }
            }
            md.push('\n');
        }
        md
    }

    /// The table as CSV: `scene`, our columns, then `paper_` and the name of
    /// every column the paper has (empty where it lacks the row).
    pub fn csv(&self) -> String {
        let paper_columns: Vec<&Column> =
            self.columns.iter().filter(|c| c.paper.is_some()).collect();
        let mut header = vec!["scene".to_string()];
        header.extend(self.columns.iter().map(|c| c.name.to_string()));
        header.extend(paper_columns.iter().map(|c| format!("paper_{}", c.name)));
        let mut csv = header.join(",") + "\n";
        for r in &self.rows {
            let mut cells = vec![r.label.clone()];
            cells.extend(r.values.iter().map(|v| v.to_string()));
            for k in 0..paper_columns.len() {
                let p = r.paper.as_ref().and_then(|p| p.get(k));
                cells.push(p.map_or(String::new(), |p| p.to_string()));
            }
            csv.push_str(&(cells.join(",") + "\n"));
        }
        csv
    }
}
