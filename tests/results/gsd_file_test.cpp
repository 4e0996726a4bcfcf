// The GSD container (results/src/gsd_file.cpp) byte by byte against the file layer's 2.0
// specification: the header, the data where the index points, the index sorted by frame and
// then name id, the name list. `sweep export --format gsd` read back by python3-gsd is in
// export_test.cpp.

#include "gsd_file.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

namespace sweep::results::gsd {
namespace {

template <typename T>
T at(const std::vector<std::uint8_t>& bytes, std::size_t offset) {
  T x;
  std::memcpy(&x, bytes.data() + offset, sizeof(T));
  return x;
}

struct Entry {
  std::uint64_t frame, N;
  std::int64_t location;
  std::uint32_t M;
  std::uint16_t id;
  std::uint8_t type, flags;
};

std::vector<Entry> index_of(const std::vector<std::uint8_t>& file) {
  std::vector<Entry> out;
  const auto location = at<std::uint64_t>(file, 8), count = at<std::uint64_t>(file, 16);
  for (std::uint64_t k = 0; k < count; ++k) {
    const std::size_t e = location + 32 * k;
    out.push_back({at<std::uint64_t>(file, e), at<std::uint64_t>(file, e + 8),
                   at<std::int64_t>(file, e + 16), at<std::uint32_t>(file, e + 24),
                   at<std::uint16_t>(file, e + 28), file[e + 30], file[e + 31]});
  }
  return out;
}

TEST(GsdFile, HeaderIndexAndNamesFollowTheSpecification) {
  Writer w("sweep", "hoomd", make_version(1, 4));
  // Names take ids in order of first use: b 0, a 1, types 2. Frame 1 writes types before
  // a: the index must still be sorted by frame, then id.
  w.chunk("b", 2, 3, std::vector<float>{1, 2, 3, 4, 5, 6});
  w.chunk("a", 1, 1, std::vector<std::uint64_t>{42});
  w.end_frame();
  w.strings("types", {"agent", "wall"});
  w.chunk("a", 1, 1, std::vector<std::uint64_t>{43});
  w.end_frame();
  EXPECT_EQ(w.frames(), 2u);
  const std::vector<std::uint8_t> file = w.bytes();

  EXPECT_EQ(at<std::uint64_t>(file, 0), 0x65DF65DF65DF65DFULL);
  EXPECT_EQ(at<std::uint32_t>(file, 40), (1u << 16) | 4u);  // schema version 1.4
  EXPECT_EQ(at<std::uint32_t>(file, 44), 2u << 16);         // file layer 2.0
  EXPECT_STREQ(reinterpret_cast<const char*>(file.data() + 48), "sweep");
  EXPECT_STREQ(reinterpret_cast<const char*>(file.data() + 112), "hoomd");
  for (std::size_t k = 176; k < 256; ++k) ASSERT_EQ(file[k], 0) << "reserved byte " << k;

  const std::vector<Entry> index = index_of(file);
  ASSERT_EQ(index.size(), 4u);
  EXPECT_EQ(
      (std::vector<std::uint64_t>{index[0].frame, index[1].frame, index[2].frame, index[3].frame}),
      (std::vector<std::uint64_t>{0, 0, 1, 1}));
  EXPECT_EQ((std::vector<std::uint16_t>{index[0].id, index[1].id, index[2].id, index[3].id}),
            (std::vector<std::uint16_t>{0, 1, 1, 2}));
  EXPECT_EQ(index[0].N, 2u);
  EXPECT_EQ(index[0].M, 3u);
  EXPECT_EQ(index[0].type, static_cast<std::uint8_t>(Type::float32));
  EXPECT_EQ(at<float>(file, index[0].location + 5 * 4), 6.0f);
  EXPECT_EQ(at<std::uint64_t>(file, index[1].location), 42u);
  EXPECT_EQ(at<std::uint64_t>(file, index[2].location), 43u);
  EXPECT_EQ(index[3].type, static_cast<std::uint8_t>(Type::int8));
  EXPECT_EQ(index[3].N, 2u);
  EXPECT_EQ(index[3].M, 6u);  // "agent" + its 0
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(file.data() + index[3].location + 6)),
            "wall");
  for (const Entry& e : index) EXPECT_EQ(e.flags, 0);

  // The name list: at the end of the file, 64-byte blocks, names ended by 0, then an empty one.
  const auto names_at = at<std::uint64_t>(file, 24), blocks = at<std::uint64_t>(file, 32);
  EXPECT_EQ(names_at + 64 * blocks, file.size());
  EXPECT_EQ(names_at, at<std::uint64_t>(file, 8) + 32 * index.size());
  const std::string names(reinterpret_cast<const char*>(file.data() + names_at), 12);
  EXPECT_EQ(names, std::string("b\0a\0types\0\0\0", 12));
  EXPECT_EQ(file.back(), 0);
}

TEST(GsdFile, RefusesWhatTheFormatCannotHold) {
  Writer w("sweep", "hoomd", make_version(1, 4));
  EXPECT_THROW(w.chunk("x", 2, 1, std::vector<double>{1}), std::invalid_argument);
  EXPECT_THROW(w.chunk("", 1, 1, std::vector<double>{1}), std::invalid_argument);
  w.chunk("x", 1, 1, std::vector<double>{1});
  EXPECT_THROW(w.chunk("x", 1, 1, std::vector<double>{2}), std::invalid_argument);
  EXPECT_THROW(w.bytes(), std::logic_error);  // the frame was not ended
}

}  // namespace
}  // namespace sweep::results::gsd
