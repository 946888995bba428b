// The table of built-in mechanisms behind mechanisms.h.
#include <functional>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/mechanisms/four_bar.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/mechanisms/n_four_bar.h"
#include "gesim/mechanisms/parameters.h"
#include "gesim/mechanisms/slider_crank.h"
#include "gesim/mechanisms/stewart.h"
#include "gesim/mechanisms/truck.h"

namespace gesim::mechanisms {

namespace {

struct Entry {
  MechanismInfo info;
  std::function<model::Model(const Parameters&)> make;
};

const std::vector<Entry>& Registry() {
  static const std::vector<Entry> registry = {
      {StewartInfo(), MakeStewart},   {FourBarInfo(), MakeFourBar},
      {NFourBarInfo(), MakeNFourBar}, {SliderCrankInfo(), MakeSliderCrank},
      {TruckInfo(), MakeTruck},
  };
  return registry;
}

}  // namespace

const std::vector<MechanismInfo>& BuiltInMechanisms() {
  static const std::vector<MechanismInfo> infos = [] {
    std::vector<MechanismInfo> out;
    for (const Entry& e : Registry()) out.push_back(e.info);
    return out;
  }();
  return infos;
}

model::Model MakeMechanism(const std::string& name,
                           const std::map<std::string, std::string>& parameters) {
  std::string names;
  for (const Entry& e : Registry()) {
    if (e.info.name == name) return e.make(Parameters(e.info, parameters));
    names += (names.empty() ? "" : ", ") + e.info.name;
  }
  throw ArgumentError("unknown mechanism '" + name + "'; the built-in mechanisms are " + names);
}

}  // namespace gesim::mechanisms
