// Input echoed in messages: escaped, shortened, one line.
#include <gtest/gtest.h>

#include <string>

#include "core/text.h"

namespace ff {
namespace {

TEST(Text, EscapesControlCharactersAndQuotes) {
    EXPECT_EQ(escaped("a\nb\rc\td"), "a\\nb\\rc\\td");
    EXPECT_EQ(escaped("\x1b[31mred"), "\\x1b[31mred");
    EXPECT_EQ(escaped(std::string("nul\0here", 8)), "nul\\x00here");
    EXPECT_EQ(escaped("say \"hi\" \\o/"), "say \\\"hi\\\" \\\\o/");
    EXPECT_EQ(escaped("\x7f"), "\\x7f");
}

TEST(Text, KeepsValidUtf8AndEscapesTheRest) {
    EXPECT_EQ(escaped("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x92\x87"), "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x92\x87");
    EXPECT_EQ(escaped("\xc2\x9b"), "\\xc2\\x9b");          // C1 CSI: a terminal escape in disguise
    EXPECT_EQ(escaped("\xff\xfe"), "\\xff\\xfe");          // never UTF-8
    EXPECT_EQ(escaped("\xc0\xaf"), "\\xc0\\xaf");          // overlong '/'
    EXPECT_EQ(escaped("\xed\xa0\x80"), "\\xed\\xa0\\x80");  // a surrogate
    EXPECT_EQ(escaped("\xe2\x82"), "\\xe2\\x82");          // cut short
}

TEST(Text, QuoteValueShortensLongValues) {
    EXPECT_EQ(quote_value("spot"), "\"spot\"");
    const std::string q = quote_value(std::string(10000, 'x'));
    EXPECT_EQ(q, "\"" + std::string(max_echoed_chars, 'x') + "...\"");
    // Cut by characters, never inside a UTF-8 sequence.
    std::string euros;
    for (int i = 0; i < 100; ++i) euros += "\xe2\x82\xac";
    std::string expect = "\"";
    for (size_t i = 0; i < max_echoed_chars; ++i) expect += "\xe2\x82\xac";
    EXPECT_EQ(quote_value(euros), expect + "...\"");
}

TEST(Text, OneLineJoinsAndCuts) {
    EXPECT_EQ(one_line("first problem\nsecond problem\n\n"), "first problem; second problem");
    EXPECT_EQ(one_line("a\r\nb \n"), "a; b");
    const std::string cut = one_line("Failed to decode 'uri' : data:application/octet-stream;base64," +
                                     std::string(3000, 'A') + "\n");
    EXPECT_EQ(cut.size(), 203u);
    EXPECT_TRUE(cut.ends_with("...")) << cut;
}

}  // namespace
}  // namespace ff
