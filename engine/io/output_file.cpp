#include "io/output_file.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include "io/file_read.h"

namespace ff {
namespace {

namespace fs = std::filesystem;

constexpr size_t max_name_bytes = 255;  // NAME_MAX on Linux file systems

fs::path temp_name_for(const fs::path& path) {
    static std::atomic<uint64_t> counter{0};
    const std::string name = path.filename().string();
    std::string suffix = ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
    const std::string ext = path.extension().string();
    if (ext.size() <= 32) suffix += ext;  // image extensions are short; a long one would leave no room
    // A legal 250-byte name would give an illegal temporary one: keep as much of the name as fits. The pid and
    // counter still make the name unique, so no hash is needed. (Appended piece by piece: "." + std::string
    // trips a GCC 12 -Wrestrict false positive.)
    std::string temp(1, '.');
    if (1 + name.size() + suffix.size() <= max_name_bytes) {
        temp += name;
    } else {
        temp += name.substr(0, max_name_bytes - 2 - suffix.size());
        temp += '~';
    }
    temp += suffix;
    return path.parent_path() / temp;
}

std::string folder_of(const fs::path& path) {
    return path.parent_path().empty() ? std::string(".") : path.parent_path().string();
}

}  // namespace

StagedFile::StagedFile(fs::path final_path) : final_(std::move(final_path)), temp_(temp_name_for(final_)) {}

StagedFile::StagedFile(StagedFile&& other) noexcept
    : final_(std::move(other.final_)), temp_(std::move(other.temp_)), done_(other.done_) {
    other.done_ = true;
}

StagedFile::~StagedFile() {
    if (done_) return;
    std::error_code ec;
    fs::remove(temp_, ec);
}

Result<void> StagedFile::commit() {
    std::error_code ec;
    fs::rename(temp_, final_, ec);
    if (ec) return fail(final_.string() + ": cannot write: renaming the temporary file failed: " + ec.message());
    done_ = true;
    return {};
}

Result<void> check_output_path(const fs::path& path) {
    const std::string name = path.string();
    if (path.filename().empty()) return fail(name + ": cannot write: no file name");
    if (path.filename().string().size() > max_name_bytes)
        return fail(name + ": cannot write: the file name is longer than " + std::to_string(max_name_bytes) +
                    " bytes");
    std::error_code ec;
    const fs::path dir = folder_of(path);
    if (!fs::is_directory(dir, ec)) {
        const std::string kind = file_kind(dir);
        return fail(name + ": cannot write: the folder " + dir.string() +
                    (kind == "missing" ? " does not exist" : " is " + kind));
    }
    if (const std::string kind = file_kind(path); kind != "missing" && kind != "a regular file")
        return fail(name + ": cannot write: it is " + (kind == "a directory" ? std::string("a folder") : kind));
    // Create and remove a file where the output will be written: the only check that works for every reason
    // a folder may refuse files (permissions, a read-only mount, /proc, a full inode table).
    const fs::path probe = temp_name_for(path);
    int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0)
        return fail(name + ": cannot write: cannot create a file in the folder " + dir.string() + ": " +
                    std::strerror(errno));
    ::close(fd);
    ::unlink(probe.c_str());
    return {};
}

Result<StagedFile> stage_text(const fs::path& path, const std::string& text) {
    StagedFile file(path);
    const std::string name = path.string();
    std::FILE* f = std::fopen(file.temp_path().c_str(), "wb");
    if (!f) return fail(name + ": cannot write: " + std::strerror(errno));
    const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    const int saved = errno;
    // fclose flushes: a full disk shows up here as much as in fwrite.
    if (std::fclose(f) != 0 || !wrote) return fail(name + ": cannot write: " + std::strerror(wrote ? errno : saved));
    return file;
}

}  // namespace ff
