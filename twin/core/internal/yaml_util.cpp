#include "twin/core/internal/yaml_util.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <sstream>

#include <map>

#include "twin/core/error.h"
#include "twin/core/internal/text_input.h"

namespace twin::internal {
namespace {

// Counts documents and notes where the second one starts; builds nothing.
class DocumentCounter : public YAML::EventHandler {
 public:
  int documents = 0;
  bool second_seen = false;
  YAML::Mark second_start;  // the first node of the second document
  void OnDocumentStart(const YAML::Mark&) override { ++documents; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { note(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { note(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { note(m); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    note(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    note(m);
  }
  void OnMapEnd() override {}

 private:
  void note(const YAML::Mark& m) {
    if (documents == 2 && !second_seen) {
      second_seen = true;
      second_start = m;
    }
  }
};

constexpr int kMaxDepth = 64;  // our configs nest 4-5 levels; deeper input is an attack or a bug

long lineOf(const YAML::Mark& mark, long fallback) {
  return mark.line >= 0 ? long(mark.line) + 1 : fallback;
}

std::string itemPath(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

std::string keyPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

void checkTag(const YAML::Node& node, const std::string& file, long line, const std::string& path) {
  const std::string& tag = node.Tag();
  // "" (null), "?" (plain, resolved by content) and "!" (quoted) are the untagged forms.
  if (tag.empty() || tag == "?" || tag == "!") return;
  throw InputError(file, lineRef(line), path.empty() ? "document" : path,
                   "an untagged YAML value", "the tag " + quoteForMessage(tag));
}

ConfigNode convert(const YAML::Node& node, const std::string& file, const std::string& path,
                   long line, long key_line, int depth) {
  ConfigNode out;
  out.file = file;
  out.path = path;
  out.line = line;
  out.key_line = key_line;
  if (depth > kMaxDepth) {
    throw InputError(file, lineRef(line), path, "at most " + std::to_string(kMaxDepth) +
                     " levels of nesting", "deeper nesting");
  }
  checkTag(node, file, line, path);
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      out.kind = ConfigNode::Kind::kNull;
      break;
    case YAML::NodeType::Scalar:
      out.kind = ConfigNode::Kind::kScalar;
      out.text = node.Scalar();
      out.quoted = node.Tag() == "!";
      break;
    case YAML::NodeType::Sequence: {
      out.kind = ConfigNode::Kind::kSequence;
      std::size_t index = 0;
      for (const YAML::Node& item : node) {
        const long item_line = lineOf(item.Mark(), line);
        out.items.push_back(convert(item, file, itemPath(path, index), item_line, 0, depth + 1));
        ++index;
      }
      break;
    }
    case YAML::NodeType::Map: {
      out.kind = ConfigNode::Kind::kMap;
      std::map<std::string, long> seen;  // key -> line of its first occurrence
      for (const auto& kv : node) {
        const long k_line = lineOf(kv.first.Mark(), line);
        if (!kv.first.IsScalar()) {
          throw InputError(file, lineRef(k_line), path.empty() ? "document" : path,
                           "a plain text key", "a list or map used as a key");
        }
        const std::string key = kv.first.Scalar();
        const std::string child_path = keyPath(path, key);
        auto [it, inserted] = seen.emplace(key, k_line);
        if (!inserted) {
          throw InputError(file, lineRef(k_line), child_path,
                           "each key once (first at " + lineRef(it->second) + ")",
                           "the key " + quoteForMessage(key) + " again");
        }
        // An empty value's mark points at the next token (often the next line): use the key's.
        const bool empty = kv.second.IsNull() || !kv.second.IsDefined();
        const long v_line = empty ? k_line : lineOf(kv.second.Mark(), k_line);
        out.entries.emplace_back(key, convert(kv.second, file, child_path, v_line, k_line, depth + 1));
      }
      break;
    }
  }
  return out;
}

// YAML 1.2 (section 5.4) takes CR LF, LF and a lone CR as line breaks; yaml-cpp 0.7 knows only the
// first two and reads a CR-only file as one line. A lone CR becomes LF, so that lines (and the
// numbers in messages) are the file's.
std::string withLineFeeds(const std::string& text) {
  std::string out = text;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (out[i] == '\r' && (i + 1 == out.size() || out[i + 1] != '\n')) out[i] = '\n';
  }
  return out;
}

}  // namespace

ConfigNode parseYamlToConfigNode(const std::string& raw_text, const std::string& name_for_errors) {
  const std::string text = raw_text.find('\r') == std::string::npos ? raw_text : withLineFeeds(raw_text);
  // yaml-cpp 0.7's LoadAll loops forever, adding empty documents, on a stray ',' where a document
  // should start (found by fuzzing): count the documents with the event parser, stopping at two.
  std::vector<YAML::Node> docs;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentCounter counter;
    while (counter.documents < 2 && parser.HandleNextDocument(counter)) {
    }
    if (counter.documents > 1) {
      throw InputError(name_for_errors, lineRef(lineOf(counter.second_start, 1)), "YAML",
                       "a single YAML document", "a second document");
    }
    if (counter.documents == 1) docs.push_back(YAML::Load(text));
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp's guard (2000 levels) reports itself as "bad file".
    throw InputError(name_for_errors, lineRef(lineOf(e.mark, 1)), "YAML",
                     "at most " + std::to_string(kMaxDepth) + " levels of nesting",
                     "more than " + std::to_string(e.depth() - 1) + " levels");
  } catch (const YAML::Exception& e) {
    throw InputError(name_for_errors, lineRef(lineOf(e.mark, 1)), "YAML", "well-formed YAML",
                     e.msg);
  }
  if (docs.empty()) {
    ConfigNode empty;
    empty.file = name_for_errors;
    empty.line = 1;
    return empty;
  }
  try {
    return convert(docs[0], name_for_errors, "", lineOf(docs[0].Mark(), 1), 0, 0);
  } catch (const YAML::Exception& e) {
    throw InputError(name_for_errors, lineRef(lineOf(e.mark, 1)), "YAML", "well-formed YAML",
                     e.msg);
  }
}

}  // namespace twin::internal
