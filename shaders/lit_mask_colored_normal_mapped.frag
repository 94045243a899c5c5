#version 450
// Normal-mapped alpha cut-out materials on meshes with vertex colours.
#define ALPHA_MASK
#define VERTEX_COLOR
#define NORMAL_MAP
#include "lit_frag.glsl"
