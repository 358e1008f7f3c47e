// lib/tag: one id's cell grid against libapriltag's family tables, decoded
// here on their own (code word, bit_x/bit_y), and the family registry.
#include "pushlab/tag/tag_code.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "pushlab/tag/tag_family.h"

namespace pushlab {
namespace {

// Bit i of an id's code word: libapriltag stores it MSB first, bit i at
// cell (quad start + bit_x[i], quad start + bit_y[i]); bit_x/bit_y are
// signed offsets held in uint32.
struct TableBit {
  int col, row;
  bool white;
};

std::vector<TableBit> table_bits(const apriltag_family_t* f, int id) {
  const int start = (static_cast<int>(f->total_width) -
                     static_cast<int>(f->width_at_border)) /
                    2;
  const uint64_t code = f->codes[id];
  std::vector<TableBit> bits;
  for (uint32_t i = 0; i < f->nbits; ++i) {
    bits.push_back({start + static_cast<int32_t>(f->bit_x[i]),
                    start + static_cast<int32_t>(f->bit_y[i]),
                    ((code >> (f->nbits - 1 - i)) & 1) != 0});
  }
  return bits;
}

TEST(TagCode, Tag36h11Id0MatchesItsCodeWord) {
  apriltag_family_t* f = tag36h11_create();
  // The first code of libapriltag's tag36h11 table.
  ASSERT_EQ(f->codes[0], 0xd7e00984bULL);
  ASSERT_EQ(f->nbits, 36u);
  const TagCode code = tag_code(TagFamily("tag36h11"), 0);
  ASSERT_EQ(code.total_width, 10);
  ASSERT_EQ(code.width_at_border, 8);
  EXPECT_FALSE(code.reversed_border);
  ASSERT_EQ(code.cells.size(), 100u);
  int white = 0;
  for (const TableBit& bit : table_bits(f, 0)) {
    // The 6x6 data area inside the black ring.
    ASSERT_GE(bit.col, 2);
    ASSERT_LE(bit.col, 7);
    ASSERT_GE(bit.row, 2);
    ASSERT_LE(bit.row, 7);
    EXPECT_EQ(code.at(bit.row, bit.col),
              bit.white ? TagCell::kWhite : TagCell::kBlack)
        << "bit at row " << bit.row << " col " << bit.col;
    white += bit.white;
  }
  // 0xd7e00984b has 16 bits set.
  EXPECT_EQ(white, 16);
  tag36h11_destroy(f);
}

TEST(TagCode, Tag36h11BorderIsBlackRingInsideWhiteRing) {
  const TagCode code = tag_code(TagFamily("tag36h11"), 3);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(code.at(0, i), TagCell::kWhite) << i;
    EXPECT_EQ(code.at(9, i), TagCell::kWhite) << i;
    EXPECT_EQ(code.at(i, 0), TagCell::kWhite) << i;
    EXPECT_EQ(code.at(i, 9), TagCell::kWhite) << i;
  }
  for (int i = 1; i <= 8; ++i) {
    EXPECT_EQ(code.at(1, i), TagCell::kBlack) << i;
    EXPECT_EQ(code.at(8, i), TagCell::kBlack) << i;
    EXPECT_EQ(code.at(i, 1), TagCell::kBlack) << i;
    EXPECT_EQ(code.at(i, 8), TagCell::kBlack) << i;
  }
  EXPECT_EQ(
      std::count(code.cells.begin(), code.cells.end(), TagCell::kUndefined), 0);
}

// For every family: data bits as the table says, the quad edge's two rings
// (black inside white, or the reverse), everything else undefined.
TEST(TagCode, EveryFamilyMatchesItsTable) {
  for (const std::string& name : tag_family_names()) {
    const TagFamily family(name);
    const apriltag_family_t* f = family.get();
    for (int id : {0, 1, family.code_count() - 1}) {
      const TagCode code = tag_code(family, id);
      const int n = code.total_width;
      ASSERT_EQ(n, static_cast<int>(f->total_width)) << name;
      ASSERT_EQ(code.width_at_border, static_cast<int>(f->width_at_border));
      ASSERT_EQ(code.reversed_border, f->reversed_border) << name;
      ASSERT_EQ(code.cells.size(), static_cast<size_t>(n * n)) << name;
      std::vector<int> expected(n * n, -1);
      const int start = (n - code.width_at_border) / 2;
      const int inner = code.reversed_border ? 1 : 0;  // white ring's side
      auto ring = [&](int s, int w, int value) {
        for (int y = s; y < s + w; ++y) {
          for (int x = s; x < s + w; ++x) {
            if (y == s || y == s + w - 1 || x == s || x == s + w - 1) {
              expected[y * n + x] = value;
            }
          }
        }
      };
      ring(start, code.width_at_border, inner);
      if (start >= 1) ring(start - 1, code.width_at_border + 2, 1 - inner);
      for (const TableBit& bit : table_bits(f, id)) {
        expected[bit.row * n + bit.col] = bit.white ? 1 : 0;
      }
      for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
          EXPECT_EQ(static_cast<int>(code.at(y, x)), expected[y * n + x])
              << name << " id " << id << " row " << y << " col " << x;
        }
      }
    }
  }
}

TEST(TagCode, CircleFamiliesHaveUndefinedCorners) {
  const TagCode code = tag_code(TagFamily("tagCircle21h7"), 0);
  ASSERT_EQ(code.total_width, 9);
  EXPECT_EQ(code.at(0, 0), TagCell::kUndefined);
  EXPECT_EQ(code.at(8, 8), TagCell::kUndefined);
  EXPECT_TRUE(code.reversed_border);
}

TEST(TagFamily, NamesAndCounts) {
  const std::vector<std::string> expected = {
      "tag16h5",        "tag25h9",          "tag36h10",
      "tag36h11",       "tagCircle21h7",    "tagCircle49h12",
      "tagCustom48h12", "tagStandard41h12", "tagStandard52h13"};
  EXPECT_EQ(tag_family_names(), expected);
  EXPECT_EQ(TagFamily("tag36h11").code_count(), 587);
  EXPECT_EQ(TagFamily("tag16h5").code_count(), 30);
  EXPECT_EQ(TagFamily("tag25h9").name(), "tag25h9");
}

TEST(TagFamily, UnknownFamilyAndIdOutOfRangeThrow) {
  try {
    TagFamily unknown("DICT_APRILTAG_36h11");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("DICT_APRILTAG_36h11"), std::string::npos) << what;
    EXPECT_NE(what.find("tag36h11"), std::string::npos) << what;
  }
  const TagFamily family("tag36h11");
  EXPECT_THROW(tag_code(family, 587), std::invalid_argument);
  EXPECT_THROW(tag_code(family, -1), std::invalid_argument);
  EXPECT_NO_THROW(tag_code(family, 586));
}

}  // namespace
}  // namespace pushlab
