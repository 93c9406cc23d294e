// Recoverable failures: input and environment errors travel as values and are reported once at the
// edge (CLI, viewer, test). Programming errors use FF_CHECK and abort with file and line.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <expected>
#include <string>
#include <utility>

namespace ff {

struct Error {
    std::string message;     // one line: "<file>: <field>: <what is wrong>"
    bool cancelled = false;  // the caller asked for the work to stop (Renderer::render's `proceed`)
};

template <class T>
using Result = std::expected<T, Error>;

inline std::unexpected<Error> fail(std::string message) { return std::unexpected(Error{std::move(message)}); }

[[noreturn]] inline void abort_check(const char* expr, const char* file, int line, const char* detail) {
    std::fprintf(stderr, "filiform: internal error at %s:%d: %s%s%s\n", file, line, expr, detail ? ": " : "",
                 detail ? detail : "");
    std::abort();
}

}  // namespace ff

#define FF_CHECK(expr)                                                        \
    do {                                                                      \
        if (!(expr)) ::ff::abort_check(#expr, __FILE__, __LINE__, nullptr);   \
    } while (0)

#define FF_CHECK_MSG(expr, msg)                                               \
    do {                                                                      \
        if (!(expr)) ::ff::abort_check(#expr, __FILE__, __LINE__, (msg));     \
    } while (0)

// Propagate an error from an expression returning Result<T>; yields the value otherwise.
#define FF_TRY(var, expr)                                    \
    auto var##_result = (expr);                              \
    if (!var##_result) return std::unexpected(var##_result.error()); \
    auto var = std::move(*var##_result)
