// The case file's text as JSON, refused in one line when it cannot be a case: not a regular file, larger than any
// case, malformed, a number beyond the double range, or a key given twice in one object (JSON parsers keep one
// of the two silently: nlohmann's the last, so {"tau": 0.5, "tau": 0.8} would run with 0.8).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "case_sections.hpp"

namespace hemo::io {

namespace {

constexpr std::uintmax_t max_case_bytes = 16u << 20;  // a case with an inline waveform table is a few hundred kB

// The JSON pointer of every key as the parser meets it, and the first key repeated within its object.
class DuplicateKeyFinder {
 public:
  bool operator()(int, nlohmann::json::parse_event_t event, const nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    switch (event) {
      case E::object_start: frames_.push_back({false, {}, {}, 0}); break;
      case E::array_start: frames_.push_back({true, {}, {}, 0}); break;
      case E::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second && duplicate_.empty()) duplicate_ = pointer();
        break;
      }
      case E::value: next_element(); break;
      case E::object_end:
      case E::array_end:
        frames_.pop_back();
        next_element();
        break;
    }
    return true;
  }
  const std::string& duplicate() const { return duplicate_; }

 private:
  struct Frame {
    bool array;
    std::set<std::string> keys;
    std::string key;
    std::size_t index;
  };
  void next_element() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  std::string pointer() const {
    std::string p;
    for (const Frame& f : frames_) p += "/" + (f.array ? std::to_string(f.index) : f.key);
    return p;
  }
  std::vector<Frame> frames_;
  std::string duplicate_;
};

}  // namespace

nlohmann::json read_case_json(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw CaseError(path + ": is a directory, not a case file");
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw CaseError(path + ": is not a regular file (a device, pipe or socket), not a case file");
  std::ifstream in(path);
  if (!in) throw CaseError(path + ": cannot open the case file");
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > max_case_bytes)
    throw CaseError(path + ": " + std::to_string(bytes) + " bytes, more than a case file's limit of " +
                    std::to_string(max_case_bytes) + " (a waveform or mask belongs in its own file)");
  std::stringstream buf;
  buf << in.rdbuf();
  DuplicateKeyFinder duplicates;
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(buf.str(), std::ref(duplicates));
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    if (what.size() > 240) what = what.substr(0, 228) + "...";
    const auto p = what.find("parse error");
    throw CaseError(one_line(path + ": malformed JSON: " + (p == std::string::npos ? what : what.substr(p))));
  } catch (const nlohmann::json::out_of_range& e) {
    std::string what = e.what();
    if (what.size() > 160) what = what.substr(0, 148) + "...'";
    const auto p = what.find("number overflow");
    throw CaseError(one_line(path + ": malformed JSON: " + (p == std::string::npos ? what : what.substr(p)) +
                             " (beyond the range of a double, about 1.8e308)"));
  }
  if (!duplicates.duplicate().empty())
    throw CaseError(one_line(path + ": " + duplicates.duplicate() +
                             ": key given twice in one object (JSON keeps only one of them; remove the other)"));
  return root;
}

}  // namespace hemo::io
