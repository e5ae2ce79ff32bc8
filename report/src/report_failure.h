#pragma once
// Inside the report page's code a failure unwinds to writeReport, which returns it as a Status;
// nothing is thrown out of the module.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "flypath/core/expected.h"
#include "flypath/report/html.h"

namespace flypath::report_page {

struct ReportFailure {
    Error error;
};

template <class T>
T orThrow(Expected<T> value) {
    if (!value) throw ReportFailure{value.error()};
    return std::move(value).value();
}

inline std::string dataUri(int width, int height, const std::vector<std::uint8_t>& rgb) {
    return orThrow(pngDataUri(width, height, rgb));
}

}  // namespace flypath::report_page
