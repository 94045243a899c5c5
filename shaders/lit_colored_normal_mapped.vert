#version 450
// Normal-mapped meshes with vertex colours: a tangent, colour interpolated.
#define VERTEX_COLOR
#define NORMAL_MAP
#include "lit_vert.glsl"
