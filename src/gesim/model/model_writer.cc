#include "gesim/model/model_writer.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "gesim/core/atomic_file.h"
#include "gesim/core/number_text.h"

namespace gesim::model {

namespace {

// The shortest text that reads back as exactly the same double.
std::string FormatNumber(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return NumberText(v);
}

// A string as a YAML flow scalar: plain when that reads back as the same string, else
// double-quoted.
std::string Quote(const std::string& s) {
  static const char* const kReserved[] = {"true", "false", "yes", "no", "on",
                                          "off",  "null",  "y",   "n",  "~"};
  bool plain = !s.empty() && (std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_');
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-')) {
      plain = false;
    }
  }
  if (plain) {
    std::string lower = s;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](char c) {
      return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    });
    for (const char* r : kReserved) {
      if (lower == r) plain = false;
    }
  }
  if (plain) return s;
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char hex[8];
          std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned>(c));
          out += hex;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string Number(const Scalar& s) {
  return s.text.empty() ? FormatNumber(s.value) : Quote(s.text);
}

std::string NumberList(const std::vector<Scalar>& values) {
  std::string out = "[";
  for (size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + Number(values[i]);
  return out + "]";
}

std::string NameList(const std::vector<std::string>& names) {
  std::string out = "[";
  for (size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + Quote(names[i]);
  return out + "]";
}

std::string WriteOperand(const Operand& op) {
  if (op.is_vector()) return Quote(op.vector);
  return "[" + Quote(op.from) + ", " + Quote(op.to) + "]";
}

std::string AxisName(int axis) {
  if (axis >= 0 && axis <= 2) return std::string(1, static_cast<char>('x' + axis));
  return std::to_string(axis);  // not readable: the coherence check reports such a model
}

// Builds one flow map `{key: value, ...}`.
class Flow {
 public:
  Flow& Add(const std::string& key, const std::string& value) {
    text_ += (text_.empty() ? "{" : ", ") + key + ": " + value;
    return *this;
  }
  std::string str() const { return text_.empty() ? "{}" : text_ + "}"; }

 private:
  std::string text_;
};

std::string WriteLaw(const MotionLaw& law) {
  Flow f;
  switch (law.type) {
    case MotionLaw::Type::kConstant:
      f.Add("type", "constant").Add("value", Number(law.value));
      break;
    case MotionLaw::Type::kLinear:
      f.Add("type", "linear").Add("value", Number(law.value)).Add("rate", Number(law.rate));
      break;
    case MotionLaw::Type::kHarmonic:
      f.Add("type", "harmonic")
          .Add("offset", Number(law.offset))
          .Add("amplitude", Number(law.amplitude))
          .Add("frequency", Number(law.frequency))
          .Add("phase", Number(law.phase));
      break;
    case MotionLaw::Type::kPolynomial:
      f.Add("type", "polynomial").Add("coefficients", NumberList(law.coefficients));
      break;
    case MotionLaw::Type::kTable:
      f.Add("type", "table").Add("t", NumberList(law.times)).Add("values", NumberList(law.values));
      break;
  }
  return f.str();
}

std::string WriteConstraint(const Constraint& c) {
  Flow f;
  f.Add("name", Quote(c.name)).Add("kind", ToString(c.kind));
  using K = Constraint::Kind;
  switch (c.kind) {
    case K::kDistance:
      f.Add("points", NameList(c.points)).Add("length", Number(c.length));
      break;
    case K::kUnit:
      f.Add("vector", Quote(c.vectors.empty() ? std::string() : c.vectors[0]));
      break;
    case K::kDot:
      f.Add("a", WriteOperand(c.a)).Add("b", WriteOperand(c.b)).Add("value", Number(c.value));
      break;
    case K::kLinear: {
      f.Add("target", Quote(c.target));
      if (!c.base.empty()) f.Add("base", Quote(c.base));
      std::string terms = "[";
      for (size_t i = 0; i < c.terms.size(); ++i) {
        const Scalar k = i < c.coefficients.size() ? c.coefficients[i] : Scalar(0.0);
        terms += (i ? ", [" : "[") + Number(k) + ", " + WriteOperand(c.terms[i]) + "]";
      }
      f.Add("terms", terms + "]");
      break;
    }
    case K::kSpherical:
      f.Add("points", NameList(c.points));
      break;
    case K::kRevolute:
      f.Add("points", NameList(c.points));
      if (!c.vectors.empty()) f.Add("vectors", NameList(c.vectors));
      break;
    case K::kUniversal:
      f.Add("points", NameList(c.points)).Add("vectors", NameList(c.vectors));
      break;
    case K::kCylindrical:
    case K::kPrismatic:
      f.Add("points", NameList(c.points))
          .Add("vectors", NameList(c.vectors))
          .Add("normals", NameList(c.normals));
      if (c.kind == K::kPrismatic) f.Add("lock", NameList(c.lock));
      break;
  }
  return f.str();
}

std::string WriteDriver(const Driver& d) {
  Flow f;
  f.Add("name", Quote(d.name));
  using K = Driver::Kind;
  switch (d.kind) {
    case K::kCoordinate:
      f.Add("kind", "coordinate").Add("point", Quote(d.point)).Add("axis", AxisName(d.axis));
      f.Add("law", WriteLaw(d.law));
      break;
    case K::kDistance:
      f.Add("kind", "distance").Add("points", NameList(d.points)).Add("law", WriteLaw(d.law));
      break;
    case K::kAngle:
      f.Add("kind", "angle").Add("a", WriteOperand(d.a)).Add("b", WriteOperand(d.b));
      if (!d.rotation_axis.empty()) f.Add("axis", Quote(d.rotation_axis));
      f.Add("law", WriteLaw(d.law));
      break;
    case K::kOrientation:
      f.Add("kind", "orientation").Add("vectors", NameList(d.vectors));
      f.Add("roll", WriteLaw(d.roll)).Add("pitch", WriteLaw(d.pitch)).Add("yaw", WriteLaw(d.yaw));
      break;
  }
  return f.str();
}

std::string WriteOutput(const Output& o) {
  Flow f;
  f.Add("name", Quote(o.name));
  switch (o.kind) {
    case Output::Kind::kDistance:
      f.Add("kind", "distance").Add("points", NameList(o.points));
      break;
    case Output::Kind::kCoordinate:
      f.Add("kind", "coordinate").Add("point", Quote(o.point)).Add("axis", AxisName(o.axis));
      break;
    case Output::Kind::kAngle:
      f.Add("kind", "angle").Add("a", WriteOperand(o.a)).Add("b", WriteOperand(o.b));
      break;
  }
  return f.str();
}

std::string IntList(const std::vector<int>& values) {
  std::string out = "[";
  for (size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + std::to_string(values[i]);
  return out + "]";
}

const char* PatternName(Scenario::Pattern pattern) {
  switch (pattern) {
    case Scenario::Pattern::kRandom:
      return "random";
    case Scenario::Pattern::kBanded:
      return "banded";
    case Scenario::Pattern::kBlock:
      return "block";
  }
  return "random";
}

std::string WriteScenario(const Scenario& s) {
  return Flow()
      .Add("numSG", std::to_string(s.num_sg))
      .Add("dimT", std::to_string(s.dim_t))
      .Add("dimSG", std::to_string(s.dim_sg))
      .Add("sparsity", std::to_string(s.sparsity))
      .Add("nIntIter", std::to_string(s.n_int_iter))
      .Add("pattern", PatternName(s.pattern))
      .Add("routines", NameList(s.routines))
      .Add("seed", std::to_string(s.seed))
      .str();
}

std::string WriteScripts(const Scripts& s) {
  std::vector<std::string> threads;
  for (const auto& [e, i] : s.threads)
    threads.push_back(std::to_string(e) + "x" + std::to_string(i));
  return Flow()
      .Add("maxThreads", std::to_string(s.max_threads))
      .Add("threads", NameList(threads))
      .Add("gpus", IntList(s.gpus))
      .Add("backends", NameList(s.backends))
      .str();
}

// Empty texts (the database beside the model, the default backend) are left out.
std::string WriteConfig(const RunConfig& c) {
  Flow f;
  f.Add("mode", Quote(c.mode)).Add("repetitions", std::to_string(c.repetitions));
  if (!c.database.empty()) f.Add("database", Quote(c.database));
  f.Add("explicitThreads", std::to_string(c.explicit_threads))
      .Add("implicitThreads", std::to_string(c.implicit_threads));
  if (!c.backend.empty()) f.Add("backend", Quote(c.backend));
  f.Add("gpus", std::to_string(c.gpus)).Add("gpuInterface", Quote(c.gpu_interface));
  return f.str();
}

template <typename T, typename F>
void Section(std::string& out, const char* key, const std::vector<T>& items, F&& write) {
  if (items.empty()) return;
  out += std::string(key) + ":\n";
  for (const T& item : items) out += "  - " + write(item) + "\n";
}

}  // namespace

std::string WriteModelText(const Model& m) {
  std::string out = "gesim: " + std::to_string(m.format_version) + "\n";
  if (!m.name.empty()) out += "name: " + Quote(m.name) + "\n";
  if (!m.description.empty()) out += "description: " + Quote(m.description) + "\n";
  // A synthetic model has no coordinates: its dimension is written only when it is not the
  // default (the check then reports it).
  if (!m.is_synthetic() || m.dimension != Model().dimension) {
    out += "dimension: " + std::to_string(m.dimension) + "\n";
  }
  Section(out, "parameters", m.parameters, [](const Parameter& p) {
    return Flow().Add("name", Quote(p.name)).Add("value", Number(p.value)).str();
  });
  if (m.scenario) out += "scenario: " + WriteScenario(*m.scenario) + "\n";
  auto point = [](const Point& p) {
    return Flow().Add("name", Quote(p.name)).Add(p.fixed ? "fixed" : "at", NumberList(p.at)).str();
  };
  Section(out, "points", m.points, point);
  Section(out, "vectors", m.vectors, point);
  Section(out, "constraints", m.constraints, WriteConstraint);
  Section(out, "drivers", m.drivers, WriteDriver);
  if (m.auto_groups && m.groups.empty()) out += "groups: auto\n";
  // Groups of a synthetic model own nothing; what one lists anyway is kept for the check.
  Section(out, "groups", m.groups, [&m](const Group& g) {
    Flow f;
    f.Add("name", Quote(g.name));
    if (!m.is_synthetic() || !g.unknowns.empty()) f.Add("unknowns", NameList(g.unknowns));
    if (!m.is_synthetic() || !g.equations.empty()) f.Add("equations", NameList(g.equations));
    if (g.size != 0) f.Add("size", std::to_string(g.size));
    if (g.sparsity != -1) f.Add("sparsity", std::to_string(g.sparsity));
    return f.str();
  });
  Section(out, "connections", m.connections, [](const Connection& c) {
    return Flow().Add("from", Quote(c.from)).Add("to", Quote(c.to)).str();
  });
  Section(out, "outputs", m.outputs, WriteOutput);
  const Settings& s = m.settings;
  Flow settings;
  settings.Add("tEnd", Number(s.t_end))
      .Add("tIncr", Number(s.t_incr))
      .Add("absoluteTolerance", Number(s.absolute_tolerance))
      .Add("relativeTolerance", Number(s.relative_tolerance))
      .Add("residualTolerance", Number(s.residual_tolerance))
      .Add("maxIterations", std::to_string(s.max_iterations))
      .Add("onFailure", s.stop_on_failure ? "stop" : "continue")
      .Add("trajectory", s.write_coordinates ? "coordinates" : "outputs");
  // The trajectory's sampling, levels and format only when not the defaults: files that do not
  // use them are written as before.
  const Settings defaults;
  if (s.trajectory_every != defaults.trajectory_every) {
    settings.Add("trajectoryEvery", std::to_string(s.trajectory_every));
  }
  if (!(s.trajectory_levels == defaults.trajectory_levels)) {
    std::string list = FormatTrajectoryLevels(s.trajectory_levels);
    for (std::size_t i = 0; (i = list.find(',', i)) != std::string::npos; i += 2) {
      list.replace(i, 1, ", ");
    }
    settings.Add("trajectoryLevels", "[" + list + "]");
  }
  if (s.trajectory_format != defaults.trajectory_format) {
    settings.Add("trajectoryFormat", s.trajectory_format);
  }
  out += "settings: " + settings.str() + "\n";
  // Scripts and config are saved when the file had them or their values are not the defaults.
  const std::string scripts = WriteScripts(m.scripts);
  if (m.has_scripts || scripts != WriteScripts(Scripts())) out += "scripts: " + scripts + "\n";
  const std::string config = WriteConfig(m.config);
  if (m.has_config || config != WriteConfig(RunConfig())) out += "config: " + config + "\n";
  return out;
}

void SaveModel(const Model& model, const std::string& path) {
  WriteFileAtomically(path, WriteModelText(model));
}

}  // namespace gesim::model
