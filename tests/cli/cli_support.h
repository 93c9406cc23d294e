// What the command-line tests share: where the apps are, shell quoting, a fresh folder per test. (What all the
// test binaries share is in tests/common/test_support.h, included from here.)
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "test_support.h"

namespace ff::cli_test {

namespace fs = std::filesystem;

// The built app `name` (filiform-render, filiform-view, filiform-export) under ff::test::bin_dir().
inline fs::path app(const char* name) { return test::bin_dir() / "apps" / name; }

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
