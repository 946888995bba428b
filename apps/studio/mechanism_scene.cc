#include "mechanism_scene.h"

#include <algorithm>
#include <map>

#include "gesim/model/group_resolution.h"

namespace gesim::studio {

MechanismScene BuildScene(const model::Model& model) {
  MechanismScene scene;
  scene.dimension = model.dimension;
  if (model.is_synthetic()) return scene;
  std::map<std::string, int> owner;  // element name -> group index
  const model::GroupResolution groups = model::ResolveGroups(model);
  for (std::size_t g = 0; g < groups.definitions.size(); ++g) {
    const model::Group& group = groups.definitions[g];
    scene.groups.push_back(group.name);
    for (const std::string& n : group.unknowns) owner.emplace("u:" + n, static_cast<int>(g));
    for (const std::string& n : group.equations) owner.emplace("e:" + n, static_cast<int>(g));
  }
  auto group_of = [&](const char* ns, const std::string& name) {
    const auto it = owner.find(std::string(ns) + name);
    return it == owner.end() ? -1 : it->second;
  };
  std::map<std::string, int> point_index, vector_index;
  for (std::size_t i = 0; i < model.points.size(); ++i) {
    const model::Point& p = model.points[i];
    point_index.emplace(p.name, static_cast<int>(i));
    scene.points.push_back({p.name, p.fixed, p.fixed ? -1 : group_of("u:", p.name)});
  }
  for (std::size_t i = 0; i < model.vectors.size(); ++i) {
    vector_index.emplace(model.vectors[i].name, static_cast<int>(i));
  }
  const std::vector<int> anchors = model::VectorAnchors(model);
  for (std::size_t i = 0; i < model.vectors.size(); ++i) {
    const model::Vector& v = model.vectors[i];
    scene.arrows.push_back(
        {v.name, static_cast<int>(i), anchors[i], v.fixed ? -1 : group_of("u:", v.name)});
  }
  auto point_of = [&](const std::string& name) {
    const auto it = point_index.find(name);
    return it == point_index.end() ? -1 : it->second;
  };
  auto vector_of = [&](const std::string& name) {
    const auto it = vector_index.find(name);
    return it == vector_index.end() ? -1 : it->second;
  };
  using Style = MechanismScene::SegmentItem::Style;
  auto segment = [&](const model::Constraint& c, Style style, const std::string& a,
                     const std::string& b) {
    const int from = point_of(a), to = point_of(b);
    if (from >= 0 && to >= 0 && from != to) {
      scene.segments.push_back({c.name, style, from, to, group_of("e:", c.name)});
    }
  };
  using Kind = model::Constraint::Kind;
  for (const model::Constraint& c : model.constraints) {
    switch (c.kind) {
      case Kind::kDistance:
        if (c.points.size() == 2) segment(c, Style::kLink, c.points[0], c.points[1]);
        break;
      case Kind::kLinear:
        segment(c, Style::kAttachment, c.base, c.target);
        break;
      case Kind::kDot:
        if (!c.a.is_vector()) segment(c, Style::kAxis, c.a.from, c.a.to);
        if (!c.b.is_vector()) segment(c, Style::kAxis, c.b.from, c.b.to);
        break;
      case Kind::kSpherical:
      case Kind::kRevolute:
      case Kind::kUniversal:
      case Kind::kCylindrical:
      case Kind::kPrismatic: {
        const int at = c.points.empty() ? -1 : point_of(c.points.front());
        if (at < 0) break;
        const bool slides = c.kind == Kind::kCylindrical || c.kind == Kind::kPrismatic;
        const int axis = slides && !c.vectors.empty() ? vector_of(c.vectors.front()) : -1;
        scene.joints.push_back({c.name, at, axis, slides, group_of("e:", c.name)});
        if (slides && c.points.size() > 1) segment(c, Style::kAxis, c.points[0], c.points[1]);
        break;
      }
      case Kind::kUnit:
        break;
    }
  }
  return scene;
}

void Bounds(const model::MechanismPositions& positions, model::Vec3* lo, model::Vec3* hi) {
  if (positions.points.empty()) {
    *lo = {-1.0, -1.0, 0.0};
    *hi = {1.0, 1.0, 0.0};
    return;
  }
  *lo = positions.points.front();
  *hi = positions.points.front();
  for (const model::Vec3& p : positions.points) {
    for (int k = 0; k < 3; ++k) {
      (*lo)[k] = std::min((*lo)[k], p[k]);
      (*hi)[k] = std::max((*hi)[k], p[k]);
    }
  }
}

}  // namespace gesim::studio
