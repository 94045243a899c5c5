#version 450
// Every mesh drawn by the scene renderer but points and vertex-coloured meshes.
#include "lit_vert.glsl"
