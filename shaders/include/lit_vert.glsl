// The body of lit.vert, lit_points.vert, their _colored variants (VERTEX_COLOR) and the
// _normal_mapped ones (NORMAL_MAP: a tangent in and out), the vertex stage of every mesh the
// scene renderer draws: per-vertex attributes (absent ones come from a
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
layout(location = 8) in vec4 in_color; // material diffuse × tint: linear, alpha (per instance)
#ifdef POINTS
layout(location = 9) in float in_point_size; // pixels, one value per draw
#endif
#ifdef NORMAL_MAP
layout(location = 10) in vec4 in_tangent; // xyz along +u, w the bitangent's sign (MikkTSpace)
#endif

// Three outputs, none left unwritten: llvmpipe stores and sets up every declared output per
// vertex and per triangle, written or not (two unwritten ones cost a fifth more first-level
// cache misses per frame on the sphere), so the uv rides in the w components, written only
// where a map reads it.
layout(location = 0) out vec4 v_world;  // xyz world position, w u (textured variants)
layout(location = 1) out vec4 v_normal; // xyz world normal, w v (textured variants)
// Linear: the instance's colour, × the vertex colour in the VERTEX_COLOR variants (the only
// ones that interpolate it: flat costs llvmpipe nothing per fragment).
#ifdef VERTEX_COLOR
layout(location = 2) out vec4 v_color;
#else
layout(location = 2) flat out vec4 v_color;
#endif
#ifdef NORMAL_MAP
layout(location = 3) out vec4 v_tangent; // xyz world tangent, w the bitangent's sign
#endif

// The constants of lit_frag.glsl (backend::batch::PipelineKey::specialization).
layout(constant_id = 0) const bool HAS_DIFFUSE_MAP = true;
layout(constant_id = 1) const bool HAS_SPECULAR_MAP = true;
layout(constant_id = 2) const bool HAS_EMISSIVE_MAP = true;
layout(constant_id = 16) const bool HAS_OCCLUSION_MAP = true;

void main() {
    mat4 model = mat4(in_model0, in_model1, in_model2, in_model3);
    vec4 world = model * vec4(in_position, 1.0);
    v_world.xyz = world.xyz;
    // The normal matrix is the inverse transpose of the model's 3×3, which is its cofactor matrix
    // over the determinant; the determinant's size does not matter (the fragment stage
    // normalises), only its sign (mirroring transforms). Three cross products instead of a
    // general inverse: the vertex stage is a third of the lit frame on llvmpipe.
    mat3 m = mat3(model);
    mat3 cofactor = mat3(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
    float handedness = sign(dot(m[0], cofactor[0]));
    v_normal.xyz = cofactor * in_normal * handedness;
#ifdef NORMAL_MAP
    // Tangents lie in the surface: they move with the model matrix itself. A mirroring model
    // flips the frame's handedness, so the bitangent's sign flips with it.
    v_tangent = vec4(m * in_tangent.xyz, in_tangent.w * handedness);
#endif
#ifdef VERTEX_COLOR
    v_color = in_vertex_color * in_color;
#else
    v_color = in_color;
#endif
#ifdef NORMAL_MAP
    const bool NEEDS_UV = true;
#else
    const bool NEEDS_UV = HAS_DIFFUSE_MAP || HAS_SPECULAR_MAP || HAS_EMISSIVE_MAP || HAS_OCCLUSION_MAP;
#endif
    if (NEEDS_UV) {
        v_world.w = in_uv.x;
        v_normal.w = in_uv.y;
    }
#ifdef POINTS
    gl_PointSize = in_point_size; // only point pipelines declare it: an output costs even unwritten
#endif
    gl_Position = frame.view_projection * world;
}
