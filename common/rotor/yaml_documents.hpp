// The YAML documents of a text, read without yaml-cpp 0.7's endless loop, and how a node is named in messages:
// shared by the ordering-scheme loader (generator/scheme.cpp) and the model loader (runtime/src/model/);
// header-only, yaml-cpp only.
//
// yaml-cpp 0.7 (Debian 12) never returns from YAML::LoadAll on a stray ',' at the top level (the file ",", or
// "- a\n,"): its parser hands out the same empty document forever, allocating a node each time
// (jbeder/yaml-cpp#1040, fixed upstream by PR #1319 after 0.8.0; found by fuzz/fuzz_model.cpp and
// fuzz/fuzz_scheme.cpp). So the documents are counted with the event parser, stopping when one starts where the
// previous one did, and only the first is built (by YAML::Load, which reads one document).
#pragma once

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace rotor::yaml {

/// Records where each document and its root node start.
class DocumentMarks : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts, roots;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { root(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { root(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string&) override { root(mark); }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    root(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    root(mark);
  }
  void OnMapEnd() override {}

 private:
  void root(const YAML::Mark& mark) {
    if (roots.size() < starts.size()) roots.push_back(mark);
  }
};

struct Documents {
  YAML::Node first;         // the first document (a null node if there is none)
  std::size_t count = 0;    // how many documents
  YAML::Mark second_root;   // where the second one's root node starts (if count > 1)
  bool stuck = false;       // the parser stopped advancing at `stuck_at` (yaml-cpp#1040)
  YAML::Mark stuck_at;
};

/// Throws YAML::Exception for malformed YAML, as YAML::LoadAll would.
inline Documents read_documents(const std::string& text) {
  Documents out;
  std::istringstream stream(text);
  YAML::Parser parser(stream);
  DocumentMarks marks;
  while (parser.HandleNextDocument(marks)) {
    const std::size_t n = marks.starts.size();
    if (n >= 2 && marks.starts[n - 1].pos == marks.starts[n - 2].pos) {
      out.stuck = true;
      out.stuck_at = marks.starts[n - 1];
      return out;
    }
  }
  out.count = marks.starts.size();
  if (out.count > 1 && marks.roots.size() > 1) out.second_root = marks.roots[1];
  if (out.count > 0) out.first = YAML::Load(text);
  return out;
}

/// The 1-based line of a node for a message (1 when yaml-cpp has no mark for it, e.g. a node an override made).
inline int line_of(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 1 : mark.line + 1;
}

/// What a node is, for "expected X, got Y": nothing, a list, a mapping, or the scalar in quotes.
inline std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "'" + node.Scalar() + "'";
  }
}

}  // namespace rotor::yaml
