// The report's HTML helpers with known answers.
#include "flypath/report/html.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace flypath {
namespace {

// Standard base64 decoding, the inverse of what a data URI holds.
std::string base64Decode(const std::string& text) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::string out;
    std::uint32_t bits = 0;
    int count = 0;
    for (char c : text) {
        const int v = value(c);
        if (v < 0) break;  // padding
        bits = (bits << 6) | std::uint32_t(v);
        count += 6;
        if (count >= 8) {
            count -= 8;
            out += char((bits >> count) & 0xff);
        }
    }
    return out;
}

TEST(ReportHtml, EscapesMarkupAndQuotes) {
    EXPECT_EQ(htmlEscape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
    EXPECT_EQ(htmlEscape("plain text"), "plain text");
}

TEST(ReportHtml, FormatsNumbersWithFixedDecimals) {
    EXPECT_EQ(formatNumber(1.23456, 3), "1.235");
    EXPECT_EQ(formatNumber(-1.26, 1), "-1.3");
    EXPECT_EQ(formatNumber(1.0 / 0.0, 2), "inf");
    EXPECT_EQ(formatNumber(2.0, 2), "2.00");
}

TEST(ReportHtml, PngDataUriHoldsAPngOfTheImage) {
    const int width = 3, height = 2;
    std::vector<std::uint8_t> rgb(width * height * 3, 0);
    rgb[0] = 255;  // one red pixel
    Expected<std::string> uri = pngDataUri(width, height, rgb);
    ASSERT_TRUE(uri.ok()) << uri.error().message;
    const std::string prefix = "data:image/png;base64,";
    ASSERT_EQ(uri.value().rfind(prefix, 0), 0u);
    const std::string png = base64Decode(uri.value().substr(prefix.size()));
    ASSERT_GE(png.size(), 8u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    // The IHDR chunk: width and height, big-endian, right after the signature and chunk header.
    EXPECT_EQ(std::uint8_t(png[19]), width);
    EXPECT_EQ(std::uint8_t(png[23]), height);
}

TEST(ReportHtml, PngDataUriRejectsPixelsOfTheWrongSize) {
    EXPECT_FALSE(pngDataUri(4, 4, std::vector<std::uint8_t>(10, 0)).ok());
}

TEST(ReportHtml, StyleSheetIsBuiltIn) {
    const std::string css = reportStyle();
    EXPECT_NE(css.find("font-family"), std::string::npos);
    EXPECT_EQ(css.find("http"), std::string::npos) << "nothing may be fetched";
}

}  // namespace
}  // namespace flypath
