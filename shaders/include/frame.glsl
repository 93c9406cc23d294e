// The per-frame uniform block, at binding 0 of every pass that renders.
#ifndef FF_FRAME_GLSL
#define FF_FRAME_GLSL
layout(set = 0, binding = FF_B_FRAME, std140) uniform FrameBlock { GpuFrame frame; };
#endif
