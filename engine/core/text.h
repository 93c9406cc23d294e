// Input text echoed in error messages. A message is one line read by a person in a terminal, so a value taken
// from a file or the command line is shortened, and escaped so that no newline, terminal escape sequence or
// invalid UTF-8 reaches the terminal.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace ff {

// How many characters (code points) of an input value a message shows before cutting it with "...".
constexpr size_t max_echoed_chars = 60;

// `s` made printable on one line: \n \r \t \" \\ as such, other control characters (C0, DEL, C1) and bytes that
// are not valid UTF-8 as \xHH; valid UTF-8 text otherwise unchanged. When `s` has more than `max_chars`
// characters, the first `max_chars` are kept and "..." is appended.
inline std::string escaped(std::string_view s, size_t max_chars = std::string_view::npos) {
    std::string out;
    auto hex = [&](unsigned char b) {
        static const char digits[] = "0123456789abcdef";
        out += "\\x";
        out += digits[b >> 4];
        out += digits[b & 15];
    };
    size_t chars = 0;
    for (size_t i = 0; i < s.size();) {
        if (chars == max_chars) {
            out += "...";
            break;
        }
        ++chars;
        const unsigned char c = static_cast<unsigned char>(s[i]);
        if (c < 0x80) {
            switch (c) {
            case '\n': out += "\\n"; break;
            case '\r': out += "\\r"; break;
            case '\t': out += "\\t"; break;
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            default:
                if (c < 0x20 || c == 0x7f) hex(c);
                else out += char(c);
            }
            ++i;
            continue;
        }
        // A UTF-8 sequence: its length from the lead byte, then continuation bytes, no overlong forms,
        // no surrogates, nothing past U+10FFFF.
        size_t len = c >= 0xf0 && c <= 0xf4 ? 4 : c >= 0xe0 ? (c < 0xf0 ? 3 : 0) : c >= 0xc2 ? 2 : 0;
        uint32_t cp = len == 2 ? c & 0x1fu : len == 3 ? c & 0x0fu : c & 0x07u;
        bool valid = len != 0 && i + len <= s.size();
        for (size_t k = 1; valid && k < len; ++k) {
            const unsigned char cc = static_cast<unsigned char>(s[i + k]);
            valid = (cc & 0xc0) == 0x80;
            cp = (cp << 6) | (cc & 0x3fu);
        }
        if (valid) {
            valid = !(len == 3 && (cp < 0x800 || (cp >= 0xd800 && cp <= 0xdfff))) &&
                    !(len == 4 && (cp < 0x10000 || cp > 0x10ffff));
        }
        if (!valid) {
            hex(c);
            ++i;
        } else if (cp < 0xa0) {  // C1 controls (U+0080..U+009F): some terminals act on them
            for (size_t k = 0; k < len; ++k) hex(static_cast<unsigned char>(s[i + k]));
            i += len;
        } else {
            out.append(s.substr(i, len));
            i += len;
        }
    }
    return out;
}

// An input value as it appears in a message: escaped, shortened to max_echoed_chars, in double quotes.
// (Built by appending: "\"" + std::string trips a GCC 12 -Wrestrict false positive.)
inline std::string quote_value(std::string_view s) {
    std::string out(1, '"');
    out += escaped(s, max_echoed_chars);
    out += '"';
    return out;
}

// A message from a library (tinygltf, nlohmann) passed on: its lines joined with "; ", escaped, and cut after
// `max_chars` characters, so that a multi-line report or one carrying a whole base64 buffer stays one short line.
inline std::string one_line(std::string_view s, size_t max_chars = 200) {
    std::string joined;
    size_t start = 0;
    while (start <= s.size()) {
        size_t end = s.find_first_of("\r\n", start);
        std::string_view line = s.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
        while (!line.empty() && (line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
        if (!line.empty()) {
            if (!joined.empty()) joined += "; ";
            joined.append(line);
        }
        if (end == std::string_view::npos) break;
        start = end + 1;
    }
    return escaped(joined, max_chars);
}

}  // namespace ff
