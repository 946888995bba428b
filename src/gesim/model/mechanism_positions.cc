#include "gesim/model/mechanism_positions.h"

#include <map>
#include <string>

namespace gesim::model {
namespace {

Vec3 ToVec3(const std::vector<Scalar>& at) {
  Vec3 v = {0.0, 0.0, 0.0};
  for (std::size_t k = 0; k < at.size() && k < 3; ++k) v[k] = at[k].value;
  return v;
}

}  // namespace

MechanismPositions InitialPositions(const Model& model) {
  MechanismPositions p;
  p.points.reserve(model.points.size());
  for (const Point& point : model.points) p.points.push_back(ToVec3(point.at));
  p.vectors.reserve(model.vectors.size());
  for (const Vector& vector : model.vectors) p.vectors.push_back(ToVec3(vector.at));
  if (model.dimension == 2) {
    for (Vec3& v : p.points) v[2] = 0.0;
    for (Vec3& v : p.vectors) v[2] = 0.0;
  }
  return p;
}

std::vector<int> VectorAnchors(const Model& model) {
  std::map<std::string, int> point_index;
  for (std::size_t i = 0; i < model.points.size(); ++i) {
    point_index.emplace(model.points[i].name, static_cast<int>(i));
  }
  std::map<std::string, int> vector_index;
  for (std::size_t i = 0; i < model.vectors.size(); ++i) {
    vector_index.emplace(model.vectors[i].name, static_cast<int>(i));
  }
  std::vector<int> anchor(model.vectors.size(), -1);
  auto point_of = [&](const std::string& name) {
    const auto it = point_index.find(name);
    return it == point_index.end() ? -1 : it->second;
  };
  // The first point found for a vector wins; elements are visited in file order.
  auto pair = [&](const std::string& vector, int point) {
    const auto it = vector_index.find(vector);
    if (it == vector_index.end() || point < 0 || anchor[it->second] >= 0) return;
    anchor[it->second] = point;
  };
  auto operand_pair = [&](const Operand& a, const Operand& b) {
    if (a.is_vector() && !b.is_vector()) pair(a.vector, point_of(b.from));
    if (b.is_vector() && !a.is_vector()) pair(b.vector, point_of(a.from));
  };
  for (const Constraint& c : model.constraints) {
    switch (c.kind) {
      case Constraint::Kind::kLinear: {
        const int base = point_of(c.base);
        const int at = base >= 0 ? base : point_of(c.target);
        for (const Operand& term : c.terms) {
          if (term.is_vector()) pair(term.vector, at);
        }
        break;
      }
      case Constraint::Kind::kRevolute:
      case Constraint::Kind::kUniversal:
      case Constraint::Kind::kCylindrical:
      case Constraint::Kind::kPrismatic: {
        const int at = c.points.empty() ? -1 : point_of(c.points.front());
        for (const auto* list : {&c.vectors, &c.normals, &c.lock}) {
          for (const std::string& v : *list) pair(v, at);
        }
        break;
      }
      case Constraint::Kind::kDot:
        operand_pair(c.a, c.b);
        break;
      default:
        break;
    }
  }
  for (const Driver& d : model.drivers) {
    if (d.kind == Driver::Kind::kAngle) operand_pair(d.a, d.b);
  }
  // Vectors met only with vectors: a dot product (or a frame driver) shares the point of a
  // partner that has one. Repeated so a chain u-v-w settles, at most once per vector.
  for (std::size_t pass = 0; pass < model.vectors.size(); ++pass) {
    bool changed = false;
    auto share = [&](const std::vector<std::string>& names) {
      int at = -1;
      for (const std::string& n : names) {
        const auto it = vector_index.find(n);
        if (it != vector_index.end() && anchor[it->second] >= 0) {
          at = anchor[it->second];
          break;
        }
      }
      if (at < 0) return;
      for (const std::string& n : names) {
        const auto it = vector_index.find(n);
        if (it != vector_index.end() && anchor[it->second] < 0) {
          anchor[it->second] = at;
          changed = true;
        }
      }
    };
    for (const Constraint& c : model.constraints) {
      if (c.kind == Constraint::Kind::kDot && c.a.is_vector() && c.b.is_vector()) {
        share({c.a.vector, c.b.vector});
      }
    }
    for (const Driver& d : model.drivers) {
      if (d.kind == Driver::Kind::kOrientation) share(d.vectors);
      if (d.kind == Driver::Kind::kAngle && d.a.is_vector() && d.b.is_vector()) {
        share({d.a.vector, d.b.vector});
      }
    }
    if (!changed) break;
  }
  return anchor;
}

}  // namespace gesim::model
