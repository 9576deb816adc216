// "Did you mean ...?" (apps/name_suggestion.h): the optimal-string-alignment distance against
// hand-counted edits, and the suggestion's reach.

#include <gtest/gtest.h>

#include "apps/name_suggestion.h"

namespace tide {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsSubstitutionsAndAdjacentSwaps) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("viscosity", "viscosty"), 1u);   // a deletion
  EXPECT_EQ(edit_distance("frames", "frmaes"), 1u);        // an adjacent swap
  EXPECT_EQ(edit_distance("mic0", "mic1"), 1u);            // a substitution
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);       // the textbook pair
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);  // OSA, not Damerau: no edit after a swap
}

TEST(ClosestName, SuggestsWithinTwoEditsIgnoringLetterCase) {
  const std::vector<std::string> schemes{"pic", "flip", "apic"};
  EXPECT_EQ(closest_name("FLIP", schemes), "flip");  // 4 substitutions by bytes, case only here
  EXPECT_EQ(closest_name("Apic", schemes), "apic");
  EXPECT_EQ(closest_name("flp", schemes), "flip");
  EXPECT_EQ(closest_name("lattice_boltzmann", schemes), "");  // nothing near: no suggestion
  const std::vector<std::string> cases{"martin_moyce", "resting_pool", "spin_down"};
  EXPECT_EQ(closest_name("martin_moyse", cases), "martin_moyce");
  EXPECT_EQ(closest_name("Spin_Dwon", cases), "spin_down");  // case and a swap
  // A case-only difference beats a real typo of another name.
  EXPECT_EQ(closest_name("PIC", {"pid", "pic"}), "pic");
}

}  // namespace
}  // namespace tide
