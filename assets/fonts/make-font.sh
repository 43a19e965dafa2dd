#!/usr/bin/env bash
# Makes assets/fonts/DejaVuSans-dorsal.ttf, the lab's one font (the window and the web page), from Debian's
# fonts-dejavu-core (DejaVu Sans 2.37): the scripts and symbols dorsal's text uses (Latin with its extensions and
# the precomposed dotted letters ṙ ẇ ẏ ṗ, Greek, the combining marks with the font's mark positioning, sub- and
# superscripts, punctuation, arrows, mathematical operators, technical and geometric symbols), without hinting
# (egui does not use it). The subset keeps the web page's .wasm within its budget.
#   pip install fonttools && bash assets/fonts/make-font.sh
set -euo pipefail
cd "$(dirname "$0")"
python3 -m fontTools.subset /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf \
  --unicodes="U+0020-007E,U+00A0-024F,U+0300-036F,U+0370-03FF,U+1D00-1DBF,U+1E00-1EFF,U+2000-206F,U+2070-209F,\
U+20AC,U+2100-214F,U+2190-21FF,U+2200-22FF,U+2300-23FF,U+2460-24FF,U+2500-25FF,U+2600-26FF,U+2700-27BF,U+FFFD" \
  --no-hinting --desubroutinize --output-file=DejaVuSans-dorsal.ttf
