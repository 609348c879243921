// egui's shader with the sRGB conversions moved from every pixel to every vertex.
//
// bevy_egui multiplies texture and vertex colour in gamma space per fragment (two `pow` per
// channel), which on a software renderer (llvmpipe) costs more than all the rest of the UI.
// sRGB is close to a power law, so linear(tex · colour) ≈ linear(tex) · linear(colour): the
// texture is already sampled linear, and the vertex colour is linearised once per vertex.
struct Transform {
    scale: vec2<f32>,
    translation: vec2<f32>,
}

struct VertexInput {
    @location(0) position: vec2<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) color: vec4<f32>,
}

struct VertexOutput {
    @builtin(position) position: vec4<f32>,
    @location(0) color: vec4<f32>,
    @location(1) uv: vec2<f32>,
}

@group(0) @binding(0) var<uniform> transform: Transform;
@group(1) @binding(0) var image_texture: texture_2d<f32>;
@group(1) @binding(1) var image_sampler: sampler;

fn linear_from_gamma_rgb(srgb: vec3<f32>) -> vec3<f32> {
    let cutoff = srgb < vec3<f32>(0.04045);
    let lower = srgb / vec3<f32>(12.92);
    let higher = pow((srgb + vec3<f32>(0.055)) / vec3<f32>(1.055), vec3<f32>(2.4));
    return select(higher, lower, cutoff);
}

@vertex
fn vs_main(in: VertexInput) -> VertexOutput {
    let position = in.position * transform.scale + transform.translation;
    return VertexOutput(
        vec4<f32>(position, 0.0, 1.0),
        vec4<f32>(linear_from_gamma_rgb(in.color.rgb), in.color.a),
        in.uv,
    );
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
    return textureSample(image_texture, image_sampler, in.uv) * in.color;
}
