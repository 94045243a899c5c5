#version 450
// Point meshes with vertex colours: a point size, colour interpolated.
#define POINTS
#define VERTEX_COLOR
#include "lit_vert.glsl"
