// Every stored fuzz finding of the path.json target (tests/data/fuzz/path_file), replayed
// through the fuzz target's body exactly as libFuzzer ran it: a clean error or success, never
// a crash, a sanitizer report or a broken invariant.
#include <gtest/gtest.h>

#include "fuzz_targets.h"
#include "support/fuzz_replay.h"

namespace flypath {
namespace {

using testing::FuzzInput;

class PathFileFuzzRegression : public ::testing::TestWithParam<FuzzInput> {};

TEST_P(PathFileFuzzRegression, ReplaysCleanly) {
    const FuzzInput& input = GetParam();
    if (!input.skipReason.empty()) GTEST_SKIP() << input.skipReason;
    EXPECT_NO_THROW(fuzzing::runPathFileInput(input.bytes.data(), input.bytes.size()));
}

INSTANTIATE_TEST_SUITE_P(Stored, PathFileFuzzRegression,
                         ::testing::ValuesIn(testing::fuzzInputs("path_file")),
                         [](const ::testing::TestParamInfo<FuzzInput>& param) {
                             return testing::fuzzInputTestName(param.param);
                         });

}  // namespace
}  // namespace flypath
