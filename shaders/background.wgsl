// The scene's background drawn over its viewport (a triangle that covers it, at the far plane), where the pass must
// keep the target's pixels outside the viewport and so cannot clear: the background colour as the target takes it
// (pipeline constants: linear for an sRGB target, encoded for a plain one).

override red: f32;
override green: f32;
override blue: f32;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let corner = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(corner * 2.0 - 1.0, 1.0, 1.0);
}

@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return vec4<f32>(red, green, blue, 1.0);
}
