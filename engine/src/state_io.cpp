#include "sweep/engine/state_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "sweep/engine/file_checks.hpp"

namespace sweep::engine {
namespace {

// "SWEEPCKP" as a little-endian 64-bit word.
constexpr std::uint64_t kMagic = 0x504B435045455753ULL;
// "SWEEPSUM": the head of a sealed blob.
constexpr std::uint64_t kSealMagic = 0x4D55535045455753ULL;
constexpr std::size_t kSealHeaderBytes = 24;  // magic, payload length, checksum

// FNV-1a, 64 bits: every byte changes it; a damaged blob is caught, not an attacker.
std::uint64_t fnv1a(const std::uint8_t* data, std::size_t n) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (std::size_t k = 0; k < n; ++k) {
    hash ^= data[k];
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

std::uint64_t load_u64(const std::uint8_t* p) {
  std::uint64_t x = 0;
  for (int k = 0; k < 8; ++k) x |= static_cast<std::uint64_t>(p[k]) << (8 * k);
  return x;
}

bool parse_double(const std::string& field, double& out) {
  const char* begin = field.data();
  const char* end = begin + field.size();
  while (begin < end && *begin == ' ') ++begin;
  while (end > begin && (end[-1] == ' ' || end[-1] == '\r')) --end;
  const auto [ptr, ec] = std::from_chars(begin, end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

}  // namespace

std::string state_csv(const ParticleState& state) {
  std::ostringstream out;
  out.precision(17);
  out << "kind,x,y,vx,vy\n";
  for (std::size_t k = 0; k < state.size(); ++k)
    out << (k < state.n_agents ? "agent" : "wall") << ',' << state.r[k].x() << ',' << state.r[k].y()
        << ',' << state.v[k].x() << ',' << state.v[k].y() << '\n';
  return out.str();
}

void write_state_csv(const std::string& path, const ParticleState& state) {
  const std::string text = state_csv(state);
  write_file_atomically(path, std::vector<std::uint8_t>(text.begin(), text.end()));
}

std::vector<std::uint8_t> read_input_file(const std::string& path, std::size_t max_bytes) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0)
    throw StateFileError(path + ": cannot open the file for reading: " + std::strerror(errno));
  if (S_ISDIR(info.st_mode)) throw StateFileError(path + ": is a folder, not a file");
  if (!S_ISREG(info.st_mode))
    throw StateFileError(path + ": is a device, pipe or other special file, not a regular file");
  if (static_cast<std::uintmax_t>(info.st_size) > max_bytes)
    throw StateFileError(path + ": " + std::to_string(info.st_size) + " bytes; at most " +
                         std::to_string(max_bytes) + " are read from such a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StateFileError(path + ": cannot open the file for reading");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(info.st_size));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<std::size_t>(in.gcount()) != bytes.size())
    throw StateFileError(path + ": read failed (the file changed while it was read?)");
  return bytes;
}

ParticleState read_state_csv(const std::string& path) {
  std::vector<int> lines;
  return read_state_csv(path, lines);
}

ParticleState read_state_csv(const std::string& path, std::vector<int>& file_lines) {
  const std::vector<std::uint8_t> bytes = read_input_file(path, kMaxStateFileBytes);
  std::istringstream in(std::string(bytes.begin(), bytes.end()));
  std::string line;
  if (!std::getline(in, line))
    throw StateFileError(path + ": empty file; expected the header 'kind,x,y,vx,vy'");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != "kind,x,y,vx,vy")
    throw StateFileError(path + ":1: header is '" + line + "'; expected 'kind,x,y,vx,vy'");
  std::vector<Vec2> agents_r, agents_v, walls_r, walls_v;
  std::vector<int> agent_lines, wall_lines;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r") continue;
    std::vector<std::string> fields;
    std::stringstream row(line);
    std::string field;
    while (std::getline(row, field, ',')) fields.push_back(field);
    const std::string where = path + ":" + std::to_string(number) + ": ";
    if (fields.size() != 5)
      throw StateFileError(where + "expected 5 fields (kind,x,y,vx,vy), got " +
                           std::to_string(fields.size()));
    double values[4];
    for (int c = 0; c < 4; ++c)
      if (!parse_double(fields[c + 1], values[c]))
        throw StateFileError(where + "field " + std::to_string(c + 2) + " ('" + fields[c + 1] +
                             "') is not a finite number");
    const std::string& kind = fields[0];
    if (kind == "agent") {
      agents_r.emplace_back(values[0], values[1]);
      agents_v.emplace_back(values[2], values[3]);
      agent_lines.push_back(number);
    } else if (kind == "wall") {
      walls_r.emplace_back(values[0], values[1]);
      walls_v.emplace_back(values[2], values[3]);
      wall_lines.push_back(number);
    } else {
      throw StateFileError(where + "kind is '" + kind + "'; allowed: agent, wall");
    }
  }
  if (agents_r.empty()) throw StateFileError(path + ": no agent rows");
  ParticleState state;
  state.n_agents = agents_r.size();
  state.r = agents_r;
  state.r.insert(state.r.end(), walls_r.begin(), walls_r.end());
  state.v = agents_v;
  state.v.insert(state.v.end(), walls_v.begin(), walls_v.end());
  state.a.assign(state.r.size(), Vec2::Zero());
  file_lines = agent_lines;
  file_lines.insert(file_lines.end(), wall_lines.begin(), wall_lines.end());
  return state;
}

namespace {

std::string metres(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x << " m";
  return out.str();
}

// The walls are particles of the model's diameter d, as the engine builds them: no two
// neighbours on the ring further apart than d (an agent would pass between them), and no
// agent's centre nearer to the ring than d/2 (half an agent inside the wall). A state
// written with another d breaks one or the other.
template <typename Line>
void check_walls_fit_d(const ParticleState& state, double ring, double d, const Line& line) {
  std::vector<std::size_t> walls;
  for (std::size_t k = state.n_agents; k < state.size(); ++k) walls.push_back(k);
  const auto angle = [&](std::size_t k) { return std::atan2(state.r[k].y(), state.r[k].x()); };
  std::sort(walls.begin(), walls.end(),
            [&](std::size_t a, std::size_t b) { return angle(a) < angle(b); });
  double widest = -1;
  std::size_t from = 0, to = 0;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const std::size_t a = walls[i], b = walls[(i + 1) % walls.size()];
    if (const double gap = (state.r[b] - state.r[a]).norm(); gap > widest)
      widest = gap, from = std::min(a, b), to = std::max(a, b);
  }
  if (widest > d * (1 + 1e-9))
    throw StateFileError(line(from) + " and " + line(to) + ": neighbouring wall particles " +
                         metres(widest) + " apart, more than the model's d = " + metres(d) +
                         ": an agent would pass between them; wall particles have the "
                         "diameter d and must be at most d apart (was the state written "
                         "with another d?)");
  for (std::size_t k = 0; k < state.n_agents; ++k)
    if (state.r[k].norm() > ring - d / 2)
      throw StateFileError(line(k) + ": agent at distance " + metres(state.r[k].norm()) +
                           " from the origin, less than d/2 = " + metres(d / 2) +
                           " from the wall ring (radius " + metres(ring) +
                           "): it would overlap the walls by more than half the model's d = " +
                           metres(d) + " (was the state written with another d?)");
}

}  // namespace

void check_arena_state(const ParticleState& state, const std::vector<int>& file_lines, double d,
                       const std::string& path) {
  const auto line = [&](std::size_t k) {
    return k < file_lines.size() ? path + ":" + std::to_string(file_lines[k])
                                 : path + " (particle " + std::to_string(k) + ")";
  };
  if (state.n_walls() < 3)
    throw StateFileError(path + ": " + std::to_string(state.n_walls()) +
                         " wall rows; a state file needs the wall ring that defines its arena "
                         "(kind 'wall', centred at the origin; `sweep simulate` writes them)");
  // The ring's radius: the walls' median distance from the origin (one stray row cannot
  // move it, as it would a mean).
  std::vector<double> radii;
  for (std::size_t k = state.n_agents; k < state.size(); ++k) radii.push_back(state.r[k].norm());
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  const double ring = radii[radii.size() / 2];
  for (std::size_t k = state.n_agents; k < state.size(); ++k)
    if (std::abs(state.r[k].norm() - ring) > d)
      throw StateFileError(line(k) + ": wall at distance " + std::to_string(state.r[k].norm()) +
                           " m from the origin, the ring's radius is " + std::to_string(ring) +
                           " m; the walls must form one ring (within d = " + std::to_string(d) +
                           " m)");
  for (std::size_t k = 0; k < state.n_agents; ++k)
    if (state.r[k].norm() > ring)
      throw StateFileError(line(k) + ": agent at distance " + std::to_string(state.r[k].norm()) +
                           " m from the origin, outside the wall ring (radius " +
                           std::to_string(ring) + " m)");
  // Two particles at one point: the force between them has no direction.
  std::vector<std::size_t> order(state.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  const auto before = [&](std::size_t a, std::size_t b) {
    return state.r[a].x() < state.r[b].x() ||
           (state.r[a].x() == state.r[b].x() && state.r[a].y() < state.r[b].y());
  };
  std::sort(order.begin(), order.end(), before);
  for (std::size_t k = 1; k < order.size(); ++k)
    if (state.r[order[k]] == state.r[order[k - 1]]) {
      const std::size_t a = std::min(order[k], order[k - 1]), b = std::max(order[k], order[k - 1]);
      throw StateFileError(line(a) + " and " + line(b) +
                           ": two particles at the same position; each needs its own place");
    }
  check_walls_fit_d(state, ring, d, line);
}

void BinaryWriter::u32(std::uint32_t x) {
  for (int k = 0; k < 4; ++k) bytes_.push_back(static_cast<std::uint8_t>(x >> (8 * k)));
}
void BinaryWriter::u64(std::uint64_t x) {
  for (int k = 0; k < 8; ++k) bytes_.push_back(static_cast<std::uint8_t>(x >> (8 * k)));
}
void BinaryWriter::i64(std::int64_t x) {
  u64(static_cast<std::uint64_t>(x));
}
void BinaryWriter::f64(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  u64(bits);
}
void BinaryWriter::str(const std::string& s) {
  u64(s.size());
  bytes_.insert(bytes_.end(), s.begin(), s.end());
}
void BinaryWriter::f64s(const std::vector<double>& xs) {
  u64(xs.size());
  for (double x : xs) f64(x);
}
void BinaryWriter::vec2s(const std::vector<Vec2>& xs) {
  u64(xs.size());
  for (const Vec2& x : xs) f64(x.x()), f64(x.y());
}

void BinaryReader::take(void* out, std::size_t n) {
  if (bytes_.size() - pos_ < n) throw StateFileError("checkpoint is truncated");
  std::memcpy(out, bytes_.data() + pos_, n);
  pos_ += n;
}
std::uint32_t BinaryReader::u32() {
  std::uint8_t b[4];
  take(b, 4);
  std::uint32_t x = 0;
  for (int k = 0; k < 4; ++k) x |= static_cast<std::uint32_t>(b[k]) << (8 * k);
  return x;
}
std::uint64_t BinaryReader::u64() {
  std::uint8_t b[8];
  take(b, 8);
  std::uint64_t x = 0;
  for (int k = 0; k < 8; ++k) x |= static_cast<std::uint64_t>(b[k]) << (8 * k);
  return x;
}
std::int64_t BinaryReader::i64() {
  return static_cast<std::int64_t>(u64());
}
double BinaryReader::f64() {
  const std::uint64_t bits = u64();
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}
std::string BinaryReader::str() {
  const std::uint64_t n = u64();
  if (bytes_.size() - pos_ < n) throw StateFileError("checkpoint is truncated");
  std::string s(reinterpret_cast<const char*>(bytes_.data() + pos_), n);
  pos_ += n;
  return s;
}
std::vector<double> BinaryReader::f64s() {
  const std::uint64_t n = u64();
  if ((bytes_.size() - pos_) / 8 < n) throw StateFileError("checkpoint is truncated");
  std::vector<double> xs(n);
  for (double& x : xs) x = f64();
  return xs;
}
std::vector<Vec2> BinaryReader::vec2s() {
  const std::uint64_t n = u64();
  if ((bytes_.size() - pos_) / 16 < n) throw StateFileError("checkpoint is truncated");
  std::vector<Vec2> xs(n);
  for (Vec2& x : xs) {
    const double a = f64();
    x = Vec2(a, f64());
  }
  return xs;
}

void write_particles(BinaryWriter& out, const ParticleState& state) {
  out.u64(state.n_agents);
  out.i64(state.step);
  out.f64(state.time);
  out.vec2s(state.r);
  out.vec2s(state.v);
  out.vec2s(state.a);
  out.vec2s(state.r_binned);
  out.vec2s(state.vc);
}

ParticleState read_particles(BinaryReader& in, bool with_crowd_velocity) {
  ParticleState state;
  state.n_agents = in.u64();
  state.step = in.i64();
  state.time = in.f64();
  state.r = in.vec2s();
  state.v = in.vec2s();
  state.a = in.vec2s();
  state.r_binned = in.vec2s();
  if (with_crowd_velocity) state.vc = in.vec2s();
  if (state.v.size() != state.r.size() || state.a.size() != state.r.size() ||
      (!state.r_binned.empty() && state.r_binned.size() != state.r.size()) ||
      (!state.vc.empty() && state.vc.size() != state.n_agents) || state.n_agents > state.r.size())
    throw StateFileError("checkpoint is inconsistent (array sizes differ)");
  return state;
}

std::vector<std::uint8_t> encode_checkpoint(const ParticleState& state) {
  BinaryWriter out;
  out.u64(kMagic);
  out.u32(kCheckpointVersion);
  write_particles(out, state);
  return out.bytes();
}

std::vector<std::uint8_t> seal_blob(const std::vector<std::uint8_t>& payload) {
  BinaryWriter out;
  out.u64(kSealMagic);
  out.u64(payload.size());
  out.u64(fnv1a(payload.data(), payload.size()));
  std::vector<std::uint8_t> sealed = out.bytes();
  sealed.insert(sealed.end(), payload.begin(), payload.end());
  return sealed;
}

bool is_sealed(const std::vector<std::uint8_t>& blob) {
  return blob.size() >= kSealHeaderBytes && load_u64(blob.data()) == kSealMagic;
}

std::vector<std::uint8_t> unseal_blob(const std::vector<std::uint8_t>& blob) {
  if (!is_sealed(blob)) return blob;  // written before blobs were sealed
  const std::uint64_t length = load_u64(blob.data() + 8);
  if (length != blob.size() - kSealHeaderBytes)
    throw StateFileError(
        "stored blob is damaged: " + std::to_string(blob.size() - kSealHeaderBytes) +
        " bytes where its seal says " + std::to_string(length));
  const std::uint8_t* payload = blob.data() + kSealHeaderBytes;
  if (fnv1a(payload, length) != load_u64(blob.data() + 16))
    throw StateFileError("stored blob is damaged: its checksum does not match its bytes");
  return std::vector<std::uint8_t>(payload, payload + length);
}

ParticleState decode_checkpoint(const std::vector<std::uint8_t>& sealed_or_not) {
  const std::vector<std::uint8_t> bytes = unseal_blob(sealed_or_not);
  BinaryReader in(bytes);
  if (bytes.size() < 12 || in.u64() != kMagic)
    throw StateFileError("not a sweep checkpoint (bad magic)");
  const std::uint32_t version = in.u32();
  if (version < kOldestCheckpointVersion || version > kCheckpointVersion)
    throw StateFileError("checkpoint format version " + std::to_string(version) +
                         " is not supported (this build reads versions " +
                         std::to_string(kOldestCheckpointVersion) + " to " +
                         std::to_string(kCheckpointVersion) + ")");
  ParticleState state = read_particles(in, version >= 2);
  if (!in.at_end()) throw StateFileError("checkpoint has trailing bytes");
  return state;
}

void write_file_atomically(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  const std::string temporary = path + ".tmp" + std::to_string(::getpid());
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw StateFileError(path + ": cannot write: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      ::close(fd);
      ::unlink(temporary.c_str());
      throw StateFileError(path + ": write failed: " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    ::unlink(temporary.c_str());
    throw StateFileError(path + ": rename failed: " + std::strerror(errno));
  }
}

std::vector<std::uint8_t> read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StateFileError(path + ": cannot open for reading");
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in),
                                   std::istreambuf_iterator<char>());
}

}  // namespace sweep::engine
