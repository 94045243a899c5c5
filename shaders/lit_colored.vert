#version 450
// Meshes with vertex colours: the scene vertex stage, colour interpolated.
#define VERTEX_COLOR
#include "lit_vert.glsl"
