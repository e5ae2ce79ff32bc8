// SHA-256 against the FIPS 180-4 example digests.
#include "flypath/core/sha256.h"

#include <gtest/gtest.h>

#include "support/test_support.h"

namespace flypath {
namespace {

TEST(Sha256, KnownDigests) {
    EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    EXPECT_EQ(sha256Hex(std::string(1000000, 'a')),
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PiecesHashAsTheWhole) {
    const std::string text(300, 'x');
    Sha256 pieces;
    for (std::size_t i = 0; i < text.size(); i += 7) pieces.update(text.substr(i, 7));
    EXPECT_EQ(pieces.hex(), sha256Hex(text));
}

TEST(Sha256, Files) {
    testing::TempDir dir;
    testing::writeText(dir / "a", "abc");
    const auto digest = sha256File(dir / "a");
    ASSERT_TRUE(digest) << digest.error().message;
    EXPECT_EQ(*digest, sha256Hex("abc"));
    const auto missing = sha256File(dir / "nope");
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().message.find("nope"), std::string::npos);
}

}  // namespace
}  // namespace flypath
