#pragma once
// The blocks of a case file, each read by its own function (case_reader.cpp calls them in order).
#include "hemo/coupling/scene.hpp"
#include "hemo/io/json_section.hpp"

namespace hemo::io {

void read_geometry(JsonSection& g, Scene& sc);
void read_fluid(JsonSection& f, Scene& sc);
void read_boundaries(JsonSection& b, Scene& sc);
void read_sph(JsonSection& s, Scene& sc);
void read_compliant_wall(JsonSection& s, Scene& sc);
// The case file's JSON (case_json.cpp): CaseError for a file that cannot hold a case, malformed JSON or a key
// given twice in one object.
nlohmann::json read_case_json(const std::string& path);

// Reads a child block with `reader` and attaches its resolved form to the parent: a required block, an optional
// one (its keys at their defaults when it is left out), or one whose presence the rule decides (`required`).
template <class Reader>
void read_block(JsonSection& parent, const std::string& key, bool required, Reader&& reader) {
  JsonSection s = required ? parent.child(key) : parent.child_or_empty(key);
  reader(s);
  s.finish();
  parent.attach(key, s.resolved());
}
template <class Reader>
void read_block(JsonSection& parent, const io::Key<io::Required<io::Section>>& key, Reader&& reader) {
  read_block(parent, std::string(key.name()), true, reader);
}
template <class Reader>
void read_block(JsonSection& parent, const io::Key<io::Section>& key, Reader&& reader) {
  read_block(parent, std::string(key.name()), false, reader);
}
template <class Reader>
void read_block(JsonSection& parent, const io::Key<io::Derived<io::Section>>& key, bool required, Reader&& reader) {
  read_block(parent, std::string(key.name()), required, reader);
}

// What the engine cannot run in 3D yet is refused by the reader, in one line naming the key, with this reason.
inline constexpr const char* three_d_faces =
    "3D supports periodic and wall faces only (openings come with the 3D issue)";

// The directory of the case file, for paths given relative to it.
std::string case_directory(const std::string& case_file);

// The file named by `key` (a relative path is taken from the case file's directory), which must exist as a
// regular file: a missing mask or table is reported here, naming the key, rather than when the geometry is built.
std::string input_file(JsonSection& s, const io::Key<io::Required<std::string>>& key, const Scene& sc);

}  // namespace hemo::io
