#version 450
// Point meshes: the scene vertex stage with a point size.
#define POINTS
#include "lit_vert.glsl"
