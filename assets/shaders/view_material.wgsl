// The 3D view's surface shader: base colour (times the object's picture, if any) with one fixed
// Lambert light and ambient. Bevy's PBR shader costs ~250 ns per pixel on a software renderer
// (llvmpipe), which held the editor under 20 fps; this one is a few instructions.
#import bevy_pbr::forward_io::VertexOutput

@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> color: vec4<f32>;
// x: 1 = lit, 0 = flat (pictures).
@group(#{MATERIAL_BIND_GROUP}) @binding(1) var<uniform> shading: vec4<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(2) var picture: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(3) var picture_sampler: sampler;

// Towards the light, in Bevy's y-up world: above, right and in front of the default camera.
const TO_LIGHT: vec3<f32> = vec3<f32>(0.303, 0.8081, 0.5051);

@fragment
fn fragment(in: VertexOutput) -> @location(0) vec4<f32> {
    var base = color;
#ifdef VERTEX_UVS_A
    base = base * textureSample(picture, picture_sampler, in.uv);
#endif
    let diffuse = max(dot(normalize(in.world_normal), TO_LIGHT), 0.0);
    let light = mix(1.0, 0.45 + 0.6 * diffuse, shading.x);
    return vec4<f32>(base.rgb * light, base.a);
}
