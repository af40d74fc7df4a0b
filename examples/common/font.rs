//! The font of the examples' plots: plotters draws text only with a registered TrueType font.

use plotters::style::FontStyle;

/// Registers DejaVu Sans as plotters' "sans-serif".
pub fn register_font() -> Result<(), String> {
    let paths = [
        "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
        "/usr/share/fonts/TTF/DejaVuSans.ttf",
    ];
    for p in paths {
        if let Ok(bytes) = std::fs::read(p) {
            let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            return plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
                .map_err(|_| format!("{p}: not a usable font"));
        }
    }
    Err("no DejaVu Sans found: apt-get install -y fonts-dejavu-core".into())
}
