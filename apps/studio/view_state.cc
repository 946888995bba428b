#include "view_state.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonParseError>
#include <QMainWindow>
#include <QSplitter>
#include <exception>

#include "gesim/core/atomic_file.h"
#include "graph_view.h"

namespace gesim::studio {

QString ViewStatePath(const QString& model_path) { return model_path + ".studio.json"; }

QByteArray ViewStateToJson(const ViewState& state) {
  QJsonObject nodes;
  for (const auto& [name, at] : state.node_positions) nodes[name] = QJsonArray{at.x(), at.y()};
  QJsonObject splitters;
  for (const auto& [name, sizes] : state.splitter_sizes) {
    QJsonArray list;
    for (int s : sizes) list.append(s);
    splitters[name] = list;
  }
  QJsonObject root;
  root["gesim-studio-view"] = kViewStateVersion;
  root["nodes"] = nodes;
  root["geometry"] = QString::fromLatin1(state.window_geometry.toBase64());
  root["state"] = QString::fromLatin1(state.window_state.toBase64());
  root["splitters"] = splitters;
  return QJsonDocument(root).toJson(QJsonDocument::Indented);
}

bool ViewStateFromJson(const QByteArray& json, ViewState* state, QString* error) {
  auto fail = [error](const QString& why) {
    if (error) *error = why;
    return false;
  };
  QJsonParseError parse;
  const QJsonDocument doc = QJsonDocument::fromJson(json, &parse);
  if (parse.error != QJsonParseError::NoError) {
    return fail(
        QStringLiteral("not JSON (%1 at offset %2)").arg(parse.errorString()).arg(parse.offset));
  }
  if (!doc.isObject()) return fail(QStringLiteral("not a JSON object"));
  const QJsonObject root = doc.object();
  if (root.value("gesim-studio-view").toInt(-1) != kViewStateVersion) {
    return fail(
        QStringLiteral("not a gesim-studio view state of version %1").arg(kViewStateVersion));
  }
  ViewState out;
  const QJsonObject nodes = root.value("nodes").toObject();
  for (auto it = nodes.begin(); it != nodes.end(); ++it) {
    const QJsonArray xy = it.value().toArray();
    if (xy.size() != 2 || !xy[0].isDouble() || !xy[1].isDouble()) {
      return fail(QStringLiteral("node '%1' needs a position [x, y]").arg(it.key()));
    }
    out.node_positions[it.key()] = QPointF(xy[0].toDouble(), xy[1].toDouble());
  }
  out.window_geometry = QByteArray::fromBase64(root.value("geometry").toString().toLatin1());
  out.window_state = QByteArray::fromBase64(root.value("state").toString().toLatin1());
  const QJsonObject splitters = root.value("splitters").toObject();
  for (auto it = splitters.begin(); it != splitters.end(); ++it) {
    QList<int> sizes;
    for (const QJsonValue& v : it.value().toArray()) {
      if (!v.isDouble())
        return fail(QStringLiteral("splitter '%1': sizes must be numbers").arg(it.key()));
      sizes << v.toInt();
    }
    out.splitter_sizes[it.key()] = sizes;
  }
  *state = std::move(out);
  return true;
}

bool SaveViewState(const QString& model_path, const ViewState& state, QString* error) {
  try {
    const QByteArray json = ViewStateToJson(state);
    WriteFileAtomically(ViewStatePath(model_path).toStdString(),
                        std::string_view(json.constData(), static_cast<size_t>(json.size())));
  } catch (const std::exception& e) {
    if (error) *error = QString::fromStdString(e.what());
    return false;
  }
  return true;
}

bool LoadViewState(const QString& model_path, ViewState* state, QString* error) {
  *state = ViewState();
  const QString path = ViewStatePath(model_path);
  if (!QFile::exists(path)) return true;
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) {
    if (error) *error = path + ": cannot read: " + file.errorString() + "; the layout is reset";
    return false;
  }
  QString why;
  if (!ViewStateFromJson(file.readAll(), state, &why)) {
    if (error) {
      *error = path + ": ignored: " + why +
               "; the default layout is used, and Save writes a new view state";
    }
    return false;
  }
  return true;
}

ViewState CaptureViewState(const QMainWindow& window, const GraphView& graph) {
  ViewState s;
  s.node_positions = graph.NodePositions();
  s.window_geometry = window.saveGeometry();
  s.window_state = window.saveState();
  for (const QSplitter* splitter : window.findChildren<QSplitter*>()) {
    if (!splitter->objectName().isEmpty()) {
      s.splitter_sizes[splitter->objectName()] = splitter->sizes();
    }
  }
  return s;
}

void ApplyViewState(const ViewState& state, QMainWindow* window, GraphView* graph) {
  graph->SetNodePositions(state.node_positions);
  if (!state.window_geometry.isEmpty()) window->restoreGeometry(state.window_geometry);
  if (!state.window_state.isEmpty()) window->restoreState(state.window_state);
  for (QSplitter* splitter : window->findChildren<QSplitter*>()) {
    const auto it = state.splitter_sizes.find(splitter->objectName());
    if (it != state.splitter_sizes.end() && it->second.size() == splitter->count()) {
      splitter->setSizes(it->second);
    }
  }
}

}  // namespace gesim::studio
