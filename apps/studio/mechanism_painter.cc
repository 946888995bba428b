#include "mechanism_painter.h"

#include <QImage>
#include <QLineF>
#include <QPainter>
#include <QPainterPath>
#include <QPolygonF>
#include <algorithm>
#include <cmath>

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
  painter->setPen(QPen(QColor(120, 120, 120), 1.0));
  for (const auto& trace : options.traces) {
    QPolygonF line;
    line.reserve(static_cast<qsizetype>(trace.size()));
    for (const model::Vec3& p : trace) line << Pixel(camera, p);
    painter->drawPolyline(line);
  }

  // Segments, one drawLines call per group and style.
  using Style = MechanismScene::SegmentItem::Style;
  const int n_groups = static_cast<int>(scene.groups.size()) + 1;  // +1: group -1
  // Buckets by style and group (+1: group -1 first).
  std::vector<std::vector<QLineF>> lines[3];
  for (auto& bucket : lines) bucket.resize(static_cast<std::size_t>(n_groups));
  auto bucket_of = [&](int group) {
    return static_cast<std::size_t>(std::clamp(group + 1, 0, n_groups - 1));
  };
  for (const auto& s : scene.segments) {
    if (!valid(s.from) || !valid(s.to)) continue;
    lines[static_cast<int>(s.style)][bucket_of(s.group)].emplace_back(px[s.from], px[s.to]);
    if (!highlight.empty() && s.name == highlight) {
      painter->setPen(QPen(kHaloColour, 9.0, Qt::SolidLine, Qt::RoundCap));
      painter->drawLine(px[s.from], px[s.to]);
    }
    mark(s.name, 0.5 * (px[s.from] + px[s.to]));
  }
  for (int k = 0; k < 3; ++k) {
    for (int b = 0; b < n_groups; ++b) {
      const std::vector<QLineF>& batch = lines[k][static_cast<std::size_t>(b)];
      if (batch.empty()) continue;
      const QColor colour = GroupColour(b - 1);
      switch (static_cast<Style>(k)) {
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
    }
  }

  // Joints: rings, with the axis of a sliding joint.
  painter->setBrush(Qt::NoBrush);
  for (const auto& j : scene.joints) {
    if (!valid(j.point)) continue;
    const QColor colour = GroupColour(j.group);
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
    mark(j.name, px[j.point]);
  }

  // Unit vectors: arrows from their point.
  for (const auto& a : scene.arrows) {
    if (a.vector >= static_cast<int>(positions.vectors.size())) continue;
    model::Vec3 base;
    const model::Vec3 tip = Tip(positions, a, options.arrow_length, &base);
    const QPointF from = Pixel(camera, base), to = Pixel(camera, tip);
    if (!highlight.empty() && a.name == highlight) {
      painter->setPen(QPen(kHaloColour, 6.0, Qt::SolidLine, Qt::RoundCap));
      painter->drawLine(from, to);
    }
    painter->setPen(QPen(GroupColour(a.group), 1.5));
    DrawArrow(painter, from, to);
    mark(a.name, to);
  }

  // Points on top: discs (unknown) and squares (fixed), one brush per group.
  const double r = kPointRadius;
  for (int i = 0; i < n_points && i < static_cast<int>(scene.points.size()); ++i) {
    if (!highlight.empty() && scene.points[i].name == highlight) {
      painter->setPen(Qt::NoPen);
      painter->setBrush(kHaloColour);
      painter->drawEllipse(px[i], r + 4, r + 4);
    }
  }
  std::vector<std::vector<int>> by_group(static_cast<std::size_t>(n_groups));
  const int n_drawn = std::min(n_points, static_cast<int>(scene.points.size()));
  for (int i = 0; i < n_drawn; ++i) by_group[bucket_of(scene.points[i].group)].push_back(i);
  // Each group's disc and square drawn once into a sprite and copied to every point: a blit is
  // far cheaper than an antialiased ellipse (10 000 points in a frame, bench/).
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
  for (int b = 0; b < n_groups; ++b) {
    const std::vector<int>& members = by_group[static_cast<std::size_t>(b)];
    if (members.empty()) continue;
    const QColor colour = GroupColour(b - 1);
    QImage disc, square;
    for (int i : members) {
      const bool fixed = scene.points[i].fixed;
      QImage& image = fixed ? square : disc;
      if (image.isNull()) image = sprite(colour, fixed);
      // Whole pixels: the point's pixel is the sprite's centre pixel.
      const QPoint at(static_cast<int>(std::floor(px[i].x())) - half,
                      static_cast<int>(std::floor(px[i].y())) - half);
      painter->drawImage(at, image);
    }
  }
  for (int i = 0; i < n_points && i < static_cast<int>(scene.points.size()); ++i) {
    mark(scene.points[i].name, px[i]);
  }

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
