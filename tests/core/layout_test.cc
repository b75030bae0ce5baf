#include "hybridgait/core/layout.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hybridgait/core/errors.h"

namespace hybridgait {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

Layout Params() {
  return Layout("parameter", {{"slope", "rad", 0.01, "ground slope"}, {"l_0", "m", 1.0, "leg"}});
}

TEST(Layout, ResolvesNamesToIndices) {
  const Layout p = Params();
  EXPECT_EQ(p.size(), 2);
  EXPECT_EQ(p.IndexOf("slope"), 0);
  EXPECT_EQ(p.IndexOf("l_0"), 1);
  EXPECT_FALSE(p.Find("slop").has_value());
  EXPECT_DOUBLE_EQ(p.Defaults()[0], 0.01);
  EXPECT_EQ(p.IndicesOf({"l_0", "slope"}), (std::vector<int>{1, 0}));
}

TEST(Layout, UnknownNameListsKnownOnes) {
  const Layout p = Params();
  EXPECT_THAT([&] { p.IndexOf("slop", "model passive_biped"); },
              ThrowsMessage<UnknownName>(
                  HasSubstr("unknown parameter 'slop' for model passive_biped; known: slope, l_0")));
}

TEST(Layout, RejectsDuplicates) {
  EXPECT_THROW(Layout("parameter", {{"a", "1", 0, ""}, {"a", "1", 0, ""}}), InvalidArgument);
  EXPECT_THROW(Params().IndicesOf({"slope", "slope"}), InvalidArgument);
  EXPECT_THROW(Layout("parameter", {{"", "1", 0, ""}}), InvalidArgument);
}

}  // namespace
}  // namespace hybridgait
