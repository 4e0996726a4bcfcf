#pragma once
// A writer of GSD files (General Simulation Data, the container HOOMD-blue writes; file
// layer version 2.0): frames of named chunks, each an N x M array of one numeric type. The
// whole file is built in memory and handed out as bytes: a 256-byte header, the chunks'
// data in the order written, the index (one 32-byte entry per chunk, sorted by frame, then
// by name id, as 2.0 asks) and the name list (names in order of first use, each ended by a
// 0 byte, an empty name after the last, padded with 0 to a multiple of 64 bytes). All
// numbers little-endian. trajectory_export.cpp fills it with the `hoomd` schema.

#include <cstdint>
#include <string>
#include <vector>

namespace sweep::results::gsd {

/// The chunk element types of the file layer (gsd.h's gsd_type).
enum class Type : std::uint8_t {
  uint8 = 1,
  uint16 = 2,
  uint32 = 3,
  uint64 = 4,
  int8 = 5,
  int16 = 6,
  int32 = 7,
  int64 = 8,
  float32 = 9,
  float64 = 10,
};

/// 0xaaaabbbb for version aaaa.bbbb, as gsd_make_version.
constexpr std::uint32_t make_version(std::uint32_t major, std::uint32_t minor) {
  return major << 16 | minor;
}

class Writer {
 public:
  /// `application` and `schema` are cut to 63 bytes.
  Writer(std::string application, std::string schema, std::uint32_t schema_version);

  /// Chunks of the current frame, N rows of M columns; a name once per frame.
  void chunk(const std::string& name, std::uint64_t N, std::uint32_t M,
             const std::vector<float>& values);
  void chunk(const std::string& name, std::uint64_t N, std::uint32_t M,
             const std::vector<double>& values);
  void chunk(const std::string& name, std::uint64_t N, std::uint32_t M,
             const std::vector<std::uint32_t>& values);
  void chunk(const std::string& name, std::uint64_t N, std::uint32_t M,
             const std::vector<std::uint64_t>& values);
  void chunk(const std::string& name, std::uint64_t N, std::uint32_t M,
             const std::vector<std::int64_t>& values);
  void chunk(const std::string& name, std::uint64_t N, std::uint32_t M,
             const std::vector<std::uint8_t>& values);
  /// Strings as an int8 array, one row per string, each padded with 0 to the longest + 1
  /// (the hoomd schema's particles/types).
  void strings(const std::string& name, const std::vector<std::string>& values);
  /// Closes the current frame; the next chunk opens the next one.
  void end_frame();

  std::uint64_t frames() const { return frame_; }
  /// The file: header, data, index, name list.
  std::vector<std::uint8_t> bytes() const;

 private:
  struct Entry {
    std::uint64_t frame, N;
    std::int64_t location;
    std::uint32_t M;
    std::uint16_t id;
    Type type;
  };
  void add(const std::string& name, Type type, std::uint64_t N, std::uint32_t M,
           std::size_t element_bytes, const void* data, std::size_t count);
  std::uint16_t id_of(const std::string& name);

  std::string application_, schema_;
  std::uint32_t schema_version_;
  std::vector<std::uint8_t> data_;
  std::vector<Entry> index_;
  std::vector<std::string> names_;
  std::vector<std::uint16_t> frame_ids_;  ///< names used in the current frame
  std::uint64_t frame_ = 0;
};

}  // namespace sweep::results::gsd
