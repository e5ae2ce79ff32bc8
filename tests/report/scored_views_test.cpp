// Contact sheets of scored views.
#include "flypath/report/scored_views.h"

#include <gtest/gtest.h>

namespace flypath {
namespace {

TEST(ContactSheet, EnlargesByWholeFactors) {
    ScoredView view;
    view.width = 40;
    view.height = 30;
    view.overlay.assign(40 * 30 * 3, 200);
    const ContactSheet sheet = makeContactSheet({view, view, view}, 2, 100);
    // Each view enlarged 3x (120 >= 100 wide), two columns and two rows with 4-pixel gaps.
    EXPECT_EQ(sheet.width, 2 * 120 + 3 * 4);
    EXPECT_EQ(sheet.height, 2 * 90 + 3 * 4);
    EXPECT_EQ(sheet.rgb.size(), std::size_t(sheet.width) * sheet.height * 3);
    EXPECT_EQ(sheet.rgb[0], 40) << "the gaps are dark";
    EXPECT_EQ(sheet.rgb[(std::size_t(4) * sheet.width + 4) * 3], 200) << "the first cell";
    EXPECT_EQ(sheet.rgb[(std::size_t(100) * sheet.width + 130) * 3], 40) << "no fourth view";
}

}  // namespace
}  // namespace flypath
