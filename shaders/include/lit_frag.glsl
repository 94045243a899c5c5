// The body of lit.frag and lit_mask.frag: Phong (or unlit) shading of a material, colour ×
// map × vertex colour. Only the ALPHA_MASK variant may discard: a shader that can discard
// keeps lavapipe (and many GPUs) from rejecting hidden fragments before shading them.
//
// Specialization constants (backend::batch::PipelineKey::specialization) remove what a draw
// does not use: sampling absent maps (a 1×1 white texture would multiply by exactly 1), absent
// vertex colours (white: exactly 1), lighting for unlit materials, the facing test where back
// faces are culled. The driver folds them, so each variant pays only for what it shades.
// Colours arrive linear: the material's diffuse colour × the tint per instance, vertex colours
// per vertex (both converted on the CPU, once).
#include "frame.glsl"
#include "phong.glsl"

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec4 v_color; // linear since upload (render::mesh::vertex_streams) × instance colour
layout(location = 3) in vec2 v_uv;
layout(location = 4) flat in vec4 v_instance_color; // material diffuse × the instance's tint, linear

// Layout mirrors render::material::MaterialUniforms.
layout(set = 1, binding = 0) uniform MaterialUniforms {
    vec4 specular; // linear rgb, w shininess
    vec4 params;   // x alpha cut-off (0: none), y 1 = lit, 0 = unlit
} material;
layout(set = 1, binding = 1) uniform sampler2D diffuse_map;
layout(set = 1, binding = 2) uniform sampler2D specular_map;

layout(location = 0) out vec4 out_color;

layout(constant_id = 0) const bool HAS_DIFFUSE_MAP = true;
layout(constant_id = 1) const bool HAS_SPECULAR_MAP = true;
layout(constant_id = 2) const bool HAS_VERTEX_COLOR = true;
layout(constant_id = 3) const bool LIT = true;
layout(constant_id = 10) const bool BACK_FACES = true; // false: culled, never shaded

void main() {
    // The instance's colour, times the vertex colour (multiplied per vertex) where there is one.
    vec4 base = HAS_VERTEX_COLOR ? v_color : v_instance_color;
    if (HAS_DIFFUSE_MAP) {
        base *= texture(diffuse_map, v_uv);
    }
#ifdef ALPHA_MASK
    if (base.a < material.params.x) {
        discard;
    }
#endif
    if (!LIT) {
        out_color = base;
        return;
    }
    vec3 n = normalize(v_normal);
    vec3 v = normalize(frame.camera_position.xyz - v_world);
    if (BACK_FACES && !gl_FrontFacing) {
        n = -n; // two-sided surfaces are lit on the side seen
    }
    vec3 ks = material.specular.rgb;
    if (HAS_SPECULAR_MAP) {
        ks *= texture(specular_map, v_uv).rgb;
    }
    // One loop per kind of light (see phong.glsl), fixed trip counts unless dynamic.
    uint directional = DIRECTIONAL_LIGHTS == LIGHTS_DYNAMIC ? frame.counts.x : DIRECTIONAL_LIGHTS;
    uint points = POINT_LIGHTS == LIGHTS_DYNAMIC ? frame.counts.y : POINT_LIGHTS;
    uint spots = SPOT_LIGHTS == LIGHTS_DYNAMIC ? frame.counts.z : SPOT_LIGHTS;
    float shininess = material.specular.w;
    Lighting sum = Lighting(frame.ambient.rgb, vec3(0.0));
    for (uint i = 0u; i < directional; i++) {
        add_directional_light(sum, light_at(i), n, v, shininess);
    }
    for (uint i = directional; i < directional + points; i++) {
        add_point_light(sum, light_at(i), v_world, n, v, shininess);
    }
    for (uint i = directional + points; i < directional + points + spots; i++) {
        add_spot_light(sum, light_at(i), v_world, n, v, shininess);
    }
    vec3 color = base.rgb * sum.diffuse + ks * sum.specular;
    out_color = vec4(color, base.a);
}
