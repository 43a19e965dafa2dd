//! The web page's program (feature `web`, target `wasm32-unknown-unknown`; built by web/build.sh): the viewer lab
//! on the page's canvas.

fn main() {
    dorsal::viewer::start();
}
