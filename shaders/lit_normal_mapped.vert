#version 450
// Normal-mapped meshes: the scene vertex stage with a tangent.
#define NORMAL_MAP
#include "lit_vert.glsl"
