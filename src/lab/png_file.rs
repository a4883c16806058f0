//! A figure drawn in memory, its text in the compiled-in font, and written as a PNG file.
//! plotters' own file backend encodes through the `image` crate (with every decoder it has), the
//! largest crate of the lab's build; the `png` crate, which `image` itself encodes with, is all
//! a figure needs.

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Registers the compiled-in DejaVu Sans as the plots' "sans-serif" (once per process), so that
/// drawing needs no system fonts and looks the same on every machine.
fn register_fonts() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font shipped by the dejavu crate; a failure would only
        // leave text undrawn, and the drawing itself then reports it.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
    });
}

/// The white canvas a figure is drawn on.
pub type Canvas<'b> = DrawingArea<BitMapBackend<'b>, Shift>;

/// Draws a figure of `size` (pixels) on a white canvas with `draw` and writes it to `path` as an
/// 8-bit RGB PNG. The error is plotters' or the file's message (the caller adds the path).
pub fn draw_png(path: &Path, size: (u32, u32), draw: impl FnOnce(&Canvas) -> Result<(), String>) -> Result<(), String> {
    register_fonts();
    let (width, height) = size;
    let mut pixels = vec![0u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        draw(&root)?;
        root.present().map_err(|e| e.to_string())?;
    }
    let file = std::fs::File::create(path).map_err(|e| e.to_string())?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    // adaptive filtering, as plotters' encoder (the image crate's) chose, row for row the same
    // filters; zlib's default level where that used the fastest: a quarter of the file size
    encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    encoder.set_compression(png::Compression::Default);
    let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(&pixels).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What is drawn is what the file holds: size, colour type and the pixels, read back.
    #[test]
    fn the_file_holds_the_drawn_pixels() {
        let path = std::env::temp_dir().join(format!("madlot-png-{}.png", std::process::id()));
        draw_png(&path, (40, 30), |root| {
            root.draw(&Rectangle::new([(0, 0), (9, 9)], RED.filled()))
                .map_err(|e| e.to_string())
        })
        .unwrap();
        let decoder = png::Decoder::new(std::fs::File::open(&path).unwrap());
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(
            (info.width, info.height, info.color_type),
            (40, 30, png::ColorType::Rgb)
        );
        let at = |x: usize, y: usize| &buf[(y * 40 + x) * 3..][..3];
        assert_eq!(at(5, 5), [255, 0, 0]);
        assert_eq!(at(20, 20), [255, 255, 255]);
    }

    /// A file that cannot be made is an error, and the drawing's own error comes back as it was.
    #[test]
    fn errors_come_back() {
        let missing = std::env::temp_dir().join("madlot-no-such-dir").join("a.png");
        assert!(
            draw_png(&missing, (10, 10), |_| Ok(()))
                .unwrap_err()
                .contains("No such file")
        );
        let here = std::env::temp_dir().join(format!("madlot-png-err-{}.png", std::process::id()));
        assert_eq!(
            draw_png(&here, (10, 10), |_| Err("no data".into())),
            Err("no data".to_string())
        );
        assert!(!here.exists(), "nothing written when the drawing fails");
    }
}
