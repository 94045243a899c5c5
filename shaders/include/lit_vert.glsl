// The body of lit.vert and lit_points.vert, the vertex stage of every mesh the scene renderer
// draws: per-vertex attributes (absent ones come from a
// stride-0 default binding) and per-instance model matrices (vertex-only, so per-draw data never
// reaches the fragment stage, which is costly on lavapipe).
#include "frame.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec4 in_vertex_color;
layout(location = 3) in vec2 in_uv;
layout(location = 4) in vec4 in_model0;
layout(location = 5) in vec4 in_model1;
layout(location = 6) in vec4 in_model2;
layout(location = 7) in vec4 in_model3;
layout(location = 8) in vec4 in_params; // x: point size in pixels
layout(location = 9) in vec4 in_color;  // material diffuse × tint: linear, alpha (per instance)

layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec4 v_color;
layout(location = 3) out vec2 v_uv;
layout(location = 4) flat out vec4 v_instance_color;

// The constants of lit_frag.glsl (backend::batch::PipelineKey::specialization), so outputs no
// fragment reads are not written (each costs llvmpipe per vertex and per triangle); with vertex
// colours the instance's colour is multiplied in here, and the fragment reads one colour.
layout(constant_id = 0) const bool HAS_DIFFUSE_MAP = true;
layout(constant_id = 1) const bool HAS_SPECULAR_MAP = true;
layout(constant_id = 2) const bool HAS_VERTEX_COLOR = true;

void main() {
    mat4 model = mat4(in_model0, in_model1, in_model2, in_model3);
    vec4 world = model * vec4(in_position, 1.0);
    v_world = world.xyz;
    // The normal matrix is the inverse transpose of the model's 3×3, which is its cofactor matrix
    // over the determinant; the determinant's size does not matter (the fragment stage
    // normalises), only its sign (mirroring transforms). Three cross products instead of a
    // general inverse: the vertex stage is a third of the lit frame on llvmpipe.
    mat3 m = mat3(model);
    mat3 cofactor = mat3(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
    v_normal = cofactor * in_normal * sign(dot(m[0], cofactor[0]));
    // Each colour output is written only where the fragment stage reads it (the other is left
    // undefined and unread).
    if (HAS_VERTEX_COLOR) {
        v_color = in_vertex_color * in_color;
    } else {
        v_instance_color = in_color;
    }
    if (HAS_DIFFUSE_MAP || HAS_SPECULAR_MAP) {
        v_uv = in_uv;
    }
#ifdef POINTS
    gl_PointSize = in_params.x; // only point pipelines declare it: an output costs even unwritten
#endif
    gl_Position = frame.view_projection * world;
}
