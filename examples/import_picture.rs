//! Draw what `onejoc import` sees in a drawing: every piece (grey), each
//! candidate outline numbered as `--list` numbers it (blue), its holes
//! (red). For checking a drawing by eye:
//! `cargo run --example import_picture -- OUT.png DRAWING...` (a contact
//! sheet, three a row).

use onejoc::part::import::{self, Format, ImportOptions};

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [png, files @ ..] = args.as_slice() else {
        return Err("usage: import_picture OUT.png DRAWING...".into());
    };
    // A grid of cells 420 x 320, three a row.
    let (cw, ch) = (420.0, 320.0);
    let rows = files.len().div_ceil(3).max(1);
    let mut svg = format!(
        "<svg xmlns='http://www.w3.org/2000/svg' width='{}' height='{}'><rect width='100%' height='100%' fill='white'/>",
        3.0 * cw,
        rows as f64 * ch
    );
    for (i, file) in files.iter().enumerate() {
        let (x, y) = ((i % 3) as f64 * cw, (i / 3) as f64 * ch);
        svg.push_str(&format!(
            "<g transform='translate({x},{y})'><rect x='2' y='2' width='{}' height='{}' fill='none' stroke='#eee'/><text x='6' y='16' font-size='13' font-family='sans-serif'>{}</text>",
            cw - 4.0,
            ch - 4.0,
            file.rsplit('/').take(2).collect::<Vec<_>>().into_iter().rev().collect::<Vec<_>>().join("/")
        ));
        match cell(file, cw - 20.0, ch - 40.0) {
            Ok(inner) => svg.push_str(&format!("<g transform='translate(10,28)'>{inner}</g>")),
            Err(e) => svg.push_str(&format!(
                "<text x='8' y='40' font-size='11' fill='#c00' font-family='sans-serif'>{}</text>",
                e.chars()
                    .take(60)
                    .collect::<String>()
                    .replace(['<', '>', '&'], " ")
            )),
        }
        svg.push_str("</g>");
    }
    svg.push_str("</svg>");
    let bitmap = onejoc::out::export::svg_to_png(&svg)?;
    std::fs::write(png, bitmap).map_err(|e| e.to_string())?;
    Ok(())
}

/// One drawing fitted into `w` x `h`.
fn cell(file: &str, w: f64, h: f64) -> Result<String, String> {
    let o = ImportOptions::default();
    let path = std::path::Path::new(file);
    let format = Format::of(path).ok_or("not .svg or .dxf")?;
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    let s = import::survey(&bytes, format, &o)?;
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in s.drawing.pieces.iter().flat_map(|p| p.pts.iter()) {
        (x0, y0, x1, y1) = (x0.min(p[0]), y0.min(p[1]), x1.max(p[0]), y1.max(p[1]));
    }
    let k = (w / (x1 - x0).max(1e-9)).min(h / (y1 - y0).max(1e-9));
    let tr = |p: &[f64; 2]| format!("{:.2},{:.2}", (p[0] - x0) * k, (y1 - p[1]) * k);
    let mut svg = String::new();
    for p in &s.drawing.pieces {
        let pts: Vec<String> = p.pts.iter().map(tr).collect();
        svg.push_str(&format!(
            "<polyline points='{}' fill='none' stroke='#aaa' stroke-width='2'/>",
            pts.join(" ")
        ));
    }
    for (i, c) in s.assembled.candidates.iter().enumerate() {
        let pts: Vec<String> = c.outline.pts.iter().map(tr).collect();
        svg.push_str(&format!(
            "<polygon points='{}' fill='#36c' fill-opacity='0.15' stroke='#36c' stroke-width='1'/>",
            pts.join(" ")
        ));
        for hl in &c.holes {
            let pts: Vec<String> = hl.pts.iter().map(tr).collect();
            svg.push_str(&format!(
                "<polygon points='{}' fill='none' stroke='#c33' stroke-width='1'/>",
                pts.join(" ")
            ));
        }
        let b = c.outline.bbox;
        svg.push_str(&format!(
            "<text x='{}' font-size='14' fill='#036' font-family='sans-serif'>{}</text>",
            tr(&[(b[0] + b[2]) / 2.0, (b[1] + b[3]) / 2.0]).replace(',', "' y='"),
            i + 1
        ));
    }
    Ok(svg)
}
