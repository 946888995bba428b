#include "cli_messages.h"

#include <cstddef>
#include <string>

#include "gesim/core/argument_error.h"
#include "gesim/exec/backend_choice.h"
#include "gesim/exec/backend_choice_text.h"

namespace gesim::cli {

namespace {

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string ReplaceSuffix(const std::string& text, const std::string& suffix,
                          const std::string& replacement) {
  if (!EndsWith(text, suffix)) return text;
  return text.substr(0, text.size() - suffix.size()) + replacement;
}

// The tuning benchmark's quantities and the `gesim bench tuning` options that set them.
struct BenchQuantity {
  const char* quantity;
  const char* flag;
  bool list;
};
constexpr BenchQuantity kBenchQuantities[] = {
    {"the training sizes", "--train-sizes", true},
    {"the validation sizes", "--validate-sizes", true},
    {"the training sparsities", "--train-sparsities", true},
    {"the validation sparsities", "--validate-sparsities", true},
    {"the training group counts", "--train-groups", true},
    {"the validation group counts", "--validate-groups", true},
    {"the step count", "--steps", false},
    {"the repetition count", "--repetitions", false},
    {"the training repetition count", "--training-repetitions", false},
    {"the training pass count", "--training-passes", false},
};

std::string BenchTuningInCliTerms(std::string text) {
  const std::string library_prefix = "tuning benchmark: ";
  if (!StartsWith(text, library_prefix)) return text;
  text = text.substr(library_prefix.size());
  for (const BenchQuantity& q : kBenchQuantities) {
    if (!StartsWith(text, q.quantity)) continue;
    text = q.flag + text.substr(std::string(q.quantity).size());
    if (q.list) {
      const std::string flag = q.flag;
      if (text == flag + " must list at least one value") text = flag + " needs a list";
      if (StartsWith(text, flag + " must be ")) {
        text = flag + " values are " + text.substr(flag.size() + std::string(" must be ").size());
      }
    }
    break;
  }
  return "gesim bench tuning: " + text;
}

// "M: unknown parameter 'N'; the parameters of M are a, b" -> "... --N; ... are --a, --b".
std::string UnknownParameterInCliTerms(const std::string& text) {
  const std::string marker = "unknown parameter '";
  const std::size_t name_begin = text.find(marker);
  const std::size_t list_begin = text.rfind(" are ");
  if (name_begin == std::string::npos || list_begin == std::string::npos) return text;
  const std::size_t name_end = text.find("'", name_begin + marker.size());
  if (name_end == std::string::npos || name_end > list_begin) return text;
  std::string out = text.substr(0, name_begin) + "unknown parameter --" +
                    text.substr(name_begin + marker.size(), name_end - name_begin - marker.size()) +
                    text.substr(name_end + 1, list_begin + 5 - name_end - 1);
  const std::string list = text.substr(list_begin + 5);
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = list.find(", ", start);
    out += "--" + list.substr(start, comma - start);
    if (comma == std::string::npos) break;
    out += ", ";
    start = comma + 2;
  }
  return out;
}

// "M: bad value 'V' for N (what N is): why" -> "... for --N ...". The last "' for " is the
// library's: the user's value V comes before it.
std::string BadParameterValueInCliTerms(const std::string& text) {
  const std::size_t at = text.rfind("' for ");
  if (at == std::string::npos) return text;
  return text.substr(0, at) + "' for --" + text.substr(at + 6);
}

}  // namespace

std::string InCliTerms(const ArgumentError& e) {
  std::string text = e.what();
  if (e.reason() == "backend-choice") {
    const std::string prefix = exec::kBackendChoicePrefix;
    if (StartsWith(text, prefix)) text = "--backend: " + text.substr(prefix.size());
    const std::string syntax = exec::kBackendChoiceSyntax;
    if (EndsWith(text, syntax)) {
      text = text.substr(0, text.size() - syntax.size()) +
             "write --backend NAME, --backend terminal=NAME,structural=NAME or --backend "
             "GROUP=NAME (see 'gesim backends' for the names)";
    }
  }
  if (e.reason() == "progress-style") {
    text = ReplaceSuffix(text, "; the styles are bar, jsonl and none",
                         "; use --progress=bar, --progress=jsonl or --progress=none");
  }
  if (e.reason() == "tuning-benchmark") text = BenchTuningInCliTerms(text);
  if (e.reason() == "unknown-parameter") text = UnknownParameterInCliTerms(text);
  if (e.reason() == "bad-parameter-value") text = BadParameterValueInCliTerms(text);
  if (e.reason() == "too-many-gpus") text += " ('gesim backends' lists the devices)";
  return text;
}

}  // namespace gesim::cli
