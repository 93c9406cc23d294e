#include "io/deep_image.h"

#include <OpenImageIO/deepdata.h>
#include <OpenImageIO/imageio.h>

#include <limits>

namespace ff {

namespace {

const char* channel_names[6] = {"R", "G", "B", "A", "Z", "ZBack"};

OIIO::ImageSpec deep_spec(uint32_t w, uint32_t h) {
    OIIO::ImageSpec spec(int(w), int(h), 6, OIIO::TypeDesc::FLOAT);
    spec.channelnames.assign(channel_names, channel_names + 6);
    spec.alpha_channel = 3;
    spec.z_channel = 4;
    spec.deep = true;
    spec.attribute("compression", "zips");  // lossless; deep scanlines take only per-line compressions
    return spec;
}

}  // namespace

Result<StagedFile> stage_deep(const std::filesystem::path& path, const DeepImage& image) {
    const std::string name = path.string();
    if (path.extension() != ".exr") return fail(name + ": cannot write: a deep image is an .exr");
    if (image.width == 0 || image.height == 0 || image.pixel_count() != size_t(image.width) * image.height)
        return fail(name + ": cannot write: invalid deep image");
    StagedFile staged(path);
    auto out = OIIO::ImageOutput::create(name);
    if (!out || !out->supports("deepdata")) return fail(name + ": cannot write: OpenImageIO has no deep EXR writer");
    OIIO::ImageSpec spec = deep_spec(image.width, image.height);
    OIIO::DeepData dd;
    dd.init(spec);
    std::vector<unsigned int> counts(image.pixel_count());
    for (size_t p = 0; p < counts.size(); ++p) counts[p] = image.first[p + 1] - image.first[p];
    dd.set_all_samples(counts);
    for (size_t p = 0; p < counts.size(); ++p)
        for (uint32_t s = 0; s < counts[p]; ++s) {
            const DeepSample& d = image.samples[image.first[p] + s];
            for (int c = 0; c < 4; ++c) dd.set_deep_value(int64_t(p), c, int(s), d.rgba[c]);
            dd.set_deep_value(int64_t(p), 4, int(s), d.z);
            dd.set_deep_value(int64_t(p), 5, int(s), d.zback);
        }
    if (!out->open(staged.temp_path().string(), spec)) return fail(name + ": cannot write: " + out->geterror());
    bool ok = out->write_deep_image(dd);
    std::string err = ok ? std::string() : out->geterror();
    if (!out->close() && ok) {
        ok = false;
        err = out->geterror();
    }
    if (!ok) return fail(name + ": cannot write: " + err);
    return staged;
}

Result<DeepImage> read_deep(const std::filesystem::path& path) {
    const std::string name = path.string();
    auto in = OIIO::ImageInput::open(name);
    if (!in) return fail(name + ": cannot read: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (!spec.deep) return fail(name + ": not a deep image");
    int ch[6];
    for (int c = 0; c < 6; ++c) {
        ch[c] = spec.channelindex(channel_names[c]);
        if (ch[c] < 0) return fail(name + ": no " + channel_names[c] + " channel");
    }
    OIIO::DeepData dd;
    if (!in->read_native_deep_image(0, 0, dd)) return fail(name + ": cannot read: " + in->geterror());
    DeepImage img;
    img.width = uint32_t(spec.width);
    img.height = uint32_t(spec.height);
    const int64_t n = int64_t(img.width) * img.height;
    img.first.reserve(size_t(n) + 1);
    for (int64_t p = 0; p < n; ++p) {
        for (int s = 0; s < dd.samples(p); ++s) {
            DeepSample d;
            for (int c = 0; c < 4; ++c) d.rgba[c] = dd.deep_value(p, ch[c], s);
            d.z = dd.deep_value(p, ch[4], s);
            d.zback = dd.deep_value(p, ch[5], s);
            img.samples.push_back(d);
        }
        img.first.push_back(uint32_t(img.samples.size()));
    }
    return img;
}

FrameImage flatten(const DeepImage& image) {
    FrameImage f;
    f.width = image.width;
    f.height = image.height;
    f.rgba.assign(image.pixel_count(), glm::vec4(0.0f));
    f.depth.assign(image.pixel_count(), std::numeric_limits<float>::infinity());
    for (size_t p = 0; p < image.pixel_count(); ++p) {
        glm::vec4 acc(0.0f);
        float t = 1.0f;
        for (uint32_t s = image.first[p]; s < image.first[p + 1]; ++s) {
            acc += t * image.samples[s].rgba;
            t *= 1.0f - image.samples[s].rgba.a;
        }
        f.rgba[p] = acc;
        if (image.first[p + 1] > image.first[p]) f.depth[p] = image.samples[image.first[p]].z;
    }
    return f;
}

}  // namespace ff
