#include "hemo/io/json_section.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hemo::io {

namespace {
const nlohmann::json& empty_object() {
  static const nlohmann::json e = nlohmann::json::object();
  return e;
}
std::string type_name(const nlohmann::json& v) { return v.type_name(); }
}  // namespace

std::string shown(const std::string& text) {
  constexpr std::size_t longest = 60;
  if (text.size() <= longest) return text;
  return text.substr(0, longest - 12) + "... (" + std::to_string(text.size()) + " characters)";
}

std::string show_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

JsonSection::JsonSection(const nlohmann::json& object, std::string path, std::string file)
    : object_(object), path_(std::move(path)), file_(std::move(file)) {
  if (!object_.is_object())
    throw CaseError(one_line(file_ + ": " + (path_.empty() ? "/" : path_) + ": must be an object (got " +
                             type_name(object_) + ")"));
}

// User text (keys, values) is echoed with control characters escaped, so a message stays one line.
std::string one_line(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (static_cast<unsigned char>(c) < 0x20) out += '?';
    else out += c;
  }
  return out;
}

void JsonSection::fail(const std::string& key, const std::string& what) const {
  throw CaseError(one_line(file_ + ": " + key_path(shown(key)) + ": " + what));
}

bool JsonSection::has(const std::string& key) const { return object_.contains(key); }

const nlohmann::json& JsonSection::value(const std::string& key) const {
  if (!object_.contains(key)) fail(key, "required key is missing");
  return object_.at(key);
}

double JsonSection::number(const std::string& key) {
  const auto& v = value(key);
  if (!v.is_number()) fail(key, "must be a number (got " + type_name(v) + ")");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(key, "must be finite");
  mark(key);
  resolved_[key] = d;
  return d;
}

double JsonSection::number(const std::string& key, double fallback) {
  if (!has(key)) {
    mark(key);
    resolved_[key] = fallback;
    return fallback;
  }
  return number(key);
}

long JsonSection::integer(const std::string& key) {
  const auto& v = value(key);
  if (!v.is_number()) fail(key, "must be an integer (got " + type_name(v) + ")");
  const double d = v.get<double>();
  if (!v.is_number_integer() && d != std::floor(d)) fail(key, "must be an integer (got " + show_number(d) + ")");
  mark(key);
  const long l = v.is_number_integer() ? v.get<long>() : long(d);
  resolved_[key] = l;
  return l;
}

long JsonSection::integer(const std::string& key, long fallback) {
  if (!has(key)) {
    mark(key);
    resolved_[key] = fallback;
    return fallback;
  }
  return integer(key);
}

bool JsonSection::boolean(const std::string& key, bool fallback) {
  mark(key);
  if (!has(key)) {
    resolved_[key] = fallback;
    return fallback;
  }
  const auto& v = object_.at(key);
  if (!v.is_boolean()) fail(key, "must be true or false (got " + type_name(v) + ")");
  resolved_[key] = v.get<bool>();
  return v.get<bool>();
}

std::string JsonSection::string(const std::string& key) {
  const auto& v = value(key);
  if (!v.is_string()) fail(key, "must be a string (got " + type_name(v) + ")");
  mark(key);
  resolved_[key] = v.get<std::string>();
  return v.get<std::string>();
}

std::string JsonSection::string(const std::string& key, const std::string& fallback) {
  if (!has(key)) {
    mark(key);
    resolved_[key] = fallback;
    return fallback;
  }
  return string(key);
}

std::string JsonSection::choice(const std::string& key, const std::vector<std::string>& allowed,
                                const std::string& fallback) {
  const std::string s = fallback.empty() ? string(key) : string(key, fallback);
  if (std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(key, "unknown value \"" + shown(s) + "\" (expected one of: " + list + ")");
  }
  return s;
}

std::vector<double> JsonSection::numbers(const std::string& key, int n) {
  mark(key);
  std::vector<double> out(std::size_t(n), 0.0);
  if (!has(key)) {
    resolved_[key] = out;
    return out;
  }
  const auto& v = object_.at(key);
  const bool shape = v.is_array() && v.size() == out.size() &&
                     std::all_of(v.begin(), v.end(), [](const nlohmann::json& e) { return e.is_number(); });
  if (!shape) fail(key, n == 3 ? "must be an array of three numbers [x, y, z]" : "must be an array of two numbers [x, y]");
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = v[i].get<double>();
  resolved_[key] = out;
  return out;
}

std::vector<std::string> JsonSection::string_list(const std::string& key, const std::vector<std::string>& allowed) {
  mark(key);
  std::vector<std::string> out;
  if (!has(key)) {
    resolved_[key] = out;
    return out;
  }
  const auto& v = object_.at(key);
  if (!v.is_array()) fail(key, "must be an array of strings");
  for (const auto& e : v) {
    if (!e.is_string()) fail(key, "must be an array of strings");
    const std::string s = e.get<std::string>();
    if (std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(key, "unknown value \"" + shown(s) + "\" (expected any of: " + list + ")");
    }
    out.push_back(s);
  }
  resolved_[key] = out;
  return out;
}

double JsonSection::positive(const std::string& key, double v) const {
  if (!(v > 0)) fail(key, "must be > 0 (got " + show_number(v) + ")");
  return v;
}

double JsonSection::at_least(const std::string& key, double v, double lo) const {
  if (!(v >= lo)) fail(key, "must be >= " + show_number(lo) + " (got " + show_number(v) + ")");
  return v;
}

JsonSection JsonSection::child(const std::string& key) {
  const auto& v = value(key);
  if (!v.is_object()) fail(key, "must be an object (got " + type_name(v) + ")");
  mark(key);
  return JsonSection(v, key_path(key), file_);
}

JsonSection JsonSection::child_or_empty(const std::string& key) {
  if (!has(key)) {
    mark(key);
    return JsonSection(empty_object(), key_path(key), file_);
  }
  return child(key);
}

std::vector<JsonSection> JsonSection::object_list(const std::string& key) {
  const auto& v = value(key);
  if (!v.is_array() || v.empty()) fail(key, "must be a non-empty array of objects");
  mark(key);
  std::vector<JsonSection> out;
  for (std::size_t i = 0; i < v.size(); ++i) out.emplace_back(v[i], key_path(key) + "/" + std::to_string(i), file_);
  return out;
}

void JsonSection::finish() {
  for (const auto& [key, v] : object_.items()) {
    if (std::find(read_.begin(), read_.end(), key) != read_.end()) continue;
    std::string best;
    std::size_t best_d = 3;  // suggest only close matches
    for (const auto& k : read_) {
      const auto d = edit_distance(key, k);
      if (d < best_d) best_d = d, best = k;
    }
    fail(key, "unknown key" + (best.empty() ? std::string() : " (did you mean \"" + best + "\"?)"));
  }
}

}  // namespace hemo::io
