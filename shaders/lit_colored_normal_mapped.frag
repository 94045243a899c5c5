#version 450
// Normal-mapped materials on meshes with vertex colours.
#define VERTEX_COLOR
#define NORMAL_MAP
#include "lit_frag.glsl"
