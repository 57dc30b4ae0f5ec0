//! A font for the plots' text, found at run time: plotters draws text through ab_glyph (pure Rust), so
//! no fontconfig or freetype is needed, but it needs the bytes of a TrueType font. Without one the plots
//! are drawn without text.

use plotters::chart::{ChartContext, SeriesLabelPosition};
use plotters::coord::CoordTranslate;
use plotters::drawing::DrawingAreaErrorKind;
use plotters::prelude::DrawingBackend;
use plotters::style::{BLACK, Color, FontStyle, WHITE};
use std::sync::OnceLock;

/// Environment variable naming a .ttf / .otf file to use; `none` draws the plots without text.
pub const FONT_ENV: &str = "TETHER_FONT";
/// The family name the plots ask for.
pub const FAMILY: &str = "sans-serif";
/// The size of axis labels and legend text, in pixels.
pub const LABEL_PX: u32 = 15;
/// The largest font file read.
const MAX_FONT_BYTES: u64 = 32 << 20;

/// Where common systems keep a plain sans-serif font (Debian's fonts-dejavu-core first).
const CANDIDATES: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/liberation-sans/LiberationSans-Regular.ttf",
    "/usr/share/fonts/noto/NotoSans-Regular.ttf",
    "/usr/share/fonts/truetype/noto/NotoSans-Regular.ttf",
    "/System/Library/Fonts/Supplemental/Arial.ttf",
    "/Library/Fonts/Arial.ttf",
    "C:\\Windows\\Fonts\\arial.ttf",
];

/// Whether the plots can draw text: registers the first font found, once per process.
pub fn available() -> bool {
    static FOUND: OnceLock<bool> = OnceLock::new();
    *FOUND.get_or_init(|| {
        let chosen = std::env::var(FONT_ENV).ok();
        if chosen.as_deref() == Some("none") {
            return false;
        }
        let paths: Vec<String> = chosen
            .into_iter()
            .chain(CANDIDATES.iter().map(|s| s.to_string()))
            .collect();
        paths.iter().any(|p| register(p))
    })
}

fn register(path: &str) -> bool {
    use std::io::Read;
    let Ok(file) = std::fs::File::open(path) else {
        return false;
    };
    let mut bytes = Vec::new();
    if file.take(MAX_FONT_BYTES).read_to_end(&mut bytes).is_err() {
        return false;
    }
    // plotters keeps fonts for the life of the process; this runs once, so leaking one file is fine.
    let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
    [FontStyle::Normal, FontStyle::Bold]
        .iter()
        .all(|style| plotters::style::register_font(FAMILY, *style, bytes).is_ok())
}

/// Draws `chart`'s legend (the series given a label) at `position` in the plots' one style: label text,
/// a translucent white box with a black border.
pub fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_series_labels()
        .label_font((FAMILY, LABEL_PX))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(position)
        .draw()
}
