// Frame output through OpenImageIO. The PNG path does its own sRGB encoding and alpha de-association (and tells
// OIIO that the data is already unassociated) so the result does not depend on OIIO's conversion choices.
#include "io/image_io.h"

#include "core/text.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <string>
#include <system_error>

namespace ff {
namespace {

namespace fs = std::filesystem;

enum class Format { png, exr, unknown };

Format format_of(const fs::path& path) {
    std::string ext = path.extension().string();
    std::ranges::transform(ext, ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".png") return Format::png;
    if (ext == ".exr") return Format::exr;
    return Format::unknown;
}

// OIIO keeps errors per object and globally; fetching them also clears them, which stops OIIO from printing
// "pending error" complaints when the object is destroyed.
template <class T>
std::string oiio_error(const T* obj) {
    std::string e = obj ? obj->geterror() : std::string();
    std::string global = OIIO::geterror();
    if (e.empty()) e = global;
    if (e.empty()) e = "unknown OpenImageIO error";
    std::ranges::replace(e, '\n', ' ');
    return e;
}

float clamp01(float v) { return std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f); }
uint8_t to_u8(float v01) { return static_cast<uint8_t>(std::lround(v01 * 255.0f)); }

std::vector<uint8_t> encode_png_pixels(const FrameImage& frame) {
    std::vector<uint8_t> px(frame.rgba.size() * 4);
    for (size_t i = 0; i < frame.rgba.size(); ++i) {
        glm::vec4 p = frame.rgba[i];
        float a = clamp01(p.a);
        // PNG stores straight alpha. Where nothing covers the pixel the colour is kept as is (normally zero).
        glm::vec3 c = a > 0.0f ? glm::vec3(p) / a : glm::vec3(p);
        for (int k = 0; k < 3; ++k) px[i * 4 + k] = to_u8(srgb_encode(clamp01(c[k])));
        px[i * 4 + 3] = to_u8(a);
    }
    return px;
}

Result<void> write_with_oiio(const fs::path& final_path, const fs::path& temp_path, const FrameImage& frame,
                             Format format, const std::vector<ImageLayer>& layers) {
    const std::string name = final_path.string();
    auto out = OIIO::ImageOutput::create(final_path.string());
    if (!out) return fail(name + ": cannot write: " + oiio_error<OIIO::ImageOutput>(nullptr));

    const int w = int(frame.width), h = int(frame.height);
    OIIO::ImageSpec spec;
    std::vector<uint8_t> png_pixels;
    std::vector<float> exr_pixels;
    const void* data = nullptr;
    OIIO::TypeDesc type;
    if (format == Format::png) {
        spec = OIIO::ImageSpec(w, h, 4, OIIO::TypeDesc::UINT8);
        spec.alpha_channel = 3;
        spec.attribute("oiio:UnassociatedAlpha", 1);  // already de-associated above; OIIO must not do it again
        spec.attribute("oiio:ColorSpace", "sRGB");
        png_pixels = encode_png_pixels(frame);
        data = png_pixels.data();
        type = OIIO::TypeDesc::UINT8;
    } else {
        const bool with_z = !frame.depth.empty();
        const int base = with_z ? 5 : 4, nch = base + 4 * int(layers.size());
        spec = OIIO::ImageSpec(w, h, nch, OIIO::TypeDesc::FLOAT);
        spec.channelnames = {"R", "G", "B", "A"};
        if (with_z) spec.channelnames.push_back("Z");
        for (const ImageLayer& l : layers) {
            if (!l.image || l.image->width != frame.width || l.image->height != frame.height)
                return fail(name + ": cannot write: layer " + quote_value(l.name) + " is not the image's size");
            for (const char* c : {".R", ".G", ".B", ".A"}) spec.channelnames.push_back(l.name + c);
        }
        spec.alpha_channel = 3;
        spec.z_channel = with_z ? 4 : -1;
        spec.attribute("oiio:ColorSpace", "Linear");
        spec.attribute("compression", "zip");  // lossless
        exr_pixels.resize(frame.rgba.size() * size_t(nch));
        for (size_t i = 0; i < frame.rgba.size(); ++i) {
            for (int k = 0; k < 4; ++k) exr_pixels[i * nch + k] = frame.rgba[i][k];
            if (with_z) exr_pixels[i * nch + 4] = frame.depth[i];
            for (size_t l = 0; l < layers.size(); ++l)
                for (int k = 0; k < 4; ++k) exr_pixels[i * nch + base + 4 * l + k] = layers[l].image->rgba[i][k];
        }
        data = exr_pixels.data();
        type = OIIO::TypeDesc::FLOAT;
    }

    if (!out->open(temp_path.string(), spec)) return fail(name + ": cannot write: " + oiio_error(out.get()));
    bool ok = out->write_image(type, data);
    std::string err = ok ? std::string() : oiio_error(out.get());
    // close() flushes; a full disk shows up here, so its result matters as much as write_image's.
    if (!out->close() && ok) {
        ok = false;
        err = oiio_error(out.get());
    }
    if (!ok) return fail(name + ": cannot write: " + err);
    return {};
}

}  // namespace

Result<void> check_frame_path(const std::filesystem::path& path) {
    if (format_of(path) == Format::unknown)
        return fail(path.string() + ": cannot write: unsupported image extension \"" + path.extension().string() +
                    "\" (expected .png or .exr)");
    return check_output_path(path);
}

Result<void> write_frame(const std::filesystem::path& path, const FrameImage& frame) {
    FF_TRY(staged, stage_frame(path, frame));
    return staged.commit();
}

Result<StagedFile> stage_frame(const std::filesystem::path& path, const FrameImage& frame,
                               const std::vector<ImageLayer>& layers) {
    const std::string name = path.string();
    const Format format = format_of(path);
    if (format == Format::unknown)
        return fail(name + ": cannot write: unsupported image extension \"" + path.extension().string() +
                    "\" (expected .png or .exr)");
    if (frame.width == 0 || frame.height == 0 || frame.width > uint32_t(INT_MAX) || frame.height > uint32_t(INT_MAX))
        return fail(name + ": cannot write: invalid frame size " + std::to_string(frame.width) + "x" +
                    std::to_string(frame.height));
    const size_t pixels = size_t(frame.width) * frame.height;
    if (frame.rgba.size() != pixels)
        return fail(name + ": cannot write: the frame has " + std::to_string(frame.rgba.size()) +
                    " colour values for " + std::to_string(pixels) + " pixels");
    if (!frame.depth.empty() && frame.depth.size() != pixels)
        return fail(name + ": cannot write: the frame has " + std::to_string(frame.depth.size()) +
                    " depth values for " + std::to_string(pixels) + " pixels");

    std::error_code ec;
    const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    if (!fs::is_directory(dir, ec))
        return fail(name + ": cannot write: the folder " + dir.string() + " does not exist");
    if (fs::is_directory(path, ec)) return fail(name + ": cannot write: it is a folder");

    StagedFile staged(path);
    if (!layers.empty() && format != Format::exr)
        return fail(name + ": cannot write: layers (--aovs) need an .exr");
    if (auto r = write_with_oiio(path, staged.temp_path(), frame, format, layers); !r) return std::unexpected(r.error());
    return staged;
}

Result<FrameImage> read_frame(const std::filesystem::path& path) {
    const std::string name = path.string();
    const Format format = format_of(path);
    if (format == Format::unknown)
        return fail(name + ": cannot read: unsupported image extension \"" + path.extension().string() +
                    "\" (expected .png or .exr)");

    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);  // raw straight-alpha PNG values; associated below, in linear
    auto in = OIIO::ImageInput::open(path.string(), &config);
    if (!in) return fail(name + ": cannot read: " + oiio_error<OIIO::ImageInput>(nullptr));
    const OIIO::ImageSpec& spec = in->spec();
    const int nch = spec.nchannels;
    if (spec.width <= 0 || spec.height <= 0 || spec.depth != 1 || nch <= 0)
        return fail(name + ": cannot read: unsupported image layout");
    const size_t pixels = size_t(spec.width) * size_t(spec.height);

    std::vector<float> data(pixels * size_t(nch));
    if (!in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, data.data()))
        return fail(name + ": cannot read: " + oiio_error(in.get()));
    in->close();

    auto channel = [&](const char* n) {
        auto it = std::ranges::find(spec.channelnames, std::string(n));
        return it == spec.channelnames.end() ? -1 : int(it - spec.channelnames.begin());
    };
    int r = channel("R"), g = channel("G"), b = channel("B");
    if (r < 0 || g < 0 || b < 0) {  // gray: Y, or whatever the first channel is
        int y = channel("Y");
        r = g = b = y >= 0 ? y : 0;
    }
    int a = spec.alpha_channel >= 0 ? spec.alpha_channel : channel("A");
    int z = format == Format::exr ? (spec.z_channel >= 0 ? spec.z_channel : channel("Z")) : -1;

    FrameImage frame;
    frame.width = uint32_t(spec.width);
    frame.height = uint32_t(spec.height);
    frame.rgba.resize(pixels);
    if (z >= 0) frame.depth.resize(pixels);
    for (size_t i = 0; i < pixels; ++i) {
        const float* p = &data[i * size_t(nch)];
        glm::vec4 c(p[r], p[g], p[b], a >= 0 ? p[a] : 1.0f);
        if (format == Format::png) {
            for (int k = 0; k < 3; ++k) c[k] = srgb_decode(c[k]) * c.a;
        }
        frame.rgba[i] = c;
        if (z >= 0) frame.depth[i] = p[z];
    }
    return frame;
}

}  // namespace ff
