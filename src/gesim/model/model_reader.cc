// The entry points of the model reader, the format's limits checked before parsing, and the
// document's own sections (version, name, description, dimension). The sections of each schema
// are read in their own files (model_reader_internal.h lists them).
#include "gesim/model/model_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/core/text.h"
#include "gesim/model/model_reader_internal.h"
#include "gesim/model/utf8.h"

namespace gesim::model {

namespace internal {

namespace {

// Counts the values of a YAML text from the parser's events, without building the document, and
// stops at the first value past kMaxYamlValues: the document yaml-cpp builds costs about 0.5 KB
// a value, so a small file of "0," would otherwise take gigabytes. An alias counts as the values
// of what it names, so that a few lines of nested aliases cannot make the reader walk billions.
class ValueCounter : public YAML::EventHandler {
 public:
  struct TooMany {
    YAML::Mark mark;
  };

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { Leaf(mark, anchor); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    auto it = sizes_.find(anchor);
    Add(mark, it == sizes_.end() ? 1 : it->second);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string&) override {
    Leaf(mark, anchor);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnMapEnd() override { Close(); }

 private:
  void Add(const YAML::Mark& mark, std::size_t n) {
    count_ += n;
    if (count_ > kMaxYamlValues) throw TooMany{mark};
  }
  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Add(mark, 1);
    if (anchor != YAML::NullAnchor) sizes_[anchor] = 1;
  }
  void Open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Add(mark, 1);
    open_.push_back({anchor, count_ - 1});
  }
  void Close() {
    if (open_.empty()) return;
    const auto [anchor, start] = open_.back();
    open_.pop_back();
    if (anchor != YAML::NullAnchor) sizes_[anchor] = count_ - start;
  }

  std::size_t count_ = 0;
  std::map<YAML::anchor_t, std::size_t> sizes_;
  std::vector<std::pair<YAML::anchor_t, std::size_t>> open_;
};

// The limits of the format that bound what reading costs (docs/model-format.md, "Limits"):
// the size, UTF-8, and the number of YAML values, checked in that order, each before anything
// that costs more than the text's length. The first one exceeded, or nullopt.
std::optional<Diagnostic> OverTheLimits(const std::string& text) {
  if (text.size() > kMaxModelFileBytes) {
    Diagnostic d;
    d.message = "the model file is larger than the limit of " +
                std::to_string(kMaxModelFileBytes >> 20) + " MiB";
    d.hint =
        "a model file this large is not a model gesim can run; check that this is the "
        "file you meant (docs/model-format.md, Limits)";
    return d;
  }
  if (const std::size_t bad = FirstInvalidUtf8(text); bad != text.size()) {
    Diagnostic d;
    d.line = 1;
    d.column = 1;
    for (std::size_t i = 0; i < bad; ++i) {
      if (text[i] == '\n') {
        ++d.line;
        d.column = 1;
      } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
        ++d.column;  // columns count characters, not the bytes of one
      }
    }
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(text[bad]));
    d.message = std::string("the byte ") + byte + " is not UTF-8 text";
    d.hint =
        "model files are UTF-8 (names and descriptions go into JSON results, which "
        "are UTF-8 only): save the file as UTF-8, or remove the character";
    return d;
  }
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    ValueCounter counter;
    parser.HandleNextDocument(counter);
  } catch (const ValueCounter::TooMany& e) {
    Diagnostic d;
    d.line = e.mark.line >= 0 ? e.mark.line + 1 : 0;
    d.column = e.mark.column >= 0 ? e.mark.column + 1 : 0;
    d.message = "the model file holds more than " + std::to_string(kMaxYamlValues) +
                " YAML values (numbers, names, lists and maps, an alias counting as what it "
                "names); this one is the first past the limit";
    d.hint =
        "a model this large is not one gesim can check in bounded time and memory; "
        "split it, or check that this is the file you meant (docs/model-format.md, "
        "Limits)";
    return d;
  } catch (const YAML::Exception&) {
    // Malformed: YAML::Load reports it with its line.
  }
  return std::nullopt;
}

}  // namespace

ReadResult Reader::Read(const std::string& text) {
  std::optional<YAML::Node> parsed = Parse(text);
  if (!parsed) return Finish();
  const YAML::Node& root = *parsed;
  if (!root.IsMap()) {
    Error(root, "", "a model file must be a YAML map of sections, not " + Describe(root),
          "start the file with 'gesim: 1' followed by the sections (points, constraints, ...)");
    return Finish();
  }
  ReadRoot(root);
  return Finish();
}

ReadResult Reader::ReadElement(const Model& context, const std::string& section,
                               const std::string& text) {
  const Section* found = nullptr;
  for (const Section& s : Sections()) {
    if (s.key == section && ElementSection(s.key)) found = &s;
  }
  if (found == nullptr) {
    throw gesim::Error("ReadElementText: '" + section + "' is not a section of elements (a bug)");
  }
  std::optional<YAML::Node> item = Parse(text);
  if (!item) return Finish();
  model_.dimension = context.dimension;
  model_.scenario = context.scenario;
  synthetic_ = context.is_synthetic();
  for (const Parameter& p : context.parameters) {
    declared_.insert(p.name);
    values_.emplace(p.name, p.value.value);
  }
  YAML::Node items(YAML::NodeType::Sequence);
  items.push_back(*item);
  (this->*found->read)(items);
  return Finish();
}

const std::vector<Reader::Section>& Reader::Sections() {
  static const std::vector<Section> sections = {
      {"gesim", &Reader::ReadVersion},           {"name", &Reader::ReadName},
      {"description", &Reader::ReadDescription}, {"dimension", &Reader::ReadDimension},
      {"parameters", &Reader::ReadParameters},   {"points", &Reader::ReadPoints},
      {"vectors", &Reader::ReadVectors},         {"constraints", &Reader::ReadConstraints},
      {"drivers", &Reader::ReadDrivers},         {"groups", &Reader::ReadGroups},
      {"connections", &Reader::ReadConnections}, {"outputs", &Reader::ReadOutputs},
      {"settings", &Reader::ReadSettings},       {"scenario", &Reader::ReadScenario},
      {"scripts", &Reader::ReadScripts},         {"config", &Reader::ReadConfig},
  };
  return sections;
}

bool Reader::ElementSection(const std::string& key) {
  for (const char* k : {"parameters", "points", "vectors", "constraints", "drivers", "groups",
                        "connections", "outputs"}) {
    if (key == k) return true;
  }
  return false;
}

std::optional<YAML::Node> Reader::Parse(const std::string& text) {
  if (std::optional<Diagnostic> refused = OverTheLimits(text)) {
    diagnostics_.push_back(std::move(*refused));
    return std::nullopt;
  }
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    Diagnostic d;
    d.line = e.mark.line >= 0 ? e.mark.line + 1 : 0;
    d.column = e.mark.column >= 0 ? e.mark.column + 1 : 0;
    d.message = "malformed YAML: " + e.msg;
    d.hint = "fix the syntax at this line and column (indentation, brackets, quotes)";
    diagnostics_.push_back(d);
    return std::nullopt;
  }
}

ReadResult Reader::Finish() {
  // File order; problems without a line (an unused override) last.
  std::stable_sort(diagnostics_.begin(), diagnostics_.end(),
                   [](const Diagnostic& a, const Diagnostic& b) {
                     auto key = [](const Diagnostic& d) {
                       return d.line > 0 ? d.line : std::numeric_limits<int>::max();
                     };
                     return key(a) < key(b);
                   });
  ReadResult result;
  result.model = std::move(model_);
  result.diagnostics = std::move(diagnostics_);
  return result;
}

void Reader::ReadRoot(const YAML::Node& root) {
  std::vector<std::string> keys;
  for (const Section& s : Sections()) keys.push_back(s.key);
  Entries e = Map(root, keys, "the model file", "");
  synthetic_ = e.Find("scenario") != nullptr;
  // Names of every parameter, so that a use before the definition gets a precise hint.
  if (const YAML::Node* params = e.Find("parameters"); params && params->IsSequence()) {
    for (const YAML::Node& p : *params) {
      if (p.IsMap() && p["name"] && p["name"].IsScalar()) declared_.insert(p["name"].Scalar());
    }
  }
  for (const Section& s : Sections()) {
    if (const YAML::Node* v = e.Find(s.key)) (this->*s.read)(*v);
  }
  if (e.Find("gesim") == nullptr) {
    Error(root, "", "the format version is missing",
          "add 'gesim: " + std::to_string(kFormatVersion) + "' as the first line");
  }
  for (const auto& [name, value] : overrides_) {
    if (used_overrides_.count(name) != 0) continue;
    Diagnostic d;
    d.element = name;
    d.message = "the model has no parameter '" + name + "' to set";
    std::vector<std::string> names;
    for (const Parameter& p : model_.parameters) names.push_back(p.name);
    d.hint = names.empty() ? "the model has no parameters" : "its parameters are: " + Join(names);
    diagnostics_.push_back(d);
  }
}

void Reader::ReadVersion(const YAML::Node& n) {
  std::optional<int> v = Integer(n, "gesim", "");
  if (!v) return;
  model_.format_version = *v;
  if (*v != kFormatVersion) {
    Error(n, "", "unsupported format version " + std::to_string(*v),
          "this gesim reads format version " + std::to_string(kFormatVersion) +
              "; write 'gesim: " + std::to_string(kFormatVersion) + "'");
  }
}

void Reader::ReadName(const YAML::Node& n) {
  if (auto s = Text(n, "name", "", "a name")) model_.name = *s;
}

void Reader::ReadDescription(const YAML::Node& n) {
  if (n.IsNull()) return;
  if (auto s = Text(n, "description", "", "text")) model_.description = *s;
}

void Reader::ReadDimension(const YAML::Node& n) {
  model_.dimension_where = Where(n);
  if (auto v = Integer(n, "dimension", "")) model_.dimension = *v;
}

int Reader::Dimension() const {
  return model_.dimension == 2 || model_.dimension == 3 ? model_.dimension : -1;
}

}  // namespace internal

ReadResult ReadModelText(const std::string& text, const std::string& /*file*/,
                         const ParameterOverrides& overrides) {
  return internal::Reader(overrides).Read(text);
}

ReadResult ReadElementText(const Model& context, const std::string& section,
                           const std::string& text) {
  return internal::Reader({}).ReadElement(context, section, text);
}

std::string ReadModelFileText(const std::string& path) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below unread.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw InputError(path + ": cannot open: " + std::strerror(errno) + "; check the path");
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    throw InputError(path + ": cannot read: " + std::strerror(errno));
  }
  if (S_ISDIR(st.st_mode)) {
    throw InputError(path + ": is a folder, not a model file; name a .yaml file");
  }
  if (!S_ISREG(st.st_mode)) {
    throw InputError(path +
                     ": is not a regular file (a FIFO, a device or a socket), so it could block "
                     "or never end; gesim reads model files from regular files only: save it "
                     "to a file first");
  }
  std::string text;
  char buffer[1 << 16];
  // One byte past the limit is enough to know that the file is over it.
  while (text.size() <= kMaxModelFileBytes) {
    const std::size_t want = std::min(sizeof buffer, kMaxModelFileBytes + 1 - text.size());
    const ssize_t got = ::read(fd, buffer, want);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw InputError(path + ": cannot read: " + std::strerror(errno));
    if (got == 0) break;
    text.append(buffer, static_cast<std::size_t>(got));
  }
  return text;
}

ReadResult ReadModelFile(const std::string& path, const ParameterOverrides& overrides) {
  std::string text;
  try {
    text = ReadModelFileText(path);
  } catch (const InputError& e) {
    ReadResult result;
    Diagnostic d;
    d.message = e.what();
    d.hint = "check the path and the file's permissions";
    result.diagnostics.push_back(d);
    return result;
  }
  return ReadModelText(text, path, overrides);
}

Model LoadModel(const std::string& path, const ParameterOverrides& overrides) {
  const std::string text = ReadModelFileText(path);  // InputError when unreadable
  ReadResult result = ReadModelText(text, path, overrides);
  for (const Diagnostic& d : result.diagnostics) {
    if (d.severity != Diagnostic::Severity::kError) continue;
    std::string message = d.element.empty() ? "" : "'" + d.element + "': ";
    message += d.message;
    if (!d.hint.empty()) message += "; " + d.hint;
    throw ModelError(path, d.line, d.element, message);
  }
  return std::move(result.model);
}

}  // namespace gesim::model
