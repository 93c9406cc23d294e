// What every test binary (test_cpu, test_gpu, test_cli) shares: a private temporary folder, where the sample
// data, the sources and the build are, skipping a test whose data file is absent, reading a whole file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

namespace ff::test {

namespace fs = std::filesystem;

// A fresh, empty folder of the running test's own, made with mkdtemp under the system temporary folder
// ($TMPDIR, else /tmp) as ff_<suite>_<test>_XXXXXX, and removed with everything in it on destruction. Tests
// can therefore run in parallel (ctest -j, several processes) and leave nothing behind. Throws when the
// folder cannot be made (gtest reports that as a failure of the test).
class TempDir {
  public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    const fs::path& path() const { return path_; }

    // Writes `bytes` to path() / rel, making the folders on the way; returns the file's path.
    fs::path write(const fs::path& rel, std::string_view bytes) const;

    // How many entries the folder holds (not recursive).
    size_t entries() const;

  private:
    fs::path path_;
};

// Writes `bytes` to `path` (binary, truncating). Throws when the file cannot be written.
void write_file(const fs::path& path, std::string_view bytes);
void write_file(const fs::path& path, const std::vector<uint8_t>& bytes);

// The whole of the file at `path` as bytes; "" when it cannot be read.
std::string read_file(const fs::path& path);

// The repository's root: FF_SOURCE_DIR (ctest sets it), else the source folder this was configured from.
fs::path source_dir();

// The build folder: FF_BIN_DIR (ctest sets it), else the folder above the running test binary's folder
// (build/tests/test_cli -> build).
fs::path bin_dir();

// The sample data (fetched separately from the sources): FF_DATA_DIR when set, else
// <source_dir()>/../shared/data.
fs::path data_dir();

// Why a test that needs the file at `path` cannot run: "" when it exists, else a message naming the file and,
// when the data folder itself is absent, that folder.
std::string missing_file_reason(const fs::path& path);

}  // namespace ff::test

// Skips the calling test (GTEST_SKIP, so only in a test body or a fixture's SetUp) with a message naming the
// missing file when `path` does not exist, e.g. FF_REQUIRE_FILE(ff::test::data_dir() / "teapot.gltf").
#define FF_REQUIRE_FILE(path)                                                              \
    do {                                                                                   \
        const std::string ff_missing_reason_ = ::ff::test::missing_file_reason(path);      \
        if (!ff_missing_reason_.empty()) GTEST_SKIP() << ff_missing_reason_;               \
    } while (0)
