// The body of shadow.vert and shadow_mask.vert: the casters of a shadow view
// (backend::batch::shadow), positions and the instances' model matrices, the light's
// view-projection pushed per view. Cut-out casters (ALPHA_MASK) also pass on their texture
// coordinate and their instance's alpha, for the fragment stage's alpha test.
layout(location = 0) in vec3 in_position;
#ifdef ALPHA_MASK
layout(location = 3) in vec2 in_uv;
#endif
layout(location = 4) in vec4 in_model0;
layout(location = 5) in vec4 in_model1;
layout(location = 6) in vec4 in_model2;
layout(location = 7) in vec4 in_model3;
#ifdef ALPHA_MASK
layout(location = 8) in vec4 in_color; // material diffuse × tint: its alpha multiplies the map's

layout(location = 0) out vec2 v_uv;
layout(location = 1) flat out float v_alpha;
#endif

layout(push_constant) uniform ShadowPass {
    mat4 view_projection;
} pass;

void main() {
    mat4 model = mat4(in_model0, in_model1, in_model2, in_model3);
#ifdef ALPHA_MASK
    v_uv = in_uv;
    v_alpha = in_color.a;
#endif
    gl_Position = pass.view_projection * (model * vec4(in_position, 1.0));
}
