#include "flypath/report/html.h"

#include <fmt/format.h>

#include <cmath>

#include "flypath/assets/image_io.h"
#include "report_css.h"

namespace flypath {

std::string htmlEscape(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&#39;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

std::string formatNumber(double value, int decimals) {
    if (!std::isfinite(value)) return value > 0 ? "inf" : (value < 0 ? "-inf" : "n/a");
    return fmt::format("{:.{}f}", value, decimals);
}

Expected<std::string> pngDataUri(int width, int height, const std::vector<std::uint8_t>& rgb) {
    if (rgb.size() != std::size_t(width) * std::size_t(height) * 3)
        return Error::runtime("pngDataUri: the pixels are not width x height RGB");
    Expected<std::string> png = encodePngRgb8(width, height, rgb.data());
    if (!png) return png.error();
    return "data:image/png;base64," + base64Encode(png.value());
}

const char* reportStyle() { return kReportCss; }

}  // namespace flypath
