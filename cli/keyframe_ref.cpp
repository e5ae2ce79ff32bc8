#include "keyframe_ref.h"

#include "common.h"

namespace flypath::cli {

KeyframeView loadKeyframe(const std::string& reference) {
    fail(Error::runtime("--keyframe " + reference + ": path files are not readable yet"));
}

}  // namespace flypath::cli
