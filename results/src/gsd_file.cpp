#include "gsd_file.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>

namespace sweep::results::gsd {
namespace {

// The file layer stores its structs as the machine lays them out; sweep runs on x86-64.
static_assert(std::endian::native == std::endian::little, "GSD files are written little-endian");

constexpr std::uint64_t kMagic = 0x65DF65DF65DF65DFULL;
constexpr std::size_t kHeaderBytes = 256;
constexpr std::size_t kNameBytes = 64;  // the header's name fields; the name list's block unit
constexpr std::size_t kEntryBytes = 32;

// Writes into a buffer sized beforehand.
class Cursor {
 public:
  explicit Cursor(std::uint8_t* at) : at_(at) {}
  template <typename T>
  void put(T value) {
    std::memcpy(at_, &value, sizeof(T));
    at_ += sizeof(T);
  }
  void bytes(const void* data, std::size_t n) {
    if (n > 0) std::memcpy(at_, data, n);
    at_ += n;
  }
  // A 64-byte field of the header: the text, cut to 63 bytes, then zeros.
  void name(const std::string& text) {
    const std::size_t n = std::min(text.size(), kNameBytes - 1);
    std::memcpy(at_, text.data(), n);
    std::memset(at_ + n, 0, kNameBytes - n);
    at_ += kNameBytes;
  }

 private:
  std::uint8_t* at_;
};

}  // namespace

Writer::Writer(std::string application, std::string schema, std::uint32_t schema_version)
    : application_(std::move(application)),
      schema_(std::move(schema)),
      schema_version_(schema_version) {}

std::uint16_t Writer::id_of(const std::string& name) {
  if (name.empty()) throw std::invalid_argument("GSD chunk names must not be empty");
  const auto found = std::find(names_.begin(), names_.end(), name);
  if (found != names_.end()) return static_cast<std::uint16_t>(found - names_.begin());
  if (names_.size() >= 0xFFFF) throw std::length_error("a GSD file holds at most 65535 names");
  names_.push_back(name);
  return static_cast<std::uint16_t>(names_.size() - 1);
}

void Writer::add(const std::string& name, Type type, std::uint64_t N, std::uint32_t M,
                 std::size_t element_bytes, const void* data, std::size_t count) {
  if (M == 0) throw std::invalid_argument("GSD chunk " + name + ": M must be >= 1");
  if (count != N * M)
    throw std::invalid_argument("GSD chunk " + name + ": " + std::to_string(count) +
                                " values for " + std::to_string(N) + " x " + std::to_string(M));
  const std::uint16_t id = id_of(name);
  if (std::find(frame_ids_.begin(), frame_ids_.end(), id) != frame_ids_.end())
    throw std::invalid_argument("GSD chunk " + name + " twice in frame " + std::to_string(frame_));
  frame_ids_.push_back(id);
  index_.push_back(
      {frame_, N, static_cast<std::int64_t>(kHeaderBytes + data_.size()), M, id, type});
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  data_.insert(data_.end(), bytes, bytes + count * element_bytes);
}

void Writer::chunk(const std::string& name, std::uint64_t N, std::uint32_t M,
                   const std::vector<float>& values) {
  add(name, Type::float32, N, M, sizeof(float), values.data(), values.size());
}
void Writer::chunk(const std::string& name, std::uint64_t N, std::uint32_t M,
                   const std::vector<double>& values) {
  add(name, Type::float64, N, M, sizeof(double), values.data(), values.size());
}
void Writer::chunk(const std::string& name, std::uint64_t N, std::uint32_t M,
                   const std::vector<std::uint32_t>& values) {
  add(name, Type::uint32, N, M, sizeof(std::uint32_t), values.data(), values.size());
}
void Writer::chunk(const std::string& name, std::uint64_t N, std::uint32_t M,
                   const std::vector<std::uint64_t>& values) {
  add(name, Type::uint64, N, M, sizeof(std::uint64_t), values.data(), values.size());
}
void Writer::chunk(const std::string& name, std::uint64_t N, std::uint32_t M,
                   const std::vector<std::int64_t>& values) {
  add(name, Type::int64, N, M, sizeof(std::int64_t), values.data(), values.size());
}
void Writer::chunk(const std::string& name, std::uint64_t N, std::uint32_t M,
                   const std::vector<std::uint8_t>& values) {
  add(name, Type::uint8, N, M, 1, values.data(), values.size());
}

void Writer::strings(const std::string& name, const std::vector<std::string>& values) {
  std::size_t width = 1;
  for (const std::string& s : values) width = std::max(width, s.size() + 1);
  std::vector<std::uint8_t> chars(values.size() * width, 0);
  for (std::size_t k = 0; k < values.size(); ++k)
    std::memcpy(chars.data() + k * width, values[k].data(), values[k].size());
  add(name, Type::int8, values.size(), static_cast<std::uint32_t>(width), 1, chars.data(),
      chars.size());
}

void Writer::end_frame() {
  ++frame_;
  frame_ids_.clear();
}

std::vector<std::uint8_t> Writer::bytes() const {
  if (!frame_ids_.empty())
    throw std::logic_error("GSD frame " + std::to_string(frame_) + " was not ended");
  std::vector<Entry> index = index_;
  std::stable_sort(index.begin(), index.end(), [](const Entry& a, const Entry& b) {
    return a.frame != b.frame ? a.frame < b.frame : a.id < b.id;
  });
  std::vector<std::uint8_t> names;
  for (const std::string& name : names_) {
    names.insert(names.end(), name.begin(), name.end());
    names.push_back(0);
  }
  names.push_back(0);  // the empty name that ends the list
  names.resize((names.size() + kNameBytes - 1) / kNameBytes * kNameBytes, 0);

  const std::uint64_t index_location = kHeaderBytes + data_.size();
  const std::uint64_t names_location = index_location + index.size() * kEntryBytes;
  std::vector<std::uint8_t> out(names_location + names.size(), 0);
  Cursor at(out.data());
  at.put(kMagic);
  at.put(index_location);
  at.put(static_cast<std::uint64_t>(index.size()));  // exactly full: no end marker needed
  at.put(names_location);
  at.put(static_cast<std::uint64_t>(names.size() / kNameBytes));
  at.put(schema_version_);
  at.put(make_version(2, 0));
  at.name(application_);
  at.name(schema_);
  Cursor data(out.data() + kHeaderBytes);  // after the reserved bytes, left 0
  data.bytes(data_.data(), data_.size());
  for (const Entry& e : index) {
    data.put(e.frame);
    data.put(e.N);
    data.put(e.location);
    data.put(e.M);
    data.put(e.id);
    data.put(static_cast<std::uint8_t>(e.type));
    data.put(std::uint8_t{0});  // flags
  }
  data.bytes(names.data(), names.size());
  return out;
}

}  // namespace sweep::results::gsd
