#pragma once
// The small HTML helpers the report and the study pages share: escaping, numbers, images as
// data URIs, and the built-in style sheet.
#include <cstdint>
#include <string>
#include <vector>

#include "flypath/core/expected.h"

namespace flypath {

// Text made safe for HTML element content and attribute values.
std::string htmlEscape(const std::string& text);
// An 8-bit RGB image (width * height * 3 bytes) as a PNG data URI, so the page needs no files
// beside it.
Expected<std::string> pngDataUri(int width, int height, const std::vector<std::uint8_t>& rgb);
// The page's style sheet (report/report.css, built in): system fonts only, nothing fetched.
const char* reportStyle();
// "%.3f"-style formatting without iostream state.
std::string formatNumber(double value, int decimals);

}  // namespace flypath
