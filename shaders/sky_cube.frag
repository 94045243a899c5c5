#version 450
// The cube-map sky (render::sky::Sky::CubeMap): the view direction looked up in the cube map,
// times a tint. Cube maps are laid out left-handed (as Vulkan and GL pick faces); lucerna is
// right-handed, so z is turned: the +Z face ("front") is what a camera looking down −Z, the
// default, sees, and every face appears unmirrored.
// The gradient's block, member for member (GL links the stages' blocks by name): zenith is
// the tint, horizon and ground are unused.
layout(push_constant) uniform SkyUniforms {
    mat4 inverse_view_projection;
    vec4 zenith; // the tint, linear rgb
    vec4 horizon;
    vec4 ground;
} sky;
layout(set = 0, binding = 0) uniform samplerCube sky_map;

layout(location = 0) in vec4 v_near;
layout(location = 1) in vec4 v_far;
layout(location = 0) out vec4 out_color;

void main() {
    vec3 direction = v_far.xyz / v_far.w - v_near.xyz / v_near.w;
    out_color = vec4(texture(sky_map, vec3(direction.xy, -direction.z)).rgb * sky.zenith.rgb, 1.0);
}
