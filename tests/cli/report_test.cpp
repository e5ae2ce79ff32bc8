// flypath report: a self-contained page with the expected sections, nothing fetched from outside,
// and something a browser actually draws.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "cli/cli_fixtures.h"
#include "flypath/assets/image_io.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using cli_testing::writeSixKeyframeScene;

using testing::readFile;
using testing::runFlypath;
using testing::runProgram;
using testing::TempDir;

// Planned once for the whole suite: planning is the slow part, the report is what is tested.
class ReportTest : public cli_testing::SuiteFolderTest {
protected:
    static void SetUpTestSuite() {
        SuiteFolderTest::SetUpTestSuite();
        const auto scene = writeSixKeyframeScene(suiteFolder->path());
        ASSERT_FALSE(
            cli_testing::planInto(scene, suiteFolder->path(), {"--threads", "2", "--quiet"})
                .empty());
    }
    static std::filesystem::path pathJson() { return suiteFolder->path() / "path.json"; }
};

// Removes data: URIs, whose base64 may contain anything ("//" included). Scanned by hand:
// std::regex recurses per character and overflows the stack on megabytes of base64.
std::string withoutDataUris(const std::string& html) {
    const std::string prefix = "data:image/png;base64,";
    std::string out;
    std::size_t at = 0;
    while (true) {
        const std::size_t found = html.find(prefix, at);
        out += html.substr(at, found == std::string::npos ? std::string::npos : found - at);
        if (found == std::string::npos) return out;
        out += "data:";
        at = found + prefix.size();
        while (at < html.size() && (std::isalnum(static_cast<unsigned char>(html[at])) ||
                                    html[at] == '+' || html[at] == '/' || html[at] == '='))
            ++at;
    }
}

// Every tag's name, whether it closes, and whether it closes itself.
struct Tag {
    std::string name;
    bool closing = false;
    bool selfClosed = false;
};
std::vector<Tag> tagsOf(const std::string& html) {
    std::vector<Tag> tags;
    for (std::size_t at = html.find('<'); at != std::string::npos; at = html.find('<', at + 1)) {
        const std::size_t end = html.find('>', at);
        if (end == std::string::npos) break;
        Tag tag;
        std::size_t i = at + 1;
        if (i < end && html[i] == '/') {
            tag.closing = true;
            ++i;
        }
        while (i < end && std::isalnum(static_cast<unsigned char>(html[i]))) tag.name += html[i++];
        if (tag.name.empty()) continue;  // <!DOCTYPE ...>
        tag.selfClosed = html[end - 1] == '/';
        tags.push_back(tag);
    }
    return tags;
}

// Open and close tags pair up (void elements and self-closed SVG elements aside).
bool tagsBalance(const std::string& html, std::string& problem) {
    static const std::set<std::string> kVoid = {"meta", "img",    "br",  "hr", "input",
                                                "link", "source", "col", "wbr"};
    std::vector<std::string> open;
    for (const Tag& tag : tagsOf(html)) {
        if (!tag.closing) {
            if (kVoid.count(tag.name) || tag.selfClosed) continue;
            open.push_back(tag.name);
        } else {
            if (open.empty() || open.back() != tag.name) {
                problem = "</" + tag.name + "> closes " +
                          (open.empty() ? "nothing" : "<" + open.back() + ">");
                return false;
            }
            open.pop_back();
        }
    }
    if (!open.empty()) problem = "<" + open.back() + "> never closed";
    return open.empty();
}

// The values of every src="..." and href="..." attribute.
std::vector<std::string> referencesIn(const std::string& html) {
    std::vector<std::string> targets;
    for (const std::string attribute : {" src=\"", " href=\""}) {
        for (std::size_t at = html.find(attribute); at != std::string::npos;
             at = html.find(attribute, at + 1)) {
            const std::size_t begin = at + attribute.size();
            targets.push_back(html.substr(begin, html.find('"', begin) - begin));
        }
    }
    return targets;
}

TEST_F(ReportTest, PageHasEverySectionAndNoExternalReference) {
    TempDir out;
    const auto html = out / "report.html";
    const auto result = runFlypath(
        {"report", pathJson().string(), "-o", html.string(), "--threads", "2", "--quiet"});
    ASSERT_EQ(result.exitCode, 0) << result.err;
    const std::string page = readFile(html);
    ASSERT_FALSE(page.empty());
    EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
    for (const char* id :
         {"top-view", "roadmap", "keyframes", "along-the-path", "video", "reproduce"})
        EXPECT_NE(page.find(std::string("<section id=\"") + id + "\""), std::string::npos) << id;
    // One overlay image per keyframe, the top view, roadmap plots and charts as SVG.
    const auto path = nlohmann::json::parse(readFile(pathJson()));
    const std::size_t keyframes = path["keyframes"].size();
    std::size_t images = 0;
    for (std::size_t at = 0; (at = page.find("<img ", at)) != std::string::npos; ++at) ++images;
    EXPECT_EQ(images, keyframes);
    std::size_t svgs = 0;
    for (std::size_t at = 0; (at = page.find("<svg ", at)) != std::string::npos; ++at) ++svgs;
    EXPECT_GE(svgs, 7u);  // top view, 2 roadmap plots, 4 charts
    EXPECT_NE(page.find("--seed " + std::to_string(path["seed"].get<long>())), std::string::npos);
    EXPECT_NE(page.find("flypath plan "), std::string::npos);

    std::string problem;
    EXPECT_TRUE(tagsBalance(page, problem)) << problem;

    const std::string text = withoutDataUris(page);
    EXPECT_EQ(text.find("http:"), std::string::npos);
    EXPECT_EQ(text.find("https:"), std::string::npos);
    EXPECT_EQ(text.find("//"), std::string::npos);
    for (const std::string& target : referencesIn(text)) {
        const bool inline_ = target.rfind("data:", 0) == 0 || target.rfind("#", 0) == 0;
        const bool beside = target.find(':') == std::string::npos &&
                            target.find("..") == std::string::npos && !target.empty() &&
                            target[0] != '/';
        EXPECT_TRUE(inline_ || beside) << target;
    }
    // No video beside it: none embedded.
    EXPECT_EQ(page.find("<video"), std::string::npos);
}

TEST_F(ReportTest, EmbedsTheVideoBesideIt) {
    TempDir out;
    std::ofstream(out / "flythrough.mp4") << "not really a video";
    const auto html = out / "report.html";
    const auto result = runFlypath({"report", pathJson().string(), "-o", html.string(),
                                    "--no-top-image", "--threads", "2", "--quiet"});
    ASSERT_EQ(result.exitCode, 0) << result.err;
    EXPECT_NE(readFile(html).find("<video controls preload=\"metadata\" src=\"flythrough.mp4\""),
              std::string::npos);
}

TEST_F(ReportTest, BadPathFileIsBadInputNamingTheField) {
    TempDir out;
    nlohmann::json path = nlohmann::json::parse(readFile(pathJson()));
    path["keyframes"][0]["position"] = "here";
    const auto bad = out / "bad.json";
    std::ofstream(bad) << path.dump();
    const auto result = runFlypath({"report", bad.string(), "-o", (out / "r.html").string()});
    EXPECT_EQ(result.exitCode, 2);
    EXPECT_NE(result.err.find("keyframes[0].position"), std::string::npos) << result.err;
    EXPECT_FALSE(std::filesystem::exists(out / "r.html"));
}

TEST_F(ReportTest, HeadlessChromiumDrawsIt) {
    const std::string chromium = "/usr/bin/chromium";
    if (!std::filesystem::exists(chromium)) GTEST_SKIP() << "no " << chromium;
    TempDir out;
    const auto html = out / "report.html";
    const auto result = runFlypath(
        {"report", pathJson().string(), "-o", html.string(), "--threads", "2", "--quiet"});
    ASSERT_EQ(result.exitCode, 0) << result.err;
    const auto screenshot = out / "screenshot.png";
    const auto browser =
        runProgram(chromium, {"--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                              "--no-first-run", "--disable-background-networking",
                              "--disable-component-update", "--disable-sync",
                              "--user-data-dir=" + (out / "chromium-profile").string(),
                              "--screenshot=" + screenshot.string(), "--window-size=1200,2000",
                              "file://" + std::filesystem::absolute(html).string()});
    ASSERT_TRUE(std::filesystem::exists(screenshot)) << browser.err;
    const auto image = readPngAsColor(screenshot);
    ASSERT_TRUE(image.ok()) << image.error().message;
    std::set<std::uint32_t> colours;
    const auto& color = image->color;
    for (std::size_t i = 0; i + 3 < color.size() && colours.size() < 1000; i += 4 * 7) {
        const auto channel = [&](std::size_t c) { return std::uint32_t(color[i + c] * 255.0f); };
        colours.insert(channel(0) << 16 | channel(1) << 8 | channel(2));
    }
    EXPECT_GT(colours.size(), 50u);
}

}  // namespace
}  // namespace flypath
