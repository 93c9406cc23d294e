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

// Half width, in pixels, of the image of a round strand (a cylinder or a thin cone) of diameter `diameter`
// whose axis crosses screen point s (pixels, view depth s.z), measured along the unit screen direction n
// across the axis' image: the distance from the axis' image to the images of the two planes through the
// eye that touch the strand. That is the width at the axis point's depth, widened by
//   sqrt(1 + (n . (s - centre) / f)^2)  (f: focal length in pixels),
// i.e. by 1 / cos of the angle between the view axis and the view ray, measured across the strand: the
// silhouette of a round strand off the view axis is wider than its diameter's image there (2% at 15
// degrees, 41% at 45). Exact to first order in the strand's angular width (r / distance).
float camera_strand_half_width(GpuCamera cam, float diameter, vec3 s, vec2 n) {
    float f = 0.5 * float(cam.size.y) / cam.eye.w;
    float off = dot(n, s.xy - 0.5 * vec2(cam.size.xy)) / f;
    return 0.5 * diameter * camera_pixels_per_unit(cam, s.z) * sqrt(1.0 + off * off);
}

#endif
