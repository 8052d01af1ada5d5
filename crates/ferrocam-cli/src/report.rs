//! Self-contained HTML reports: headings, paragraphs, tables and [`Figure`]s embedded as
//! inline SVG, one file with no external resource (no script, no stylesheet, no font
//! download), so it opens anywhere and can be mailed as it is.
//!
//! ```
//! # fn main() -> anyhow::Result<()> {
//! use ferrocam_cli::plot::{Figure, Panel};
//! use ferrocam_cli::report::Report;
//! let mut report = Report::new("Torque <check>");
//! report.paragraph("T_RMS fell by 37 %.");
//! report.table(&["movement", "T_RMS [N·m]"], &[vec!["A → B".into(), "13.5".into()]]);
//! report.figure(&Figure::new("T", "t [s]").panel(Panel::new("T [N·m]").line("T", [(0.0, 1.0), (1.0, 2.0)])))?;
//! let html = report.finish();
//! assert!(html.contains("<title>Torque &lt;check&gt;</title>") && html.contains("<svg"));
//! # Ok(())
//! # }
//! ```

use std::fmt::Write as _;

use anyhow::Result;

use crate::output::OutDir;
use crate::plot::Figure;

/// Page style: readable widths, tables with light rules, figures scaled to the page.
const STYLE: &str = "body{font-family:'DejaVu Sans',Verdana,sans-serif;max-width:1140px;\
margin:24px auto;padding:0 16px;color:#222;line-height:1.45}\
h1{font-size:1.6em;margin-bottom:.2em}h2{font-size:1.25em;margin-top:1.6em;\
border-bottom:1px solid #ccc;padding-bottom:.2em}\
table{border-collapse:collapse;margin:.6em 0 1em}\
th,td{padding:3px 9px;border-bottom:1px solid #e2e2e2;text-align:left;vertical-align:top}\
.n{text-align:right}\
.wide{overflow-x:auto}\
th{background:#f3f5f8;border-bottom:2px solid #c8ccd2;font-size:.92em}\
p.note{color:#555;font-size:.92em}\
figure{margin:1em 0}figure svg{width:100%;height:auto;display:block}";

/// An HTML report under construction.
#[derive(Debug, Clone)]
pub struct Report {
    title: String,
    body: String,
}

impl Report {
    /// An empty report titled `title` (also its first heading).
    #[must_use]
    pub fn new(title: &str) -> Self {
        let mut body = String::new();
        let _ = writeln!(body, "<h1>{}</h1>", escape(title));
        Self {
            title: title.to_owned(),
            body,
        }
    }

    /// A section heading.
    pub fn heading(&mut self, text: &str) {
        let _ = writeln!(self.body, "<h2>{}</h2>", escape(text));
    }

    /// A paragraph of plain text.
    pub fn paragraph(&mut self, text: &str) {
        let _ = writeln!(self.body, "<p>{}</p>", escape(text));
    }

    /// A paragraph in the smaller note style.
    pub fn note(&mut self, text: &str) {
        let _ = writeln!(self.body, "<p class=\"note\">{}</p>", escape(text));
    }

    /// A table with a header row and `rows` of cells (plain text).
    pub fn table(&mut self, header: &[&str], rows: &[Vec<String>]) {
        self.body.push_str("<div class=\"wide\"><table>\n<tr>");
        // A column is numeric (right-aligned) if its first row's cell is.
        let numeric = |i: usize| {
            rows.first()
                .and_then(|r| r.get(i))
                .is_some_and(|c| is_number(c))
        };
        let class = |i: usize| if numeric(i) { " class=\"n\"" } else { "" };
        for (i, h) in header.iter().enumerate() {
            let _ = write!(self.body, "<th{}>{}</th>", class(i), escape(h));
        }
        self.body.push_str("</tr>\n");
        for row in rows {
            self.body.push_str("<tr>");
            for (i, cell) in row.iter().enumerate() {
                let _ = write!(self.body, "<td{}>{}</td>", class(i), escape(cell));
            }
            self.body.push_str("</tr>\n");
        }
        self.body.push_str("</table></div>\n");
    }

    /// A figure, rendered to inline SVG.
    ///
    /// # Errors
    /// If the figure cannot be drawn (no panel, no finite point).
    pub fn figure(&mut self, figure: &Figure) -> Result<()> {
        let svg = figure.to_svg()?;
        // Drop the XML prolog, if any: it is not allowed inside HTML.
        let svg = svg.find("<svg").map_or(svg.as_str(), |i| &svg[i..]);
        let _ = writeln!(self.body, "<figure>\n{svg}\n</figure>");
        Ok(())
    }

    /// The whole HTML document.
    #[must_use]
    pub fn finish(&self) -> String {
        format!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n{}</body>\n</html>\n",
            escape(&self.title),
            self.body
        )
    }

    /// Stages the document as `name` in `out`.
    ///
    /// # Errors
    /// If the file cannot be written.
    pub fn save(&self, out: &OutDir, name: &str) -> Result<()> {
        let html = self.finish();
        out.write_with(name, |w| {
            std::io::Write::write_all(w, html.as_bytes())?;
            Ok(())
        })
    }
}

/// Whether a cell reads as a number (digits, a sign or a dash for "none" first).
fn is_number(cell: &str) -> bool {
    cell.starts_with(|c: char| c.is_ascii_digit() || matches!(c, '+' | '-' | '−' | '—'))
}

/// `text` with `&`, `<`, `>` and `"` escaped for HTML.
#[must_use]
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_cells_and_has_no_external_resource() {
        let mut r = Report::new("a & b");
        r.table(&["x<y"], &[vec!["\"q\"".into()]]);
        let html = r.finish();
        assert!(html.contains("<th>x&lt;y</th>") && html.contains("<td>&quot;q&quot;</td>"));
        assert!(!html.contains("src=") && !html.contains("href=") && !html.contains("<script"));
    }
}
