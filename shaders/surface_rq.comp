#version 460
#define FF_RAYQUERY 1
#extension GL_GOOGLE_include_directive : require
#include "surface.glsl"
