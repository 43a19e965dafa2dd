//! The lab's font, for the window and the web page alike: a subset of DejaVu Sans (`assets/fonts/make-font.sh`)
//! that covers the notation of the thesis (Greek, primes, sub- and superscripts, the dotted letters ṙ ẇ ẏ ṗ and the
//! combining dot of v̇ and q̇, placed by the font's mark positioning), in place of egui's default fonts, which lack
//! them.

use std::sync::Arc;

/// The font's name in egui's definitions.
const NAME: &str = "DejaVu Sans (dorsal subset)";

/// The font file, built into the binary.
const DEJAVU_SANS: &[u8] = include_bytes!("../../../../assets/fonts/DejaVuSans-dorsal.ttf");

/// egui's font definitions: the one font for both families (the panels use no monospace text; egui's own
/// monospace text reads well enough in it).
pub fn definitions() -> egui::FontDefinitions {
    let mut fonts = egui::FontDefinitions::empty();
    fonts.font_data.insert(
        NAME.to_string(),
        Arc::new(egui::FontData::from_static(DEJAVU_SANS).tweak(egui::FontTweak {
            // DejaVu Sans is larger for its size than egui's default font: this keeps the panels' layout.
            scale: 0.9,
            ..Default::default()
        })),
    );
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts.families.insert(family, vec![NAME.to_string()]);
    }
    fonts
}

/// The characters of `text` that the lab's font has no glyph for (combining marks are placed on their letter, not
/// drawn alone, and count when the font lacks them too).
pub fn missing_glyphs(ctx: &egui::Context, text: &str) -> Vec<char> {
    let font = egui::FontId::proportional(14.0);
    let mut missing: Vec<char> = ctx.fonts_mut(|f| {
        text.chars()
            .filter(|c| !c.is_control() && !f.has_glyph(&font, *c))
            .collect()
    });
    missing.sort_unstable();
    missing.dedup();
    missing
}
