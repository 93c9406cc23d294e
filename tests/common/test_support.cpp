#include "test_support.h"

#include <stdlib.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#ifndef FF_TEST_SOURCE_DIR
#error "FF_TEST_SOURCE_DIR (the repository's root) must be defined by tests/CMakeLists.txt"
#endif

namespace ff::test {

namespace {

// The value of environment variable `name`, or nullptr when it is unset or empty.
const char* env(const char* name) {
    const char* v = std::getenv(name);
    return v && *v ? v : nullptr;
}

// "<suite>_<test>" of the running test with anything but [A-Za-z0-9_-] made '_' (parameterized names hold
// '/'), shortened so that the folder's name stays well under NAME_MAX; "notest" outside a test.
std::string test_tag() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string tag = info ? std::string(info->test_suite_name()) + "_" + info->name() : "notest";
    for (char& c : tag)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
    if (tag.size() > 96) tag.resize(96);
    return tag;
}

}  // namespace

TempDir::TempDir() {
    std::string templ = (fs::temp_directory_path() / ("ff_" + test_tag() + "_XXXXXX")).string();
    if (::mkdtemp(templ.data()) == nullptr)
        throw std::runtime_error("TempDir: mkdtemp(" + templ + "): " + std::strerror(errno));
    path_ = templ;
}

TempDir::~TempDir() {
    std::error_code ec;
    // A test may leave a folder without write or search permission (permission tests); give them back so
    // that remove_all can empty it.
    for (auto it = fs::recursive_directory_iterator(path_, fs::directory_options::skip_permission_denied, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        std::error_code ignored;
        if (it->is_directory(ignored) && !it->is_symlink(ignored))
            fs::permissions(it->path(), fs::perms::owner_all, fs::perm_options::add, ignored);
    }
    fs::remove_all(path_, ec);
}

fs::path TempDir::write(const fs::path& rel, std::string_view bytes) const {
    fs::path p = path_ / rel;
    fs::create_directories(p.parent_path());
    write_file(p, bytes);
    return p;
}

size_t TempDir::entries() const {
    return size_t(std::distance(fs::directory_iterator(path_), fs::directory_iterator()));
}

void write_file(const fs::path& path, std::string_view bytes) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(bytes.data(), std::streamsize(bytes.size()));
    f.close();
    if (!f) throw std::runtime_error("write_file: cannot write " + path.string());
}

void write_file(const fs::path& path, const std::vector<uint8_t>& bytes) {
    write_file(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

std::string read_file(const fs::path& path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

fs::path source_dir() {
    if (const char* d = env("FF_SOURCE_DIR")) return d;
    return FF_TEST_SOURCE_DIR;
}

fs::path bin_dir() {
    if (const char* d = env("FF_BIN_DIR")) return d;
    return fs::read_symlink("/proc/self/exe").parent_path().parent_path();
}

fs::path data_dir() {
    if (const char* d = env("FF_DATA_DIR")) return d;
    return (source_dir() / ".." / "shared" / "data").lexically_normal();
}

std::string missing_file_reason(const fs::path& path) {
    std::error_code ec;
    if (fs::exists(path, ec)) return "";
    const fs::path data = data_dir();
    const fs::path rel = path.lexically_normal().lexically_relative(data.lexically_normal());
    const bool in_data = !rel.empty() && *rel.begin() != "..";
    std::string msg = (in_data ? "data file " : "file ") + path.string() + " not found";
    if (in_data && !fs::is_directory(data, ec))
        msg += " (the data folder " + data.string() + " does not exist)";
    if (in_data) msg += "; set FF_DATA_DIR to the folder of the sample data";
    return msg;
}

}  // namespace ff::test
