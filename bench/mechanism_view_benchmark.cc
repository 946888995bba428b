// One frame of the studio's mechanism view (apps/studio/mechanism_painter.h) with 10 000 points
// and 10 000 links, drawn with QPainter into an offscreen 1280 x 800 QImage, antialiased as the
// view draws: issue #14 asks for at most 30 ms. A benchmark, not a timed test (the numbers and
// the command are in docs/performance.md, "Studio mechanism view"):
//
//   build/release/bench/mechanism_view_benchmark --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <QGuiApplication>
#include <QImage>
#include <QPainter>
#include <cmath>
#include <string>

#include "camera.h"
#include "gesim/model/mechanism_positions.h"
#include "gesim/model/model.h"
#include "mechanism_painter.h"
#include "mechanism_scene.h"

namespace gesim::studio {
namespace {

// QPainter's fonts and pens want a GUI application; the offscreen platform needs no display.
void EnsureGuiApplication() {
  if (QGuiApplication::instance() != nullptr) return;
  qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "mechanism_view_benchmark";
  static char* argv[] = {name, nullptr};
  static QGuiApplication app(argc, argv);
}

// `n` unknown points on a helix, each linked to the next by a distance constraint (the last to
// the first), in groups of 100 (so the frame uses many colours).
model::Model HelixChain(int n) {
  model::Model m;
  m.name = "helix";
  m.dimension = 3;
  for (int i = 0; i < n; ++i) {
    const double a = 0.01 * i;
    m.points.push_back({"P" + std::to_string(i), {std::cos(a), std::sin(a), 1e-4 * i}, false, {}});
  }
  for (int i = 0; i < n; ++i) {
    model::Constraint c;
    c.name = "L" + std::to_string(i);
    c.kind = model::Constraint::Kind::kDistance;
    c.points = {"P" + std::to_string(i), "P" + std::to_string((i + 1) % n)};
    c.length = 0.01;
    m.constraints.push_back(c);
  }
  for (int g = 0; g * 100 < n; ++g) {
    model::Group group;
    group.name = "G" + std::to_string(g);
    for (int i = 100 * g; i < std::min(n, 100 * (g + 1)); ++i) {
      group.unknowns.push_back("P" + std::to_string(i));
      group.equations.push_back("L" + std::to_string(i));
    }
    m.groups.push_back(group);
  }
  return m;
}

void DrawFrame(benchmark::State& state) {
  EnsureGuiApplication();
  const int n = static_cast<int>(state.range(0));
  const model::Model m = HelixChain(n);
  const MechanismScene scene = BuildScene(m);
  const model::MechanismPositions positions = model::InitialPositions(m);
  Camera camera;
  camera.width = 1280;
  camera.height = 800;
  camera.SetView(StandardView::kIso);
  model::Vec3 lo, hi;
  Bounds(positions, &lo, &hi);
  camera.Fit(lo, hi);
  PaintOptions options;
  options.arrow_length = ArrowLength(positions);
  options.highlight = "P17";
  QImage image(camera.width, camera.height, QImage::Format_ARGB32_Premultiplied);
  for (auto _ : state) {
    QPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing, true);
    PaintMechanism(&painter, scene, positions, camera, options);
    painter.end();
    benchmark::DoNotOptimize(image.constBits());
  }
  state.counters["points"] = static_cast<double>(scene.points.size());
  state.counters["links"] = static_cast<double>(scene.segments.size());
}
BENCHMARK(DrawFrame)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gesim::studio
