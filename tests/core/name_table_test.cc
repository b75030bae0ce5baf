// NameTable (hybridgait/core/name_table.h): the one table of an enum's names gives ToString,
// parsing and the known-names list, and they agree.
#include "hybridgait/core/name_table.h"

#include "hybridgait/core/model.h"  // Direction

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hybridgait {
namespace {

using ::testing::ElementsAre;
using ::testing::ThrowsMessage;

enum class Colour { kRed, kGreen, kBlue };
constexpr NamedValue<Colour> kColourNames[] = {
    {Colour::kRed, "red"}, {Colour::kGreen, "green"}, {Colour::kBlue, "blue"}};
constexpr NameTable<Colour> kColours{"colour", kColourNames};

TEST(NameTable, NameAndParseAreInverse) {
  for (Colour c : {Colour::kRed, Colour::kGreen, Colour::kBlue}) {
    EXPECT_EQ(kColours.Parse(kColours.Name(c)), c);
  }
  EXPECT_STREQ(kColours.Name(Colour::kGreen), "green");
  EXPECT_STREQ(kColours.Name(static_cast<Colour>(7)), "unknown");
}

TEST(NameTable, KnownNamesInTableOrder) {
  EXPECT_THAT(kColours.Names(), ElementsAre("red", "green", "blue"));
  EXPECT_EQ(kColours.Known(), "red, green, blue");
  EXPECT_EQ(kColours.size(), 3u);
}

TEST(NameTable, FindIsExactAndCaseSensitive) {
  EXPECT_EQ(kColours.Find("blue"), Colour::kBlue);
  EXPECT_FALSE(kColours.Find("Blue").has_value());
  EXPECT_FALSE(kColours.Find("").has_value());
  EXPECT_FALSE(kColours.Find("blu").has_value());
}

TEST(NameTable, UnknownNameListsTheKnownOnes) {
  EXPECT_THAT([] { kColours.Parse("mauve", "--colour"); },
              ThrowsMessage<UnknownName>("unknown colour 'mauve' for --colour; known: red, "
                                         "green, blue"));
  EXPECT_THAT([] { kColours.Parse("mauve"); },
              ThrowsMessage<UnknownName>("unknown colour 'mauve'; known: red, green, blue"));
  EXPECT_EQ(kColours.UnknownText("x", "colour"),
            "unknown colour 'x' for colour; known: red, green, blue");
}

// An event's direction: the model file's names, from the one table ToString uses.
TEST(NameTable, DirectionRoundTrip) {
  for (Direction d : {Direction::kFalling, Direction::kEither, Direction::kRising}) {
    EXPECT_EQ(kDirections.Parse(ToString(d)), d);
  }
  EXPECT_STREQ(ToString(Direction::kFalling), "falling");
  EXPECT_EQ(kDirections.Known(), "rising, falling, either");
  EXPECT_STREQ(ToString(static_cast<Direction>(5)), "unknown");
}

}  // namespace
}  // namespace hybridgait
