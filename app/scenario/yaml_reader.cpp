#include "app/scenario/yaml_reader.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

#include "app/infra/errors.hpp"
#include "app/infra/files.hpp"

namespace sm7::app {
namespace {

std::string join_key(const std::string& parent, const std::string& child) {
  return parent.empty() ? child : parent + "." + child;
}

// Remembers where each document starts, and counts the values of each document as a reader of its
// tree meets them, an alias counting as everything its anchor holds. The count is made from the
// events (each anchored value's count kept once), so it costs the file's length even when the tree
// it describes is astronomically large; it stops the load once the count passes kMaxYamlValues.
class DocumentShape : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  std::optional<YAML::Mark> too_large;  // where the count passed kMaxYamlValues

  void OnDocumentStart(const YAML::Mark& mark) override {
    starts.push_back(mark);
    total_ = 0;
    anchored_.clear();
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor, 1); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto it = anchored_.find(anchor);
    leaf(mark, YAML::NullAnchor, it == anchored_.end() ? 1 : it->second);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string&) override {
    leaf(mark, anchor, 1);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, anchor);
  }
  void OnMapEnd() override { close(); }

 private:
  // A double: an alias may stand for 10^30 values.
  void count(const YAML::Mark& mark, double values) {
    total_ += values;
    if (total_ > static_cast<double>(kMaxYamlValues) && !too_large) too_large = mark;
  }
  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, double values) {
    if (anchor != YAML::NullAnchor) anchored_[anchor] = values;
    count(mark, values);
  }
  void open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    open_.push_back({anchor, total_});
    count(mark, 1);
  }
  void close() {
    const auto [anchor, before] = open_.back();
    open_.pop_back();
    if (anchor != YAML::NullAnchor) anchored_[anchor] = total_ - before;
  }
  double total_ = 0;                                     // values so far in this document
  std::vector<std::pair<YAML::anchor_t, double>> open_;  // open collections: anchor, total_ before
  std::map<YAML::anchor_t, double> anchored_;            // each anchor's count
};

// yaml-cpp 0.7's LoadAll never returns on a ',' outside any [list] or {map} (a file that starts with
// one, say): the parser reads an empty document there without moving on, and LoadAll collects such
// documents until memory runs out. So the documents are walked first, without building them, and a
// document that starts where the one before it did is refused as invalid YAML at that place. The
// same walk refuses a document whose aliases make it larger than kMaxYamlValues values (ten levels
// of ten-fold aliases in a few hundred bytes are 10^10 values: reading them would take hours or all
// memory).
void refuse_stuck_or_huge_parse(const std::string& path, const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentShape documents;
  while (parser.HandleNextDocument(documents)) {
    const auto n = documents.starts.size();
    if (n >= 2 && documents.starts[n - 1].pos == documents.starts[n - 2].pos) {
      const YAML::Mark& at = documents.starts.back();
      const std::string what = at.pos >= 0 && static_cast<std::size_t>(at.pos) < text.size()
                                   ? "'" + text.substr(static_cast<std::size_t>(at.pos), 1) + "'"
                                   : "the end of the file";
      throw UserError(path + ":" + std::to_string(at.line + 1) + ": not valid YAML: unexpected " +
                      what + " (a ',' belongs inside [ ] or { })");
    }
    if (documents.too_large) {
      throw UserError(
          path + ":" + std::to_string(documents.too_large->line + 1) + ": expected at most " +
          std::to_string(kMaxYamlValues) +
          " values in the file with its aliases (*name) expanded, got more from here on");
    }
  }
}

// Whether a is b with one letter left out, one added, or two neighbours swapped: a misspelling of
// b (a letter changed is not one: fx_px and fy_px, theta1_deg and theta2_deg are both keys).
bool misspelling_of(const std::string& a, const std::string& b) {
  if (a == b) return false;
  const std::string& longer = a.size() > b.size() ? a : b;
  const std::string& shorter = a.size() > b.size() ? b : a;
  if (longer.size() == shorter.size() + 1) {
    std::size_t i = 0;
    while (i < shorter.size() && shorter[i] == longer[i]) ++i;
    return shorter.compare(i, std::string::npos, longer, i + 1, std::string::npos) == 0;
  }
  if (a.size() != b.size()) return false;
  std::size_t i = 0;
  while (a[i] == b[i]) ++i;
  return i + 1 < a.size() && a[i] == b[i + 1] && a[i + 1] == b[i] &&
         a.compare(i + 2, std::string::npos, b, i + 2, std::string::npos) == 0;
}

}  // namespace

YamlValue::YamlValue(YAML::Node node, std::shared_ptr<const std::string> file, std::string key)
    : node_(std::move(node)), file_(std::move(file)), key_(std::move(key)) {}

YamlValue YamlValue::load_file(const std::string& path) {
  if (const std::string problem = file_problem(path); !problem.empty()) {
    throw UserError(path + ": " + problem + " (expected a YAML file)");
  }
  std::ifstream in(path);
  if (!in) throw UserError(path + ": cannot be read (expected a YAML file)");
  std::ostringstream text;
  text << in.rdbuf();
  std::vector<YAML::Node> documents;
  try {
    refuse_stuck_or_huge_parse(path, text.str());
    std::istringstream documents_in(text.str());
    documents = YAML::LoadAll(documents_in);
  } catch (const YAML::ParserException& e) {
    throw UserError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  const auto file = std::make_shared<const std::string>(path);
  if (documents.size() > 1) {
    // yaml-cpp's Load would read the first document and drop the rest without a word.
    YamlValue(documents[1], file, "")
        .fail("one YAML document (this file has " + std::to_string(documents.size()) +
              "; a second one starts with '---')");
  }
  return from_tree(documents.empty() ? YAML::Node() : documents.front(), path);
}

YamlValue YamlValue::from_tree(const YAML::Node& root, const std::string& path) {
  const auto file = std::make_shared<const std::string>(path);
  YamlValue value(root, file, "");
  if (!root.IsMap()) value.fail("a YAML map at the top of the file");
  check_keys(root, file, "");
  return value;
}

// yaml-cpp keeps a map's duplicate keys and answers lookups with the first, so a key given twice
// would silently lose its second value; and a list or map used as a key cannot be read by name.
// Both are refused for every map of the file, once, at load.
void YamlValue::check_keys(const YAML::Node& node, const std::shared_ptr<const std::string>& file,
                           const std::string& key) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check_keys(node[i], file, key + "[" + std::to_string(i) + "]");
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> lines;  // key -> the line it first stands on
  for (const auto& entry : node) {
    if (!entry.first.IsScalar()) {
      YamlValue(entry.first, file, key.empty() ? "(a key)" : key + ".(a key)")
          .fail("a plain name as the key (a list or map cannot be a key)");
    }
    const std::string name = entry.first.Scalar();
    const int line = entry.first.Mark().line + 1;
    if (const auto [it, fresh] = lines.emplace(name, line); !fresh) {
      YamlValue(entry.first, file, join_key(key, name))
          .fail("each key once (it is given again here, first on line " +
                std::to_string(it->second) + ")");
    }
    check_keys(entry.second, file, join_key(key, name));
  }
}

std::string YamlValue::where() const {
  std::string at = file();
  if (!node_.Mark().is_null()) at += ":" + std::to_string(node_.Mark().line + 1);
  return at + ": " + (key_.empty() ? std::string("(top level)") : key_);
}

void YamlValue::fail(const std::string& expected) const {
  fail(expected, describe());
}

void YamlValue::fail(const std::string& expected, const std::string& got) const {
  throw UserError(where() + ": expected " + expected + ", got " + got);
}

std::string YamlValue::describe() const {
  if (!node_.IsDefined() || node_.IsNull()) return "nothing";
  if (node_.IsScalar()) return "'" + node_.Scalar() + "'";
  if (node_.IsSequence()) return "a list of " + std::to_string(node_.size());
  if (node_.IsMap()) return "a map";
  return "an unknown node";
}

bool YamlValue::has(const std::string& key) const {
  return node_.IsMap() && node_[key];
}

YamlValue YamlValue::at(const std::string& key) const {
  if (!node_.IsMap()) fail("a map with key '" + key + "'");
  read_keys_->insert(key);
  const YAML::Node child = node_[key];
  if (!child) {
    // An unknown key beside it that misspells it is the error to name (aproach_mm, not approach_mm).
    for (const auto& entry : node_) {
      const std::string name = entry.first.as<std::string>();
      if (read_keys_->count(name) == 0 && misspelling_of(name, key)) {
        const std::string unknown = join_key(key_, name);
        try {
          YamlValue(entry.first, file_, unknown)
              .fail("a key of the schema here (" + join_key(key_, key) +
                    " is missing: is this it, misspelt?)");
        } catch (const UserError& e) {
          throw UnknownKeyError(e.what(), unknown);
        }
      }
    }
    std::ostringstream s;
    s << file();
    if (!node_.Mark().is_null()) s << ':' << node_.Mark().line + 1;
    s << ": " << join_key(key_, key) << ": missing (required key)";
    throw UserError(s.str());
  }
  return YamlValue(child, file_, join_key(key_, key));
}

std::optional<YamlValue> YamlValue::find(const std::string& key) const {
  if (!node_.IsMap()) fail("a map");
  read_keys_->insert(key);
  const YAML::Node child = node_[key];
  if (!child) return std::nullopt;
  return YamlValue(child, file_, join_key(key_, key));
}

void YamlValue::expect_no_other_keys() const {
  for (const auto& entry : node_) {
    const std::string key = entry.first.as<std::string>();
    if (read_keys_->count(key) == 0) {
      std::ostringstream known;
      for (const auto& k : *read_keys_) known << (known.tellp() > 0 ? ", " : "") << k;
      const std::string unknown = join_key(key_, key);
      try {
        YamlValue(entry.first, file_, unknown).fail("one of the known keys (" + known.str() + ")");
      } catch (const UserError& e) {
        throw UnknownKeyError(e.what(), unknown);
      }
    }
  }
}

template <typename T>
T YamlValue::scalar_as(const std::string& expected) const {
  if (!node_.IsScalar()) fail(expected);
  try {
    return node_.as<T>();
  } catch (const YAML::Exception&) {
    fail(expected);
  }
}

double YamlValue::number() const {
  const double v = scalar_as<double>("a number");
  if (!std::isfinite(v)) fail("a finite number");
  return v;
}

double YamlValue::number_in(double lo, double hi, bool lo_open, bool hi_open,
                            const std::string& unit) const {
  const double v = number();
  if ((lo_open ? v <= lo : v < lo) || (hi_open ? v >= hi : v > hi)) {
    std::ostringstream s;
    s << "a number in " << (lo_open ? '(' : '[') << lo << ", " << hi << (hi_open ? ')' : ']');
    if (!unit.empty()) s << ' ' << unit;
    fail(s.str());
  }
  return v;
}

long YamlValue::integer() const {
  return scalar_as<long>("a whole number");
}

long YamlValue::integer_in(long lo, long hi) const {
  const long v = integer();
  if (v < lo || v > hi)
    fail("a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

std::string YamlValue::string() const {
  if (!node_.IsScalar()) fail("a string");
  return node_.Scalar();
}

bool YamlValue::boolean() const {
  return scalar_as<bool>("true or false");
}

std::vector<YamlValue> YamlValue::sequence() const {
  if (!node_.IsSequence()) fail("a list");
  std::vector<YamlValue> items;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    items.push_back(YamlValue(node_[i], file_, key_ + "[" + std::to_string(i) + "]"));
  }
  return items;
}

Eigen::Vector3d YamlValue::vector3() const {
  if (!node_.IsSequence() || node_.size() != 3) fail("a list of 3 numbers [x, y, z]");
  const auto items = sequence();
  return {items[0].number(), items[1].number(), items[2].number()};
}

double YamlValue::number_or(const std::string& key, double fallback) const {
  const auto v = find(key);
  return v ? v->number() : fallback;
}

std::string YamlValue::string_or(const std::string& key, const std::string& fallback) const {
  const auto v = find(key);
  return v ? v->string() : fallback;
}

}  // namespace sm7::app
