#version 450
// Alpha cut-out materials (fragments below the material's threshold are discarded) on meshes
// without vertex colours.
#define ALPHA_MASK
#include "lit_frag.glsl"
