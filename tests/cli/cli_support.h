// What the command-line tests share: where the apps are, shell quoting, a fresh folder per test.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace ff::cli_test {

namespace fs = std::filesystem;

// The built app `name` (filiform-render, filiform-view, filiform-export): FF_BIN_DIR from ctest, else the
// build folder above this test binary's folder.
inline fs::path app(const char* name) {
    if (const char* d = std::getenv("FF_BIN_DIR")) return fs::path(d) / "apps" / name;
    return fs::read_symlink("/proc/self/exe").parent_path().parent_path() / "apps" / name;
}

// Shell-quoted path (built by appending: "'" + std::string trips a GCC 12 -Wrestrict false positive).
inline std::string quoted(const fs::path& p) {
    std::string s(1, '\'');
    s += p.string();
    s += '\'';
    return s;
}

// A new, empty folder for the running test: TEMP/filiform-<prefix>-<pid>-<test name>.
inline fs::path fresh_test_dir(const std::string& prefix) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    fs::path dir = fs::temp_directory_path() / ("filiform-" + prefix + "-" + std::to_string(getpid()) + "-" + info->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

}  // namespace ff::cli_test
