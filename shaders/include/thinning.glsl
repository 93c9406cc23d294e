// Stochastic thinning (Cook, Halstead, Planck & Ryu 2007), shared by the level-of-detail pass and
// the deep-opacity walk so that every view thins by the same per-strand key: a strand of projected
// width w (the view's pixels or texels) under the threshold lod_px is kept iff its key is below
// f = w / lod_px, and a kept one is widened by 1 / f, so expected coverage is preserved. The kept set
// only shrinks as f falls.
#ifndef FF_THINNING_GLSL
#define FF_THINNING_GLSL

uint thinning_hash(uint x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

// The strand's fixed key, uniform in [0, 1).
float thinning_key(uint strand) {
    return float(thinning_hash(strand * 0x9e3779b9u + 0x632be5abu) >> 8) * (1.0 / 16777216.0);
}

// The fraction of strands of width w kept (1: not thinned).
float thinning_fraction(float w, float lod_px) { return lod_px > 0.0 ? min(1.0, w / lod_px) : 1.0; }

#endif
