// The egui panels: triangles in screen points, one texture (the font atlas, or a plot image), egui's premultiplied
// sRGB vertex colours. Drawn into a non-sRGB view, so the colours are written as egui means them (gamma space)
// and the fragment stage is at most one texture sample and one multiply; `fs_linear` serves a target that has only
// an sRGB view (a WebGL2 canvas), decoding the colour to linear so that the target encodes it back.

struct Screen {
    size_points: vec2<f32>,
    _pad: vec2<f32>,
};
@group(0) @binding(0) var<uniform> screen: Screen;
@group(1) @binding(0) var atlas: texture_2d<f32>;
@group(1) @binding(1) var atlas_sampler: sampler;

struct VertexOut {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) color: vec4<f32>,
};

@vertex
fn vs_main(@location(0) pos: vec2<f32>, @location(1) uv: vec2<f32>, @location(2) color: vec4<f32>) -> VertexOut {
    var out: VertexOut;
    out.position = vec4<f32>(2.0 * pos.x / screen.size_points.x - 1.0, 1.0 - 2.0 * pos.y / screen.size_points.y, 0.0, 1.0);
    out.uv = uv;
    out.color = color;
    return out;
}

// egui draws every solid shape with the atlas's white texel at uv = (0, 0): those fragments need no texture
// read. The atlas has no mip levels, so the level is 0 and no derivatives are needed either.
fn shade(in: VertexOut) -> vec4<f32> {
    if in.uv.x == 0.0 && in.uv.y == 0.0 {
        return in.color;
    }
    return in.color * textureSampleLevel(atlas, atlas_sampler, in.uv, 0.0);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return shade(in);
}

// The sRGB transfer function's inverse (IEC 61966-2-1), per channel.
fn linear_from_gamma(c: vec3<f32>) -> vec3<f32> {
    let low = c / 12.92;
    let high = pow((c + 0.055) / 1.055, vec3<f32>(2.4));
    return select(high, low, c <= vec3<f32>(0.04045));
}

@fragment
fn fs_linear(in: VertexOut) -> @location(0) vec4<f32> {
    let c = shade(in);
    if c.a <= 0.0 {
        return c;
    }
    // Premultiplied: decode the straight colour, then multiply again.
    return vec4<f32>(linear_from_gamma(c.rgb / c.a) * c.a, c.a);
}
