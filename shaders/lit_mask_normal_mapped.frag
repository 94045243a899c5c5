#version 450
// Normal-mapped alpha cut-out materials.
#define ALPHA_MASK
#define NORMAL_MAP
#include "lit_frag.glsl"
