// What the command-line tests share: where the apps are, shell quoting, a fresh folder per test. (What all the
// test binaries share is in tests/common/test_support.h, included from here.)
#pragma once

#include <sys/resource.h>
#include <sys/wait.h>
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

// Runs a shell command as std::system does and returns its raw status; *peak_kib is the largest resident set of
// any process of that command's tree (Linux carries a waited-for child's largest descendant up to its parent),
// measured in a fresh intermediate process, so that earlier commands of the test binary do not count. Under
// AddressSanitizer (ASAN_OPTIONS set) the command runs without ASan's quarantine, which keeps freed memory
// resident on purpose and would read as growth; LeakSanitizer still checks every run.
inline int system_with_peak(const std::string& cmd, long* peak_kib) {
    int fds[2];
    if (pipe(fds) != 0) return -1;
    const pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        if (const char* asan = std::getenv("ASAN_OPTIONS"); asan && *asan)
            setenv("ASAN_OPTIONS", (std::string(asan) + ":quarantine_size_mb=0:thread_local_quarantine_size_kb=0").c_str(), 1);
        long out[2] = {std::system(cmd.c_str()), 0};
        rusage u{};
        getrusage(RUSAGE_CHILDREN, &u);
        out[1] = u.ru_maxrss;
        ssize_t n = write(fds[1], out, sizeof out);
        _exit(n == sizeof out ? 0 : 1);
    }
    close(fds[1]);
    long in[2] = {-1, 0};
    ssize_t n = pid > 0 ? read(fds[0], in, sizeof in) : -1;
    close(fds[0]);
    if (pid > 0) waitpid(pid, nullptr, 0);
    if (n != sizeof in) return -1;
    *peak_kib = in[1];
    return int(in[0]);
}

}  // namespace ff::cli_test
