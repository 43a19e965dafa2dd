// Lit meshes of the dorsal viewer: hull, fins, arrows. World frame is NED (z down); lighting from above.

struct Globals {
    view_proj: mat4x4<f32>,
    camera_position: vec4<f32>,
    light_direction: vec4<f32>,
};

struct Object {
    world_from_local: mat4x4<f32>,
    color: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;
@group(1) @binding(0) var<uniform> object: Object;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_position: vec3<f32>,
    @location(1) world_normal: vec3<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    let world = object.world_from_local * vec4<f32>(v.position, 1.0);
    out.clip = globals.view_proj * world;
    out.world_position = world.xyz;
    // Uniform scales only on normals that matter (the hull); arrows are lit approximately.
    out.world_normal = normalize((object.world_from_local * vec4<f32>(v.normal, 0.0)).xyz);
    return out;
}

// The lit colour (linear).
fn shade(in: VertexOut) -> vec4<f32> {
    let n = normalize(in.world_normal);
    let l = normalize(-globals.light_direction.xyz);
    let v = normalize(globals.camera_position.xyz - in.world_position);
    let h = normalize(l + v);
    // Two-sided for the thin fin plates.
    let diffuse = abs(dot(n, l));
    let specular = pow(max(dot(n, h), 0.0), 40.0) * 0.35;
    let ambient = 0.28;
    let color = object.color.rgb * (ambient + 0.72 * diffuse) + vec3<f32>(specular);
    return vec4<f32>(color, object.color.a);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return shade(in);
}

// The sRGB transfer function (IEC 61966-2-1), per channel: for a target that has no sRGB view (a WebGL2 canvas in
// its plain format), whose hardware would not encode the colour.
fn gamma_from_linear(c: vec3<f32>) -> vec3<f32> {
    return select(1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055, 12.92 * c, c <= vec3<f32>(0.0031308));
}

@fragment
fn fs_gamma(in: VertexOut) -> @location(0) vec4<f32> {
    let c = shade(in);
    return vec4<f32>(gamma_from_linear(c.rgb), c.a);
}
