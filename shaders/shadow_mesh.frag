#version 460
// Writes the linear normalized depth (the convention of every shadow buffer, see GpuLight).
layout(location = 0) in float v_depth;
void main() { gl_FragDepth = clamp(v_depth, 0.0, 1.0); }
