#version 450
// The casters of a shadow view (backend::batch::shadow): positions and the instances' model
// matrices only, the light's view-projection pushed per view. Depth is all it writes.
layout(location = 0) in vec3 in_position;
layout(location = 4) in vec4 in_model0;
layout(location = 5) in vec4 in_model1;
layout(location = 6) in vec4 in_model2;
layout(location = 7) in vec4 in_model3;

layout(push_constant) uniform ShadowPass {
    mat4 view_projection;
} pass;

void main() {
    mat4 model = mat4(in_model0, in_model1, in_model2, in_model3);
    gl_Position = pass.view_projection * (model * vec4(in_position, 1.0));
}
