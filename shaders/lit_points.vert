#version 450
// Point meshes without vertex colours: the scene vertex stage with a point size.
#define POINTS
#include "lit_vert.glsl"
