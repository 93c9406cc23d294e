// Camera conventions (README): right-handed, Y up; row 0 is the top of the image; a pixel (x, y)
// covers the square [x, x + 1] x [y, y + 1] in pixel coordinates.
#ifndef FF_CAMERA_GLSL
#define FF_CAMERA_GLSL

// Direction of the primary ray through pixel-space point px (unit length).
vec3 camera_ray(GpuCamera cam, vec2 px) {
    vec2 ndc = vec2(2.0 * px.x / float(cam.size.x) - 1.0, 1.0 - 2.0 * px.y / float(cam.size.y));
    float t = cam.eye.w;
    return normalize(cam.forward.xyz + ndc.x * t * cam.forward.w * cam.right.xyz + ndc.y * t * cam.up.xyz);
}

// World point -> (pixel x, pixel y, view depth along forward).
vec3 camera_project(GpuCamera cam, vec3 p) {
    vec3 rel = p - cam.eye.xyz;
    float z = dot(rel, cam.forward.xyz);
    float t = cam.eye.w;
    float sx = dot(rel, cam.right.xyz) / (z * t * cam.forward.w);
    float sy = dot(rel, cam.up.xyz) / (z * t);
    return vec3((sx + 1.0) * 0.5 * float(cam.size.x), (1.0 - sy) * 0.5 * float(cam.size.y), z);
}

// Pixels per world unit at view depth z (vertical focal length in pixels / z).
float camera_pixels_per_unit(GpuCamera cam, float z) { return 0.5 * float(cam.size.y) / (cam.eye.w * z); }

#endif
