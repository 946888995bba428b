#include "mechanism_painter.h"

#include <QImage>
#include <QLineF>
#include <QPainter>
#include <QPainterPath>
#include <QPolygonF>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace gesim::studio {
namespace {

const QColor kFixedColour(64, 64, 64);
const QColor kHaloColour(255, 176, 0);

QPointF Pixel(const Camera& camera, const model::Vec3& p) {
  const Projected q = camera.Project(p);
  return {q.x, q.y};
}

model::Vec3 Tip(const model::MechanismPositions& positions, const MechanismScene::ArrowItem& a,
                double length, model::Vec3* base) {
  *base = a.anchor >= 0 && a.anchor < static_cast<int>(positions.points.size())
              ? positions.points[a.anchor]
              : model::Vec3{0.0, 0.0, 0.0};
  const model::Vec3& v = positions.vectors[a.vector];
  return {(*base)[0] + length * v[0], (*base)[1] + length * v[1], (*base)[2] + length * v[2]};
}

double DistanceToSegment(QPointF p, QPointF a, QPointF b) {
  const QPointF ab = b - a;
  const double len2 = QPointF::dotProduct(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(QPointF::dotProduct(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  const QPointF d = p - (a + t * ab);
  return std::hypot(d.x(), d.y());
}

void DrawArrow(QPainter* painter, QPointF from, QPointF to) {
  painter->drawLine(from, to);
  const QPointF d = to - from;
  const double len = std::hypot(d.x(), d.y());
  if (len < 1.0) return;
  const QPointF u = d / len, n(-u.y(), u.x());
  const double head = std::min(8.0, 0.4 * len);
  painter->drawLine(to, to - head * u + 0.5 * head * n);
  painter->drawLine(to, to - head * u - 0.5 * head * n);
}

void DrawLabel(QPainter* painter, QPointF at, const QString& text) {
  const QPointF corner = at + QPointF(8, -8);
  const QRectF box = painter->fontMetrics().boundingRect(text).toRectF().translated(corner);
  painter->setPen(Qt::NoPen);
  painter->setBrush(QColor(255, 255, 255, 220));
  painter->drawRect(box.adjusted(-2, -1, 2, 1));
  painter->setPen(Qt::black);
  painter->drawText(corner, text);
}

}  // namespace

QColor GroupColour(int group) {
  static const QColor kPalette[] = {
      {31, 119, 180}, {255, 127, 14},  {44, 160, 44},  {214, 39, 40},  {148, 103, 189},
      {140, 86, 75},  {227, 119, 194}, {188, 189, 34}, {23, 190, 207}, {0, 0, 160}};
  if (group < 0) return kFixedColour;
  return kPalette[group % 10];
}

double ArrowLength(const model::MechanismPositions& positions) {
  model::Vec3 lo, hi;
  Bounds(positions, &lo, &hi);
  const double diagonal = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  return std::max(1e-3, 0.1 * diagonal);
}

void PaintMechanism(QPainter* painter, const MechanismScene& scene,
                    const model::MechanismPositions& positions, const Camera& camera,
                    const PaintOptions& options) {
  painter->fillRect(0, 0, camera.width, camera.height, Qt::white);
  const int n_points = static_cast<int>(positions.points.size());
  std::vector<QPointF> px(positions.points.size());
  for (int i = 0; i < n_points; ++i) px[i] = Pixel(camera, positions.points[i]);
  auto valid = [&](int i) { return i >= 0 && i < n_points; };
  QPointF highlight_at(-1, -1), hover_at(-1, -1);
  bool highlight_found = false, hover_found = false;
  const std::string highlight = options.highlight.toStdString();
  const std::string hover = options.hover.toStdString();
  auto mark = [&](const std::string& name, QPointF at) {
    if (!highlight.empty() && name == highlight && !highlight_found) {
      highlight_at = at;
      highlight_found = true;
    }
    if (!hover.empty() && name == hover && !hover_found) {
      hover_at = at;
      hover_found = true;
    }
  };

  // Traces under everything.
  painter->setBrush(Qt::NoBrush);
  painter->setPen(QPen(kTraceColour, 2.0));
  for (const auto& trace : options.traces) {
    QPolygonF line;
    line.reserve(static_cast<qsizetype>(trace.size()));
    for (const model::Vec3& p : trace) line << Pixel(camera, p);
    painter->drawPolyline(line);
  }

  // The painter's algorithm: every element at its view-space depth, the farthest first, so a
  // nearer link covers a farther point from any orbit. A link's depth is its middle's; a point
  // is drawn after the links that end at it (as a sphere covers its links' ends, even at their
  // far end), with its joint rings and arrows. Equal depths (a planar model) keep the order
  // links, joints, arrows, points.
  using Style = MechanismScene::SegmentItem::Style;
  const int n_groups = static_cast<int>(scene.groups.size()) + 1;  // +1: group -1
  auto bucket_of = [&](int group) { return std::clamp(group + 1, 0, n_groups - 1); };
  std::vector<double> depth(positions.points.size());
  for (int i = 0; i < n_points; ++i) depth[i] = camera.Project(positions.points[i]).depth;
  // A point's disc faces the viewer; ties go to the later kinds above.
  const double bias = camera.scale > 0.0 ? kPointRadius / camera.scale : 0.0;
  enum class Kind : std::uint8_t { kSegment, kJoint, kArrow, kPoint };
  struct Item {
    double depth;
    Kind kind;
    int index;
  };
  std::vector<Item> items;
  items.reserve(scene.segments.size() + scene.joints.size() + scene.arrows.size() +
                scene.points.size());
  std::vector<double> key = depth;  // a point's: its depth, raised to its links'
  for (int k = 0; k < static_cast<int>(scene.segments.size()); ++k) {
    const auto& s = scene.segments[k];
    if (!valid(s.from) || !valid(s.to)) continue;
    const double middle = 0.5 * (depth[s.from] + depth[s.to]);
    items.push_back({middle, Kind::kSegment, k});
    key[s.from] = std::max(key[s.from], middle);
    key[s.to] = std::max(key[s.to], middle);
    mark(s.name, 0.5 * (px[s.from] + px[s.to]));
  }
  for (int k = 0; k < static_cast<int>(scene.joints.size()); ++k) {
    const auto& j = scene.joints[k];
    if (!valid(j.point)) continue;
    items.push_back({key[j.point] + 0.5 * bias, Kind::kJoint, k});
    mark(j.name, px[j.point]);
  }
  std::vector<std::pair<QPointF, QPointF>> arrow_px(scene.arrows.size());
  for (int k = 0; k < static_cast<int>(scene.arrows.size()); ++k) {
    const auto& a = scene.arrows[k];
    if (a.vector >= static_cast<int>(positions.vectors.size())) continue;
    model::Vec3 base;
    const model::Vec3 tip = Tip(positions, a, options.arrow_length, &base);
    arrow_px[k] = {Pixel(camera, base), Pixel(camera, tip)};
    double d = 0.5 * (camera.Project(base).depth + camera.Project(tip).depth);
    if (valid(a.anchor)) d = std::max(d, key[a.anchor]);
    items.push_back({d + 0.75 * bias, Kind::kArrow, k});
    mark(a.name, arrow_px[k].second);
  }
  const int n_drawn = std::min(n_points, static_cast<int>(scene.points.size()));
  for (int i = 0; i < n_drawn; ++i) {
    items.push_back({key[i] + bias, Kind::kPoint, i});
    mark(scene.points[i].name, px[i]);
  }
  std::stable_sort(items.begin(), items.end(),
                   [](const Item& a, const Item& b) { return a.depth < b.depth; });

  // Each group's disc and square drawn once into a sprite and copied to every point: a blit is
  // far cheaper than an antialiased ellipse (10 000 points in a frame, bench/).
  const double r = kPointRadius;
  const qreal ratio = painter->device() != nullptr ? painter->device()->devicePixelRatioF() : 1.0;
  const int half = kPointRadius + 1;  // sprite: (2 half + 1)^2 pixels, the point at its centre
  auto sprite = [&](const QColor& colour, bool square) {
    const int side = 2 * half + 1;
    QImage image(QSize(side, side) * ratio, QImage::Format_ARGB32_Premultiplied);
    image.setDevicePixelRatio(ratio);
    image.fill(Qt::transparent);
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing, true);
    p.setPen(QPen(colour.darker(150), 1.0));
    p.setBrush(colour);
    const QPointF c(half + 0.5, half + 0.5);
    if (square) {
      p.drawRect(QRectF(c.x() - r, c.y() - r, 2 * r, 2 * r));
    } else {
      p.drawEllipse(c, r, r);
    }
    return image;
  };
  std::vector<QImage> sprites(2 * static_cast<std::size_t>(n_groups));  // [bucket][fixed]

  // Consecutive links of one style and group go out in one drawLines call.
  std::vector<QLineF> batch;
  int batch_key = -1;
  auto flush = [&] {
    if (batch.empty()) return;
    const auto style = static_cast<Style>(batch_key % 3);
    const QColor colour = GroupColour(batch_key / 3 - 1);
    switch (style) {
      case Style::kLink:
        painter->setPen(QPen(colour, 3.0, Qt::SolidLine, Qt::SquareCap));
        break;
      case Style::kAttachment:
        painter->setPen(QPen(colour.lighter(130), 1.5));
        break;
      case Style::kAxis:
        painter->setPen(QPen(colour, 1.0, Qt::DashLine));
        break;
    }
    painter->drawLines(batch.data(), static_cast<int>(batch.size()));
    batch.clear();
  };
  painter->setBrush(Qt::NoBrush);
  for (const Item& item : items) {
    if (item.kind == Kind::kSegment) {
      const auto& s = scene.segments[item.index];
      const int pen = 3 * bucket_of(s.group) + static_cast<int>(s.style);
      if (!highlight.empty() && s.name == highlight) {
        flush();
        painter->setPen(QPen(kHaloColour, 9.0, Qt::SolidLine, Qt::RoundCap));
        painter->drawLine(px[s.from], px[s.to]);
      }
      if (pen != batch_key) flush();
      batch_key = pen;
      batch.emplace_back(px[s.from], px[s.to]);
      continue;
    }
    flush();
    switch (item.kind) {
      case Kind::kSegment:
        break;
      case Kind::kJoint: {  // a ring, with the axis of a sliding joint
        const auto& j = scene.joints[item.index];
        const QColor colour = GroupColour(j.group);
        painter->setBrush(Qt::NoBrush);
        if (j.slides && j.axis >= 0 && j.axis < static_cast<int>(positions.vectors.size())) {
          const model::Vec3& p = positions.points[j.point];
          const model::Vec3& v = positions.vectors[j.axis];
          const double l = 1.5 * options.arrow_length;
          painter->setPen(QPen(colour, 1.0, Qt::DashDotLine));
          painter->drawLine(Pixel(camera, {p[0] - l * v[0], p[1] - l * v[1], p[2] - l * v[2]}),
                            Pixel(camera, {p[0] + l * v[0], p[1] + l * v[1], p[2] + l * v[2]}));
        }
        if (!highlight.empty() && j.name == highlight) {
          painter->setPen(QPen(kHaloColour, 6.0));
          painter->drawEllipse(px[j.point], 8.0, 8.0);
        }
        painter->setPen(QPen(colour, 2.0));
        painter->drawEllipse(px[j.point], 8.0, 8.0);
        break;
      }
      case Kind::kArrow: {  // a unit vector from its point
        const auto& a = scene.arrows[item.index];
        const auto& [from, to] = arrow_px[item.index];
        if (!highlight.empty() && a.name == highlight) {
          painter->setPen(QPen(kHaloColour, 6.0, Qt::SolidLine, Qt::RoundCap));
          painter->drawLine(from, to);
        }
        painter->setPen(QPen(GroupColour(a.group), 1.5));
        DrawArrow(painter, from, to);
        break;
      }
      case Kind::kPoint: {  // a disc (unknown) or a square (fixed)
        const int i = item.index;
        const MechanismScene::PointItem& point = scene.points[i];
        if (!highlight.empty() && point.name == highlight) {
          painter->setPen(Qt::NoPen);
          painter->setBrush(kHaloColour);
          painter->drawEllipse(px[i], r + 4, r + 4);
        }
        const std::size_t slot =
            2 * static_cast<std::size_t>(bucket_of(point.group)) + (point.fixed ? 1 : 0);
        if (sprites[slot].isNull()) sprites[slot] = sprite(GroupColour(point.group), point.fixed);
        // Whole pixels: the point's pixel is the sprite's centre pixel.
        const QPoint at(static_cast<int>(std::floor(px[i].x())) - half,
                        static_cast<int>(std::floor(px[i].y())) - half);
        painter->drawImage(at, sprites[slot]);
        break;
      }
    }
  }
  flush();

  if (highlight_found) DrawLabel(painter, highlight_at, options.highlight);
  if (hover_found && options.hover != options.highlight) {
    DrawLabel(painter, hover_at, options.hover);
  }
}

QString ElementAt(const MechanismScene& scene, const model::MechanismPositions& positions,
                  const Camera& camera, double arrow_length, QPointF pixel, double radius) {
  const int n_points = static_cast<int>(positions.points.size());
  auto valid = [&](int i) { return i >= 0 && i < n_points; };
  // Nearest of each kind in turn: a point covers the joint and the segment ends drawn there.
  double best = radius + kPointRadius;
  QString found;
  for (int i = 0; i < n_points && i < static_cast<int>(scene.points.size()); ++i) {
    const QPointF d = Pixel(camera, positions.points[i]) - pixel;
    const double dist = std::hypot(d.x(), d.y());
    if (dist <= best) {
      best = dist;
      found = QString::fromStdString(scene.points[i].name);
    }
  }
  if (!found.isEmpty()) return found;
  best = radius + 8.0;
  for (const auto& j : scene.joints) {
    if (!valid(j.point)) continue;
    const QPointF d = Pixel(camera, positions.points[j.point]) - pixel;
    const double dist = std::abs(std::hypot(d.x(), d.y()) - 8.0);
    if (dist <= radius && dist < best) {
      best = dist;
      found = QString::fromStdString(j.name);
    }
  }
  if (!found.isEmpty()) return found;
  best = radius;
  for (const auto& a : scene.arrows) {
    if (a.vector >= static_cast<int>(positions.vectors.size())) continue;
    model::Vec3 base;
    const model::Vec3 tip = Tip(positions, a, arrow_length, &base);
    const double dist = DistanceToSegment(pixel, Pixel(camera, base), Pixel(camera, tip));
    if (dist <= best) {
      best = dist;
      found = QString::fromStdString(a.name);
    }
  }
  if (!found.isEmpty()) return found;
  best = radius;
  for (const auto& s : scene.segments) {
    if (!valid(s.from) || !valid(s.to)) continue;
    const double dist = DistanceToSegment(pixel, Pixel(camera, positions.points[s.from]),
                                          Pixel(camera, positions.points[s.to]));
    if (dist <= best) {
      best = dist;
      found = QString::fromStdString(s.name);
    }
  }
  return found;
}

}  // namespace gesim::studio
