#version 450
// Every mesh drawn by the scene renderer but points.
#include "lit_vert.glsl"
