// Test fixtures of the model module: clean model texts whose line numbers the tests refer to,
// and the helpers that read, check and compare their diagnostics. Tests only (not installed).
#ifndef GESIM_MODEL_MODEL_TESTING_H_
#define GESIM_MODEL_MODEL_TESTING_H_

#include <gtest/gtest.h>

#include <cstddef>
#include <string>

#include "gesim/core/diagnostic.h"
#include "gesim/model/model_check.h"
#include "gesim/model/model_reader.h"

namespace gesim::model::fixture {

// Every diagnostic, one per line, as the CLI prints them for a file t.yaml.
inline std::string Dump(const Diagnostics& diagnostics) {
  std::string out;
  for (const Diagnostic& d : diagnostics) out += d.Format("t.yaml") + "\n";
  return out;
}

// The first error, after asserting there is one.
inline Diagnostic FirstError(const ReadResult& r) {
  EXPECT_FALSE(r.ok());
  for (const Diagnostic& d : r.diagnostics) {
    if (d.severity == Diagnostic::Severity::kError) return d;
  }
  return {};
}

// `piece` `count` times.
inline std::string Repeat(const std::string& piece, std::size_t count) {
  std::string out;
  out.reserve(piece.size() * count);
  for (std::size_t i = 0; i < count; ++i) out += piece;
  return out;
}

// A clean planar four-bar in two groups; tests refer to its line numbers.
inline constexpr const char* kFourBar = R"yaml(gesim: 1
name: four-bar
dimension: 2
parameters:
  - {name: L1, value: 1}
  - {name: L2, value: 3}
  - {name: L3, value: 2.5}
  - {name: L4, value: 3}
points:
  - {name: A, fixed: [0, 0]}
  - {name: D, fixed: [L4, 0]}
  - {name: B, at: [0, L1]}
  - {name: C, at: [3, 2]}
vectors:
  - {name: ex, fixed: [1, 0]}
constraints:
  - {name: crank, kind: distance, points: [A, B], length: L1}
  - {name: coupler, kind: distance, points: [B, C], length: L2}
  - {name: rocker, kind: distance, points: [D, C], length: L3}
drivers:
  - {name: phi, kind: angle, a: ex, b: [A, B], law: {type: linear, value: 1.5, rate: 1}}
groups:
  - {name: input, unknowns: [B], equations: [crank, phi]}
  - {name: dyad, unknowns: [C], equations: [coupler, rocker]}
connections:
  - {from: input, to: dyad}
outputs:
  - {name: Cx, kind: coordinate, point: C, axis: x}
settings: {tEnd: 1, tIncr: 0.01}
)yaml";

// A clean spatial body (one global group): a point on a spherical joint and a driven frame.
inline constexpr const char* kFrame = R"yaml(gesim: 1
dimension: 3
points:
  - {name: O, fixed: [0, 0, 0]}
  - {name: P, at: [0, 0, 1]}
vectors:
  - {name: ez, fixed: [0, 0, 1]}
  - {name: ex, fixed: [1, 0, 0]}
  - {name: u, at: [1, 0, 0]}
  - {name: v, at: [0, 1, 0]}
  - {name: w, at: [0, 0, 1]}
constraints:
  - {name: s, kind: spherical, points: [O, P]}
  - {name: uu, kind: unit, vector: u}
  - {name: vv, kind: unit, vector: v}
  - {name: ww, kind: unit, vector: w}
  - {name: uv, kind: dot, a: u, b: v, value: 0}
  - {name: vw, kind: dot, a: v, b: w, value: 0}
  - {name: wu, kind: dot, a: w, b: u, angle: "pi/2"}
drivers:
  - {name: att, kind: orientation, vectors: [u, v, w], roll: {type: constant, value: 0}, pitch: {type: constant, value: 0}, yaw: {type: linear, value: 0, rate: 1}}
settings: {tEnd: 1, tIncr: 0.01}
)yaml";

// `text` with its one occurrence of `from` replaced (the line count stays the same).
inline std::string Edit(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

inline Diagnostics Check(const std::string& yaml) {
  ReadResult r = ReadModelText(yaml);
  EXPECT_TRUE(r.ok()) << Dump(r.diagnostics);
  return CheckStructure(r.model);
}

// True when an error at `line` names `element` and says `words`; also asserts that every
// diagnostic has a line and a hint.
inline ::testing::AssertionResult Has(const Diagnostics& diagnostics, int line,
                                      const std::string& element, const std::string& words) {
  for (const Diagnostic& d : diagnostics) {
    if (d.line <= 0 || d.hint.empty()) {
      return ::testing::AssertionFailure() << "no line or no hint: " << d.Format("t.yaml");
    }
  }
  for (const Diagnostic& d : diagnostics) {
    const std::string text = d.Format("t.yaml");
    if (d.severity == Diagnostic::Severity::kError && d.line == line && d.element == element &&
        (element.empty() || text.find("'" + element + "'") != std::string::npos) &&
        text.find(words) != std::string::npos) {
      return ::testing::AssertionSuccess();
    }
  }
  return ::testing::AssertionFailure() << "no error at line " << line << " naming '" << element
                                       << "' with \"" << words << "\" in:\n"
                                       << Dump(diagnostics);
}

}  // namespace gesim::model::fixture

#endif  // GESIM_MODEL_MODEL_TESTING_H_
