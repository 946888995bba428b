// Draws a MechanismScene at given positions through a Camera with QPainter (no OpenGL, so it
// renders the same under QT_QPA_PLATFORM=offscreen, into a widget or a QImage), and finds the
// element under a pixel. Unknown points are discs in their group's colour, fixed points dark
// squares; links thick lines, attachments thin ones, axes dashed; joints rings; unit vectors
// arrows from their point. Elements are drawn by their view-space depth, the farthest first
// (the painter's algorithm), so a 3D model draws correctly from any orbit. The highlighted
// element gets a halo and its name, as does the hovered one.
#ifndef GESIM_APPS_STUDIO_MECHANISM_PAINTER_H_
#define GESIM_APPS_STUDIO_MECHANISM_PAINTER_H_

#include <QColor>
#include <QPointF>
#include <QString>
#include <vector>

#include "camera.h"
#include "gesim/model/mechanism_positions.h"
#include "mechanism_scene.h"

class QPainter;

namespace gesim::studio {

struct PaintOptions {
  QString highlight;  // an element's name: the selection
  QString hover;      // an element's name: the one under the mouse
  // Traced point paths (a coupler curve), each a polyline in model space.
  std::vector<std::vector<model::Vec3>> traces;
  double arrow_length = 0.1;  // model units (ArrowLength)
};

// A group's colour (a fixed palette, repeated after ten groups); group -1 (fixed elements,
// elements in no group) is dark grey.
QColor GroupColour(int group);
inline constexpr int kPointRadius = 5;  // pixels
// The colour of traced paths (in no group's palette).
inline const QColor kTraceColour{170, 0, 110};

// A tenth of the box diagonal of the points (at least 1e-3), so arrows scale with the model.
double ArrowLength(const model::MechanismPositions& positions);

// Draws on `painter` (its device `camera.width` x `camera.height` pixels), background included.
void PaintMechanism(QPainter* painter, const MechanismScene& scene,
                    const model::MechanismPositions& positions, const Camera& camera,
                    const PaintOptions& options);

// The name of the element drawn nearest `pixel` within `radius` pixels (points first, then
// joints, arrows and segments); "" when none.
QString ElementAt(const MechanismScene& scene, const model::MechanismPositions& positions,
                  const Camera& camera, double arrow_length, QPointF pixel, double radius = 6.0);

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_MECHANISM_PAINTER_H_
