#include "args.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string>
#include <system_error>

#include "gesim/core/error.h"
#include "usage_error.h"

namespace gesim::cli {

namespace {

// Levenshtein distance, to suggest the option a typo meant.
std::size_t Distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string Args::Value(const std::string& name, const std::string& fallback) const {
  const auto it = options.find(name);
  return it == options.end() || it->second.empty() ? fallback : it->second.back();
}

std::vector<std::string> Args::Values(const std::string& name) const {
  const auto it = options.find(name);
  return it == options.end() ? std::vector<std::string>{} : it->second;
}

ArgParser::ArgParser(std::string command, std::string usage, std::string description)
    : command_(std::move(command)),
      usage_(std::move(usage)),
      description_(std::move(description)) {}

ArgParser& ArgParser::Option(std::string name, char short_name, std::string value_name,
                             std::string help, bool repeatable) {
  options_.push_back(
      {std::move(name), short_name, std::move(value_name), std::move(help), repeatable});
  return *this;
}

ArgParser& ArgParser::Flag(std::string name, char short_name, std::string help) {
  options_.push_back({std::move(name), short_name, "", std::move(help), false});
  return *this;
}

ArgParser& ArgParser::Positionals(int min, int max, std::string help) {
  min_positionals_ = min;
  max_positionals_ = max;
  positional_help_ = std::move(help);
  return *this;
}

ArgParser& ArgParser::ExtraOptions(std::string help) {
  extra_ = true;
  extra_help_ = std::move(help);
  return *this;
}

ArgParser& ArgParser::Epilog(std::string text) {
  epilog_ = std::move(text);
  return *this;
}

const OptionSpec* ArgParser::FindLong(const std::string& name) const {
  for (const auto& o : options_) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

const OptionSpec* ArgParser::FindShort(char c) const {
  for (const auto& o : options_) {
    if (o.short_name == c) return &o;
  }
  return nullptr;
}

void ArgParser::Fail(const std::string& message) const {
  throw UsageError(command_ + ": " + message + "; see '" + command_ + " --help'");
}

Args ArgParser::Parse(const std::vector<std::string>& arguments) const {
  Args args;
  auto store = [&](const OptionSpec& spec, const std::string& value) {
    auto& values = args.options[spec.name];
    if (!values.empty() && !spec.repeatable) {
      Fail("--" + spec.name + " given twice");
    }
    values.push_back(value);
  };
  bool options_ended = false;
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    const std::string& arg = arguments[i];
    if (options_ended || arg.size() < 2 || arg[0] != '-') {
      args.positional.push_back(arg);
      continue;
    }
    if (arg == "--") {
      options_ended = true;
      continue;
    }
    if (arg == "-h" || arg == "--help") {
      args.help = true;
      continue;
    }
    // Resolve the option: --name, --name=value, -x.
    std::string name, value;
    bool has_value = false;
    const OptionSpec* spec = nullptr;
    if (arg[1] == '-') {
      const std::size_t eq = arg.find('=');
      name = arg.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
      if (eq != std::string::npos) {
        value = arg.substr(eq + 1);
        has_value = true;
      }
      spec = FindLong(name);
    } else {
      // A negative number is a positional argument, not an option.
      if (std::isdigit(static_cast<unsigned char>(arg[1])) || arg[1] == '.') {
        args.positional.push_back(arg);
        continue;
      }
      if (arg.size() != 2) Fail("unknown option '" + arg + "'");
      spec = FindShort(arg[1]);
      name = spec != nullptr ? spec->name : arg.substr(1);
    }
    if (spec == nullptr) {
      if (extra_ && arg[1] == '-' && !name.empty()) {
        if (!has_value) {
          if (i + 1 >= arguments.size()) Fail("--" + name + " needs a value");
          value = arguments[++i];
        }
        args.extra.emplace_back(name, value);
        continue;
      }
      std::string message = "unknown option '" + arg.substr(0, arg.find('=')) + "'";
      std::string best;
      std::size_t best_distance = 3;  // suggest only close matches
      for (const auto& o : options_) {
        const std::size_t d = Distance(name, o.name);
        if (d < best_distance) {
          best_distance = d;
          best = o.name;
        }
      }
      if (!best.empty()) message += " (did you mean '--" + best + "'?)";
      Fail(message);
    }
    if (spec->value_name.empty()) {
      if (has_value) Fail("--" + spec->name + " takes no value");
      store(*spec, "");
      continue;
    }
    if (!has_value) {
      if (i + 1 >= arguments.size()) {
        Fail("--" + spec->name + " needs a value (" + spec->value_name + ")");
      }
      value = arguments[++i];
    }
    store(*spec, value);
  }
  if (!args.help) {
    const int count = static_cast<int>(args.positional.size());
    if (count < min_positionals_) {
      Fail("missing " + positional_help_);
    }
    if (count > max_positionals_) {
      Fail("unexpected argument '" + args.positional[static_cast<std::size_t>(max_positionals_)] +
           "'");
    }
  }
  return args;
}

std::string ArgParser::Help() const {
  std::string out = "usage: " + command_ + (usage_.empty() ? "" : " " + usage_) + "\n";
  if (!description_.empty()) out += "\n" + description_ + "\n";
  if (!options_.empty() || extra_) out += "\noptions:\n";
  std::vector<std::pair<std::string, std::string>> rows;
  for (const auto& o : options_) {
    std::string left = o.short_name != 0 ? std::string("-") + o.short_name + ", " : "";
    left += "--" + o.name;
    if (!o.value_name.empty()) left += " " + o.value_name;
    std::string help = o.help;
    if (o.repeatable) help += " (repeatable)";
    rows.emplace_back(left, help);
  }
  if (extra_) rows.emplace_back("--PARAM VALUE", extra_help_);
  rows.emplace_back("-h, --help", "show this help");
  std::size_t width = 0;
  for (const auto& r : rows) width = std::max(width, r.first.size());
  for (const auto& r : rows) {
    out += "  " + r.first + std::string(width - r.first.size() + 2, ' ') + r.second + "\n";
  }
  if (!epilog_.empty()) out += "\n" + epilog_ + "\n";
  return out;
}

int ParseInt(const std::string& option, const std::string& text, int min_value) {
  int value = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size()) {
    throw UsageError(option + " needs a whole number, not '" + text + "'");
  }
  if (value < min_value) {
    throw UsageError(option + " must be at least " + std::to_string(min_value) + ", not " + text);
  }
  return value;
}

std::vector<int> ParseIntList(const std::string& option, const std::string& text, int min_value) {
  std::vector<int> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) values.push_back(ParseInt(option, item, min_value));
  if (values.empty()) throw UsageError(option + " needs a list of whole numbers (e.g. 12,36)");
  return values;
}

double ParseDouble(const std::string& option, const std::string& text) {
  double value = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() ||
      !std::isfinite(value)) {
    throw UsageError(option + " needs a finite number, not '" + text + "'");
  }
  return value;
}

}  // namespace gesim::cli
