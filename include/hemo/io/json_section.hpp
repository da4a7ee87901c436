#pragma once
// Declared-schema access to one JSON object of a case file. Every read names its key; finish() then rejects any
// key that was not read (with a "did you mean" suggestion). Errors are CaseError with one line:
//   <file>: <json path>: <what is wrong>
// The resolved() object collects every value read, defaults included, for case.resolved.json.
// A key is read by its name and a default given in place, or through its declaration (case_key.hpp: Key<T>), whose
// name and default are the declaration's: number(keys::fluid::density_kg_m3).
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hemo/io/case_key.hpp"

namespace hemo::io {

class CaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A key or value of the user's as a message echoes it: a long one (over 60 characters) by its start and length.
std::string shown(const std::string& text);

class JsonSection {
 public:
  JsonSection(const nlohmann::json& object, std::string path, std::string file);

  bool has(const std::string& key) const;
  const std::string& path() const { return path_; }
  std::string key_path(const std::string& key) const { return path_ + "/" + key; }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

  double number(const std::string& key);
  double number(const std::string& key, double fallback);
  long integer(const std::string& key);
  long integer(const std::string& key, long fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  std::string choice(const std::string& key, const std::vector<std::string>& allowed, const std::string& fallback);
  // An optional array of `n` numbers [x, y(, z)], zeros by default.
  std::vector<double> numbers(const std::string& key, int n);
  // An optional array of strings, each one of `allowed` (default: empty).
  std::vector<std::string> string_list(const std::string& key, const std::vector<std::string>& allowed);

  // Range checks on a value already read, naming the key.
  double positive(const std::string& key, double v) const;
  double at_least(const std::string& key, double v, double lo) const;

  JsonSection child(const std::string& key);           // a required object
  JsonSection child_or_empty(const std::string& key);  // an optional object
  std::vector<JsonSection> object_list(const std::string& key);  // a required non-empty array of objects

  // Through a declared key: its name, and its default when it has one. A Required key must be given; a Derived
  // key is read with the value derived in its place, or (without one) as a key that was given.
  template <class T>
  bool has(const Key<T>& k) const { return has(name_of(k)); }
  template <class T>
  [[noreturn]] void fail(const Key<T>& k, const std::string& what) const { fail(name_of(k), what); }
  double number(const Key<double>& k) { return number(name_of(k), k.fallback); }
  double number(const Key<Required<double>>& k) { return number(name_of(k)); }
  double number(const Key<Derived<double>>& k) { return number(name_of(k)); }
  double number(const Key<Derived<double>>& k, double derived) { return number(name_of(k), derived); }
  long integer(const Key<long>& k) { return integer(name_of(k), k.fallback); }
  long integer(const Key<Required<long>>& k) { return integer(name_of(k)); }
  bool boolean(const Key<bool>& k) { return boolean(name_of(k), k.fallback); }
  std::string string(const Key<std::string_view>& k) { return string(name_of(k), std::string(k.fallback)); }
  std::string string(const Key<Required<std::string>>& k) { return string(name_of(k)); }
  std::string string(const Key<Derived<std::string>>& k, const std::string& derived) {
    return string(name_of(k), derived);
  }
  template <NamedEnum E>
  E choice(const Key<E>& k) { return parsed<E>(k, string(name_of(k), std::string(name(k.fallback)))); }
  template <NamedEnum E>
  E choice(const Key<Required<E>>& k) { return parsed<E>(k, string(name_of(k))); }
  template <NamedEnum E>
  std::vector<E> choice_list(const Key<ListOf<E>>& k) {
    std::vector<E> out;
    for (const auto& s : string_list(name_of(k), spellings<E>())) out.push_back(*parse<E>(s));
    return out;
  }
  std::vector<double> numbers(const Key<ZeroVector>& k, int n) { return numbers(name_of(k), n); }
  // The value read and checked in one: positive(k) is positive(k, number(k)).
  template <class T>
  double positive(const Key<T>& k, double v) const { return positive(name_of(k), v); }
  template <class T>
  double at_least(const Key<T>& k, double v, double lo) const { return at_least(name_of(k), v, lo); }
  template <class T>
  double positive(const Key<T>& k) { return positive(k, number(k)); }
  template <class T>
  double at_least(const Key<T>& k, double lo) { return at_least(k, number(k), lo); }
  JsonSection child(const Key<Required<Section>>& k) { return child(name_of(k)); }
  JsonSection child(const Key<Derived<Section>>& k) { return child(name_of(k)); }
  JsonSection child_or_empty(const Key<Section>& k) { return child_or_empty(name_of(k)); }
  JsonSection child_or_empty(const Key<Derived<Section>>& k) { return child_or_empty(name_of(k)); }
  std::vector<JsonSection> object_list(const Key<Derived<Section>>& k) { return object_list(name_of(k)); }

  // Rejects unknown keys; stores this section (and its children) into the parent's resolved object.
  void finish();
  nlohmann::json& resolved() { return resolved_; }
  void attach(const std::string& key, const nlohmann::json& value) { resolved_[key] = value; }

 private:
  const nlohmann::json& value(const std::string& key) const;
  void mark(const std::string& key) { read_.push_back(key); }
  template <class T>
  static std::string name_of(const Key<T>& k) { return std::string(k.name()); }
  template <NamedEnum E>
  static std::vector<std::string> spellings() {
    std::vector<std::string> out;
    for (const auto& n : name_table(E{})) out.emplace_back(n.name);
    return out;
  }
  // The choice a text names, or a failure listing the spellings.
  template <NamedEnum E, class K>
  E parsed(const K& k, const std::string& text) const {
    if (const auto e = parse<E>(text)) return *e;
    fail(k, "unknown value \"" + shown(text) + "\" (expected one of: " + name_list<E>() + ")");
  }

  const nlohmann::json& object_;
  std::string path_;
  std::string file_;
  std::vector<std::string> read_;
  nlohmann::json resolved_ = nlohmann::json::object();
};

// Text with control characters escaped (\n as "\\n"), so that an error message echoing user input is one line.
std::string one_line(const std::string& text);

// A number as a message shows it (shortest %g form: 4e-05, not 0.000040).
std::string show_number(double v);

// Levenshtein distance, for "did you mean" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace hemo::io
