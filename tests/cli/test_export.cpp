// filiform-export (apps/export_main.cpp): a scene with a .hair file of known points, thickness, transparency
// and colours and a plane; the exported arrays and header must hold exactly those values (placement applied),
// and a bad scene must exit non-zero with one error line naming the file and write no output.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace {

namespace fs = std::filesystem;
using ff::test::read_file;

struct ExportRun {
    int status = -1;
    std::string err;
};

// Quoted and followed by a space, to chain arguments.
std::string q(const fs::path& p) { return ff::cli_test::quoted(p) + ' '; }

ExportRun run_export(const fs::path& dir, const std::string& args) {
    fs::path err = dir / "stderr.txt";
    std::string cmd = ff::cli_test::quoted(ff::cli_test::app("filiform-export"));
    cmd += ' ';
    cmd += args;
    cmd += " 2>";
    cmd += ff::cli_test::quoted(err);
    cmd += ">/dev/null";
    int rc = std::system(cmd.c_str());
    return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, read_file(err)};
}

template <class T>
void put(std::string& s, T v) {
    s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// Two strands (3 and 4 points) with every per-point array present.
struct HairData {
    std::vector<float> points, thickness, transparency, color;
    std::vector<uint16_t> segments{2, 3};
};

HairData make_hair() {
    HairData h;
    for (int i = 0; i < 7; ++i) {
        h.points.insert(h.points.end(), {0.1f * i, 1.0f + 0.05f * i * i, -0.2f + 0.01f * i});
        h.thickness.push_back(0.001f * (i + 1));
        h.transparency.push_back(0.1f * i);
        h.color.insert(h.color.end(), {0.1f + 0.1f * i, 0.5f, 0.9f - 0.1f * i});
    }
    return h;
}

void write_hair(const fs::path& p, const HairData& h) {
    std::string s = "HAIR";
    put<uint32_t>(s, 2);
    put<uint32_t>(s, 7);
    put<uint32_t>(s, 0x1f);  // segments, points, thickness, transparency, colour
    put<uint32_t>(s, 0);
    put<float>(s, 0.5f);
    put<float>(s, 0.0f);
    for (float c : {0.2f, 0.2f, 0.2f}) put<float>(s, c);
    s.append(88, '\0');
    for (uint16_t v : h.segments) put(s, v);
    for (float v : h.points) put(s, v);
    for (float v : h.thickness) put(s, v);
    for (float v : h.transparency) put(s, v);
    for (float v : h.color) put(s, v);
    std::ofstream(p, std::ios::binary) << s;
}

struct Export {
    nlohmann::json header;
    std::string data;
    template <class T>
    std::vector<T> array(const std::string& name) const {
        const auto& a = header.at("arrays").at(name);
        size_t n = 1;
        for (auto d : a.at("shape")) n *= d.get<size_t>();
        size_t off = a.at("offset").get<size_t>();
        EXPECT_EQ(off % 16, 0u) << name;
        EXPECT_LE(off + n * sizeof(T), data.size()) << name;
        std::vector<T> v(n);
        if (n && off + n * sizeof(T) <= data.size()) std::memcpy(v.data(), data.data() + off, n * sizeof(T));
        return v;
    }
};

Export read_export(const fs::path& p) {
    Export e;
    e.data = read_file(p);
    EXPECT_GE(e.data.size(), 16u);
    EXPECT_EQ(e.data.substr(0, 8), "FFEXPORT");
    uint64_t len = 0;
    std::memcpy(&len, e.data.data() + 8, 8);
    e.header = nlohmann::json::parse(e.data.substr(16, len));
    return e;
}

class Export_ : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = ff::cli_test::fresh_test_dir("export");
        fs::create_directories(dir_ / "out");
    }
    void TearDown() override {
        if (!HasFailure()) fs::remove_all(dir_);
    }
    fs::path dir_;
};

const char* scene_text =
    R"({"camera": {"eye": [0, 1, 3], "target": [0, 1, 0], "fov_y": 30, "width": 64, "height": 48},
        "background": [0.1, 0.2, 0.3, 0.5], "ambient": [0.05, 0.06, 0.07],
        "lights": [{"type": "directional", "direction": [0, -2, 0], "color": [1, 0.5, 0.25], "intensity": 2},
                   {"type": "spot", "position": [1, 3, 1], "direction": [-1, -3, -1], "cone_deg": 20}],
        "meshes": [{"shape": "plane", "size": [2, 4], "color": [0.4, 0.5, 0.6], "translate": [0, -1, 0]}],
        "hair": [{"file": "h.hair", "scale": 2, "translate": [1, 0, 0], "specular": [0.3, 0.2, 0.1],
                  "shininess": 50, "shift_deg": 5, "ambient": [0.01, 0.02, 0.03]}]})";

TEST_F(Export_, ArraysHoldTheSceneExactly) {
    HairData h = make_hair();
    write_hair(dir_ / "h.hair", h);
    std::ofstream(dir_ / "s.json") << scene_text;
    const fs::path out = dir_ / "out" / "s.ffx";
    ExportRun r = run_export(dir_, q(dir_ / "s.json") + q(out) + "-q");
    ASSERT_EQ(r.status, 0) << r.err;
    Export e = read_export(out);
    const auto& hd = e.header;
    EXPECT_EQ(hd.at("format"), "filiform-export");
    EXPECT_EQ(hd.at("camera").at("width"), 64);
    EXPECT_EQ(hd.at("background").at(3).get<float>(), 0.5f);
    ASSERT_EQ(hd.at("lights").size(), 2u);
    EXPECT_EQ(hd.at("lights").at(0).at("type"), "directional");
    EXPECT_FLOAT_EQ(hd.at("lights").at(0).at("direction").at(1).get<float>(), -1.0f);  // normalized
    EXPECT_FLOAT_EQ(hd.at("lights").at(0).at("radiance").at(1).get<float>(), 1.0f);  // color * intensity
    EXPECT_EQ(hd.at("lights").at(1).at("type"), "spot");
    EXPECT_FLOAT_EQ(hd.at("lights").at(1).at("cos_cone").get<float>(), std::cos(20.0f * 3.14159265f / 180.0f));
    ASSERT_EQ(hd.at("hair_materials").size(), 1u);
    EXPECT_FLOAT_EQ(hd.at("hair_materials").at(0).at("shininess").get<float>(), 50.0f);
    EXPECT_FLOAT_EQ(hd.at("hair_materials").at(0).at("ambient").at(2).get<float>(), 0.03f);

    EXPECT_EQ(e.array<uint32_t>("strand_first"), (std::vector<uint32_t>{0, 3, 7}));
    EXPECT_EQ(e.array<uint32_t>("strand_material"), (std::vector<uint32_t>{0, 0}));
    auto pts = e.array<float>("strand_points");
    auto thick = e.array<float>("strand_thickness");
    auto opac = e.array<float>("strand_opacity");
    auto col = e.array<float>("strand_color");
    ASSERT_EQ(pts.size(), 21u);
    ASSERT_EQ(thick.size(), 7u);
    ASSERT_EQ(opac.size(), 7u);
    ASSERT_EQ(col.size(), 21u);
    for (size_t i = 0; i < 7; ++i) {
        for (int k = 0; k < 3; ++k) {
            // world = local * scale + translate
            EXPECT_FLOAT_EQ(pts[3 * i + k], h.points[3 * i + k] * 2.0f + (k == 0 ? 1.0f : 0.0f)) << i << "," << k;
            EXPECT_FLOAT_EQ(col[3 * i + k], h.color[3 * i + k]) << i;
        }
        EXPECT_FLOAT_EQ(thick[i], h.thickness[i] * 2.0f) << i;  // a file's own thickness is scaled
        EXPECT_FLOAT_EQ(opac[i], 1.0f - h.transparency[i]) << i;
    }
    // The plane: 2 triangles, normals +Y, placed 1 below the origin, albedo from the scene.
    ASSERT_EQ(hd.at("meshes").size(), 1u);
    EXPECT_FLOAT_EQ(hd.at("meshes").at(0).at("albedo").at(1).get<float>(), 0.5f);
    auto idx = e.array<uint32_t>("mesh_indices");
    auto pos = e.array<float>("mesh_positions");
    auto nrm = e.array<float>("mesh_normals");
    EXPECT_EQ(idx.size(), 6u);
    ASSERT_EQ(pos.size(), nrm.size());
    ASSERT_FALSE(pos.empty());
    for (size_t v = 0; v < pos.size() / 3; ++v) {
        EXPECT_FLOAT_EQ(pos[3 * v + 1], -1.0f);
        EXPECT_FLOAT_EQ(std::abs(pos[3 * v]), 1.0f);
        EXPECT_FLOAT_EQ(std::abs(pos[3 * v + 2]), 2.0f);
        EXPECT_FLOAT_EQ(nrm[3 * v + 1], 1.0f);
    }
    for (uint32_t i : idx) EXPECT_LT(i, pos.size() / 3);
    EXPECT_EQ(hd.at("counts").at("segments"), 5);
}

TEST_F(Export_, BadSceneFailsWithNoOutput) {
    std::ofstream(dir_ / "bad.json") << R"({"lights": [{"type": "spot", "cone_deg": 95}]})";
    const fs::path out = dir_ / "out" / "bad.ffx";
    ExportRun r = run_export(dir_, q(dir_ / "bad.json") + q(out));
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("cone_deg"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(dir_ / "out"));  // no output, no temporary
}

TEST_F(Export_, MissingHairFileFailsWithNoOutput) {
    std::ofstream(dir_ / "s.json") << scene_text;  // h.hair is not there
    const fs::path out = dir_ / "out" / "s.ffx";
    ExportRun r = run_export(dir_, q(dir_ / "s.json") + q(out));
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find("h.hair"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(dir_ / "out"));
}

TEST_F(Export_, UnwritableOutputNamesTheFile) {
    HairData h = make_hair();
    write_hair(dir_ / "h.hair", h);
    std::ofstream(dir_ / "s.json") << scene_text;
    const fs::path out = dir_ / "missing_folder" / "s.ffx";
    ExportRun r = run_export(dir_, q(dir_ / "s.json") + q(out));
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find("s.ffx"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
}

}  // namespace
