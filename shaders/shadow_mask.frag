#version 450
// Cut-out shadow casters (shadow_mask.vert): the material's alpha test, as lit_frag.glsl makes
// it, so light passes where the surface has holes. The material's set is bound as in the scene.
layout(location = 0) in vec2 v_uv;
layout(location = 1) flat in float v_alpha;

// The first members of lit_frag.glsl's block (GL links blocks by layout, not by use).
layout(set = 1, binding = 0) uniform MaterialUniforms {
    vec4 specular;
    vec4 params; // x alpha cut-off
    vec4 emissive;
} material;
layout(set = 1, binding = 1) uniform sampler2D diffuse_map;

void main() {
    if (v_alpha * texture(diffuse_map, v_uv).a < material.params.x) {
        discard;
    }
}
