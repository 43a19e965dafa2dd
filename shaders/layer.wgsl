// The panel layer composited onto a target that takes no copies (a WebGL2 canvas): a triangle that covers the
// screen, drawn once per panel rectangle under its scissor, each fragment the layer's texel at the same pixel (no
// filtering, no blending: what a copy would write).

@group(0) @binding(0) var layer: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let corner = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(corner * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) at: vec4<f32>) -> @location(0) vec4<f32> {
    return textureLoad(layer, vec2<i32>(at.xy), 0);
}
