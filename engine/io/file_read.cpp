#include "io/file_read.h"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace ff {
namespace {

std::string kind_of(mode_t mode) {
    if (S_ISREG(mode)) return "a regular file";
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a regular file";
}

struct Fd {
    int fd = -1;
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
};

std::string not_regular(mode_t mode) { return "cannot open: " + kind_of(mode) + ", not a regular file"; }

}  // namespace

std::string file_kind(const std::filesystem::path& path) {
    struct stat st {};
    if (path.native().find('\0') != std::string::npos || ::stat(path.c_str(), &st) != 0) return "missing";
    return kind_of(st.st_mode);
}

Result<std::vector<unsigned char>> read_regular_file(const std::filesystem::path& path, uint64_t max_bytes) {
    // A NUL would silently cut the name short (a glTF URI "%00.bin" names the folder itself).
    if (path.native().find('\0') != std::string::npos) return fail("cannot open: the file name contains a NUL byte");
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0)
        return fail(std::string("cannot open: ") + std::strerror(errno));
    // Checked before opening: opening a device can have effects of its own, and a FIFO's open blocks.
    if (!S_ISREG(st.st_mode)) return fail(not_regular(st.st_mode));

    Fd f;
    f.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
    if (f.fd < 0) return fail(std::string("cannot open: ") + std::strerror(errno));
    if (::fstat(f.fd, &st) != 0) return fail(std::string("cannot open: ") + std::strerror(errno));
    if (!S_ISREG(st.st_mode)) return fail(not_regular(st.st_mode));  // replaced since the stat above
    auto too_large = [&](uint64_t n) {
        return fail("too large: " + std::to_string(n) + " bytes, more than the limit of " + std::to_string(max_bytes));
    };
    if (uint64_t(st.st_size) > max_bytes) return too_large(uint64_t(st.st_size));

    // The size is a hint only (files under /proc report 0, a file may grow while read): read until the end,
    // never past the limit.
    std::vector<unsigned char> bytes;
    bytes.resize(size_t(st.st_size) + 1);  // one more, so that the end is found without growing
    size_t used = 0;
    for (;;) {
        if (used == bytes.size()) {
            if (used > max_bytes) return too_large(used);
            bytes.resize(std::min<uint64_t>(max_bytes + 1, std::max<uint64_t>(used * 2, 4096)));
        }
        ssize_t n = ::read(f.fd, bytes.data() + used, bytes.size() - used);
        if (n < 0) {
            if (errno == EINTR) continue;
            return fail(std::string("cannot read: ") + std::strerror(errno));
        }
        if (n == 0) break;
        used += size_t(n);
    }
    if (used > max_bytes) return too_large(used);
    bytes.resize(used);
    return bytes;
}

}  // namespace ff
