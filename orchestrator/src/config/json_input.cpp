#include "sweep/orchestrator/config/json_input.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <set>
#include <string>

#include "sweep/engine/file_checks.hpp"
#include "sweep/engine/state_io.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(a[i - 1]) == std::tolower(b[j - 1]);
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// Deepest nesting of arrays and objects a JSON input may have (study files need 4 or 5),
// and the largest JSON input read (the biggest study file is a few kB).
constexpr std::size_t kMaxJsonDepth = 64;
constexpr std::size_t kMaxJsonFileBytes = 16u << 20;

// Builds the document like json::parse, but knows the JSON path of every value: a number
// out of range (1e400) names its field, and nesting deeper than kMaxJsonDepth is refused
// as it opens (nothing recurses over a document that deep afterwards).
class PathTrackingSax : public nlohmann::detail::json_sax_dom_parser<json> {
 public:
  PathTrackingSax(json& result, std::string file)
      : nlohmann::detail::json_sax_dom_parser<json>(result, true), file_(std::move(file)) {}

  bool null() { return value(json_sax_dom_parser::null()); }
  bool boolean(bool x) { return value(json_sax_dom_parser::boolean(x)); }
  bool number_integer(json::number_integer_t x) {
    return value(json_sax_dom_parser::number_integer(x));
  }
  bool number_unsigned(json::number_unsigned_t x) {
    return value(json_sax_dom_parser::number_unsigned(x));
  }
  bool number_float(json::number_float_t x, const json::string_t& text) {
    return value(json_sax_dom_parser::number_float(x, text));
  }
  bool string(json::string_t& x) { return value(json_sax_dom_parser::string(x)); }
  bool binary(json::binary_t& x) { return value(json_sax_dom_parser::binary(x)); }
  bool start_object(std::size_t n) {
    open(false);
    return json_sax_dom_parser::start_object(n);
  }
  bool key(json::string_t& k) {
    frames_.back().key = k;
    if (!frames_.back().keys.insert(k).second)
      fail(file_, path(),
           "appears twice in one object (JSON would keep only the last); give it once");
    return json_sax_dom_parser::key(k);
  }
  bool end_object() { return close(json_sax_dom_parser::end_object()); }
  bool start_array(std::size_t n) {
    open(true);
    return json_sax_dom_parser::start_array(n);
  }
  bool end_array() { return close(json_sax_dom_parser::end_array()); }

  template <class Exception>
  bool parse_error(std::size_t, const std::string&, const Exception& error) {
    std::string reason = error.what();
    if (const auto bracket = reason.find("] "); bracket != std::string::npos)
      reason = reason.substr(bracket + 2);  // drop "[json.exception.parse_error.101] "
    if (error.id == 406)                    // a number that no double holds
      fail(file_, path(), reason + "; allowed: numbers a double holds (|x| < 1.8e308)");
    throw ConfigError(file_ + ": not valid JSON" + (frames_.empty() ? "" : " at " + path()) + ": " +
                      reason);
  }

 private:
  struct Frame {
    bool array = false;
    std::size_t index = 0;
    std::string key;
    std::set<std::string> keys;  ///< of an object, so far
  };

  void open(bool array) {
    if (frames_.size() >= kMaxJsonDepth)
      fail(file_, path(),
           "nested deeper than " + std::to_string(kMaxJsonDepth) +
               " arrays/objects; a sweep file needs a handful");
    frames_.push_back({array, 0, "", {}});
  }
  bool close(bool ok) {
    frames_.pop_back();
    return value(ok);
  }
  bool value(bool ok) {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return ok;
  }
  std::string path() const {
    std::string text;
    for (const Frame& f : frames_) text += "/" + (f.array ? std::to_string(f.index) : f.key);
    return text;
  }

  std::string file_;
  std::vector<Frame> frames_;
};

}  // namespace

json read_json_file(const std::string& file) {
  json result;
  PathTrackingSax sax(result, file);
  try {
    const std::vector<std::uint8_t> bytes = engine::read_input_file(file, kMaxJsonFileBytes);
    json::sax_parse(bytes.begin(), bytes.end(), &sax);
  } catch (const json::exception& error) {
    throw ConfigError(file + ": not valid JSON: " + error.what());
  } catch (const engine::StateFileError& error) {
    throw ConfigError(error.what());
  }
  return result;
}

void fail(const std::string& file, const std::string& json_path, const std::string& message) {
  throw ConfigError(file + ": " + (json_path.empty() ? "/" : json_path) + ": " + message);
}

std::string closest_key(const std::string& key, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, key.size() / 3) + 1;
  for (const std::string& candidate : known) {
    const std::size_t distance = edit_distance(key, candidate);
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

void reject_unknown_keys(const json& object, const std::vector<std::string>& known,
                         const std::string& file, const std::string& json_path) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string message = "unknown key '" + key + "'";
    const std::string suggestion = closest_key(key, known);
    if (!suggestion.empty()) message += " (did you mean '" + suggestion + "'?)";
    std::string allowed;
    for (const std::string& k : known) allowed += (allowed.empty() ? "" : ", ") + k;
    fail(file, join_path(json_path, key), message + "; allowed keys: " + allowed);
  }
}

std::string join_path(const std::string& base, const std::string& key) {
  return base + "/" + key;
}

}  // namespace sweep::orchestrator
